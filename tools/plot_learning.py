#!/usr/bin/env python3
"""Learning diagnostics: Q-values per position and action over games; actions available, chosen, filtered.

    python tools/plot_learning.py out/quickstart                   # every learner of every run
    python tools/plot_learning.py out/quickstart --run 0 --team tpot-u1

For each run and each learning team in it, two figures in DIR/plots (or --out):
  q-rNNN-TEAM       one panel per position: Q[P][a][e] after each game (a colour per action, solid for the
                    feature values in W, dashed for the filtered ones); evaluation games shaded (frozen)
  actions-rNNN-TEAM per game and action: times available (in B(s)), chosen, filtered out
and one line per figure pair on stdout with the paper's section-4 checks over the evaluation games (or
the training games without them): the forward actions' share of the times they were available, and
the share of action options the filter removed.
"""

from __future__ import annotations

import sys

import _plotcli
from tpot.plots import action_summary, actions_figure, learning_teams, q_figure, summary_line


def _figures(res, args):
    runs = [r for r in res.runs() if not args.run or r.run in args.run]
    if args.run and not runs:
        raise ValueError(f"no run {', '.join(map(str, args.run))} in {res.out} (runs 0..{res.runs()[-1].run})")
    out = []
    for info in runs:
        for team in learning_teams(info):
            if args.team and team not in args.team:
                continue
            stem = f"r{info.run:03d}-{team}"
            try:
                out.append((f"q-{stem}", q_figure(res, info, team)))
            except ValueError as e:
                print(f"plot_learning.py: no Q figure for {stem}: {e}", file=sys.stderr)
            out.append((f"actions-{stem}", actions_figure(res, info, team)))
            phase = "evaluation" if "evaluation" in info.games else "training"
            s = action_summary(info, team, phase)
            print(f"r{info.run:03d} {team} ({phase}, {s['games']} games): {summary_line(s)}")
    if not out:
        raise ValueError(f"{res.out}: no learning team to plot" + (f" named {', '.join(args.team)}" if args.team
                                                                  else ""))
    return out


def main(argv=None) -> int:
    doc = __doc__.split("\n\n")
    ap = _plotcli.parser("plot_learning.py", doc[0], "\n\n".join(doc[1:]))
    ap.add_argument("--run", type=int, action="append", default=[], metavar="N", help="only run N (repeatable)")
    ap.add_argument("--team", action="append", default=[], metavar="NAME", help="only this team (repeatable)")
    return _plotcli.run("plot_learning.py", ap, argv, _figures)


if __name__ == "__main__":
    sys.exit(main())
