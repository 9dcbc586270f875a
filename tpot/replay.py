"""Match replays: a recording of the core kept compactly on disk, and the RoboCup ``.rcg`` log format.

    >>> from tpot.match import Match
    >>> from tpot.replay import Replay, write_rcg, read_rcg
    >>> m = Match("random", "switching", seed=1, record=True)
    >>> m.play()
    >>> rep = Replay.from_match(m, seed=1)  # frames + what a viewer needs (team names, pitch, timing)
    >>> rep.save("game.replay.npz")         # about 50 bytes per cycle
    >>> rep = Replay.load("game.replay.npz")
    >>> write_rcg(rep, "game.rcg")          # rcssmonitor / soccerwindow2 play it
    >>> log = read_rcg("game.rcg")          # and it parses back (log.ball, log.players, log.playmodes, ...)

A replay is the core's ``tp_frame`` per cycle (``_core.FRAME_DTYPE``: cycle, play mode and its team,
score, ball and 22 player positions in cm, body and neck in degrees, stamina) in the **field frame**
(metres ×100, x along the length, y to the left of team 0's first attack, angles counter-clockwise),
plus a JSON header (:data:`REPLAY_FORMAT`): team names, the match's parameters, seed, preset and any
caller's notes (a league's run, phase and game).

On disk (``.npz``, numpy's zip of arrays, deflated) each field is a column, each series in it (a
player's x, say) stored as its first value followed by cycle-to-cycle differences (wrapping integer
arithmetic, so the round trip is exact). Positions move a few centimetres per cycle, so the
differences are small: a 6000-cycle game takes about 50 bytes per cycle, a fifth of ``tp_frame``.

The ``.rcg`` writer emits the text log of rcssserver's monitor protocol 5 (``ULG5``): ``server_param``,
``player_param`` and ``player_type`` headers, ``(team ...)`` and ``(playmode ...)`` lines when they
change and one ``(show ...)`` line per cycle. Two conversions make a monitor draw what happened:

- rcssserver's global frame has y pointing *down* the screen and angles clockwise, so y and all
  angles change sign;
- rcssserver teams never change ends, so in a half where team 0 attacks -x the whole picture is
  turned by 180 degrees: team 0 is always ``l`` on the left, team 1 always ``r``.
"""

from __future__ import annotations

import gzip
import json
import os
import re
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _core
from .match import make_params
from .numbers import is_number, shown

__all__ = ["Replay", "ReplayError", "RcgLog", "RclCommand", "write_rcg", "read_rcg", "write_rcl", "read_rcl",
           "command_text", "REPLAY_FORMAT", "RCG_PLAYMODES", "team0_attack_sign"]

REPLAY_FORMAT = "tpot-replay"
REPLAY_VERSION = 1
# Fields of tp_frame stored as columns (``reserved`` is not).
_COLUMNS = ("cycle", "play_mode", "mode_team", "score", "ball", "pos", "body", "neck", "stamina", "flags")


class ReplayError(Exception):
    """A replay or .rcg file that is missing, not a replay, or damaged."""


def _params_dict(params) -> dict:
    return {p.name: (int(getattr(params, p.name)) if p.type == "i" else round(float(getattr(params, p.name)), 6))
            for p in _core.PARAMS}


def _team_label(team) -> str:
    return getattr(team, "name", "") or getattr(team, "kind", "") or "team"


