"""Players in the core: perception and world models, skills, formation, decision points, action outcomes
and the scripted teams, in constructed scenarios."""

import numpy as np
import pytest

from tpot import _core
from tpot.match import Match, Team
from conftest import QUIET


def kickable_area(m):
    p = m.params
    return p.player_size + p.ball_size + p.kickable_margin


def dist(a, b):
    return float(np.hypot(*(np.asarray(a) - np.asarray(b))))


# ---- perception -------------------------------------------------------------------------------------

def looker(**team_kw):
    """Player 5 alone in an idle team 0 (it looks, does not move); objects placed by the trainer."""
    m = Match(Team("idle", active=[5], **team_kw), Team("idle", active=[1, 2]), seed=3)
    m.set_play_mode("play_on")
    return m


def test_nothing_is_seen_behind_beyond_three_metres():
    m = looker()
    m.place_player(5, 0, 0, body=0)
    m.place_player(12, -2.5, 0.5)      # behind, within visible_distance = 3 m: sensed
    m.place_player(13, -6.0, 0.0)      # behind, 6 m: not seen
    m.place_ball(20, 0)                # ahead in the cone: seen
    placed = m.cycle
    m.step(None, 3)
    w = m.world_model(5)
    now = m.cycle
    assert now - w["player_seen_cycle"][12] <= 2
    assert w["player_seen_cycle"][13] <= placed          # not seen since it was put behind
    assert dist(w["player_pos"][13], (-6, 0)) > 3
    assert w["ball_conf"] == pytest.approx(1.0, abs=0.02)
    assert dist(w["player_pos"][12], m.state.player_pos[12]) < 0.3


def test_a_player_sensed_only_by_nearness_has_no_team_number_or_velocity():
    # rcssserver visualsenderplayer.cpp sendHighPlayer: outside the view cone but within visible_distance
    # (3 m) a player is sent as (P) with distance and direction only. Player 5 faces +x; opponent 12 runs
    # behind it, 2 m away, where teammate 6 was last seen: the shape updates the nearest estimate, 6's.
    m = Match(Team("idle", active=[5, 6]), Team("idle", active=[1]), seed=3)
    m.set_play_mode("play_on")
    m.place_player(5, 0, 0, body=0)
    m.place_player(6, -2.2, 0.3)
    m.place_player(12, 15, 0)
    m.step(None, 2)                                   # 6 is sensed behind, 12 seen ahead with its number
    w = m.world_model(5)
    assert dist(w["player_pos"][12], (15, 0)) < 0.3
    m.place_player(6, 10, 20)                         # 6 leaves (out of sight), 12 takes its place behind
    m.place_player(12, -2.0, 0.0, vx=0.3, vy=0.0)
    seen_12 = w["player_seen_cycle"][12]
    m.step(None, 2)
    w = m.world_model(5)
    # ln 2.0 = 0.693 -> 0.7; exp(0.7) = 2.014 -> 2.0 m, direction 180 deg; and no velocity.
    truth = m.state.player_pos[12]
    assert w["player_seen_cycle"][12] == seen_12            # nobody saw "player 12", but a shape, taken for 6
    assert dist(w["player_pos"][6], truth) < 0.15 and m.cycle - w["player_seen_cycle"][6] <= 1
    assert np.hypot(*w["player_pos"][6]) == pytest.approx(round(np.exp(round(np.log(np.hypot(*truth)), 1)), 1),
                                                          abs=0.02)


def test_the_ball_sensed_only_by_nearness_gives_no_velocity():
    m = looker()
    m.place_player(5, 0, 0, body=0)
    m.place_ball(-1.5, 1.0, 0.5, 0.2)                 # behind, 1.8 m, rolling
    m.step(None, 2)
    w = m.world_model(5)
    assert dist(w["ball_pos"], m.state.ball_pos) < 0.15 and m.cycle - w["ball_seen_cycle"] <= 1
    assert np.hypot(*w["ball_vel"]) < 0.05                  # the true 0.5 m/cycle was not sent
    m.place_ball(1.5, 1.0, 0.5, 0.2)                  # ahead, in the cone: the velocity is seen
    m.step(None, 2)
    assert np.hypot(*m.world_model(5)["ball_vel"]) > 0.3


