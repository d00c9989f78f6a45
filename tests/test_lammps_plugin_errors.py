"""pair_style polylub (LAMMPS plugin): bad settings and set-ups end with a clear LAMMPS error that names
the argument (split from test_lammps_plugin.py)."""

from __future__ import annotations

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "lammps", "python"))

import polylub_lammps as pl  # noqa: E402

pytestmark = pytest.mark.skipif(pl.import_lammps() is None,
                                reason="LAMMPS unavailable: " + pl.why_unavailable())

def _expect_error(cmds, fragment):
    lmp = pl.new_lammps()
    try:
        with pytest.raises(Exception, match=fragment):
            for c in cmds:
                lmp.command(c)
    finally:
        lmp.close()


BASE = ["units lj", "atom_style sphere", "region box block 0 10 0 10 0 10", "create_box 1 box",
        "create_atoms 1 single 5 5 5", "create_atoms 1 single 7.1 5 5"]


def test_error_without_ghost_velocities():
    _expect_error(BASE + ["pair_style polylub 1.0 0.001 1.0", "pair_coeff * *", "run 0"],
                  "comm_modify vel yes")


def test_error_deform_without_remap_v():
    _expect_error(BASE + ["comm_modify vel yes", "change_box all triclinic",
                          "pair_style polylub 1.0 0.001 1.0", "pair_coeff * *",
                          "fix d all deform 1 xy erate 0.1 remap x", "run 1"], "remap v")


@pytest.mark.parametrize("style,fragment", [
    ("pair_style polylub 1.0 0.001", "expected mu h_min h_max"),
    ("pair_style polylub -1.0 0.001 1.0", "viscosity"),
    ("pair_style polylub 1.0 0.0 1.0", "h_min"),
    ("pair_style polylub 1.0 0.01 0.005", "h_max"),
    ("pair_style polylub 1.0 0.001 2.0", "ln"),
    ("pair_style polylub 1.0 0.001 1.0 order cubic", "order"),
    ("pair_style polylub 1.0 0.001 1.0 drag maybe", "yes or no"),
    ("pair_style polylub 1.0 0.001 1.0 stresslet yes", "keyword"),
    ("pair_style polylub 1.0 0.001 1.0 regularization clip", "regularization"),
    ("pair_style polylub 1.0 0.001 1.0 in_contact maybe", "in_contact"),
    ("pair_style polylub 1.0 0.001 1.0 form stokesian", "form"),
    ("pair_style polylub 1.0 0.001 1.0 order full form lammps_poly", "lammps_poly"),
])
def test_error_bad_settings(style, fragment):
    _expect_error(BASE + [style], fragment)


def test_error_pair_coeff_parameters():
    _expect_error(BASE + ["pair_style polylub 1.0 0.001 1.0", "pair_coeff * * 2.5"], "pair_coeff \\* \\*")


def test_error_point_particles():
    _expect_error(BASE + ["comm_modify vel yes", "set atom 1 diameter 0.0",
                          "pair_style polylub 1.0 0.001 1.0", "pair_coeff * *", "run 0"], "radius > 0")