@dataclass
class Replay:
    """One recorded match: ``frames`` (structured, ``_core.FRAME_DTYPE``, one per cycle) and ``meta``.

    meta keys: ``teams`` (home, away names), ``params`` (every core parameter, by name, in its unit),
    ``preset``, ``seed``, ``goalies`` (formation index of each team's goalie), ``notes`` (free JSON).
    """

    frames: np.ndarray
    meta: dict = field(default_factory=dict)

    # ---- making one ----
    @classmethod
    def from_match(cls, match, *, seed: int | None = None, names: tuple[str, str] | None = None,
                   notes: dict | None = None) -> "Replay":
        """The recording of a :class:`tpot.match.Match` made with ``record=True`` (``seed``: the one it was
        made with, kept in the header)."""
        frames = match.recording()
        if len(frames) == 0:
            raise ReplayError("the match recorded no frames: create it with Match(..., record=True)")
        home, away = match.teams
        return cls.from_frames(frames, params=match.params, preset=match.preset, seed=seed,
                               names=names or (_team_label(home), _team_label(away)),
                               goalies=(int(home.goalie), int(away.goalie)), notes=notes)

    @classmethod
    def from_frames(cls, frames: np.ndarray, *, params=None, preset: str = "rcss-1998",
                    overrides: dict | None = None, seed: int | None = None, names: tuple[str, str] = ("home", "away"),
                    goalies: tuple[int, int] = (0, 0), notes: dict | None = None) -> "Replay":
        """A replay of frames (e.g. ``tpot.game.play_game(..., record=True).recording``). ``params``: the
        match's ``_core.Params``; else the preset's with ``overrides`` (what play_game was given)."""
        if params is None:
            params = make_params(preset, overrides)
        frames = np.ascontiguousarray(frames, _core.FRAME_DTYPE)
        meta = {"format": REPLAY_FORMAT, "version": REPLAY_VERSION, "teams": [str(names[0]), str(names[1])],
                "preset": preset, "seed": None if seed is None else int(seed),
                "goalies": [int(goalies[0]), int(goalies[1])], "params": _params_dict(params),
                "notes": dict(notes or {})}
        return cls(frames, meta)

    @classmethod
    def from_rcg(cls, path: str | os.PathLike, *, preset: str = "rcss-1998", overrides: dict | None = None) -> "Replay":
        """A game log of rcssserver (.rcg, plain or gzip; a league's ``server: rcssserver`` keeps one per
        game) as a replay: the server's frame (y down, clockwise) turned into the core's (y up,
        counter-clockwise), team 0 the left team, which rcssserver never moves to the other end."""
        log = read_rcg(path)
        n = len(log.times)
        if n == 0:
            raise ReplayError(f"{path}: the game log has no show lines")
        frames = np.zeros(n, _core.FRAME_DTYPE)
        frames["cycle"] = log.times
        words = {v.replace("_{s}", ""): k for k, v in RCG_PLAYMODES.items()}
        modes = sorted(log.playmodes)
        scores = sorted((t, sl, sr) for t, _, _, sl, sr in log.teams)
        mi = si = 0
        mode, team, score = _core.MODE["before_kick_off"], -1, (0, 0)
        for k, t in enumerate(log.times):
            while mi < len(modes) and modes[mi][0] <= t:
                word = modes[mi][1]
                side = word[-2:] if word[-2:] in ("_l", "_r") else ""
                base = word[:-2] if side else word
                if base.startswith("goal_") and base[5:6] in ("l", "r"):   # goal_l_1 (older logs)
                    base, side = "goal", "_" + base[5]
                name = words.get(base)
                if name is not None:
                    mode, team = _core.MODE[name], ("_l", "_r").index(side) if side else -1
                mi += 1
            while si < len(scores) and scores[si][0] <= t:
                score = scores[si][1:]
                si += 1
            frames["play_mode"][k], frames["mode_team"][k] = mode, team
            frames["score"][k] = score
        frames["ball"] = np.round(np.stack([log.ball[:, 0], -log.ball[:, 1]], axis=1) * 100)
        frames["pos"] = np.round(np.stack([log.players[..., 0], -log.players[..., 1]], axis=2) * 100)
        frames["body"] = np.round(-log.body)
        frames["neck"] = np.round(-log.neck)
        frames["stamina"] = np.clip(np.round(log.stamina), -32768, 32767)
        names = (log.teams[-1][1], log.teams[-1][2]) if log.teams else ("left", "right")
        rep = cls.from_frames(frames, preset=preset, overrides={**(overrides or {}), "side_change": 0},
                              names=names, notes={"source": "rcssserver", "rcg": str(path)})
        return rep

    # ---- facts a viewer needs ----
    @property
    def teams(self) -> tuple[str, str]:
        return tuple(self.meta["teams"])

    @property
    def params(self) -> dict:
        return self.meta["params"]

    @property
    def final_score(self) -> tuple[int, int]:
        s = self.frames[-1]["score"]
        return int(s[0]), int(s[1])

    def attack_sign(self) -> np.ndarray:
        """Per frame, +1 where team 0 attacks +x, -1 where it attacks -x."""
        return team0_attack_sign(self.frames["cycle"], self.params)

    # ---- on disk ----
    def save(self, path: str | os.PathLike) -> Path:
        """Writes ``path`` (.npz, compressed columns of differences; see the module's doc), whole or not at
        all (a temporary file renamed)."""
        path = Path(path)
        cols = {}
        for name in _COLUMNS:
            a = np.ascontiguousarray(self.frames[name])
            d = a.copy()
            if len(a) > 1:
                d[1:] = a[1:] - a[:-1]          # wraps in the column's integer type: exact round trip
            cols[name] = np.ascontiguousarray(np.moveaxis(d, 0, -1))   # each series contiguous in time
        header = np.frombuffer(json.dumps(self.meta, separators=(",", ":")).encode(), np.uint8)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            with open(tmp, "wb") as f:
                np.savez_compressed(f, meta=header, **cols)
            os.replace(tmp, path)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        return path

    @classmethod
    def load(cls, path: str | os.PathLike) -> "Replay":
        """Reads a file written by :meth:`save` (ReplayError if it is not one). The zip's entries are
        checked before they are unpacked: only the header and the columns, at most MAX_FRAMES frames."""
        path = Path(path)
        if not path.is_file():
            raise ReplayError(f"{path}: no such replay file")
        try:
            _check_entries(path)
            with np.load(path, allow_pickle=False) as z:
                arrays = {k: z[k] for k in z.files if k == "meta" or k in _COLUMNS}
        except (OSError, ValueError, EOFError, zipfile.BadZipFile, zipfile.LargeZipFile, NotImplementedError,
                zlib.error) as e:
            raise ReplayError(f"{path}: not a replay file ({' '.join(str(e).split())[:200]})") from None
        try:
            meta = json.loads(arrays.pop("meta").tobytes().decode())
        except (KeyError, ValueError, RecursionError):
            raise ReplayError(f"{path}: not a replay file (no header)") from None
        if not isinstance(meta, dict) or meta.get("format") != REPLAY_FORMAT:
            raise ReplayError(f"{path}: not a {REPLAY_FORMAT} file")
        if meta.get("version") != REPLAY_VERSION:
            raise ReplayError(f"{path}: replay version {meta.get('version')!r}; this reader knows {REPLAY_VERSION}")
        _check_meta(meta, path)
        missing = [c for c in _COLUMNS if c not in arrays]
        if missing:
            raise ReplayError(f"{path}: damaged replay, missing {', '.join(missing)}")
        n = arrays["cycle"].shape[-1] if arrays["cycle"].ndim else 0
        if not 1 <= n <= MAX_FRAMES:
            raise ReplayError(f"{path}: damaged replay, {n} frames (a replay holds 1 to {MAX_FRAMES})")
        frames = np.zeros(n, _core.FRAME_DTYPE)
        for name in _COLUMNS:
            d = arrays[name]
            want = frames[name].shape[1:] + (n,)
            if d.shape != want or d.dtype != frames[name].dtype:
                raise ReplayError(f"{path}: damaged replay, column {name} is {d.dtype}{list(d.shape)}, "
                                  f"expected {frames[name].dtype}{list(want)}")
            frames[name] = np.moveaxis(np.cumsum(d, axis=-1, dtype=d.dtype), -1, 0)
        return cls(frames, meta)