def test_rcss_1998_players_have_no_neck_and_turn_to_keep_the_ball_in_view():
    # rcssserver ChangeLog 5.00: "Neck is introduced"; the 4.20 server of RoboCup-98 had none. In rcss-1998
    # the neck range is 0: a turn_neck of 90 leaves the neck at clamp(0 + 90, 0, 0) = 0.
    m = Match(Team("commands"), Team("commands"))
    m.set_play_mode("play_on")
    c = Match.commands(1)
    c["neck"][0, 4] = 90
    m.step(c)
    assert m.state.player_neck[4] == 0
    # Players that cannot watch the ball over their shoulder turn to it once their estimate of it falls
    # below wm_known_conf (0.99^11 = 0.895 < 0.9: 11 cycles unseen), so most of them know where it is.
    m = Match(Team("forward"), Team("switching"), seed=1, params={"half_cycles": 1000})
    known, neck = [], 0.0
    while not m.game_over:
        m.run(25)
        if m.play_mode == "play_on":
            known.append(np.mean(m.world_models(range(22))["ball_conf"] >= 0.9))
            neck = max(neck, float(np.abs(m.state.player_neck).max()))
    assert neck == 0 and np.mean(known) > 0.9


def test_seen_distances_are_quantised_like_the_server():
    m = looker(perfect_vision=False)
    m.place_player(5, 0, 0, body=0)
    m.place_player(12, 30.0, 0.0)
    m.step(None, 3)
    w = m.world_model(5)
    # 30 m: ln 30 = 3.401 -> 3.4; exp(3.4) = 29.96 -> 30.0 at 0.1 m.
    d = np.exp(np.round(np.log(30.0) / 0.1) * 0.1)
    assert dist(w["player_pos"][12], (0, 0)) == pytest.approx(np.round(d * 10) / 10, abs=0.02)


def test_world_model_goes_stale():
    m = looker()
    m.place_player(5, 0, 0, body=0)
    m.place_player(12, 10.0, 2.0)
    m.step(None, 3)
    w0 = m.world_model(5)
    assert w0["player_conf"][12] == pytest.approx(1.0, abs=0.02)
    m.place_player(12, -20.0, 0.0)     # now behind, far: out of sight
    m.step(None, 20)
    w = m.world_model(5)
    age = m.cycle - w["player_seen_cycle"][12]
    assert age >= 19
    assert w["player_conf"][12] == pytest.approx(0.99 ** age, rel=1e-4)
    assert dist(w["player_pos"][12], (10, 2)) < 1.5     # it still believes the old place


def test_a_ball_that_should_be_seen_and_is_not_is_forgotten():
    m = looker(perfect_vision=False)
    m.place_player(5, 0, 0, body=0)
    m.place_ball(15, 0)
    m.step(None, 3)
    assert m.world_model(5)["ball_conf"] > 0.9
    m.place_ball(-30, 0)               # jumps behind the player: its estimate in front is void
    m.step(None, 3)
    assert m.world_model(5)["ball_seen_cycle"] == -1 and m.world_model(5)["ball_conf"] == 0


# ---- skills -------------------------------------------------------------------------------------------

def lone_player(kind="external", seed=1, params=None, **kw):
    m = Match(Team(kind, active=[5], **kw), Team("idle", active=[3]), seed=seed, params=params)
    m.set_play_mode("play_on")
    m.place_player(14, 40, 30)
    return m


