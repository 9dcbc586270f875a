"""Action-dependent features e(s, a) of a kick, for TPOT-RL in soccer (paper sections 3.1 and 4).

Each feature maps the decision the core hands over (the player's own world model, see tp_decision) to
one value in U = {0, ..., |U|-1} per action (kick target). Larger values mean "more likely to succeed",
so W = {|U| - 1} keeps the likely successes.

- ``none``: |U| = 1, e is constant, the only state feature left is the position P(s) (Fig. 2(a), 2(b.1)).
- ``rand``: |U| configurable, e(s, a) drawn uniformly at random each time (Fig. 2(b.4)).
- ``heur``: the obstruction-free index of the kick line (the core computes it: tp_decision.heur),
  thresholded into failure 0 / success 1 (Fig. 2(b.5)).
- ``dt``: the learned pass evaluator's classification and its confidence (from tp_decision.dt_success,
  evaluated in the core from the team's pass model), clustered by confidence into |U| values
  (``confidence_cluster``; Fig. 2(b.2), 2(b.3)).
"""

from __future__ import annotations

import random


class Feature:
    """e = none: |U| = 1, one value for every action.

    A feature is a class with a ``name``, the |U| it has when a team does not say (``default_n_values``),
    ``fixed_n_values`` when |U| cannot be chosen (None when it can, with ``values_note`` naming the values
    in error messages), ``create`` (what a team's spec gives it: |U|, a seed, the heur threshold) and
    ``values`` (e(s, a) for each of the first n_actions kick targets of a decision). A new feature is a
    subclass and its row in :data:`FEATURES`; docs/core.md "Extending" works one through.

    ``values_from(slots, k, n_actions)`` is the decision loop's way in (tpot.game.play_game): the same
    values, read from slot k of the match's :class:`tpot.match.DecisionSlots`. By default it hands
    ``values`` the slot's record; the shipped features read their one field directly instead, and a
    subclass that defines ``values`` but not ``values_from`` gets the default back, so it is always
    its own ``values`` that decides.
    """

    name = "none"
    default_n_values = 1
    fixed_n_values: int | None = 1
    values_note = ""

    def __init__(self, n_values: int = 1):
        if n_values < 1:
            raise ValueError("a feature needs at least one value")
        self.n_values = n_values

    @classmethod
    def create(cls, n_values: int, seed: int | None, heur_threshold: float) -> "Feature":
        return cls(n_values)

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "values" in cls.__dict__ and "values_from" not in cls.__dict__:
            cls.values_from = Feature.values_from

    def values(self, decision, n_actions: int) -> list[int]:
        return [0] * n_actions

    def values_from(self, slots, k: int, n_actions: int) -> list[int]:
        return self.values(slots.record(k), n_actions)


class RandFeature(Feature):
    name = "rand"
    default_n_values = 2
    fixed_n_values = None

    def __init__(self, n_values: int = 2, seed: int | None = None):
        super().__init__(n_values)
        self._rng = random.Random(seed)

    @classmethod
    def create(cls, n_values: int, seed: int | None, heur_threshold: float) -> "RandFeature":
        return cls(n_values, seed)

    def set_seed(self, seed: int) -> None:
        self._rng.seed(seed)

    def values(self, decision, n_actions: int) -> list[int]:
        r, n = self._rng.randrange, self.n_values
        return [r(n) for _ in range(n_actions)]

    def values_from(self, slots, k: int, n_actions: int) -> list[int]:
        return self.values(None, n_actions)


class HeurFeature(Feature):
    name = "heur"
    default_n_values = 2
    fixed_n_values = 2
    values_note = " (failure, success)"

    def __init__(self, threshold: float = 0.5):
        super().__init__(2)
        self.threshold = float(threshold)

    @classmethod
    def create(cls, n_values: int, seed: int | None, heur_threshold: float) -> "HeurFeature":
        return cls(heur_threshold)

    def values(self, decision, n_actions: int) -> list[int]:
        return self._classes(decision["heur"][:n_actions].tolist())

    def values_from(self, slots, k: int, n_actions: int) -> list[int]:
        return self._classes(slots.floats(k, "heur", n_actions))

    def _classes(self, heur: list[float]) -> list[int]:
        t = self.threshold
        return [1 if h >= t else 0 for h in heur]


