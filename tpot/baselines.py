"""Standard-RL baselines for TPOT-RL: independent Q-learning with bootstrapping (the paper's section 5).

"Typical RL paradigms update the value of a state-action pair based upon the value of the subsequent
state": after taking a in s and receiving r,

    Q(s, a) <- Q(s, a) + alpha (r + gamma max_a' Q(s', a') - Q(s, a))

where s' is the state next reached. Here each player learns its own table (independent learners, one
per formation position, as TPOT-RL's partition P(s) gives each player its own), s is a coarse grid of
the player's own position and the ball's (team frame, from its world model), r is the same TPOT-RL
reward R of the action's outcome record, and s' is the player's state at its *next* decision point:
the only later state it gets to observe. The transitions in between (what teammates and opponents did,
and when) are opaque, which is the paper's argument for eq. (1) without s'. A transition is complete
when both its reward (the record closed) and its s' (the player decided again) are known, in either
order; at the end of a game a transition with a reward but no s' is updated without bootstrapping.

Exploration is epsilon-greedy over all kick targets (no action filter, no action-dependent feature) on
the same piecewise-linear schedule as TPOT-RL's. Tables are saved as versioned JSON (no pickle),
written atomically. Leagues know the kind as ``iql`` (:data:`tpot.league.kinds.TEAM_KINDS`); the team that
always passes toward the opponent goal when it can is the core's native kind ``forward``;
:func:`forward_choice` is its rule in Python (for teammates in :mod:`tpot.env`, and to test the core's).
"""

from __future__ import annotations

import os
import random
from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np

from . import _core
from .learner import (PAPER_SCHEDULE, Schedule, Stats, check_config, check_format, check_keys, game_clock, json_array,
                      read_table, save_table, schedule_points)
from .match import Team
from .teams import LearningSpec, frozen_meta

__all__ = ["forward_choice", "IQLConfig", "IQLLearner", "IQLSpec", "IQLRuntime", "grid_state", "load_frozen_spec",
           "FORMAT", "FORMAT_VERSION"]

FORMAT = "tpot-rl-iql-table"
FORMAT_VERSION = 1
HEUR_THRESHOLD = 0.5     # the core's forward team: a kick line whose heur is at least this is free


def forward_choice(heur: Sequence[float], target_x: Sequence[float], threshold: float = HEUR_THRESHOLD) -> int:
    """The core's forward team's rule: the kick target nearest the opponent goal (largest x; the first of
    equals) whose heur is at least threshold, or the freest one when none is."""
    best, best_x = -1, -np.inf
    for a, (h, x) in enumerate(zip(heur, target_x)):
        if h >= threshold and x > best_x:
            best, best_x = a, x
    return best if best >= 0 else int(np.argmax(np.asarray(heur)))


@dataclass(frozen=True)
class IQLConfig:
    """One team's independent Q-learners: m tables of n_states x n_actions, the update's alpha and gamma, the
    exploration schedule (probability of a random action by game) and the initial value."""

    n_states: int
    n_actions: int = 8
    n_partitions: int = _core.TEAM_SIZE
    alpha: float = 0.1
    gamma: float = 0.9
    schedule: Schedule = field(default_factory=Schedule)
    q_init: float = 0.0

    def __post_init__(self):
        if self.n_states < 1 or self.n_actions < 1 or self.n_partitions < 1:
            raise ValueError("n_states, n_actions and n_partitions must be at least 1")
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must lie in (0, 1], got {self.alpha}")
        if not 0.0 <= self.gamma < 1.0:
            raise ValueError(f"gamma must lie in [0, 1), got {self.gamma}")
        if not isinstance(self.schedule, Schedule):
            object.__setattr__(self, "schedule", Schedule(tuple(self.schedule)))