MAX_FRAMES = 4_200_000       # frames of one replay: a league's longest game (2,000,000 cycles) and its stoppages
MAX_HEADER_BYTES = 1 << 20   # the JSON header: names, parameters, notes (a few KiB)


def _check_entries(path: Path) -> None:
    """Refuses a zip whose header or columns would unpack to more than a replay of MAX_FRAMES frames (a
    zip bomb); other entries are never unpacked."""
    frame = _core.FRAME_DTYPE
    names = {"meta.npy": MAX_HEADER_BYTES}
    for c in _COLUMNS:
        names[f"{c}.npy"] = frame[c].itemsize * MAX_FRAMES + 4096      # + the .npy header
    with zipfile.ZipFile(path) as z:
        for info in z.infolist():
            cap = names.get(info.filename)
            if cap is not None and info.file_size > cap:
                raise ValueError(f"entry {info.filename} unpacks to {info.file_size} bytes, more than a replay's "
                                 f"{cap}")


def _short(v) -> str:
    if isinstance(v, (int, float)):
        return shown(v)
    text = repr(v)
    return text if len(text) <= 40 else text[:37] + "..."


def _check_meta(meta: dict, path: Path) -> None:
    """The header's fields, of the types the viewers and the .rcg writer read."""
    def bad(what):
        raise ReplayError(f"{path}: damaged replay header: {what}")

    teams = meta.get("teams")
    if not (isinstance(teams, list) and len(teams) == 2 and all(isinstance(t, str) for t in teams)):
        bad("teams must be two names")
    goalies = meta.get("goalies", [0, 0])
    if not (isinstance(goalies, list) and len(goalies) == 2 and
            all(isinstance(g, int) and not isinstance(g, bool) and -1 <= g < _core.TEAM_SIZE for g in goalies)):
        bad(f"goalies must be two player indices within [-1, {_core.TEAM_SIZE - 1}]")
    params = meta.get("params")
    if not isinstance(params, dict):
        bad("params must be an object of parameter values")
    for p in _core.PARAMS:
        v = params.get(p.name)
        if not is_number(v, lo=p.min, hi=p.max):
            bad(f"params.{p.name} must be a number within [{p.min:g}, {p.max:g}], got {_short(v)}")
    if not isinstance(meta.get("notes", {}), dict):
        bad("notes must be an object")
    if not isinstance(meta.get("preset", ""), str):
        bad("preset must be a name")
    seed = meta.get("seed")
    if seed is not None and not (isinstance(seed, int) and is_number(seed, integer=True, lo=0, hi=2 ** 64 - 1)):
        bad("seed must be a whole number or null")


