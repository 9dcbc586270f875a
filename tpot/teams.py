"""Teams that play in a match: the scripted ones of the core, and TPOT-RL learners driven from Python.

A *spec* says what a team is (plain data, what a league's YAML becomes and what a worker receives); its
*runtime* (``spec.runtime(seed)``) is the live object with its learner, which plays game after game so
that learning carries over; ``spec.check()`` raises what the runtime would refuse, without building it.
The TPOT-RL runtime answers the core's decision points: for each, the feature e(s, a) of every action,
the partition P(s) = the player's formation position, the learner's choice; and it turns the core's
action-outcome records into rewards R and updates eq. (1).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from . import _core
from .features import FEATURES, make_feature
from .learner import PAPER_SCHEDULE, LearnerConfig, Schedule, TPOTLearner
from .match import DEFAULT_TARGETS, PASS_CHOICES, Team
from .reward import RewardConfig

SCRIPTED_KINDS = _core.SCRIPTED_KINDS      # the core's own teams (tp_team_kind): idle, random, switching, ...
_OUTCOME_FIELDS = _core.OUTCOME_DTYPE.names         # a row of Match.outcome_rows(), in this order
_POSITION, _ACTION, _FEATURE_VALUE = (_OUTCOME_FIELDS.index(k) for k in ("position", "action", "feature_value"))


@dataclass(frozen=True)
class ScriptedSpec:
    """A team played entirely in the core: one of SCRIPTED_KINDS (random, switching, forward, idle, ...)."""

    name: str
    kind: str = "random"
    switch_interval_cycles: int = 0
    shoot_range: float = 20.0          # m: switching: its players shoot from this distance to the goal or closer
    heur_threshold: float = 0.5        # forward, switching: a kick line is clear when its heur index is at least this
    passing: str = "pass-model"        # switching: its receiver by its pass model, or by a clear kick line (tpot.match.PASS_CHOICES)
    pass_model: str = "default"        # the pass model of passing: pass-model (tpot.passmodel.load_nodes)
    formation: tuple | None = None
    targets: tuple | None = None
    goalie: int = 0
    view: str = "normal"

    def check(self) -> None:
        if self.kind not in SCRIPTED_KINDS:
            raise ValueError(f"kind {self.kind!r} is not a scripted team kind ({', '.join(SCRIPTED_KINDS)})")
        if self.passing not in PASS_CHOICES:
            raise ValueError(f"passing {self.passing!r} is not one of {', '.join(PASS_CHOICES)}")

    def runtime(self, seed: int = 0) -> "ScriptedRuntime":
        return ScriptedRuntime(self)

    def to_dict(self) -> dict:
        return {**asdict(self), "type": "scripted"}


class LearningSpec:
    """What the learning teams' specs (TPOTSpec, IQLSpec) share: each is a frozen dataclass with the fields
    name, t_lim, sample_cycles, phi, r_o, formation, targets, goalie, view and frozen_from, and a
    learner_config(); it plays as an external team whose decisions its runtime answers, rewarded by
    TPOT-RL's R (t_lim, phi, r_o)."""

    TYPE = ""            # the spec's type in saved tables' metadata

    def n_actions(self) -> int:
        return len(self.targets) if self.targets is not None else len(DEFAULT_TARGETS)

    def reward_config(self, half_length: float = 52.5) -> RewardConfig:
        return RewardConfig(t_lim=self.t_lim, phi=self.phi, half_length=half_length, **dict(self.r_o))

    def team(self) -> Team:
        """The core's view of the team (tpot.match.Team)."""
        return Team("external", formation=self.formation, targets=self.targets, goalie=self.goalie, view=self.view,
                    record_outcomes=True, t_lim_cycles=self.t_lim, sample_cycles=self.sample_cycles, name=self.name)

    def to_dict(self) -> dict:
        return {**asdict(self), "type": self.TYPE}


