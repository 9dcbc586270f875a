import numpy as np
import pytest
from hypothesis import settings

from tpot.match import Match, Team

# Property tests draw the same examples on every run of a commit ("repeatable", the default): a test that
# fails, fails every time, and one that passes cannot block a later submission by chance. `bash
# tools/bootstrap.sh fuzz MINUTES` loads "fuzz" instead (pytest --hypothesis-profile=fuzz), with a fresh
# --hypothesis-seed each round, to look for what the fixed examples miss; what it finds becomes a test.
settings.register_profile("repeatable", derandomize=True, database=None, print_blob=True)
settings.register_profile("fuzz", derandomize=False, database=None, print_blob=True)
settings.load_profile("repeatable")

# Motion noise off: the server's formulas can then be checked to the last digit.
QUIET = {"player_rand": 0.0, "ball_rand": 0.0}


def commands_match(params=None, **kwargs) -> Match:
    """Both teams driven by command buffers, in play_on, with the noise switched off."""
    p = dict(QUIET)
    p.update(params or {})
    m = Match(Team("commands"), Team("commands"), params=p, **kwargs)
    m.set_play_mode("play_on")
    return m


def one(kind=0, a=0.0, b=0.0, neck=0.0, player=0, n=1):
    """A command buffer where one player does one thing for n cycles."""
    c = Match.commands(n)
    c["kind"][:, player] = kind
    c["a"][:, player] = a
    c["b"][:, player] = b
    c["neck"][:, player] = neck
    return c


def clear_pitch(m: Match, keep=()):
    """Moves every player except `keep` to a row along one touch line, out of the way."""
    for i in range(22):
        if i not in keep:
            m.place_player(i, -50 + 4.5 * i, 37.0)


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
