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

from . import _core
from .params import PARAMS, schema

__all__ = ["ConfigError", "SCHEMA", "load_config", "resolve", "parse_override", "simulation_kwargs", "dump_toml"]


class ConfigError(ValueError):
    """A bad config, override, file or checkpoint: the CLI prints it on one line and exits with 2."""


# section -> key -> spec (kind: int, float, bool, str, list3), from the registry of params.py, the one
# home of every key's type, default, bounds and doc.
SCHEMA = schema()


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
    if err := _core.form_order_error(lub["form"], lub["order"]):  # the registry's orders (forms.hpp)
        raise ConfigError("lubrication." + err)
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
    """Keyword arguments of :class:`polylub.Simulation` for a resolved config (the registry's keywords)."""
    kw = {p.kw: cfg[p.section][p.key] for p in PARAMS if p.kw}
    if kw["control"] != "stress":
        kw["stress"] = None
    kw["dt"] = kw["dt"] or None
    return kw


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
