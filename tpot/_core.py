"""The binding to the C core (csrc/include/tpot/tpot.h): the only module that imports ctypes.

It finds ``libtpot_core.so`` (``$TPOT_CORE_LIB``, beside this file, or in the installed ``tpot-rl``
distribution) and checks its ABI version. The library describes itself: its enums (each item's C
constant, value and name), its structs and their fields (offset, size, element type, shape, unit) and
its parameters are tables this module reads at load time, so the ctypes structures and the name tables
below are built from the library that was loaded and cannot disagree with it; the few structures needed
to read the tables are declared here and checked against them. Every function is declared in one table,
a line each, with an opaque pointer type for the match handle; a failed status becomes
:class:`CoreError` carrying the C message (the decision loop's four calls, run, decide and the two
queues, are bound a second time bare: handed ready ctypes arguments, their status checked in line).
:class:`MatchHandle` owns one ``tp_match *`` and is the only way to call into it: it refuses use from a
thread other than its owner's, and Python integers are range-checked before they reach a C integer
(ctypes would wrap them silently).
"""

from __future__ import annotations

import _thread
import ctypes
import importlib.resources
import operator
import os
import struct
import sys
import threading
from ctypes import POINTER, c_char_p, c_double, c_float, c_int16, c_int32, c_int64, c_size_t, c_uint64, c_void_p
from pathlib import Path
from typing import Iterator, NamedTuple


def _checkout_python() -> Path | None:
    """The interpreter of the checkout's virtual environment (.venv, as tools/bootstrap.sh makes it) when it
    has the package installed and this interpreter is another one (a tool run with the system's python)."""
    venv = Path(__file__).resolve().parents[1] / ".venv"
    python = venv / "bin" / "python"
    if not python.exists() or Path(sys.prefix).resolve() == venv.resolve():
        return None
    return python if any(venv.glob("lib/python*/site-packages/tpot/libtpot_core.so")) else None


def _use_the_checkout_python() -> str:
    python = _checkout_python()
    return "" if python is None else (
        f"This interpreter ({sys.executable}) lacks the package; the checkout's virtual environment has it: run "
        f"{python} instead of python (or `source .venv/bin/activate` first).")


try:
    import numpy as np
except ImportError as _e:
    raise ImportError(f"tpot: {_e}. " + (_use_the_checkout_python() or "Install the package with `pip install .` "
                                         "from the checkout (see README.md).")) from None

from .numbers import NumberError, number, shown

ABI_VERSION = 8          # the tpot.h this binding is written for (TP_ABI_VERSION)
LIB_NAME = "libtpot_core.so"
INT32_MIN, INT32_MAX = -2 ** 31, 2 ** 31 - 1
UINT64_MAX = 2 ** 64 - 1


class CoreError(RuntimeError):
    """A call into the core failed; ``str(err)`` is the core's message, ``err.status`` its status name."""

    def __init__(self, status: str, message: str):
        super().__init__(message)
        self.status = status


# ---- loading ------------------------------------------------------------------------------------


def _candidates() -> Iterator[Path]:
    """Where the library may be, in order, each looked up only when the ones before it are not there (the
    installed distribution's file list costs a worker's start-up tens of milliseconds)."""
    env = os.environ.get("TPOT_CORE_LIB")
    if env:
        yield Path(env)
        return
    yield Path(__file__).with_name(LIB_NAME)
    try:
        yield Path(str(importlib.resources.files("tpot") / LIB_NAME))
    except (ModuleNotFoundError, TypeError):
        pass
    # The installed package, when a source checkout shadows it on sys.path: a tpot folder further along
    # sys.path (site-packages), then (slower: it reads the distribution's file list) wherever the
    # distribution says.
    for entry in sys.path:
        if entry:
            yield Path(entry) / "tpot" / LIB_NAME
    from importlib import metadata
    try:
        dist = metadata.distribution("tpot-rl")
        for f in dist.files or ():
            if f.name == LIB_NAME:
                yield Path(str(f.locate()))
    except metadata.PackageNotFoundError:
        pass


def _load() -> ctypes.CDLL:
    tried: list[str] = []
    for path in _candidates():
        if str(path) not in tried:
            tried.append(str(path))
        if path.is_file():
            try:
                return ctypes.CDLL(str(path))
            except OSError as err:
                raise ImportError(f"tpot: cannot load the core library {path}: {err}. It needs Box2D 2.4 "
                                  "(apt-get install libbox2d-dev).") from err
    found = "tpot: the core library libtpot_core.so was not found (looked in: " + ", ".join(tried) + "). "
    if _checkout_python():
        raise ImportError(found + _use_the_checkout_python())
    raise ImportError(found + "Install the package with `pip install .` from the checkout (see README.md), or build "
                      "it with `cmake -S . -B build && cmake --build build`, or point TPOT_CORE_LIB at it.")


lib = _load()


# ---- the tables the library describes itself with ----------------------------------------------

class _EnumItemC(ctypes.Structure):
    _fields_ = [("type", c_char_p), ("constant", c_char_p), ("name", c_char_p), ("value", c_int32),
                ("reserved", c_int32)]


class _StructInfoC(ctypes.Structure):
    _fields_ = [("name", c_char_p), ("size", c_int32), ("align", c_int32), ("first_field", c_int32),
                ("n_fields", c_int32)]


class _FieldInfoC(ctypes.Structure):
    _fields_ = [("owner", c_char_p), ("name", c_char_p), ("type", c_char_p), ("unit", c_char_p),
                ("offset", c_int32), ("size", c_int32), ("shape", c_int32 * 2)]


class _ParamInfoC(ctypes.Structure):
    _fields_ = [("name", c_char_p), ("unit", c_char_p), ("doc", c_char_p), ("type", c_int32),
                ("offset", c_int32), ("min", c_double), ("max", c_double), ("preset_default", c_double * 2)]


_BOOTSTRAP = {"tp_enum_item": _EnumItemC, "tp_struct_info": _StructInfoC, "tp_field_info": _FieldInfoC,
              "tp_param_info": _ParamInfoC}


def _mismatch(what: str) -> ImportError:
    return ImportError(f"tpot: {what}: the binding and the core library do not match; rebuild (pip install .)")


