"""Standings per phase: W-D-L, goals, points, and Elo with its 95 % error margin (cutechess's formulas, with
BayesElo's prior of two virtual draws, so that every record gets a finite rating and margin).

For a team with W wins, D draws and L losses in N = W + D + L games:

- points = 3 W + D;
- score s = (W + D/2) / N, its games' mean score against the opponents it met;
- the prior: two virtual draws against the same opponents, as BayesElo's default (``prior 2``), so the
  rated record is W, D + 2, L over M = N + 2 games, with score s' = (W + D/2 + 1) / M, which lies within
  [1/M, 1 - 1/M] whatever the record: a team that won every game is rated, not +inf;
- Elo = -400 log10(1/s' - 1): the rating difference to those opponents that would give s';
- the per-game score (1, 1/2, 0) of the M games has variance v = (W (1 - s')^2 + (D + 2) (1/2 - s')^2 +
  L s'^2) / M, so s' has standard error e = sqrt(v / M); the 95 % bounds s' +- z e (z = 1.959964) are
  kept within [1/M, 1 - 1/M], the scores M games with the prior can give, and the margin is
  (Elo(upper) - Elo(lower)) / 2 (0 when every game was drawn);
- LOS = (1 + erf((W - L) / sqrt(2 (W + L)))) / 2, the likelihood that the team is the stronger.

Each team's Elo is relative to its own opponents, as in cutechess: comparable across teams of a round
robin, not between teams that met different opponents.
"""

from __future__ import annotations

import csv
import io
import math
import statistics
from dataclasses import dataclass
from typing import Iterable

from .results import PHASE_ORDER

Z95 = statistics.NormalDist().inv_cdf(0.975)      # 1.959963984540054
POINTS_WIN, POINTS_DRAW = 3, 1
CSV_COLUMNS = ("phase", "rank", "team", "games", "wins", "draws", "losses", "goals_for", "goals_against", "goal_diff",
               "points", "score", "elo", "elo_margin", "los")


def elo_of(score: float) -> float:
    """The Elo difference that gives an expected score `score`."""
    if score <= 0.0:
        return -math.inf
    if score >= 1.0:
        return math.inf
    return -400.0 * math.log10(1.0 / score - 1.0) + 0.0     # + 0.0: an even score is 0, not -0


PRIOR_DRAWS = 2       # virtual draws added to every record (BayesElo's default prior)


def elo(wins: int, draws: int, losses: int) -> tuple[float, float]:
    """(Elo difference, its 95 % error margin) from a W-D-L record, both finite (see the module's docstring)."""
    n = wins + draws + losses
    if n == 0:
        return math.nan, math.nan
    m, d = n + PRIOR_DRAWS, draws + PRIOR_DRAWS
    s = (wins + 0.5 * d) / m
    var = (wins * (1.0 - s) ** 2 + d * (0.5 - s) ** 2 + losses * s ** 2) / m
    err = math.sqrt(var / m)
    floor = 0.5 * PRIOR_DRAWS / m                   # the lowest score M games with the prior can give
    hi, lo = min(s + Z95 * err, 1.0 - floor), max(s - Z95 * err, floor)
    return elo_of(s), (elo_of(hi) - elo_of(lo)) / 2.0


def los(wins: int, losses: int) -> float:
    """Likelihood of superiority: (1 + erf((W - L) / sqrt(2 (W + L)))) / 2; 0.5 with no decisive game."""
    if wins + losses == 0:
        return 0.5
    return 0.5 * (1.0 + math.erf((wins - losses) / math.sqrt(2.0 * (wins + losses))))


@dataclass
class Row:
    team: str
    games: int = 0
    wins: int = 0
    draws: int = 0
    losses: int = 0
    goals_for: int = 0
    goals_against: int = 0

    @property
    def goal_diff(self) -> int:
        return self.goals_for - self.goals_against

    @property
    def points(self) -> int:
        return POINTS_WIN * self.wins + POINTS_DRAW * self.draws

    @property
    def score(self) -> float:
        return (self.wins + 0.5 * self.draws) / self.games if self.games else math.nan

    @property
    def elo(self) -> tuple[float, float]:
        return elo(self.wins, self.draws, self.losses)

    @property
    def los(self) -> float:
        return los(self.wins, self.losses)

    def add(self, gf: int, ga: int) -> None:
        self.games += 1
        self.goals_for += gf
        self.goals_against += ga
        if gf > ga:
            self.wins += 1
        elif gf == ga:
            self.draws += 1
        else:
            self.losses += 1


