"""The parameters of a run: one registry of name, type, default, bounds and doc, and their checks.

Every user-facing parameter has one row here, with its TOML key
(``section.key``), its keyword of :class:`polylub.Simulation` and, where the
engine takes it, the engine option it maps to.  The defaults of the engine's
options are not written here: they are read from the engine itself
(``_core.engine_options()``, src/engine/options.hpp over the C++ structs), so
that the C++ structs are their one home; so are the names of the choices of
every enum.  The rows without an engine option (the packing, the run length,
the outputs, the Python-side conventions such as ``kt_ratio``) hold their
default here.  The bounds of the engine's options are the engine's too
(options.hpp, which checks them again in C++).  The TOML schema (config.py),
the keyword defaults of ``Simulation``, ``polylub config`` and the tables of
docs/cli.md derive from this registry (tests/test_params.py checks the
tables), and so do the checks of both the TOML and ``Simulation``: ``check``
(one value against its row) and ``cross_check`` (the relations between
values), which name the key in the caller's terms.
"""

from __future__ import annotations

import difflib
import math
import numbers

from . import _core

__all__ = ["ENGINE", "PARAMS", "SECTIONS", "Param", "check", "check_kw", "choices", "cross_check", "default",
           "kw_default", "markdown_table", "row", "schema", "suggest"]

#: the engine's options by name: dict(name, kind, default, choices)
ENGINE = {o["name"]: o for o in _core.engine_options()}

_FROM_ENGINE = object()


class Param:
    """One parameter: TOML ``section.key``, Simulation keyword ``kw`` (None: TOML only), engine option
    ``engine`` (None: Python only), kind (int, float, bool, str, list3), default, bounds and doc."""

    __slots__ = ("section", "key", "kw", "engine", "kind", "default", "doc", "lo", "hi", "lo_open", "hi_open",
                 "choices", "optional", "shown", "unit")

    def __init__(self, name, kind, doc, default=_FROM_ENGINE, *, kw=None, engine=None, lo=_FROM_ENGINE,
                 hi=_FROM_ENGINE, lo_open=False, hi_open=False, choices=None, optional=False, shown=None):
        self.section, self.key = name.split(".")
        self.kw = kw
        self.engine = engine
        self.kind = kind
        if default is _FROM_ENGINE:
            default = ENGINE[engine]["default"]
        self.default = default
        if kind == "str" and choices is None and engine is not None:
            choices = tuple(ENGINE[engine]["choices"])
        self.choices = choices
        if lo is _FROM_ENGINE and hi is _FROM_ENGINE and engine is not None:  # the engine's bounds (options.hpp)
            o = ENGINE[engine]
            lo, hi, lo_open, hi_open = o["lo"], o["hi"], o["lo_open"], o["hi_open"]
        lo = None if lo is _FROM_ENGINE else lo
        hi = None if hi is _FROM_ENGINE else hi
        self.doc, self.lo, self.hi, self.lo_open, self.hi_open = doc, lo, hi, lo_open, hi_open
        self.optional = optional
        self.shown = shown  # how the docs show a default of None
        self.unit = ""  # set from UNITS below

    @property
    def name(self):
        return f"{self.section}.{self.key}"


def _e(name, kind, doc, engine=None, kw=None, **k):
    """A row whose default is the engine's (option ``engine``, keyword ``kw``; both default to the key)."""
    key = name.split(".")[1]
    return Param(name, kind, doc, kw=kw or key, engine=engine or key, **k)


# The default contact stiffness: kn follows the largest overlap to this target, a fraction of the
# smaller radius (docs/contact.md §6; its convergence: docs/validation.md §2.4 and §2.8).
_OVERLAP_TARGET = 2e-4