class IQLLearner:
    """The tables q[partition, s, a] of one team, with epsilon-greedy selection and the bootstrapped update."""

    def __init__(self, config: IQLConfig, seed: int | None = None):
        self.config = c = config
        self.q = np.full((c.n_partitions, c.n_states, c.n_actions), float(c.q_init))
        self.visits = np.zeros((c.n_partitions, c.n_states, c.n_actions), np.int64)
        self.stats = Stats(c.n_partitions, c.n_actions)   # the counters game.play_game reports
        self.learning = True
        self.game = 0.0
        self._rng = random.Random(seed)

    def set_seed(self, seed: int) -> None:
        self._rng.seed(seed)

    def epsilon(self) -> float:
        """The probability of a random action now (the schedule at this game); 0 when not learning."""
        return self.config.schedule(self.game) if self.learning else 0.0

    def choose(self, partition: int, state: int) -> int:
        """Epsilon-greedy over all actions; ties among the best are broken at random."""
        c, rng, st = self.config, self._rng, self.stats
        st.decisions[partition] += 1
        st.available[partition] += 1
        eps = self.epsilon()
        if eps > 0.0 and rng.random() < eps:
            a = rng.randrange(c.n_actions)
        else:
            row = self.q[partition, state]
            best = row.max()
            ties = np.flatnonzero(row == best)
            a = int(ties[0]) if len(ties) == 1 else int(ties[rng.randrange(len(ties))])
        st.chosen[partition, a] += 1
        return a

    def update(self, partition: int, state: int, action: int, reward: float, next_state: int | None) -> float:
        """Q(s, a) <- Q(s, a) + alpha (r + gamma max_a' Q(s', a') - Q(s, a)); without s' (the game
        ended first) the target is r alone. Returns the TD error."""
        if not self.learning:
            return 0.0
        c, q = self.config, self.q
        target = reward if next_state is None else reward + c.gamma * float(q[partition, next_state].max())
        delta = target - q[partition, state, action]
        q[partition, state, action] += c.alpha * delta
        self.visits[partition, state, action] += 1
        self.stats.reinforcements[partition] += 1
        return float(delta)

    # ---- persistence ----
    def to_json(self) -> dict:
        c = self.config
        rows = []
        for p, s in zip(*np.nonzero(self.visits.sum(axis=2) | (self.q != c.q_init).any(axis=2))):
            rows.append([int(p), int(s), self.q[p, s].tolist(), self.visits[p, s].tolist()])
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "config": {"n_states": c.n_states, "n_actions": c.n_actions, "n_partitions": c.n_partitions,
                       "alpha": c.alpha, "gamma": c.gamma, "schedule": [list(p) for p in c.schedule.points],
                       "q_init": c.q_init},
            "game": self.game,
            "rows": rows,      # [partition, state, q[a] for each a, visits[a] for each a]; other rows are q_init, 0
            "stats": self.stats.to_json(),
        }

    def save(self, path: str | os.PathLike, extra: dict | None = None) -> None:
        """Writes the tables as JSON, atomically (a temporary file renamed over the target)."""
        save_table(path, self.to_json(), extra)

    @classmethod
    def from_json(cls, doc: dict, seed: int | None = None) -> "IQLLearner":
        check_format(doc, FORMAT, FORMAT_VERSION)
        check_keys(doc, ("format", "version", "config", "game", "rows", "stats"), ("meta",))
        cfg = check_config(doc["config"], {"n_states": int, "n_actions": int, "n_partitions": int, "alpha": float,
                                           "gamma": float, "schedule": list, "q_init": float},
                           dims=("n_partitions", "n_states", "n_actions"))
        cfg["schedule"] = schedule_points(cfg["schedule"])
        learner = cls(IQLConfig(**cfg), seed=seed)
        c = learner.config
        rows = doc["rows"]
        if not isinstance(rows, list):
            raise ValueError("rows must be a list of [partition, state, q, visits] rows")
        for i, row in enumerate(rows):
            if not (isinstance(row, list) and len(row) == 4 and all(isinstance(x, int) and not isinstance(x, bool)
                                                                    for x in row[:2])):
                raise ValueError(f"rows[{i}] must be [partition, state, q, visits]")
            p, s, qs, vs = row
            if not (0 <= p < c.n_partitions and 0 <= s < c.n_states):
                raise ValueError(f"rows[{i}]: partition {p}, state {s} outside the table")
            learner.q[p, s] = json_array(qs, (c.n_actions,), f"rows[{i}] q")
            learner.visits[p, s] = json_array(vs, (c.n_actions,), f"rows[{i}] visits", counts=True)
        learner.stats = Stats.from_json(doc["stats"], c.n_partitions, c.n_actions)
        learner.game = game_clock(doc["game"])
        return learner

    @classmethod
    def load(cls, path: str | os.PathLike, seed: int | None = None) -> "IQLLearner":
        return cls.from_json(read_table(path), seed=seed)


