"""A team spec's fields from YAML: types read from the spec dataclass, ranges and choices from rules.

A team kind's spec is a dataclass (see :data:`tpot.league.kinds.TEAM_KINDS`); its fields' annotations say
what YAML value each takes, so a new kind is read without changes here. Ranges, choices and checks that
span fields are *rules* (:class:`KindRules`, a column of that table); a kind without rules still gets its
types checked, and its spec's ``check()`` reports at validation whatever its runtime would refuse (see
:mod:`tpot.league.config`).
"""

from __future__ import annotations

import dataclasses
import types
import typing
from dataclasses import dataclass, field
from typing import Any, Callable, Literal, Union

from ..numbers import NumberError, is_number, number, shown
from .yamlio import ConfigError, Loc, YDict, YList, suggest

NoneType = type(None)


@dataclass
class Context:
    """What rules may need beyond the value: the pitch (half length and width, m), and how a team's YAML body
    is checked (``build_team(name, body, source, where, ctx, inputs)``, set by :mod:`tpot.league.config`), for
    rules that check a team nested in another, such as the spec a frozen table carries."""

    half_length_m: float = 52.5
    half_width_m: float = 34.0
    build_team: Callable | None = None


Rule = Callable[[Any, str, Loc, Context, Any], None]   # (value, where, loc, context, the raw YAML value)
SpecCheck = Callable[[Any, YDict, str, Context], None]   # (spec, its YAML body, where, context)


@dataclass
class KindRules:
    fields: dict[str, Rule] = field(default_factory=dict)
    checks: list[SpecCheck] = field(default_factory=list)
    hidden: set[str] = field(default_factory=set)          # fields a YAML file may not set


def settable_fields(spec_class: type, fixed: dict, hidden=frozenset()) -> dict[str, dataclasses.Field]:
    """The fields a YAML team may set: all but `name`, the kind's fixed ones and the hidden ones."""
    return {f.name: f for f in dataclasses.fields(spec_class)
            if f.name != "name" and f.name not in fixed and f.name not in hidden and f.init}


def required(f: dataclasses.Field) -> bool:
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


# ---- values as errors show them ------------------------------------------------------------------

got = shown       # values as errors show them: tpot.numbers, for every number read from outside