PARAMS = [
    # [model]: a preset of the values below (presets.py; TOML only, Simulation takes presets.simulation_kwargs)
    Param("model.preset", "str", "a named set of values for the keys of the other sections that the config does not "
          "give: polylub (the defaults) or lfdem (reproduces LF_DEM: docs/lfdem.md)", "polylub", choices=("polylub", "lfdem")),
    # [system]: the packing (Python side)
    Param("system.n", "int", "number of spheres", 500, lo=2, hi=2 ** 31 - 1),  # the engine numbers bodies in 32 bits
    Param("system.phi", "float", "volume fraction (the generator reaches 0.64)", 0.52, lo=0.0, hi=0.64, lo_open=True),
    Param("system.distribution", "str", "radii: bidisperse, lognormal or file", "bidisperse",
          choices=("bidisperse", "lognormal", "file")),
    Param("system.size_ratio", "float", "bidisperse: large/small radius (small radius 1)", 1.4, lo=1.0),
    Param("system.large_fraction", "float", "bidisperse: volume fraction of the large spheres among all", 0.5,
          lo=0.0, hi=1.0),
    Param("system.polydispersity", "float", "lognormal: standard deviation of ln(a) (number-mean radius 1)", 0.2,
          lo=0.0),
    Param("system.seed", "int", "seed of the packing generator (and of the perturbation)", 0, kw="seed", lo=0,
          hi=2 ** 64 - 1),
    Param("system.aspect", "list3", "box edge ratios Lx:Ly:Lz", [1.0, 1.0, 1.0], lo=0.0, lo_open=True),
    Param("system.file", "str", "distribution = 'file': start from this configuration (.gsd, .data, .xyz, LF_DEM .dat)", ""),
    # [flow]
    _e("flow.control", "str", "rate (shear_rate fixed) or stress (stress fixed)"),
    _e("flow.shear_rate", "float", "imposed shear rate (rate control; the initial guess otherwise)"),
    _e("flow.stress", "float", "target shear stress sigma_xy under stress control (units of viscosity/time)"),
    _e("flow.viscosity", "float", "solvent viscosity mu"),
    # [lubrication]
    _e("lubrication.enabled", "bool", "pair lubrication on (false: drag and contacts only)", engine="lubrication",
       kw="lubrication"),
    _e("lubrication.form", "str", "pair kernel form"),
    _e("lubrication.order", "str", "resistance order"),
    _e("lubrication.h_min", "float", "gap regularisation xi_min (dimensionless gap 2h/(a+b))"),
    _e("lubrication.h_max", "float", "lubrication cut-off gap xi_max"),
    _e("lubrication.regularization", "str", "floor: xi -> max(xi, h_min); shift: xi -> xi + h_min (LF_DEM)"),
    _e("lubrication.in_contact", "str", "lubrication of overlapping pairs: frozen at h_min, or off",
       kw="lubrication_in_contact"),
    _e("lubrication.strain_correction", "bool", "subtract the affine squeeze h n.E.n"),
    _e("lubrication.einstein", "bool", "include the one-body stresslet (20/3) pi mu a^3 E (LF_DEM omits it)"),
    # [contact]
    Param("contact.overlap", "float", "target largest overlap / smaller radius; kn follows it (default "
          f"{_OVERLAP_TARGET:g} unless kn is given; docs/contact.md §6)", None, kw="overlap", engine="overlap",
          lo=0.0, hi=0.5, lo_open=True, hi_open=True, optional=True,
          shown=f"(`{_OVERLAP_TARGET:g}` unless `contact.kn` is given)"),  # None, not 0, is "no target" here
    Param("contact.kn", "float", "fixed normal spring stiffness, units of mu a/time, instead of an overlap target "
          "(docs/engine.md §1)", None, kw="kn", engine="kn", optional=True,
          shown="(none: overlap target)"),
    Param("contact.kt", "float", "fixed tangential spring stiffness (default: kt_ratio kn); only with contact.kn",
          None, kw="kt", engine="kt", optional=True, shown="(`kt_ratio` kn)"),
    Param("contact.kt_ratio", "float", "kt / kn when kt is not given", 0.5, kw="kt_ratio", lo=0.0),
    _e("contact.scheme", "str", "contact springs: implicit (linearised over the step, the rigid limit; "
       "docs/contact.md §5) or explicit (the reference of the tests)",
       engine="contact_scheme", kw="contact_scheme"),
    _e("contact.tangential_dashpot", "float", "tangential dashpot gamma_t of sticking contacts"),
    _e("contact.set_tol", "float", "active-set tolerance on sliding loads and directions"),
    _e("contact.max_passes", "int", "solves per step for the contact active set (from half of them the set is "
       "frozen and the step halved; docs/contact.md §5)"),
    _e("contact.overlap_memory", "float", "strain memory of the overlap average of the stiffness control"),
    _e("contact.overlap_relax", "float", "strain over which kn relaxes to the overlap target"),
    _e("contact.stiffness_law", "str", "the stiffness control: overlap (polylub's, ln kn relaxed every step to the "
       "largest overlap / smaller radius) or lfdem (LF_DEM's auto_determine_knkt: kn and kt relaxed every "
       "stiffness_interval to the largest 2 delta/(a_i+a_j) and max |xi_t|, from contact.kn; docs/lfdem.md §4)"),
    _e("contact.tangential_target", "float", "stiffness_law lfdem: target of the largest tangential stretch "
       "(0: kt = kn)"),
    _e("contact.stiffness_interval", "float", "stiffness_law lfdem: strain between adjustments"),
    _e("contact.stiffness_start", "float", "stiffness_law lfdem: strain before the first adjustment"),
    _e("contact.kn_min", "float", "smallest kn of the stiffness control"),
    _e("contact.kn_max", "float", "largest kn of the stiffness control"),
    _e("contact.kt_min", "float", "stiffness_law lfdem: smallest kt"),
    _e("contact.kt_max", "float", "stiffness_law lfdem: largest kt"),
    _e("contact.friction", "float", "Coulomb sliding friction coefficient mu_s"),
    _e("contact.dashpot", "float", "normal dashpot gamma_n"),
    _e("contact.rolling", "float", "rolling friction coefficient mu_r"),
    Param("contact.kr", "float", "rolling spring stiffness (default: kt)", None, kw="kr", engine="kr",
          optional=True, shown="`kt`"),
    _e("contact.critical_load", "float", "critical load F_CL: friction only above it (shear thickening)"),
    _e("contact.critical_load_shifted", "bool", "Coulomb bound mu_s (F_n - F_CL) instead of mu_s F_n"),
    _e("contact.repulsion", "float", "electrostatic-like repulsion amplitude F_R"),
    _e("contact.debye_length", "float", "repulsion decay length lambda"),
    _e("contact.mean_radius_springs", "bool", "springs scaled by the mean radius: F_n = kn (a1+a2)/2 delta, and kt, kr "
       "alike (LF_DEM's; explicit scheme only)"),
    _e("contact.lubrication_dashpot", "bool", "LF_DEM's contact dashpots: form lfdem's blocks without their 1/xi, "
       "ln terms, times dashpot (X_A) and tangential_dashpot (Y_A, Y_B, Y_C), on the lab velocities "
       "(explicit scheme only)"),
    _e("contact.repulsion_derjaguin", "bool", "scale F_R by the reduced radius (Derjaguin)"),
    # [run]
    Param("run.strain", "float", "strain units to run", 5.0, lo=0.0, lo_open=True),
    _e("run.integrator", "str", "euler or predictor_corrector", engine="scheme", kw="integrator"),
    _e("run.max_displacement", "float", "largest non-affine displacement per step, units of step_length a_min"),
    _e("run.step_length", "float", "displacement scale of the adaptive step and of the perturbation, units of "
       "the smallest radius (LF_DEM's disp_max)"),
    _e("run.max_strain_step", "float", "largest strain per step"),
    _e("run.dt", "float", "fixed time step (0: adaptive)"),
    _e("run.tol", "float", "relative residual of the force balance (its error budget: η_r, N1, N2 within 1e-4; docs/engine.md §5)"),
    _e("run.max_iter", "int", "solver iterations per solve"),
    _e("run.threads", "int", "OpenMP threads (0: by size, one per 2,000 spheres up to all cores); results do not "
       "depend on it"),
    _e("run.skin", "float", "Verlet skin, units of the smallest radius"),
    Param("run.skip_strain", "float", "strain discarded as transient before averaging", 1.0, lo=0.0),
    Param("run.perturbation", "float", "random initial displacement, units of step_length a_min", 0.0,
          kw="perturbation",
          lo=0.0),
    # [output]
    Param("output.checkpoint_every", "float", "strain between checkpoints", 1.0, lo=0.0, lo_open=True),
    Param("output.rheology_every", "float", "strain per rheology.csv row, each the time average over its interval "
          "(0: one row per step, instantaneous)", 1e-3, lo=0.0),
    Param("output.trajectory_every", "float", "strain between trajectory frames", 0.1, lo=0.0, lo_open=True),
    Param("output.progress_every", "float", "strain between progress updates (and exact-restart points)", 0.05,
          lo=0.0, lo_open=True),
    Param("output.log_every", "float", "seconds between log lines when not on a terminal", 10.0, lo=0.0),
    Param("output.plots", "bool", "draw rheology.png at the end", True),
]

