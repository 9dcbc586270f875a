"""The soccer server in the core: parameters, physics against the server's formulas, the referee,
determinism, bad arguments, and the binding's views."""

import gc
import math
import sys
import time
import weakref
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import tpot
from tpot import _core
from tpot.match import CoreError, Match, Team, make_params, param_table
from conftest import clear_pitch, commands_match, one

DASH, TURN, KICK, CATCH, MOVE = 1, 2, 3, 4, 5


# ---- library and parameters ----------------------------------------------------------------------

def test_library_version_and_abi():
    assert _core.lib.tp_abi_version() == _core.ABI_VERSION
    assert tpot.__version__ == "0.1.0"
    assert _core.lib.tp_status_name(3) == b"TP_ERR_RANGE"
    assert _core.lib.tp_mode_name(3) == b"kick_in"


def test_presets_hold_the_servers_defaults():
    old, new = make_params("rcss-1998"), make_params("rcss-19")
    assert (old.ball_decay, new.ball_decay) == pytest.approx((0.96, 0.94))
    assert (old.player_size, new.player_size) == pytest.approx((0.8, 0.3))
    assert (old.dash_power_rate, new.dash_power_rate) == pytest.approx((0.01, 0.006))
    assert (old.kick_power_rate, new.kick_power_rate) == pytest.approx((0.016, 0.027))
    assert (old.kickable_margin, new.kickable_margin) == pytest.approx((1.0, 0.7))
    assert (old.stamina_max, new.stamina_max) == (2000.0, 8000.0)
    assert (old.ball_speed_max, new.ball_speed_max) == pytest.approx((0.0, 3.0))
    assert old.half_cycles == new.half_cycles == 3000
    assert old.offside == 0
    names = [p.name for p in param_table()]
    assert len(names) == len(set(names)) and "pitch_length" in names


def test_param_overrides_are_checked():
    assert make_params(overrides={"offside": 1}).offside == 1
    with pytest.raises(KeyError, match="did you mean 'ball_decay'"):
        make_params(overrides={"ball_decya": 0.9})
    with pytest.raises(ValueError, match=r"ball_decay = 1.5 is outside \[0, 1\] 1/cycle"):
        make_params(overrides={"ball_decay": 1.5})
    with pytest.raises(ValueError, match="must be an integer"):
        make_params(overrides={"half_cycles": 2.5})
    with pytest.raises(CoreError, match="goal_width must be smaller than pitch_width"):
        make_params(overrides={"goal_width": 60.0, "pitch_width": 50.0})


def test_bad_match_def_is_refused_by_the_core():
    d = _core.new_match_def()
    d.team[1].kind = 9
    with pytest.raises(CoreError, match=r"team 1: kind 9 is not a tp_team_kind \(0..5\)"):
        _core.MatchHandle(d)
    d = _core.new_match_def()
    d.team[0].formation[3][0] = float("nan")
    with pytest.raises(CoreError, match=r"team 0: formation\[3\] = \(nan, -7\) is not on the pitch"):
        _core.MatchHandle(d)
    d = _core.new_match_def()
    d.params.ball_decay = 3.0
    with pytest.raises(CoreError, match=r"parameter ball_decay = 3 is outside \[0, 1\] 1/cycle"):
        _core.MatchHandle(d)
    d = _core.new_match_def()
    assert (d.team[0].shoot_range, d.team[0].heur_threshold) == (20.0, 0.5)
    d.team[1].shoot_range = -1.0
    with pytest.raises(CoreError, match=r"team 1: shoot_range -1 outside \[0, 150\] m"):
        _core.MatchHandle(d)
    d = _core.new_match_def()
    assert d.team[0].pass_choice == 0
    d.team[1].pass_choice = 2
    with pytest.raises(CoreError, match=r"team 1: pass_choice 2 must be 0 \(clear line\) or 1 \(pass model\)"):
        _core.MatchHandle(d)
    d = _core.new_match_def()
    d.team[0].heur_threshold = 1.5
    with pytest.raises(CoreError, match=r"team 0: heur_threshold 1.5 outside \[0, 1\]"):
        _core.MatchHandle(d)


# ---- physics: the server's formulas ---------------------------------------------------------------

def test_dash_from_rest():
    # accel = effort * power * dash_power_rate = 1.0 m/cycle^2; the player moves 1.0 m, then v *= 0.4.
    m = commands_match()
    clear_pitch(m, keep=(1,))
    m.place_player(1, -20, 0, body=0)
    m.step(one(DASH, 100, player=1))
    assert m.state.player_pos[1] == pytest.approx((-19.0, 0.0), abs=1e-5)
    assert m.state.player_vel[1] == pytest.approx((0.4, 0.0), abs=1e-6)
    assert m.state.player_stamina[1] == pytest.approx(2000 - 100 + 20)  # capped at the max, so -100 + 20
    m.step(one(DASH, 100, player=1))
    assert m.state.player_pos[1] == pytest.approx((-17.6, 0.0), abs=1e-5)
    assert m.state.player_vel[1] == pytest.approx((0.56, 0.0), abs=1e-6)
    assert m.state.player_stamina[1] == pytest.approx(1840)


