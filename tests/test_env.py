"""The PettingZoo environment of the match and its Gymnasium wrapper: the API checkers, reproducible
resets, observations against the core's decision records, when rewards arrive, and the game's end."""

import warnings

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
from gymnasium.utils.env_checker import check_env  # noqa: E402
from pettingzoo.test import parallel_api_test, parallel_seed_test  # noqa: E402

from tpot import _core  # noqa: E402
from tpot.baselines import forward_choice  # noqa: E402
from tpot.env import SoccerParallelEnv, gym_env, observation_layout, parallel_env  # noqa: E402
from tpot.teams import ScriptedSpec  # noqa: E402

SHORT = {"half_cycles": 300}


def play(env, seed, policy_seed=0):
    """One episode with random actions for the deciding agents: the list of (actions, step results)."""
    rng = np.random.default_rng(policy_seed)
    obs, infos = env.reset(seed=seed)
    steps = [({}, obs, {}, {}, {}, infos)]
    while env.agents:
        actions = {a: int(rng.integers(env.n_targets)) for a in env.agents if infos[a]["deciding"]}
        obs, rewards, terms, truncs, infos = env.step(actions)
        steps.append((actions, obs, rewards, terms, truncs, infos))
    return steps


# ---- the checkers ----------------------------------------------------------------------------------

def test_parallel_api_both_teams():
    parallel_api_test(parallel_env(params=SHORT), num_cycles=2000)


def test_parallel_api_one_side_against_a_scripted_team():
    parallel_api_test(parallel_env(params=SHORT, opponent="switching", side="right"), num_cycles=2000)
    parallel_api_test(parallel_env(params=SHORT, opponent=ScriptedSpec("f", kind="forward")), num_cycles=2000)


def test_parallel_seed():
    parallel_seed_test(lambda: parallel_env(params=SHORT))


@pytest.mark.parametrize("kwargs", [{}, {"players": 9, "mates": "forward"}, {"players": [2, 9], "side": "right",
                                                                              "opponent": "switching"}])
def test_gym_wrapper_passes_check_env(kwargs):
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*alternative render modes.*")
        check_env(gym_env(params=SHORT, **kwargs))


# ---- agents, spaces, seeds -------------------------------------------------------------------------

def test_agents_and_spaces():
    env = parallel_env(params=SHORT)
    assert env.possible_agents == [f"left_{k}" for k in range(11)] + [f"right_{k}" for k in range(11)]
    one = parallel_env(params=SHORT, opponent="random", side="right")
    assert one.possible_agents == [f"right_{k}" for k in range(11)]
    for a in env.possible_agents:
        assert env.observation_space(a) is env.observation_space(a)
        assert env.action_space(a) is env.action_space(a)
        assert env.action_space(a).n == 8
    assert env.action_space("left_0") is not env.action_space("left_1")   # seeding one does not seed another
    layout = observation_layout(8)
    assert layout[-1][1].stop == env.obs_size == 106 == env.observation_space("left_3").shape[0]
    assert [name for name, *_ in layout][:4] == ["deciding", "restart", "time", "position"]
    assert sum(sl.stop - sl.start for _, sl, *_ in layout) == env.obs_size


def test_reset_seed_reproduces_the_game_and_other_seeds_differ():
    a = play(parallel_env(params=SHORT), seed=7)
    b = play(parallel_env(params=SHORT), seed=7)
    c = play(parallel_env(params=SHORT), seed=8)
    assert len(a) == len(b)
    for (act_a, obs_a, rew_a, *_), (act_b, obs_b, rew_b, *_) in zip(a, b):
        assert act_a == act_b and rew_a == rew_b
        assert all(np.array_equal(obs_a[k], obs_b[k]) for k in obs_a)
    assert len(c) != len(a) or any(not np.array_equal(x[1]["left_0"], y[1]["left_0"]) for x, y in zip(a, c))
    env = parallel_env(params=SHORT)          # reset() without a seed continues the seeded stream
    env.reset(seed=3)
    first = env.reset()[0]
    env.reset(seed=3)
    assert np.array_equal(env.reset()[0]["left_5"], first["left_5"])


# ---- observations ----------------------------------------------------------------------------------

