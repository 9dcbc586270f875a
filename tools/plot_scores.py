#!/usr/bin/env python3
"""Fig. 2(b): cumulative scores over the evaluation games, per configuration, with the spread over repeats.

    python tools/plot_scores.py out/paper-fig2b                    # -> out/paper-fig2b/plots/scores.{png,svg}

One panel per pairing (a configuration): both teams' cumulative goals over the evaluation games, the
mean over repeats as a line and the range from the lowest to the highest repeat as a band; the title
holds the mean final score (the paper's "172-113") and each side's range.
"""

from __future__ import annotations

import sys

import _plotcli
from tpot.plots import scores_figure


def main(argv=None) -> int:
    doc = __doc__.split("\n\n")
    ap = _plotcli.parser("plot_scores.py", doc[0], "\n\n".join(doc[1:]))
    ap.add_argument("--phase", default="evaluation", help="the phase to plot (default: evaluation)")
    return _plotcli.run("plot_scores.py", ap, argv, lambda res, args: [("scores", scores_figure(res, args.phase))])


if __name__ == "__main__":
    sys.exit(main())
