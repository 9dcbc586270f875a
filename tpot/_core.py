"""The binding to the C core (csrc/include/tpot/tpot.h): the only module that imports ctypes.

It finds ``libtpot_core.so`` (``$TPOT_CORE_LIB``, beside this file, or in the installed ``tpot-rl``
distribution), checks the ABI version and every struct size against the library, declares every
function in one table, and turns a failed status into :class:`CoreError` carrying the C message.
"""

from __future__ import annotations

import ctypes
import importlib.metadata
import importlib.resources
import os
from ctypes import POINTER, c_char_p, c_double, c_float, c_int16, c_int32, c_int64, c_size_t, c_uint64, c_void_p
from pathlib import Path
from typing import NamedTuple

import numpy as np

ABI_VERSION = 1
TEAM_SIZE = 11
NUM_PLAYERS = 22
MAX_TARGETS = 16
NUM_PASS_ATTRS = 200
ERROR_LEN = 256

LIB_NAME = "libtpot_core.so"


class CoreError(RuntimeError):
    """A call into the core failed; ``str(err)`` is the core's message, ``err.status`` its status name."""

    def __init__(self, status: str, message: str):
        super().__init__(message)
        self.status = status


# ---- status, enums ------------------------------------------------------------------------------

TP_OK = 0
STATUS_NAMES = {0: "TP_OK", 1: "TP_ERR_NULL", 2: "TP_ERR_ARG", 3: "TP_ERR_RANGE", 4: "TP_ERR_STATE",
                5: "TP_ERR_MEMORY", 6: "TP_ERR_INTERNAL"}

PRESETS = {"rcss-1998": 0, "rcss-19": 1}

TEAM_KINDS = {"commands": 0, "idle": 1, "random": 2, "switching": 3, "forward": 4, "external": 5}
VIEW_MODES = {"narrow": 0, "normal": 1, "wide": 2}

MODE_NAMES = ("before_kick_off", "play_on", "kick_off", "kick_in", "corner_kick", "goal_kick", "free_kick",
              "goal", "time_over")
MODE = {name: i for i, name in enumerate(MODE_NAMES)}

CMD_NONE, CMD_DASH, CMD_TURN, CMD_KICK, CMD_CATCH, CMD_MOVE = range(6)

EVENT_NAMES = ("mode", "goal", "restart", "touch", "catch", "offside", "half", "kick", "decision")
EVENT = {name: i for i, name in enumerate(EVENT_NAMES)}

RUN_CYCLES, RUN_DECISION, RUN_GAME_OVER = range(3)

OUTCOME_OUT, OUTCOME_RETURN, OUTCOME_TLIM, OUTCOME_CUT = 1, 2, 3, 4


# ---- structs ------------------------------------------------------------------------------------


class ParamInfo(NamedTuple):
    name: str
    unit: str
    doc: str
    type: str          # "f" or "i"
    offset: int
    min: float
    max: float
    defaults: dict     # preset name -> default


class _ParamInfoC(ctypes.Structure):
    _fields_ = [("name", c_char_p), ("unit", c_char_p), ("doc", c_char_p), ("type", c_int32),
                ("offset", c_int32), ("min", c_double), ("max", c_double), ("preset_default", c_double * 2)]


class TeamDef(ctypes.Structure):
    _fields_ = [("kind", c_int32), ("goalie", c_int32), ("n_targets", c_int32), ("view_mode", c_int32),
                ("switch_interval_cycles", c_int32), ("record_outcomes", c_int32), ("perfect_vision", c_int32),
                ("active", c_int32), ("t_lim_cycles", c_int32), ("sample_cycles", c_int32),
                ("formation", (c_float * 2) * TEAM_SIZE),
                ("targets", (c_float * 2) * MAX_TARGETS), ("shoot_range", c_float), ("heur_threshold", c_float)]


