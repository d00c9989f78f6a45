"""Run configurations: the TOML schema of ``polylub run``, its defaults and checks.

A config has the sections ``[system]``, ``[flow]``, ``[lubrication]``,
``[contact]``, ``[run]`` and ``[output]``; every key has a default (the
``SCHEMA`` below, printed by ``polylub run --show-config``, documented in
docs/cli.md).  ``load_config`` reads a file, applies ``--set key=value``
overrides and returns the fully resolved config: a dict of sections.  Every
problem raises :class:`ConfigError` with a one-line message that names the
key (with a did-you-mean suggestion for an unknown key) or the file.
"""

from __future__ import annotations

import difflib
import math
import os
import sys

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from .simulation import DEFAULT_TOL

__all__ = ["ConfigError", "SCHEMA", "load_config", "resolve", "parse_override", "simulation_kwargs", "dump_toml"]


class ConfigError(ValueError):
    """A bad config, override, file or checkpoint: the CLI prints it on one line and exits with 2."""


_INF = math.inf
_ANY = None


def _k(default, kind, doc, lo=None, hi=None, lo_open=False, choices=None, optional=False):
    return dict(default=default, kind=kind, doc=doc, lo=lo, hi=hi, lo_open=lo_open, choices=choices,
                optional=optional)


# section -> key -> spec.  kind: int, float, bool, str, list3 (three floats).
SCHEMA = {
    "system": {
        "n": _k(500, "int", "number of spheres", lo=2),
        "phi": _k(0.52, "float", "volume fraction (the generator reaches 0.64)", lo=0.0, hi=0.64, lo_open=True),
        "distribution": _k("bidisperse", "str", "radii: bidisperse, lognormal or file",
                           choices=("bidisperse", "lognormal", "file")),
        "size_ratio": _k(1.4, "float", "bidisperse: large/small radius (small radius 1)", lo=1.0),
        "large_fraction": _k(0.5, "float", "bidisperse: volume fraction of the large spheres among all",
                             lo=0.0, hi=1.0),
        "polydispersity": _k(0.2, "float", "lognormal: standard deviation of ln(a) (number-mean radius 1)",
                             lo=0.0, lo_open=True),
        "seed": _k(0, "int", "seed of the packing generator", lo=0),
        "aspect": _k([1.0, 1.0, 1.0], "list3", "box edge ratios Lx:Ly:Lz", lo=0.0, lo_open=True),
        "file": _k("", "str", "distribution = 'file': start from this configuration (.gsd, .data, .xyz)"),
    },
    "flow": {
        "control": _k("rate", "str", "rate (shear_rate fixed) or stress (stress fixed)", choices=("rate", "stress")),
        "shear_rate": _k(1.0, "float", "imposed shear rate (rate control; the initial guess otherwise)"),
        "stress": _k(0.0, "float", "target shear stress sigma_xy under stress control (units of viscosity/time)"),
        "viscosity": _k(1.0, "float", "solvent viscosity mu", lo=0.0, lo_open=True),
    },
    "lubrication": {
        "enabled": _k(True, "bool", "pair lubrication on (false: drag and contacts only)"),
        "form": _k("simplified", "str", "pair kernel form",
                   choices=("simplified", "full", "ball_melrose", "lammps_poly")),
        "order": _k("log", "str", "resistance order", choices=("leading", "log", "full")),
        "h_min": _k(1e-3, "float", "gap regularisation xi_min (dimensionless gap 2h/(a+b))", lo=0.0, lo_open=True),
        "h_max": _k(0.5, "float", "lubrication cut-off gap xi_max", lo=0.0, lo_open=True),
        "regularization": _k("floor", "str", "floor: xi -> max(xi, h_min); shift: xi -> xi + h_min (LF_DEM)",
                             choices=("floor", "shift")),
        "in_contact": _k("frozen", "str", "lubrication of overlapping pairs: frozen at h_min, or off",
                         choices=("frozen", "off")),
        "strain_correction": _k(False, "bool", "subtract the affine squeeze h n.E.n"),
        "einstein": _k(True, "bool", "include the one-body stresslet (20/3) pi mu a^3 E (LF_DEM omits it)"),
    },
    "contact": {
        "overlap": _k(None, "float", "target largest overlap / smaller radius; kn follows it (default 1e-3 "
                      "unless kn is given; docs/contact.md §6)", lo=0.0, hi=0.5, lo_open=True, optional=True),
        "kn": _k(None, "float", "fixed normal spring stiffness, units of mu a/time, instead of an overlap "
                 "target (docs/engine.md §1)", lo=0.0, lo_open=True, optional=True),
        "kt": _k(None, "float", "fixed tangential spring stiffness (default: kt_ratio kn)", lo=0.0, optional=True),
        "kt_ratio": _k(0.5, "float", "kt / kn when kt is not given", lo=0.0),
        "scheme": _k("implicit", "str", "contact springs: implicit (rigid limit) or explicit (reference)",
                     choices=("implicit", "explicit")),
        "tangential_dashpot": _k(0.0, "float", "tangential dashpot gamma_t of sticking contacts", lo=0.0),
        "set_tol": _k(1e-2, "float", "active-set tolerance on sliding loads and directions", lo=0.0, hi=1.0,
                      lo_open=True),
        "max_passes": _k(24, "int", "solves per step for the contact active set", lo=2),
        "overlap_memory": _k(0.02, "float", "strain memory of the overlap average", lo=0.0, lo_open=True),
        "overlap_relax": _k(0.1, "float", "strain over which kn relaxes to the overlap target", lo=0.0,
                            lo_open=True),
        "friction": _k(0.0, "float", "Coulomb sliding friction coefficient mu_s", lo=0.0),
        "dashpot": _k(0.0, "float", "normal dashpot gamma_n", lo=0.0),
        "rolling": _k(0.0, "float", "rolling friction coefficient mu_r", lo=0.0),
        "kr": _k(None, "float", "rolling spring stiffness (default: kt)", lo=0.0, optional=True),
        "critical_load": _k(0.0, "float", "critical load F_CL: friction only above it (shear thickening)", lo=0.0),
        "critical_load_shifted": _k(False, "bool", "Coulomb bound mu_s (F_n - F_CL) instead of mu_s F_n"),
        "repulsion": _k(0.0, "float", "electrostatic-like repulsion amplitude F_R", lo=0.0),
        "debye_length": _k(0.02, "float", "repulsion decay length lambda", lo=0.0, lo_open=True),
        "repulsion_derjaguin": _k(False, "bool", "scale F_R by the reduced radius (Derjaguin)"),
    },
    "run": {
        "strain": _k(5.0, "float", "strain units to run", lo=0.0, lo_open=True),
        "integrator": _k("euler", "str", "euler or predictor_corrector", choices=("euler", "predictor_corrector")),
        "max_displacement": _k(1.0, "float", "largest non-affine displacement per step, units of h_min a_min",
                               lo=0.0, lo_open=True),
        "max_strain_step": _k(0.01, "float", "largest strain per step", lo=0.0, lo_open=True),
        "dt": _k(0.0, "float", "fixed time step (0: adaptive)", lo=0.0),
        "tol": _k(DEFAULT_TOL, "float", "relative residual of the force balance", lo=0.0, hi=1.0, lo_open=True),
        "max_iter": _k(5000, "int", "solver iterations per solve", lo=1),
        "threads": _k(0, "int", "OpenMP threads (0: all); results do not depend on it", lo=0),
        "skin": _k(0.2, "float", "Verlet skin, units of the smallest radius", lo=0.0, lo_open=True),
        "skip_strain": _k(1.0, "float", "strain discarded as transient before averaging", lo=0.0),
        "perturbation": _k(0.0, "float", "random initial displacement, units of h_min a_min", lo=0.0),
    },
    "output": {
        "checkpoint_every": _k(1.0, "float", "strain between checkpoints", lo=0.0, lo_open=True),
        "trajectory_every": _k(0.1, "float", "strain between trajectory frames", lo=0.0, lo_open=True),
        "progress_every": _k(0.05, "float", "strain between progress updates (and exact-restart points)",
                             lo=0.0, lo_open=True),
        "log_every": _k(10.0, "float", "seconds between log lines when not on a terminal", lo=0.0),
        "plots": _k(True, "bool", "draw rheology.png at the end"),
    },
}