# The unit of every number (docs/engine.md §1: lengths in units of the radii a, the solvent viscosity mu, times
# in the units of 1/shear_rate; forces mu a^2/time, stiffnesses mu a/time).  Rows not listed are dimensionless
# or not numbers; tests/test_params.py checks that every float row is listed or marked "-".
UNITS = {
    "system.phi": "-", "system.size_ratio": "-", "system.large_fraction": "-", "system.polydispersity": "-",
    "system.aspect": "-",
    "flow.shear_rate": "1/time", "flow.stress": "mu/time", "flow.viscosity": "mu",
    "lubrication.h_min": "gap 2h/(a+b)", "lubrication.h_max": "gap 2h/(a+b)",
    "contact.overlap": "a_min", "contact.kn": "mu a/time", "contact.kt": "mu a/time", "contact.kt_ratio": "-",
    "contact.tangential_dashpot": "mu a", "contact.set_tol": "-", "contact.overlap_memory": "strain",
    "contact.overlap_relax": "strain", "contact.friction": "-", "contact.tangential_target": "a",
    "contact.stiffness_interval": "strain", "contact.stiffness_start": "strain", "contact.kn_min": "mu a/time",
    "contact.kn_max": "mu a/time", "contact.kt_min": "mu a/time", "contact.kt_max": "mu a/time", "contact.dashpot": "mu a", "contact.rolling": "-",
    "contact.kr": "mu a/time", "contact.critical_load": "mu a^2/time", "contact.repulsion": "mu a^2/time",
    "contact.debye_length": "a",
    "run.strain": "strain", "run.max_displacement": "step_length a_min", "run.step_length": "a_min",
    "run.max_strain_step": "strain", "run.dt": "time", "run.tol": "-", "run.skin": "a_min",
    "run.skip_strain": "strain", "run.perturbation": "step_length a_min",
    "output.checkpoint_every": "strain", "output.rheology_every": "strain", "output.trajectory_every": "strain", "output.progress_every": "strain",
    "output.log_every": "s (wall clock)",
}
for _p in PARAMS:
    _p.unit = UNITS.get(_p.name, "")