def test_observations_are_the_deciders_world_model_in_its_attacking_frame():
    env = parallel_env(params={"half_cycles": 500})
    S = env.obs_slices
    hl, hw = env.half_length, env.half_width
    obs, infos = env.reset(seed=2)
    checked = set()
    rng = np.random.default_rng(1)
    while env.agents:
        deciders = [a for a in env.agents if infos[a]["deciding"]]
        assert len(deciders) == len(env._pending) >= 1
        for d in env._pending:
            agent = f"{'left' if d['team'] == 0 else 'right'}_{d['position']}"
            o = obs[agent]
            assert o[0] == 1.0 and infos[agent]["action_mask"].tolist() == [1] * 8
            assert o[S["position"]].argmax() == d["position"] and o[S["position"]].sum() == 1
            np.testing.assert_allclose(o[S["self_pos"]] * (hl, hw), d["self_pos"], atol=1e-4)
            np.testing.assert_allclose(o[S["ball_pos"]] * (hl, hw), d["ball_pos"], atol=1e-4)
            np.testing.assert_allclose(o[S["mate_pos"]].reshape(11, 2) * (hl, hw), d["mate_pos"], atol=1e-4)
            np.testing.assert_allclose(o[S["opp_conf"]], d["opp_conf"], atol=1e-6)
            body = np.radians(d["self_body"])
            np.testing.assert_allclose(o[S["self_body"]], (np.cos(body), np.sin(body)), atol=1e-5)
            np.testing.assert_allclose(o[S["heur"]], d["heur"][:8], atol=1e-6)
            assert (o[S["dt_success"]] == -1).all()      # no pass model loaded
            checked.add(int(d["team"]))
        for a in env.agents:
            assert obs[a] in env.observation_space(a) and obs[a].dtype == np.float32
            if a not in deciders:
                assert obs[a][0] == 0.0 and infos[a]["action_mask"].sum() == 0
                assert (obs[a][S["heur"]] == 0).all() and (obs[a][S["dt_success"]] == -1).all()
        obs, _, _, _, infos = env.step({a: int(rng.integers(8)) for a in deciders})
    assert checked == {0, 1}


def test_both_teams_attack_plus_x_in_their_own_frames():
    """At the first kick-off every player stands in its own half: x < 0 in its team frame."""
    env = parallel_env(params=SHORT)
    obs, _ = env.reset(seed=0)
    x = env.obs_slices["self_pos"].start
    assert all(obs[a][x] <= 0.01 for a in env.agents)


# ---- rewards and the end of the game ---------------------------------------------------------------

@pytest.mark.parametrize("hold", [0, None])
def test_each_action_is_rewarded_once_when_its_record_closes(hold):
    # hold None: the preset's hold_contested (a player may first secure a ball that comes back to it, and
    # decide a few cycles later); 0: it decides at once, as the record of its last action closes.
    env = parallel_env(params={"half_cycles": 600, **({} if hold is None else {"hold_contested": hold})})
    steps = play(env, seed=3)
    actions, outcomes = {}, {}
    for k, (acts, _, rewards, _, _, infos) in enumerate(steps):
        for a, act in acts.items():
            actions.setdefault(a, []).append(act)
        for a, info in infos.items():
            outs = info.get("outcomes", [])
            assert rewards.get(a, 0.0) == pytest.approx(sum(o["reward"] for o in outs))
            for o in outs:
                outcomes.setdefault(a, []).append(o["action"])
                if o["case"] == "return" and hold == 0:
                    # the ball came back to the player: the record closes as it decides again
                    assert info["deciding"] or a in acts
    assert actions == outcomes           # one record per action, in order, none lost at the game's end
    assert sum(len(v) for v in actions.values()) > 40


def test_truncation_at_the_games_end():
    env = parallel_env(params=SHORT, opponent="random")
    steps = play(env, seed=1)
    *_, (_, obs, rewards, terms, truncs, infos) = steps
    assert set(truncs) == set(env.possible_agents) and all(truncs.values())
    assert not any(terms.values())
    assert env.agents == [] and env.match.game_over and env.match.cycle == 600
    assert not any(any(t.values()) for *_, t, _ in steps[1:-1])
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({})


