"""The OpenMP runtime's barrier wait, set before the engine's library loads.

GNU OpenMP spins at a barrier for a long time (GOMP_SPINCOUNT 300,000 by
default) before it sleeps.  When another process holds the other cores, the
spinning thread takes the time slice its partner needs: two engine threads at
N = 6,000 took 1,018-1,033 ms per step against 96-108 on one thread.  With a
spin count of 3,000 they take 131-135 ms there, and on a free machine the
step time is unchanged within the noise (docs/benchmarks.md, "Two threads on a
busy core").  A value the user gives (GOMP_SPINCOUNT or OMP_WAIT_POLICY) is
kept.  It only acts if it is set before libgomp loads, so this module is
imported first (polylub/__init__.py).
"""

from __future__ import annotations

import os

SPINCOUNT = "3000"

if "GOMP_SPINCOUNT" not in os.environ and "OMP_WAIT_POLICY" not in os.environ:
    os.environ["GOMP_SPINCOUNT"] = SPINCOUNT