def standings(records: Iterable[dict], phase: str) -> list[Row]:
    """The table of one phase, best first: by points, then goal difference, goals for, name, when every
    team played as many games; otherwise (e.g. one opponent of several learners) by score per game, then
    goal difference per game, goals for per game, name (see :func:`ranked_by_score`)."""
    rows: dict[str, Row] = {}
    for r in records:
        if r["phase"] != phase:
            continue
        h, a = r["home"], r["away"]
        rows.setdefault(h, Row(h)).add(r["home_goals"], r["away_goals"])
        rows.setdefault(a, Row(a)).add(r["away_goals"], r["home_goals"])
    if ranked_by_score(rows.values()):
        return sorted(rows.values(), key=lambda x: (-x.score, -x.goal_diff / x.games, -x.goals_for / x.games, x.team))
    return sorted(rows.values(), key=lambda x: (-x.points, -x.goal_diff, -x.goals_for, x.team))


def ranked_by_score(rows: Iterable[Row]) -> bool:
    """Whether a table ranks by score per game: its teams played different numbers of games, so points
    (which grow with games played) would favour the team that played most."""
    return len({r.games for r in rows}) > 1


RANKING_NOTE = "ranked by score per game (W + D/2) / games: the teams played different numbers of games"


def phases_played(records: Iterable[dict]) -> list[str]:
    seen = {r["phase"] for r in records}
    return [p for p in PHASE_ORDER if p in seen]


def _fmt(x: float, digits: int) -> str:
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}f}"


def to_csv(records: list[dict]) -> str:
    """standings.csv: one row per phase and team (CSV_COLUMNS)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for phase in phases_played(records):
        for rank, row in enumerate(standings(records, phase), 1):
            e, m = row.elo
            w.writerow([phase, rank, row.team, row.games, row.wins, row.draws, row.losses, row.goals_for,
                        row.goals_against, row.goal_diff, row.points, _fmt(row.score, 4), _fmt(e, 1), _fmt(m, 1),
                        _fmt(row.los, 4)])
    return buf.getvalue()


def format_standings(records: list[dict], phase: str) -> str:
    """The printed table of one phase."""
    rows = standings(records, phase)
    width = max([4] + [len(r.team) for r in rows])
    lines = [f"{phase} standings" + (f" ({RANKING_NOTE})" if ranked_by_score(rows) else ""),
             f"  {'#':>2}  {'team':<{width}}  {'games':>5}  {'W':>4} {'D':>4} {'L':>4}  {'GF':>5} {'GA':>5}  "
             f"{'pts':>5}  {'score':>5}  {'Elo':>6} {'± 95%':>7}"]
    for rank, r in enumerate(rows, 1):
        e, m = r.elo
        elo_s = _fmt(e, 0) if math.isinf(e) else f"{e:+.0f}"
        lines.append(f"  {rank:>2}  {r.team:<{width}}  {r.games:>5}  {r.wins:>4} {r.draws:>4} {r.losses:>4}  "
                     f"{r.goals_for:>5} {r.goals_against:>5}  {r.points:>5}  {r.score:5.3f}  {elo_s:>6} "
                     f"{'± ' + _fmt(m, 0):>7}")
    return "\n".join(lines)


def run_scores(records: list[dict]) -> list[dict]:
    """Each run's cumulative score per phase (the paper's "wins 172-113"), in run order."""
    out: dict = {}
    for r in records:
        key = (r["run"], r["phase"])
        s = out.setdefault(key, {"run": r["run"], "phase": r["phase"], "home": r["home"], "away": r["away"],
                                 "games": 0, "home_goals": 0, "away_goals": 0})
        s["games"] += 1
        s["home_goals"] += r["home_goals"]
        s["away_goals"] += r["away_goals"]
    return [out[k] for k in sorted(out, key=lambda k: (k[0], PHASE_ORDER[k[1]]))]


def format_run_scores(records: list[dict]) -> str:
    scores = run_scores(records)
    width = max([4] + [len(s["home"]) for s in scores])
    lines = ["runs (cumulative score)"]
    for s in scores:
        lines.append(f"  r{s['run']:03d}  {s['phase']:<10}  {s['games']:>4} games  {s['home']:>{width}} "
                     f"{s['home_goals']:>4} - {s['away_goals']:<4} {s['away']}")
    return "\n".join(lines)
