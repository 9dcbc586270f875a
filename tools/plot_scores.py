#!/usr/bin/env python3
"""Scores over the evaluation games, per pairing, with the spread over repeats (and the paper's Fig. 2(b)).

    python tools/plot_scores.py out/quickstart                     # -> out/quickstart/plots/scores.{png,svg}
    python tools/plot_scores.py out/paper-fig2b                    # also -> .../plots/fig2b.{png,svg}

One panel per pairing (a configuration): both teams' cumulative goals over the evaluation games, the
mean over repeats as a line and the range from the lowest to the highest repeat as a band; the title
holds the mean final score and each side's range. A league marked `paper_figure: fig2b` also gets
fig2b: the paper's figure as it drew it, grouped bars of the test scores, the paper's values beside.
"""

from __future__ import annotations

import sys

import _plotcli
from tpot.plots import fig2b_figure, paper_figure, scores_figure


def main(argv=None) -> int:
    doc = __doc__.split("\n\n")
    ap = _plotcli.parser("plot_scores.py", doc[0], "\n\n".join(doc[1:]))
    ap.add_argument("--phase", default="evaluation", help="the phase to plot (default: evaluation)")
    return _plotcli.run("plot_scores.py", ap, argv, _figures)


def _figures(res, args):
    out = [("scores", scores_figure(res, args.phase))]
    if paper_figure(res) == "fig2b":
        out.append(("fig2b", fig2b_figure(res, args.phase)))
    return out


if __name__ == "__main__":
    sys.exit(main())