class State(ctypes.Structure):
    _fields_ = [("player_pos", (c_float * 2) * NUM_PLAYERS), ("player_vel", (c_float * 2) * NUM_PLAYERS),
                ("player_body", c_float * NUM_PLAYERS), ("player_neck", c_float * NUM_PLAYERS),
                ("player_stamina", c_float * NUM_PLAYERS), ("player_effort", c_float * NUM_PLAYERS),
                ("player_recovery", c_float * NUM_PLAYERS), ("ball_pos", c_float * 2), ("ball_vel", c_float * 2),
                ("player_active", c_int32 * NUM_PLAYERS), ("player_kicked", c_int32 * NUM_PLAYERS),
                ("cycle", c_int32), ("half", c_int32), ("play_mode", c_int32), ("mode_team", c_int32),
                ("mode_cycles", c_int32), ("score", c_int32 * 2), ("attack_sign", c_int32 * 2),
                ("last_touch", c_int32), ("game_over", c_int32), ("substeps", c_int32)]


class Command(ctypes.Structure):
    _fields_ = [("kind", c_int32), ("a", c_float), ("b", c_float), ("neck", c_float)]


class Event(ctypes.Structure):
    _fields_ = [("cycle", c_int32), ("kind", c_int32), ("team", c_int32), ("player", c_int32), ("mode", c_int32),
                ("x", c_float), ("y", c_float)]


class RunInfo(ctypes.Structure):
    _fields_ = [("reason", c_int32), ("cycles_run", c_int32), ("n_decisions", c_int32), ("n_outcomes", c_int32)]


class Decision(ctypes.Structure):
    _fields_ = [("player", c_int32), ("team", c_int32), ("position", c_int32), ("cycle", c_int32),
                ("mode", c_int32), ("n_targets", c_int32), ("self_pos", c_float * 2), ("self_body", c_float),
                ("self_stamina", c_float), ("ball_pos", c_float * 2), ("ball_vel", c_float * 2),
                ("ball_conf", c_float), ("mate_pos", (c_float * 2) * TEAM_SIZE), ("mate_conf", c_float * TEAM_SIZE),
                ("opp_pos", (c_float * 2) * TEAM_SIZE), ("opp_conf", c_float * TEAM_SIZE),
                ("target_pos", (c_float * 2) * MAX_TARGETS), ("heur", c_float * MAX_TARGETS),
                ("dt_success", c_float * MAX_TARGETS)]


class Outcome(ctypes.Structure):
    _fields_ = [("player", c_int32), ("team", c_int32), ("position", c_int32), ("action", c_int32),
                ("feature_value", c_int32), ("outcome_case", c_int32), ("t", c_int32), ("duration", c_int32),
                ("restart_mode", c_int32), ("restart_ours", c_int32), ("n_samples", c_int32), ("x_t", c_float),
                ("x_avg", c_float), ("out_x", c_float), ("out_y", c_float)]


class PassModelNode(ctypes.Structure):
    _fields_ = [("feature", c_int32), ("left", c_int32), ("right", c_int32), ("threshold", c_float),
                ("p_success", c_float)]


class WorldModel(ctypes.Structure):
    _fields_ = [("self_pos", c_float * 2), ("self_body", c_float), ("self_neck", c_float),
                ("ball_pos", c_float * 2), ("ball_vel", c_float * 2), ("ball_conf", c_float),
                ("ball_seen_cycle", c_int32), ("player_pos", (c_float * 2) * NUM_PLAYERS),
                ("player_conf", c_float * NUM_PLAYERS), ("player_seen_cycle", c_int32 * NUM_PLAYERS),
                ("sights", c_int32)]


class Frame(ctypes.Structure):
    _fields_ = [("cycle", c_int32), ("play_mode", c_int16), ("mode_team", c_int16), ("score", c_int16 * 2),
                ("ball", c_int16 * 2), ("pos", (c_int16 * 2) * NUM_PLAYERS), ("body", c_int16 * NUM_PLAYERS),
                ("neck", c_int16 * NUM_PLAYERS), ("stamina", c_int16 * NUM_PLAYERS), ("flags", c_int16),
                ("reserved", c_int16)]