_BY_NAME = {p.name: p for p in PARAMS}
_BY_KW = {p.kw: p for p in PARAMS if p.kw}

#: the overlap target that sets kn when neither kn nor an overlap is given
DEFAULT_OVERLAP = _OVERLAP_TARGET


def row(name):
    """The row of ``section.key``."""
    return _BY_NAME[name]


def default(name):
    """The default of ``section.key``."""
    return _BY_NAME[name].default


def kw_default(kw):
    """The default of the Simulation keyword ``kw``."""
    return _BY_KW[kw].default


def choices(kw):
    """The choices of the Simulation keyword ``kw`` (an engine enum's names, or the registry's)."""
    return _BY_KW[kw].choices


def schema():
    """section -> key -> spec dict (default, kind, doc, lo, hi, lo_open, hi_open, unit, choices, optional):
    config.py's SCHEMA."""
    out = {}
    for p in PARAMS:
        d = p.default
        out.setdefault(p.section, {})[p.key] = dict(default=list(d) if isinstance(d, list) else d, kind=p.kind,
                                                     doc=p.doc, lo=p.lo, hi=p.hi, lo_open=p.lo_open,
                                                     hi_open=p.hi_open, unit=p.unit,
                                                     choices=p.choices, optional=p.optional)
    return out


def _md_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    return repr(v)


