"""The schedule: a generator of pairing records, and the runs (a pairing x a repeat) they become.

A round robin uses the circle method (Berger tables): one team stays put while the others rotate, so
each round every team plays once (one sits out when the count is odd); home and away alternate so that
within a cycle no team is at home more than once more than away (exactly as often, for an odd count).
With ``sides: both`` a second cycle plays every pairing again with the sides swapped. Explicit pairs
are played as written (and swapped too with ``sides: both``). Every pairing is repeated ``repeats``
times; each (pairing, repeat) is a *run*: training games then evaluation games, one continuous run for
the learners in it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator, Sequence



@dataclass(frozen=True)
class Pairings:
    """A league's pairings, as its file gives them (tpot.league.config validates them)."""

    mode: str                                  # "round_robin" or "pairs"
    teams: tuple[str, ...] = ()                # round_robin: the teams, in order
    pairs: tuple[tuple[str, str], ...] = ()    # pairs: (home, away)
    sides: str = "both"                        # "both": each pairing also with sides swapped; "one"


@dataclass(frozen=True)
class Pairing:
    index: int       # 0, 1, ... in schedule order
    round: int       # the round of the round robin (pairs: the pair's index); with sides both, cycle 2 follows
    home: str
    away: str


@dataclass(frozen=True)
class Run:
    index: int       # 0, 1, ...: run r is pairing (r mod P) in repeat (r div P)
    pairing: int
    repeat: int
    home: str
    away: str

    @property
    def id(self) -> str:
        return f"r{self.index:03d}"

    @property
    def slug(self) -> str:
        """A folder name for the run's files: r003-home-vs-away."""
        return f"{self.id}-{self.home}-vs-{self.away}"


def round_robin(teams: Sequence[str]) -> Iterator[tuple[int, str, str]]:
    """(round, home, away) for one cycle of a round robin by the circle method."""
    # An odd count gets a bye in the fixed slot: whoever meets it sits the round out.
    ring = ([None] if len(teams) % 2 else []) + list(teams)
    n = len(ring)
    for rnd in range(n - 1):
        for i in range(n // 2):
            a, b = ring[i], ring[n - 1 - i]
            if a is None or b is None:
                continue
            # The fixed team alternates sides by round; the others by round and board.
            if (i == 0 and rnd % 2 == 1) or (i > 0 and i % 2 == 1):
                a, b = b, a
            yield rnd, a, b
        ring = [ring[0], ring[-1]] + ring[1:-1]


def pairings(spec: Pairings) -> Iterator[Pairing]:
    """The pairing records of a league, in order."""
    if spec.mode == "round_robin":
        first = list(round_robin(spec.teams))
        n_rounds = max((r for r, _, _ in first), default=-1) + 1
    else:
        first = [(i, h, a) for i, (h, a) in enumerate(spec.pairs)]
        n_rounds = len(first)
    cycles = [first]
    if spec.sides == "both":
        cycles.append([(r + n_rounds, a, h) for r, h, a in first])
    k = 0
    for cycle in cycles:
        for rnd, home, away in cycle:
            yield Pairing(k, rnd, home, away)
            k += 1


def runs(league) -> Iterator[Run]:
    """The runs of a league (a tpot.league.config.League): every pairing, repeat after repeat."""
    plist = list(pairings(league.pairings))
    for rep in range(league.repeats):
        for p in plist:
            yield Run(rep * len(plist) + p.index, p.index, rep, p.home, p.away)