COMMAND_DTYPE = np.dtype(Command)
WORLD_MODEL_DTYPE = np.dtype(WorldModel)
EVENT_DTYPE = np.dtype(Event)
OUTCOME_DTYPE = np.dtype(Outcome)
FRAME_DTYPE = np.dtype(Frame)
DECISION_DTYPE = np.dtype(Decision)
PASS_NODE_DTYPE = np.dtype(PassModelNode)


# ---- loading ------------------------------------------------------------------------------------


def _candidates() -> list[Path]:
    paths = []
    env = os.environ.get("TPOT_CORE_LIB")
    if env:
        return [Path(env)]
    paths.append(Path(__file__).with_name(LIB_NAME))
    try:
        paths.append(Path(str(importlib.resources.files("tpot") / LIB_NAME)))
    except (ModuleNotFoundError, TypeError):
        pass
    try:  # the installed distribution, when a source checkout shadows it on sys.path
        dist = importlib.metadata.distribution("tpot-rl")
        for f in dist.files or ():
            if f.name == LIB_NAME:
                paths.append(Path(str(f.locate())))
    except importlib.metadata.PackageNotFoundError:
        pass
    return paths


def _load() -> ctypes.CDLL:
    tried = []
    for path in _candidates():
        tried.append(str(path))
        if path.is_file():
            try:
                return ctypes.CDLL(str(path))
            except OSError as err:
                raise ImportError(f"tpot: cannot load the core library {path}: {err}. It needs Box2D 2.4 "
                                  "(apt-get install libbox2d-dev).") from err
    raise ImportError("tpot: the core library libtpot_core.so was not found (looked in: " + ", ".join(tried) +
                      "). Install the package with `pip install .` from the checkout (see README.md), or build "
                      "it with `cmake -S . -B build && cmake --build build`, or point TPOT_CORE_LIB at it.")


lib = _load()

_h = c_void_p  # opaque tp_match *


def _check_match(result, func, args):
    if result != TP_OK:
        msg = lib.tp_match_last_error(args[0]).decode()
        raise CoreError(STATUS_NAMES.get(result, str(result)), msg or STATUS_NAMES.get(result, "error"))
    return result


def _check_plain(result, func, args):
    if result != TP_OK:
        raise CoreError(STATUS_NAMES.get(result, str(result)), f"{func.__name__} failed: {STATUS_NAMES.get(result)}")
    return result


