"""TPOT-RL: the paper's tables, eq. 1 and the reward by hand, the exploration schedule, action
selection, persistence, and a learning check in real games."""

import json
import math
import os

import numpy as np
import pytest

from tpot import _core
from tpot.features import DTFeature, HeurFeature, RandFeature, confidence_cluster, make_feature
from tpot.game import play_game
from tpot.learner import (PAPER_SCHEDULE, LearnerConfig, Schedule, Stats, TPOTLearner, empty_filter_fraction,
                          independent_q_values)
from tpot.reward import RewardConfig
from tpot.teams import ScriptedSpec, TPOTSpec


# ---- Table 1 and Table 2 ------------------------------------------------------------------------------

def test_table1_independent_q_values():
    full, independent = independent_q_values(n_actions=2, n_values=3)
    assert (full, independent) == (18, 6)             # 9 entries x 2 actions, but only 3 x 2 free values
    assert 1 - independent / full == pytest.approx(2 / 3)  # "reducing the number of free variables by 67%"
    # Table 1: Q(v, a_i) depends on e(s, a_i) only, so the learner's table is (P, a, e(s, a)).
    learner = TPOTLearner(LearnerConfig(n_actions=2, n_values=3, n_partitions=1, W=(0, 1, 2)))
    assert learner.q.shape == (1, 2, 3)


def test_soccer_feature_space_and_88_values():
    # |V| = |U|^|A| m = 2^8 * 11; with |W| = 1 each player learns 8 values, 88 for the team.
    assert 2 ** 8 * 11 == 2816
    learner = TPOTLearner(TPOTSpec("t", feature="dt").learner_config())
    assert learner.q.shape == (11, 8, 2)
    assert learner.config.W == (1,)
    assert learner.q[:, :, list(learner.config.W)].size == 88


def test_table2_coverage_by_enumeration():
    assert empty_filter_fraction(2, 3, W=[2]) == (4, 9)            # 44.4 %
    assert empty_filter_fraction(8, 3, W=[2]) == (256, 6561)       # 3.9 %
    assert empty_filter_fraction(8, 3, W=[0, 2]) == (1, 6561)
    assert 4 / 9 == pytest.approx(0.444, abs=5e-4) and 256 / 6561 == pytest.approx(0.039, abs=5e-4)


@pytest.mark.parametrize("W, table", [
    # Table 2(a) W = {u0, u2} and (b) W = {u2}: which of q_{0,e(s,a0)}, q_{1,e(s,a1)} are used ("-" = not).
    ((0, 2), {(0, 0): "01", (0, 1): "0-", (0, 2): "01", (1, 0): "-1", (1, 1): "--", (1, 2): "-1",
              (2, 0): "01", (2, 1): "0-", (2, 2): "01"}),
    ((2,), {(0, 0): "--", (0, 1): "--", (0, 2): "-1", (1, 0): "--", (1, 1): "--", (1, 2): "-1",
            (2, 0): "0-", (2, 1): "0-", (2, 2): "01"}),
])
def test_table2_the_filter_W(W, table):
    learner = TPOTLearner(LearnerConfig(n_actions=2, n_values=3, n_partitions=1, W=W), seed=1)
    for v, used in table.items():
        before = learner.stats.available.copy()
        learner.choose(0, v)
        avail = learner.stats.available - before
        assert "".join(str(a) if avail[0, a] else "-" for a in range(2)) == used


# ---- eq. 1 and the reward -------------------------------------------------------------------------------

def test_equation_1_by_hand():
    learner = TPOTLearner(LearnerConfig(n_actions=8, n_values=2, W=(1,), alpha=0.02))
    learner.update(3, 5, 1, 10.0)
    assert learner.q[3, 5, 1] == pytest.approx(0.2)
    learner.update(3, 5, 1, -5.0)
    assert learner.q[3, 5, 1] == pytest.approx(0.2 + 0.02 * (-5.0 - 0.2))
    assert learner.q[3, 5, 0] == 0 and learner.visits[3, 5, 1] == 2
    assert learner.stats.reinforcements[3] == 2
    learner.learning = False                # evaluation: frozen
    learner.update(3, 5, 1, 100.0)
    assert learner.q[3, 5, 1] == pytest.approx(0.096)