def test_intercept_reaches_a_rolling_ball():
    # The ball rolls past 8 m to the side; the player reaches it where its analytic prediction says.
    m = lone_player(kind="random", perfect_vision=True)
    m.place_player(5, 0, -8, body=90)
    m.place_ball(-20, 0, 1.4, 0)
    ka = kickable_area(m)
    got = None
    for c in range(60):
        m.step(None, 1)
        if dist(m.state.ball_pos, m.state.player_pos[5]) <= ka:
            got = m.cycle
            break
    assert got is not None and got <= 25
    assert abs(m.state.ball_pos[1]) < 1.0      # taken on the ball's line, not chased from behind


def pass_error(seed, ball_rand):
    """A kick from (-29, 5) to the point (-10, 20), the kicker removed after it: where does the ball stop?"""
    m = Match(Team("external", active=[5], perfect_vision=True, targets=[[-10.0, 20.0]]), Team("idle", active=[3]),
              seed=seed, params={"ball_rand": ball_rand})
    m.set_play_mode("play_on")
    m.place_player(14, 40, -30)
    m.place_player(5, -30, 5, body=0)
    m.place_ball(-29.0, 5)
    assert m.run(5).reason == "decision"
    m.decide([0])
    m.run(3)
    m.place_player(5, -50, -30)            # out of the way: the ball rolls on its own
    for _ in range(200):
        if np.hypot(*m.state.ball_vel) < 0.01:
            break
        m.run(1)
    return dist(m.state.ball_pos, (-10, 20))


def test_a_kick_lands_near_its_target():
    # Without noise the kick skill puts the ball where it should stop (v0 = d (1 - decay)).
    assert max(pass_error(s, 0.0) for s in range(3)) < 0.5
    # With the old server's noise (uniform per axis, +-ball_rand |v| each cycle) the spread is what that noise
    # gives: compare with a Monte Carlo of the same motion model.
    errs = np.array([pass_error(s, 0.05) for s in range(12)])
    rng = np.random.default_rng(0)
    d = np.hypot(19.0, 15.0)
    mc = []
    for _ in range(2000):
        pos, v = np.zeros(2), np.array([19.0, 15.0]) / d * d * 0.04
        while np.hypot(*v) >= 0.01:
            r = 0.05 * np.hypot(*v)
            v = v + rng.uniform(-r, r, 2)
            pos += v
            v *= 0.96
        mc.append(np.hypot(*(pos - (19.0, 15.0))))
    expected = float(np.mean(mc))
    assert 0.5 * expected < errs.mean() < 1.6 * expected, (errs.mean(), expected)


def test_shot_goes_in_an_empty_goal():
    m = Match(Team("external", active=[9], perfect_vision=True), Team("idle", active=[3]), seed=2)
    m.set_play_mode("play_on")
    m.place_player(14, 0, -30)
    m.place_player(9, 35, 3, body=0)
    m.place_ball(36, 3)
    r = m.run(5)
    assert r.reason == "decision"
    m.decide([0])                           # target 0: the opponent goal
    for _ in range(100):
        r = m.run(1)
        if m.score != (0, 0):
            break
    assert m.score == (1, 0)


def _shot_kicks(preset="rcss-1998", opponent_at=None):
    """The kicks of one shot from 15 m with the ball at rest 1.2 m ahead (noise off): (kicks, launch speed).
    The player decides at once (hold_contested 0), so that an opponent near the ball meets the shot itself."""
    noise = {"ball_rand": 0.0, "player_rand": 0.0, "hold_contested": 0}
    m = Match(Team("external", active=[9], perfect_vision=True), Team("idle", active=[3]), preset=preset,
              seed=2, params=noise)
    m.set_play_mode("play_on")
    m.place_player(14, *(opponent_at or (0, -30)))
    m.place_player(9, 36, 3, body=0)
    m.place_ball(37.2, 3)
    r = m.run(5)
    assert r.reason == "decision"
    m.events(1 << 12)                       # drain
    m.decide([0])                           # target 0: the opponent goal, a shot
    m.run(6)
    kicks = [e for e in m.events(1 << 12) if e["kind"] == _core.EVENT["kick"] and e["player"] == 9]
    return len(kicks), float(kicks[-1]["speed"])