def test_backward_dash_costs_its_power_in_1998_and_double_in_19():
    # rcssserver ChangeLog 4.14: a dash costs |power| (4.x); 5.00: "dash backword ... consumes doubled
    # stamina", as player.cpp Player::applyDashEffect still charges (-power per leg, two legs).
    m = commands_match()
    clear_pitch(m, keep=(1,))
    m.place_player(1, -20, 0, body=0)
    m.step(one(DASH, -30, player=1))
    assert m.state.player_pos[1] == pytest.approx((-20.3, 0.0), abs=1e-5)
    assert m.state.player_stamina[1] == pytest.approx(2000 - 30 + 20)
    m = commands_match(preset="rcss-19")
    clear_pitch(m, keep=(1,))
    m.place_player(1, -20, 0, body=0)
    m.step(one(DASH, -50, player=1))
    assert m.state.player_pos[1] == pytest.approx((-20.3, 0.0), abs=1e-5)   # 50 * 0.006
    assert m.state.player_stamina[1] == pytest.approx(8000 - 100 + 45)


def test_turn_slows_with_speed():
    m = commands_match()
    clear_pitch(m, keep=(1,))
    m.place_player(1, -20, 0, vx=0.5, vy=0.0, body=0)
    m.step(one(TURN, 90, player=1))
    assert m.state.player_body[1] == pytest.approx(90 / (1 + 5.0 * 0.5))


def test_turn_noise_scales_the_moment_by_one_plus_player_rand():
    # rcssserver player.cpp Player::turn: body += (1 + uniform(-player_rand, player_rand)) * moment
    # / (1 + inertia_moment * speed). At rest with player_rand 0.1, a 60 deg turn lands in [54, 66].
    m = commands_match(params={"player_rand": 0.1})
    clear_pitch(m, keep=(1,))
    turned = []
    for _ in range(400):
        m.place_player(1, -20, 0, body=0)
        m.step(one(TURN, 60, player=1))
        turned.append(float(m.state.player_body[1]))
    turned = np.array(turned)
    assert turned.min() >= 54 - 1e-4 and turned.max() <= 66 + 1e-4
    assert turned.min() < 54.5 and turned.max() > 65.5          # the whole range, uniformly
    assert turned.mean() == pytest.approx(60, abs=0.4)


def test_kick_effective_power():
    # eff = power * kick_power_rate * (1 - 0.25 * dir_diff / 180 - 0.25 * gap / kickable_margin)
    m = commands_match()
    clear_pitch(m, keep=(2,))
    m.place_player(2, 0, -30, body=0)
    gap = 0.5
    m.place_ball(0.8 + 0.085 + gap, -30)
    m.step(one(KICK, 100, 0, player=2))
    eff = 100 * 0.016 * (1 - 0.25 * gap / 1.0)
    assert m.state.ball_pos == pytest.approx((0.8 + 0.085 + gap + eff, -30), abs=1e-5)
    assert m.state.ball_vel == pytest.approx((eff * 0.96, 0), abs=1e-6)
    assert m.state.last_touch == 2


def test_kick_noise_is_the_servers_polar_vector():
    # rcssserver player.cpp Player::kick: noise = polar(uniform(0, max_rand), uniform(-180, 180)) with
    # max_rand = kick_rand (power / max_power) (pos_rate + speed_rate). A ball at rest straight ahead and
    # touching the body (dir_diff 0, gap 0): pos_rate = speed_rate = 0.5, so with kick_rand 0.1 a kick of
    # power 50 (1.35 m/cycle, below ball_accel_max) is off by at most 0.1 * 0.5 * 1 = 0.05 m/cycle.
    m = commands_match(preset="rcss-19")
    clear_pitch(m, keep=(2,))
    size = 0.3 + 0.085
    off = []
    for _ in range(400):
        m.set_play_mode("play_on")
        m.place_player(2, 0, -30, body=0)
        m.place_ball(size, -30)
        m.step(one(KICK, 50, 0, player=2))
        v = np.array(m.state.ball_vel) / 0.94
        off.append(np.hypot(v[0] - 50 * 0.027, v[1]))
    off = np.array(off)
    assert off.max() <= 0.05 + 1e-4 and off.max() > 0.048
    assert off.mean() == pytest.approx(0.025, abs=0.003)     # the radius is uniform on [0, 0.05]