for _name, _res, _args in [
        ("tp_abi_version", c_int32, []), ("tp_version_string", c_char_p, []),
        ("tp_enum_item_count", c_int32, []), ("tp_enum_item_get", c_int32, [c_int32, POINTER(_EnumItemC)]),
        ("tp_struct_count", c_int32, []), ("tp_struct_info_get", c_int32, [c_int32, POINTER(_StructInfoC)]),
        ("tp_field_count", c_int32, []), ("tp_field_info_get", c_int32, [c_int32, POINTER(_FieldInfoC)])]:
    try:
        _f = getattr(lib, _name)
    except AttributeError:
        raise _mismatch(f"the core library lacks {_name}") from None
    _f.restype, _f.argtypes = _res, _args

if lib.tp_abi_version() != ABI_VERSION:
    raise ImportError(f"tpot: the core library has ABI version {lib.tp_abi_version()}, this binding needs "
                      f"{ABI_VERSION}: rebuild the package (pip install .)")


class EnumItem(NamedTuple):
    type: str          # "tp_mode"
    constant: str      # "TP_MODE_KICK_IN"
    name: str          # "kick_in" (tp_status: its message)
    value: int


class FieldInfo(NamedTuple):
    owner: str         # "tp_state"
    name: str
    type: str          # "f32", "f64", "i16", "i32", "u64", "str" or a struct's name
    unit: str
    offset: int        # bytes
    size: int          # bytes
    shape: tuple       # () for a scalar, (16,), (22, 2)


class StructInfo(NamedTuple):
    name: str
    size: int
    align: int
    fields: tuple      # FieldInfo, in declaration order


def _read_enums() -> list[EnumItem]:
    out, item = [], _EnumItemC()
    for i in range(lib.tp_enum_item_count()):
        lib.tp_enum_item_get(i, ctypes.byref(item))
        out.append(EnumItem(item.type.decode(), item.constant.decode(), item.name.decode(), item.value))
    return out


def _read_structs() -> dict[str, StructInfo]:
    fields, f = [], _FieldInfoC()
    for i in range(lib.tp_field_count()):
        lib.tp_field_info_get(i, ctypes.byref(f))
        fields.append(FieldInfo(f.owner.decode(), f.name.decode(), f.type.decode(), f.unit.decode(), f.offset,
                                f.size, tuple(d for d in f.shape if d)))
    out, s = {}, _StructInfoC()
    for i in range(lib.tp_struct_count()):
        lib.tp_struct_info_get(i, ctypes.byref(s))
        name = s.name.decode()
        out[name] = StructInfo(name, s.size, s.align, tuple(fields[s.first_field:s.first_field + s.n_fields]))
    return out


ENUM_ITEMS: list[EnumItem] = _read_enums()
STRUCTS: dict[str, StructInfo] = _read_structs()   # by C name, in the order of tp_sizeof_kind
CONSTANTS: dict[str, int] = {e.constant: e.value for e in ENUM_ITEMS}


def enum(type_name: str) -> dict[str, int]:
    """One enum of the ABI as name -> value (e.g. ``enum("tp_mode")["kick_in"] == 3``)."""
    items = {e.name: e.value for e in ENUM_ITEMS if e.type == type_name}
    if not items:
        raise _mismatch(f"the core library has no enum {type_name}")
    return items


def _constant(name: str) -> int:
    if name not in CONSTANTS:
        raise _mismatch(f"the core library has no constant {name}")
    return CONSTANTS[name]


def _names(type_name: str) -> tuple[str, ...]:
    """An enum whose values are 0..n-1, as its names by value."""
    items = enum(type_name)
    names = tuple(sorted(items, key=items.get))
    if [items[n] for n in names] != list(range(len(names))):
        raise _mismatch(f"enum {type_name} is not numbered 0..{len(names) - 1}")
    return names


# ---- constants and enums (all from the library) -------------------------------------------------

TEAM_SIZE = _constant("TP_TEAM_SIZE")
NUM_PLAYERS = _constant("TP_NUM_PLAYERS")
MAX_TARGETS = _constant("TP_MAX_TARGETS")
NUM_PASS_ATTRS = _constant("TP_NUM_PASS_ATTRS")
ERROR_LEN = _constant("TP_ERROR_LEN")
SPEED_BINS = _constant("TP_SPEED_BINS")       # tp_counters.player_speed: 0.01 m/cycle bins

TP_OK = _constant("TP_OK")
STATUS_NAMES = {e.value: e.constant for e in ENUM_ITEMS if e.type == "tp_status"}      # 3 -> "TP_ERR_RANGE"
STATUS_MESSAGES = {e.value: e.name for e in ENUM_ITEMS if e.type == "tp_status"}       # 3 -> "value out of range"
PRESETS = enum("tp_preset")                   # "rcss-1998" -> 0
TEAM_KINDS = enum("tp_team_kind")             # "random" -> 2
CALLER_DRIVEN_KINDS = ("commands", "external")   # the kinds the caller plays; the core plays all others
SCRIPTED_KINDS = tuple(k for k in TEAM_KINDS if k not in CALLER_DRIVEN_KINDS)
VIEW_MODES = enum("tp_view_mode")
MODE_NAMES = _names("tp_mode")
MODE = enum("tp_mode")
COMMAND_KINDS = enum("tp_command_kind")
CMD_NONE, CMD_DASH, CMD_TURN, CMD_KICK, CMD_CATCH, CMD_MOVE = (COMMAND_KINDS[k] for k in
                                                               ("none", "dash", "turn", "kick", "catch", "move"))
EVENT_NAMES = _names("tp_event_kind")
EVENT = enum("tp_event_kind")
KICK_SEQ_MASK, KICK_SHOT, KICK_DRIBBLE = (_constant(k) for k in ("TP_KICK_SEQ_MASK", "TP_KICK_SHOT",
                                                                  "TP_KICK_DRIBBLE"))  # a kick event's info bits
