"""One game between two team runtimes: the decision loop between the core and the learners."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial

import numpy as np

from . import _core
from .learner import COUNTERS, TPOTLearner
from .match import Match


@dataclass
class GameResult:
    score: tuple[int, int]
    cycles: int
    seed: int
    stats: list[dict] = field(default_factory=list)   # per side: learner statistics of this game ({} if scripted);
                                                      # a TPOT-RL side's "q" is its table Q[P][a][e] after it
    recording: np.ndarray | None = None
    commands: np.ndarray | None = None   # with record=True, commands=True: the players' commands (Match.recorded_commands)
    events: np.ndarray | None = None     # with events=True: every event of the game (tp_event), in order
    counters: dict | None = None         # with events=True: the game's counters (Match.counters)
    timers: dict | None = None           # with timers=True: the core's seconds per phase (Match.timers)
    rcg: str | None = None               # on rcssserver: the server's game log (its .rcl beside it)
    wall_s: float = 0.0                  # on rcssserver: the game's wall time, server start to its end


def _stats_snapshot(learner):
    if learner is None:
        return None
    s = learner.stats
    return {k: getattr(s, k).copy() for k in COUNTERS}


def _stats_delta(before, learner, rewards):
    if before is None:
        return {}
    after = _stats_snapshot(learner)
    d = {k: (after[k] - before[k]) for k in after}
    forward = list(range(min(3, learner.config.n_actions)))   # the first targets: the forward actions
    out = {
        "decisions": int(d["decisions"].sum()),
        "reinforcements": int(d["reinforcements"].sum()),
        "all_filtered": int(d["all_filtered"].sum()),
        "available": d["available"].sum(axis=0).tolist(),
        "chosen": d["chosen"].sum(axis=0).tolist(),
        "chosen_empty": d["chosen_empty"].sum(axis=0).tolist(),
        "filtered": d["filtered"].sum(axis=0).tolist(),
        "reinforcements_by_position": d["reinforcements"].tolist(),
        "reward_sum": float(sum(rewards)),
        "forward_actions": forward,
    }
    if isinstance(learner, TPOTLearner):    # the table after this game: Q over games (tools/plot_learning.py)
        out["q"] = np.round(learner.q, 4).tolist()
    return out


def play_game(runtimes, *, params=None, preset: str = "rcss-1998", seed: int = 0, game: float = 0.0,
              record: bool = False, events: bool = False, timers: bool = False, server: str = "core",
              rcss_log: tuple[str, str] | None = None, names: tuple[str, str] | None = None,
              commands: bool = False) -> GameResult:
    """Plays one full game. runtimes: (home, away), each a teams.*Runtime; game: the schedule's clock;
    record: keep the frames (GameResult.recording), and with commands the players' commands beside them
    (GameResult.commands; tpot.replay.write_rcl); events: keep the game's events and counters (tpot.stats);
    timers: keep the core's phase timers (tools/bench.py game). server="rcssserver": the game is played on a fresh rcssserver (tpot.rcss),
    its logs in rcss_log = (folder, name), the teams known to it by names; the score is its log's
    (record, events and timers are the core's and not available there)."""
    home, away = runtimes
    if server == "rcssserver":
        from .rcss import RcssMatch
        folder, name = rcss_log or (".", "game")
        ext = [(side, rt) for side, rt in enumerate(runtimes) if getattr(rt, "command", None)]
        if len(ext) > 1:
            raise ValueError("both teams are external: a game needs one of ours")
        m = RcssMatch(home.team(), away.team(), preset=preset, params=params, seed=seed, log_dir=folder,
                      name=name, names=names, external=ext[0] if ext else None)
    elif server == "core":
        m = Match(home.team(), away.team(), preset=preset, params=params, seed=seed, record=record)
    else:
        raise ValueError(f"unknown server {server!r} (core or rcssserver)")
    try:
        return _play(m, runtimes, seed, game, record, events, timers, commands)
    finally:
        if server == "rcssserver":
            m.close()


def _play(m, runtimes, seed, game, record, events, timers, commands=False) -> GameResult:
    home, away = runtimes
    for side, rt in enumerate(runtimes):
        rt.begin_game(m, side, game, (seed * 2 + side) & 0x7FFFFFFF)
    before = [_stats_snapshot(rt.learner) if getattr(rt, "learning", False) or rt.learner is not None else None
              for rt in runtimes]
    slots = m.decision_slots
    answerers = [_answerer(rt, slots) for rt in runtimes]
    routes = _outcome_routes(runtimes)
    actions, features = m.answer_buffers()
    run, decide, team_of = m.run_raw, m.decide_buffered, slots.team
    RUN_DECISION, RUN_GAME_OVER = _core.RUN_DECISION, _core.RUN_GAME_OVER
    while True:
        info = run()
        if info.n_outcomes:
            _route_outcomes(m, routes)
        reason = info.reason
        if reason == RUN_DECISION:
            n = info.n_decisions
            for k in range(n):
                actions[k], features[k] = answerers[team_of[k]](k)
            decide(n)
        elif reason == RUN_GAME_OVER:
            break
    _route_outcomes(m, routes)
    stats = [_stats_delta(b, rt.learner, getattr(rt, "rewards_this_game", [])) for b, rt in zip(before, runtimes)]
    if not isinstance(m, Match):
        return GameResult(m.score, m.cycle, seed, stats, rcg=str(m.server.rcg), wall_s=m.wall_s)
    result = GameResult(m.score, m.cycle, seed, stats, m.recording() if record else None)
    if record and commands:
        result.commands = m.recorded_commands()
    if events:
        result.events = m.events()      # the core queues a game's events (up to 2^20 of them) until taken
        result.counters = m.counters()
    if timers:
        result.timers = m.timers()
    return result


def _answerer(rt, slots):
    """The function that answers decision slot k for a runtime: ``decide_slot(slots, k)`` where it has it
    (the fast path: tpot.match.DecisionSlots), else ``decide(record)``; None for a scripted team."""
    if hasattr(rt, "decide_slot"):
        return partial(rt.decide_slot, slots)
    if hasattr(rt, "decide"):
        return lambda k, decide=rt.decide, record=slots.record: decide(record(k))
    return None


def _outcome_routes(runtimes) -> list[tuple[int, object, bool]]:
    """(side, the function that takes its records, whether it takes tuples) for each runtime that learns
    from outcome records: ``reinforce_rows(rows)`` (tuples in tp_outcome's field order) where a runtime
    has it, else ``reinforce(records)`` (a structured array)."""
    routes = []
    for side, rt in enumerate(runtimes):
        if hasattr(rt, "reinforce_rows"):
            routes.append((side, rt.reinforce_rows, True))
        elif hasattr(rt, "reinforce"):
            routes.append((side, rt.reinforce, False))
    return routes


_TEAM = _core.OUTCOME_DTYPE.names.index("team")


def _route_outcomes(m: Match, routes) -> None:
    rows = m.outcome_rows()
    if not rows:
        return
    for side, take, as_rows in routes:
        mine = [row for row in rows if row[_TEAM] == side]
        if mine:
            take(mine if as_rows else np.array(mine, _core.OUTCOME_DTYPE))