def test_kick_off_the_body_direction_loses_power():
    m = commands_match()
    clear_pitch(m, keep=(2,))
    m.place_player(2, 0, -30, body=0)
    m.place_ball(0, -30 + 0.8 + 0.085)       # gap 0, 90 deg to the left of the body
    m.step(one(KICK, 100, 90, player=2))     # kicked further to the left
    eff = 100 * 0.016 * (1 - 0.25 * 90 / 180)
    assert m.state.ball_vel[1] == pytest.approx(eff * 0.96, abs=1e-5)


def test_ball_out_of_reach_is_not_kicked():
    m = commands_match()
    clear_pitch(m, keep=(2,))
    m.place_player(2, 0, -30, body=0)
    m.place_ball(0.8 + 0.085 + 1.01, -30)
    m.step(one(KICK, 100, 0, player=2))
    assert m.state.ball_vel == pytest.approx((0, 0))


def test_box2d_contacts_as_docs_fidelity_describes_them():
    # docs/fidelity.md, Collisions: Box2D's inelastic contacts, not rcssserver's push-apart and velocity x -0.1
    # (stadium.cpp Stadium::collisions). A ball rolling into a standing player stops at its edge ...
    m = commands_match()
    clear_pitch(m, keep=(1,))
    m.place_player(1, 0, 0, body=180)
    m.place_ball(-5, 0, 1.5, 0)
    m.step(Match.commands(6))
    assert m.state.ball_pos[0] == pytest.approx(-0.8 - 0.085, abs=0.06) and abs(m.state.ball_vel[0]) < 0.01
    ev = m.events()
    contact = ev[ev["kind"] == _core.EVENT["contact"]]
    assert len(contact) == 1 and contact["a"][0] == pytest.approx(1.5 * 0.96 ** 3, abs=0.01) and contact["b"][0] < 0.05
    # ... and in rcss-19 a runner at full speed pushes a ball at rest ahead at its own speed.
    m = commands_match(preset="rcss-19")
    clear_pitch(m, keep=(1,))
    m.place_player(1, -20, 0, body=0)
    m.place_ball(-20 + 0.385 + 3.0, 0)
    m.step(one(DASH, 100, player=1, n=8))
    assert m.state.ball_vel[0] / 0.94 == pytest.approx(m.state.player_vel[1][0] / 0.4, abs=0.02)
    assert m.state.ball_pos[0] > m.state.player_pos[1][0] + 0.3


@pytest.mark.parametrize("k", [1, 7, 40])
def test_ball_decay_over_k_cycles(k):
    m = commands_match()
    clear_pitch(m)
    v0, d = 1.2, 0.96
    m.place_ball(-40, 0, v0, 0)
    m.step(Match.commands(k))
    # Each cycle: pos += v, then v *= decay.
    assert m.state.ball_vel[0] == pytest.approx(v0 * d ** k, rel=1e-5)
    assert m.state.ball_pos[0] == pytest.approx(-40 + v0 * (1 - d ** k) / (1 - d), abs=1e-4)


def test_full_power_kick_keeps_its_speed_beyond_box2ds_translation_cap():
    # Box2D moves a body at most 2 units per step; a 10 m/cycle kick must still travel 10 m.
    m = commands_match({"kick_power_rate": 0.1})
    clear_pitch(m, keep=(2,))
    m.place_player(2, -40, 0, body=0)
    m.place_ball(-40 + 0.8 + 0.085, 0)
    m.step(one(KICK, 100, 0, player=2))
    assert m.state.substeps >= 3
    assert m.state.ball_pos[0] == pytest.approx(-40 + 0.885 + 10.0, abs=1e-3)
    assert m.state.ball_vel[0] == pytest.approx(10.0 * 0.96, abs=1e-4)


def test_rcss19_speed_limit_and_polar_noise():
    m = Match(Team("commands"), Team("commands"), preset="rcss-19", params={"ball_rand": 0.0})
    m.set_play_mode("play_on")
    clear_pitch(m)
    m.place_ball(-40, 0, 5.0, 0)      # over ball_speed_max = 3.0
    m.step(Match.commands(1))
    assert m.state.ball_pos[0] == pytest.approx(-37.0, abs=1e-4)
    assert m.state.ball_vel[0] == pytest.approx(3.0 * 0.94, abs=1e-5)


def test_motion_noise_is_bounded_and_seeded():
    def run(seed):
        m = Match(Team("commands"), Team("commands"), seed=seed)
        m.set_play_mode("play_on")
        clear_pitch(m)
        m.place_ball(-40, 0, 1.0, 0)
        m.step(Match.commands(1))
        return m.state.ball_pos.copy()
    a, b, c = run(1), run(1), run(2)
    assert (a == b).all() and (a != c).any()
    assert abs(a[0] - (-39.0)) <= 0.05 + 1e-6 and abs(a[1]) <= 0.05 + 1e-6   # rand * |v| per axis