RUN_REASONS = _names("tp_run_reason")
RUN_CYCLES, RUN_DECISION, RUN_GAME_OVER = (RUN_REASONS.index(k) for k in ("cycles", "decision", "game_over"))
OUTCOME_CASES = enum("tp_outcome_case")      # "out" -> 1
OUTCOME_CASE_NAMES = {v: k for k, v in OUTCOME_CASES.items()}
OUTCOME_OUT, OUTCOME_RETURN, OUTCOME_TLIM, OUTCOME_CUT = (OUTCOME_CASES[k] for k in ("out", "return", "t_lim", "cut"))
DRILL_LABELS = enum("tp_drill_label")     # "failure" 0, "success" 1, "miss" 2
DRILL_FAILURE, DRILL_SUCCESS, DRILL_MISS = (DRILL_LABELS[k] for k in ("failure", "success", "miss"))
DRILL_ENDS = enum("tp_drill_end")         # how a drill ended: "teammate" -> 0, ...
DRILL_END_NAMES = _names("tp_drill_end")
PHASE_NAMES = _names("tp_phase")          # the phases of tp_timers.seconds: "physics", "referee", ...
if any(k not in TEAM_KINDS for k in CALLER_DRIVEN_KINDS):
    raise _mismatch("the core library's team kinds lack commands or external")


# ---- structs (laid out from the library's field table) ------------------------------------------

_ELEMENT = {"f32": c_float, "f64": c_double, "i16": c_int16, "i32": c_int32, "u64": c_uint64, "str": c_char_p}


def _class_name(c_name: str) -> str:
    return "".join(w.capitalize() for w in c_name[len("tp_"):].split("_"))   # tp_team_def -> TeamDef


def _check_layout(cls, info: StructInfo) -> None:
    if [f[0] for f in cls._fields_] != [f.name for f in info.fields]:
        raise _mismatch(f"struct {info.name} has fields {[f.name for f in info.fields]} in the library")
    for f in info.fields:
        mine = getattr(cls, f.name)
        if (mine.offset, mine.size) != (f.offset, f.size):
            raise _mismatch(f"field {info.name}.{f.name} is at {mine.offset} ({mine.size} bytes) here but at "
                            f"{f.offset} ({f.size} bytes) in the core library")
    if (ctypes.sizeof(cls), ctypes.alignment(cls)) != (info.size, info.align):
        raise _mismatch(f"struct {info.name} is {ctypes.sizeof(cls)} bytes here but {info.size} in the core library")


def _build_structs() -> dict[str, type]:
    built: dict[str, type] = {}
    for info in STRUCTS.values():
        if info.name in _BOOTSTRAP:
            cls = _BOOTSTRAP[info.name]
        else:
            fields = []
            for f in info.fields:
                tp = _ELEMENT.get(f.type) or built.get(f.type)
                if tp is None:
                    raise _mismatch(f"field {info.name}.{f.name} has an unknown type {f.type}")
                for dim in reversed(f.shape):
                    tp = tp * dim
                fields.append((f.name, tp))
            units = {f.name: f.unit for f in info.fields if f.unit}
            cls = type(_class_name(info.name), (ctypes.Structure,),
                       {"_fields_": fields, "__module__": __name__, "UNITS": units,
                        "__doc__": f"{info.name}, laid out from the core library's field table (units: UNITS)."})
        _check_layout(cls, info)
        built[info.name] = cls
    missing = [n for n in _CLASS_OF if n not in built]
    if missing:
        raise _mismatch(f"the core library does not describe {', '.join(missing)}")
    return built


_CLASS_OF = ("tp_params", "tp_team_def", "tp_match_def", "tp_state", "tp_command", "tp_event", "tp_run_info",
             "tp_decision", "tp_outcome", "tp_frame", "tp_world_model", "tp_drill_def", "tp_pass_model_node",
             "tp_counters", "tp_timers")
STRUCT_CLASSES = _build_structs()
Params = STRUCT_CLASSES["tp_params"]
TeamDef = STRUCT_CLASSES["tp_team_def"]
MatchDef = STRUCT_CLASSES["tp_match_def"]
State = STRUCT_CLASSES["tp_state"]
Command = STRUCT_CLASSES["tp_command"]
Event = STRUCT_CLASSES["tp_event"]
RunInfo = STRUCT_CLASSES["tp_run_info"]
Decision = STRUCT_CLASSES["tp_decision"]
Outcome = STRUCT_CLASSES["tp_outcome"]
Frame = STRUCT_CLASSES["tp_frame"]
WorldModel = STRUCT_CLASSES["tp_world_model"]
DrillDef = STRUCT_CLASSES["tp_drill_def"]
PassModelNode = STRUCT_CLASSES["tp_pass_model_node"]
Counters = STRUCT_CLASSES["tp_counters"]
Timers = STRUCT_CLASSES["tp_timers"]

COMMAND_DTYPE = np.dtype(Command)
WORLD_MODEL_DTYPE = np.dtype(WorldModel)
EVENT_DTYPE = np.dtype(Event)
OUTCOME_DTYPE = np.dtype(Outcome)
FRAME_DTYPE = np.dtype(Frame)
DECISION_DTYPE = np.dtype(Decision)
PASS_NODE_DTYPE = np.dtype(PassModelNode)


def _row_struct(dtype: np.dtype) -> struct.Struct:
    """The struct layout of a record made of int32 and float32 scalars only: unpacking it gives the tuple
    that ``records.tolist()`` gives (the same ints, each float32 widened exactly), without numpy's
    per-field scalars."""
    codes, at = [], 0
    for name in dtype.names:
        field_dtype, offset = dtype.fields[name][:2]
        if field_dtype.base not in (np.dtype(np.int32), np.dtype(np.float32)) or field_dtype.shape:
            raise TypeError(f"record field {name} is not an int32 or float32 scalar")
        codes.append("x" * (offset - at) + ("i" if field_dtype == np.int32 else "f"))
        at = offset + 4
    return struct.Struct("=" + "".join(codes) + "x" * (dtype.itemsize - at))


OUTCOME_ROW = _row_struct(OUTCOME_DTYPE)       # a tp_outcome as a tuple in its field order


# ---- the functions ------------------------------------------------------------------------------

class tp_match(ctypes.Structure):
    """The opaque match (only ever handled by pointer)."""


MatchPtr = POINTER(tp_match)