OUT, RETURN, TLIM, CUT = _core.OUTCOME_OUT, _core.OUTCOME_RETURN, _core.OUTCOME_TLIM, _core.OUTCOME_CUT
GOAL, KICK_IN, CORNER, GOAL_KICK = (_core.MODE[k] for k in ("goal", "kick_in", "corner_kick", "goal_kick"))


@pytest.mark.parametrize("case, mode, ours, out_x, t_o, expected", [
    (OUT, GOAL, 1, 52.5, 0, 100.0),                      # a goal at t_o = 0 gives r_o = Q_max
    (OUT, GOAL, 1, 52.5, 300, 10.0),                     # at t_o = t_lim it gives r_o / phi
    (OUT, GOAL, 1, 52.5, 150, 100 / (1 + 9 * 0.5)),
    (OUT, GOAL, 0, -52.5, 0, -100.0),
    (OUT, CORNER, 1, 52.5, 0, 25.0),
    (OUT, CORNER, 0, -52.5, 100, -25 / (1 + 9 / 3)),
    (OUT, GOAL_KICK, 0, 52.5, 0, 10.0),                  # over their end line: their goal kick
    (OUT, GOAL_KICK, 1, -52.5, 0, -10.0),
    (OUT, KICK_IN, 1, -52.5, 0, -10.0),                  # kick-ins: linear in x, whoever takes them
    (OUT, KICK_IN, 0, 52.5, 0, 10.0),
    (OUT, KICK_IN, 0, 26.25, 0, 5.0),
])
def test_reward_case_1_by_hand(case, mode, ours, out_x, t_o, expected):
    assert RewardConfig().reward(case, t_o, 0.0, 0.0, mode, ours, out_x) == pytest.approx(expected)


@pytest.mark.parametrize("case", [RETURN, TLIM, CUT])
@pytest.mark.parametrize("x_t, x_avg, expected", [
    (0.0, 26.25, 5.0),          # phi (x_avg - x_t) / (x_og - x_t)
    (0.0, -26.25, -5.0),        # -phi (x_t - x_avg) / (x_t - x_lg)
    (30.0, 41.25, 5.0),
    (-40.0, -46.25, -10 * 6.25 / 12.5),
    (10.0, 10.0, 0.0),
])
def test_reward_cases_2_and_3_by_hand(case, x_t, x_avg, expected):
    assert RewardConfig().reward(case, 120, x_t, x_avg) == pytest.approx(expected)


def test_reward_stays_within_q_max():
    rc = RewardConfig()
    for case, mode, ours, x in [(OUT, GOAL, 1, 0), (OUT, GOAL, 0, 0), (TLIM, -1, -1, 0)]:
        for t in (0, 10, 299):
            for xt, xa in [(-52.5, 52.5), (52.4, -52.5), (0, 0)]:
                assert abs(rc.reward(case, t, xt, xa, mode, ours, x)) <= rc.q_max


# ---- exploration and selection --------------------------------------------------------------------------

@pytest.mark.parametrize("game, eps", [(0, 1.0), (20, 0.75), (40, 0.5), (60, 0.3), (80, 0.1), (100, 0.055),
                                       (120, 0.01), (160, 0.01), (1000, 0.01)])
def test_paper_exploration_schedule(game, eps):
    assert Schedule(PAPER_SCHEDULE)(game) == pytest.approx(eps)


def test_schedule_breakpoints_are_configurable_and_checked():
    s = Schedule(((0, 0.5), (10, 0.0)))
    assert s(5) == pytest.approx(0.25) and s(20) == 0.0
    with pytest.raises(ValueError, match="must increase strictly"):
        Schedule(((0, 1.0), (0, 0.5)))


