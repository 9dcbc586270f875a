#!/usr/bin/env python3
"""Fig. 2(a): cumulative goals of both teams over the training games, every run of a league.

    python tools/plot_cumulative_goals.py out/paper-fig2a          # -> out/paper-fig2a/plots/cumulative-goals.{png,svg}

One panel per pairing; each repeat's two lines (home solid, away dashed); the learners' exploration
breakpoints (where their schedule changes: 40, 80, 120 in the paper) as dotted lines with the new value.
"""

from __future__ import annotations

import sys

import _plotcli
from tpot.plots import cumulative_goals_figure


def main(argv=None) -> int:
    doc = __doc__.split("\n\n")
    ap = _plotcli.parser("plot_cumulative_goals.py", doc[0], "\n\n".join(doc[1:]))
    ap.add_argument("--phase", default="training", help="the phase to plot (default: training)")
    return _plotcli.run("plot_cumulative_goals.py", ap, argv,
                        lambda res, args: [("cumulative-goals", cumulative_goals_figure(res, args.phase))])


if __name__ == "__main__":
    sys.exit(main())