def markdown_table(section):
    """The docs/cli.md table of ``[section]`` (tools/params_doc.py writes it; tests/test_params.py checks it)."""
    rows = ["| key | `Simulation` keyword | default | unit | meaning |", "|---|---|---|---|---|"]
    for p in PARAMS:
        if p.section != section:
            continue
        shown = p.shown if p.default is None else f"`{_md_value(p.default)}`"
        doc = p.doc + (f" ({', '.join(p.choices)})" if p.choices else "")
        kw = f"`{p.kw}`" if p.kw else "–"
        unit = p.unit if p.unit and p.unit != "-" else "–"
        rows.append(f"| `{p.name}` | {kw} | {shown} | {unit} | {doc} |")
    return rows


SECTIONS = tuple(dict.fromkeys(p.section for p in PARAMS))


# ---- checks: one value against its row, and the relations between values ------------------------------

def suggest(word, options):
    """' (did you mean 'x'?)' for the closest of ``options``, or ''."""
    m = difflib.get_close_matches(str(word), list(options), n=1, cutoff=0.5)
    return f" (did you mean '{m[0]}'?)" if m else ""


def rule(p, v):
    """The side of row ``p``'s bound that ``v`` violates, in words: 'must be > 0', 'must be < 1' (the engine's
    wording, options.hpp), or '' when ``v`` is admitted."""
    if p.lo is not None and (v < p.lo or (p.lo_open and v == p.lo)):
        return f"must be {'>' if p.lo_open else '>='} {p.lo:g}"
    if p.hi is not None and (v > p.hi or (p.hi_open and v == p.hi)):
        return f"must be {'<' if p.hi_open else '<='} {p.hi:g}"
    return ""


def _scalar(value):
    item = getattr(value, "item", None)  # a NumPy scalar or 0-d array
    if item is not None and getattr(value, "ndim", 1) == 0:
        return item()
    return value


def _number(p, value, name):
    value = _scalar(value)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    if broken := rule(p, v):
        raise ValueError(f"{name}: {broken}, got {value!r}")
    return v


def check(p, value, name=None):
    """``value`` checked against row ``p`` (kind, bounds, choices) and normalised (int, float, bool, str, list).
    ValueError names ``name`` (default: the Simulation keyword, else section.key); None passes where the row
    is optional."""
    name = name or p.kw or p.name
    if value is None and p.optional:
        return None
    value = _scalar(value)
    if p.kind == "bool":
        if not isinstance(value, bool):
            raise ValueError(f"{name}: expected true or false, got {value!r}")
        return value
    if p.kind == "str":
        if not isinstance(value, str):
            raise ValueError(f"{name}: expected a string, got {value!r}")
        if p.choices and value not in p.choices:
            raise ValueError(f"{name}: unknown value {value!r}{suggest(value, p.choices)}; "
                             f"expected one of {', '.join(p.choices)}")
        return value
    if p.kind == "list3":
        if isinstance(value, str) or not hasattr(value, "__len__") or len(value) != 3:
            raise ValueError(f"{name}: expected a list of three numbers, got {value!r}")
        return [_number(p, v, name) for v in value]
    if p.kind == "int":
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise ValueError(f"{name}: expected an integer, got {value!r}")
        _number(p, value, name)
        return int(value)
    return _number(p, value, name)