@dataclass(frozen=True)
class TPOTSpec(LearningSpec):
    """A TPOT-RL team: the feature e and |U|, the filter W, eq. 1's alpha, exploration, the empty-B(s)
    policy, the reward's t_lim, phi and r_o, and the team's formation and kick targets (the actions)."""

    name: str
    feature: str = "none"
    n_values: int | None = None
    W: tuple[int, ...] | None = None
    alpha: float = 0.02
    exploration: str = "epsilon"
    schedule: tuple[tuple[float, float], ...] = PAPER_SCHEDULE
    empty: str = "random"
    t_lim: int = 300
    sample_cycles: int = 10
    phi: float = 10.0
    r_o: tuple[tuple[str, float], ...] = ()
    heur_threshold: float = 0.5
    pass_model: str = "default"
    formation: tuple | None = None
    targets: tuple | None = None
    goalie: int = 0
    view: str = "normal"
    frozen_from: str | None = None     # a saved table: the team plays it greedily and does not learn

    TYPE = "tpot-rl"

    def resolved_n_values(self) -> int:
        if self.n_values is not None:
            return int(self.n_values)
        return FEATURES[self.feature].default_n_values if self.feature in FEATURES else 2

    def resolved_W(self) -> tuple[int, ...]:
        if self.W is not None:
            return tuple(self.W)
        return (self.resolved_n_values() - 1,)   # keep the likely successes

    def learner_config(self) -> LearnerConfig:
        return LearnerConfig(n_actions=self.n_actions(), n_values=self.resolved_n_values(),
                             n_partitions=_core.TEAM_SIZE, W=self.resolved_W(), alpha=self.alpha,
                             exploration=self.exploration, schedule=Schedule(tuple(self.schedule)), empty=self.empty)

    def check(self) -> None:
        _tpot_parts(self, 0, None)

    def runtime(self, seed: int = 0) -> "TPOTRuntime":
        return TPOTRuntime(self, seed=seed)


def _tpot_parts(spec: TPOTSpec, seed: int, learner: TPOTLearner | None):
    """A TPOT-RL team's learner (new, given, or its frozen table) and feature e, checked against each other."""
    if learner is None and spec.frozen_from:
        learner = TPOTLearner.load(spec.frozen_from, seed=seed)
    learner = learner or TPOTLearner(spec.learner_config(), seed=seed)
    if learner.config.n_actions != spec.n_actions():
        raise ValueError(f"team {spec.name}: the table has {learner.config.n_actions} actions, the team "
                         f"{spec.n_actions()} targets")
    feature = make_feature(spec.feature, spec.resolved_n_values(), seed=seed, heur_threshold=spec.heur_threshold)
    if feature.n_values != learner.config.n_values:
        raise ValueError(f"team {spec.name}: feature {spec.feature} has {feature.n_values} values, the "
                         f"table {learner.config.n_values}")
    return learner, feature


def spec_team(spec) -> Team:
    """The core's view of a spec (tpot.match.Team)."""
    if isinstance(spec, ScriptedSpec):
        return Team(spec.kind, formation=spec.formation, targets=spec.targets, goalie=spec.goalie, view=spec.view,
                    switch_interval_cycles=spec.switch_interval_cycles, shoot_range=spec.shoot_range,
                    heur_threshold=spec.heur_threshold, pass_choice=spec.passing, name=spec.name)
    return spec.team()


class ScriptedRuntime:
    learning = False

    def __init__(self, spec: ScriptedSpec):
        self.spec = spec
        self.learner = None
        self._pass_nodes = None

    def team(self) -> Team:
        return spec_team(self.spec)

    def begin_game(self, match, side: int, game: float, seed: int) -> None:
        """Before each game: the pass model of a team that chooses its receivers with it."""
        if self.spec.kind == "switching" and self.spec.passing == "pass-model":
            if self._pass_nodes is None:
                from .passmodel import load_nodes
                self._pass_nodes = load_nodes(self.spec.pass_model)
            match.set_pass_model(side, self._pass_nodes)


