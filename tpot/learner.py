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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from .numbers import NumberError, is_number, number, shown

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
        if not all(math.isfinite(g) and math.isfinite(v) for g, v in pts):
            raise ValueError("schedule points must be finite numbers")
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
    chosen / available never exceeds 1. The counters are rewritten in place (a learner counts through
    views of them); to replace them, replace the whole Stats.
    """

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
        if not isinstance(d, dict):
            raise ValueError("stats must be an object of counters")
        for k, v in d.items():
            if k not in COUNTERS:
                raise ValueError(f"stats: unknown counter {str(k)[:40]!r}")
            setattr(s, k, json_array(v, getattr(s, k).shape, f"stats.{k}", counts=True))
        return s

    def reset(self) -> None:
        for k in COUNTERS:
            getattr(self, k)[...] = 0


class _Viewed:
    """An attribute whose memory the learner's flat views read (q, visits, stats; see TPOTLearner._flat):
    setting it drops the views, and the next decision or update binds them again. A decision then only
    asks whether it has views, not whether each array is still the one they were made of."""

    def __set_name__(self, owner, name):
        self.key = "_" + name

    def __get__(self, obj, owner=None):
        return self if obj is None else obj.__dict__[self.key]

    def __set__(self, obj, value):
        obj.__dict__[self.key] = value
        obj._bound = None


class TPOTLearner:
    """The Q-table of one team: q[P(s), a, e(s, a)], with its counters and action selection."""

    q = _Viewed()          # [P(s), a, e(s, a)] float64
    visits = _Viewed()     # updates of each cell of q
    stats = _Viewed()      # the learning counters (Stats)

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
        self._bound = None                # _flat()'s views
        self._exploration = (None, 0.0)   # _epsilon()'s ((game, learning), value)

    def __getstate__(self) -> dict:
        return {**self.__dict__, "_bound": None}     # memoryviews do not pickle; _flat() binds them again

    # ---- action selection (section 2.3) ----
    def exploration_value(self) -> float:
        """Epsilon (or the Boltzmann temperature) now; 0 when not learning (greedy evaluation)."""
        return self.config.schedule(self.game) if self.learning else 0.0

    def _flat(self) -> tuple:
        """Flat memoryviews of q, visits and the counters (the same memory as the arrays): a decision reads
        and counts at plain-Python speed, where indexing the arrays costs a numpy scalar per access. Bound
        again after an array was replaced (``learner.stats = Stats.from_json(...)``: _Viewed drops them);
        a decision asks ``self._bound or self._flat()``."""
        if self._bound is None:
            st = self.stats
            self._bound = tuple(_flat_view(a) for a in (
                self.q, self.visits, st.decisions, st.reinforcements, st.all_filtered, st.available, st.chosen,
                st.chosen_empty, st.filtered))
        return self._bound

    def _epsilon(self) -> float:
        """exploration_value(), worked out once per game clock (it is asked at every decision)."""
        key = (self.game, self.learning)
        if self._exploration[0] != key:
            self._exploration = (key, self.exploration_value())
        return self._exploration[1]

    def choose(self, partition: int, features: Sequence[int]) -> int:
        """The action for a state with f(s) = <features..., partition>; updates the counters."""
        c = self.config
        n, n_values = c.n_actions, c.n_values
        if not 0 <= partition < c.n_partitions:
            raise IndexError(f"partition {partition} is outside 0..{c.n_partitions - 1}")
        if min(features) < 0:      # (a value beyond U raises IndexError at in_w)
            raise ValueError(f"feature values must lie in U = 0..{n_values - 1}, got {list(features)}")
        q, _, decisions, _, all_filtered, available, chosen, chosen_empty, filtered = self._bound or self._flat()
        in_w = self._in_w
        decisions[partition] += 1
        row = partition * n        # the counters' row of P(s); q's cell (P(s), a, e) is (row + a) * |U| + e
        B = []
        for a in range(n):
            if in_w[features[a]]:
                B.append(a)
                available[row + a] += 1
            else:
                filtered[row + a] += 1
        rng = self._rng
        counter = chosen
        if not B:
            all_filtered[partition] += 1
            counter = chosen_empty
            if c.empty == "random":
                a = rng.randrange(n)
                counter[row + a] += 1
                return a
            B = list(range(n))    # rough estimates: the filtered actions' own Q-values
        x = self._epsilon()
        if c.exploration == "epsilon" and x > 0.0 and rng.random() < x:
            a = rng.choice(B)
        else:
            values = [q[(row + a) * n_values + features[a]] for a in B]    # Q(f(s), a) = q[P(s), a, e(s, a)]
            a = self._boltzmann(B, values, x) if c.exploration == "boltzmann" and x > 0.0 else self._argmax(B, values)
        counter[row + a] += 1
        return a

    def _argmax(self, B, values) -> int:
        """The action of B with the largest Q; among equals, one at random."""
        best = max(values)
        if values.count(best) == 1:
            return B[values.index(best)]
        ties = [a for a, v in zip(B, values) if v == best]
        return self._rng.choice(ties)

    def _boltzmann(self, B, values, temperature) -> int:
        vals = [v / temperature for v in values]
        top = max(vals)
        weights = [math.exp(v - top) for v in vals]
        return self._rng.choices(B, weights=weights)[0]

    # ---- value function learning (section 2.2, eq. 1) ----
    def update(self, partition: int, action: int, feature_value: int, reward: float) -> None:
        """Q(v, a) <- Q(v, a) + alpha (r - Q(v, a)), for the value of e(s, a) the action was chosen under."""
        if not self.learning:
            return
        c = self.config
        if not (0 <= partition < c.n_partitions and 0 <= action < c.n_actions and 0 <= feature_value < c.n_values):
            raise IndexError(f"(partition, action, feature value) = ({partition}, {action}, {feature_value}) is "
                             f"outside the table's {c.n_partitions} x {c.n_actions} x {c.n_values}")
        q, visits, _, reinforcements, *_ = self._bound or self._flat()
        i = (partition * c.n_actions + action) * c.n_values + feature_value
        q[i] += c.alpha * (reward - q[i])
        visits[i] += 1
        reinforcements[partition] += 1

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
        """A learner from its table (what :meth:`to_json` wrote), every value checked: ValueError otherwise."""
        check_format(doc, FORMAT, FORMAT_VERSION)
        check_keys(doc, ("format", "version", "config", "game", "q", "visits", "stats"), ("meta",))
        cfg = check_config(doc["config"], {"n_actions": int, "n_values": int, "n_partitions": int, "W": list,
                                           "alpha": float, "exploration": str, "schedule": list, "empty": str,
                                           "q_init": float}, dims=("n_partitions", "n_actions", "n_values"))
        cfg["W"] = tuple(json_array(cfg["W"], (len(cfg["W"]),), "config.W", counts=True).tolist())
        cfg["schedule"] = schedule_points(cfg["schedule"])
        learner = cls(LearnerConfig(**cfg), seed=seed)
        learner.q[...] = json_array(doc["q"], learner.q.shape, "q")
        learner.visits[...] = json_array(doc["visits"], learner.visits.shape, "visits", counts=True)
        learner.stats = Stats.from_json(doc["stats"], cfg["n_partitions"], cfg["n_actions"])
        learner.game = game_clock(doc["game"])
        return learner

    @classmethod
    def load(cls, path: str | os.PathLike, seed: int | None = None) -> "TPOTLearner":
        return cls.from_json(read_table(path), seed=seed)

    def set_seed(self, seed: int) -> None:
        self._rng.seed(seed)


def _flat_view(a: np.ndarray) -> memoryview:
    """A 1-D memoryview of a C-contiguous array's memory (indexing it gives plain Python numbers)."""
    return memoryview(a).cast("B").cast(a.dtype.char)