def _suggest(word, options):
    m = difflib.get_close_matches(word, list(options), n=1, cutoff=0.5)
    return f" (did you mean '{m[0]}'?)" if m else ""


def _check_value(section, key, value):
    spec = SCHEMA[section][key]
    name = f"{section}.{key}"
    kind = spec["kind"]
    if value is None and spec["optional"]:
        return None
    if kind == "bool":
        if not isinstance(value, bool):
            raise ConfigError(f"{name}: expected true or false, got {value!r}")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise ConfigError(f"{name}: expected a string, got {value!r}")
        if spec["choices"] and value not in spec["choices"]:
            raise ConfigError(f"{name}: unknown value {value!r}{_suggest(value, spec['choices'])}; "
                              f"expected one of {', '.join(spec['choices'])}")
        return value
    if kind == "list3":
        if not isinstance(value, (list, tuple)) or len(value) != 3:
            raise ConfigError(f"{name}: expected a list of three numbers, got {value!r}")
        return [_number(name, v, spec) for v in value]
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise ConfigError(f"{name}: expected an integer, got {value!r}")
        return int(_number(name, value, spec))
    return _number(name, value, spec)


def _number(name, value, spec):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{name}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(f"{name}: must be finite, got {value!r}")
    lo, hi = spec["lo"], spec["hi"]
    if lo is not None and (v < lo or (spec["lo_open"] and v == lo)):
        raise ConfigError(f"{name}: must be {'>' if spec['lo_open'] else '>='} {lo:g}, got {value!r}")
    if hi is not None and v > hi:
        raise ConfigError(f"{name}: must be <= {hi:g}, got {value!r}")
    return int(value) if spec["kind"] == "int" else v


