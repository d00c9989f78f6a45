"""An LF_DEM parameter file as a polylub config (``../shared/spec/lfdem.md`` §1, §3–§6, §8.3; docs/lfdem.md).

``lfdem_config(path, configuration=None)`` reads the file (io/lfdem_params.py: LF_DEM's own syntax rules)
and returns the TOML dict of the equivalent run: ``[model] preset = "lfdem"`` (presets.py: LF_DEM's models)
plus the file's values in polylub's units.  LF_DEM's rate-controlled non-Brownian runs compute in hydro
units (spec §1.2): forces in 6πη0 L² γ̇, times in 1/γ̇, L the length unit of the configuration file; the
run is at γ̇ = 1 and μ = 1 (LF_DEM's ``-r 1h``; the value of ``-r Xh`` is ignored there too), so

* a force F (repulsion, critical_load) is 6π F, a stiffness k (kn, kt) 6π k (F_n = kn ā δ: mean-radius springs);
* the dashpots are dashpot = 4 kn t_n (c_n = 4 kn t_n, spec §3.5; c_n = 1/δ when t_n ≤ 0) and
  tangential_dashpot = 6π ln(1/δ) with lubrication (6π·6 kt t_t without), 0 when the run is frictionless and
  lubrication_model is not tangential;
* times and strains are equal (γ̇ = 1); disp_max (units of L) is run.step_length = disp_max L / a_min and
  the strain per step is at most disp_max (spec §6.2); dt_max lowers that strain cap.

A value's unit suffix (spec §1.2) is converted: ``h`` is the hydro unit; another force scale (kn, kt, kr, r,
cl) means a multiple of that parameter (``kt = 0.5kn``) for a force, and t/F_s for a time (``0.1kn`` is
0.1/kn).  Defaults are LF_DEM's (spec §1.3), not polylub's: a file that names no friction_model is frictional,
μ_s = 1.  Every key LF_DEM has but polylub cannot reproduce is an error naming the key, and so is a suffix
without a scale here (b, s, c, ft).
"""

from __future__ import annotations

import math
import os

from .io.lfdem_params import read_lfdem_params
from .presets import (LFDEM, PRESETS, lubricated_normal_dashpot, lubricated_tangential_dashpot, relaxation_normal_dashpot,
                      relaxation_tangential_dashpot)

__all__ = ["lfdem_config", "LfdemError"]

_6PI = 6.0 * math.pi

#: LF_DEM's defaults of the keys below, in its units (spec §1.3; kn and the relaxation time: presets.LFDEM)
DEFAULTS = dict(lubrication_model="tangential", lub_max_gap=LFDEM["lub_max_gap"],
                lub_reduce_parameter=LFDEM["lub_reduce_parameter"], sd_coeff=1.0, friction_model=1,
                mu_static=1.0, mu_dynamic=-1.0, mu_rolling=0.0, kn=(LFDEM["kn"], "h"), kt=(LFDEM["kt_ratio"], "kn"),
                contact_relaxation_time=(LFDEM["contact_relaxation_time"], "h"),
                contact_relaxation_time_tan=(-1.0, "h"), repulsive_length=0.05, interaction_range=-1.0,
                integration_method=1, fixed_dt=False, dt=(1e-4, "h"), disp_max=LFDEM["disp_max"],
                time_end=(10.0, "h"), time_interval_output_data=(1e-2, "h"),
                time_interval_output_config=(1e-1, "h"), log_time_interval=False, auto_determine_knkt=False,
                overlap_target=0.05, disp_tan_target=0.05, memory_strain_avg=0.01, memory_strain_k=0.02,
                start_adjust=0.2, min_kn_auto_det=(1e3, "h"), max_kn_auto_det=(1e6, "h"),
                min_kt_auto_det=(1e3, "h"), max_kt_auto_det=(1e6, "h"))

# Keys accepted with no effect on the physics: LF_DEM's own output files (origin_zero_flow, out_*), theta_shear
# (none under rate control, spec §1.4), the stiffness control's settings while auto_determine_knkt is off,
# min/max_dt_auto_det (they act only with fixed_dt, which auto_determine_knkt refuses here), initial_log_time
# without log_time_interval.

