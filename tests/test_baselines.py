"""The standard-RL baselines: independent Q-learning with bootstrapping (the paper's section 5) and the
always-forward team, as team kinds that play_game (and so a league) can run."""

import json
from types import SimpleNamespace

import numpy as np
import pytest

from tpot import _core
from tpot.baselines import FORMAT, IQLConfig, IQLLearner, IQLSpec, forward_choice, grid_state, load_frozen_spec
from tpot.game import play_game
from tpot.match import Match, Team
from tpot.league.kinds import TEAM_KINDS
from tpot.teams import ScriptedSpec

SHORT = {"half_cycles": 300}


def kind_spec(kind, name, **fields):
    """A spec as a league would build it from the table of team kinds."""
    k = TEAM_KINDS[kind]
    return k.spec(name=name, **k.fixed, **fields)


# ---- the update rule -------------------------------------------------------------------------------

def test_bootstrapped_update_by_hand():
    L = IQLLearner(IQLConfig(n_states=2, n_actions=2, n_partitions=1, alpha=0.5, gamma=0.9))
    L.q[0, 1] = [2.0, 4.0]
    # Q(0, 1) <- 0 + 0.5 (1 + 0.9 * max(2, 4) - 0) = 2.3
    assert L.update(0, 0, 1, 1.0, next_state=1) == pytest.approx(4.6)
    assert L.q[0, 0, 1] == pytest.approx(2.3)
    # without s' (the game ended): Q(0, 1) <- 2.3 + 0.5 (-1 - 2.3) = 0.65
    L.update(0, 0, 1, -1.0, next_state=None)
    assert L.q[0, 0, 1] == pytest.approx(0.65)
    # s' = s bootstraps from the row being updated: 0.65 + 0.5 (0 + 0.9 * 0.65 - 0.65) = 0.6175
    L.update(0, 0, 1, 0.0, next_state=0)
    assert L.q[0, 0, 1] == pytest.approx(0.6175)
    assert L.visits[0, 0, 1] == 3 and L.stats.reinforcements[0] == 3
    L.learning = False
    L.update(0, 0, 1, 100.0, next_state=None)
    assert L.q[0, 0, 1] == pytest.approx(0.6175)


def test_epsilon_follows_the_papers_schedule():
    L = IQLLearner(IQLConfig(n_states=1))
    for game, eps in [(0, 1.0), (20, 0.75), (40, 0.5), (80, 0.1), (120, 0.01), (500, 0.01)]:
        L.game = game
        assert L.epsilon() == pytest.approx(eps)
    L.game, L.learning = 0, False
    assert L.epsilon() == 0.0
    L.q[0, 0, 5] = 1.0
    assert {L.choose(0, 0) for _ in range(20)} == {5}


def test_config_is_checked():
    with pytest.raises(ValueError, match="gamma"):
        IQLConfig(n_states=4, gamma=1.0)
    with pytest.raises(ValueError, match="alpha"):
        IQLConfig(n_states=4, alpha=0.0)
    with pytest.raises(ValueError, match="grid"):
        IQLSpec("x", grid=(0, 4))


def test_grid_state():
    g = (6, 4)
    assert grid_state((-52.5, -34), (-52.5, -34), g, 52.5, 34) == 0
    assert grid_state((52.5, 34), (60, 40), g, 52.5, 34) == 24 * 24 - 1     # off the pitch: border cells
    # own cell (x column 3, y row 2) = 14; ball cell (0, 1) = 1
    assert grid_state((1.0, 1.0), (-50, -10), g, 52.5, 34) == 14 * 24 + 1
    assert IQLSpec("x").n_states() == 576


# ---- pairing each action with its reward and its s' ------------------------------------------------

def fake_match(over=False):
    return SimpleNamespace(params=SimpleNamespace(pitch_length=105.0, pitch_width=68.0), game_over=over)


def decision(position, cycle, x, y):
    d = np.zeros(1, _core.DECISION_DTYPE)[0]
    d["position"], d["cycle"], d["n_targets"] = position, cycle, 8
    d["self_pos"] = d["ball_pos"] = (x, y)
    return d


def record(position, t, x_t, x_avg):
    r = np.zeros(1, _core.OUTCOME_DTYPE)
    r["position"], r["t"], r["outcome_case"], r["duration"] = position, t, _core.OUTCOME_TLIM, 300
    r["x_t"], r["x_avg"], r["restart_mode"], r["restart_ours"] = x_t, x_avg, -1, -1
    return r


