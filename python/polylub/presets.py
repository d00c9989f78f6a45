"""Model presets: named sets of parameter values, chosen with ``[model] preset`` or :func:`simulation_kwargs`.

``polylub`` (the default) is the registry's defaults (params.py) and changes nothing.  ``lfdem`` reproduces
LF_DEM (commit 00fa7cc; ``../shared/spec/lfdem.md``; docs/lfdem.md), model for model: its lubrication (form
``lfdem``: 1/ξ terms only in X_A, X_G, X_M, ln terms only in the Y's, Y_M in the rotational stresslet,
stresslets with a trace, no Einstein stresslet; ξ → ξ + δ with δ = 1e-3; range ξ < 0.5, spec §3.2–3.4),
lubrication off in overlap and the contact dashpots in its place (spec §3.5), springs on the mean radius
(spec §4.2), its step (mid-point predictor-corrector, largest non-affine displacement and strain per step
1e-3, spec §6) and its default stiffness, in its units (spec §1.2–1.3):

* kn = 6π μ |γ̇| kn_LF with kn_LF = 2000 (LF_DEM's ``kn = 2000h``; forces in LF_DEM's 6πη0a²γ̇, lengths in
  the smaller radius), kt = kt_ratio kn = kn/2 (its ``kt = 0.5kn``);
* dashpot = 4 kn t_n, t_n = 1e-3/|γ̇| (its ``contact_relaxation_time = 1e-3h``), following kn when kn is
  given; tangential_dashpot = 6π μ ln(1/δ) (its c_t with lubrication).

What it gives up against polylub's defaults (docs/lfdem.md §1, measured in §3): the O(1) and ln terms that make the
near field exact for unequal spheres (physics.md §7), the traceless stresslets, the Einstein stresslet, the
rigid limit of implicit contacts (the explicit springs of LF_DEM's stiffness: η_r depends on kn), and
lubrication across contacts.  Values the user gives win over the preset's; the preset's over the defaults.
"""

from __future__ import annotations

import math

__all__ = ["PRESETS", "LFDEM", "preset_values", "simulation_kwargs"]

#: LF_DEM's defaults in its own units (spec §1.3), the one home of these numbers
LFDEM = dict(kn=2000.0, kt_ratio=0.5, contact_relaxation_time=1e-3, lub_reduce_parameter=1e-3, lub_max_gap=0.5,
             disp_max=1e-3)


# LF_DEM's contact dashpots (../shared/spec/lfdem.md §3.5), the one home of their rules; any consistent units
# (the stiffness times the time is a resistance), the lubricated ones in units of the viscosity times 6π a.
def relaxation_normal_dashpot(kn, relaxation_time):
    """c_n = 4 kn t_n (LF_DEM's contact_relaxation_time t_n)."""
    return 4.0 * kn * relaxation_time


def relaxation_tangential_dashpot(kt, relaxation_time):
    """c_t = 6 kt t_t (LF_DEM's contact_relaxation_time_tan t_t; only without lubrication)."""
    return 6.0 * kt * relaxation_time


def lubricated_normal_dashpot(delta, viscosity=1.0):
    """c_n = 6π μ / δ, lubrication's X_A at contact (no relaxation time given)."""
    return 6.0 * math.pi * viscosity / delta


def lubricated_tangential_dashpot(delta, viscosity=1.0):
    """c_t = 6π μ ln(1/δ) with lubrication on (0 for δ >= 1)."""
    return 6.0 * math.pi * viscosity * math.log(1.0 / delta) if delta < 1.0 else 0.0

#: preset -> {section.key: value} (the values that do not depend on the flow)
PRESETS = {
    "polylub": {},
    "lfdem": {
        "lubrication.form": "lfdem", "lubrication.order": "log", "lubrication.regularization": "shift",
        "lubrication.h_min": LFDEM["lub_reduce_parameter"], "lubrication.h_max": LFDEM["lub_max_gap"],
        "lubrication.in_contact": "off", "lubrication.strain_correction": False, "lubrication.einstein": False,
        "contact.scheme": "explicit", "contact.mean_radius_springs": True, "contact.lubrication_dashpot": True,
        "contact.kt_ratio": LFDEM["kt_ratio"],
        "run.integrator": "predictor_corrector", "run.step_length": LFDEM["disp_max"], "run.max_displacement": 1.0,
        "run.max_strain_step": LFDEM["disp_max"],
    },
}


def _flow_scaled(name, shear_rate, viscosity, given):
    """The preset's values that follow the flow: kn, dashpot, tangential_dashpot (not those in ``given``)."""
    if name != "lfdem":
        return {}
    out = {}
    if "contact.tangential_dashpot" not in given:
        out["contact.tangential_dashpot"] = lubricated_tangential_dashpot(LFDEM["lub_reduce_parameter"], viscosity)
    # an overlap target replaces kn, except under LF_DEM's own stiffness law, which starts from kn
    target = "contact.overlap" in given and given.get("contact.stiffness_law", "overlap") == "overlap"
    need_rate = [k for k in ("contact.kn", "contact.dashpot") if k not in given and not
                 (k == "contact.kn" and target)]
    if need_rate and shear_rate is None:
        raise ValueError(f"model.preset: 'lfdem' sets {' and '.join(need_rate)} in LF_DEM's hydro units "
                         "(6 pi mu shear_rate a); under stress control give them")
    kn = given.get("contact.kn")
    if kn is None:
        kn = 6.0 * math.pi * viscosity * abs(shear_rate) * LFDEM["kn"]
        if not target:
            out["contact.kn"] = kn
    if "contact.dashpot" not in given:
        out["contact.dashpot"] = relaxation_normal_dashpot(kn, LFDEM["contact_relaxation_time"] / abs(shear_rate))
    return out


def preset_values(name, shear_rate=1.0, viscosity=1.0, given=None):
    """{section.key: value} of preset ``name`` at this flow (shear_rate None: stress control), leaving out the
    keys in ``given`` ({section.key: value} the user set; kn and dashpot follow a given kn)."""
    if name not in PRESETS:
        raise ValueError(f"model.preset: unknown preset {name!r}; expected one of {', '.join(PRESETS)}")
    given = given or {}
    out = {k: v for k, v in PRESETS[name].items() if k not in given}
    out.update(_flow_scaled(name, shear_rate, viscosity, given))
    return out


def simulation_kwargs(name, shear_rate=1.0, viscosity=1.0, **given):
    """The keywords of :class:`polylub.Simulation` for preset ``name``, with ``given`` keywords winning::

        sim = Simulation(susp, **presets.simulation_kwargs("lfdem", friction=1.0))
    """
    from .params import PARAMS
    by_kw = {p.kw: p.name for p in PARAMS if p.kw}
    by_name = {v: k for k, v in by_kw.items()}
    unknown = [k for k in given if k not in by_kw]
    if unknown:
        raise ValueError(f"{unknown[0]}: not a Simulation keyword")
    named = {by_kw[k]: v for k, v in given.items()}
    vals = preset_values(name, shear_rate, viscosity, named)
    kw = {by_name[k]: v for k, v in vals.items()}
    kw.update(given, viscosity=viscosity)
    if shear_rate is not None:
        kw["shear_rate"] = shear_rate
    return kw