def check_format(doc: dict, fmt: str, version: int) -> None:
    """Refuses a document that is not `fmt` at `version` (ValueError)."""
    if not isinstance(doc, dict):
        raise ValueError(f"not a {fmt} file (a JSON {type(doc).__name__}, not an object)")
    if doc.get("format") != fmt:
        raise ValueError(f"not a {fmt} file (format {doc.get('format')!r})")
    if doc.get("version") != version:
        raise ValueError(f"{fmt} version {doc.get('version')} is not supported (this is version {version})")


# ---- reading a table: every value checked ---------------------------------------------------------

MAX_TABLE_BYTES = 64 << 20      # a TPOT-RL table is a few KiB, an IQL one at most a few MiB
MAX_TABLE_VALUES = 10_000_000   # values in one array of a table


def read_table(path: str | os.PathLike) -> dict:
    """The JSON document of a table file; ValueError (naming the file) for one that is too big or not JSON,
    and for whatever the loader then refuses."""
    from . import inputs
    try:
        text = inputs.read_text(path, MAX_TABLE_BYTES)
        return json.loads(text)
    except RecursionError:
        raise ValueError(f"{path}: JSON nested too deeply") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: invalid JSON ({e})") from None


def check_keys(doc: dict, required: Sequence[str], optional: Sequence[str] = ()) -> None:
    missing = [k for k in required if k not in doc]
    if missing:
        raise ValueError(f"the table lacks {', '.join(missing)}")
    extra = [str(k)[:40] for k in doc if k not in required and k not in optional]
    if extra:
        raise ValueError(f"the table has unknown keys {', '.join(map(repr, extra))}")