def test_a_shot_adds_kicks_up_to_cmuniteds_shot_speed():
    # rcss-1998: one kick gives at most power_max * kick_power_rate = 100 * 0.016 = 1.6 m/cycle; the 4.02
    # server's kicks accelerate the ball, so a preparation kick and a final one reach CMUnited's 2.0.
    # Here (ball 1.2 m ahead, at rest) the preparation kick and the final one give 1.78 m/cycle, more than any
    # single kick can; over 20 games the shots' median is 1.93 (docs/fidelity.md "Players").
    n, speed = _shot_kicks()
    assert n == 2 and speed == pytest.approx(1.7818, abs=1e-3)
    # An opponent 2 m from the ball could take it during a preparation kick: one kick, at most 1.6.
    n, speed = _shot_kicks(opponent_at=(38.5, 4.5))
    assert n == 1 and speed == pytest.approx(1.4740, abs=1e-3)
    # rcss-19: one kick gives up to 2.7 (kick_power_rate 0.027); from this place a second kick adds the rest.
    n, speed = _shot_kicks("rcss-19")
    assert n == 2 and speed == pytest.approx(2.7341, abs=1e-3)


def _contested(hold, opponents):
    """Player 9 with the ball at its feet and idle opponents 14-16 at `opponents` (noise off): (what ended the
    run, the cycle, player 9's kicks before it, the ball's distance to each opponent then)."""
    m = Match(Team("external", active=[9], perfect_vision=True), Team("idle", active=[3, 4, 5]), seed=2,
              params={"ball_rand": 0.0, "player_rand": 0.0, "hold_contested": hold})
    m.set_play_mode("play_on")
    for j, (x, y) in zip((14, 15, 16), opponents):
        m.place_player(j, x, y)
    m.place_player(9, 10, 0, body=0)
    m.place_ball(11.2, 0.3)
    m.events(1 << 12)                       # drain
    r = m.run(10)
    kicks = [e for e in m.events(1 << 12) if e["kind"] == _core.EVENT["kick"] and e["player"] == 9]
    ball = m.state.ball_pos
    return r.reason, m.cycle, len(kicks), [round(dist(ball, m.state.player_pos[j]), 3) for j in (14, 15, 16)]


def test_a_contested_ball_is_turned_away_before_the_decision():
    # Opponent 14 stands 2.25 m from the ball: within the kickable area (1.885 m in rcss-1998) plus one dash
    # (1.0 m), so it could take the ball within a cycle. hold_contested 0: the decision comes at once.
    one = [(12, 2.4), (40, 30), (40, -30)]
    assert _contested(0, one) == ("decision", 0, 0, [2.247, 41.371, 41.803])
    # hold_contested 4 (CMUnited's hold_ball): one kick takes the ball round to the far side, 3.67 m from the
    # opponent, and the decision comes then, with room.
    assert _contested(4, one) == ("decision", 1, 1, [3.669, 42.743, 41.367])
    # Hemmed in by three opponents, there is no room to be had: the player holds for hold_contested cycles and
    # then decides anyway.
    three = [(12, 2.4), (12, -2.4), (8.2, 0)]
    assert _contested(4, three)[:3] == ("decision", 4, 4)
    assert _contested(8, three)[:3] == ("decision", 8, 8)