def test_infos_carry_the_score_from_each_sides_view():
    env = parallel_env(params={"half_cycles": 1000}, opponent="forward", side="right")   # home: forward
    steps = play(env, seed=0)                          # a seed in which the forward team scores (2-0)
    home, away = env.match.score
    assert home > away                                 # the forward team scores, so the two views differ
    *_, infos = steps[-1]
    assert set(infos) == {f"right_{k}" for k in range(11)}
    assert {infos[a]["score"] for a in infos} == {(away, home)} and {infos[a]["cycle"] for a in infos} == {2000}
    scores = [inf["right_0"]["score"] for *_, inf in steps]
    assert scores[0] == (0, 0) and all(a[1] <= b[1] for a, b in zip(scores, scores[1:]))    # goals only add up
    both = parallel_env(params=SHORT)
    *_, infos = play(both, seed=1)[-1]
    h, a = both.match.score
    assert infos["left_3"]["score"] == (h, a) and infos["right_3"]["score"] == (a, h)
    gym = gym_env(params=SHORT, opponent="random")
    gym.reset(seed=2)
    done, info = False, {}
    while not done:
        _, _, _, done, info = gym.step(gym.action_space.sample())
    assert info["score"] == gym.par.match.score and info["cycle"] == 600


def test_bad_actions_are_refused():
    env = parallel_env(params=SHORT)
    _, infos = env.reset(seed=0)
    decider = next(a for a in env.agents if infos[a]["deciding"])
    with pytest.raises(KeyError, match=f"{decider} is deciding"):
        env.step({})
    with pytest.raises(ValueError, match=r"action 8 outside 0..7"):
        env.step({decider: 8})
    with pytest.raises(ValueError, match="scripted kind"):
        parallel_env(opponent="switchin")


def test_a_pass_model_fills_dt_success():
    leaf = np.zeros(1, _core.PASS_NODE_DTYPE)
    leaf["feature"], leaf["left"], leaf["right"], leaf["p_success"] = -1, -1, -1, 0.75
    env = parallel_env(params=SHORT, opponent="random", pass_model=leaf)
    obs, infos = env.reset(seed=0)
    a = next(a for a in env.agents if infos[a]["deciding"])
    np.testing.assert_allclose(obs[a][env.obs_slices["dt_success"]], 0.75)


# ---- the Gymnasium wrapper -------------------------------------------------------------------------

def test_gym_single_player_sees_only_its_decisions_and_its_rewards():
    env = gym_env(params={"half_cycles": 600}, players=9, mates="forward")
    S = env.par.obs_slices
    obs, info = env.reset(seed=4)
    n, total, from_outcomes, truncated = 0, 0.0, 0.0, False
    while not truncated:
        assert obs[0] == 1.0 and obs[S["position"]].argmax() == 9 and info["agent"] == "left_9"
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert not terminated
        total += reward
        from_outcomes += sum(o["reward"] for o in info["outcomes"])
        assert all(o["agent"] == "left_9" for o in info["outcomes"])
        n += 1
    assert n >= 3 and total == pytest.approx(from_outcomes)
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(0)


def test_forward_choice_rule():
    x = [52.5, 52.5, 52.5, 0, 0, -52.5, -52.5, -52.5]
    assert forward_choice([0.9, 1, 1, 1, 1, 1, 1, 1], x) == 0          # the first of the most advanced
    assert forward_choice([0.2, 0.5, 1, 1, 1, 1, 1, 1], x) == 1        # heur >= 0.5 passes
    assert forward_choice([0, 0, 0.1, 0.6, 1, 1, 1, 1], x) == 3
    assert forward_choice([0.1, 0.3, 0.2, 0, 0, 0.4, 0, 0.2], x) == 5  # nothing passes: the freest


def test_env_class_is_exported():
    assert isinstance(parallel_env(params=SHORT), SoccerParallelEnv)


def test_gym_team_steps_once_per_decision_of_the_team():
    env = gym_env(params={"half_cycles": 600}, opponent="switching")
    obs, info = env.reset(seed=2)
    steps, total, from_outcomes, truncated = 0, 0.0, 0.0, False
    while not truncated:
        obs, reward, _, truncated, info = env.step(env.action_space.sample())
        steps += 1
        total += reward
        from_outcomes += sum(o["reward"] for o in info["outcomes"])
    ev = env.par.match.events()
    decisions = ev[(ev["kind"] == _core.EVENT["decision"]) & (ev["team"] == 0)]
    assert steps == len(decisions) > 20
    assert total == pytest.approx(from_outcomes)