_FORCE_SCALES = {"kn": "kn", "kt": "kt", "kr": "kr", "r": "repulsion", "cl": "critical_load"}
_TIMES = ("contact_relaxation_time", "contact_relaxation_time_tan", "dt", "dt_min", "dt_max", "time_end",
          "time_interval_output_data", "time_interval_output_config", "initial_log_time")


class LfdemError(ValueError):
    """An LF_DEM parameter file polylub cannot run: the message names the file and the key."""


def _hydro(p, key, src, seen=()):
    """The value of dimensional key ``key`` in hydro units (forces 6πη0L²γ̇, times 1/γ̇)."""
    v, suffix = p[key]
    if suffix == "h":
        return v
    scale = _FORCE_SCALES.get(suffix)
    if scale is None:
        raise LfdemError(f"{src}: {key}: the unit suffix '{suffix}' cannot be converted here (a rate-controlled "
                         "run in hydro units converts h, kn, kt, kr, r and cl)")
    if scale not in p or scale in seen or scale == key:
        raise LfdemError(f"{src}: {key}: '{v:g}{suffix}' needs {scale} in hydro units"
                         + (" (a circular definition)" if scale in seen or scale == key else " (not given)"))
    f = _hydro(p, scale, src, seen + (key,))
    if key in _TIMES:
        return v / f  # t in the units of the force scale s: t F_h/F_s (spec §1.2)
    return v * f


def _fail_if(cond, src, key, why):
    if cond:
        raise LfdemError(f"{src}: {key}: {why}")