def _switching_receiver_kick(choice, p_success):
    """The direction (deg) of the first kick of switching midfielder 5 at (0, 0), ball at (1, 0): teammate 9
    is ahead at (25, 0) behind opponent 14 at (12, 0), teammate 8 at (15, 10) has a clear line; the team's
    pass model is one leaf of p_success (None: no model loaded)."""
    m = Match(Team("switching", active=[5, 8, 9], perfect_vision=True, pass_choice=choice), Team("idle", active=[3]),
              seed=2, params={"ball_rand": 0.0, "player_rand": 0.0})
    if p_success is not None:
        leaf = np.zeros(1, _core.PASS_NODE_DTYPE)
        leaf["left"], leaf["right"], leaf["p_success"] = -1, -1, p_success
        m.set_pass_model(0, leaf)
    m.set_play_mode("play_on")
    m.place_player(14, 12, 0)
    m.place_player(5, 0, 0, body=0)
    m.place_player(9, 25, 0)
    m.place_player(8, 15, 10)
    m.place_ball(1.0, 0)
    m.step(None, 1)
    return round(float(np.degrees(np.arctan2(m.state.ball_vel[1], m.state.ball_vel[0]))), 2)


def test_the_switching_team_chooses_its_receiver_by_a_clear_line_or_by_its_pass_model():
    # clear-line: the most advanced teammate ahead whose line is clear, 8 (aimed 1.5 m ahead of it, at
    # (16.5, 10): atan2(10, 15.5) = 32.83 deg).
    assert _switching_receiver_kick("clear-line", None) == 32.83
    # pass-model (PC_DT_Thresh): the most advanced teammate the model rates a success; a model that rates
    # every pass a success passes to 9 straight ahead, one that rates none kicks far up its side, to (25, 20):
    # atan2(20, 24) = 39.81 deg. Without a model loaded it chooses as clear-line does.
    assert _switching_receiver_kick("pass-model", 1.0) == 0.0
    assert _switching_receiver_kick("pass-model", 0.0) == 39.81
    assert _switching_receiver_kick("pass-model", None) == 32.83
    with pytest.raises(ValueError, match="unknown pass_choice 'dt'"):
        Match(Team("switching", pass_choice="dt"), Team("idle"))


# ---- decision points ---------------------------------------------------------------------------------

@pytest.mark.parametrize("perfect", [True, False])
def test_decision_fires_when_possession_starts(perfect):
    m = lone_player(perfect_vision=perfect, seed=4)
    m.place_player(5, 0, 0, body=0)
    m.place_ball(12, 0.5, -0.8, 0)
    ka = kickable_area(m)
    first_kickable = None
    for _ in range(60):
        before = dist(m.state.ball_pos, m.state.player_pos[5])
        if first_kickable is None and before <= ka - 0.05:
            first_kickable = m.cycle
        r = m.run(1)
        if r.reason == "decision":
            break
    assert r.reason == "decision"
    d = r.decisions[0]
    assert (d["player"], d["team"], d["position"]) == (5, 0, 5)
    assert d["n_targets"] == 8
    # The decision comes at the first cycle the ball is within the kickable area of the player's own view.
    kick_dist = dist(m.state.ball_pos, m.state.player_pos[5])
    assert kick_dist <= ka
    if first_kickable is None:
        first_kickable = m.cycle
    if perfect:
        assert d["cycle"] == first_kickable
    else:
        assert first_kickable <= d["cycle"] <= first_kickable + 1
    assert d["ball_conf"] > 0.9
    assert d["self_pos"] == pytest.approx(m.state.player_pos[5], abs=1e-4)   # team 0, first half: same frame
    assert (0 <= d["heur"][:8]).all() and (d["heur"][:8] <= 1).all()
    assert (d["dt_success"][:8] == -1).all()                                 # no pass model loaded
    with pytest.raises(_core.CoreError, match="decisions are pending"):
        m.run(1)
    m.decide([3])
    r = m.run(3)
    assert r.reason == "cycles"