def test_greedy_choice_within_B_and_ties():
    learner = TPOTLearner(LearnerConfig(n_actions=4, n_values=2, n_partitions=1, W=(1,)), seed=0)
    learner.learning = False
    learner.q[0, :, 1] = [5, 9, 7, 9]
    learner.q[0, :, 0] = [100, 100, 100, 100]        # values under the filtered-out u are never used
    picks = {learner.choose(0, [1, 1, 1, 1]) for _ in range(50)}
    assert picks == {1, 3}                           # ties broken at random
    assert learner.choose(0, [1, 0, 1, 0]) == 2      # a1 and a3 are filtered out
    assert learner.stats.filtered[0].tolist() == [0, 1, 0, 1]


@pytest.mark.parametrize("empty", ["random", "estimate"])
def test_empty_B(empty):
    learner = TPOTLearner(LearnerConfig(n_actions=4, n_values=2, n_partitions=1, W=(1,), empty=empty), seed=0)
    learner.learning = False
    learner.q[0, :, 0] = [1, 2, 8, 3]                 # rough estimates from sparse data
    picks = [learner.choose(0, [0, 0, 0, 0]) for _ in range(200)]
    assert learner.stats.all_filtered[0] == 200
    if empty == "random":
        assert set(picks) == {0, 1, 2, 3}
    else:
        assert set(picks) == {2}


def test_epsilon_greedy_explores_at_the_scheduled_rate():
    learner = TPOTLearner(LearnerConfig(n_actions=8, n_values=1, n_partitions=1, W=(0,)), seed=3)
    learner.q[0, 0, 0] = 10.0
    learner.game = 40                                  # epsilon = 0.5: a random action half the time
    picks = np.array([learner.choose(0, [0] * 8) for _ in range(4000)])
    assert (picks == 0).mean() == pytest.approx(0.5 + 0.5 / 8, abs=0.03)


def test_boltzmann_follows_the_q_values():
    cfg = LearnerConfig(n_actions=2, n_values=1, n_partitions=1, W=(0,), exploration="boltzmann",
                        schedule=Schedule(((0, 2.0),)))
    learner = TPOTLearner(cfg, seed=5)
    learner.q[0, :, 0] = [0.0, 2.0]
    picks = np.array([learner.choose(0, [0, 0]) for _ in range(4000)])
    assert (picks == 1).mean() == pytest.approx(math.exp(1) / (1 + math.exp(1)), abs=0.03)


# ---- features --------------------------------------------------------------------------------------------

def test_features():
    d = np.zeros(1, _core.DECISION_DTYPE)[0]
    d["heur"][:8] = [1.0, 0.49, 0.5, 0.0, 0.9, 0.2, 0.7, 0.51]
    d["dt_success"][:8] = [0.0, 0.49, 0.5, 0.99, 1.0, 0.33, 0.34, 0.67]
    assert HeurFeature(0.5).values(d, 8) == [1, 0, 1, 0, 1, 0, 1, 1]
    assert DTFeature(2).values(d, 8) == [0, 0, 1, 1, 1, 0, 0, 1]
    # |U| = 3: one failure cluster, two success clusters (confidence [0.5, 0.75), [0.75, 1]).
    assert DTFeature(3).values(d, 8) == [0, 0, 1, 2, 2, 0, 0, 1]
    r = RandFeature(4, seed=1).values(d, 8)
    assert len(r) == 8 and all(0 <= u < 4 for u in r)
    assert make_feature("none").values(d, 8) == [0] * 8
    d["dt_success"][:8] = -1
    with pytest.raises(RuntimeError, match="needs a pass model"):
        DTFeature(2).values(d, 8)


