"""Seeds: one per league, split with numpy's SeedSequence, so that no result depends on which worker
plays a run, how many run at once, or whether the league was resumed.

The league seed s is the root of a spawn tree, SeedSequence(s).spawn(...) written out by key:

    (run,)                     a run: pairing x repeat, numbered as in tpot.league.schedule.runs
    (run, 0, side)             the team on that side (0 home, 1 away): spec.runtime(seed)
    (run, 1, game)             a training game (its index within the run's training phase)
    (run, 2, game)             an evaluation game

Each leaf gives one 32-bit integer (``generate_state(1)``), the seed handed to the team or the game.
"""

from __future__ import annotations

import numpy as np
from numpy.random import SeedSequence   # loaded with this module (numpy loads it lazily), so that the league's
                                        # process has it before it forks its workers: ~5 ms less for each

PHASE_CODES = {"training": 1, "evaluation": 2}


def _draw(league_seed: int, key: tuple[int, ...]) -> int:
    return int(SeedSequence(int(league_seed), spawn_key=key).generate_state(1, np.uint32)[0])


def runtime_seed(league_seed: int, run: int, side: int) -> int:
    """The seed of the team on `side` (0 home, 1 away) of a run."""
    return _draw(league_seed, (int(run), 0, int(side)))


def game_seed(league_seed: int, run: int, phase: str, game: int) -> int:
    """The seed of game `game` (0-based within its phase) of a run's phase."""
    return _draw(league_seed, (int(run), PHASE_CODES[phase], int(game)))
