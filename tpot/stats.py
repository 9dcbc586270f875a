"""What games look like: shots, conversion, passes, restarts, possession and speeds, from the core's events.

The core queues an event whenever something happens (tp_event: a kick with its aim, its place in the kick
sequence and the ball's speed after it; touches; goals; restarts; catches; drop balls; contacts of the ball
with a body) and keeps a counter block per match (tp_counters: cycles by play mode, a histogram of the
players' speeds, what the player nearest the ball commanded). This module turns one game's events and
counters into counts (:func:`game_counts`) and many games' counts into per-game figures (:func:`summarize`).
Nothing here steps a match: ``tools/bench.py stats`` plays the games, and anything that has the events
and counters of a game (a league, a test) can use the same definitions.

Definitions (each a count over the events, in order):

* A *kick sequence* starts at a kick event whose sequence number is 1 (a brain's first kick after it
  decides) and goes on with the same player's kicks numbered 2, 3, ... Its *last kick* is the one after
  which the ball left; its speed is the ball's speed right after that kick (m/cycle).
* A *shot* is a kick sequence aimed at the opponents' goal (TP_KICK_SHOT); its distance is from the ball
  at the first kick to the centre of that goal. It *converts* when the first event after its last kick
  that decides anything (a touch by another player, a catch, a goal, a restart, a drop ball, the end of a
  half, or a new kick sequence of the shooter) is a goal of the shooter's team.
* A *pass* is any other kick sequence except a dribble (TP_KICK_DRIBBLE). It is *completed* when the
  first such event after it is a touch by a teammate of the passer.
* A *possession change* is a touch by a player of the other team than the previous touch.
* A *contact* is the ball meeting a body that did not kick it in that cycle: it *stops* the ball when the
  ball's speed falls below a quarter of what it was (and was at least 0.1 m/cycle), it *deflects* it when the
  direction turns by 20 degrees or more otherwise; a *launch* is a contact of a player running at 0.5
  m/cycle or more with a ball slower than 0.3 m/cycle, and its speed is the ball's after the contact.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _core

__all__ = ["GameCounts", "game_counts", "summarize", "BANDS_M", "format_table"]

EV = _core.EVENT
BANDS_M = (0, 5, 10, 15, 20, 25, 30)        # shot-distance bands, m: [0, 5), ..., [25, 30), 30 and more
RESTART_KINDS = ("kick_off", "kick_in", "corner_kick", "goal_kick", "free_kick", "drop_ball")
STOP_FRACTION, STOP_MIN_SPEED, DEFLECT_DEG = 0.25, 0.1, 20.0
LAUNCH_PLAYER_SPEED, LAUNCH_BALL_SPEED = 0.5, 0.3

_DECIDING = {EV["touch"], EV["catch"], EV["goal"], EV["restart"], EV["drop_ball"], EV["half"]}


@dataclass
class GameCounts:
    """One game's counts, per team where it matters (index = team)."""

    goals: list = field(default_factory=lambda: [0, 0])
    shots: list = field(default_factory=lambda: [[], []])    # per team: (distance m, speed m/cycle, converted)
    passes: list = field(default_factory=lambda: [0, 0])
    passes_completed: list = field(default_factory=lambda: [0, 0])
    dribbles: list = field(default_factory=lambda: [0, 0])
    catches: list = field(default_factory=lambda: [0, 0])
    restarts: dict = field(default_factory=lambda: {k: 0 for k in RESTART_KINDS})
    possession_changes: int = 0
    contacts: list = field(default_factory=list)              # (ball speed before, after, player speed, turn deg)
    cycles_by_mode: dict = field(default_factory=dict)
    player_speed: np.ndarray = field(default_factory=lambda: np.zeros(_core.SPEED_BINS, np.int64))
    nearest_cycles: int = 0
    nearest_dash: int = 0
    nearest_reduced_dash: int = 0
    catch_commands: int = 0


