"""A soccer match in the core: teams, parameters, stepping, decision points, events and outcomes.

    >>> from tpot.match import Match, Team
    >>> m = Match(Team("random"), Team("switching"), seed=1)
    >>> m.play()                       # both teams native: one call runs the whole game
    >>> m.score
    (3, 1)

Everything the core owns is reached through views: ``m.state`` is the live ``tp_state`` (its arrays are
read-only numpy views, rewritten in place each cycle). Coordinates are metres in the field frame
(team 0 attacks +x in the first half); decisions and outcomes are in the acting team's frame.

A match belongs to the thread that made it (another thread's call raises CoreError). ``m.close()``
(or ``with Match(...) as m:``) releases it; afterwards its methods and ``m.state`` raise. A numpy view
taken from ``m.state`` before the close keeps the core's memory alive (showing the last state) until
the view goes, so nothing ever reads freed memory.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from . import _core
from ._core import CoreError
from .numbers import NumberError, number

__all__ = ["Match", "Team", "Params", "RunResult", "CoreError", "param_table", "make_params", "DEFAULT_TARGETS",
           "DEFAULT_FORMATION"]

PRESETS = tuple(_core.PRESETS)


def param_table() -> list[_core.ParamInfo]:
    """Every parameter of the core with its unit, range, documentation and preset defaults."""
    return list(_core.PARAMS)


def _suggest(name: str, options) -> str:
    close = difflib.get_close_matches(name, list(options), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def make_params(preset: str = "rcss-1998", overrides: Mapping[str, float] | None = None) -> _core.Params:
    """The preset's parameters with overrides applied and checked (CoreError / KeyError / ValueError)."""
    if preset not in _core.PRESETS:
        raise ValueError(f"unknown preset {preset!r}; choose one of {', '.join(_core.PRESETS)}"
                         f"{_suggest(preset, _core.PRESETS)}")
    d = _core.new_match_def(preset)
    params = d.params
    for name, value in (overrides or {}).items():
        info = _core.PARAM_BY_NAME.get(name)
        if info is None:
            raise KeyError(f"unknown parameter {name!r}{_suggest(name, _core.PARAM_BY_NAME)}")
        try:
            v = number(value, integer=info.type == "i", ctype="int32" if info.type == "i" else "float")
        except NumberError as e:
            raise ValueError(f"parameter {name} {e}") from None
        if not (info.min <= v <= info.max):
            unit = f" {info.unit}" if info.unit else ""
            raise ValueError(f"parameter {name} = {value} is outside [{info.min:g}, {info.max:g}]{unit}")
        setattr(params, name, v)
    _core.validate_params(params)
    return params


Params = _core.Params

_DEFAULT_TEAM = _core.new_match_def().team[0]
DEFAULT_FORMATION = np.array([list(p) for p in _DEFAULT_TEAM.formation], np.float32)
DEFAULT_TARGETS = np.array([list(p) for p in _DEFAULT_TEAM.targets][:_DEFAULT_TEAM.n_targets], np.float32)
# The switching team's choice of receiver up its side (tp_team_def.pass_choice): the most advanced teammate
# ahead whose kick line is clear (heur_threshold), or the most advanced one its pass model rates a likely
# success (CMUnited's PC_DT_Thresh; the team needs a pass model, tpot.teams loads it).
PASS_CHOICES = {"clear-line": 0, "pass-model": 1}


