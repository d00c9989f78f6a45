"""`pair_style polylub form FORM`: every registered form runs in the plugin, pair by pair, and gives the pair
API's answer; form lfdem's range rule (tests/lammps_pairs.py: the isolated-pair harness)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "lammps", "python"))

import polylub_lammps as pl  # noqa: E402
from lammps_pairs import _random_pairs, _reference, _rel, _run_pairs  # noqa: E402

pytestmark = pytest.mark.skipif(pl.import_lammps() is None,
                                reason="LAMMPS unavailable: " + pl.why_unavailable())


@pytest.mark.parametrize("form,order", [("full", "log"), ("full", "full"), ("lammps_poly", "log"), ("lfdem", "log")])
def test_two_body_other_forms_match_polylub(form, order):
    """form FORM: the plugin runs any registered form (include/polylub/forms.hpp), pair by pair, and gives the
    pair API's answer for it."""
    rng = np.random.default_rng(17)
    pairs = _random_pairs(rng, 10)
    got = _run_pairs(pairs, f"pair_style polylub 0.9 0.001 1.0 order {order} form {form}")
    ref = _reference(got["pairs"], order, 1e-3, mu=0.9, form=form)
    simp = _reference(got["pairs"], order, 1e-3, mu=0.9)
    for k in range(len(pairs)):
        assert _rel(got["F"][2 * k], ref.F1[k]) < 1e-12, k
        assert _rel(got["T"][2 * k], ref.T1[k]) < 1e-12 and _rel(got["T"][2 * k + 1], ref.T2[k]) < 1e-12, k
    if (form, order) != ("full", "log"):  # without an ambient flow, full at order log is the simplified form
        # (lfdem's torques are the simplified form's there: the same leading ln(1/ξ) Y_B, Y_C; its squeeze
        # has no ln term)
        assert max(max(_rel(ref.T1[k], simp.T1[k]), _rel(ref.F1[k], simp.F1[k])) for k in range(len(pairs))) > 1e-3


def test_lfdem_range_rule_for_ratios_from_two():
    """form lfdem's range (spec §3.2, lubrication.hpp range_gap): xi < h_max below a radius ratio of 2, and
    h < h_max a_min from ratio 2 on (here xi < 0.25 at 1:3, xi < 1/3 at 2:1); the other forms keep xi < h_max."""
    rng = np.random.default_rng(3)
    geo = [(1.0, 3.0, 0.24), (1.0, 3.0, 0.26), (1.0, 1.9, 0.45), (2.0, 1.0, 0.32), (2.0, 1.0, 0.34)]
    pairs = []
    for a, b, xi in geo:
        nv = rng.normal(size=3)
        nv /= np.linalg.norm(nv)
        x1 = rng.uniform(-0.5, 0.5, 3)
        U1, U2, w1, w2 = rng.normal(size=(4, 3))
        pairs.append(dict(a=a, b=b, x1=x1, x2=x1 + (a + b + 0.5 * xi * (a + b)) * nv, U1=U1, U2=U2, w1=w1, w2=w2))
    got = _run_pairs(pairs, "pair_style polylub 1.0 0.001 0.5 form lfdem")
    acts = [bool(np.any(got["F"][2 * k] != 0)) for k in range(len(geo))]
    assert acts == [True, False, True, True, False]
    ref = _reference(got["pairs"], "log", 1e-3, form="lfdem")
    for k in (0, 2, 3):
        assert _rel(got["F"][2 * k], ref.F1[k]) < 1e-12, k
    other = _run_pairs(pairs, "pair_style polylub 1.0 0.001 0.5")
    assert all(np.any(other["F"][2 * k] != 0) for k in range(len(geo)))


_DOUBLED_RUN = """
import json, sys
import numpy as np
sys.path.insert(0, {tests!r})
from lammps_pairs import _random_pairs, _run_pairs
pairs = _random_pairs(np.random.default_rng(5), 8)
got = _run_pairs(pairs, "pair_style polylub 0.9 0.001 1.0 form doubled")
json.dump(dict(F=got["F"].tolist(), T=got["T"].tolist(),
               pairs=[{{k: np.asarray(v).tolist() for k, v in p.items()}} for p in got["pairs"]]), sys.stdout)
"""


def test_a_form_added_for_a_test_runs_in_the_plugin(tmp_path):
    """A new form is its kernel, one registration and its test: tests/cpp/doubled_form.hpp (twice the
    simplified form), compiled into a test build of the plugin (-DPOLYLUB_EXTRA_FORMS_HEADER, no other file
    changed), runs as `form doubled` and gives twice the pair API's simplified answer.  The build is loaded
    in a process of its own (one polylub plugin per process)."""
    header = os.path.join(HERE, "cpp", "doubled_form.hpp")
    quick = {"CMAKE_BUILD_TYPE": "Debug", "CMAKE_CXX_FLAGS_DEBUG": "-O0", "POLYLUB_NATIVE": "OFF",
             "POLYLUB_OPENMP": "OFF"}  # a quick build: its answer is what is tested
    so = pl.build_plugin(build_dir=str(tmp_path / "build"), defines={"POLYLUB_EXTRA_FORMS_HEADER": header, **quick})
    env = dict(os.environ, POLYLUB_LAMMPS_PLUGIN=so)
    out = subprocess.run([sys.executable, "-c", _DOUBLED_RUN.format(tests=HERE)], env=env, check=True,
                         capture_output=True, text=True).stdout
    got = json.loads(out)
    F, T = np.array(got["F"]), np.array(got["T"])
    pairs = [{k: np.array(v) if isinstance(v, list) else v for k, v in p.items()} for p in got["pairs"]]
    ref = _reference(pairs, "log", 1e-3, mu=0.9)
    for k in range(len(pairs)):
        assert _rel(F[2 * k], 2.0 * ref.F1[k]) < 1e-12, k
        assert _rel(F[2 * k + 1], 2.0 * ref.F2[k]) < 1e-12, k
        assert _rel(T[2 * k], 2.0 * ref.T1[k]) < 1e-12 and _rel(T[2 * k + 1], 2.0 * ref.T2[k]) < 1e-12, k
    # the plugin of `make lammps` does not know the form: a one-line error that names it
    with pytest.raises(Exception, match="doubled"):
        _run_pairs(pairs[:1], "pair_style polylub 0.9 0.001 1.0 form doubled")
