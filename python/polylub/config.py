"""Run configurations: the TOML schema of ``polylub run``, its defaults and checks.

A config has the sections ``[model]``, ``[system]``, ``[flow]``, ``[lubrication]``,
``[contact]``, ``[run]`` and ``[output]``; every key has a default (the
``SCHEMA`` below, printed by ``polylub run --show-config``, documented in
docs/cli.md).  ``load_config`` reads a file, applies ``--set key=value``
overrides and returns the fully resolved config: a dict of sections.  ``[model] preset``
(presets.py) sets the keys the user did not give.  Every
problem raises :class:`ConfigError` with a one-line message that names the
key (with a did-you-mean suggestion for an unknown key) or the file.
"""

from __future__ import annotations

import difflib
import os
import sys

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from . import params, presets
from .params import PARAMS, schema

__all__ = ["ConfigError", "SCHEMA", "load_config", "resolve", "parse_override", "simulation_kwargs", "dump_toml",
           "with_new_keys"]


class ConfigError(ValueError):
    """A bad config, override, file or checkpoint: the CLI prints it on one line and exits with 2."""


# section -> key -> spec (kind: int, float, bool, str, list3), from the registry of params.py, the one
# home of every key's type, default, bounds and doc.
SCHEMA = schema()


_suggest = params.suggest


def _check_value(section, key, value):
    """One value against its registry row (params.check), as a ConfigError naming section.key."""
    try:
        return params.check(params.row(f"{section}.{key}"), value, f"{section}.{key}")
    except ValueError as e:
        raise ConfigError(str(e)) from None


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
    raw = dict(raw)
    cfg["protocol"] = None
    if "protocol" in raw:  # [[protocol]] segments (protocol.py)
        from .protocol import ProtocolError, parse
        try:
            cfg["protocol"] = parse(raw.pop("protocol"))
        except ProtocolError as e:
            raise ConfigError(str(e)) from None
    items = []
    for section, table in raw.items():
        if section not in SCHEMA:
            raise ConfigError(f"{source}: unknown section [{section}]{_suggest(section, SCHEMA)}")
        if not isinstance(table, dict):
            raise ConfigError(f"{source}: [{section}] must be a table")
        items += [(section, k, v) for k, v in table.items()]
    items += list(overrides)
    for section, key, value in items:
        if section == "protocol":
            raise ConfigError(f"protocol.{key}: protocol segments are set as [[protocol]] tables in the config file")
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
    _apply_preset(cfg, {f"{s}.{k}" for s, k, _ in items})
    _cross_checks(cfg)
    return cfg


def _apply_preset(cfg, given):
    """The values of ``model.preset`` (presets.py) for the keys the user did not give (``given``: section.key)."""
    name = cfg["model"]["preset"]
    if name == "polylub":
        return
    fl = cfg["flow"]
    named = {k: cfg[k.split(".")[0]][k.split(".")[1]] for k in given}
    rate = fl["shear_rate"] if fl["control"] == "rate" else None
    try:
        vals = presets.preset_values(name, rate, fl["viscosity"], named)
    except ValueError as e:
        raise ConfigError(str(e)) from None
    for k, v in vals.items():
        section, key = k.split(".")
        cfg[section][key] = _check_value(section, key, v)


def _cross_checks(cfg):
    """The relations between values: the registry's (params.cross_check, shared with Simulation), then the
    packing's."""
    try:
        params.cross_check({p.kw: cfg[p.section][p.key] for p in PARAMS if p.kw}, name=lambda kw: _KW_NAME[kw])
    except ValueError as e:
        raise ConfigError(str(e)) from None
    sysc = cfg["system"]
    if sysc["distribution"] == "file" and not sysc["file"]:
        raise ConfigError("system.file: distribution = 'file' needs a configuration file")
    if sysc["distribution"] != "file" and sysc["file"]:
        raise ConfigError("system.file: set system.distribution = 'file' to start from a file")


_KW_NAME = {p.kw: p.name for p in PARAMS if p.kw}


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


def with_new_keys(cfg: dict) -> dict:
    """A resolved config of an older polylub (a checkpoint's) with the keys added since at their defaults, the
    values that reproduce what that version ran."""
    out = {s: dict(t) if isinstance(t, dict) else t for s, t in cfg.items()}
    for section, keys in SCHEMA.items():
        table = out.setdefault(section, {})
        for key, spec in keys.items():
            if key not in table:
                d = spec["default"]
                table[key] = list(d) if isinstance(d, list) else d
    out.setdefault("protocol", None)
    return out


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
            unit = f" [{spec['unit']}]" if spec["unit"] not in ("", "-") else ""
            out.append(f"{line:<40} # {spec['doc']}{unit}" if comments else line)
        out.append("")
    for seg in cfg.get("protocol") or []:  # [[protocol]] segments (protocol.py)
        out.append("[[protocol]]")
        out += [f"{k} = {_toml_value(v)}" for k, v in seg.items()]
        out.append("")
    return "\n".join(out)