class tp_rcss(ctypes.Structure):
    """The opaque game on rcssserver (only ever handled by pointer)."""


RcssPtr = POINTER(tp_rcss)


def _status_name(status: int) -> str:
    return STATUS_NAMES.get(status, str(status))


def _check_match(result, func, args):
    if result != TP_OK:
        msg = lib.tp_match_last_error(args[0]).decode()
        raise CoreError(_status_name(result), msg or STATUS_MESSAGES.get(result, "error"))
    return result


def _check_plain(result, func, args):
    if result != TP_OK:
        raise CoreError(_status_name(result), f"{func.__name__} failed: {STATUS_MESSAGES.get(result, result)}")
    return result


_status = c_int32
_buf = c_void_p     # a numpy array's data (arr.ctypes.data) or None
# name, restype, argtypes, errcheck
_FUNCTIONS = [
    ("tp_status_name", c_char_p, [c_int32], None),
    ("tp_status_message", c_char_p, [c_int32], None),
    ("tp_sizeof", c_size_t, [c_int32], None),
    ("tp_param_count", c_int32, [], None),
    ("tp_param_info_get", _status, [c_int32, POINTER(_ParamInfoC)], _check_plain),
    ("tp_params_default", _status, [POINTER(Params), c_int32], _check_plain),
    ("tp_params_validate", _status, [POINTER(Params), c_char_p, c_size_t], None),
    ("tp_match_def_default", _status, [POINTER(MatchDef), c_int32], _check_plain),
    ("tp_match_create", _status, [POINTER(MatchDef), POINTER(MatchPtr), c_char_p, c_size_t], None),
    ("tp_match_destroy", None, [MatchPtr], None),
    ("tp_match_last_error", c_char_p, [MatchPtr], None),
    ("tp_mode_name", c_char_p, [c_int32], None),
    ("tp_match_state", POINTER(State), [MatchPtr], None),
    ("tp_match_hash", c_uint64, [MatchPtr], None),
    ("tp_match_step", _status, [MatchPtr, _buf, c_int32], _check_match),
    ("tp_match_events", _status, [MatchPtr, _buf, c_int32, POINTER(c_int32)], _check_match),
    ("tp_match_run", _status, [MatchPtr, c_int32, POINTER(RunInfo)], _check_match),
    ("tp_match_decisions", POINTER(Decision * NUM_PLAYERS), [MatchPtr], None),
    ("tp_match_decide", _status, [MatchPtr, c_int32, _buf, _buf], _check_match),
    ("tp_match_pass_attrs", _status, [MatchPtr, c_int32, _buf, c_int32], _check_match),
    ("tp_match_counters", _status, [MatchPtr, POINTER(Counters)], _check_match),
    ("tp_match_timers", _status, [MatchPtr, POINTER(Timers)], _check_match),
    ("tp_match_outcomes", _status, [MatchPtr, _buf, c_int32, POINTER(c_int32)], _check_match),
    ("tp_match_set_pass_model", _status, [MatchPtr, c_int32, _buf, c_int32], _check_match),
    ("tp_match_trainer_ball", _status, [MatchPtr, c_float, c_float, c_float, c_float], _check_match),
    ("tp_match_trainer_player", _status, [MatchPtr, c_int32, c_float, c_float, c_float, c_float, c_float],
     _check_match),
    ("tp_match_trainer_mode", _status, [MatchPtr, c_int32, c_int32], _check_match),
    ("tp_match_world_model", _status, [MatchPtr, c_int32, POINTER(WorldModel)], _check_match),
    ("tp_match_world_models", _status, [MatchPtr, _buf, c_int32, _buf], _check_match),
    ("tp_match_recording", _status, [MatchPtr, c_int32, _buf, c_int32, POINTER(c_int32), POINTER(c_int32)],
     _check_match),
    ("tp_match_recorded_commands", _status, [MatchPtr, c_int32, _buf, c_int32, POINTER(c_int32), POINTER(c_int32)],
     _check_match),
    ("tp_drill_def_default", _status, [POINTER(DrillDef), c_int32], _check_plain),
    ("tp_drills_run", _status,
     [POINTER(DrillDef), c_int64, c_int32, _buf, _buf, _buf, _buf, _buf, c_char_p, c_size_t], None),
    ("tp_bench_floor", _status, [POINTER(Params), c_int32, c_uint64, POINTER(c_double), POINTER(c_uint64)],
     _check_plain),
    ("tp_bench_floor_bare", _status, [POINTER(Params), c_int32, c_uint64, POINTER(c_double), POINTER(c_uint64)],
     _check_plain),
    ("tp_box2d_timers", _status, [c_int32, POINTER(c_int32)], _check_plain),
    ("tp_clock_seconds", c_double, [], None),
    ("tp_rcss_create", _status, [POINTER(MatchDef), c_char_p, c_int32, c_int32, c_char_p, c_char_p, c_int32,
                                 c_char_p, POINTER(RcssPtr), c_char_p, c_size_t], None),
    ("tp_rcss_destroy", None, [RcssPtr], None),
    ("tp_rcss_last_error", c_char_p, [RcssPtr], None),
    ("tp_rcss_run", _status, [RcssPtr, c_int32, POINTER(RunInfo)], None),
    ("tp_rcss_decisions", POINTER(Decision * NUM_PLAYERS), [RcssPtr], None),
    ("tp_rcss_decide", _status, [RcssPtr, c_int32, _buf, _buf], None),
    ("tp_rcss_pass_attrs", _status, [RcssPtr, c_int32, _buf, c_int32], None),
    ("tp_rcss_set_pass_model", _status, [RcssPtr, c_int32, _buf, c_int32], None),
    ("tp_rcss_outcomes", _status, [RcssPtr, _buf, c_int32, POINTER(c_int32)], None),
    ("tp_rcss_world_model", _status, [RcssPtr, c_int32, POINTER(WorldModel)], None),
    ("tp_rcss_score", _status, [RcssPtr, POINTER(c_int32), POINTER(c_int32), POINTER(c_int32)], None),
    ("tp_rcss_conf", _status, [POINTER(Params), c_int32, c_char_p, c_size_t, POINTER(c_size_t), c_char_p, c_size_t],
     None),
    ("tp_rcss_parse", _status, [c_char_p, c_size_t, POINTER(c_int32), c_char_p, c_size_t], None),
]