def confidence_cluster(p_success: float, n_values: int) -> int:
    """The value in U = {0..n_values-1} of a pass the tree gives P(success) = p_success.

    The paper (section 4): "Each possible pass is classified as either a likely success or a likely failure
    with a confidence factor. Outputs of the DT could be clustered based on the confidence factors." C4.5's
    output is a class and a confidence: the class is success when p_success >= 0.5, and the confidence is
    c = max(p_success, 1 - p_success), in [0.5, 1]. The failure class gets floor(|U| / 2) clusters and the
    success class ceil(|U| / 2); each class cuts its confidence range [0.5, 1] into that many equal-width
    bands. Values run from the most confident failure (0) through the least confident failure and the
    least confident success to the most confident success (|U| - 1), so W = {|U| - 1} keeps the most
    confident likely successes, |U| = 2 is failure 0 / success 1 (the paper's experiments), and |U| = 1
    is one value for every pass. For example, p_success = 0.1, 0.3, 0.5, 0.6, 0.8, 0.95 give 0, 0, 1, 1,
    2, 2 with |U| = 3; 0, 1, 2, 2, 3, 3 with |U| = 4; 0, 1, 2, 2, 3, 4 with |U| = 5.
    """
    n_failure = n_values // 2
    n_success = n_values - n_failure
    if p_success >= 0.5 or n_failure == 0:
        band = int((p_success - 0.5) * 2 * n_success)   # (c - 0.5) / 0.5 of the range, in bands
        return n_failure + max(0, min(band, n_success - 1))
    band = int((0.5 - p_success) * 2 * n_failure)
    return n_failure - 1 - min(band, n_failure - 1)


class DTFeature(Feature):
    """e = dt: the pass tree's classification, clustered by its confidence into |U| values
    (``confidence_cluster``). Needs the team's pass model in the core (the spec's pass_model; tpot.teams
    loads it)."""

    name = "dt"
    default_n_values = 2
    fixed_n_values = None

    def values(self, decision, n_actions: int) -> list[int]:
        return self._clusters(decision["dt_success"][:n_actions].tolist())

    def values_from(self, slots, k: int, n_actions: int) -> list[int]:
        return self._clusters(slots.floats(k, "dt_success", n_actions))

    def _clusters(self, p: list[float]) -> list[int]:
        if p and p[0] < 0:
            raise RuntimeError("e = dt needs a pass model loaded for the team (Match.set_pass_model)")
        n = self.n_values
        if n == 2:      # confidence_cluster(x, 2), the paper's failure 0 / success 1, without a call per pass
            return [1 if x >= 0.5 else 0 for x in p]
        return [confidence_cluster(x, n) for x in p]


# The features a team can name (TPOTSpec.feature, a league's `feature:`), by name.
FEATURES: dict[str, type[Feature]] = {cls.name: cls for cls in (
    Feature, RandFeature, HeurFeature, DTFeature)}


def n_values_problem(name: str, n_values: int | None) -> str | None:
    """Why |U| = n_values does not fit feature `name` (None when it does, or when the team leaves it out)."""
    cls = FEATURES[name]
    if n_values is None or cls.fixed_n_values is None or n_values == cls.fixed_n_values:
        return None
    return f"e = {name} has |U| = {cls.fixed_n_values}{cls.values_note}"


def make_feature(name: str, n_values: int | None = None, seed: int | None = None, heur_threshold: float = 0.5):
    """Feature `name` with |U| = n_values (the feature's default when None)."""
    if name not in FEATURES:
        raise ValueError(f"unknown feature {name!r}; choose one of {', '.join(FEATURES)}")
    problem = n_values_problem(name, n_values)
    if problem:
        raise ValueError(problem)
    cls = FEATURES[name]
    return cls.create(cls.default_n_values if n_values is None else n_values, seed, heur_threshold)