def test_decision_views_are_in_the_team_frame():
    m = Match(Team("idle", active=[1]), Team("external", active=[5], perfect_vision=True), seed=1)
    m.set_play_mode("play_on")
    m.place_player(16, -10, 5, body=180)    # team 1 attacks -x: its frame is the field turned 180 deg
    m.place_ball(-11, 5)
    r = m.run(5)
    assert r.reason == "decision"
    d = r.decisions[0]
    assert d["self_pos"] == pytest.approx((10, -5), abs=1e-4)
    assert d["self_body"] == pytest.approx(0.0, abs=1e-3)
    assert d["ball_pos"] == pytest.approx((11, -5), abs=0.01)
    assert d["target_pos"][0] == pytest.approx((52.5, 0))


# ---- action outcomes ---------------------------------------------------------------------------------

def drive(m, answers, cycles):
    """Runs; answers every decision with answers(decision) -> action; collects outcome records."""
    recs = []
    for _ in range(cycles):
        r = m.run(1)
        if r.reason == "decision":
            m.decide([answers(d) for d in r.decisions], [7] * r.n_decisions)
        recs.extend(m.outcomes().tolist())
        if m.game_over:
            break
    return recs


def test_outcome_case_1_out_of_bounds():
    m = Match(Team("external", active=[5], perfect_vision=True, targets=[[0.0, 38.0]]), Team("idle", active=[3]),
              seed=1, params=QUIET)
    m.set_play_mode("play_on")
    m.place_player(14, 40, -30)
    m.place_player(5, 0, 31.5, body=90)
    m.place_ball(0, 32.5)
    recs = drive(m, lambda d: 0, 40)
    kick_in = [e for e in m.events() if e["kind"] == _core.EVENT["restart"] and e["mode"] == _core.MODE["kick_in"]]
    assert len(kick_in) == 1 and len(recs) >= 1
    rec = dict(zip(_core.OUTCOME_DTYPE.names, recs[0]))
    assert rec["outcome_case"] == _core.OUTCOME_OUT
    assert rec["restart_mode"] == _core.MODE["kick_in"] and rec["restart_ours"] == 0    # we kicked it out
    assert rec["t"] + rec["duration"] == kick_in[0]["cycle"]
    assert rec["feature_value"] == 7 and rec["action"] == 0 and rec["position"] == 5
    assert rec["x_t"] == pytest.approx(0.0, abs=0.1) and rec["out_y"] == pytest.approx(34.0)


def test_outcome_case_2_ball_back_to_the_player():
    # Player 5 passes to player 6, who passes straight back.
    targets = [[10.0, 0.0], [-10.0, 0.0]]
    m = Match(Team("external", active=[5, 6], perfect_vision=True, targets=targets), Team("idle", active=[3]),
              seed=2, params=QUIET)
    m.set_play_mode("play_on")
    m.place_player(14, 40, -30)
    m.place_player(5, -10, 0, body=0)
    m.place_player(6, 10, 0, body=180)
    m.place_ball(-9.0, 0)
    recs = drive(m, lambda d: 0 if d["player"] == 5 else 1, 150)
    mine = [dict(zip(_core.OUTCOME_DTYPE.names, r)) for r in recs]
    first = next(r for r in mine if r["player"] == 5)
    assert first["outcome_case"] == _core.OUTCOME_RETURN
    decisions = [e for e in m.events() if e["kind"] == _core.EVENT["decision"] and e["player"] == 5]
    assert len(decisions) >= 2
    assert first["t"] == decisions[0]["cycle"]
    assert first["t"] + first["duration"] == decisions[1]["cycle"]    # closed when the ball came back
    assert first["duration"] < 300