def _resolve(events: np.ndarray, start: int, owner: int) -> int | None:
    """Index of the first deciding event after `start` for a kick sequence of player `owner` (a touch by
    anyone else, a catch, goal, restart, drop ball or half's end, or the owner's next kick sequence), or None."""
    kinds, players = events["kind"], events["player"]
    for k in range(start + 1, len(events)):
        kind, p = int(kinds[k]), int(players[k])
        if kind == EV["touch"] and p == owner:
            continue
        if kind in _DECIDING:
            return k
        if kind == EV["kick"] and p == owner and (int(events["info"][k]) & _core.KICK_SEQ_MASK) == 1:
            return k
    return None


def game_counts(events: np.ndarray, counters: dict | None, half_length_m: float) -> GameCounts:
    """Counts of one game from its events (all of them, in order) and its counters (Match.counters())."""
    g = GameCounts()
    kinds = events["kind"]
    last_touch_team = -1
    n = len(events)
    k = 0
    while k < n:
        e = events[k]
        kind = int(kinds[k])
        if kind == EV["goal"]:
            g.goals[int(e["team"])] += 1
        elif kind == EV["catch"]:
            g.catches[int(e["team"])] += 1
        elif kind == EV["restart"]:
            name = _core.MODE_NAMES[int(e["mode"])]
            if name in g.restarts:
                g.restarts[name] += 1
        elif kind == EV["drop_ball"]:
            g.restarts["drop_ball"] += 1
        elif kind == EV["touch"]:
            t = int(e["team"])
            if last_touch_team >= 0 and t != last_touch_team:
                g.possession_changes += 1
            last_touch_team = t
        elif kind == EV["contact"]:
            g.contacts.append((float(e["a"]), float(e["b"]), float(e["speed"]), float(e["info"])))
        elif kind == EV["kick"] and (int(e["info"]) & _core.KICK_SEQ_MASK) == 1:
            _kick_sequence(events, k, g, half_length_m)
        k += 1
    if counters is not None:
        g.cycles_by_mode = dict(counters["cycles_by_mode"])
        g.player_speed = np.asarray(counters["player_speed"], np.int64).copy()
        g.nearest_cycles = counters["nearest_cycles"]
        g.nearest_dash = counters["nearest_dash"]
        g.nearest_reduced_dash = counters["nearest_reduced_dash"]
        g.catch_commands = counters["catch_commands"]
    return g


def _kick_sequence(events: np.ndarray, k: int, g: GameCounts, half_length_m: float) -> None:
    e = events[k]
    team, player, info = int(e["team"]), int(e["player"]), int(e["info"])
    # The sequence's last kick: the same player's kicks numbered on from this one.
    last, seq = k, 1
    for j in range(k + 1, len(events)):
        kind, p = int(events["kind"][j]), int(events["player"][j])
        if kind == EV["kick"] and p == player and (int(events["info"][j]) & _core.KICK_SEQ_MASK) == seq + 1:
            last, seq = j, seq + 1
        elif kind == EV["kick"] or (kind in _DECIDING and not (kind == EV["touch"] and p == player)):
            break
    decided = _resolve(events, last, player)
    d = events[decided] if decided is not None else None
    if info & _core.KICK_SHOT:
        goal_x = half_length_m if float(e["a"]) > 0 else -half_length_m
        dist = float(np.hypot(float(e["x"]) - goal_x, float(e["y"])))
        converted = d is not None and int(d["kind"]) == EV["goal"] and int(d["team"]) == team
        g.shots[team].append((dist, float(events[last]["speed"]), bool(converted)))
    elif info & _core.KICK_DRIBBLE:
        g.dribbles[team] += 1
    else:
        g.passes[team] += 1
        if d is not None and int(d["kind"]) == EV["touch"] and int(d["team"]) == team:
            g.passes_completed[team] += 1


def _pct(values, q):
    return round(float(np.percentile(values, q)), 3) if len(values) else None


def _ratio(a, b, digits=3):
    return round(a / b, digits) if b else None