def team0_attack_sign(cycles: np.ndarray, params: dict) -> np.ndarray:
    """+1 where team 0 attacks +x at these cycles, -1 where it attacks -x (ends change at each half
    time when ``side_change``; a half's first frame is its kick-off, at cycle = half x half_cycles)."""
    cycles = np.asarray(cycles)
    if not params.get("side_change", 1):
        return np.ones(cycles.shape, np.int8)
    half = np.minimum(cycles // max(int(params["half_cycles"]), 1), max(int(params["halves"]), 1) - 1)
    return np.where(half % 2 == 0, 1, -1).astype(np.int8)


# ---- the RoboCup text log (rcg, monitor protocol 5) -------------------------------------------------

RCG_PLAYMODES = {  # our play mode -> rcssserver's name; {s}: the side (l, r) of the mode's team
    "before_kick_off": "before_kick_off", "play_on": "play_on", "time_over": "time_over",
    "kick_off": "kick_off_{s}", "kick_in": "kick_in_{s}", "corner_kick": "corner_kick_{s}",
    "goal_kick": "goal_kick_{s}", "free_kick": "free_kick_{s}", "goal": "goal_{s}",
}
_STAND, _GOALIE = 0x1, 0x2   # rcssserver's player state bits


def _rcg_name(name: str) -> str:
    """A team name as rcg allows it (no blanks or brackets)."""
    s = re.sub(r"[^A-Za-z0-9_.+-]", "_", name)[:31]
    return s or "null"


def _rcg_mode(mode: int, team: int) -> str:
    name = _core.MODE_NAMES[mode] if 0 <= mode < len(_core.MODE_NAMES) else "play_on"
    pattern = RCG_PLAYMODES[name]
    if "{s}" not in pattern:
        return pattern
    if team not in (0, 1):
        return pattern.replace("_{s}", "")
    return pattern.format(s="lr"[team])


def _fmt(v: float) -> str:
    return f"{v:.4g}" if abs(v) < 1e4 else f"{v:.1f}"


def _angle(deg: np.ndarray) -> np.ndarray:
    """Degrees into (-180, 180]."""
    a = np.mod(deg + 180.0, 360.0) - 180.0
    return np.where(a == -180.0, 180.0, a)


def rcg_frames(rep: Replay) -> dict:
    """The replay in rcssserver's frame: x, y (y down), body and neck (clockwise), team 0 always left.
    Returns arrays ball [n, 2], pos [n, 22, 2] in metres, body, neck [n, 22] in degrees."""
    f = rep.frames
    s = rep.attack_sign().astype(np.float64)
    ball = f["ball"].astype(np.float64) / 100.0
    pos = f["pos"].astype(np.float64) / 100.0
    ball = np.stack([s * ball[:, 0], -s * ball[:, 1]], axis=1) + 0.0          # + 0.0: no "-0.00"
    pos = np.stack([s[:, None] * pos[..., 0], -s[:, None] * pos[..., 1]], axis=2) + 0.0
    turned = np.where(s < 0, 180.0, 0.0)[:, None]
    body = _angle(-(f["body"].astype(np.float64) + turned))
    neck = _angle(-f["neck"].astype(np.float64))
    return {"ball": ball, "pos": pos, "body": body, "neck": neck}


# The core's 0 means "no limit"; a monitor reads the header's maxima as limits, so the log writes the 4.x
# server's value instead: 32 m/cycle for both (server.conf of version 4.06), which no ball or player reaches.
UNLIMITED_SPEED_MAX = 32.0


def write_rcg(rep: Replay, path: str | os.PathLike) -> Path:
    """Writes the replay as an rcssserver text game log (ULG5); see the module's doc for the frame."""
    path = Path(path)
    p = rep.params
    conv = rcg_frames(rep)
    frames = rep.frames
    names = [_rcg_name(n) for n in rep.teams]
    goalies = rep.meta.get("goalies", [0, 0])
    half_time_s = p["half_cycles"] * p["cycle_ms"] / 1000.0
    player_speed_max, ball_speed_max = (float(p[k]) if p[k] > 0 else UNLIMITED_SPEED_MAX
                                        for k in ("player_speed_max", "ball_speed_max"))
    server = {"goal_width": p["goal_width"], "ball_size": p["ball_size"], "player_size": p["player_size"],
              "kickable_margin": p["kickable_margin"], "catchable_area_l": p["catchable_area_l"],
              "catchable_area_w": p["catchable_area_w"], "ball_decay": p["ball_decay"],
              "player_decay": p["player_decay"], "stamina_max": p["stamina_max"],
              "stamina_inc_max": p["stamina_inc_max"], "player_speed_max": player_speed_max,
              "ball_speed_max": ball_speed_max, "visible_angle": p["visible_angle"],
              "visible_distance": p["visible_distance"], "half_time": half_time_s,
              "nr_normal_halfs": p["halves"], "simulator_step": p["cycle_ms"],
              "offside_active_area_size": 2.5, "use_offside": p["offside"]}
    player_type = {"id": 0, "player_speed_max": player_speed_max, "stamina_inc_max": p["stamina_inc_max"],
                   "player_decay": p["player_decay"], "inertia_moment": p["inertia_moment"],
                   "dash_power_rate": p["dash_power_rate"], "player_size": p["player_size"],
                   "kickable_margin": p["kickable_margin"], "kick_rand": p["kick_rand"], "extra_stamina": 0,
                   "effort_max": p["effort_max"], "effort_min": p["effort_min"]}

    def plist(tag: str, d: dict) -> str:
        return f"({tag} " + "".join(f"({k} {_fmt(float(v)) if isinstance(v, float) else v})"
                                    for k, v in d.items()) + ")"

    lines = ["ULG5", plist("server_param", server), plist("player_param", {"player_types": 1, "subs_max": 0,
                                                                          "pt_max": 1}),
             plist("player_type", player_type)]
    last_mode, last_team = None, None
    ball, pos, body, neck = conv["ball"], conv["pos"], conv["body"], conv["neck"]
    stamina = frames["stamina"]
    for i in range(len(frames)):
        fr = frames[i]
        t = int(fr["cycle"])
        team = (names[0], names[1], int(fr["score"][0]), int(fr["score"][1]))
        if team != last_team:
            lines.append(f"(team {t} {team[0]} {team[1]} {team[2]} {team[3]})")
            last_team = team
        mode = _rcg_mode(int(fr["play_mode"]), int(fr["mode_team"]))
        if mode != last_mode:
            lines.append(f"(playmode {t} {mode})")
            last_mode = mode
        parts = [f"(show {t} ((b) {ball[i, 0]:.2f} {ball[i, 1]:.2f} 0 0)"]
        for k in range(_core.NUM_PLAYERS):
            side, unum = ("l", k + 1) if k < _core.TEAM_SIZE else ("r", k - _core.TEAM_SIZE + 1)
            state = _STAND | (_GOALIE if unum - 1 == goalies[0 if side == "l" else 1] else 0)
            parts.append(f" (({side} {unum}) 0 {state:#x} {pos[i, k, 0]:.2f} {pos[i, k, 1]:.2f} 0 0 "
                         f"{body[i, k]:.1f} {neck[i, k]:.1f} (v h 90) (s {int(stamina[i, k])} 1 1 -1) "
                         f"(c 0 0 0 0 0 0 0 0 0 0 0))")
        parts.append(")")
        lines.append("".join(parts))
    path.write_text("\n".join(lines) + "\n", encoding="ascii")
    return path


# ---- the command log (rcl), as rcssserver's text log writes it ---------------------------------------

_CMD_TEXT = {  # tp_command_kind -> the text rcss::command_text sends (csrc/src/rcss/commands.cpp)
    _core.CMD_DASH: lambda a, b: "(dash %.6g)" % a, _core.CMD_TURN: lambda a, b: "(turn %.6g)" % a,
    _core.CMD_KICK: lambda a, b: "(kick %.6g %.6g)" % (a, b), _core.CMD_CATCH: lambda a, b: "(catch %.6g)" % b,
    _core.CMD_MOVE: lambda a, b: "(move %.6g %.6g)" % (a, b),
}


def command_text(kind: int, a: float, b: float, neck: float) -> str:
    """One player's command as the bridge sends it to rcssserver in synch mode, "(done)" included:
    ``(kick 100 -32.5)(turn_neck 10)(done)``, or ``(done)`` for none (the same text as rcss::command_text)."""
    body = _CMD_TEXT.get(int(kind))
    text = body(float(a), float(b)) if body else ""
    if neck != 0:
        text += "(turn_neck %.6g)" % float(neck)
    return text + "(done)"


def _rcl_mode(mode: int, team: int, score) -> str:
    """The referee's word for a play mode, as rcssserver says it (a goal: goal_l_N, N the team's goals)."""
    word = _rcg_mode(mode, team)
    if word in ("goal_l", "goal_r"):
        return f"{word}_{int(score[0 if word == 'goal_l' else 1])}"
    return word


def write_rcl(rep: Replay, commands: np.ndarray, path: str | os.PathLike) -> Path:
    """Writes the players' commands of a recorded game (``Match.recorded_commands``: row k, what each player
    gave at frame k) as rcssserver's command log (.rcl; gzip when the name ends in .gz), line for line as
    rcssserver's text log would have them from the bridge's clients: ``T,S\t(referee WORD)`` where the
    play mode changes, then ``T,S\tRecv TEAM_UNUM: COMMANDS(done)`` for each of the 22 players (players in
    index order; rcssserver writes them in the order they arrive). T is the frame's cycle and S its
    stoppage (the frames before it at the same cycle: the clock stands in the pause after a goal). What
    the clients send beyond their commands (init, synch_see, a kick-off's move: the core places the
    players itself) is not there."""
    path = Path(path)
    frames = rep.frames
    commands = np.asarray(commands, _core.COMMAND_DTYPE)
    if commands.ndim != 2 or commands.shape[1] != _core.NUM_PLAYERS or len(commands) not in (len(frames) - 1,
                                                                                              len(frames)):
        raise ReplayError(f"commands: must be [frames - 1][{_core.NUM_PLAYERS}] (one row per frame but the last), "
                          f"got shape {commands.shape} for {len(frames)} frames")
    names = [_rcg_name(n) for n in rep.teams]
    who = [f"Recv {names[i // _core.TEAM_SIZE]}_{i % _core.TEAM_SIZE + 1}: " for i in range(_core.NUM_PLAYERS)]
    lines = []
    mode = "before_kick_off"
    last_cycle, stoppage = None, 0
    kinds, a, b, neck = (commands[f] for f in ("kind", "a", "b", "neck"))
    for k in range(len(commands)):
        fr = frames[k]
        t = int(fr["cycle"])
        stoppage = stoppage + 1 if t == last_cycle else 0
        last_cycle = t
        stamp = f"{t},{stoppage}\t"
        word = _rcl_mode(int(fr["play_mode"]), int(fr["mode_team"]), fr["score"])
        if word != mode:
            lines.append(f"{stamp}(referee {word})")
            mode = word
        for i in range(_core.NUM_PLAYERS):
            lines.append(stamp + who[i] + command_text(kinds[k, i], a[k, i], b[k, i], neck[k, i]))
    text = ("\n".join(lines) + "\n").encode("ascii")
    path.write_bytes(gzip.compress(text, 6, mtime=0) if path.suffix == ".gz" else text)
    return path


@dataclass
class RclCommand:
    """One command of an .rcl: when the server received it (cycle, stoppage), from whom (team name, uniform
    number), in which play mode (the referee's last word before it: play_on, kick_in_l, goal_r_1, ...),
    and the command (its name and numbers: ``kick``, (100.0, -32.5))."""

    time: int
    stoppage: int
    team: str
    unum: int
    mode: str
    name: str
    args: tuple


_RCL_LINE = re.compile(r"(\d+),(\d+)\t(?:Recv (\S+)_(\d+): (.*)|\(referee (\S+)\))$")
_RCL_CMD = re.compile(r"\((\w+)((?: [^()\s]+)*)\)")
_NESTED = re.compile(r"\([^()]*\(")


def _rcl_commands(text: str) -> list[tuple[str, str]]:
    """The top-level commands of a client's message as (name, the rest): "(dash 100)(done)" -> [("dash",
    " 100"), ("done", "")]; a command with brackets inside, (init NAME (version 15)), keeps no numbers."""
    if _NESTED.search(text) is None:
        return _RCL_CMD.findall(text)
    out, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        if ch == "(":
            depth += 1
            if depth == 1:
                start = i + 1
        elif ch == ")":
            depth -= 1
            if depth == 0:
                inner = text[start:i].split(None, 1)
                out.append((inner[0] if inner else "", ""))
            elif depth < 0:
                break
    return out


def read_rcl(path: str | os.PathLike) -> list[RclCommand]:
    """Every player command of an rcssserver command log (.rcl, plain or gzip; the core's from
    :func:`write_rcl`), in file order, each with the play mode in force when it came; ``(done)``, which
    ends each answer to a think, included; the lines of others (coaches, the server's own) are left out.
    ReplayError for a file that cannot be read."""
    path = Path(path)
    if not path.is_file():
        raise ReplayError(f"{path}: no such rcl file")
    try:
        raw = gzip.decompress(path.read_bytes()) if path.suffix == ".gz" else path.read_bytes()
    except (OSError, EOFError, zlib.error) as e:
        raise ReplayError(f"{path}: not a readable gzip file ({' '.join(str(e).split())})") from None
    out = []
    mode = "before_kick_off"
    for line in raw.decode("ascii", errors="replace").splitlines():
        m = _RCL_LINE.match(line)
        if m is None:
            continue
        if m.group(6) is not None:
            mode = m.group(6)
            continue
        t, st, team, unum = int(m.group(1)), int(m.group(2)), m.group(3), int(m.group(4))
        for name, args in _rcl_commands(m.group(5)):
            try:
                nums = tuple(float(x) for x in args.split())
            except ValueError:          # (init NAME (version 15)), (change_view wide high): not numbers
                nums = ()
            out.append(RclCommand(t, st, team, unum, mode, name, nums))
    return out


@dataclass
class RcgLog:
    """An rcg text log read back: per show line, ``times`` [n], ``ball`` [n, 2] and ``players`` [n, 22, 2]
    (metres, rcssserver's frame; l players 0..10, r players 11..21), ``body``, ``neck``, ``stamina``
    [n, 22], ``state`` [n, 22] (rcssserver's bits); ``playmodes`` [(time, name)], ``teams``
    [(time, name_l, name_r, score_l, score_r)], the ``server_param`` / ``player_param`` / ``player_type``
    headers as dicts."""

    version: int
    times: np.ndarray
    ball: np.ndarray
    players: np.ndarray
    body: np.ndarray
    neck: np.ndarray
    stamina: np.ndarray
    state: np.ndarray
    playmodes: list = field(default_factory=list)
    teams: list = field(default_factory=list)
    server_param: dict = field(default_factory=dict)
    player_param: dict = field(default_factory=dict)
    player_types: list = field(default_factory=list)


_TOKEN = re.compile(r'\(|\)|"(?:[^"\\]|\\.)*"|[^\s()]+')


def _sexp(text: str, where: str):
    """One S-expression as nested lists of strings."""
    stack: list[list] = [[]]
    for tok in _TOKEN.findall(text):
        if tok == "(":
            stack.append([])
        elif tok == ")":
            if len(stack) == 1:
                raise ReplayError(f"{where}: unbalanced ')'")
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok)
    if len(stack) != 1 or len(stack[0]) != 1:
        raise ReplayError(f"{where}: not one complete (...) expression")
    return stack[0][0]