for _name, _res, _args, _errcheck in _FUNCTIONS:
    _f = getattr(lib, _name)
    _f.restype = _res
    _f.argtypes = _args
    if _errcheck is not None:
        _f.errcheck = _errcheck

for _i, _info in enumerate(STRUCTS.values()):
    if lib.tp_sizeof(_i) != _info.size:
        raise _mismatch(f"tp_sizeof({_i}) is not the size of {_info.name}")


# ---- parameters ---------------------------------------------------------------------------------

class ParamInfo(NamedTuple):
    name: str
    unit: str
    doc: str
    type: str          # "f" or "i"
    offset: int
    min: float
    max: float
    defaults: dict     # preset name -> default


def _read_params() -> list[ParamInfo]:
    out = []
    info = _ParamInfoC()
    by_value = {v: k for k, v in PRESETS.items()}
    for i in range(lib.tp_param_count()):
        lib.tp_param_info_get(i, ctypes.byref(info))
        kind = chr(info.type)
        out.append(ParamInfo(info.name.decode(), info.unit.decode(), info.doc.decode(), kind, info.offset,
                             info.min, info.max, {by_value[k]: info.preset_default[k] for k in sorted(by_value)}))
    return out


PARAMS: list[ParamInfo] = _read_params()
PARAM_BY_NAME = {p.name: p for p in PARAMS}
for _p in PARAMS:
    _field = getattr(Params, _p.name, None)
    if _field is None or _field.offset != _p.offset:
        raise _mismatch(f"parameter {_p.name} is misplaced in the Params layout")


# ---- integers at the boundary -------------------------------------------------------------------

def check_int(value, name: str, lo: int = INT32_MIN, hi: int = INT32_MAX) -> int:
    """`value` as a Python int within [lo, hi], else ValueError naming `name`. The default range is a C
    int32's: what the core's argument can hold (ctypes would wrap a larger value silently); the core itself
    then checks the value's meaning (a player index within 0..21) and says so with its own status."""
    try:
        v = operator.index(value)
    except TypeError:
        raise ValueError(f"{name} must be an integer, got {shown(value)}") from None
    try:
        return number(v, integer=True, lo=lo, hi=hi)
    except NumberError as e:
        raise ValueError(f"{name} {e}") from None


def check_float(value, name: str) -> float:
    """`value` as a Python float, else ValueError naming `name`: a number that a float holds (an integer of
    400 digits is refused here, ctypes would raise OverflowError). NaN, infinities and ranges are the core's
    to check, which answers with its own status and message."""
    if isinstance(value, (float, np.floating)):
        return float(value)
    try:
        return float(number(value))
    except NumberError as e:
        raise ValueError(f"{name} {e}") from None


def int32_array(values, name: str, buf: np.ndarray, n: int) -> None:
    """buf[:n] = values, refusing what an int32 cannot hold (numpy would wrap integers of other dtypes)."""
    if isinstance(values, np.ndarray) and values.dtype != np.int32:
        if values.dtype.kind not in "iub" and not (values.dtype.kind == "f" and np.isfinite(values).all()):
            raise ValueError(f"{name} must be integers, got an array of {values.dtype}")
        if values.size and (values.min() < INT32_MIN or values.max() > INT32_MAX):
            raise ValueError(f"{name} must be within [{INT32_MIN}, {INT32_MAX}]")
    try:
        buf[:n] = values
    except (OverflowError, TypeError, ValueError) as e:
        raise ValueError(f"{name} must be {n} integers within [{INT32_MIN}, {INT32_MAX}]: "
                         f"{' '.join(str(e).split())}") from None


# ---- the match handle ---------------------------------------------------------------------------

_get_ident = threading.get_ident


def _bare(name: str):
    """A second function object for one of the table's per-decision calls, without argtypes or errcheck:
    the handle hands it ready ctypes objects, made once, and checks the status itself (_check_match). Each
    argument converted through argtypes and the errcheck callback cost about a microsecond a call between
    them (2.4 -> 1.1 us for tp_match_outcomes, at ~1,100 such calls a learning game). A count goes as a
    plain Python int, which a call without argtypes passes as a C int (int32 here, the range the handle
    checks): a c_int32 object costs an argument object per call (tp_match_run 1.13 -> 0.83 us a call)."""
    f = lib[name]                   # indexing makes a new function object; lib.NAME keeps its declaration
    f.restype = _status
    return f


_run, _decide = _bare("tp_match_run"), _bare("tp_match_decide")
_outcomes, _events = _bare("tp_match_outcomes"), _bare("tp_match_events")
_QUEUES = {"events": (_events, EVENT_DTYPE), "outcomes": (_outcomes, OUTCOME_DTYPE)}    # what MatchHandle._take drains


