"""LF_DEM's data_* time series (issue 15, item 4; ../shared/spec/lfdem.md §8.4): read by column name, mapped to
polylub's names, converted to CSV by ``polylub convert``; bad files get one line naming the line."""

import os
import subprocess
import sys

import numpy as np
import pytest

from polylub.io import lfdem_rheology, read_lfdem_data

NAMES = ["time", "cumulated shear strain", "shear rate", "viscosity", "Viscosity(contact)", "Viscosity(dashpot)",
         "Viscosity(hydro)", "Viscosity(repulsion)", "inviscid function 0th", "inviscid function 3rd", "N1 viscosity",
         "N2 viscosity", "particle pressure", "particle pressure contact", "energy", "min gap",
         "max tangential displacement", "max rolling displacement", "contact number", "frictional contact number",
         "number of interaction", "max velocity", "max angular velocity", "dt", "kn", "kt", "kr"]


def write_data(path, rows, units="hydro", extra_cols=True):
    head = ["# LF_DEM version 00fa7cc", "# np 500", "# VF 0.55", "# Lx 17.7452", "# Ly 17.7452", "# Lz 17.7452",
            "# flow_type shear", f"# data in {units} units."]
    head += [f"#{k + 1}: {n}" for k, n in enumerate(NAMES)]
    if extra_cols:
        head.append(f"#{len(NAMES) + 1}-{len(NAMES) + 3}: shear strain")
    body = [" ".join(format(v, ".6g") for v in r) for r in rows]
    path.write_text("\n".join(head) + "\n\n" + "\n".join(body) + "\n")


def _rows(m=4):
    rng = np.random.default_rng(1)
    r = rng.uniform(-3, 30, (m, len(NAMES) + 3))
    r[:, 1] = np.linspace(0, 0.06, m)
    return r


def test_read_by_name_and_map(tmp_path):
    rows = _rows()
    p = tmp_path / "data_x.dat"
    write_data(p, rows)
    d = read_lfdem_data(p)
    assert d["header"]["np"] == 500 and d["header"]["VF"] == 0.55 and d["header"]["units"] == "hydro"
    assert np.allclose(d["columns"]["viscosity"], [float(format(v, ".6g")) for v in rows[:, 3]])
    assert d["columns"]["shear strain"].shape == (4, 3)
    r = lfdem_rheology(d)
    assert np.array_equal(r["eta_r"], d["columns"]["viscosity"]) and np.array_equal(r["N2"], d["columns"]["N2 viscosity"])
    assert np.array_equal(r["strain"], d["columns"]["cumulated shear strain"])
    out = tmp_path / "rheology.csv"
    p2 = subprocess.run([sys.executable, "-m", "polylub", "convert", str(p), str(out)], capture_output=True, text=True)
    assert p2.returncode == 0, p2.stderr
    head = out.read_text().splitlines()[0].split(",")
    assert head[:2] == ["strain", "shear_rate"] and "eta_r" in head and "pressure" in head
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    assert table.shape == (4, len(head)) and np.allclose(table[:, head.index("eta_r")], r["eta_r"])


def test_bad_files_name_the_line(tmp_path):
    p = tmp_path / "data_bad.dat"
    rows = _rows()
    write_data(p, rows)
    text = p.read_text().splitlines()
    text[-1] = text[-1].rsplit(" ", 1)[0]  # one field short
    p.write_text("\n".join(text) + "\n")
    with pytest.raises(ValueError, match=r"data_bad.dat: line \d+: \d+ fields, the header declares 30 columns"):
        read_lfdem_data(p)
    q = tmp_path / "data_gap.dat"
    write_data(q, rows)
    q.write_text(q.read_text().replace("#5: Viscosity(contact)", "#6: Viscosity(contact)"))
    with pytest.raises(ValueError, match=r"line 13: column 6 where column 5 was expected"):
        read_lfdem_data(q)
    r = tmp_path / "data_units.dat"
    write_data(r, rows, units="repulsion")
    with pytest.raises(ValueError, match="units: the data are in 'repulsion' units"):
        lfdem_rheology(read_lfdem_data(r))
    p3 = subprocess.run([sys.executable, "-m", "polylub", "convert", str(p), str(tmp_path / "o.csv")],
                        capture_output=True, text=True)
    assert p3.returncode == 2 and "fields, the header declares" in p3.stderr and "Traceback" not in p3.stderr
    good = tmp_path / "data_good.dat"
    write_data(good, rows)
    p4 = subprocess.run([sys.executable, "-m", "polylub", "convert", str(good), str(tmp_path / "o.gsd")],
                        capture_output=True, text=True)
    assert p4.returncode == 2 and "converts to a .csv table" in p4.stderr


# ---- the parameter file (spec §8.3)
from polylub.io import read_lfdem_params  # noqa: E402

BENCH_PARAMS = os.path.join(os.path.dirname(__file__), "..", "..", "shared", "bench", "lfdem", "p_mu0.txt")


def test_params_of_the_benchmark(tmp_path):
    src = BENCH_PARAMS if os.path.exists(BENCH_PARAMS) else None
    p = tmp_path / "p.txt"
    p.write_text(open(src).read() if src else
                 "lubrication_model = tangential;\nlub_max_gap = 0.5;\nlub_reduce_parameter = 1e-3;\n"
                 "friction_model = 0;\nkn = 10000h;\nkt = 5000h;\ncontact_relaxation_time = 1e-3h;\n"
                 "contact_relaxation_time_tan = -1h;\nintegration_method = 1;\ndisp_max = 1e-3;\n"
                 "time_end = 5h;\ntime_interval_output_data = 2e-2h;\n")
    d = read_lfdem_params(p)
    assert d["lubrication_model"] == "tangential" and d["lub_max_gap"] == 0.5 and d["lub_reduce_parameter"] == 1e-3
    assert d["friction_model"] == 0 and d["integration_method"] == 1 and d["disp_max"] == 1e-3
    assert d["kn"] == (10000.0, "h") and d["kt"] == (5000.0, "h") and d["contact_relaxation_time"] == (1e-3, "h")
    assert d["contact_relaxation_time_tan"] == (-1.0, "h") and d["time_end"] == (5.0, "h")


def test_params_comment_rules_and_errors(tmp_path):
    p = tmp_path / "p.txt"
    p.write_text("/* before: fine */ kn = 2e3kn; fixed_dt = true; mu_static = 0.5; trailing text")
    assert read_lfdem_params(p) == {"kn": (2000.0, "kn"), "fixed_dt": True, "mu_static": 0.5}
    bad = [("kn = 1e4h /* after the value wipes it */;", r"statement 1: empty"),
           ("kn = 1e4h; // no", r"'//' comments are not allowed"),
           ("kn = 1e4;", r"kn: a dimensional value needs a unit suffix"),
           ("kn = 1e4q;", r"kn: a dimensional value needs a unit suffix"),
           ("bogus_key = 1;", r"bogus_key: not a parameter that polylub reads"),
           ("fixed_dt = yes;", r"fixed_dt: expected true or false"),
           ("friction_model = 1.5;", r"friction_model: expected an integer"),
           ("disp_max = 1e-3h;", r"disp_max: expected a plain number"),
           ("kn 1e4h;", r"statement 1: expected key = value"),
           ("/* open kn = 1e4h;", r"statement 1: an unterminated /\* comment")]
    for text, msg in bad:
        p.write_text(text)
        with pytest.raises(ValueError, match=msg):
            read_lfdem_params(p)