@dataclass
class Team:
    """How one side is played.

    kind: one of the core's team kinds (``_core.TEAM_KINDS``): ``commands`` (raw commands from
    :meth:`Match.step`), ``external`` (decisions answered from Python), or a scripted kind played by the
    core (``_core.SCRIPTED_KINDS``: ``idle``, ``random``, ``switching``, ``forward``, ...).
    formation: 11 home positions, team frame (default 4-3-3); targets: the kick targets = the actions
    (default the 8 markers of Fig. 1(a)).
    """

    kind: str = "random"
    formation: Sequence[Sequence[float]] | None = None
    targets: Sequence[Sequence[float]] | None = None
    goalie: int = 0
    view: str = "normal"
    switch_interval_cycles: int = 0
    record_outcomes: bool | None = None
    perfect_vision: bool = False
    active: Sequence[int] | None = None
    t_lim_cycles: int = 300
    sample_cycles: int = 10
    shoot_range: float = 20.0
    heur_threshold: float = 0.5
    pass_choice: str = "clear-line"    # switching: its receiver by a clear kick line, or by the pass model
    name: str = ""

    def fill(self, td: _core.TeamDef, pitch_scale: tuple[float, float]) -> None:
        if self.kind not in _core.TEAM_KINDS:
            raise ValueError(f"unknown team kind {self.kind!r}{_suggest(self.kind, _core.TEAM_KINDS)}")
        if self.view not in _core.VIEW_MODES:
            raise ValueError(f"unknown view {self.view!r}{_suggest(self.view, _core.VIEW_MODES)}")
        td.kind = _core.TEAM_KINDS[self.kind]
        td.goalie = _core.check_int(self.goalie, "goalie")
        td.view_mode = _core.VIEW_MODES[self.view]
        td.switch_interval_cycles = _core.check_int(self.switch_interval_cycles, "switch_interval_cycles")
        rec = self.kind == "external" if self.record_outcomes is None else bool(self.record_outcomes)
        td.record_outcomes = int(rec)
        td.perfect_vision = int(bool(self.perfect_vision))
        td.t_lim_cycles = _core.check_int(self.t_lim_cycles, "t_lim_cycles")
        td.sample_cycles = _core.check_int(self.sample_cycles, "sample_cycles")
        td.shoot_range = _core.check_float(self.shoot_range, "shoot_range")
        td.heur_threshold = _core.check_float(self.heur_threshold, "heur_threshold")
        if self.pass_choice not in PASS_CHOICES:
            raise ValueError(f"unknown pass_choice {self.pass_choice!r}{_suggest(self.pass_choice, PASS_CHOICES)}")
        td.pass_choice = PASS_CHOICES[self.pass_choice]
        if self.active is not None:
            mask = 0
            for f in self.active:
                f = _core.check_int(f, "active position", 0, _core.TEAM_SIZE - 1)
                mask |= 1 << f
            if mask == 0:
                raise ValueError("a team needs at least one active position")
            td.active = mask
        sx, sy = pitch_scale
        formation = self.formation if self.formation is not None else DEFAULT_FORMATION * (sx, sy)
        targets = self.targets if self.targets is not None else DEFAULT_TARGETS * (sx, sy)
        f = np.asarray(formation, np.float64)
        if f.shape != (_core.TEAM_SIZE, 2):
            raise ValueError(f"formation must be 11 (x, y) positions, got shape {f.shape}")
        for row, (x, y) in zip(td.formation, f.tolist()):   # plain floats: f[k, 0] makes a numpy scalar
            row[0], row[1] = x, y
        t = np.asarray(targets, np.float64)
        if t.ndim != 2 or t.shape[1] != 2 or not 1 <= len(t) <= _core.MAX_TARGETS:
            raise ValueError(f"targets must be 1..{_core.MAX_TARGETS} (x, y) points, got shape {t.shape}")
        td.n_targets = len(t)
        for row, (x, y) in zip(td.targets, t.tolist()):
            row[0], row[1] = x, y


@dataclass
class RunResult:
    reason: str             # "cycles", "decision" or "game_over"
    cycles_run: int
    n_decisions: int
    n_outcomes: int
    decisions: np.ndarray = field(repr=False, default=None)  # structured array view, len n_decisions