def test_outcome_case_3_t_lim_and_the_x_samples():
    m = Match(Team("external", active=[5], perfect_vision=True, targets=[[30.0, 0.0]], t_lim_cycles=40,
                   sample_cycles=10),
              Team("idle", active=[3]), seed=3, params=QUIET)
    m.set_play_mode("play_on")
    m.place_player(14, 40, -30)
    m.place_player(5, -10, 0, body=0)
    m.place_ball(-9.0, 0)
    recs = drive(m, lambda d: 0, 12)       # it kicks; then the record runs until t_lim
    m2 = []
    for _ in range(60):
        r = m.run(1)
        if r.reason == "decision":
            m.decide([0])
        m2.extend(m.outcomes().tolist())
        if m2:
            break
    rec = dict(zip(_core.OUTCOME_DTYPE.names, (recs + m2)[0]))
    assert rec["outcome_case"] == _core.OUTCOME_TLIM
    assert rec["duration"] == 40
    assert rec["n_samples"] == 4
    assert rec["x_avg"] > rec["x_t"]       # the ball went forward


def test_records_are_cut_at_half_time():
    m = Match(Team("external", active=[5], perfect_vision=True, targets=[[30.0, 0.0]]), Team("idle", active=[3]),
              seed=3, params=dict(QUIET, half_cycles=40))
    m.set_play_mode("play_on")
    m.place_player(14, 40, -30)
    m.place_player(5, -10, 0, body=0)
    m.place_ball(-9.0, 0)
    recs = drive(m, lambda d: 0, 41)
    assert any(r[_core.OUTCOME_DTYPE.names.index("outcome_case")] == _core.OUTCOME_CUT for r in recs)


# ---- scripted teams ----------------------------------------------------------------------------------

def test_random_team_kicks_to_uniformly_random_targets():
    counts = np.zeros(8)
    for seed in range(3):
        m = Match(Team("random"), Team("random"), seed=seed)
        m.play()
        ev = m.events()
        dec = ev[ev["kind"] == _core.EVENT["decision"]]
        counts += np.bincount(dec["mode"], minlength=8)[:8]
    share = counts / counts.sum()
    assert counts.sum() > 500
    assert (abs(share - 1 / 8) < 0.04).all()


def test_switching_team_stays_on_one_side_and_switches():
    first, second = [], []
    for seed in (4, 5, 6):                       # pooled: one chase across the pitch can hold a player long
        m = Match(Team("switching"), Team("random"), seed=seed, params={"half_cycles": 600}, record=True)
        m.play()
        fr = m.recording()
        y = fr["pos"][:, 1:11, 1] / 100.0        # outfield players of team 0, field frame
        c = fr["cycle"]                          # (the clock stands after goals: frames are not cycles)
        first.append(y[(c >= 100) & (c < 600)])  # first half: team frame = field frame
        second.append(-y[(c >= 700) & (c < 1200)])   # second half: team 0's frame is the field turned 180 deg
    assert (np.concatenate(first) > 0).mean() > 0.9     # side +1 of its own frame...
    assert (np.concatenate(second) < 0).mean() > 0.9    # ...then side -1


def test_switching_interval_is_a_parameter():
    m = Match(Team("switching", switch_interval_cycles=300), Team("random"), seed=5, params={"half_cycles": 1200},
              record=True)
    m.play()
    fr = m.recording()
    y, c = fr["pos"][:, 1:11, 1] / 100.0, fr["cycle"]
    assert np.median(y[(c >= 200) & (c < 290)]) > 0 and np.median(y[(c >= 500) & (c < 590)]) < 0
    assert np.median(y[(c >= 800) & (c < 890)]) > 0


def test_idle_team_does_nothing():
    m = Match(Team("idle"), Team("idle"), seed=1)
    start = m.state.player_pos.copy()
    m.step(None, 50)
    assert (m.state.player_pos == start).all()


def test_switching_beats_random_and_games_are_lively():
    goals = np.zeros(2)
    for seed in range(3):
        m = Match(Team("switching"), Team("random"), seed=seed)
        m.play()
        goals += m.score
    assert goals[0] > goals[1]