def test_runtime_pairs_rewards_and_next_states_in_either_order():
    rt = IQLSpec("i", alpha=0.5, gamma=0.5, schedule=((0.0, 0.0),)).runtime(0)
    match = fake_match()
    rt.begin_game(match, 0, 0, 1)
    q = rt.learner.q
    a0, s0 = rt.decide(decision(4, 10, -40.0, 0.0))
    q[4, grid_state((0, 0), (0, 0), (6, 4), 52.5, 34)] = 3.0                 # the value of the next state
    rt.reinforce(record(4, 10, -40.0, -40.0 + 0.5 * 92.5))                    # r first: no update yet, no s'
    assert q[4, s0, a0] == 0.0
    r = rt.reward.reward_of(record(4, 10, -40.0, -40.0 + 0.5 * 92.5)[0])
    assert r == pytest.approx(5.0)                                            # phi * half the way forward
    a1, s1 = rt.decide(decision(4, 50, 0.0, 0.0))                             # then s': 0.5 (5 + 0.5 * 3)
    assert q[4, s0, a0] == pytest.approx(3.25)
    rt.decide(decision(4, 90, 30.0, 0.0))                                     # s' first for the 2nd action
    assert q[4, s1, a1] == pytest.approx(3.0)
    rt.reinforce(record(4, 50, 0.0, 0.0))                                     # then r = 0: 3 + 0.5 (0 + 0.5 * 0 - 3)
    assert q[4, s1, a1] == pytest.approx(1.5)
    match.game_over = True                                                    # the game ends: r alone
    rt.reinforce(record(4, 90, 30.0, 30.0))
    assert rt.learner.stats.reinforcements[4] == 3 and rt._open == {}


@pytest.mark.parametrize("side", [0, 1])
def test_every_decision_gets_exactly_one_update(side):
    rt = kind_spec("iql", "iql").runtime(seed=3)
    opp = kind_spec("random", "rand").runtime(seed=0)
    for g in range(3):
        res = play_game((rt, opp) if side == 0 else (opp, rt), params={"half_cycles": 500}, seed=g, game=g)
        st = res.stats[side]
        assert st["decisions"] == st["reinforcements"] > 10
        assert len(rt.rewards_this_game) == st["decisions"]
    assert rt._open == {}


def test_iql_learns_to_beat_acting_at_random():
    """12 games of 2 x 1000 cycles against the random team, then greedy evaluation games.

    The trained team's mean reward R per action, measured over 20 training seeds, was 1.19 to 3.85
    against 0.64 for the untrained team (which acts at random): the margin below is half the smallest gap.
    """
    params = {"half_cycles": 1000}
    spec = IQLSpec("iql", schedule=((0.0, 1.0), (6.0, 0.1), (9.6, 0.0)))
    rt = spec.runtime(seed=0)
    opp = ScriptedSpec("rand").runtime()
    for g in range(12):
        play_game((rt, opp), params=params, seed=g, game=g)

    def mean_reward(team):
        team.set_learning(False)
        rewards = []
        for g in range(5):
            play_game((team, opp), params=params, seed=99999 + g, game=1e9)
            rewards += team.rewards_this_game
        return float(np.mean(rewards))

    trained, untrained = mean_reward(rt), mean_reward(spec.runtime(seed=0))
    assert trained > untrained + 0.27, (trained, untrained)


# ---- persistence -----------------------------------------------------------------------------------

def test_save_and_load_round_trip(tmp_path):
    spec = IQLSpec("iql", gamma=0.8)
    rt = spec.runtime(seed=1)
    play_game((rt, ScriptedSpec("r").runtime()), params=SHORT, seed=0, game=2.5)
    path = tmp_path / "tables" / "iql.json"
    rt.save(path)
    assert [p.name for p in path.parent.iterdir()] == ["iql.json"]      # no temporary file left behind
    doc = json.loads(path.read_text())
    assert doc["format"] == FORMAT and doc["version"] == 1 and doc["meta"]["spec"]["type"] == "iql"
    assert "pickle" not in path.read_text()
    L = IQLLearner.load(path)
    np.testing.assert_array_equal(L.q, rt.learner.q)
    np.testing.assert_array_equal(L.visits, rt.learner.visits)
    np.testing.assert_array_equal(L.stats.chosen, rt.learner.stats.chosen)
    assert L.game == 2.5 and L.config == rt.learner.config
    doc["version"] = 2
    with pytest.raises(ValueError, match="version 2 is not supported"):
        IQLLearner.from_json(doc)
    doc["version"], doc["format"] = 1, "tpot-rl-qtable"
    with pytest.raises(ValueError, match="not a tpot-rl-iql-table file"):
        IQLLearner.from_json(doc)


