"""The soccer reward R of TPOT-RL (paper section 3.2), computed from the core's action-outcome records.

Only what the acting player itself observed enters R. After an action at time t with the ball at x_t,
the record closes at the first of:

1. the ball goes out of bounds (a goal included) at t + t_o:  r = r_o / (1 + (phi - 1) t_o / t_lim),
   r_o from the table of Fig. 1(b) (:class:`RewardConfig`);
2. the ball comes back to the player at t + t_r, or
3. the ball is still in play at t + t_lim:  from x_avg, the mean of the ball's x sampled while the
   player knew where it was: x_avg > x_t gives  r = phi (x_avg - x_t) / (x_og - x_t), otherwise
   r = -phi (x_t - x_avg) / (x_t - x_lg).

x is in the player's own team frame (it attacks +x): x_og = +pitch_length/2, x_lg = -pitch_length/2.
A record cut short by the end of a half is treated as case 3 over its shorter window.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import _core

GOAL, KICK_IN, CORNER_KICK, GOAL_KICK = (_core.MODE[k] for k in ("goal", "kick_in", "corner_kick", "goal_kick"))


# Where reward_of_row finds the fields of a tp_outcome row (Match.outcome_rows()).
_ROW = {name: i for i, name in enumerate(_core.OUTCOME_DTYPE.names)}
_CASE, _DURATION, _X_T, _X_AVG, _RESTART_MODE, _RESTART_OURS, _OUT_X = (
    _ROW[k] for k in ("outcome_case", "duration", "x_t", "x_avg", "restart_mode", "restart_ours", "out_x"))


@dataclass(frozen=True)
class RewardConfig:
    """t_lim (cycles), phi, and r_o of Fig. 1(b) (reconstructed: docs/reconstructions.md).

    q_max is the reward of an immediate goal (r_o of a goal for); a goal against gives -q_max. Corner kicks
    and goal kicks give +-corner / +-goal_kick by who gets them; a kick-in gives kick_in_own_end at our end
    line rising linearly to kick_in_their_end at theirs, whoever takes it.
    """

    t_lim: int = 300
    phi: float = 10.0
    q_max: float = 100.0
    corner: float = 25.0
    goal_kick: float = 10.0
    kick_in_own_end: float = -10.0
    kick_in_their_end: float = 10.0
    half_length: float = 52.5

    def __post_init__(self):
        if self.t_lim < 1:
            raise ValueError("t_lim must be at least 1 cycle")
        if self.phi < 1:
            raise ValueError("phi must be at least 1")
        if self.half_length <= 0:
            raise ValueError("half_length must be positive")

    def r_o(self, restart_mode: int, ours: bool, out_x: float) -> float:
        """The out-of-bounds value of Fig. 1(b)."""
        if restart_mode == GOAL:
            return self.q_max if ours else -self.q_max
        if restart_mode == CORNER_KICK:
            return self.corner if ours else -self.corner
        if restart_mode == GOAL_KICK:
            # A goal kick for the opponents: we played it over their end line.
            return -self.goal_kick if ours else self.goal_kick
        if restart_mode == KICK_IN:
            f = (out_x + self.half_length) / (2 * self.half_length)
            f = min(1.0, max(0.0, f))
            return self.kick_in_own_end + (self.kick_in_their_end - self.kick_in_own_end) * f
        raise ValueError(f"no r_o for restart mode {restart_mode}")

    def reward(self, outcome_case: int, duration: int, x_t: float, x_avg: float, restart_mode: int = -1,
               restart_ours: int = -1, out_x: float = 0.0) -> float:
        """R for one closed record (the fields of tp_outcome)."""
        if outcome_case == _core.OUTCOME_OUT:
            t_o = min(duration, self.t_lim)
            return self.r_o(restart_mode, restart_ours == 1, out_x) / (1.0 + (self.phi - 1.0) * t_o / self.t_lim)
        x_og, x_lg = self.half_length, -self.half_length
        if x_avg > x_t:
            return self.phi * (x_avg - x_t) / max(1e-6, x_og - x_t)
        return -self.phi * (x_t - x_avg) / max(1e-6, x_t - x_lg)

    def reward_of(self, rec) -> float:
        """R of one tp_outcome record (a row of Match.outcomes())."""
        return self.reward(int(rec["outcome_case"]), int(rec["duration"]), float(rec["x_t"]), float(rec["x_avg"]),
                           int(rec["restart_mode"]), int(rec["restart_ours"]), float(rec["out_x"]))

    def reward_of_row(self, row: tuple) -> float:
        """R of one tp_outcome record as a tuple in its field order (a row of Match.outcome_rows())."""
        return self.reward(row[_CASE], row[_DURATION], row[_X_T], row[_X_AVG], row[_RESTART_MODE], row[_RESTART_OURS],
                           row[_OUT_X])
