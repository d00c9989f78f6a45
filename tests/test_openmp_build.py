"""The thread-count tests (results bit-identical for any number of threads: test_engine_balance.py,
tests/cpp/test_engine_*.cpp, the plugin's polylub/omp) compare one thread with two.  Built without OpenMP, or on
one core, both runs take one thread and those tests pass by construction; so this one says so (a skip, which
tests/conftest.py turns into a failure under CI=true)."""

import os
import subprocess
import sys

import pytest


def test_the_engine_runs_two_threads():
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core: the thread-count tests compare one thread with one")
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", "OMP_THREAD_LIMIT")}
    out = subprocess.run([sys.executable, "-c", "from polylub import _core; print(_core.max_threads())"],
                         capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    if int(out.stdout) < 2:
        pytest.skip("the engine was built without OpenMP: the thread-count tests compare one thread with one")
