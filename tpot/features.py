"""Action-dependent features e(s, a) of a kick, for TPOT-RL in soccer (paper sections 3.1 and 4).

Each feature maps the decision the core hands over (the player's own world model, see tp_decision) to
one value in U = {0, ..., |U|-1} per action (kick target). Larger values mean "more likely to succeed",
so W = {|U| - 1} keeps the likely successes.

- ``none``: |U| = 1, e is constant, the only state feature left is the position P(s) (Fig. 2(a), 2(b.1)).
- ``rand``: |U| configurable, e(s, a) drawn uniformly at random each time (Fig. 2(b.4)).
- ``heur``: the obstruction-free index of the kick line (the core computes it: tp_decision.heur),
  thresholded into failure 0 / success 1 (Fig. 2(b.5)).
- ``dt``: the learned pass evaluator's confidence of success (tp_decision.dt_success, evaluated in the
  core from the team's pass model), clustered into |U| equal-width confidence bins (Fig. 2(b.2), 2(b.3)).
"""

from __future__ import annotations

import random

FEATURES = ("none", "rand", "heur", "dt")


class Feature:
    name = "none"

    def __init__(self, n_values: int = 1):
        if n_values < 1:
            raise ValueError("a feature needs at least one value")
        self.n_values = n_values

    def values(self, decision, n_actions: int) -> list[int]:
        return [0] * n_actions


class RandFeature(Feature):
    name = "rand"

    def __init__(self, n_values: int = 2, seed: int | None = None):
        super().__init__(n_values)
        self._rng = random.Random(seed)

    def set_seed(self, seed: int) -> None:
        self._rng.seed(seed)

    def values(self, decision, n_actions: int) -> list[int]:
        r, n = self._rng.randrange, self.n_values
        return [r(n) for _ in range(n_actions)]


class HeurFeature(Feature):
    name = "heur"

    def __init__(self, threshold: float = 0.5):
        super().__init__(2)
        self.threshold = float(threshold)

    def values(self, decision, n_actions: int) -> list[int]:
        t = self.threshold
        return [1 if h >= t else 0 for h in decision["heur"][:n_actions].tolist()]


class DTFeature(Feature):
    name = "dt"

    def __init__(self, n_values: int = 2):
        super().__init__(n_values)

    def values(self, decision, n_actions: int) -> list[int]:
        p = decision["dt_success"][:n_actions].tolist()
        if p and p[0] < 0:
            raise RuntimeError("e = dt needs a pass model loaded for the team (Match.set_pass_model)")
        n = self.n_values
        top = n - 1
        return [min(int(x * n), top) for x in p]


def make_feature(name: str, n_values: int | None = None, seed: int | None = None, heur_threshold: float = 0.5):
    if name == "none":
        return Feature(1 if n_values is None else n_values)
    if name == "rand":
        return RandFeature(2 if n_values is None else n_values, seed)
    if name == "heur":
        if n_values not in (None, 2):
            raise ValueError("e = heur has |U| = 2 (failure, success)")
        return HeurFeature(heur_threshold)
    if name == "dt":
        return DTFeature(2 if n_values is None else n_values)
    raise ValueError(f"unknown feature {name!r}; choose one of {', '.join(FEATURES)}")