class MatchHandle:
    """Owns one tp_match * and makes every call into it. The match belongs to the thread that created
    it: a call from another thread raises CoreError (a match is one Box2D world, not safe to share).
    The match is destroyed when the handle goes (structs and views taken from it keep it alive)."""

    __slots__ = ("ptr", "owner", "info", "actions", "features", "_info_ref", "_answers", "_n", "_n_ref", "_total",
                 "_buffers", "__weakref__")

    def __init__(self, match_def):
        ptr = MatchPtr()
        err = ctypes.create_string_buffer(ERROR_LEN)
        status = lib.tp_match_create(ctypes.byref(match_def), ctypes.byref(ptr), err, ERROR_LEN)
        if status != TP_OK:
            raise CoreError(_status_name(status), err.value.decode())
        self.ptr = ptr
        self.owner = _get_ident()
        # Buffers of the per-decision calls, made once with their addresses (a.ctypes.data costs microseconds).
        self.info = RunInfo()                                   # the last run's tp_run_info
        self._info_ref = ctypes.byref(self.info)
        self.actions = np.zeros(NUM_PLAYERS, np.int32)          # decide's answers, filled by the caller
        self.features = np.zeros(NUM_PLAYERS, np.int32)
        self._answers = (c_void_p(self.actions.ctypes.data), c_void_p(self.features.ctypes.data))
        self._n, self._total = c_int32(), c_int32()
        self._n_ref = ctypes.byref(self._n)
        self._buffers = {}    # (queue, capacity) -> (buffer, its address, a memoryview of its bytes)

    def __del__(self):
        try:
            ptr = getattr(self, "ptr", None)
            if ptr:
                self.ptr = None
                lib.tp_match_destroy(ptr)
        except KeyboardInterrupt:
            # what a __del__ raises, Python drops with an "Exception ignored" message: a Ctrl-C that lands
            # here goes on to the main thread instead, to be raised where the program can answer it
            _thread.interrupt_main()

    def _foreign(self):
        raise CoreError("TP_ERR_STATE", f"this match belongs to thread {self.owner} and was called from thread "
                                        f"{_get_ident()}: a match may be used by one thread only (make one "
                                        "match per thread)")

    # ---- views ----
    def state(self):
        """The match's tp_state, in place; the struct (and every array made from it) keeps the handle alive."""
        st = lib.tp_match_state(self.ptr).contents
        st._owner = self
        return st

    def decisions(self) -> np.ndarray:
        """The 22 decision slots as a read-only structured view (keeps the handle alive)."""
        arr = lib.tp_match_decisions(self.ptr).contents
        arr._owner = self
        # frombuffer with the dtype given: as_array would parse the struct's buffer format (~1 ms a match).
        out = np.frombuffer(arr, DECISION_DTYPE)
        out.flags.writeable = False
        return out

    # ---- calls ----
    def hash(self) -> int:
        if _get_ident() != self.owner:
            self._foreign()
        return int(lib.tp_match_hash(self.ptr))

    def step(self, commands: np.ndarray | None, n_cycles) -> None:
        if _get_ident() != self.owner:
            self._foreign()
        n = check_int(n_cycles, "cycles")
        lib.tp_match_step(self.ptr, None if commands is None else commands.ctypes.data, n)

    def run(self, max_cycles):
        """Runs; returns `info` (the RunInfo, rewritten by every run)."""
        if _get_ident() != self.owner:
            self._foreign()
        if max_cycles.__class__ is not int or not INT32_MIN <= max_cycles <= INT32_MAX:
            max_cycles = check_int(max_cycles, "max_cycles")
        status = _run(self.ptr, max_cycles, self._info_ref)
        if status:
            _check_match(status, _run, (self.ptr,))
        return self.info

    def decide(self, n: int) -> None:
        """Answers the n pending decisions with actions[:n] and features[:n] (n within 0..22, else ValueError)."""
        if _get_ident() != self.owner:
            self._foreign()
        if n.__class__ is not int or not 0 <= n <= NUM_PLAYERS:
            n = check_int(n, "n", 0, NUM_PLAYERS)
        actions, features = self._answers
        status = _decide(self.ptr, n, actions, features)
        if status:
            _check_match(status, _decide, (self.ptr,))

    def pass_attrs(self, k, out: np.ndarray) -> None:
        if _get_ident() != self.owner:
            self._foreign()
        lib.tp_match_pass_attrs(self.ptr, check_int(k, "k"), out.ctypes.data, out.size)

    def _take(self, queue: str, capacity) -> tuple[np.ndarray, int, memoryview]:
        """One call of a queue's draining function (_QUEUES) into this handle's buffer of that capacity, made
        once: (the buffer, how many records the call wrote to its front, the buffer's bytes)."""
        if _get_ident() != self.owner:
            self._foreign()
        if capacity.__class__ is not int or not 1 <= capacity <= 1 << 20:
            capacity = check_int(capacity, "capacity", 1, 1 << 20)
        call, dtype = _QUEUES[queue]
        key = (queue, capacity)
        entry = self._buffers.get(key)
        if entry is None:
            buf = np.zeros(capacity, dtype)
            entry = self._buffers[key] = (buf, c_void_p(buf.ctypes.data), memoryview(buf.view(np.uint8)))
        buf, addr, data = entry
        status = call(self.ptr, addr, capacity, self._n_ref)
        if status:
            _check_match(status, call, (self.ptr,))
        return buf, self._n.value, data

    def _drain(self, queue: str, capacity) -> np.ndarray:
        """Everything queued, in chunks of capacity, as one new array."""
        buf, n, _ = self._take(queue, capacity)
        if n < capacity:
            return buf[:n].copy()
        chunks = [buf.copy()]
        while n == capacity:
            buf, n, _ = self._take(queue, capacity)
            chunks.append(buf[:n].copy())
        return np.concatenate(chunks)

    def events(self, capacity) -> np.ndarray:
        return self._drain("events", capacity)

    def outcomes(self, capacity) -> np.ndarray:
        return self._drain("outcomes", capacity)

    def outcome_rows(self, capacity) -> list[tuple]:
        """Everything queued as plain tuples in tp_outcome's field order (no structured array is built: copying
        one costs microseconds per record; so does a structured tolist(), which makes a numpy scalar per field)."""
        size = OUTCOME_ROW.size
        _, n, data = self._take("outcomes", capacity)
        rows = list(OUTCOME_ROW.iter_unpack(data[:n * size]))
        while n == capacity:
            _, n, data = self._take("outcomes", capacity)
            rows += OUTCOME_ROW.iter_unpack(data[:n * size])
        return rows

    def counters(self):
        if _get_ident() != self.owner:
            self._foreign()
        c = Counters()
        lib.tp_match_counters(self.ptr, ctypes.byref(c))
        return c

    def timers(self):
        if _get_ident() != self.owner:
            self._foreign()
        t = Timers()
        lib.tp_match_timers(self.ptr, ctypes.byref(t))
        return t

    def recording(self) -> np.ndarray:
        if _get_ident() != self.owner:
            self._foreign()
        n, total = self._n, self._total
        lib.tp_match_recording(self.ptr, 0, None, 0, ctypes.byref(n), ctypes.byref(total))
        buf = np.zeros(total.value, FRAME_DTYPE)
        if total.value:
            lib.tp_match_recording(self.ptr, 0, buf.ctypes.data, total.value, ctypes.byref(n), ctypes.byref(total))
        return buf

    def recorded_commands(self) -> np.ndarray:
        """[rows][TP_NUM_PLAYERS] of COMMAND_DTYPE: row k, the commands given at frame k (one row fewer than frames)."""
        if _get_ident() != self.owner:
            self._foreign()
        n, total = self._n, self._total
        lib.tp_match_recorded_commands(self.ptr, 0, None, 0, ctypes.byref(n), ctypes.byref(total))
        buf = np.zeros((total.value, NUM_PLAYERS), COMMAND_DTYPE)
        if total.value:
            lib.tp_match_recorded_commands(self.ptr, 0, buf.ctypes.data, total.value, ctypes.byref(n),
                                           ctypes.byref(total))
        return buf

    def world_model(self, player):
        if _get_ident() != self.owner:
            self._foreign()
        wm = WorldModel()
        lib.tp_match_world_model(self.ptr, check_int(player, "player"), ctypes.byref(wm))
        return wm

    def world_models(self, players: np.ndarray, out: np.ndarray) -> None:
        if _get_ident() != self.owner:
            self._foreign()
        lib.tp_match_world_models(self.ptr, players.ctypes.data, len(players), out.ctypes.data)

    def set_pass_model(self, team, nodes: np.ndarray | None) -> None:
        if _get_ident() != self.owner:
            self._foreign()
        team = check_int(team, "team")
        if nodes is None:
            lib.tp_match_set_pass_model(self.ptr, team, None, 0)
        else:
            lib.tp_match_set_pass_model(self.ptr, team, nodes.ctypes.data, check_int(len(nodes), "nodes", 0))

    def trainer_ball(self, x, y, vx, vy) -> None:
        if _get_ident() != self.owner:
            self._foreign()
        lib.tp_match_trainer_ball(self.ptr, check_float(x, "x"), check_float(y, "y"), check_float(vx, "vx"),
                                  check_float(vy, "vy"))

    def trainer_player(self, player, x, y, vx, vy, body) -> None:
        if _get_ident() != self.owner:
            self._foreign()
        lib.tp_match_trainer_player(self.ptr, check_int(player, "player"), check_float(x, "x"),
                                    check_float(y, "y"), check_float(vx, "vx"), check_float(vy, "vy"),
                                    check_float(body, "body"))

    def trainer_mode(self, mode: int, team) -> None:
        if _get_ident() != self.owner:
            self._foreign()
        lib.tp_match_trainer_mode(self.ptr, mode, check_int(team, "team"))