class TPOTRuntime:
    """A TPOT-RL team across games: its learner, feature and reward."""

    def __init__(self, spec: TPOTSpec, seed: int = 0, learner: TPOTLearner | None = None):
        self.spec = spec
        self.learner, self.feature = _tpot_parts(spec, seed, learner)
        self.reward = spec.reward_config()
        self.learning = spec.frozen_from is None
        self.learner.learning = self.learning
        self.n_actions = spec.n_actions()
        self._pass_nodes = None
        self.rewards_this_game: list[float] = []

    def team(self) -> Team:
        return spec_team(self.spec)

    def set_learning(self, on: bool) -> None:
        self.learning = on and self.spec.frozen_from is None
        self.learner.learning = self.learning

    def begin_game(self, match, side: int, game: float, seed: int) -> None:
        """Before each game: the schedule's clock, fresh random streams, the pass model for e = dt."""
        self.learner.game = float(game)
        self.learner.set_seed(seed)
        if hasattr(self.feature, "set_seed"):
            self.feature.set_seed(seed + 1)
        self.reward = replace(self.reward, half_length=float(match.params.pitch_length) / 2)
        if self.spec.feature == "dt":
            if self._pass_nodes is None:
                from .passmodel import load_nodes
                self._pass_nodes = load_nodes(self.spec.pass_model)
            match.set_pass_model(side, self._pass_nodes)
        self.rewards_this_game = []

    def decide(self, decision) -> tuple[int, int]:
        """One decision point (a tp_decision record): (action, e(s, action))."""
        e = self.feature.values(decision, self.n_actions)
        a = self.learner.choose(int(decision["position"]), e)
        return a, e[a]

    def decide_slot(self, slots, k: int) -> tuple[int, int]:
        """:meth:`decide` for slot k of a match's DecisionSlots (what play_game asks a runtime that has
        this method)."""
        e = self.feature.values_from(slots, k, self.n_actions)
        a = self.learner.choose(slots.position[k], e)
        return a, e[a]

    def reinforce(self, records) -> None:
        """Rewards from closed outcome records (tp_outcome records, as Match.outcomes() gives them), and eq. (1)."""
        self.reinforce_rows(np.asarray(records, _core.OUTCOME_DTYPE).tolist())

    def reinforce_rows(self, rows) -> None:
        """:meth:`reinforce` for records as tuples in tp_outcome's field order (Match.outcome_rows(); what
        play_game hands a runtime that has this method)."""
        rew, update, rewards = self.reward, self.learner.update, self.rewards_this_game
        for row in rows:
            r = rew.reward_of_row(row)
            rewards.append(r)
            update(row[_POSITION], row[_ACTION], row[_FEATURE_VALUE], r)


def frozen_meta(path: str | Path, name: str | None = None) -> dict:
    """The team spec a saved table carries in its metadata, named and pointing at the table (frozen_from)."""
    from .learner import read_table
    doc = read_table(path)
    meta = doc.get("meta", {}) if isinstance(doc, dict) else None
    meta = meta.get("spec") if isinstance(meta, dict) else None
    if not isinstance(meta, dict):
        raise ValueError(f"{path}: the table has no team spec in its metadata")
    meta = dict(meta)
    meta["name"] = name or meta.get("name", Path(path).stem)
    meta["frozen_from"] = str(path)
    return meta


def load_frozen_spec(path: str | Path, name: str | None = None) -> TPOTSpec:
    """A frozen team from a saved table: its spec comes from the table's metadata."""
    meta = frozen_meta(path, name)
    meta.pop("type", None)
    for k in ("W", "formation", "targets"):
        if meta.get(k) is not None:
            meta[k] = tuple(tuple(x) if isinstance(x, list) else x for x in meta[k])
    meta["schedule"] = tuple(tuple(p) for p in meta.get("schedule", PAPER_SCHEDULE))
    meta["r_o"] = tuple(tuple(p) for p in meta.get("r_o", ()))
    return TPOTSpec(**meta)