def test_stamina_effort_and_recovery_fall_below_their_thresholds():
    m = commands_match()
    clear_pitch(m, keep=(1,))
    m.place_player(1, -50, 0, body=0)
    m.step(one(DASH, 100, player=1, n=40))
    # 40 dashes: stamina falls by 80 a cycle (100 spent, 20 recovered) until it crosses 0.4 * 2000.
    assert m.state.player_effort[1] < 1.0
    assert m.state.player_stamina[1] < 0.4 * 2000


def test_players_and_ball_collide():
    m = commands_match()
    clear_pitch(m, keep=(3,))
    m.place_player(3, 0, 0, body=0)
    m.place_ball(-5, 0, 1.5, 0)
    m.step(Match.commands(10))
    assert m.state.ball_pos[0] < -0.8       # stopped at the player's body, not through it
    assert m.state.last_touch == 3


# ---- referee -----------------------------------------------------------------------------------------

def modes(m):
    ev = m.events()
    return [(_core.EVENT_NAMES[e["kind"]], _core.MODE_NAMES[e["mode"]], int(e["team"]), round(float(e["x"]), 2),
             round(float(e["y"]), 2)) for e in ev if e["kind"] in (_core.EVENT["restart"], _core.EVENT["goal"])]


def kick_toward(m, player, x, y, ball, power=100):
    """Places `player` behind the ball facing (x, y) and kicks."""
    bx, by = ball
    ang = math.degrees(math.atan2(y - by, x - bx))
    px, py = bx - 0.9 * math.cos(math.radians(ang)), by - 0.9 * math.sin(math.radians(ang))
    m.place_player(player, px, py, body=ang)
    m.place_ball(bx, by)
    m.step(one(KICK, power, 0, player=player))


def run_until_restart(m, limit=200):
    for _ in range(limit):
        m.step(Match.commands(1))
        if m.play_mode != "play_on":
            return


def test_kick_in_for_the_other_team_at_the_crossing_point():
    m = commands_match()
    clear_pitch(m, keep=(5,))
    m.events()
    kick_toward(m, 5, 10, 40, (10, 30))
    run_until_restart(m)
    assert m.play_mode == "kick_in" and m.state.mode_team == 1
    assert m.state.ball_pos == pytest.approx((10, 34), abs=0.05)
    assert modes(m) == [("restart", "kick_in", 1, 10.0, 34.0)]


@pytest.mark.parametrize("x, y, mode", [(52.58, 20.0, "play_on"), (52.59, 20.0, "goal_kick"),
                                         (10.0, 34.08, "play_on"), (10.0, 34.09, "kick_in")])
def test_the_ball_is_out_only_when_wholly_over_the_line(x, y, mode):
    # rcssserver referee.cpp TouchRef::analyseImpl: out when |x| > 105 / 2 + ball_size = 52.585 m, or
    # |y| > 68 / 2 + ball_size = 34.085 m (the ball's centre one radius beyond the line).
    m = commands_match()
    clear_pitch(m)
    m.place_ball(x, y)
    m.step(Match.commands(1))
    assert m.play_mode == mode


@pytest.mark.parametrize("preset, wait", [("rcss-1998", 200), ("rcss-19", 100)])
def test_a_restart_not_taken_becomes_a_dropped_ball(preset, wait):
    # rcssserver referee.cpp FreeKickRef: the timer starts at drop_ball_time when the restart is awarded and
    # the ball is dropped when it has counted down to 0; serverparam.cpp DROP_TIME = 100 (rcss-19), 200 in
    # the 4.x defaults (SP_drop_ball_time).
    m = commands_match(preset=preset)
    clear_pitch(m, keep=(5,))
    kick_toward(m, 5, 10, 40, (10, 30))
    run_until_restart(m)
    assert m.play_mode == "kick_in"
    awarded = m.cycle
    m.events()
    while m.play_mode == "kick_in":
        m.step(Match.commands(1))
    assert m.play_mode == "play_on" and m.cycle == awarded + wait
    assert [_core.EVENT_NAMES[k] for k in m.events()["kind"]][:2] == ["drop_ball", "mode"]


def test_goal_kick_when_the_attackers_played_it_over():
    m = commands_match()
    clear_pitch(m, keep=(9,))
    m.events()
    kick_toward(m, 9, 60, 20, (45, 15))       # team 0 attacks +x: over the opponents' line, wide
    run_until_restart(m)
    assert (m.play_mode, m.state.mode_team) == ("goal_kick", 1)
    assert m.state.ball_pos == pytest.approx((52.5 - 5.5, 18.32 / 2), abs=1e-4)


def test_corner_kick_when_the_defenders_played_it_over():
    m = commands_match()
    clear_pitch(m, keep=(14,))
    kick_toward(m, 14, 60, -20, (45, -15))    # a player of team 1 over its own goal line
    run_until_restart(m)
    assert (m.play_mode, m.state.mode_team) == ("corner_kick", 0)
    assert m.state.ball_pos == pytest.approx((52.5 - 1.0, -(34 - 1.0)), abs=1e-4)