@pytest.mark.parametrize("n_values, expected", [
    (1, [0, 0, 0, 0, 0, 0]),
    (2, [0, 0, 1, 1, 1, 1]),   # failure / success, as the paper's experiments
    (3, [0, 0, 1, 1, 2, 2]),   # failure; success with confidence in [0.5, 0.75), [0.75, 1]
    (4, [0, 1, 2, 2, 3, 3]),   # failure with confidence in [0.75, 1], [0.5, 0.75); success the same
    (5, [0, 1, 2, 2, 3, 4]),   # failure as |U| = 4; success in [0.5, 2/3), [2/3, 5/6), [5/6, 1]
])
def test_dt_clusters_the_trees_class_by_its_confidence(n_values, expected):
    # C4.5's output: class success when P(success) >= 0.5, confidence max(p, 1 - p); floor(|U|/2) failure
    # clusters, ceil(|U|/2) success clusters, equal-width confidence bands, most confident failure first.
    d = np.zeros(1, _core.DECISION_DTYPE)[0]
    d["dt_success"][:6] = [0.1, 0.3, 0.5, 0.6, 0.8, 0.95]
    assert DTFeature(n_values).values(d, 6) == expected
    assert [confidence_cluster(p, n_values) for p in (0.0, 1.0)] == [0, n_values - 1]
    # Each class's confidence bands are closed below: 0.25 and 0.75 (confidence 0.75) open the outer band.
    assert confidence_cluster(0.75, 4) == 3 and confidence_cluster(0.25, 4) == 0
    assert confidence_cluster(0.7499, 4) == 2 and confidence_cluster(0.2501, 4) == 1


def test_features_read_the_decision_slots_as_they_read_the_record():
    """values_from (the decision loop's path, through DecisionSlots) gives what values gives the record,
    for every shipped feature and every |U|, float32 values next to the clusters' edges included; a
    subclass that defines only values() is still asked through it."""
    from tpot.features import FEATURES, Feature
    from tpot.match import DecisionSlots
    rng = np.random.default_rng(7)
    recs = np.zeros(40, _core.DECISION_DTYPE)
    edges = np.float32([0.0, 0.25, 0.5, 0.75, 1.0, 1 / 3, 2 / 3, 0.2, 0.4, 0.6, 0.8])
    near = np.concatenate([edges, np.nextafter(edges, np.float32(-1)), np.nextafter(edges, np.float32(2))])
    recs["dt_success"] = rng.choice(np.clip(near, 0, 1), size=(40, 16))
    recs["heur"] = rng.choice(near, size=(40, 16))
    slots = DecisionSlots(recs)
    for n_values in (1, 2, 3, 4, 5):
        f = DTFeature(n_values)
        for k in range(40):
            assert f.values_from(slots, k, 8) == f.values(recs[k], 8) == \
                [confidence_cluster(p, n_values) for p in recs[k]["dt_success"][:8].tolist()]
    h = HeurFeature(0.5)
    assert all(h.values_from(slots, k, 8) == h.values(recs[k], 8) for k in range(40))
    a, b = RandFeature(3, seed=2), RandFeature(3, seed=2)
    assert [a.values_from(slots, k, 8) for k in range(5)] == [b.values(recs[k], 8) for k in range(5)]
    assert all(FEATURES[name]().values_from(slots, 0, 8) == [0] * 8 for name in ("none",))

    class Far(DTFeature):                        # reads the record its own way
        def values(self, decision, n_actions):
            return [int(x > 30) for x in decision["target_pos"][:n_actions, 0].tolist()]

    class Count(Feature):
        default_n_values = fixed_n_values = 9

        def values(self, decision, n_actions):
            return [int(decision["cycle"]) % 9] * n_actions
    recs["target_pos"][3, :8, 0] = np.arange(8) * 10
    recs["cycle"][3] = 40
    assert Far(2).values_from(slots, 3, 8) == [0, 0, 0, 0, 1, 1, 1, 1]
    assert Count(9).values_from(slots, 3, 8) == [4] * 8