def _number(s: str):
    try:
        return int(s, 0) if re.fullmatch(r"[+-]?(0x[0-9a-fA-F]+|\d+)", s) else float(s)
    except ValueError:
        return s


def _pairs(expr: list) -> dict:
    return {item[0]: _number(item[1]) if len(item) == 2 else [_number(v) for v in item[1:]]
            for item in expr[1:] if isinstance(item, list) and item}


def read_rcg(path: str | os.PathLike) -> RcgLog:
    """Parses an rcg text log (ULG4/5/6) strictly: every show line must hold the ball and 22 players
    in rcssserver's grammar; ReplayError with FILE:LINE otherwise."""
    path = Path(path)
    if not path.is_file():
        raise ReplayError(f"{path}: no such rcg file")
    try:
        raw = gzip.decompress(path.read_bytes()) if path.suffix == ".gz" else path.read_bytes()
    except (OSError, EOFError, zlib.error) as e:
        raise ReplayError(f"{path}: not a readable gzip file ({' '.join(str(e).split())})") from None
    lines = raw.decode("ascii", errors="replace").splitlines()
    if not lines or not re.fullmatch(r"ULG[456]", lines[0].strip()):
        raise ReplayError(f"{path}:1: not an rcg text log (the first line must be ULG4, ULG5 or ULG6)")
    log = RcgLog(int(lines[0].strip()[3:]), *([None] * 7))
    times, balls, players, bodies, necks, staminas, states = [], [], [], [], [], [], []
    for no, line in enumerate(lines[1:], 2):
        if not line.strip():
            continue
        where = f"{path}:{no}"
        e = _sexp(line, where)
        if not isinstance(e, list) or not e or isinstance(e[0], list):
            raise ReplayError(f"{where}: expected (tag ...)")
        tag = e[0]
        if tag == "show":
            t, rest = int(e[1]), [x for x in e[2:] if not (isinstance(x, list) and x and x[0] in ("pm", "tm"))]
            if len(rest) != 1 + _core.NUM_PLAYERS:
                raise ReplayError(f"{where}: a show line needs the ball and 22 players, got {len(rest)} items")
            b = rest[0]
            if b[0] != ["b"] or len(b) != 5:
                raise ReplayError(f"{where}: bad ball {b!r}")
            xy = np.full((_core.NUM_PLAYERS, 2), np.nan)
            bd, nk, st, flags = (np.full(_core.NUM_PLAYERS, np.nan) for _ in range(4))
            for pl in rest[1:]:
                side, unum = pl[0][0], int(pl[0][1])
                if side not in ("l", "r") or not 1 <= unum <= _core.TEAM_SIZE:
                    raise ReplayError(f"{where}: bad player id {pl[0]!r}")
                k = unum - 1 + (0 if side == "l" else _core.TEAM_SIZE)
                nums = [x for x in pl[1:] if not isinstance(x, list)]
                subs = {x[0]: x[1:] for x in pl[1:] if isinstance(x, list) and x}
                if len(nums) not in (8, 10) or "v" not in subs or "s" not in subs or "c" not in subs:
                    raise ReplayError(f"{where}: bad player ({side} {unum}): {pl!r}")
                flags[k] = int(nums[1], 16)
                xy[k] = float(nums[2]), float(nums[3])
                bd[k], nk[k] = float(nums[6]), float(nums[7])
                st[k] = float(subs["s"][0])
            if np.isnan(xy).any():
                raise ReplayError(f"{where}: a player appears twice or not at all")
            times.append(t)
            balls.append((float(b[1]), float(b[2])))
            players.append(xy)
            bodies.append(bd)
            necks.append(nk)
            staminas.append(st)
            states.append(flags)
        elif tag == "playmode":
            log.playmodes.append((int(e[1]), e[2]))
        elif tag == "team":
            if len(e) not in (6, 10):
                raise ReplayError(f"{where}: bad team line")
            log.teams.append((int(e[1]), e[2], e[3], int(e[4]), int(e[5])))
        elif tag == "server_param":
            log.server_param = _pairs(e)
        elif tag == "player_param":
            log.player_param = _pairs(e)
        elif tag == "player_type":
            log.player_types.append(_pairs(e))
        elif tag == "msg":
            continue
        else:
            raise ReplayError(f"{where}: unknown line ({tag} ...)")
    n = len(times)
    log.times = np.array(times, np.int64)
    log.ball = np.array(balls, np.float64).reshape(n, 2)
    log.players = np.array(players, np.float64).reshape(n, _core.NUM_PLAYERS, 2)
    log.body = np.array(bodies).reshape(n, _core.NUM_PLAYERS)
    log.neck = np.array(necks).reshape(n, _core.NUM_PLAYERS)
    log.stamina = np.array(staminas).reshape(n, _core.NUM_PLAYERS)
    log.state = np.array(states).astype(np.int64).reshape(n, _core.NUM_PLAYERS)
    return log
