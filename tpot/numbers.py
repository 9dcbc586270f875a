"""The one check every number a user or a file hands in goes through.

YAML leagues and teams, ``--set``, frozen tables, checkpoints, journals, replays, pass models and the
arguments of the C ABI's Python side all read numbers from outside. Each such number is checked here,
the same way: a number (true and false are not), finite, an integer where one is asked for (a float with
no fraction counts), one that fits a float and the C type it is handed to, and within its range. A
value that fails gets :class:`NumberError`, whose message is the part after the place
(``must be a finite number, got an integer of 401 digits``); the caller adds the place, in its own form
(``FILE:LINE: where: ...`` for YAML, ``config.alpha ...`` for a table).

Python's integers have no size limit, so a file may hold one of 401 digits: ``float()`` and
``math.isfinite`` raise OverflowError on it, and ctypes would wrap it into a C int silently. Hence the
order below: size before conversion, conversion before range.
"""

from __future__ import annotations

import math
import operator
import sys

FLOAT_MAX = sys.float_info.max          # the largest finite double, about 1.8e308
FLOAT32_MAX = 3.4028234663852886e38     # the largest finite float32

# The C types a number may be handed to across the ABI: their integer bounds, or their float bound.
INT_TYPES = {"int32": (-2 ** 31, 2 ** 31 - 1), "uint32": (0, 2 ** 32 - 1),
             "int64": (-2 ** 63, 2 ** 63 - 1), "uint64": (0, 2 ** 64 - 1)}
FLOAT_TYPES = {"double": FLOAT_MAX, "float": FLOAT32_MAX}


class NumberError(ValueError):
    """A number refused: what is wrong with it, without its place (the caller adds that)."""


def shown(value) -> str:
    """A value as an error message shows it: short, and an enormous integer by its number of digits."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value) if len(value) <= 40 else repr(value[:37] + "...")
    if isinstance(value, int):
        if value.bit_length() > 128:   # repr of a huge int is slow (and limited to 4300 digits by default)
            return f"an integer of {_digits(value)} digits"
        text = repr(value)
        return text if len(text) <= 40 else f"an integer of {len(text.lstrip('-'))} digits"
    if isinstance(value, float):
        return repr(value) if len(repr(value)) <= 40 else f"{value:.6g}"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return f"a {type(value).__name__}"


def _digits(value: int) -> int:
    """The number of decimal digits of |value|, without converting the whole of it to text."""
    n = abs(value)
    estimate = max(1, int(n.bit_length() * math.log10(2)))
    # the estimate is exact or one short: 10^(d-1) <= n < 10^d
    return estimate + 1 if n >= 10 ** estimate else estimate


def _span(lo, hi, lo_open: bool, hi_open: bool, unit: str) -> str:
    u = f" {unit}" if unit else ""
    num = (lambda x: f"{x:g}" if isinstance(x, float) else str(x))
    if lo is not None and hi is not None:
        return f"within {'(' if lo_open else '['}{num(lo)}, {num(hi)}{')' if hi_open else ']'}{u}"
    if lo is not None:
        return f"{'above' if lo_open else 'at least'} {num(lo)}{u}"
    return f"{'below' if hi_open else 'at most'} {num(hi)}{u}"


def number(value, *, integer: bool = False, lo=None, hi=None, ctype: str | None = None, unit: str = "",
           lo_open: bool = False, hi_open: bool = False, noun: str | None = None) -> int | float:
    """`value` checked and returned as an int (`integer`) or a float; NumberError otherwise.

    Checked in this order: a number (int, float or a numpy scalar; never a bool), finite, within a float
    (an integer beyond 1.8e308 is not), an integer if `integer`, within the C type `ctype` (``int32``,
    ``uint32``, ``int64``, ``uint64`` for integers; ``double`` (the default for floats), ``float``), and
    within [lo, hi] (open ends with `lo_open`/`hi_open`; `unit` is named in the message). `noun` replaces
    "a finite number" / "an integer" in the messages ("a whole number", "a seed")."""
    what = noun or ("an integer" if integer else "a finite number")
    if isinstance(value, bool) or not _is_number(value):
        raise NumberError(f"must be {what}, got {shown(value)}")
    if isinstance(value, int) or _is_numpy_int(value):
        v = operator.index(value)
        if abs(v) > FLOAT_MAX:
            raise NumberError(f"must be a finite number, got {shown(v)}")
    else:
        v = float(value)
        if not math.isfinite(v):
            raise NumberError(f"must be {what}, got {shown(v)}")
        if integer:
            if not v.is_integer():
                raise NumberError(f"must be {what}, got {shown(v)}")
            v = int(v)
    if integer:
        if ctype is not None:
            c_lo, c_hi = INT_TYPES[ctype]
            if not c_lo <= v <= c_hi and (lo is None or lo < c_lo or hi is None or hi > c_hi):
                raise NumberError(f"must be {what} {_span(c_lo, c_hi, False, False, unit)} "
                                  f"(a C {ctype}), got {shown(v)}")
    else:
        v = float(v)
        limit = FLOAT_TYPES[ctype or "double"]
        if abs(v) > limit:
            raise NumberError(f"must be {what} within a C {ctype} (at most {limit:g} in size), got {shown(v)}")
    ok = (lo is None or (v > lo if lo_open else v >= lo)) and (hi is None or (v < hi if hi_open else v <= hi))
    if not ok:
        raise NumberError(f"must be {_span(lo, hi, lo_open, hi_open, unit)}, got {shown(value)}")
    return v


def is_number(value, **checks) -> bool:
    """Whether :func:`number` accepts `value` with these checks."""
    try:
        number(value, **checks)
    except NumberError:
        return False
    return True


def _is_number(value) -> bool:
    if isinstance(value, (int, float)):
        return True
    kind = getattr(getattr(value, "dtype", None), "kind", None)
    return kind in ("i", "u", "f") and getattr(value, "shape", None) == ()


def _is_numpy_int(value) -> bool:
    return getattr(getattr(value, "dtype", None), "kind", None) in ("i", "u")