def _hist_percentile(hist: np.ndarray, q: float) -> float | None:
    total = int(hist.sum())
    if total == 0:
        return None
    c = np.cumsum(hist)
    k = int(np.searchsorted(c, q / 100.0 * total))
    return round((k + 0.5) * 0.01, 3)     # the bin's middle, m/cycle


def _shot_figures(shots: list, n_games: int) -> dict:
    out = {"shots_per_game": round(len(shots) / n_games, 3)}
    dist = np.array([s[0] for s in shots]) if shots else np.zeros(0)
    conv = np.array([s[2] for s in shots], bool) if shots else np.zeros(0, bool)
    speed = [s[1] for s in shots]
    near = dist < 15
    out["conversion"] = _ratio(int(conv.sum()), len(shots))
    out["conversion_lt15"] = _ratio(int(conv[near].sum()), int(near.sum()))
    out["shots_lt15_per_game"] = round(int(near.sum()) / n_games, 3)
    edges = list(BANDS_M) + [np.inf]
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (dist >= lo) & (dist < hi)
        name = f"{lo}_{int(hi)}" if np.isfinite(hi) else f"{lo}_plus"
        out[f"shots_{name}_per_game"] = round(int(sel.sum()) / n_games, 3)
        out[f"conversion_{name}"] = _ratio(int(conv[sel].sum()), int(sel.sum()))
    out["shot_speed_p50"] = _pct(speed, 50)
    out["shot_speed_p90"] = _pct(speed, 90)
    out["shot_dist_p50"] = _pct(dist, 50)
    return out


def _side(games: list[GameCounts], t: int) -> dict:
    n = len(games)
    shots = [s for g in games for s in g.shots[t]]
    passes = sum(g.passes[t] for g in games)
    out = {"goals_per_game": round(sum(g.goals[t] for g in games) / n, 3)}
    out.update(_shot_figures(shots, n))
    out.update({
        "passes_per_game": round(passes / n, 3),
        "pass_completion": _ratio(sum(g.passes_completed[t] for g in games), passes),
        "dribbles_per_game": round(sum(g.dribbles[t] for g in games) / n, 3),
        "catches_per_game": round(sum(g.catches[t] for g in games) / n, 3),
    })
    return out


def summarize(games: list[GameCounts]) -> dict:
    """Per-game figures over games (both teams together, and per side under "home" and "away")."""
    if not games:
        raise ValueError("no games to summarize")
    n = len(games)
    shots = [s for g in games for t in (0, 1) for s in g.shots[t]]
    passes = sum(sum(g.passes) for g in games)
    out = {"games": n, "goals_per_game": round(sum(sum(g.goals) for g in games) / n, 3)}
    out.update(_shot_figures(shots, n))
    out.update({
        "catches_per_game": round(sum(sum(g.catches) for g in games) / n, 3),
        "catch_commands_per_game": round(sum(g.catch_commands for g in games) / n, 3),
        "passes_per_game": round(passes / n, 3),
        "pass_completion": _ratio(sum(sum(g.passes_completed) for g in games), passes),
        "dribbles_per_game": round(sum(sum(g.dribbles) for g in games) / n, 3),
        "restarts_per_game": {k: round(sum(g.restarts[k] for g in games) / n, 3) for k in RESTART_KINDS},
        "possession_changes_per_game": round(sum(g.possession_changes for g in games) / n, 3),
    })
    hist = sum((g.player_speed for g in games), np.zeros(_core.SPEED_BINS, np.int64))
    out["player_speed_p50"] = _hist_percentile(hist, 50)
    out["player_speed_p90"] = _hist_percentile(hist, 90)
    near = sum(g.nearest_cycles for g in games)
    out["nearest_dash_share"] = _ratio(sum(g.nearest_dash for g in games), near)
    out["nearest_reduced_dash_share"] = _ratio(sum(g.nearest_reduced_dash for g in games), near)
    modes = {}
    for g in games:
        for k, v in g.cycles_by_mode.items():
            modes[k] = modes.get(k, 0) + v
    total = sum(modes.values())
    out["play_on_share"] = _ratio(modes.get("play_on", 0), total)
    out["cycles_per_game"] = round(total / n, 1)
    out.update(_contact_figures([c for g in games for c in g.contacts], n))
    out["home"] = _side(games, 0)
    out["away"] = _side(games, 1)
    return out


