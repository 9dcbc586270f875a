"""The match as a PettingZoo environment (and a Gymnasium one for one player or one team).

    >>> from tpot.env import parallel_env
    >>> env = parallel_env(opponent="random", params={"half_cycles": 300})
    >>> obs, infos = env.reset(seed=1)
    >>> while env.agents:
    ...     actions = {a: env.action_space(a).sample() for a in env.agents if infos[a]["deciding"]}
    ...     obs, rewards, terminations, truncations, infos = env.step(actions)

**Steps.** The environment runs the match from one decision point to the next: a step answers the
pending decisions and simulates until some agent of a controlled side gains possession of the ball (and
must choose a kick target) or the game ends. Usually one agent decides per step; several do when
possessions start in the same cycle.

**Agents.** ``left_0`` ... ``left_10`` are the home team (team 0, which attacks +x in the first half),
``right_0`` ... ``right_10`` the away team; the number is the formation position P(s), 0 the goalie. With
``opponent`` set to a scripted kind, only ``side``'s eleven are agents. Names stay with the team when the
sides change at half time.

**Non-deciding agents.** Every agent stays in ``agents`` for the whole game (PettingZoo forbids an agent
that has left from coming back) and gets an observation, a reward, and an info at every step. Only the
agents that are deciding act: their observation's first component is 1 and ``infos[agent]["deciding"]``
is True, with ``infos[agent]["action_mask"]`` all ones (all zeros for the others). Actions of the other
agents are ignored and may be left out of the dict; a deciding agent without an action is an error.

**Observation.** A float32 vector in the agent's own attacking frame (it always attacks +x), from its own
world model (:func:`observation_layout` lists every component; the deciding agents' heur and dt_success
are the core's evaluations of each kick target; others see 0 and -1 there).

**Reward and its timing.** An action's reward is the TPOT-RL reward R (:class:`tpot.reward.RewardConfig`)
of its action-outcome record, and it arrives at the step in which that record closes: the ball went out
of bounds or into a goal (case 1), came back to the player (case 2, which is usually the step where the
agent decides again, so it arrives together with the next decision), t_lim passed (case 3), or the half
or the game ended (cut). At every other step an agent's reward is 0. The agent is not told which of its
actions a reward belongs to except through ``infos[agent]["outcomes"]`` (one entry per closed record:
the action, the case, its clock t and duration, and R); each agent has at most one open record, since a
new decision closes the previous one. Every info also holds ``score``, (its own team's goals, the
other team's), and ``cycle``, the match's clock: at the last step, the final score.

**Episode.** One game: ``truncations`` are all True at the step where it ends (the clock ran out; no
agent ever terminates), and ``agents`` is then empty. ``reset(seed=s)`` makes the game reproducible: the
match seed derives from s, and ``reset()`` without a seed continues the stream.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Mapping, Sequence

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
    from gymnasium.utils import seeding
    from pettingzoo import ParallelEnv
except ImportError as err:  # pragma: no cover - exercised only without the extra
    raise ImportError("tpot.env needs pettingzoo and gymnasium: pip install 'tpot-rl[env]'") from err

from . import _core
from .baselines import forward_choice
from .match import Match, Team
from .reward import RewardConfig
from .teams import SCRIPTED_KINDS, ScriptedSpec

__all__ = ["parallel_env", "gym_env", "SoccerParallelEnv", "SoccerGymEnv", "observation_layout", "SIDES"]

SIDES = ("left", "right")
CASE_NAMES = _core.OUTCOME_CASE_NAMES   # outcome_case -> "out", "return", "t_lim", "cut"
POS_LIMIT = 1.5          # normalised positions are clipped to [-1.5, 1.5] (the pitch is [-1, 1])
BALL_SPEED_SCALE = 3.0   # m/cycle; ball velocity components are divided by this and clipped to [-1, 1]


def observation_layout(n_targets: int = 8) -> list[tuple[str, slice, float, float, str]]:
    """(name, slice, low, high, meaning) of every component of an observation, in order.

    Positions are in the agent's team frame (it attacks +x) divided by half the pitch's length (x) and
    width (y), so the pitch is [-1, 1] x [-1, 1]. Teammates and opponents are listed by formation index;
    a player's confidence falls from 1 (seen this cycle) toward 0 (0 = never seen, position meaningless).
    """
    T = _core.TEAM_SIZE
    rows = [
        ("deciding", 1, 0.0, 1.0, "1 if this agent must choose a kick target at this step"),
        ("restart", 1, 0.0, 1.0, "1 if play is stopped for a restart (play mode is not play_on)"),
        ("time", 1, 0.0, 1.0, "fraction of the game played: cycle / (2 half_cycles)"),
        ("position", T, 0.0, 1.0, "one-hot formation position P(s) of the agent (0 = goalie)"),
        ("self_pos", 2, -POS_LIMIT, POS_LIMIT, "own position x, y"),
        ("self_body", 2, -1.0, 1.0, "cos, sin of the body direction"),
        ("self_stamina", 1, 0.0, 1.0, "stamina / stamina_max"),
        ("ball_pos", 2, -POS_LIMIT, POS_LIMIT, "ball position x, y (the world model's estimate)"),
        ("ball_vel", 2, -1.0, 1.0, f"ball velocity x, y in m/cycle divided by {BALL_SPEED_SCALE:g}"),
        ("ball_conf", 1, 0.0, 1.0, "confidence in the ball estimate"),
        ("mate_pos", 2 * T, -POS_LIMIT, POS_LIMIT, "teammates' positions x0, y0, x1, y1, ... (own entry = self)"),
        ("mate_conf", T, 0.0, 1.0, "confidence in each teammate's position"),
        ("opp_pos", 2 * T, -POS_LIMIT, POS_LIMIT, "opponents' positions x0, y0, ..."),
        ("opp_conf", T, 0.0, 1.0, "confidence in each opponent's position"),
        ("heur", n_targets, 0.0, 1.0, "per kick target: obstruction-free index of the kick line (0 when not deciding)"),
        ("dt_success", n_targets, -1.0, 1.0,
         "per kick target: the pass model's P(success); -1 when not deciding or the team has no pass model"),
    ]
    out, start = [], 0
    for name, size, lo, hi, doc in rows:
        out.append((name, slice(start, start + size), lo, hi, doc))
        start += size
    return out


def _scripted_spec(opponent) -> ScriptedSpec:
    """The opponent as a league would play it: a kind name is that kind's shipped defaults (the switching
    team choosing its receivers with the shipped pass model)."""
    if isinstance(opponent, ScriptedSpec):
        return opponent
    if isinstance(opponent, str):
        if opponent not in SCRIPTED_KINDS:
            raise ValueError(f"opponent must be None or a scripted kind ({', '.join(SCRIPTED_KINDS)}), got "
                             f"{opponent!r}")
        return ScriptedSpec(opponent, kind=opponent)
    raise TypeError(f"opponent must be None, a scripted kind name or a ScriptedSpec, got {type(opponent).__name__}")


class SoccerParallelEnv(ParallelEnv):
    """The 11-vs-11 match, one agent per controlled player (see the module's docstring for the semantics).

    opponent: None (both teams are agents), or a scripted kind (``random``, ``switching``, ``forward``,
    ``idle``) or :class:`tpot.teams.ScriptedSpec` for the other team, in which case ``side`` says which
    team the agents are. params: overrides of the preset's server parameters (``{"half_cycles": 300}``
    for short games). reward: R's settings; its t_lim is also when outcome records close. targets and
    formation: the controlled teams' kick targets (the actions) and home positions, team frame.
    pass_model: tree nodes (:data:`tpot._core.PASS_NODE_DTYPE`) loaded for the controlled teams so that
    dt_success is filled in.
    """

    metadata = {"name": "tpot_soccer_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, *, opponent=None, side: str = "left", preset: str = "rcss-1998",
                 params: Mapping[str, float] | None = None, reward: RewardConfig | None = None,
                 sample_cycles: int = 10, targets=None, formation=None, goalie: int = 0, view: str = "normal",
                 perfect_vision: bool = False, pass_model: np.ndarray | None = None, render_mode: str | None = None):
        if side not in SIDES:
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        if render_mode is not None:
            raise ValueError("tpot_soccer has no render modes (replays: tpot.match.Match(record=True))")
        self.render_mode = None
        self.preset = preset
        self.params = dict(params or {})
        self._opponent = None if opponent is None else _scripted_spec(opponent).runtime()
        self._opponent_team = None if opponent is None else self._opponent.team()
        self.controlled_teams = (0, 1) if opponent is None else (SIDES.index(side),)
        self.reward_config = reward or RewardConfig()
        self._team = Team("external", formation=formation, targets=targets, goalie=goalie, view=view,
                          record_outcomes=True, perfect_vision=perfect_vision,
                          t_lim_cycles=self.reward_config.t_lim, sample_cycles=sample_cycles)
        self._pass_model = pass_model
        # A throwaway match checks the settings now and gives the pitch and the team-frame targets.
        probe = self._new_match(0)
        self.half_length = float(probe.params.pitch_length) / 2
        self.half_width = float(probe.params.pitch_width) / 2
        self._stamina_max = float(probe.params.stamina_max)
        self._game_cycles = 2 * int(probe.params.half_cycles)
        self.targets = probe.targets(self.controlled_teams[0])
        self.n_targets = len(self.targets)
        self.targets.flags.writeable = False
        self.reward_config = replace(self.reward_config, half_length=self.half_length)

        self.layout = observation_layout(self.n_targets)
        self.obs_slices = {name: sl for name, sl, _, _, _ in self.layout}
        self.obs_size = self.layout[-1][1].stop
        low = np.zeros(self.obs_size, np.float32)
        high = np.zeros(self.obs_size, np.float32)
        for _, sl, lo, hi, _ in self.layout:
            low[sl], high[sl] = lo, hi
        self._low, self._high = low, high
        self.possible_agents = [f"{SIDES[t]}_{k}" for t in self.controlled_teams for k in range(_core.TEAM_SIZE)]
        self._player_of = {a: SIDES.index(a.split("_")[0]) * _core.TEAM_SIZE + int(a.split("_")[1])
                           for a in self.possible_agents}
        self._players = np.array([self._player_of[a] for a in self.possible_agents])
        self._teams = self._players // _core.TEAM_SIZE
        self._row_of = {int(p): k for k, p in enumerate(self._players)}
        block = np.arange(_core.TEAM_SIZE)
        self._mate_index = np.array([block + t * _core.TEAM_SIZE for t in self._teams])
        self._opp_index = np.array([block + (1 - t) * _core.TEAM_SIZE for t in self._teams])
        self._wm_buffer = np.zeros(len(self._players), _core.WORLD_MODEL_DTYPE)
        self._mask_on, self._mask_off = np.ones(self.n_targets, np.int8), np.zeros(self.n_targets, np.int8)
        self._obs_spaces = {a: spaces.Box(low, high, dtype=np.float32) for a in self.possible_agents}
        self._act_spaces = {a: spaces.Discrete(self.n_targets) for a in self.possible_agents}
        self.agents: list[str] = []
        self.match: Match | None = None
        self._np_random = None
        self._pending: np.ndarray = np.zeros(0, _core.DECISION_DTYPE)

    # ---- spaces ----
    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._act_spaces[agent]

    # ---- the episode ----
    def _new_match(self, seed: int) -> Match:
        teams = [self._team, self._team] if self._opponent_team is None else [None, None]
        if self._opponent_team is not None:
            ours = self.controlled_teams[0]
            teams[ours], teams[1 - ours] = self._team, self._opponent_team
        m = Match(teams[0], teams[1], preset=self.preset, params=self.params, seed=seed)
        if self._pass_model is not None:
            for t in self.controlled_teams:
                m.set_pass_model(t, self._pass_model)
        if self._opponent is not None:
            self._opponent.begin_game(m, 1 - self.controlled_teams[0], 0.0, seed)   # its pass model, if it uses one
        return m

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None or self._np_random is None:
            self._np_random, _ = seeding.np_random(seed)
        self.match = self._new_match(int(self._np_random.integers(0, 2 ** 63)))
        self.agents = self.possible_agents[:]
        closed = self._advance()
        obs = self._observations()
        infos = self._infos(closed)
        if self.match.game_over:   # a game without a single decision
            self.agents = []
        return obs, infos

    def step(self, actions: Mapping[str, int]):
        if not self.agents:
            raise RuntimeError("the game is over: call reset()")
        for agent in actions:
            if agent not in self._player_of:
                raise KeyError(f"no agent {agent!r} in this game ({self.possible_agents[0]} ... "
                               f"{self.possible_agents[-1]})")
        answers = []
        for d in self._pending:
            agent = self._agent_of(int(d["player"]))
            if agent not in actions:
                raise KeyError(f"{agent} is deciding (it has the ball) but got no action")
            a = int(actions[agent])
            if not 0 <= a < self.n_targets:
                raise ValueError(f"{agent}: action {a} outside 0..{self.n_targets - 1} (kick targets)")
            answers.append(a)
        self.match.decide(answers)
        closed = self._advance()
        obs = self._observations()
        rewards = dict.fromkeys(self.agents, 0.0)
        for agent, recs in closed.items():
            rewards[agent] = float(sum(r["reward"] for r in recs))
        over = self.match.game_over
        terminations = dict.fromkeys(self.agents, False)
        truncations = dict.fromkeys(self.agents, over)
        infos = self._infos(closed)
        if over:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    def close(self) -> None:
        if self.match is not None:
            self.match.close()
        self.match = None

    # ---- inside ----
    def _agent_of(self, player: int) -> str:
        return f"{SIDES[player // _core.TEAM_SIZE]}_{player % _core.TEAM_SIZE}"

    def _advance(self) -> dict[str, list[dict]]:
        """Runs to the next decision of a controlled team (or the end); returns the closed records by agent."""
        m = self.match
        closed: dict[str, list[dict]] = {}
        while True:
            info = m.run_raw()
            self._collect(closed)
            if info.reason == _core.RUN_DECISION:
                self._pending = m.decisions[:info.n_decisions].copy()
                return closed
            if info.reason == _core.RUN_GAME_OVER:
                self._pending = np.zeros(0, _core.DECISION_DTYPE)
                return closed

    def _collect(self, closed: dict[str, list[dict]]) -> None:
        rc = self.reward_config
        for rec in self.match.outcomes():
            closed.setdefault(self._agent_of(int(rec["player"])), []).append({
                "action": int(rec["action"]), "case": CASE_NAMES[int(rec["outcome_case"])], "t": int(rec["t"]),
                "duration_cycles": int(rec["duration"]), "reward": rc.reward_of(rec)})

    def _observations(self) -> dict[str, np.ndarray]:
        """Every live agent's observation, built for all of them at once from their world models."""
        if not self.agents:
            return {}
        st = self.match.state
        S = self.obs_slices
        T = _core.TEAM_SIZE
        players = self._players
        wm = self.match.world_models(players, self._wm_buffer)
        n = len(players)
        rows = np.arange(n)
        sign = st.attack_sign[self._teams].astype(np.float64)            # [n]: +1 attacks +x now
        scale = np.array([1.0 / self.half_length, 1.0 / self.half_width])
        O = np.zeros((n, self.obs_size), np.float64)
        O[:, S["restart"]] = float(st.play_mode != _core.MODE["play_on"])
        O[:, S["time"]] = min(1.0, st.cycle / self._game_cycles)
        O[rows, S["position"].start + players % T] = 1.0
        s2 = sign[:, None] * scale
        O[:, S["self_pos"]] = wm["self_pos"] * s2
        body = np.radians(wm["self_body"]) + np.where(sign > 0, 0.0, np.pi)
        O[:, S["self_body"]] = np.stack([np.cos(body), np.sin(body)], axis=1)
        O[:, S["self_stamina"].start] = st.player_stamina[players] / self._stamina_max
        O[:, S["ball_pos"]] = wm["ball_pos"] * s2
        O[:, S["ball_vel"]] = wm["ball_vel"] * sign[:, None] / BALL_SPEED_SCALE
        O[:, S["ball_conf"].start] = wm["ball_conf"]
        pp = wm["player_pos"] * s2[:, None, :]                              # [n, 22, 2], team frame
        pc = wm["player_conf"]
        mates, opps = self._mate_index, self._opp_index                     # [n, 11] player indices
        O[:, S["mate_pos"]] = pp[rows[:, None], mates].reshape(n, 2 * T)
        O[:, S["mate_conf"]] = pc[rows[:, None], mates]
        O[:, S["opp_pos"]] = pp[rows[:, None], opps].reshape(n, 2 * T)
        O[:, S["opp_conf"]] = pc[rows[:, None], opps]
        O[:, S["dt_success"]] = -1.0
        row_of = self._row_of
        for d in self._pending:
            k = row_of[int(d["player"])]
            O[k, S["deciding"]] = 1.0
            O[k, S["heur"]] = d["heur"][:self.n_targets]
            O[k, S["dt_success"]] = d["dt_success"][:self.n_targets]
        O = np.clip(O, self._low, self._high).astype(np.float32)
        return {agent: O[k] for k, agent in enumerate(self.possible_agents)}

    def _infos(self, closed: dict[str, list[dict]]) -> dict[str, dict]:
        deciding = {self._agent_of(int(d["player"])) for d in self._pending}
        home, away = self.match.score
        scores = {"left": (int(home), int(away)), "right": (int(away), int(home))}
        infos = {}
        for agent in self.agents:
            on = agent in deciding
            info = {"deciding": on, "action_mask": (self._mask_on if on else self._mask_off).copy(),
                    "score": scores[agent.split("_")[0]], "cycle": int(self.match.cycle)}
            if agent in closed:
                info["outcomes"] = closed[agent]
            infos[agent] = info
        return infos