def test_opponents_are_kept_away_from_a_restart():
    m = commands_match()
    clear_pitch(m, keep=(5,))
    m.place_player(12, 12, 30)               # an opponent near where the ball will go out
    m.place_player(13, 6, 28)
    kick_toward(m, 16, 10, 40, (10, 31))     # team 1 kicks it out: kick-in for team 0
    run_until_restart(m)
    assert (m.play_mode, m.state.mode_team) == ("kick_in", 0)
    m.step(Match.commands(1))
    ball = m.state.ball_pos
    for i in range(11, 22):
        assert np.hypot(*(m.state.player_pos[i] - ball)) >= 9.15 - 1e-3


def test_goal_pause_and_kick_off_for_the_conceding_team():
    m = commands_match()
    clear_pitch(m, keep=(9,))
    m.events()
    kick_toward(m, 9, 60, 0, (45, 0))
    run_until_restart(m)
    assert m.score == (1, 0) and m.play_mode == "goal" and m.state.mode_team == 0
    ev = modes(m)
    assert ev[0][:3] == ("goal", "goal", 0) and ev[0][3] == pytest.approx(52.5)
    # stadium.cpp Stadium::step: the clock stands through the 50-cycle pause and ticks once as it ends.
    goal_cycle = m.cycle
    m.step(Match.commands(49))
    assert m.play_mode == "goal" and m.cycle == goal_cycle
    m.step(Match.commands(1))
    assert (m.play_mode, m.state.mode_team) == ("kick_off", 1) and m.cycle == goal_cycle + 1
    assert m.state.ball_pos == pytest.approx((0, 0))
    pos, sign = m.state.player_pos, m.state.attack_sign
    for i in range(22):
        assert pos[i][0] * sign[i // 11] <= 0.0     # everyone in its own half
    assert m.state.last_touch == 9


def test_halves_side_change_and_time_over():
    m = Match(Team("idle"), Team("idle"), params={"half_cycles": 30})
    assert tuple(m.state.attack_sign) == (1, -1)
    m.step(None, 29)
    assert m.state.half == 1
    m.step(None, 1)
    assert m.state.half == 2 and tuple(m.state.attack_sign) == (-1, 1)
    assert (m.play_mode, m.state.mode_team) == ("kick_off", 1)
    m.step(None, 30)
    assert m.game_over and m.play_mode == "time_over" and m.cycle == 60
    with pytest.raises(CoreError, match="the game is over"):
        m.step(None, 1)


def test_goalie_catches_inside_its_area_only():
    m = commands_match()
    clear_pitch(m, keep=(0,))
    m.place_player(0, -48, 0, body=0)
    m.place_ball(-47, 0)
    m.step(one(CATCH, 0, 0, player=0))
    assert (m.play_mode, m.state.mode_team) == ("free_kick", 0)
    m = commands_match()
    clear_pitch(m, keep=(0,))
    m.place_player(0, -30, 0, body=0)
    m.place_ball(-29, 0)
    m.step(one(CATCH, 0, 0, player=0))
    assert m.play_mode == "play_on"
    with pytest.raises(CoreError, match=r"only the goalie \(player 0\) may catch"):
        m.step(one(CATCH, 0, 0, player=3))


def test_every_catch_command_bans_that_goalie_for_catch_ban_cycles():
    # rcssserver player.cpp Player::goalieCatch: a catch in play_on by a goalie without a ban sets its ban to
    # catch_ban_cycles (5) whether or not the ball is in reach; Player::updateCapacity takes one off at the
    # end of every cycle. A miss at cycle k: catches at k+1..k+4 fail, the one at k+5 holds the ball.
    m = commands_match()
    clear_pitch(m, keep=(0, 11))
    m.place_player(0, -48, 0, body=0)
    m.place_player(11, 48, 0, body=180)
    m.place_ball(-44, 0)                     # 4 m ahead: beyond catchable_area_l (2 m)
    m.step(one(CATCH, 0, 0, player=0))
    assert m.play_mode == "play_on"
    m.place_ball(-47, 0)                     # now within reach
    for _ in range(4):
        m.step(one(CATCH, 0, 0, player=0))
        assert m.play_mode == "play_on"
    m.step(one(CATCH, 0, 0, player=0))
    assert (m.play_mode, m.state.mode_team) == ("free_kick", 0)


def test_the_catch_ban_is_each_goalies_own():
    m = commands_match()
    clear_pitch(m, keep=(0, 11))
    m.place_player(0, -48, 0, body=0)
    m.place_player(11, 48, 0, body=180)
    m.place_ball(-44, 0)
    m.step(one(CATCH, 0, 0, player=0))      # goalie 0 misses: only goalie 0 is banned
    m.place_ball(47, 0)
    m.step(one(CATCH, 0, 0, player=11))
    assert (m.play_mode, m.state.mode_team) == ("free_kick", 1)


def test_offside_when_enabled():
    m = commands_match({"offside": 1})
    clear_pitch(m, keep=(6, 10))
    for k in range(14, 22):
        m.place_player(k, -45 + 3 * k, -37)   # the rest of team 1 far behind the play
    for k, y in zip(range(11, 14), (-10, 0, 10)):
        m.place_player(k, 30, y)              # the last defenders of team 1 at x = 30
    m.place_player(10, 40, 5)                 # a forward of team 0 behind them
    m.events()
    kick_toward(m, 6, 40, 5, (20, 5))
    for _ in range(40):
        m.step(Match.commands(1))
        if m.play_mode != "play_on":
            break
    kinds = [_core.EVENT_NAMES[e["kind"]] for e in m.events()]
    assert "offside" in kinds
    assert (m.play_mode, m.state.mode_team) == ("free_kick", 1)


# ---- determinism ------------------------------------------------------------------------------------

def scripted(seed=7, cycles=600):
    m = Match(Team("commands"), Team("commands"), seed=seed)
    rng = np.random.default_rng(seed)
    c = Match.commands(cycles)
    c["kind"] = rng.integers(0, 4, size=c.shape)
    c["a"] = np.where(c["kind"] == TURN, rng.uniform(-180, 180, c.shape), rng.uniform(0, 100, c.shape))
    c["b"] = rng.uniform(-180, 180, c.shape)
    m.step(c)
    return m




def test_same_seed_same_hash():
    assert scripted().hash == scripted().hash
    assert scripted(seed=8).hash != scripted().hash


def test_golden_hash():
    # Pinned: a change here means the simulation changed; say so in the commit and update it.
    assert scripted().hash == GOLDEN_SCRIPTED_HASH
    m = Match(Team("random"), Team("switching"), seed=4, params={"half_cycles": 1000})
    m.play()
    assert (m.score, m.hash) == GOLDEN_GAME


GOLDEN_SCRIPTED_HASH = 12003468492588730882
GOLDEN_GAME = ((0, 2), 838372155394636888)


def test_sight_rounds_the_finest_directions():
    # Rounded to 1e-8 degrees, a direction over dir_quantize passes 2^31, beyond a 32-bit integer: round_f
    # works in 64 bits (a four-lane twin truncating in 32 bits once changed this game; docs/core.md).
    # Pinned: this game from the scalar sight (a1d8068), in the world of then (players decided at once).
    m = Match(Team("random"), Team("switching"), seed=5,
              params={"dir_quantize": 1e-8, "half_cycles": 1000, "hold_contested": 0})
    m.play()
    assert (m.score, m.hash) == ((0, 2), 17070609746802242938)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ELF interposition of Box2D's b2Timer: Linux")
def test_box2d_timers_are_the_cores_and_change_no_game():
    # docs/core.md, Box2D's timers: Debian's libbox2d calls b2Timer through its PLT, so the core's own
    # definitions stand in for Box2D's (off by default); on or off, the games are the same.
    try:
        assert _core.box2d_timers(True) is True
        on = scripted().hash
        m = Match(Team("random"), Team("switching"), seed=4, params={"half_cycles": 1000})
        m.play()
        on_game = (m.score, m.hash)
    finally:
        assert _core.box2d_timers(False) is True
    assert on == scripted().hash == GOLDEN_SCRIPTED_HASH
    assert on_game == GOLDEN_GAME
    with pytest.raises(CoreError, match="tp_box2d_timers failed: value out of range"):
        _core.lib.tp_box2d_timers(2, None)


def test_quiet_cycles_move_the_bodies_as_box2d_steps_them():
    # docs/core.md, Quiet cycles: a cycle with no bodies touching is moved by the core, not by Box2D's step,
    # with the same floats. In this script Box2D steps 260 of the 2000 cycles (bodies touch in them); the
    # states agree in every cycle.
    rng = np.random.default_rng(3)
    c = Match.commands(2000)
    c["kind"] = rng.integers(1, 4, size=c.shape)
    c["a"] = np.where(c["kind"] == TURN, rng.uniform(-180, 180, c.shape),
                      np.where(c["kind"] == DASH, rng.uniform(-30, 100, c.shape), rng.uniform(0, 100, c.shape)))
    c["b"] = rng.uniform(-180, 180, c.shape)
    quiet, every = (Match(Team("commands"), Team("commands"), seed=3, params=p)
                    for p in ({}, {"box2d_every_cycle": 1}))
    for m in (quiet, every):
        m.set_play_mode("play_on")
    for k in range(len(c)):
        quiet.step(c[k:k + 1])
        every.step(c[k:k + 1])
        assert quiet.hash == every.hash, f"cycle {k}"
    stepped = quiet.counters()["box2d_cycles"]
    assert every.counters()["box2d_cycles"] == 2000
    assert stepped == 260                         # both kinds of cycles were played


def test_box2d_every_cycle_plays_the_games_of_the_core_before_quiet_cycles():
    # Pinned: the hash of this game from the core before quiet cycles (commit 3025101), and with them, in the
    # world of then (players decided at once). The two part when one island holds two touching contacts:
    # Box2D solves them in another order.
    def game(params):
        m = Match(Team("random"), Team("switching"), seed=0, params={**params, "hold_contested": 0})
        m.play()
        return m.score, m.hash, m.counters()["box2d_cycles"]
    assert game({"box2d_every_cycle": 1}) == ((0, 5), 15142379420599823676, 6245)
    assert game({}) == ((0, 5), 18238231072752035955, 1179)


# ---- the phase timers and the benchmark floors ----------------------------------------------------

def timed_game(read_timers: bool):
    """A short game of an external team (pass model loaded: its decisions walk the tree) against the
    switching team, answered at random; with read_timers, the timers are read at every decision point.
    Returns the match, the wall time from before its creation to its end, and the timers read."""
    from tpot import passmodel
    nodes = passmodel.load_nodes("default")
    rng = np.random.default_rng(5)
    read = []

    def decide(match, decisions):
        if read_timers:
            read.append(match.timers())
        return [int(rng.integers(0, d["n_targets"])) for d in decisions]
    t0 = time.perf_counter()
    m = Match(Team("external"), Team("switching"), seed=5, params={"half_cycles": 300})
    m.set_pass_model(0, nodes)
    m.play(decide)
    return m, time.perf_counter() - t0, read


def test_phase_timers_are_nonnegative_and_within_the_wall_time():
    m, wall, read = timed_game(read_timers=True)
    t = m.timers()
    assert list(t) == list(_core.PHASE_NAMES) == ["physics", "referee", "perception", "world_model", "skills",
                                                  "decisions", "records", "other"]
    assert all(v >= 0 for v in t.values())
    assert 0 < sum(t.values()) <= wall
    for k in ("physics", "perception", "world_model", "skills", "decisions", "other"):
        assert t[k] > 0, k
    assert len(read) > 10
    for before, after in zip(read, read[1:] + [t]):    # cumulative: never decreasing
        assert all(after[k] >= before[k] for k in t)


def test_reading_the_timers_changes_no_result():
    with_reads, _, read = timed_game(read_timers=True)
    without, _, _ = timed_game(read_timers=False)
    assert read
    assert (with_reads.score, with_reads.cycle, with_reads.hash) == (without.score, without.cycle, without.hash)


def test_a_command_driven_match_fills_no_decision_records():
    t = scripted(cycles=300).timers()
    assert t["decisions"] == 0.0    # no external team: fill_decision never ran
    assert t["physics"] > 0 and t["other"] > 0


def test_the_benchmark_floors_are_seeded_box2d_loops():
    p = make_params()
    for bare in (False, True):
        (s1, h1), (s2, h2) = _core.bench_floor(p, 200, 3, bare=bare), _core.bench_floor(p, 200, 3, bare=bare)
        assert s1 > 0 and s2 > 0
        assert h1 == h2 != _core.bench_floor(p, 200, 4, bare=bare)[1]
    assert _core.bench_floor(p, 200, 3)[1] != _core.bench_floor(p, 200, 3, bare=True)[1]


# ---- bad input across the ABI -----------------------------------------------------------------------

def test_command_errors_name_the_cycle_player_and_range():
    m = commands_match()
    with pytest.raises(CoreError, match=r"cycle 0, player 4: dash power 150 outside \[-30, 100\]"):
        m.step(one(DASH, 150, player=4))
    with pytest.raises(CoreError, match=r"cycle 0, player 4: an argument is not a finite number"):
        m.step(one(DASH, float("nan"), player=4))
    with pytest.raises(CoreError, match=r"command kind 17 is not a tp_command_kind"):
        m.step(one(17, player=4))
    with pytest.raises(CoreError, match=r"move is allowed only before kick-off or after a goal"):
        m.step(one(MOVE, -10, 0, player=4))
    c = one(DASH, 50, player=4, n=3)
    c["a"][2, 4] = 101
    with pytest.raises(CoreError, match=r"cycle 2, player 4"):
        m.step(c)
    m2 = Match(Team("random"), Team("commands"))
    with pytest.raises(CoreError, match=r"player 1: the player is random, so its command must be TP_CMD_NONE"):
        m2.step(one(DASH, 50, player=1))
    with pytest.raises(CoreError, match=r"team 1 is of kind commands: drive it with tp_match_step"):
        m2.run(10)


def test_trainer_errors():
    m = commands_match()
    with pytest.raises(CoreError, match=r"player index 23 out of range 0..21"):
        m.place_player(23, 0, 0)
    with pytest.raises(CoreError, match=r"ball position \(1e\+06, 0\) is off the pitch"):
        m.place_ball(1e6, 0)
    with pytest.raises(CoreError, match=r"must be finite"):
        m.place_ball(float("inf"), 0)


finite_or_not = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=32),
                          st.floats(-200, 200, width=32))


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(-2, 7), finite_or_not, finite_or_not, finite_or_not), min_size=22,
                max_size=22 * 4),
       st.integers(0, 21))