def parse_override(text):
    """'section.key=value' -> (section, key, value); the value is parsed as TOML (bare words are strings)."""
    if "=" not in text:
        raise ConfigError(f"--set {text}: expected section.key=value")
    path, raw = text.split("=", 1)
    path = path.strip()
    if path.count(".") != 1:
        raise ConfigError(f"--set {text}: the key must be section.key (e.g. system.phi)")
    section, key = path.split(".")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return section, key, value


def resolve(raw: dict, overrides=(), source="config") -> dict:
    """The full config: defaults, then ``raw`` (a parsed TOML dict), then the overrides."""
    cfg = {s: {k: (list(v["default"]) if isinstance(v["default"], list) else v["default"]) for k, v in keys.items()}
           for s, keys in SCHEMA.items()}
    items = []
    for section, table in raw.items():
        if section not in SCHEMA:
            raise ConfigError(f"{source}: unknown section [{section}]{_suggest(section, SCHEMA)}")
        if not isinstance(table, dict):
            raise ConfigError(f"{source}: [{section}] must be a table")
        items += [(section, k, v) for k, v in table.items()]
    items += list(overrides)
    for section, key, value in items:
        if section not in SCHEMA:
            raise ConfigError(f"unknown section '{section}' in key {section}.{key}{_suggest(section, SCHEMA)}")
        if key not in SCHEMA[section]:
            all_keys = [f"{s}.{k}" for s in SCHEMA for k in SCHEMA[s]]
            hint = _suggest(key, SCHEMA[section])
            if not hint:
                m = difflib.get_close_matches(f"{section}.{key}", all_keys, n=1, cutoff=0.6)
                hint = f" (did you mean '{m[0]}'?)" if m else ""
            raise ConfigError(f"{section}.{key}: unknown key{hint}")
        cfg[section][key] = _check_value(section, key, value)
    _cross_checks(cfg)
    return cfg


