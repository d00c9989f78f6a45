"""polylub sets GNU OpenMP's spin count before its engine library loads, and keeps the user's (polylub/_omp.py)."""

import os
import subprocess
import sys

import pytest


def _env_after_import(**env):
    base = {k: v for k, v in os.environ.items() if k not in ("GOMP_SPINCOUNT", "OMP_WAIT_POLICY")}
    base.update(env)
    code = ("import os, polylub, polylub._core; "
            "print(os.environ.get('GOMP_SPINCOUNT', '-'), os.environ.get('OMP_WAIT_POLICY', '-'))")
    out = subprocess.run([sys.executable, "-c", code], env=base, capture_output=True, text=True, check=True)
    return out.stdout.split()


def test_spin_count_is_set_before_the_engine_loads():
    from polylub import _omp
    assert _env_after_import() == [_omp.SPINCOUNT, "-"]


@pytest.mark.parametrize("env, want", [({"GOMP_SPINCOUNT": "123"}, ["123", "-"]),
                                       ({"OMP_WAIT_POLICY": "active"}, ["-", "active"])])
def test_the_users_setting_is_kept(env, want):
    assert _env_after_import(**env) == want


def test_omp_is_imported_before_the_core():
    # _omp must run before any module that loads the engine's shared library (and with it libgomp)
    import ast
    import pathlib
    init = pathlib.Path(__import__("polylub").__file__)
    body = ast.parse(init.read_text()).body
    imports = [n for n in body if isinstance(n, ast.ImportFrom)]
    assert imports[0].module is None and [a.name for a in imports[0].names] == ["_omp"]