def test_random_command_buffers_never_crash(cmds, seed):
    m = Match(Team("commands"), Team("commands"), seed=seed)
    m.set_play_mode("play_on")
    n = len(cmds) // 22
    buf = Match.commands(n)
    for k, (kind, a, b, neck) in enumerate(cmds[:n * 22]):
        buf[k // 22, k % 22] = (kind, a, b, neck)
    before = m.hash
    try:
        m.step(buf)
    except CoreError as err:
        assert str(err) and err.status == "TP_ERR_ARG"
        assert m.hash == before          # a refused buffer changed nothing
    else:
        assert m.cycle == n
        assert np.isfinite(m.state.player_pos).all() and np.isfinite(m.state.ball_pos).all()


@settings(max_examples=60, deadline=None)
@given(st.floats(width=32), st.floats(width=32), st.floats(width=32), st.floats(width=32))
def test_random_trainer_arguments_never_crash(x, y, vx, vy):
    m = commands_match()
    try:
        m.place_ball(x, y, vx, vy)
        m.place_player(5, x, y, vx, vy, body=vx)
    except CoreError as err:
        assert str(err)
    m.step(Match.commands(2))
    assert np.isfinite(m.state.ball_pos).all()


# ---- the binding's views ------------------------------------------------------------------------------

def test_state_views_are_views_and_read_only():
    m = commands_match()
    view = m.state.ball_pos
    assert not view.flags.writeable and not view.flags.owndata
    m.place_ball(-10, 5, 1.0, 0)
    assert tuple(view) == (-10.0, 5.0)        # the same memory, rewritten in place
    m.step(Match.commands(1))
    assert view[0] == pytest.approx(-9.0, abs=0.06)
    with pytest.raises(ValueError):
        view[0] = 3.0


def test_views_keep_the_match_alive():
    m = commands_match()
    pos = m.state.player_pos
    handle = weakref.ref(m._handle)
    expected = pos.copy()
    del m
    gc.collect()
    assert handle() is not None               # the view holds the handle...
    assert (pos == expected).all()            # ...and the memory is still the match's
    del pos
    gc.collect()
    assert handle() is None                   # and nothing else does: the match is freed


def test_missing_library_gives_a_clear_import_error(tmp_path):
    import subprocess
    import sys
    env = {"TPOT_CORE_LIB": str(tmp_path / "nowhere.so"), "PATH": "/usr/bin:/bin"}
    r = subprocess.run([sys.executable, "-c", "import tpot._core"], capture_output=True, text=True, env=env)
    assert r.returncode != 0
    assert f"libtpot_core.so was not found (looked in: {tmp_path / 'nowhere.so'}). Install the package with " \
           "`pip install .`" in r.stderr


def test_another_python_is_told_to_use_the_checkouts_venv():
    """A tool run from the checkout by an interpreter without the package (here the venv's own python with
    site-packages off, -S) is told which interpreter has it, when the checkout's .venv does (bootstrap.sh)."""
    import subprocess
    import sys
    root = Path(__file__).resolve().parents[1]
    venv_python = root / ".venv" / "bin" / "python"
    if not any((root / ".venv").glob("lib/python*/site-packages/tpot/libtpot_core.so")):
        pytest.skip("no .venv with the package in this checkout (tools/bootstrap.sh makes one)")
    r = subprocess.run([sys.executable, "-S", "-c", "import tpot._core"], capture_output=True, text=True,
                       env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"})
    assert r.returncode == 1
    assert r.stderr.splitlines()[-1] == (
        f"ImportError: tpot: No module named 'numpy'. This interpreter ({sys.executable}) lacks the package; the "
        f"checkout's virtual environment has it: run {venv_python} instead of python (or `source "
        f".venv/bin/activate` first).")


def test_world_models_in_one_call():
    m = Match(Team("random"), Team("random"), seed=2)
    m.step(None, 5)
    many = m.world_models([3, 14, 3])
    one = m.world_model(14)
    assert many["ball_conf"][1] == pytest.approx(one["ball_conf"])
    assert (many["player_pos"][1] == one["player_pos"]).all()
    assert (many[0] == many[2]).all()
    with pytest.raises(CoreError, match=r"players\[1\] = 22 out of range 0..21"):
        m.world_models([0, 22])