_status = c_int32
# name, restype, argtypes, errcheck
_FUNCTIONS = [
    ("tp_abi_version", c_int32, [], None),
    ("tp_version_string", c_char_p, [], None),
    ("tp_status_name", c_char_p, [c_int32], None),
    ("tp_sizeof", c_size_t, [c_int32], None),
    ("tp_param_count", c_int32, [], None),
    ("tp_param_info_get", _status, [c_int32, POINTER(_ParamInfoC)], _check_plain),
    ("tp_params_default", _status, [c_void_p, c_int32], _check_plain),
    ("tp_params_validate", _status, [c_void_p, ctypes.c_char_p, c_size_t], None),
    ("tp_match_def_default", _status, [c_void_p, c_int32], _check_plain),
    ("tp_match_create", _status, [c_void_p, POINTER(c_void_p), ctypes.c_char_p, c_size_t], None),
    ("tp_match_destroy", None, [_h], None),
    ("tp_match_last_error", c_char_p, [_h], None),
    ("tp_mode_name", c_char_p, [c_int32], None),
    ("tp_match_state", POINTER(State), [_h], None),
    ("tp_match_hash", c_uint64, [_h], None),
    ("tp_match_step", _status, [_h, c_void_p, c_int32], _check_match),
    ("tp_match_events", _status, [_h, c_void_p, c_int32, POINTER(c_int32)], _check_match),
    ("tp_match_run", _status, [_h, c_int32, POINTER(RunInfo)], _check_match),
    ("tp_match_decisions", POINTER(Decision * NUM_PLAYERS), [_h], None),
    ("tp_match_decide", _status, [_h, c_int32, c_void_p, c_void_p], _check_match),
    ("tp_match_pass_attrs", _status, [_h, c_int32, c_void_p, c_int32], _check_match),
    ("tp_match_outcomes", _status, [_h, c_void_p, c_int32, POINTER(c_int32)], _check_match),
    ("tp_match_set_pass_model", _status, [_h, c_int32, c_void_p, c_int32], _check_match),
    ("tp_match_trainer_ball", _status, [_h, c_float, c_float, c_float, c_float], _check_match),
    ("tp_match_trainer_player", _status, [_h, c_int32, c_float, c_float, c_float, c_float, c_float], _check_match),
    ("tp_match_trainer_mode", _status, [_h, c_int32, c_int32], _check_match),
    ("tp_match_world_model", _status, [_h, c_int32, POINTER(WorldModel)], _check_match),
    ("tp_match_world_models", _status, [_h, c_void_p, c_int32, c_void_p], _check_match),
    ("tp_match_recording", _status, [_h, c_int32, c_void_p, c_int32, POINTER(c_int32), POINTER(c_int32)],
     _check_match),
    ("tp_drill_def_default", _status, [c_void_p, c_int32], _check_plain),
    ("tp_drills_run", _status, [c_void_p, c_int64, c_int32, c_void_p, c_void_p, c_void_p, c_void_p, ctypes.c_char_p,
                                c_size_t], None),
    ("tp_bench_floor", _status, [c_void_p, c_int32, c_uint64, POINTER(c_double), POINTER(c_uint64)], _check_plain),
    ("tp_clock_seconds", c_double, [], None),
]

for _name, _res, _args, _errcheck in _FUNCTIONS:
    _f = getattr(lib, _name)
    _f.restype = _res
    _f.argtypes = _args
    if _errcheck is not None:
        _f.errcheck = _errcheck

if lib.tp_abi_version() != ABI_VERSION:
    raise ImportError(f"tpot: the core library has ABI version {lib.tp_abi_version()}, this binding needs "
                      f"{ABI_VERSION}: rebuild the package (pip install .)")


def _read_params() -> list[ParamInfo]:
    out = []
    info = _ParamInfoC()
    for i in range(lib.tp_param_count()):
        lib.tp_param_info_get(i, ctypes.byref(info))
        kind = chr(info.type)
        out.append(ParamInfo(info.name.decode(), info.unit.decode(), info.doc.decode(), kind, info.offset,
                             info.min, info.max, {"rcss-1998": info.preset_default[0],
                                                  "rcss-19": info.preset_default[1]}))
    return out


PARAMS: list[ParamInfo] = _read_params()
PARAM_BY_NAME = {p.name: p for p in PARAMS}


class Params(ctypes.Structure):
    """tp_params, laid out from the library's own table (params.inc), so the two cannot disagree."""

    _fields_ = [(p.name, c_float if p.type == "f" else c_int32) for p in sorted(PARAMS, key=lambda p: p.offset)]


class MatchDef(ctypes.Structure):
    _fields_ = [("params", Params), ("team", TeamDef * 2), ("seed", c_uint64), ("record", c_int32),
                ("start_before_kick_off", c_int32)]


class DrillDef(ctypes.Structure):
    _fields_ = [("params", Params), ("seed", c_uint64), ("n_mates_min", c_int32), ("n_mates_max", c_int32),
                ("n_opps_min", c_int32), ("n_opps_max", c_int32), ("region_min", c_float * 2),
                ("region_max", c_float * 2), ("radius", c_float), ("n_targets", c_int32),
                ("targets", (c_float * 2) * MAX_TARGETS), ("target_mode", c_int32), ("warmup_cycles", c_int32),
                ("reach_radius_x100", c_int32), ("pressure_percent", c_int32), ("max_cycles", c_int32)]