def describe(tp) -> str:
    """A type as a YAML value, in words."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (Union, types.UnionType):
        rest = [a for a in args if a is not NoneType]
        text = " or ".join(describe(a) for a in rest)
        return text + " or null" if NoneType in args else text
    if tp is bool:
        return "true or false"
    if tp is int:
        return "an integer"
    if tp is float:
        return "a number"
    if tp is str:
        return "a string"
    if origin is Literal:
        return "one of " + ", ".join(str(a) for a in args)
    if tp is tuple or tp is list:
        return "a list"
    if origin in (tuple, list):
        if len(args) == 2 and args[1] is Ellipsis:
            inner = args[0]
            if typing.get_origin(inner) is tuple and typing.get_args(inner)[:1] == (str,):
                return "a mapping of names to numbers"
            return f"a list of {_plural(inner)}"
        return "a list [" + ", ".join(_bare(a) for a in args) + "]"
    if origin in (dict, typing.Mapping) or tp is dict:
        return "a mapping"
    return f"a {getattr(tp, '__name__', str(tp))}"


def _bare(tp) -> str:
    return {int: "integer", float: "number", str: "string", bool: "true/false"}.get(tp, describe(tp))


def _plural(tp) -> str:
    if typing.get_origin(tp) is tuple:
        args = typing.get_args(tp)
        if args and args[-1] is not Ellipsis:
            return "[" + ", ".join(_bare(a) for a in args) + "] lists"
    return {int: "integers", float: "numbers", str: "strings", bool: "true/false values"}.get(tp, describe(tp))


# ---- coercion: YAML value -> the field's type -----------------------------------------------------

def _item_loc(value, i: int, loc: Loc) -> Loc:
    return value.item_loc(i) if isinstance(value, YList) else loc


MAX_ITEMS = 10_000      # values in one field, aliases expanded: YAML anchors can multiply a small file


def _plain(value, where: str, loc: Loc, depth: int = 0, budget: list | None = None):
    """A bare `tuple` field (formation, targets): nested lists of numbers or strings, as tuples."""
    budget = [MAX_ITEMS] if budget is None else budget
    budget[0] -= 1
    if depth > 8 or budget[0] < 0:
        raise ConfigError(loc, where, "nested too deeply or too large")
    if isinstance(value, list):
        return tuple(_plain(v, f"{where}[{i}]", _item_loc(value, i, loc), depth + 1, budget)
                     for i, v in enumerate(value))
    if isinstance(value, bool) or not isinstance(value, (int, float, str)) or value is None:
        raise ConfigError(loc, where, f"must be a number or a list, got {got(value)}")
    if isinstance(value, float):          # an integer's size is for the field's rule to judge (points_on_pitch)
        try:
            number(value)
        except NumberError as e:
            raise ConfigError(loc, where, str(e)) from None
    return value


def coerce(value, tp, where: str, loc: Loc):
    """The value converted to `tp` (lists become tuples), or a ConfigError saying what was expected."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if tp is Any:
        return _plain(value, where, loc) if isinstance(value, list) else value
    if origin in (Union, types.UnionType):
        if value is None and NoneType in args:
            return None
        rest = [a for a in args if a is not NoneType]
        first = None
        for a in rest:
            try:
                return coerce(value, a, where, loc)
            except ConfigError as e:
                first = first or e
        if len(rest) == 1:
            raise first
        raise ConfigError(loc, where, f"must be {describe(tp)}, got {got(value)}")
    if tp is bool:
        if isinstance(value, bool):
            return value
    elif tp is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value          # any size: the field's range rule says what it must be within
        if isinstance(value, float) and is_number(value, integer=True):
            return int(value)
    elif tp is float:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            try:
                return number(value)
            except NumberError as e:
                raise ConfigError(loc, where, str(e)) from None
    elif tp is str:
        if isinstance(value, str):
            return value
    elif origin is Literal:
        if value in args and not isinstance(value, bool):
            return value
        raise ConfigError(loc, where, f"must be one of {', '.join(map(str, args))}, got {got(value)}"
                                      f"{suggest(value, args)}")
    elif tp is tuple or tp is list:
        if isinstance(value, list):
            return _plain(value, where, loc)
    elif origin in (tuple, list):
        variadic = len(args) == 2 and args[1] is Ellipsis
        if variadic and isinstance(value, dict) and typing.get_origin(args[0]) is tuple \
                and typing.get_args(args[0])[:1] == (str,):
            # name -> value pairs may be written as a mapping (e.g. r_o: {corner: 30})
            inner = typing.get_args(args[0])
            out = []
            for k, v in value.items():
                if not isinstance(k, str):
                    raise ConfigError(value.key_loc(k), where, f"keys must be names, got {got(k)}")
                out.append((k, coerce(v, inner[1], f"{where}.{k}", value.value_loc(k))))
            return tuple(out)
        if isinstance(value, list):
            if len(value) > MAX_ITEMS:
                raise ConfigError(loc, where, f"must be {describe(tp)} of at most {MAX_ITEMS} items, got {len(value)}")
            if variadic:
                items = [coerce(v, args[0], f"{where}[{i}]", _item_loc(value, i, loc)) for i, v in enumerate(value)]
            else:
                if len(value) != len(args):
                    raise ConfigError(loc, where, f"must be {describe(tp)}, got a list of {len(value)}")
                items = [coerce(v, a, f"{where}[{i}]", _item_loc(value, i, loc))
                         for i, (v, a) in enumerate(zip(value, args))]
            return tuple(items) if origin is tuple else items
    elif origin in (dict, typing.Mapping) or tp is dict:
        if isinstance(value, dict):
            kt, vt = args if args else (Any, Any)
            return {coerce(k, kt, where, value.key_loc(k) if isinstance(value, YDict) else loc):
                    coerce(v, vt, f"{where}.{k}", value.value_loc(k) if isinstance(value, YDict) else loc)
                    for k, v in value.items()}
    elif dataclasses.is_dataclass(tp) or not isinstance(tp, type):
        return value
    else:
        if isinstance(value, tp):
            return value
    raise ConfigError(loc, where, f"must be {describe(tp)}, got {got(value)}")