def config_message(msg, aliases=None):
    """An error message of the engine or the API, whose leading names ("kn: ...", "n, box_aspect: ...") are
    Simulation keywords or ``aliases`` (name -> section.key), with those names as the TOML's section.key."""
    head, sep, rest = str(msg).partition(": ")
    names = [x.strip() for x in head.split(",")]
    if not sep or not all(x in _BY_KW or x in (aliases or {}) for x in names):
        return str(msg)
    return ", ".join((aliases or {}).get(x) or _BY_KW[x].name for x in names) + ": " + rest


def check_kw(values):
    """{keyword: value} checked row by row (``check``), naming the keywords."""
    return {kw: check(_BY_KW[kw], v) for kw, v in values.items()}


def cross_check(v, name=lambda kw: kw):
    """The relations between the values ``v`` (by Simulation keyword, each already ``check``-ed), for the TOML
    (``name`` maps a keyword to section.key) and Simulation alike.  Raises ValueError naming the key."""
    n = name
    if not v["h_min"] < v["h_max"]:
        raise ValueError(f"{n('h_min')}: must be smaller than {n('h_max')} (got {v['h_min']:g} >= {v['h_max']:g})")
    if v["order"] != "leading" and v["h_max"] > 1.0:
        raise ValueError(f"{n('h_max')}: must be <= 1 with order '{v['order']}' (ln(1/xi) changes sign at xi = 1), "
                         f"got {v['h_max']:g}")
    if err := _core.form_order_error(v["form"], v["order"]):  # the form registry's orders (forms.hpp)
        key, rest = err.split(": ", 1)
        raise ValueError(f"{n(key)}: {rest}")
    if v["control"] == "rate" and v["shear_rate"] == 0:
        raise ValueError(f"{n('shear_rate')}: must be non-zero under rate control")
    if v["control"] == "stress" and not v["stress"]:
        raise ValueError(f"{n('stress')}: control = 'stress' needs a non-zero target shear stress sigma_xy")
    for key in ("lubrication_dashpot", "mean_radius_springs"):
        if v[key] and v["contact_scheme"] != "explicit":
            raise ValueError(f"{n(key)}: LF_DEM's contact model needs {n('contact_scheme')} = 'explicit'")
    kn, kt, kr = v["kn"], v["kt"], v["kr"]
    if v["kn_min"] > v["kn_max"]:  # both laws keep kn within them (stiffness.hpp)
        raise ValueError(f"{n('kn_min')}: must be <= {n('kn_max')} (got {v['kn_min']:g} > {v['kn_max']:g})")
    if v["kt_min"] > v["kt_max"]:
        raise ValueError(f"{n('kt_min')}: must be <= {n('kt_max')} (got {v['kt_min']:g} > {v['kt_max']:g})")
    if v["stiffness_law"] == "lfdem":
        if kn is None or v["overlap"] is None:
            raise ValueError(f"{n('stiffness_law')}: 'lfdem' adjusts a given {n('kn')} to a given {n('overlap')} "
                             "(LF_DEM's kn and overlap_target); give both")
    elif kn is not None and v["overlap"] is not None:
        raise ValueError(f"{n('overlap')}: give either {n('kn')} (a fixed stiffness) or {n('overlap')} (kn set by "
                         "the overlap target), not both")
    if kn is None and kt is not None:
        raise ValueError(f"{n('kt')}: with an overlap target kt follows kn; set {n('kt_ratio')} instead")
    if kn is None and kr is not None:
        raise ValueError(f"{n('kr')}: with an overlap target kr follows kn (kr = kt)")
    kt_zero = kt == 0 or (kt is None and v["kt_ratio"] == 0)
    if v["friction"] > 0 and kt_zero:
        raise ValueError(f"{n('kt')}: must be > 0 when {n('friction')} > 0 (the Coulomb law acts on a tangential "
                         "spring)")
    if v["rolling"] > 0 and (kr == 0 or (kr is None and kt_zero)):
        raise ValueError(f"{n('kr')}: must be > 0 when {n('rolling')} > 0")