def test_the_learner_counts_into_replaced_arrays_and_pickles():
    """choose/update count through views of the learner's arrays: they follow a Stats replaced whole
    (a checkpoint restored) and q filled in place, and the learner still pickles."""
    import pickle
    learner = TPOTLearner(LearnerConfig(n_actions=2, n_values=2, W=(1,)), seed=0)
    learner.learning = False                     # greedy: the larger Q of B(s)
    learner.q[4, :, 1] = [1.0, 2.0]
    assert learner.choose(4, [1, 1]) == 1
    learner.stats = Stats.from_json(learner.stats.to_json(), 11, 2)
    learner.q[4, :, 1] = [3.0, 2.0]
    assert learner.choose(4, [1, 1]) == 0
    assert learner.stats.decisions[4] == 2 and learner.stats.chosen[4].tolist() == [1, 1]
    learner.learning = True
    learner.update(4, 0, 1, 5.0)
    assert learner.q[4, 0, 1] == 3.0 + 0.02 * (5.0 - 3.0) and learner.visits[4, 0, 1] == 1
    back = pickle.loads(pickle.dumps(learner))
    assert back.choose(4, [1, 0]) == 0 and back.stats.decisions[4] == 3 and learner.stats.decisions[4] == 2
    with pytest.raises(IndexError):
        learner.update(4, 2, 0, 1.0)
    with pytest.raises(ValueError, match="feature values must lie in U"):
        learner.choose(4, [1, -1])


# ---- persistence ---------------------------------------------------------------------------------------

def test_save_and_load_round_trip(tmp_path):
    learner = TPOTLearner(TPOTSpec("t", feature="heur").learner_config(), seed=1)
    rng = np.random.default_rng(0)
    learner.q[...] = rng.normal(size=learner.q.shape)
    learner.choose(4, [1, 0, 1, 0, 1, 0, 1, 1])
    learner.update(4, 2, 1, 3.0)
    learner.game = 17.0
    path = tmp_path / "q.json"
    learner.save(path, extra={"note": "x"})
    assert [p.name for p in tmp_path.iterdir()] == ["q.json"]      # no temporary file left behind
    doc = json.loads(path.read_text())
    assert doc["format"] == "tpot-rl-qtable" and doc["version"] == 1 and doc["meta"] == {"note": "x"}
    back = TPOTLearner.load(path)
    assert (back.q == learner.q).all() and back.game == 17.0
    assert (back.stats.chosen == learner.stats.chosen).all()
    assert back.config == learner.config


def test_load_refuses_other_files(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps({"format": "tpot-rl-qtable", "version": 99}))
    with pytest.raises(ValueError, match="version 99 is not supported"):
        TPOTLearner.load(p)
    p.write_text(json.dumps({"format": "something"}))
    with pytest.raises(ValueError, match="not a tpot-rl-qtable file"):
        TPOTLearner.load(p)


# ---- learning in games ------------------------------------------------------------------------------------

def test_tpot_rl_with_one_feature_value_beats_the_random_team():
    # |U| = 1 against the random team (Fig. 2(a)), with the schedule compressed from 160 to 30 games.
    # Checked on seeds 0-4: 22-0 to 37-0 over games 21-30.
    learner = TPOTSpec("tpot", feature="none", schedule=((0, 1.0), (10, 0.1), (20, 0.01))).runtime(0)
    rnd = ScriptedSpec("random", kind="random").runtime(0)
    goals = np.zeros(2, int)
    for g in range(30):
        r = play_game((learner, rnd), seed=1000 + g, game=g)
        if g >= 20:
            goals += r.score
        s = r.stats[0]
        assert s["reinforcements"] <= s["decisions"] + 11
    assert goals[0] >= 10 and goals[0] > 3 * goals[1] + 5
    # It has learned to play forward: the 3 actions toward the opponent goal carry the highest values.
    q = learner.learner.q[1:, :, 0]
    assert q[:, :3].mean() > q[:, 5:].mean() + 1.0