class _Closed:
    """Stands in for the handle of a closed match: every call raises."""

    __slots__ = ()

    def __getattr__(self, name):
        raise CoreError("TP_ERR_STATE", "the match is closed")


CLOSED = _Closed()


# ---- a game on rcssserver -----------------------------------------------------------------------

RCSS_ANY_SIDE = 4  # TP_RCSS_ANY_SIDE
RCSS_TRIVIAL = 8   # TP_RCSS_TRIVIAL


class RcssHandle:
    """Owns one tp_rcss * (a game on the real server, tpot/rcss.py): the same run / decide / outcomes
    calls as MatchHandle. A failure of the game raises CoreError with the bridge's one-line reason."""

    __slots__ = ("ptr", "info", "actions", "features", "_answers", "decisions", "_outbuf", "_n")

    def __init__(self, match_def, host: str, port: int, sides: int, names: tuple[str, str], timeout_ms: int,
                 netns: str | None = None):
        ptr = RcssPtr()
        err = ctypes.create_string_buffer(ERROR_LEN)
        status = lib.tp_rcss_create(ctypes.byref(match_def), host.encode(), check_int(port, "port"),
                                    check_int(sides, "sides"), names[0].encode(), names[1].encode(),
                                    check_int(timeout_ms, "timeout_ms"), netns.encode() if netns else None,
                                    ctypes.byref(ptr), err, ERROR_LEN)
        if status != TP_OK:
            raise CoreError(_status_name(status), err.value.decode(errors="replace"))
        self.ptr = ptr
        self.info = RunInfo()
        self.actions = np.zeros(NUM_PLAYERS, np.int32)
        self.features = np.zeros(NUM_PLAYERS, np.int32)
        self._answers = (c_void_p(self.actions.ctypes.data), c_void_p(self.features.ctypes.data))
        self.decisions = np.ctypeslib.as_array(lib.tp_rcss_decisions(ptr).contents).view(DECISION_DTYPE).reshape(-1)
        self.decisions.flags.writeable = False
        self._outbuf = np.zeros(256, OUTCOME_DTYPE)
        self._n = c_int32()

    def _check(self, status):
        if status != TP_OK:
            raise CoreError(_status_name(status), lib.tp_rcss_last_error(self.ptr).decode(errors="replace"))

    def close(self) -> None:
        if self.ptr:
            lib.tp_rcss_destroy(self.ptr)
            self.ptr = None

    def __del__(self):
        if getattr(self, "ptr", None):
            self.close()

    def run(self, max_cycles: int):
        self._check(lib.tp_rcss_run(self.ptr, check_int(max_cycles, "max_cycles"), ctypes.byref(self.info)))
        return self.info

    def decide(self, n: int) -> None:
        self._check(lib.tp_rcss_decide(self.ptr, check_int(n, "n", 0, NUM_PLAYERS), *self._answers))

    def pass_attrs(self, k: int, out: np.ndarray) -> None:
        self._check(lib.tp_rcss_pass_attrs(self.ptr, check_int(k, "k"), out.ctypes.data, out.size))

    def set_pass_model(self, team: int, nodes: np.ndarray | None) -> None:
        n = 0 if nodes is None else len(nodes)
        self._check(lib.tp_rcss_set_pass_model(self.ptr, check_int(team, "team"), None if n == 0 else nodes.ctypes.data, n))

    def outcome_rows(self) -> list[tuple]:
        rows = []
        while True:
            self._check(lib.tp_rcss_outcomes(self.ptr, self._outbuf.ctypes.data, len(self._outbuf), ctypes.byref(self._n)))
            n = self._n.value
            rows += OUTCOME_ROW.iter_unpack(self._outbuf.tobytes()[:n * OUTCOME_ROW.size])
            if n < len(self._outbuf):
                return rows

    def world_model(self, player: int):
        wm = WorldModel()
        if not self.ptr:
            raise CoreError("TP_ERR_STATE", "the game is closed")
        status = lib.tp_rcss_world_model(self.ptr, check_int(player, "player"), ctypes.byref(wm))
        if status != TP_OK:
            raise CoreError(_status_name(status), f"player {player} out of range 0..{NUM_PLAYERS - 1}")
        return wm

    def score(self) -> tuple[int, int, int]:
        if not self.ptr:
            raise CoreError("TP_ERR_STATE", "the game is closed")
        a, b, c = c_int32(), c_int32(), c_int32()
        lib.tp_rcss_score(self.ptr, ctypes.byref(a), ctypes.byref(b), ctypes.byref(c))
        return a.value, b.value, c.value