def lfdem_config(path, configuration=None) -> dict:
    """The TOML dict of LF_DEM parameter file ``path`` (with LF_DEM configuration ``configuration``, whose
    smallest radius scales the step, or None: [system] stays polylub's)."""
    src = os.fspath(path)
    try:
        given = read_lfdem_params(path)
    except ValueError as e:
        raise LfdemError(str(e)) from None
    p = dict(DEFAULTS)
    p.update(given)
    amin = 1.0
    system = {}
    if configuration is not None:
        from .io import read_lfdem
        fr = read_lfdem(configuration)
        amin = float(fr.radii.min())
        system = {"distribution": "file", "file": os.path.abspath(os.fspath(configuration))}

    lub = p["lubrication_model"]
    _fail_if(lub not in ("tangential", "normal", "none"), src, "lubrication_model",
             f"expected tangential, normal or none, got {lub!r}")
    delta, gap = p["lub_reduce_parameter"], p["lub_max_gap"]
    _fail_if(not delta > 0, src, "lub_reduce_parameter", f"must be > 0, got {delta:g}")
    _fail_if(lub == "tangential" and not gap < 1, src, "lub_max_gap",
             f"must be < 1 with lubrication_model tangential (as in LF_DEM), got {gap:g}")
    _fail_if(p["sd_coeff"] != 1.0, src, "sd_coeff", "only the Stokes drag of LF_DEM's default (1) is reproduced")
    lubrication = {"enabled": lub != "none", "order": "leading" if lub == "normal" else "log",
                   "h_min": delta, "h_max": gap}

    fm = p["friction_model"]
    _fail_if(fm not in (0, 1, 2), src, "friction_model",
             f"{fm}: polylub reproduces models 0 (frictionless), 1 (Coulomb) and 2 (critical load)")
    if "critical_load" in given:
        fm = 2  # giving critical_load forces model 2 (spec §4.4)
    mu = 0.0 if fm == 0 else p["mu_static"]
    if fm == 1:
        _fail_if(p["mu_dynamic"] not in (-1.0, mu), src, "mu_dynamic",
                 "a dynamic coefficient other than mu_static is not reproduced (polylub has one mu)")
    _fail_if(p["mu_rolling"] != 0.0 and fm != 0, src, "mu_rolling", "LF_DEM's rolling friction is not reproduced")
    for key in ("cohesion", "ft_max", "repulsive_max_length", "dt_min"):
        _fail_if(key in given and _num(given[key]) > 0, src, key, "not reproduced by polylub")
    _fail_if(p["interaction_range"] != -1.0, src, "interaction_range",
             "only the lubrication range (interaction_range = -1) is reproduced")
    _fail_if(p["auto_determine_knkt"] and p["fixed_dt"], src, "fixed_dt",
             "with auto_determine_knkt LF_DEM overrides the fixed dt (spec §4.5); not reproduced")
    _fail_if(p["log_time_interval"], src, "log_time_interval", "logarithmic output clocks are not reproduced")

    kn, kt = _hydro(p, "kn", src), _hydro(p, "kt", src)
    _fail_if(not kn > 0, src, "kn", f"must be > 0, got {kn:g}")
    contact = {"friction": mu, "kn": _6PI * kn, "kt": _6PI * kt}
    if fm == 2:
        contact.update(critical_load=_6PI * _hydro(p, "critical_load", src), critical_load_shifted=True)
    tn, tt = _hydro(p, "contact_relaxation_time", src), _hydro(p, "contact_relaxation_time_tan", src)
    if tn > 0:
        contact["dashpot"] = relaxation_normal_dashpot(_6PI * kn, tn)
    else:
        _fail_if(lub == "none", src, "contact_relaxation_time", "must be > 0 without lubrication (as in LF_DEM)")
        contact["dashpot"] = lubricated_normal_dashpot(delta)  # lubrication's value at contact
    if fm == 0 and lub != "tangential":
        contact["tangential_dashpot"] = 0.0
    elif lub != "none":
        _fail_if(tt > 0, src, "contact_relaxation_time_tan", "must be <= 0 with lubrication (as in LF_DEM)")
        contact["tangential_dashpot"] = lubricated_tangential_dashpot(delta)
    else:
        _fail_if(not tt > 0, src, "contact_relaxation_time_tan",
                 "must be > 0 for a frictional run without lubrication (as in LF_DEM)")
        contact["tangential_dashpot"] = relaxation_tangential_dashpot(_6PI * kt, tt)
    if p["auto_determine_knkt"]:  # LF_DEM's stiffness control (spec §4.5), from the file's kn and kt
        tan = p["disp_tan_target"]
        contact.update(stiffness_law="lfdem", overlap=p["overlap_target"], tangential_target=max(tan, 0.0),
                       overlap_memory=p["memory_strain_avg"], overlap_relax=p["memory_strain_k"],
                       stiffness_interval=_hydro(p, "time_interval_output_data", src),
                       stiffness_start=p["start_adjust"])
        for lf, ours in (("min_kn", "kn_min"), ("max_kn", "kn_max"), ("min_kt", "kt_min"), ("max_kt", "kt_max")):
            contact[ours] = _6PI * _hydro(p, f"{lf}_auto_det", src)
    if "repulsion" in given:
        contact.update(repulsion=_6PI * _hydro(p, "repulsion", src), repulsion_derjaguin=True,
                       debye_length=p["repulsive_length"])

    im = p["integration_method"]
    _fail_if(im not in (0, 1), src, "integration_method", f"expected 0 (Euler) or 1 (predictor-corrector), got {im}")
    disp = p["disp_max"]
    _fail_if(not disp > 0, src, "disp_max", f"must be > 0, got {disp:g}")
    cap = disp if "dt_max" not in given else min(disp, _hydro(p, "dt_max", src))
    run = {"integrator": "predictor_corrector" if im == 1 else "euler", "step_length": disp / amin,
           "max_displacement": PRESETS["lfdem"]["run.max_displacement"], "max_strain_step": cap,
           "strain": _hydro(p, "time_end", src)}
    if p["fixed_dt"]:
        run["dt"] = _hydro(p, "dt", src)
    output = {"rheology_every": _hydro(p, "time_interval_output_data", src),
              "trajectory_every": _hydro(p, "time_interval_output_config", src)}
    cfg = {"model": {"preset": "lfdem"}, "flow": {"control": "rate", "shear_rate": 1.0, "viscosity": 1.0},
           "lubrication": lubrication, "contact": contact, "run": run, "output": output}
    if system:
        cfg["system"] = system
    return cfg


def _num(v):
    return v[0] if isinstance(v, tuple) else v