class Match:
    """One game between two teams in the core (a context manager: ``with Match(...) as m:`` closes it)."""

    def __init__(self, home: Team | str = "random", away: Team | str = "random", *, preset: str = "rcss-1998",
                 params: Mapping[str, float] | _core.Params | None = None, seed: int = 0, record: bool = False,
                 start_before_kick_off: bool = False):
        home = Team(home) if isinstance(home, str) else home
        away = Team(away) if isinstance(away, str) else away
        if preset not in _core.PRESETS:
            raise ValueError(f"unknown preset {preset!r}; choose one of {', '.join(_core.PRESETS)}"
                             f"{_suggest(preset, _core.PRESETS)}")
        d = _core.new_match_def(preset)
        _core.set_params(d, params if isinstance(params, _core.Params) else make_params(preset, params))
        # Default formations and targets follow the pitch's size.
        scale = (d.params.pitch_length / 105.0, d.params.pitch_width / 68.0)
        for k, team in enumerate((home, away)):
            team.fill(d.team[k], scale)
        d.seed = _core.check_int(seed, "seed", 0, _core.UINT64_MAX)
        d.record = int(bool(record))
        d.start_before_kick_off = int(bool(start_before_kick_off))
        self.teams = (home, away)
        self.preset = preset
        self._def = d
        self._handle = _core.MatchHandle(d)
        self._state = self._handle.state()
        self._decisions = self._handle.decisions()
        self._slots = None
        self._run_info = self._handle.info
        self._actions = self._handle.actions
        self._features = self._handle.features
        self._views = None        # the state property's MatchState, made when first asked (a game never asks)

    # ---- closing ----
    def close(self) -> None:
        """Releases the match in the core (idempotent); afterwards its methods and ``state`` raise."""
        if self._handle is _core.CLOSED:
            return
        self._handle = _core.CLOSED
        self._state = _core.CLOSED
        self._decisions = None
        self._slots = None
        if self._views is not None:
            self._views._close()

    @property
    def state(self) -> "MatchState":
        """The live tp_state: read-only numpy views of its arrays (:class:`MatchState`), bound once, on first use
        (binding its 13 views costs ~25 us, a tenth of making the match)."""
        if self._views is None:
            self._views = MatchState(self._state)     # after close: the closed handle raises
        return self._views

    @property
    def closed(self) -> bool:
        return self._handle is _core.CLOSED

    def __enter__(self) -> "Match":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ---- basic facts ----
    @property
    def params(self) -> _core.Params:
        return self._def.params

    @property
    def cycle(self) -> int:
        return self._state.cycle

    @property
    def score(self) -> tuple[int, int]:
        return self._state.score[0], self._state.score[1]

    @property
    def play_mode(self) -> str:
        return _core.MODE_NAMES[self._state.play_mode]

    @property
    def game_over(self) -> bool:
        return bool(self._state.game_over)

    @property
    def hash(self) -> int:
        return self._handle.hash()

    # ---- running ----
    @staticmethod
    def commands(n_cycles: int = 1) -> np.ndarray:
        """An all-``none`` command buffer [n_cycles, 22] (fields kind, a, b, neck) to fill in."""
        return np.zeros((n_cycles, _core.NUM_PLAYERS), _core.COMMAND_DTYPE)

    def step(self, commands: np.ndarray | None = None, cycles: int | None = None) -> None:
        """Runs cycles with a command buffer [n, 22] (or, for native teams only, ``commands=None``)."""
        if commands is None:
            self._handle.step(None, 1 if cycles is None else cycles)
            return
        buf = np.ascontiguousarray(commands, _core.COMMAND_DTYPE)
        if buf.ndim == 1:
            buf = buf.reshape(1, -1)
        if buf.ndim != 2 or buf.shape[1] != _core.NUM_PLAYERS:
            raise ValueError(f"commands must have shape (n_cycles, 22), got {buf.shape}")
        n = buf.shape[0] if cycles is None else _core.check_int(cycles, "cycles", 0, buf.shape[0])
        self._handle.step(buf, n)

    def run(self, max_cycles: int = 1 << 30) -> RunResult:
        """Runs with the teams' brains until a decision is pending, max_cycles have run, or the game ends."""
        info = self._handle.run(max_cycles)
        return RunResult(_core.RUN_REASONS[info.reason], info.cycles_run, info.n_decisions, info.n_outcomes,
                         self._decisions[:info.n_decisions])

    def run_raw(self, max_cycles: int = 1 << 30) -> _core.RunInfo:
        """:meth:`run` without building a result object (the decision loop's fast path)."""
        return self._handle.run(max_cycles)

    @property
    def decisions(self) -> np.ndarray:
        """All 22 decision slots (structured, read-only); the first ``n_decisions`` of the last run are live."""
        if self._decisions is None:
            raise CoreError("TP_ERR_STATE", "the match is closed")
        return self._decisions

    @property
    def decision_slots(self) -> "DecisionSlots":
        """:attr:`decisions` read as plain Python numbers (:class:`DecisionSlots`, made once per match)."""
        if self._decisions is None:
            raise CoreError("TP_ERR_STATE", "the match is closed")
        if self._slots is None:
            self._slots = DecisionSlots(self._decisions)
        return self._slots

    def decide(self, actions: Sequence[int], features: Sequence[int] | None = None) -> None:
        """Answers the pending decisions in order (actions index the team's targets)."""
        n = len(actions)
        if n > _core.NUM_PLAYERS:
            raise ValueError(f"more answers ({n}) than players ({_core.NUM_PLAYERS})")
        if isinstance(actions, np.ndarray) or isinstance(features, np.ndarray):
            _core.int32_array(actions, "actions", self._actions, n)     # numpy would wrap other integer dtypes
            _core.int32_array(0 if features is None else features, "features", self._features, n)
        else:
            try:
                self._actions[:n] = actions
                self._features[:n] = 0 if features is None else features
            except (OverflowError, TypeError, ValueError) as e:
                raise ValueError(f"actions and features must be integers within [{_core.INT32_MIN}, "
                                 f"{_core.INT32_MAX}]: {' '.join(str(e).split())}") from None
        self._handle.decide(n)

    def answer_buffers(self) -> tuple[memoryview, memoryview]:
        """The two int32 buffers (22 slots each: actions, features) that :meth:`decide` fills, as memoryviews:
        the decision loop writes answer k into slot k and calls :meth:`decide_buffered`, with no list or
        numpy conversion per decision (a value outside int32 raises ValueError as it is written)."""
        return memoryview(self._actions), memoryview(self._features)

    def decide_buffered(self, n: int) -> None:
        """Answers the n pending decisions with what :meth:`answer_buffers` hold in their first n slots (the
        handle checks n)."""
        self._handle.decide(n)

    def pass_attributes(self, k: int) -> np.ndarray:
        """The [n_targets, 200] pass attributes of pending decision k."""
        out = np.zeros((_core.MAX_TARGETS, _core.NUM_PASS_ATTRS), np.float32)
        self._handle.pass_attrs(k, out)            # the core checks that decision k is pending
        return out[:int(self.decisions[k]["n_targets"])]

    def play(self, decide=None) -> tuple[int, int]:
        """Plays the game to its end. ``decide(match, decisions) -> actions`` answers external teams."""
        while True:
            info = self.run_raw()
            if info.reason == _core.RUN_DECISION:
                if decide is None:
                    raise RuntimeError("an external team needs a decide function")
                self.decide(decide(self, self._decisions[:info.n_decisions]))
            elif info.reason == _core.RUN_GAME_OVER:
                return self.score

    # ---- what happened ----
    def events(self, capacity: int = 4096) -> np.ndarray:
        """Takes the queued events (structured array: cycle, kind, team, player, mode, x, y, a, b, speed,
        info; see tp_event)."""
        return self._handle.events(capacity)

    def counters(self) -> dict:
        """The game's counters so far (tp_counters): cycles by play mode, the play_on player-speed histogram
        (0.01 m/cycle bins), the ball's nearest player's dashes, the goalies' catch commands, the cycles Box2D
        stepped (in the others no bodies touched: box2d_every_cycle)."""
        c = self._handle.counters()
        return {
            "cycles_by_mode": {name: int(c.cycles_by_mode[k]) for k, name in enumerate(_core.MODE_NAMES)},
            "player_speed": np.ctypeslib.as_array(c.player_speed).copy(),
            "nearest_cycles": int(c.nearest_cycles), "nearest_dash": int(c.nearest_dash),
            "nearest_reduced_dash": int(c.nearest_reduced_dash), "catch_commands": int(c.catch_commands),
            "box2d_cycles": int(c.box2d_cycles),
        }

    def timers(self) -> dict:
        """Where the core's time went so far (tp_timers): seconds of wall time per phase (_core.PHASE_NAMES:
        physics, referee, perception, world_model, skills, decisions, records, other), summed from the
        match's creation. They cover the time inside the core's create, step, run and decide calls; the
        caller's time between those calls is not in them. Unlike the counters, they vary from run to run."""
        t = self._handle.timers()
        return {name: float(t.seconds[k]) for k, name in enumerate(_core.PHASE_NAMES)}

    def outcomes(self, capacity: int = 256) -> np.ndarray:
        """Takes the closed action-outcome records (structured array, see tp_outcome)."""
        return self._handle.outcomes(capacity)

    def outcome_rows(self, capacity: int = 256) -> list[tuple]:
        """:meth:`outcomes` as plain tuples in tp_outcome's field order (``_core.OUTCOME_DTYPE.names``): the
        decision loop's fast path."""
        return self._handle.outcome_rows(capacity)

    def recording(self) -> np.ndarray:
        """Every recorded frame so far (needs ``record=True``)."""
        return self._handle.recording()

    def recorded_commands(self) -> np.ndarray:
        """The commands the players gave beside the recording (needs ``record=True``): [frames - 1][22] of
        ``_core.COMMAND_DTYPE``, row k what each player gave at frame k (tpot.replay.write_rcl)."""
        return self._handle.recorded_commands()

    def world_model(self, player: int) -> dict:
        """A copy of one player's world model (field frame)."""
        wm = self._handle.world_model(player)
        return {
            "self_pos": np.array(wm.self_pos), "self_body": wm.self_body, "self_neck": wm.self_neck,
            "ball_pos": np.array(wm.ball_pos), "ball_vel": np.array(wm.ball_vel), "ball_conf": wm.ball_conf,
            "ball_seen_cycle": wm.ball_seen_cycle,
            "player_pos": np.array(wm.player_pos), "player_conf": np.array(wm.player_conf),
            "player_seen_cycle": np.array(wm.player_seen_cycle),
            "sights": wm.sights,
        }

    def world_models(self, players, out: np.ndarray | None = None) -> np.ndarray:
        """The world models of several players in one call (structured array of tp_world_model, field frame);
        pass `out` (a buffer of WORLD_MODEL_DTYPE) to have it refilled in place."""
        idx = np.zeros(len(players), np.int32)
        _core.int32_array(players, "players", idx, len(idx))
        if out is None:
            out = np.zeros(len(idx), _core.WORLD_MODEL_DTYPE)
        elif out.dtype != _core.WORLD_MODEL_DTYPE or len(out) < len(idx) or not out.flags.c_contiguous:
            raise ValueError("out must be a contiguous WORLD_MODEL_DTYPE buffer at least as long as players")
        self._handle.world_models(idx, out)
        return out[:len(idx)]

    def targets(self, team: int) -> np.ndarray:
        """A team's kick targets (its actions), team frame, [n_targets, 2]."""
        td = self._def.team[_core.check_int(team, "team", 0, 1)]
        return np.array([[td.targets[k][0], td.targets[k][1]] for k in range(td.n_targets)], np.float32)

    def set_pass_model(self, team: int, nodes: np.ndarray | None) -> None:
        """Loads a pass-evaluation tree (structured array of tp_pass_model_node) for one team; None removes it."""
        if nodes is None or len(nodes) == 0:
            self._handle.set_pass_model(team, None)
            return
        self._handle.set_pass_model(team, np.ascontiguousarray(nodes, _core.PASS_NODE_DTYPE))

    # ---- the trainer (constructed scenarios) ----
    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self._handle.trainer_ball(x, y, vx, vy)

    def place_player(self, player: int, x: float, y: float, vx: float = 0.0, vy: float = 0.0,
                     body: float = 0.0) -> None:
        self._handle.trainer_player(player, x, y, vx, vy, body)

    def set_play_mode(self, mode: str, team: int = -1) -> None:
        if not isinstance(mode, str) or mode not in _core.MODE:
            raise ValueError(f"unknown play mode {mode!r}{_suggest(str(mode), _core.MODE)}")
        self._handle.trainer_mode(_core.MODE[mode], team)