def check_config(cfg, types: dict, dims: Sequence[str] = ()) -> dict:
    """A table's config: exactly the keys of `types`, each of its type (int: whole numbers within
    [1, 10^6]; float: finite numbers); the table's shape, the product of the `dims`, at most
    MAX_TABLE_VALUES values."""
    if not isinstance(cfg, dict):
        raise ValueError("config must be an object")
    check_keys(cfg, tuple(types))
    out = {}
    for k, tp in types.items():
        v = cfg[k]
        if tp is int:               # a table writes its counts as JSON integers: 8.0 is not one
            if isinstance(v, float) or not is_number(v, integer=True, lo=1, hi=1_000_000):
                raise ValueError(f"config.{k} must be a whole number within [1, 1000000], got {_shown(v)}")
        elif tp is float:
            try:
                v = number(v)
            except NumberError as e:
                raise ValueError(f"config.{k} {e}") from None
        elif not isinstance(v, tp):
            raise ValueError(f"config.{k} must be a {'list' if tp is list else 'string'}, got {_shown(v)}")
        out[k] = v
    size = math.prod(out[k] for k in dims)
    if size > MAX_TABLE_VALUES:
        raise ValueError(f"the table would hold {size} values ({' x '.join(str(out[k]) for k in dims)}), more than "
                         f"{MAX_TABLE_VALUES}")
    return out


def schedule_points(points) -> Schedule:
    arr = json_array(points, (len(points), 2), "config.schedule") if isinstance(points, list) and points else None
    if arr is None:
        raise ValueError("config.schedule must be a non-empty list of [game, value] points")
    return Schedule(tuple((float(g), float(v)) for g, v in arr))


def game_clock(value) -> float:
    try:
        return number(value, lo=0.0, hi=1e12)
    except NumberError:
        raise ValueError(f"game must be a number within [0, 1e12], got {_shown(value)}") from None


def json_array(value, shape: tuple, where: str, counts: bool = False) -> np.ndarray:
    """A JSON array of exactly `shape`: finite numbers, or (`counts`) whole numbers at least 0."""
    if not isinstance(value, list):
        raise ValueError(f"{where} must be an array of shape {list(shape)}, got {_shown(value)}")
    if math.prod(shape) > MAX_TABLE_VALUES:
        raise ValueError(f"{where} would hold {math.prod(shape)} values, more than {MAX_TABLE_VALUES}")
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError, OverflowError):
        raise ValueError(f"{where} must be an array of shape {list(shape)} (it is ragged)") from None
    if arr.shape != tuple(shape):
        raise ValueError(f"{where} has shape {list(arr.shape)}, expected {list(shape)}")
    if counts:
        if arr.size and arr.dtype.kind not in "iu":
            raise ValueError(f"{where} must hold whole numbers")
        arr = arr.astype(np.int64)
        if arr.size and arr.min() < 0:
            raise ValueError(f"{where} must hold counts (at least 0), got {arr.min()}")
        return arr
    if arr.size and arr.dtype.kind not in "iuf":
        raise ValueError(f"{where} must hold numbers")
    arr = arr.astype(np.float64)
    bad = np.argwhere(~np.isfinite(arr))
    if len(bad):
        raise ValueError(f"{where}{list(map(int, bad[0]))} is {arr[tuple(bad[0])]}, not a finite number")
    return arr


def _shown(v) -> str:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return shown(v)
    text = repr(v) if isinstance(v, (str, type(None))) else f"a {type(v).__name__}"
    return text if len(text) <= 40 else text[:37] + "..."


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
