#!/usr/bin/env python3
"""How the pass tree's verdicts compare with what happens to kicks in games (docs/pass-dt.md, "In games").

A team kicks toward a uniformly random one of its 8 targets at every decision, against a scripted
opponent, with the pass model loaded so that each decision carries the tree's P(success) of every target.
Each kick is followed, as the statistics instrument follows a pass (tpot.stats), to the first event after
it that decides anything: a touch by another player, a catch, a goal or a restart. It succeeded when that
event is the kicker's team's (a teammate's touch, its goal, its restart). The decisions are split by
whether the tree called all 8 kicks failures and whether an opponent had the ball within its kickable
area (the true state, not the kicker's world model).

    python tools/pass_tree_in_games.py --opponent switching --games 4 --seed 300

The last line is JSON. Nothing here is a TPOT-RL result: the kicks are random.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tpot import _core, passmodel, stats  # noqa: E402
from tpot.league.cli import _positive  # noqa: E402  (the league CLI's whole-number check)
from tpot.match import Match, Team  # noqa: E402

EV = _core.EVENT
GROUPS = (
    ("all", lambda d: True),
    ("all8_filtered", lambda d: d["all8"]),
    ("all8_opponent_at_ball", lambda d: d["all8"] and d["opp_at_ball"]),
    ("all8_no_opponent_at_ball", lambda d: d["all8"] and not d["opp_at_ball"]),
    ("others", lambda d: not d["all8"]),
)


def play(opponent: str, seed: int, model="default") -> list[dict]:
    """The decisions of one game whose kick could be followed to its end (model: a pass model's name or
    file, or its loaded nodes)."""
    nodes = passmodel.load_nodes(model) if isinstance(model, str) else model
    rng = np.random.default_rng(seed)
    m = Match(Team("external"), Team(opponent), seed=seed)
    m.set_pass_model(0, nodes)
    kickable = m.params.kickable_margin + m.params.player_size + m.params.ball_size
    pending: dict[tuple[int, int], dict] = {}
    events = []
    while not m.game_over:
        info = m.run_raw()
        events.append(m.events())
        if info.reason != _core.RUN_DECISION:
            continue
        st, dec, actions = m.state, m.decisions, []
        ball, pos = np.asarray(st.ball_pos), np.asarray(st.player_pos)
        for k in range(info.n_decisions):
            d = dec[k]
            i, n = int(d["player"]), int(d["n_targets"])
            p = d["dt_success"][:n]
            a = int(rng.integers(n))
            opps = range(_core.TEAM_SIZE, _core.NUM_PLAYERS) if i < _core.TEAM_SIZE else range(_core.TEAM_SIZE)
            near = min(float(np.hypot(*(pos[j] - ball))) for j in opps)
            pending[(int(st.cycle), i)] = {"all8": bool((p < 0.5).all()), "opp_at_ball": near <= kickable,
                                           "p": float(p[a]), "team": i // _core.TEAM_SIZE}
            actions.append(a)
        m.decide(actions)
    events.append(m.events())
    ev = np.concatenate(events)
    out = []
    for k in range(len(ev)):
        e = ev[k]
        if int(e["kind"]) != EV["kick"] or (int(e["info"]) & _core.KICK_SEQ_MASK) != 1:
            continue
        d = pending.pop((int(e["cycle"]), int(e["player"])), None)
        if d is None:
            continue
        r = stats._resolve(ev, k, int(e["player"]))
        if r is None or int(ev[r]["kind"]) not in (EV["touch"], EV["goal"], EV["restart"], EV["catch"]):
            continue
        d["ok"] = int(ev[r]["team"]) == d["team"]
        out.append(d)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--opponent", default="switching", choices=sorted(_core.SCRIPTED_KINDS))
    ap.add_argument("--games", type=_positive, default=4)
    ap.add_argument("--seed", type=int, default=300, help="games play seeds SEED .. SEED + GAMES - 1")
    ap.add_argument("--model", default="default", help="the pass model: default (shipped) or a file")
    args = ap.parse_args(argv)
    try:
        nodes = passmodel.load_nodes(args.model)
    except (OSError, ValueError) as e:
        ap.error(str(e))
    rows = [d for g in range(args.games) for d in play(args.opponent, args.seed + g, nodes)]
    res = {"benchmark": "pass-tree-in-games", "opponent": args.opponent, "games": args.games,
           "seed": args.seed, "kicks": len(rows)}
    print(f"pass tree against kicks at random targets, {args.games} games against {args.opponent}: "
          f"{len(rows)} kicks followed")
    print(f"  {'decisions':28s} {'share':>6s} {'actual':>7s} {'mean P':>7s}")
    for name, sel in GROUPS:
        x = [d for d in rows if sel(d)]
        share = len(x) / max(1, len(rows))
        actual = float(np.mean([d["ok"] for d in x])) if x else None
        mean_p = float(np.mean([d["p"] for d in x])) if x else None
        res[name] = {"share": round(share, 3), "actual_success": None if actual is None else round(actual, 3),
                     "mean_p": None if mean_p is None else round(mean_p, 3)}
        if x:
            print(f"  {name:28s} {share:6.3f} {actual:7.3f} {mean_p:7.3f}")
    print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