def to_plain(value):
    """Tuples to lists, YAML containers to plain ones: what JSON and yaml.safe_dump can write."""
    if isinstance(value, dict):
        return {k: to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    return value


# ---- rule makers ---------------------------------------------------------------------------------

def _num(x) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def in_range(lo=None, hi=None, unit: str = "", lo_open: bool = False, hi_open: bool = False) -> Rule:
    """lo <= value <= hi (or strict at an open end); None = unbounded."""
    u = f" {unit}" if unit else ""

    def rule(value, where, loc, ctx, raw=None):
        if value is None:
            return
        shown = got(raw if isinstance(raw, (int, float)) else value)
        ok = (lo is None or (value > lo if lo_open else value >= lo)) and \
             (hi is None or (value < hi if hi_open else value <= hi))
        if not ok:
            if lo is not None and hi is not None:
                span = f"{'(' if lo_open else '['}{_num(lo)}, {_num(hi)}{')' if hi_open else ']'}"
                raise ConfigError(loc, where, f"must be within {span}{u}, got {shown}")
            if lo is not None:
                word = "above" if lo_open else "at least"
                raise ConfigError(loc, where, f"must be {word} {_num(lo)}{u}, got {shown}")
            raise ConfigError(loc, where, f"must be {'below' if hi_open else 'at most'} {_num(hi)}{u}, got {shown}")
    return rule


def one_of(options) -> Rule:
    options = tuple(options)

    def rule(value, where, loc, ctx, raw=None):
        if value is not None and value not in options:
            raise ConfigError(loc, where, f"must be one of {', '.join(options)}, got {got(value)}"
                                          f"{suggest(value, options)}")
    return rule


def non_empty(value, where, loc, ctx, raw=None):
    if value is not None and not value.strip():
        raise ConfigError(loc, where, "must not be empty")


def points_on_pitch(n_min: int, n_max: int) -> Rule:
    """A list of n_min..n_max [x, y] points (m, team frame) on the pitch."""
    def rule(value, where, loc, ctx, raw=None):
        if value is None:
            return
        count = f"{n_min}" if n_min == n_max else f"{n_min} to {n_max}"
        if not n_min <= len(value) <= n_max:
            raise ConfigError(loc, where, f"must hold {count} [x, y] points, got {len(value)}")
        for i, p in enumerate(value):
            w, loc_i = f"{where}[{i}]", _item_loc(raw, i, loc)
            if not isinstance(p, tuple) or len(p) != 2 or not all(
                    isinstance(c, (int, float)) and not isinstance(c, bool) for c in p):
                raise ConfigError(loc_i, w, f"must be an [x, y] point in metres, got {_show_point(p)}")
            if not all(is_number(c) for c in p):
                raise ConfigError(loc_i, w, f"must be an [x, y] point in metres, got {_show_point(p)}")
            x, y = float(p[0]), float(p[1])
            if not -ctx.half_length_m <= x <= ctx.half_length_m:
                raise ConfigError(loc_i, w, f"x must be within [{-ctx.half_length_m:g}, {ctx.half_length_m:g}] m, "
                                          f"got {_num(p[0])}")
            if not -ctx.half_width_m <= y <= ctx.half_width_m:
                raise ConfigError(loc_i, w, f"y must be within [{-ctx.half_width_m:g}, {ctx.half_width_m:g}] m, "
                                          f"got {_num(p[1])}")
    return rule


def _show_point(p) -> str:
    if isinstance(p, tuple):
        return f"{len(p)} values" if len(p) != 2 else "[" + ", ".join(got(c) for c in p) + "]"
    return got(p)
