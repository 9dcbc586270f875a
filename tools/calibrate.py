#!/usr/bin/env python3
"""The environment statistics the players are calibrated on (docs/fidelity.md, "Calibration journal"):
one run of the paper's Fig. 2(a) and Fig. 2(b) leagues, and the five figures the paper reports of its
world, none of them a comparison between TPOT-RL configurations:

- goals a game in Fig. 2(b)'s test games, pooled over the five configurations (paper: (172 + 113) / 40 = 7.1
  for e = DT, |W| = 1; about 7 for the others);
- e = DT, |W| = 1, training games: the share of action options the pass tree filters out (paper 39.6 %)
  and the share of decisions with all 8 filtered out (paper 0 of 10,400);
- actions per team per game (paper 10,400 / 40 = 260) and the forward share, the 3 actions toward the
  opponent goal chosen when they pass the filter (paper 64.6 %), of e = DT, |W| = 1;
- and, reported but no longer aimed for (issue 29), Fig. 2(a)'s reinforcements per player per game (paper
  1490 / 160 = 9.3).

In the shipped world, or in a world of tools/worlds.py (--world), with further overrides (--set); the
distance outside the bands (band_distance) is how issue 29 chose the main world.

    python tools/calibrate.py --out out/calibration --jobs 2
    python tools/calibrate.py --out out/cal-once --world contested=at-once
    python tools/calibrate.py --server rcssserver --tables DIR [--games 20]   # the sim-to-server gap (tools/rcss_gap.py)

It prints the figures beside the paper's and the ranges the calibration aims for; the last line is JSON.
It deliberately prints no team's score: the calibration must never be chosen by which configuration wins
(issue 14). The leagues are resumed when the folders exist (a finished one is read as it is).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT))

import worlds  # noqa: E402
from reproduce import by_run, goals, league_done, learner_stats, play  # noqa: E402
from tpot.league.results import load_results  # noqa: E402

CONFIGS = ("tpot-u1", "tpot-dt-w1", "tpot-dt-wu", "tpot-rand-w2", "tpot-heur")
# name: (paper's figure, the range aimed for)
TARGETS = {
    "test_goals_per_game": (7.1, (5.0, 9.0)),
    "dt_filtered_share": (0.396, (0.30, 0.45)),
    "dt_all_filtered_share": (0.0, (0.0, 0.005)),
    "actions_per_team_per_game": (260.0, (200.0, 320.0)),
    "forward_share": (0.646, (0.55, 0.75)),
}


# Reinforcements per player per game (paper 9.3) is reported, not aimed for: the paper's 9.3 a player and
# 260 actions a team cannot both hold (every action is reinforced once; docs/fidelity.md), and issue 29
# retired its 7-12 band for the 200-320 of actions per team.


def band_distance(s: dict) -> float:
    """How far the figures lie outside their bands: the sum over TARGETS of the distance outside each band
    in units of its width (0 when every figure is inside). Issue 29's main world is the nearest world by
    it when none reaches every band."""
    return sum(max(0.0, lo - s[k], s[k] - hi) / (hi - lo) for k, (_, (lo, hi)) in TARGETS.items())


def statistics(fig2a: Path, fig2b: Path) -> dict:
    b_games = load_results(fig2b)
    test_goals, test_games = 0, 0
    for team in CONFIGS:
        for rg in by_run(b_games, team, "evaluation"):
            for g in rg:
                test_goals += sum(goals(g, team))
                test_games += 1
    dt_train = learner_stats(b_games, "tpot-dt-w1", "training")
    dt_test = learner_stats(b_games, "tpot-dt-w1", "evaluation")
    a = learner_stats(load_results(fig2a), "tpot-u1", "training")
    return {
        "test_goals_per_game": test_goals / max(1, test_games),
        "dt_filtered_share": dt_train["filtered_share"],
        "dt_all_filtered_share": dt_train["all_filtered"] / max(1, dt_train["decisions"]),
        "reinforcements_per_player_per_game": a["reinforcements"] / (11 * a["games"]),
        "actions_per_team_per_game": dt_test["decisions"] / dt_test["games"],
        "forward_share": dt_test["forward_share"],
        # context, not calibrated on
        "test_games": test_games,
        "dt_actions_per_team_per_game_training": dt_train["decisions"] / dt_train["games"],
        "dt_filtered_share_test": dt_test["filtered_share"],
        "dt_all_filtered_share_test": dt_test["all_filtered"] / max(1, dt_test["decisions"]),
        "u1_actions_per_team_per_game_fig2a": a["decisions"] / a["games"],
    }


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if "--server" in argv:   # the same pairings on both servers, side by side (docs/fidelity.md, "The real server")
        i = argv.index("--server")
        if argv[i + 1:i + 2] != ["rcssserver"]:
            sys.exit("calibrate: --server takes rcssserver (the core is the other side of the comparison)")
        import rcss_gap
        return rcss_gap.main(argv[:i] + argv[i + 2:])
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "calibration", help="results folders (default out/calibration)")
    ap.add_argument("--jobs", type=int, default=2, help="games played at once (default 2)")
    ap.add_argument("--read-only", action="store_true", help="only read finished folders")
    ap.add_argument("--world", default="", help="a world of tools/worlds.py by name, or key=value,... over the "
                                                 "main world (default: the main world, the shipped files)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a further override of both leagues (tpot-tournament --set), e.g. physics.hold_contested=10")
    args = ap.parse_args(argv)
    try:
        world = worlds.parse(args.world)
    except ValueError as e:
        ap.error(str(e))
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    models = worlds.ensure_models([world["goal_label"]], args.out / "models", args.jobs) if not args.read_only else {}
    folders = {}
    for name, file, teams in (("fig2b", "tournaments/paper-fig2b.yaml", set(CONFIGS) | {"switching"}),
                              ("fig2a", "tournaments/paper-fig2a.yaml", {"tpot-u1", "random"})):
        folders[name] = args.out / name
        if not args.read_only:
            play(name, file, ["repeats=1", *worlds.league_sets(world, teams, models), *args.set], args.out, args.jobs)
        elif not league_done(folders[name]):
            sys.exit(f"calibrate: {folders[name]} is not a finished league")
    wall = time.perf_counter() - t0
    s = statistics(folders["fig2a"], folders["fig2b"])
    print(f"{'statistic':38s} {'ours':>9s} {'paper':>9s}  aimed for")
    for k, (paper, (lo, hi)) in TARGETS.items():
        v = s[k]
        mark = "ok" if lo <= v <= hi else "OUT"
        print(f"{k:38s} {v:9.3f} {paper:9.3f}  [{lo:g}, {hi:g}] {mark}")
    for k in s:
        if k not in TARGETS:
            print(f"{k:38s} {s[k]:9.3f}")
    print(f"{'distance outside the bands':38s} {band_distance(s):9.3f}")
    print(f"wall {wall:.0f} s")
    print(json.dumps({"benchmark": "calibrate", "world": worlds.name(world),
                      **{k: round(float(v), 4) for k, v in s.items()},
                      "band_distance": round(band_distance(s), 4), "wall_s": round(wall, 1)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