class DecisionSlots:
    """The 22 decision slots (tp_decision) read as plain Python numbers through memoryviews of the slots'
    memory, bound once: the decision loop's fast path (a field of a structured numpy record costs about a
    microsecond to read; a slot's field here, a tenth of that). Each scalar field is a column indexed by
    slot (``slots.position[k]``, ``slots.team[k]``, ``slots.ball_conf[k]``, ...); an array field's values
    come from ``floats(k, name, n)``. ``records`` is the same memory as Match.decisions; the first
    ``n_decisions`` slots of the last run are live."""

    def __init__(self, records: np.ndarray):
        dtype = records.dtype
        if dtype.itemsize % 4 or not records.flags.c_contiguous:
            raise ValueError("decision slots must be contiguous records of 4-byte fields")
        self.records = records
        self._floats = memoryview(records.view(np.uint8).reshape(-1)).cast("f")
        self._stride = dtype.itemsize // 4
        self._arrays = {}            # array field -> (its first 4-byte word in a record, its float32 values)
        for name, (field_dtype, offset, *_) in dtype.fields.items():
            base = field_dtype
            while base.subdtype is not None:    # [11][2] floats are a subarray of subarrays
                base = base.subdtype[0]
            if base not in (np.int32, np.float32) or offset % 4:
                raise ValueError(f"decision field {name} is not made of aligned int32 or float32 values")
            if field_dtype.shape:
                if base == np.float32:
                    self._arrays[name] = (offset // 4, field_dtype.itemsize // 4)
            else:
                setattr(self, name, memoryview(records[name]))    # a column: strided over the slots

    def floats(self, k: int, name: str, n: int) -> list[float]:
        """The first n values of float32 array field `name` of slot k (heur, dt_success: one per kick
        target; a [.][2] field flat, x then y)."""
        at, size = self._arrays[name]
        if not 0 <= n <= size:
            raise ValueError(f"decision field {name} has {size} values, not {n}")
        i = k * self._stride + at
        return self._floats[i:i + n].tolist()

    def record(self, k: int) -> np.void:
        """Slot k as a structured record (what Match.decisions[k] is)."""
        return self.records[k]


class MatchState:
    """Read-only numpy views of the live tp_state (no copies; they keep the match's memory alive)."""

    _ARRAYS = ("player_pos", "player_vel", "player_body", "player_neck", "player_stamina", "player_effort",
               "player_recovery", "ball_pos", "ball_vel", "player_active", "player_kicked", "score", "attack_sign")
    _SCALARS = ("cycle", "half", "play_mode", "mode_team", "mode_cycles", "last_touch", "game_over", "substeps")

    def __init__(self, st: _core.State):
        self._st = st
        for name in self._ARRAYS:
            setattr(self, name, _core.view(getattr(st, name)))

    def _close(self) -> None:
        for name in self._ARRAYS:
            delattr(self, name)
        self._st = _core.CLOSED

    def __getattr__(self, name):
        if name in MatchState._SCALARS or name in MatchState._ARRAYS:
            return getattr(self._st, name)     # after close: the closed handle raises
        raise AttributeError(name)