def parallel_env(**kwargs) -> SoccerParallelEnv:
    """The match as a PettingZoo ParallelEnv (arguments: :class:`SoccerParallelEnv`)."""
    return SoccerParallelEnv(**kwargs)


MATES_POLICIES = ("random", "forward")


class SoccerGymEnv(gymnasium.Env):
    """One player, or one team, against a scripted side, as a Gymnasium environment.

    players: the formation positions the policy controls (None: all eleven, i.e. the team; an int: one
    player). The side's other players are answered by ``mates``: ``random`` (a uniformly random kick
    target) or ``forward`` (the forward team's rule, :func:`forward_choice`). A step is one decision of a
    controlled player (its observation says which: the position one-hot); the reward is the sum of R over
    the controlled players' outcome records that closed since the previous step (for a team, teammates'
    outcomes are mixed in: which action earned a reward is exactly what an opaque transition hides;
    ``info["outcomes"]`` tells them apart). The episode is one game and ends truncated; reset skips a game
    in which no controlled player ever gets the ball (short games, one player). Other keyword
    arguments go to :class:`SoccerParallelEnv` (opponent defaults to ``random``).
    """

    metadata = {"render_modes": []}
    MAX_GAMES_PER_RESET = 100   # reset skips a game in which no controlled player gets the ball

    def __init__(self, *, players: int | Sequence[int] | None = None, side: str = "left", opponent="random",
                 mates: str = "random", render_mode: str | None = None, **kwargs):
        if opponent is None:
            raise ValueError("the Gymnasium environment plays against a scripted opponent")
        if mates not in MATES_POLICIES:
            raise ValueError(f"mates must be one of {', '.join(MATES_POLICIES)}, got {mates!r}")
        self.par = SoccerParallelEnv(opponent=opponent, side=side, render_mode=render_mode, **kwargs)
        if players is None:
            players = range(_core.TEAM_SIZE)
        elif isinstance(players, (int, np.integer)):
            players = [int(players)]
        positions = sorted(set(int(p) for p in players))
        if not positions or any(not 0 <= p < _core.TEAM_SIZE for p in positions):
            raise ValueError(f"players must be formation positions in 0..10, got {list(players)}")
        self.controlled = [f"{side}_{p}" for p in positions]
        self.mates = mates
        self.render_mode = None
        self.observation_space = self.par.observation_space(self.controlled[0])
        self.action_space = self.par.action_space(self.controlled[0])
        self._queue: list[str] = []
        self._answers: dict[str, int] = {}
        self._last_obs: dict[str, np.ndarray] = {}
        self._reward = 0.0
        self._outcomes: list[dict] = []
        self._done = False

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        for _ in range(self.MAX_GAMES_PER_RESET):
            obs, infos = self.par.reset(seed=int(self.np_random.integers(0, 2 ** 63)))
            self._done = False
            self._reward, self._outcomes = 0.0, []
            self._absorb(obs, None, infos)
            self._run_to_controlled()
            if self._queue:
                return self._emit(), self._emit_info()
        raise RuntimeError(f"{' '.join(self.controlled)} never got the ball in {self.MAX_GAMES_PER_RESET} games")

    def step(self, action):
        if self._done or not self._queue:
            raise RuntimeError("the game is over: call reset()")
        a = int(action)
        if not 0 <= a < self.par.n_targets:
            raise ValueError(f"action {a} outside 0..{self.par.n_targets - 1} (kick targets)")
        self._answers[self._queue.pop(0)] = a
        self._reward, self._outcomes = 0.0, []
        if not self._queue:
            self._step_par()
            self._run_to_controlled()
        return self._emit(), self._reward, False, self._done, self._emit_info()

    # ---- inside ----
    def _absorb(self, obs, rewards, infos) -> None:
        """Takes one parallel step's results: the controlled players' rewards, the deciders."""
        self._last_obs = obs
        self._last_infos = infos
        for agent in self.controlled:
            if rewards is not None:
                self._reward += rewards.get(agent, 0.0)
            self._outcomes.extend(dict(o, agent=agent) for o in infos.get(agent, {}).get("outcomes", ()))
        self._queue = [a for a in self.controlled if infos.get(a, {}).get("deciding")]
        self._answers = {}

    def _step_par(self) -> None:
        par = self.par
        actions = dict(self._answers)
        for agent in par.agents:
            if agent not in actions and self._last_infos[agent]["deciding"]:
                actions[agent] = self._mate_action(self._last_obs[agent])
        obs, rewards, _, _, infos = par.step(actions)
        self._absorb(obs, rewards, infos)
        self._done = not par.agents

    def _run_to_controlled(self) -> None:
        while not self._queue and not self._done:
            if not self.par.agents:
                self._done = True
                break
            self._step_par()

    def _mate_action(self, obs: np.ndarray) -> int:
        if self.mates == "random":
            return int(self.np_random.integers(self.par.n_targets))
        return forward_choice(obs[self.par.obs_slices["heur"]], self.par.targets[:, 0])

    def _emit(self) -> np.ndarray:
        """The observation of the controlled player now deciding (at the end: the first one's last)."""
        self._current = self._queue[0] if self._queue else self.controlled[0]
        return self._last_obs[self._current].copy()

    def _emit_info(self) -> dict:
        info = self._last_infos.get(self._current, {})
        return {"agent": self._current, "outcomes": [dict(o) for o in self._outcomes], "score": info.get("score"),
                "cycle": info.get("cycle")}


def gym_env(**kwargs) -> SoccerGymEnv:
    """One player or one team against a scripted side as a Gymnasium Env (arguments: :class:`SoccerGymEnv`)."""
    return SoccerGymEnv(**kwargs)
