"""The parameters of a run: one registry of name, type, default, bounds and doc.

Every user-facing parameter has one row here, with its TOML key
(``section.key``), its keyword of :class:`polylub.Simulation` and, where the
engine takes it, the engine option it maps to.  The defaults of the engine's
options are not written here: they are read from the engine itself
(``_core.engine_options()``, src/engine/options.hpp over the C++ structs), so
that the C++ structs are their one home; so are the names of the choices of
every enum.  The rows without an engine option (the packing, the run length,
the outputs, the Python-side conventions such as ``kt_ratio``) hold their
default here.  The TOML schema (config.py), the keyword defaults of
``Simulation``, ``polylub config`` and the tables of docs/cli.md derive from
this registry (tests/test_params.py checks the tables).
"""

from __future__ import annotations

from . import _core

__all__ = ["ENGINE", "PARAMS", "SECTIONS", "Param", "choices", "default", "kw_default", "markdown_table", "schema"]

#: the engine's options by name: dict(name, kind, default, choices)
ENGINE = {o["name"]: o for o in _core.engine_options()}

_FROM_ENGINE = object()


class Param:
    """One parameter: TOML ``section.key``, Simulation keyword ``kw`` (None: TOML only), engine option
    ``engine`` (None: Python only), kind (int, float, bool, str, list3), default, bounds and doc."""

    __slots__ = ("section", "key", "kw", "engine", "kind", "default", "doc", "lo", "hi", "lo_open", "choices",
                 "optional", "shown")

    def __init__(self, name, kind, doc, default=_FROM_ENGINE, *, kw=None, engine=None, lo=None, hi=None,
                 lo_open=False, choices=None, optional=False, shown=None):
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
        self.doc, self.lo, self.hi, self.lo_open, self.optional = doc, lo, hi, lo_open, optional
        self.shown = shown  # how the docs show a default of None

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
    # [system]: the packing (Python side)
    Param("system.n", "int", "number of spheres", 500, lo=2),
    Param("system.phi", "float", "volume fraction (the generator reaches 0.64)", 0.52, lo=0.0, hi=0.64, lo_open=True),
    Param("system.distribution", "str", "radii: bidisperse, lognormal or file", "bidisperse",
          choices=("bidisperse", "lognormal", "file")),
    Param("system.size_ratio", "float", "bidisperse: large/small radius (small radius 1)", 1.4, lo=1.0),
    Param("system.large_fraction", "float", "bidisperse: volume fraction of the large spheres among all", 0.5,
          lo=0.0, hi=1.0),
    Param("system.polydispersity", "float", "lognormal: standard deviation of ln(a) (number-mean radius 1)", 0.2,
          lo=0.0, lo_open=True),
    Param("system.seed", "int", "seed of the packing generator (and of the perturbation)", 0, kw="seed", lo=0),
    Param("system.aspect", "list3", "box edge ratios Lx:Ly:Lz", [1.0, 1.0, 1.0], lo=0.0, lo_open=True),
    Param("system.file", "str", "distribution = 'file': start from this configuration (.gsd, .data, .xyz)", ""),
    # [flow]
    _e("flow.control", "str", "rate (shear_rate fixed) or stress (stress fixed)"),
    _e("flow.shear_rate", "float", "imposed shear rate (rate control; the initial guess otherwise)"),
    _e("flow.stress", "float", "target shear stress sigma_xy under stress control (units of viscosity/time)"),
    _e("flow.viscosity", "float", "solvent viscosity mu", lo=0.0, lo_open=True),
    # [lubrication]
    _e("lubrication.enabled", "bool", "pair lubrication on (false: drag and contacts only)", engine="lubrication",
       kw="lubrication"),
    _e("lubrication.form", "str", "pair kernel form"),
    _e("lubrication.order", "str", "resistance order"),
    _e("lubrication.h_min", "float", "gap regularisation xi_min (dimensionless gap 2h/(a+b))", lo=0.0, lo_open=True),
    _e("lubrication.h_max", "float", "lubrication cut-off gap xi_max", lo=0.0, lo_open=True),
    _e("lubrication.regularization", "str", "floor: xi -> max(xi, h_min); shift: xi -> xi + h_min (LF_DEM)"),
    _e("lubrication.in_contact", "str", "lubrication of overlapping pairs: frozen at h_min, or off",
       kw="lubrication_in_contact"),
    _e("lubrication.strain_correction", "bool", "subtract the affine squeeze h n.E.n"),
    _e("lubrication.einstein", "bool", "include the one-body stresslet (20/3) pi mu a^3 E (LF_DEM omits it)"),
    # [contact]
    Param("contact.overlap", "float", "target largest overlap / smaller radius; kn follows it (default "
          f"{_OVERLAP_TARGET:g} unless kn is given; docs/contact.md §6)", None, kw="overlap", engine="overlap",
          lo=0.0, hi=0.5, lo_open=True, optional=True, shown=f"(`{_OVERLAP_TARGET:g}` unless `contact.kn` is given)"),
    Param("contact.kn", "float", "fixed normal spring stiffness, units of mu a/time, instead of an overlap target "
          "(docs/engine.md §1)", None, kw="kn", engine="kn", lo=0.0, lo_open=True, optional=True,
          shown="(none: overlap target)"),
    Param("contact.kt", "float", "fixed tangential spring stiffness (default: kt_ratio kn); only with contact.kn",
          None, kw="kt", engine="kt", lo=0.0, optional=True, shown="(`kt_ratio` kn)"),
    Param("contact.kt_ratio", "float", "kt / kn when kt is not given", 0.5, kw="kt_ratio", lo=0.0),
    _e("contact.scheme", "str", "contact springs: implicit (linearised over the step, the rigid limit; "
       "docs/contact.md §5) or explicit (the reference of the tests)",
       engine="contact_scheme", kw="contact_scheme"),
    _e("contact.tangential_dashpot", "float", "tangential dashpot gamma_t of sticking contacts", lo=0.0),
    _e("contact.set_tol", "float", "active-set tolerance on sliding loads and directions", lo=0.0, hi=1.0,
       lo_open=True),
    _e("contact.max_passes", "int", "solves per step for the contact active set (from half of them the set is "
       "frozen and the step halved; docs/contact.md §5)", lo=2),
    _e("contact.overlap_memory", "float", "strain memory of the overlap average of the stiffness control", lo=0.0,
       lo_open=True),
    _e("contact.overlap_relax", "float", "strain over which kn relaxes to the overlap target", lo=0.0,
       lo_open=True),
    _e("contact.friction", "float", "Coulomb sliding friction coefficient mu_s", lo=0.0),
    _e("contact.dashpot", "float", "normal dashpot gamma_n", lo=0.0),
    _e("contact.rolling", "float", "rolling friction coefficient mu_r", lo=0.0),
    Param("contact.kr", "float", "rolling spring stiffness (default: kt)", None, kw="kr", engine="kr", lo=0.0,
          optional=True, shown="`kt`"),
    _e("contact.critical_load", "float", "critical load F_CL: friction only above it (shear thickening)", lo=0.0),
    _e("contact.critical_load_shifted", "bool", "Coulomb bound mu_s (F_n - F_CL) instead of mu_s F_n"),
    _e("contact.repulsion", "float", "electrostatic-like repulsion amplitude F_R", lo=0.0),
    _e("contact.debye_length", "float", "repulsion decay length lambda", lo=0.0, lo_open=True),
    _e("contact.repulsion_derjaguin", "bool", "scale F_R by the reduced radius (Derjaguin)"),
    # [run]
    Param("run.strain", "float", "strain units to run", 5.0, lo=0.0, lo_open=True),
    _e("run.integrator", "str", "euler or predictor_corrector", engine="scheme", kw="integrator"),
    _e("run.max_displacement", "float", "largest non-affine displacement per step, units of step_length a_min",
       lo=0.0, lo_open=True),
    _e("run.step_length", "float", "displacement scale of the adaptive step and of the perturbation, units of "
       "the smallest radius (LF_DEM's disp_max)", lo=0.0, lo_open=True),
    _e("run.max_strain_step", "float", "largest strain per step", lo=0.0, lo_open=True),
    _e("run.dt", "float", "fixed time step (0: adaptive)", lo=0.0),
    _e("run.tol", "float", "relative residual of the force balance (converged: docs/engine.md §5)", lo=0.0, hi=1.0,
       lo_open=True),
    _e("run.max_iter", "int", "solver iterations per solve", lo=1),
    _e("run.threads", "int", "OpenMP threads (0: all); results do not depend on it", lo=0),
    _e("run.skin", "float", "Verlet skin, units of the smallest radius", lo=0.0, lo_open=True),
    Param("run.skip_strain", "float", "strain discarded as transient before averaging", 1.0, lo=0.0),
    Param("run.perturbation", "float", "random initial displacement, units of step_length a_min", 0.0,
          kw="perturbation",
          lo=0.0),
    # [output]
    Param("output.checkpoint_every", "float", "strain between checkpoints", 1.0, lo=0.0, lo_open=True),
    Param("output.trajectory_every", "float", "strain between trajectory frames", 0.1, lo=0.0, lo_open=True),
    Param("output.progress_every", "float", "strain between progress updates (and exact-restart points)", 0.05,
          lo=0.0, lo_open=True),
    Param("output.log_every", "float", "seconds between log lines when not on a terminal", 10.0, lo=0.0),
    Param("output.plots", "bool", "draw rheology.png at the end", True),
]

_BY_NAME = {p.name: p for p in PARAMS}
_BY_KW = {p.kw: p for p in PARAMS if p.kw}

#: the overlap target that sets kn when neither kn nor an overlap is given
DEFAULT_OVERLAP = _OVERLAP_TARGET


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
    """section -> key -> spec dict (default, kind, doc, lo, hi, lo_open, choices, optional): config.py's SCHEMA."""
    out = {}
    for p in PARAMS:
        d = p.default
        out.setdefault(p.section, {})[p.key] = dict(default=list(d) if isinstance(d, list) else d, kind=p.kind,
                                                     doc=p.doc, lo=p.lo, hi=p.hi, lo_open=p.lo_open,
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
    rows = ["| key | `Simulation` keyword | default | meaning |", "|---|---|---|---|"]
    for p in PARAMS:
        if p.section != section:
            continue
        shown = p.shown if p.default is None else f"`{_md_value(p.default)}`"
        doc = p.doc + (f" ({', '.join(p.choices)})" if p.choices else "")
        kw = f"`{p.kw}`" if p.kw else "–"
        rows.append(f"| `{p.name}` | {kw} | {shown} | {doc} |")
    return rows


SECTIONS = tuple(dict.fromkeys(p.section for p in PARAMS))