def test_a_frozen_table_plays_greedily_and_does_not_learn(tmp_path):
    rt = IQLSpec("iql").runtime(seed=1)
    play_game((rt, ScriptedSpec("r").runtime()), params=SHORT, seed=0, game=0)
    rt.save(tmp_path / "t.json")
    frozen = load_frozen_spec(tmp_path / "t.json", name="frozen").runtime(seed=2)
    assert not frozen.learning and frozen.learner.epsilon() == 0.0
    before = frozen.learner.q.copy()
    res = play_game((frozen, ScriptedSpec("r").runtime()), params=SHORT, seed=1, game=0)
    np.testing.assert_array_equal(frozen.learner.q, before)
    assert res.stats[0]["decisions"] > 0 and res.stats[0]["reinforcements"] == 0


# ---- the registry and the forward team -------------------------------------------------------------

def test_the_kinds_are_in_the_leagues_table():
    assert TEAM_KINDS["iql"].spec is IQLSpec and TEAM_KINDS["iql"].fixed == {}
    assert TEAM_KINDS["iql"].table_format == FORMAT and TEAM_KINDS["iql"].load_frozen is load_frozen_spec
    # every scripted kind of the core (its tp_team_kind enum) is a league kind, with nothing listed by hand
    for kind in _core.SCRIPTED_KINDS:
        assert TEAM_KINDS[kind].spec is ScriptedSpec and TEAM_KINDS[kind].fixed == {"kind": kind}
    assert set(TEAM_KINDS) == {*_core.SCRIPTED_KINDS, "tpot-rl", "iql", "frozen", "external"}   # external: rcssserver only
    fwd = kind_spec("forward", "fwd")
    assert isinstance(fwd, ScriptedSpec) and fwd.kind == "forward"
    res = play_game((kind_spec("iql", "iql", alpha=0.2).runtime(seed=0), fwd.runtime(seed=0)), params=SHORT,
                    seed=5)
    assert res.cycles == 600 and res.stats[1] == {}


def test_the_forward_team_kicks_to_the_most_advanced_free_target():
    """The native forward team against its definition: an external twin answers each decision with the
    rule applied to the core's own heur values, and the two games are compared decision by decision for
    as long as their states are identical (hash-equal before every cycle)."""
    compared, chosen = 0, []
    for seed in range(12):
        native = Match(Team("forward"), Team("random"), params={"half_cycles": 600}, seed=seed)
        twin = Match(Team("external", record_outcomes=False), Team("random"), params={"half_cycles": 600}, seed=seed)
        while native.hash == twin.hash and not native.game_over:
            expected = []
            info = twin.run_raw(1)
            if info.reason == _core.RUN_DECISION:
                ds = twin.decisions[:info.n_decisions]
                answers = [forward_choice(d["heur"][:8], d["target_pos"][:8, 0]) for d in ds]
                expected = [(int(d["cycle"]), int(d["player"]), a) for d, a in zip(ds, answers)]
                twin.decide(answers)
                twin.run_raw(1)
            native.run_raw(1)
            ev = native.events()
            ev = ev[(ev["kind"] == _core.EVENT["decision"]) & (ev["team"] == 0)]
            assert [(int(e["cycle"]), int(e["player"]), int(e["mode"])) for e in ev] == expected
            compared += len(expected)
            chosen += [a for *_, a in expected]
    assert compared >= 30
    assert {0, 1, 3} <= set(chosen)          # shots, corners and the halfway flags all occur


def test_the_forward_team_mostly_kicks_forward():
    match = Match(Team("forward"), Team("random"), params={"half_cycles": 1500}, seed=0)
    match.play()
    ev = match.events()
    actions = ev[(ev["kind"] == _core.EVENT["decision"]) & (ev["team"] == 0)]["mode"]
    assert len(actions) > 30 and np.isin(actions, [0, 1, 2]).mean() > 0.5
    assert np.isin(actions, [5, 6, 7]).mean() < 0.2