# ---- soccer: the state grid, the spec and the runtime ----

def grid_state(self_pos: Sequence[float], ball_pos: Sequence[float], grid: tuple[int, int], half_length: float,
               half_width: float) -> int:
    """s = (cell of the player's own position, cell of the ball's), each on an nx x ny grid over the pitch
    (team frame; positions off the pitch count in the border cells). States: (nx ny)^2."""
    nx, ny = grid

    def cell(p) -> int:
        cx = min(nx - 1, max(0, int((float(p[0]) + half_length) / (2 * half_length) * nx)))
        cy = min(ny - 1, max(0, int((float(p[1]) + half_width) / (2 * half_width) * ny)))
        return cx * ny + cy

    return cell(self_pos) * nx * ny + cell(ball_pos)


@dataclass(frozen=True)
class IQLSpec(LearningSpec):
    """An independent Q-learning team (the paper's "typical RL"): the grid, alpha, gamma, the exploration
    schedule, the reward's t_lim, phi and r_o, and the team's formation and kick targets (the actions)."""

    name: str
    grid: tuple[int, int] = (6, 4)
    alpha: float = 0.1
    gamma: float = 0.9
    schedule: tuple[tuple[float, float], ...] = PAPER_SCHEDULE
    t_lim: int = 300
    sample_cycles: int = 10
    phi: float = 10.0
    r_o: tuple[tuple[str, float], ...] = ()
    formation: tuple | None = None
    targets: tuple | None = None
    goalie: int = 0
    view: str = "normal"
    frozen_from: str | None = None     # a saved table: the team plays it greedily and does not learn

    TYPE = "iql"

    def __post_init__(self):
        g = tuple(int(v) for v in self.grid)
        if len(g) != 2 or min(g) < 1:
            raise ValueError(f"grid must be (nx, ny) with both at least 1, got {self.grid}")
        object.__setattr__(self, "grid", g)

    def n_states(self) -> int:
        return (self.grid[0] * self.grid[1]) ** 2

    def learner_config(self) -> IQLConfig:
        return IQLConfig(n_states=self.n_states(), n_actions=self.n_actions(), alpha=self.alpha, gamma=self.gamma,
                         schedule=Schedule(tuple(self.schedule)))

    def check(self) -> None:
        _iql_learner(self, 0, None)

    def runtime(self, seed: int = 0) -> "IQLRuntime":
        return IQLRuntime(self, seed=seed)


def _iql_learner(spec: IQLSpec, seed: int, learner: "IQLLearner | None") -> "IQLLearner":
    """An IQL team's learner (new, given, or its frozen table), checked against the team."""
    if learner is None and spec.frozen_from:
        learner = IQLLearner.load(spec.frozen_from, seed=seed)
    learner = learner or IQLLearner(spec.learner_config(), seed=seed)
    c = learner.config
    if (c.n_states, c.n_actions) != (spec.n_states(), spec.n_actions()):
        raise ValueError(f"team {spec.name}: the table has {c.n_states} states x {c.n_actions} actions, the team "
                         f"{spec.n_states()} x {spec.n_actions()}")
    return learner


class _Transition:
    __slots__ = ("key", "state", "action", "reward", "next_state", "has_next")

    def __init__(self, key: tuple[int, int], state: int, action: int):
        self.key, self.state, self.action = key, state, action
        self.reward: float | None = None
        self.next_state: int | None = None
        self.has_next = False