def _contact_figures(contacts: list, n_games: int) -> dict:
    c = np.array(contacts, np.float64).reshape(-1, 4)
    before, after, player, turn = c[:, 0], c[:, 1], c[:, 2], c[:, 3]
    moving = before >= STOP_MIN_SPEED
    stopped = moving & (after < STOP_FRACTION * before)
    deflected = moving & ~stopped & (turn >= DEFLECT_DEG)
    launch = (player >= LAUNCH_PLAYER_SPEED) & (before < LAUNCH_BALL_SPEED)
    return {
        "contacts_per_game": round(len(c) / n_games, 3),
        "contact_stops_per_game": round(int(stopped.sum()) / n_games, 3),
        "contact_deflections_per_game": round(int(deflected.sum()) / n_games, 3),
        "contact_stop_share": _ratio(int(stopped.sum()), int(moving.sum())),
        "contact_deflect_share": _ratio(int(deflected.sum()), int(moving.sum())),
        "launches_per_game": round(int(launch.sum()) / n_games, 3),
        "launch_speed_p50": _pct(after[launch], 50),
        "launch_speed_p90": _pct(after[launch], 90),
    }


def format_table(res: dict) -> str:
    """The figures as an aligned text table: all, home, away."""
    rows = []
    keys = [k for k in res if k != "seed" and (res[k] is None or isinstance(res[k], (int, float)))]
    for k in keys:
        h = res["home"].get(k, "") if k in res["home"] else ""
        a = res["away"].get(k, "") if k in res["away"] else ""
        rows.append((k, res[k], h, a))
    for k, v in res["restarts_per_game"].items():
        rows.append((f"restarts_{k}_per_game", v, "", ""))
    w = max(len(r[0]) for r in rows)

    def cell(v):
        return "-" if v is None else (f"{v:.3f}" if isinstance(v, float) else str(v))
    lines = [f"{'figure':<{w}}  {'all':>9}  {'home':>9}  {'away':>9}"]
    lines += [f"{k:<{w}}  {cell(v):>9}  {cell(h):>9}  {cell(a):>9}" for k, v, h, a in rows]
    return "\n".join(lines)


def team_spec(kind: str):
    """A team for :func:`measure`: a scripted kind (random, switching, forward, idle), a team YAML file
    (any kind a league knows; a TPOT-RL team learns over the games), or a frozen table (.json)."""
    from pathlib import Path

    from .teams import SCRIPTED_KINDS, ScriptedSpec
    if kind in SCRIPTED_KINDS:
        return ScriptedSpec(kind, kind=kind)
    path = Path(kind)
    if path.suffix == ".json":
        from .league.kinds import FrozenSpec
        return FrozenSpec(name=path.stem, table=str(path.resolve()))
    if path.suffix in (".yaml", ".yml"):
        from .league.config import load_team
        return load_team(path).spec
    raise ValueError(f"team {kind!r}: expected one of {', '.join(SCRIPTED_KINDS)}, a team YAML file or a frozen "
                     f"table (.json)")


def measure(home, away, games: int = 20, preset: str = "rcss-1998", params: dict | None = None,
            seed: int = 0) -> dict:
    """Plays `games` games (seeds seed .. seed + games - 1; each side's runtime carries over between games,
    so a learning team learns) and returns :func:`summarize` of them, with the score."""
    from .game import play_game
    from .match import make_params

    p = make_params(preset, params or {})
    runtimes = (home.runtime(seed), away.runtime(seed + 1))
    counts, score = [], [0, 0]
    for k in range(games):
        r = play_game(runtimes, params=p, preset=preset, seed=seed + k, game=float(k), events=True)
        counts.append(game_counts(r.events, r.counters, p.pitch_length / 2))
        score[0] += r.score[0]
        score[1] += r.score[1]
    out = summarize(counts)
    out["score"] = score
    return out