def test_a_python_driven_team_replays_the_native_one_exactly():
    # The same rule decided in the core (kind forward) or answered from Python gives the same game, bit for bit.
    from tpot.baselines import forward_choice
    native = Match(Team("forward"), Team("switching"), seed=2, params={"half_cycles": 1000})
    native.play()
    driven = Match(Team("external", record_outcomes=False), Team("switching"), seed=2, params={"half_cycles": 1000})
    driven.play(lambda m, decs: [forward_choice(d["heur"][:8], d["target_pos"][:8, 0]) for d in decs])
    assert driven.hash == native.hash and driven.score == native.score


def _decision_actions(m: Match, team: int) -> np.ndarray:
    actions = []
    while not m.game_over:
        m.run(500)
        ev = m.events(1 << 16)
        actions += list(ev["mode"][(ev["kind"] == 8) & (ev["team"] == team)])
    return np.array(actions)


def test_heur_threshold_is_the_forward_teams_to_set():
    # At threshold 0 every kick line counts as clear, so the forward team always takes the first of the
    # targets nearest the opponent goal (action 0, the goal); at the default 0.5 it often cannot.
    params = {"half_cycles": 600}
    open_lines = _decision_actions(Match(Team("forward", heur_threshold=0.0), Team("random"), seed=3, params=params), 0)
    default = _decision_actions(Match(Team("forward"), Team("random"), seed=3, params=params), 0)
    assert len(open_lines) > 20 and np.all(open_lines == 0)
    assert len(default) > 20 and np.mean(default != 0) > 0.1


def test_shoot_range_is_the_switching_teams_to_set():
    params = {"half_cycles": 600}
    default = Match(Team("switching"), Team("random"), seed=3, params=params)
    explicit = Match(Team("switching", shoot_range=20.0), Team("random"), seed=3, params=params)
    far = Match(Team("switching", shoot_range=150.0), Team("random"), seed=3, params=params)
    for m in (default, explicit, far):
        m.play()
    assert default.hash == explicit.hash
    assert far.hash != default.hash


def test_stamina_stays_above_the_effort_threshold():
    # The chaser dashes at full power only down to effort_dec_thr * stamina_max + 10 (CMUnited's
    # CorrectDashPowerForStamina; 0.4 * 2000 + 10 = 810 in rcss-1998) and positioning players spend only what
    # is above effort_inc_thr: nobody's effort ever falls.
    m = Match(Team("forward"), Team("switching"), seed=1, params={"half_cycles": 1000})
    low, effort = 1e9, 1.0
    while not m.game_over:
        m.run(1)
        low = min(low, float(m.state.player_stamina.min()))
        effort = min(effort, float(m.state.player_effort.min()))
    assert 810.0 <= low < 900.0 and effort == 1.0


def _switching_first_kick(player, at, ball):
    m = Match(Team("switching", active=[player], perfect_vision=True), Team("idle", active=[3]), seed=1,
              params={"ball_rand": 0.0, "player_rand": 0.0})
    m.set_play_mode("play_on")
    m.place_player(14, -40, -30)
    m.place_player(player, *at, body=0)
    m.place_ball(*ball)
    for _ in range(10):
        m.run(1)
        kicks = [e for e in m.events(1 << 12) if e["kind"] == _core.EVENT["kick"] and e["player"] == player]
        if kicks:
            return kicks[0], np.array(m.state.ball_vel)
    raise AssertionError("no kick")


def test_switching_forwards_dribble_in_and_shoot_from_20_m():
    # The first half's side is y > 0. A forward (position 8, formation x 20) out on the wing, 30 m from
    # the goal, dribbles in toward (52.5 - 12, 6): forward and toward the centre line.
    kick, v = _switching_first_kick(8, (20, 25), (21.2, 25))
    assert kick["info"] & _core.KICK_DRIBBLE and v[0] > 0 and v[1] < 0
    # Within shoot_range = 20 m of the goal (CMUnited's CP_good_shot_distance) it shoots.
    kick, v = _switching_first_kick(8, (36, 8), (37.2, 8))
    assert kick["info"] & _core.KICK_SHOT