def _cross_checks(cfg):
    lub, flow, sysc = cfg["lubrication"], cfg["flow"], cfg["system"]
    if not lub["h_min"] < lub["h_max"]:
        raise ConfigError(f"lubrication.h_min: must be smaller than lubrication.h_max "
                          f"({lub['h_min']:g} >= {lub['h_max']:g})")
    if lub["order"] != "leading" and lub["h_max"] > 1.0:
        raise ConfigError(f"lubrication.h_max: must be <= 1 with order '{lub['order']}', got {lub['h_max']:g}")
    if lub["form"] == "lammps_poly" and lub["order"] == "full":
        raise ConfigError("lubrication.order: form 'lammps_poly' has only the orders 'leading' and 'log'")
    if flow["control"] == "rate" and flow["shear_rate"] == 0:
        raise ConfigError("flow.shear_rate: must be non-zero under rate control")
    if flow["control"] == "stress" and flow["stress"] == 0:
        raise ConfigError("flow.stress: control = 'stress' needs a non-zero target stress")
    c = cfg["contact"]
    if c["kn"] is not None and c["overlap"] is not None:
        raise ConfigError("contact.overlap: give either contact.kn (a fixed stiffness) or contact.overlap "
                          "(kn set by the overlap target), not both")
    if c["overlap"] is not None and not c["overlap"] < 0.5:
        raise ConfigError(f"contact.overlap: must be < 0.5 (a fraction of the smaller radius), got {c['overlap']:g}")
    if c["kn"] is None and c["kt"] is not None:
        raise ConfigError("contact.kt: with an overlap target kt follows kn; set contact.kt_ratio instead")
    if c["kn"] is None and c["kr"] is not None:
        raise ConfigError("contact.kr: with an overlap target kr follows kn (kr = kt)")
    if c["friction"] > 0 and (c["kt"] == 0 or (c["kt"] is None and c["kt_ratio"] == 0)):
        raise ConfigError("contact.kt: must be > 0 when contact.friction > 0")
    if sysc["distribution"] == "file" and not sysc["file"]:
        raise ConfigError("system.file: distribution = 'file' needs a configuration file")
    if sysc["distribution"] != "file" and sysc["file"]:
        raise ConfigError("system.file: set system.distribution = 'file' to start from a file")


def load_config(path, overrides=()) -> dict:
    """Reads a TOML config and applies ``overrides`` ('section.key=value' strings)."""
    try:
        with open(path, "rb") as f:
            raw = tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except OSError as e:
        raise ConfigError(f"{path}: cannot read ({e.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise ConfigError(f"{path}: not valid TOML ({e})") from None
    cfg = resolve(raw, [parse_override(o) for o in overrides], source=str(path))
    f = cfg["system"]["file"]
    if f and not os.path.isabs(f):  # relative to the config file
        cfg["system"]["file"] = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), f))
    return cfg


def simulation_kwargs(cfg: dict) -> dict:
    """Keyword arguments of :class:`polylub.Simulation` for a resolved config."""
    lub, c, r, flow = cfg["lubrication"], cfg["contact"], cfg["run"], cfg["flow"]
    return dict(
        shear_rate=flow["shear_rate"], friction=c["friction"], kn=c["kn"], kt=c["kt"], h_min=lub["h_min"],
        h_max=lub["h_max"], form=lub["form"], order=lub["order"], regularization=lub["regularization"],
        einstein=lub["einstein"], control=flow["control"],
        stress=flow["stress"] if flow["control"] == "stress" else None, seed=cfg["system"]["seed"],
        viscosity=flow["viscosity"], dashpot=c["dashpot"], rolling=c["rolling"], kr=c["kr"],
        critical_load=c["critical_load"], critical_load_shifted=c["critical_load_shifted"],
        repulsion=c["repulsion"], debye_length=c["debye_length"], repulsion_derjaguin=c["repulsion_derjaguin"],
        lubrication=lub["enabled"], lubrication_in_contact=lub["in_contact"],
        strain_correction=lub["strain_correction"], integrator=r["integrator"], dt=r["dt"] or None,
        max_displacement=r["max_displacement"], max_strain_step=r["max_strain_step"], tol=r["tol"],
        max_iter=r["max_iter"], threads=r["threads"], skin=r["skin"], perturbation=r["perturbation"],
        overlap=c["overlap"], kt_ratio=c["kt_ratio"], contact_scheme=c["scheme"],
        tangential_dashpot=c["tangential_dashpot"], set_tol=c["set_tol"], max_passes=c["max_passes"],
        overlap_memory=c["overlap_memory"], overlap_relax=c["overlap_relax"])


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(v)


def dump_toml(cfg: dict, comments=True) -> str:
    """The config as TOML text (optional keys left at None are omitted), with the key docs as comments."""
    out = []
    for section, keys in SCHEMA.items():
        out.append(f"[{section}]")
        for key, spec in keys.items():
            v = cfg[section][key]
            line = f"{key} = {_toml_value(v)}" if v is not None else f"# {key} = (default)"
            out.append(f"{line:<40} # {spec['doc']}" if comments else line)
        out.append("")
    return "\n".join(out)