_PR_SET_PDEATHSIG = 1


def die_with_parent() -> None:
    """In a child between fork and exec (subprocess's preexec_fn): the kernel sends it SIGKILL when its
    parent goes, however the parent goes (prctl PR_SET_PDEATHSIG; Linux). tpot.rcss starts rcssserver and
    external teams so: a killed league leaves no server behind."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, 9, 0, 0, 0)


def rcss_conf(params, which: int) -> str:
    """The preset's parameters as rcssserver's server.conf (0) or player.conf (1); ValueError where the
    server cannot express one."""
    needed = c_size_t()
    err = ctypes.create_string_buffer(ERROR_LEN)
    status = lib.tp_rcss_conf(ctypes.byref(params), which, None, 0, ctypes.byref(needed), err, ERROR_LEN)
    if status != TP_OK:
        raise ValueError(err.value.decode() or _status_name(status))
    buf = ctypes.create_string_buffer(needed.value)
    lib.tp_rcss_conf(ctypes.byref(params), which, buf, needed.value, ctypes.byref(needed), err, ERROR_LEN)
    return buf.value.decode()


def rcss_parse(msg: bytes) -> int:
    """Parses one rcssserver message as the bridge would: its kind (tp_rcss_parse), ValueError with the
    reason for a malformed one."""
    kind = c_int32()
    err = ctypes.create_string_buffer(ERROR_LEN)
    status = lib.tp_rcss_parse(msg, len(msg), ctypes.byref(kind), err, ERROR_LEN)
    if status != TP_OK:
        raise ValueError(err.value.decode(errors="replace") or _status_name(status))
    return kind.value


def view(ctypes_array, dtype=None) -> np.ndarray:
    """A read-only numpy view of a ctypes array inside a struct (whose owner it keeps alive)."""
    arr = np.ctypeslib.as_array(ctypes_array)
    if dtype is not None:
        arr = arr.view(dtype)
    arr.flags.writeable = False
    return arr


# ---- defs, parameters, drills, the floor --------------------------------------------------------

def new_match_def(preset: str = "rcss-1998") -> MatchDef:
    d = MatchDef()
    lib.tp_match_def_default(ctypes.byref(d), PRESETS[preset])
    return d


def set_params(match_def: MatchDef, params: Params) -> None:
    """Copies `params` into the def."""
    ctypes.memmove(ctypes.byref(match_def.params), ctypes.byref(params), ctypes.sizeof(Params))


def new_drill_def(preset: str = "rcss-1998") -> DrillDef:
    d = DrillDef()
    lib.tp_drill_def_default(ctypes.byref(d), PRESETS[preset])
    return d


def validate_params(params: Params) -> None:
    err = ctypes.create_string_buffer(ERROR_LEN)
    status = lib.tp_params_validate(ctypes.byref(params), err, ERROR_LEN)
    if status != TP_OK:
        raise CoreError(_status_name(status), err.value.decode())


MAX_DRILLS_PER_CALL = 1 << 22     # 3.4 GB of attributes; callers split larger runs (tpot.passdt.run_drills)


def run_drills(drill_def: DrillDef, first: int, n: int):
    """Runs drills first..first+n-1; returns (attrs [n, 200] float32, labels [n] int32 (DRILL_LABELS),
    heur [n], cycles [n], ends [n] int32 (DRILL_ENDS))."""
    first = check_int(first, "first", 0, 2 ** 63 - 1)
    n = check_int(n, "n", 0, MAX_DRILLS_PER_CALL)
    attrs = np.zeros((n, NUM_PASS_ATTRS), np.float32)
    labels = np.zeros(n, np.int32)
    heur = np.zeros(n, np.float32)
    cycles = np.zeros(n, np.int32)
    ends = np.zeros(n, np.int32)
    err = ctypes.create_string_buffer(ERROR_LEN)
    status = lib.tp_drills_run(ctypes.byref(drill_def), first, n, attrs.ctypes.data, labels.ctypes.data,
                               heur.ctypes.data, cycles.ctypes.data, ends.ctypes.data, err, ERROR_LEN)
    if status != TP_OK:
        raise CoreError(_status_name(status), err.value.decode())
    return attrs, labels, heur, cycles, ends


def bench_floor(params: Params, cycles: int, seed: int, bare: bool = False) -> tuple[float, int]:
    """Seconds and final-position hash of a benchmark floor: tp_bench_floor, or with bare tp_bench_floor_bare."""
    seconds = c_double()
    h = c_uint64()
    call = lib.tp_bench_floor_bare if bare else lib.tp_bench_floor
    call(ctypes.byref(params), check_int(cycles, "cycles", 0), check_int(seed, "seed", 0, UINT64_MAX),
         ctypes.byref(seconds), ctypes.byref(h))
    return seconds.value, h.value


def box2d_timers(on: bool) -> bool:
    """Switches Box2D's own profiling timers (b2Timer) on or off for this process (off by default: the
    core never reads them, and they cost a clock read per island and phase of every step); returns whether
    Box2D's calls reach the core's timers (False where the platform does not interpose them: then Box2D
    keeps its own and the switch changes nothing). Games are the same either way."""
    interposed = c_int32()
    lib.tp_box2d_timers(1 if on else 0, ctypes.byref(interposed))
    return bool(interposed.value)


def clock_seconds() -> float:
    return lib.tp_clock_seconds()


def version() -> str:
    return lib.tp_version_string().decode()
