"""TPOT-RL: team-partitioned, opaque-transition reinforcement learning (Stone & Veloso, RoboCup-98, section 2).

This module knows nothing of soccer. An agent's policy maps a state s to an action in three steps:

1. **State generalisation.** f(s) = <e(s, a_0), ..., e(s, a_{n-1}), P(s)>: an action-dependent feature
   e : (S, A) -> U for each action, and the partition P : S -> M of the state space among the team's
   m agents. The caller computes both and hands them to :meth:`TPOTLearner.choose`.
2. **Value function learning.** Because e is action-dependent, Q(f(s), a_i) depends only on e(s, a_i)
   and P(s): the table holds one value per (P(s), a, e(s, a)), at most |A| * |U| * m values
   (:attr:`TPOTLearner.q`). After taking a in s with f(s) = v and receiving reward r, eq. (1):
   Q(v, a) <- Q(v, a) + alpha * (r - Q(v, a)). No bootstrapping: the next state is opaque.
3. **Action selection.** The action filter W ⊆ U keeps B(s) = {a in A | e(s, a) in W}; the agent picks
   from B(s) at random when exploring, by maximum Q when exploiting (epsilon-greedy on a piecewise-linear
   schedule by game, or Boltzmann). An empty B(s) is met either with a random action or with the rough Q
   estimates of the filtered actions (``empty="random"`` / ``"estimate"``).

Learned tables are saved as versioned JSON (no pickle), written atomically.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import random
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

FORMAT = "tpot-rl-qtable"
FORMAT_VERSION = 1

# The paper's schedule: the probability of acting randomly falls linearly from 1 to .5 at game 40, to .1
# at game 80, to .01 at game 120 and stays there.
PAPER_SCHEDULE = ((0.0, 1.0), (40.0, 0.5), (80.0, 0.1), (120.0, 0.01))


@dataclass(frozen=True)
class Schedule:
    """A piecewise-linear function of the game number, constant beyond its last breakpoint."""

    points: tuple[tuple[float, float], ...] = PAPER_SCHEDULE

    def __post_init__(self):
        pts = tuple((float(g), float(v)) for g, v in self.points)
        if not pts:
            raise ValueError("a schedule needs at least one (game, value) point")
        if any(b[0] <= a[0] for a, b in zip(pts, pts[1:])):
            raise ValueError("schedule games must increase strictly")
        object.__setattr__(self, "points", pts)

    def __call__(self, game: float) -> float:
        pts = self.points
        if game <= pts[0][0]:
            return pts[0][1]
        for (g0, v0), (g1, v1) in zip(pts, pts[1:]):
            if game <= g1:
                return v0 + (v1 - v0) * (game - g0) / (g1 - g0)
        return pts[-1][1]


@dataclass(frozen=True)
class LearnerConfig:
    """The soccer-independent settings of one TPOT-RL team.

    n_actions |A|; n_values |U| (feature values 0..|U|-1); n_partitions m = |M|; W the kept values;
    alpha the learning rate of eq. 1; exploration "epsilon" (the schedule gives the probability of a random
    action) or "boltzmann" (the schedule gives the temperature); empty "random" or "estimate".
    """

    n_actions: int = 8
    n_values: int = 1
    n_partitions: int = 11
    W: tuple[int, ...] = (0,)
    alpha: float = 0.02
    exploration: str = "epsilon"
    schedule: Schedule = field(default_factory=Schedule)
    empty: str = "random"
    q_init: float = 0.0

    def __post_init__(self):
        if self.n_actions < 1 or self.n_values < 1 or self.n_partitions < 1:
            raise ValueError("n_actions, n_values and n_partitions must be at least 1")
        w = tuple(sorted(set(int(u) for u in self.W)))
        if not w or any(u < 0 or u >= self.n_values for u in w):
            raise ValueError(f"W must be a non-empty subset of U = 0..{self.n_values - 1}, got {self.W}")
        object.__setattr__(self, "W", w)
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must lie in (0, 1], got {self.alpha}")
        if self.exploration not in ("epsilon", "boltzmann"):
            raise ValueError(f"exploration must be 'epsilon' or 'boltzmann', got {self.exploration!r}")
        if self.empty not in ("random", "estimate"):
            raise ValueError(f"empty must be 'random' or 'estimate', got {self.empty!r}")
        if not isinstance(self.schedule, Schedule):
            object.__setattr__(self, "schedule", Schedule(tuple(self.schedule)))


COUNTERS = ("decisions", "reinforcements", "all_filtered", "available", "chosen", "chosen_empty", "filtered")


class Stats:
    """Per-partition counters: the paper's learning statistics.

    A decision either chooses from B(s) (``chosen``) or, when the filter left nothing, from all actions
    (``chosen_empty``; ``all_filtered`` counts those decisions), so chosen[a] <= available[a] and a share
    chosen / available never exceeds 1.
    """

    FIELDS = ("decisions", "reinforcements", "all_filtered")

    def __init__(self, m: int, n: int):
        self.decisions = np.zeros(m, np.int64)       # actions chosen
        self.reinforcements = np.zeros(m, np.int64)  # action-reinforcement pairs (updates of eq. 1)
        self.all_filtered = np.zeros(m, np.int64)    # decisions where B(s) was empty
        self.available = np.zeros((m, n), np.int64)  # times a was in B(s)
        self.chosen = np.zeros((m, n), np.int64)     # times a was chosen from B(s): never more than available
        self.chosen_empty = np.zeros((m, n), np.int64)   # times a was chosen when B(s) was empty (all filtered)
        self.filtered = np.zeros((m, n), np.int64)   # times a was filtered out (e(s, a) not in W)

    def to_json(self) -> dict:
        return {k: getattr(self, k).tolist() for k in COUNTERS}

    @classmethod
    def from_json(cls, d: dict, m: int, n: int) -> "Stats":
        s = cls(m, n)
        for k, v in d.items():
            arr = np.asarray(v, np.int64)
            if arr.shape != getattr(s, k).shape:
                raise ValueError(f"stats {k} has shape {arr.shape}, expected {getattr(s, k).shape}")
            setattr(s, k, arr)
        return s

    def reset(self) -> None:
        for k in COUNTERS:
            getattr(self, k)[...] = 0


class TPOTLearner:
    """The Q-table of one team: q[P(s), a, e(s, a)], with its counters and action selection."""

    def __init__(self, config: LearnerConfig, seed: int | None = None):
        self.config = config
        c = config
        self.q = np.full((c.n_partitions, c.n_actions, c.n_values), float(c.q_init))
        self.visits = np.zeros((c.n_partitions, c.n_actions, c.n_values), np.int64)
        self.stats = Stats(c.n_partitions, c.n_actions)
        self.learning = True
        self.game = 0.0                   # the exploration schedule's clock, in games
        self._rng = random.Random(seed)
        self._in_w = [u in set(c.W) for u in range(c.n_values)]

    # ---- action selection (section 2.3) ----
    def exploration_value(self) -> float:
        """Epsilon (or the Boltzmann temperature) now; 0 when not learning (greedy evaluation)."""
        return self.config.schedule(self.game) if self.learning else 0.0

    def choose(self, partition: int, features: Sequence[int]) -> int:
        """The action for a state with f(s) = <features..., partition>; updates the counters."""
        c = self.config
        in_w = self._in_w
        q = self.q[partition]
        st = self.stats
        st.decisions[partition] += 1
        avail_row, filt_row = st.available[partition], st.filtered[partition]
        B = []
        for a in range(c.n_actions):
            if in_w[features[a]]:
                B.append(a)
                avail_row[a] += 1
            else:
                filt_row[a] += 1
        rng = self._rng
        counter = st.chosen
        if not B:
            st.all_filtered[partition] += 1
            counter = st.chosen_empty
            if c.empty == "random":
                a = rng.randrange(c.n_actions)
                counter[partition, a] += 1
                return a
            B = list(range(c.n_actions))    # rough estimates: the filtered actions' own Q-values
        x = self.exploration_value()
        if c.exploration == "epsilon":
            if x > 0.0 and rng.random() < x:
                a = B[rng.randrange(len(B))]
            else:
                a = self._argmax(q, B, features)
        else:
            a = self._boltzmann(q, B, features, x) if x > 0.0 else self._argmax(q, B, features)
        counter[partition, a] += 1
        return a

    def _argmax(self, q, B, features) -> int:
        best, ties = -math.inf, []
        for a in B:
            v = q[a, features[a]]
            if v > best:
                best, ties = v, [a]
            elif v == best:
                ties.append(a)
        return ties[0] if len(ties) == 1 else ties[self._rng.randrange(len(ties))]

    def _boltzmann(self, q, B, features, temperature) -> int:
        vals = [q[a, features[a]] / temperature for a in B]
        top = max(vals)
        weights = [math.exp(v - top) for v in vals]
        return self._rng.choices(B, weights=weights)[0]

    # ---- value function learning (section 2.2, eq. 1) ----
    def update(self, partition: int, action: int, feature_value: int, reward: float) -> None:
        """Q(v, a) <- Q(v, a) + alpha (r - Q(v, a)), for the value of e(s, a) the action was chosen under."""
        if not self.learning:
            return
        q = self.q
        q[partition, action, feature_value] += self.config.alpha * (reward - q[partition, action, feature_value])
        self.visits[partition, action, feature_value] += 1
        self.stats.reinforcements[partition] += 1

    # ---- persistence ----
    def to_json(self) -> dict:
        c = self.config
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "config": {"n_actions": c.n_actions, "n_values": c.n_values, "n_partitions": c.n_partitions,
                       "W": list(c.W), "alpha": c.alpha, "exploration": c.exploration,
                       "schedule": [list(p) for p in c.schedule.points], "empty": c.empty, "q_init": c.q_init},
            "game": self.game,
            "q": self.q.tolist(),
            "visits": self.visits.tolist(),
            "stats": self.stats.to_json(),
        }

    def save(self, path: str | os.PathLike, extra: dict | None = None) -> None:
        """Writes the table as JSON, atomically (a temporary file renamed over the target)."""
        save_table(path, self.to_json(), extra)

    @classmethod
    def from_json(cls, doc: dict, seed: int | None = None) -> "TPOTLearner":
        check_format(doc, FORMAT, FORMAT_VERSION)
        cfg = dict(doc["config"])
        cfg["W"] = tuple(cfg["W"])
        cfg["schedule"] = Schedule(tuple(tuple(p) for p in cfg["schedule"]))
        learner = cls(LearnerConfig(**cfg), seed=seed)
        q = np.asarray(doc["q"], float)
        if q.shape != learner.q.shape:
            raise ValueError(f"q has shape {q.shape}, expected {learner.q.shape}")
        learner.q[...] = q
        learner.visits[...] = np.asarray(doc["visits"], np.int64)
        learner.stats = Stats.from_json(doc["stats"], cfg["n_partitions"], cfg["n_actions"])
        learner.game = float(doc.get("game", 0.0))
        return learner

    @classmethod
    def load(cls, path: str | os.PathLike, seed: int | None = None) -> "TPOTLearner":
        with open(path, encoding="utf-8") as f:
            return cls.from_json(json.load(f), seed=seed)

    def set_seed(self, seed: int) -> None:
        self._rng.seed(seed)


def check_format(doc: dict, fmt: str, version: int) -> None:
    """Refuses a document that is not `fmt` at `version` (ValueError)."""
    if doc.get("format") != fmt:
        raise ValueError(f"not a {fmt} file (format {doc.get('format')!r})")
    if doc.get("version") != version:
        raise ValueError(f"{fmt} version {doc.get('version')} is not supported (this is version {version})")


def save_table(path: str | os.PathLike, doc: dict, extra: dict | None = None) -> None:
    """A learner's table with optional metadata ("meta"), written atomically."""
    if extra:
        doc = {**doc, "meta": extra}
    save_json_atomic(path, doc)


def save_json_atomic(path: str | os.PathLike, doc: dict) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


# ---- the paper's worked examples (section 2) ----

def independent_q_values(n_actions: int, n_values: int, m: int = 1) -> tuple[int, int]:
    """(values of a full Q over V x A, independent values under action-dependence): |U|^|A| |A| m vs |A| |U| m."""
    return n_values ** n_actions * n_actions * m, n_actions * n_values * m


def empty_filter_fraction(n_actions: int, n_values: int, W: Sequence[int]) -> tuple[int, int]:
    """Counts, by enumerating every feature vector of U^|A|, those with no action passing W: (empty, total)."""
    w = set(W)
    empty = sum(1 for v in itertools.product(range(n_values), repeat=n_actions) if not any(u in w for u in v))
    return empty, n_values ** n_actions


def config_dict(config: LearnerConfig) -> dict:
    d = asdict(config)
    d["schedule"] = [list(p) for p in config.schedule.points]
    d["W"] = list(config.W)
    return d