def _check_sizes() -> None:
    for which, cls in enumerate([Params, TeamDef, MatchDef, State, Command, Event, RunInfo, Decision, Outcome,
                                 Frame, WorldModel, DrillDef, PassModelNode]):
        expected = lib.tp_sizeof(which)
        if expected != ctypes.sizeof(cls):
            raise ImportError(f"tpot: struct {cls.__name__} is {ctypes.sizeof(cls)} bytes here but {expected} in the "
                              "core library: the binding and the library do not match; rebuild (pip install .)")
    for p in PARAMS:
        if getattr(Params, p.name).offset != p.offset:
            raise ImportError(f"tpot: parameter {p.name} is misplaced in the Params layout")


_check_sizes()


# ---- the match handle ---------------------------------------------------------------------------


class MatchHandle:
    """Owns one tp_match *; destroys it when the last reference goes. Views keep this object alive."""

    __slots__ = ("ptr", "__weakref__")

    def __init__(self, match_def: MatchDef):
        ptr = c_void_p()
        err = ctypes.create_string_buffer(ERROR_LEN)
        status = lib.tp_match_create(ctypes.byref(match_def), ctypes.byref(ptr), err, ERROR_LEN)
        if status != TP_OK:
            raise CoreError(STATUS_NAMES.get(status, str(status)), err.value.decode())
        self.ptr = ptr

    def __del__(self):
        ptr = getattr(self, "ptr", None)
        if ptr:
            lib.tp_match_destroy(ptr)
            self.ptr = None


def state_struct(handle: MatchHandle) -> State:
    """The match's tp_state, in place. The returned struct (and every array made from it) keeps handle alive."""
    st = lib.tp_match_state(handle.ptr).contents
    st._owner = handle
    return st


def view(ctypes_array, dtype=None) -> np.ndarray:
    """A read-only numpy view of a ctypes array inside a struct (whose owner it keeps alive)."""
    arr = np.ctypeslib.as_array(ctypes_array)
    if dtype is not None:
        arr = arr.view(dtype)
    arr.flags.writeable = False
    return arr


def decisions_struct(handle: MatchHandle):
    arr = lib.tp_match_decisions(handle.ptr).contents
    arr._owner = handle
    return arr


def new_match_def(preset: str = "rcss-1998") -> MatchDef:
    d = MatchDef()
    lib.tp_match_def_default(ctypes.byref(d), PRESETS[preset])
    return d


def new_drill_def(preset: str = "rcss-1998") -> DrillDef:
    d = DrillDef()
    lib.tp_drill_def_default(ctypes.byref(d), PRESETS[preset])
    return d


def validate_params(params: Params) -> None:
    err = ctypes.create_string_buffer(ERROR_LEN)
    status = lib.tp_params_validate(ctypes.byref(params), err, ERROR_LEN)
    if status != TP_OK:
        raise CoreError(STATUS_NAMES.get(status, str(status)), err.value.decode())


def run_drills(drill_def: DrillDef, first: int, n: int):
    """Runs drills first..first+n-1; returns (attrs [n, 200] float32, labels [n] int32, heur [n], cycles [n])."""
    attrs = np.zeros((n, NUM_PASS_ATTRS), np.float32)
    labels = np.zeros(n, np.int32)
    heur = np.zeros(n, np.float32)
    cycles = np.zeros(n, np.int32)
    err = ctypes.create_string_buffer(ERROR_LEN)
    status = lib.tp_drills_run(ctypes.byref(drill_def), first, n, attrs.ctypes.data, labels.ctypes.data,
                               heur.ctypes.data, cycles.ctypes.data, err, ERROR_LEN)
    if status != TP_OK:
        raise CoreError(STATUS_NAMES.get(status, str(status)), err.value.decode())
    return attrs, labels, heur, cycles


def bench_floor(params: Params, cycles: int, seed: int) -> tuple[float, int]:
    seconds = c_double()
    h = c_uint64()
    lib.tp_bench_floor(ctypes.byref(params), cycles, seed, ctypes.byref(seconds), ctypes.byref(h))
    return seconds.value, h.value


def version() -> str:
    return lib.tp_version_string().decode()