class IQLRuntime:
    """An IQL team across games: answers decision points, pairs each action with its reward R (from the
    core's outcome record) and its s' (the player's next decision), and updates the bootstrapped rule."""

    def __init__(self, spec: IQLSpec, seed: int = 0, learner: IQLLearner | None = None):
        self.spec = spec
        self.learner = _iql_learner(spec, seed, learner)
        self.learning = spec.frozen_from is None
        self.learner.learning = self.learning
        self.reward = spec.reward_config()
        self.rewards_this_game: list[float] = []
        self._open: dict[tuple[int, int], _Transition] = {}   # (position, clock at the action) -> transition
        self._last: dict[int, _Transition] = {}               # position -> its latest action's transition
        self._match = None
        self._half = (52.5, 34.0)

    def team(self) -> Team:
        return self.spec.team()

    def set_learning(self, on: bool) -> None:
        self.learning = on and self.spec.frozen_from is None
        self.learner.learning = self.learning

    def begin_game(self, match, side: int, game: float, seed: int) -> None:
        """Before each game: the schedule's clock, a fresh random stream, the pitch's size."""
        self._finish_game()
        self._match = match
        self.learner.game = float(game)
        self.learner.set_seed(seed)
        self._half = (float(match.params.pitch_length) / 2, float(match.params.pitch_width) / 2)
        self.reward = replace(self.reward, half_length=self._half[0])
        self.rewards_this_game = []

    def state_of(self, decision) -> int:
        return grid_state(decision["self_pos"], decision["ball_pos"], self.spec.grid, *self._half)

    def decide(self, decision) -> tuple[int, int]:
        """One decision point: (action, s). s is the player's s' for its previous action, too."""
        p = int(decision["position"])
        s = self.state_of(decision)
        a = self.learner.choose(p, s)
        if self.learning:
            prev = self._last.get(p)
            if prev is not None and not prev.has_next:
                prev.next_state, prev.has_next = s, True
                self._try_update(p, prev)
            tr = _Transition((p, int(decision["cycle"])), s, a)
            self._open[tr.key] = tr
            self._last[p] = tr
        return a, s

    def reinforce(self, records) -> None:
        """Rewards R from closed outcome records; a transition with both r and s' is updated."""
        rew = self.reward
        for rec in records:
            r = rew.reward_of(rec)
            self.rewards_this_game.append(r)
            p = int(rec["position"])
            tr = self._open.get((p, int(rec["t"])))
            if tr is not None:
                tr.reward = r
                self._try_update(p, tr)
        if self._match is not None and self._match.game_over:
            self._finish_game()

    def _try_update(self, p: int, tr: _Transition) -> None:
        if tr.reward is None or not tr.has_next:
            return
        self.learner.update(p, tr.state, tr.action, tr.reward, tr.next_state)
        del self._open[tr.key]
        if self._last.get(p) is tr:
            del self._last[p]

    def _finish_game(self) -> None:
        """The game is over: actions with a reward but no next decision are updated without s'."""
        for tr in self._open.values():
            if tr.reward is not None:
                self.learner.update(tr.key[0], tr.state, tr.action, tr.reward, None)
        self._open.clear()
        self._last.clear()
        self._match = None

    def save(self, path: str | os.PathLike) -> None:
        """The tables with the team's spec in the metadata (between games: open transitions are not kept)."""
        self.learner.save(path, extra={"spec": self.spec.to_dict()})


def load_frozen_spec(path: str | os.PathLike, name: str | None = None) -> IQLSpec:
    """A frozen IQL team from a saved table: its spec comes from the table's metadata."""
    meta = frozen_meta(path, name)
    if meta.pop("type", "iql") != "iql":
        raise ValueError(f"{path}: the table is not an IQL team's")
    meta["grid"] = tuple(meta["grid"])
    meta["schedule"] = tuple(tuple(p) for p in meta["schedule"])
    meta["r_o"] = tuple(tuple(p) for p in meta.get("r_o", ()))
    for k in ("formation", "targets"):
        if meta.get(k) is not None:
            meta[k] = tuple(tuple(x) for x in meta[k])
    return IQLSpec(**meta)
