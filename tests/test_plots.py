"""The plots of tools/ (Fig. 2(a), Fig. 2(b), learning diagnostics) from a tiny league, and what they read."""

import json

import numpy as np
import pytest

from tpot.game import play_game
from tpot.teams import ScriptedSpec, TPOTSpec


def test_game_stats_carry_the_table_after_the_game():
    learner = TPOTSpec("t", feature="none").runtime(0)
    rnd = ScriptedSpec("random", kind="random").runtime(0)
    res = play_game((learner, rnd), params={"half_cycles": 200}, seed=1)
    q = res.stats[0]["q"]
    assert np.asarray(q).shape == (11, 8, 1) and res.stats[1] == {}
    assert np.allclose(q, learner.learner.q, atol=5e-5)
    assert res.stats[0]["reinforcements"] > 0 and np.abs(np.asarray(q)).max() > 0   # it learned something
    json.dumps(res.stats)                                                           # a results.jsonl line
