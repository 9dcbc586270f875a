"""Figures of a league's results folder: the paper's Fig. 2(a) and 2(b), and learning diagnostics.

    >>> from tpot.plots import LeagueResults, cumulative_goals_figure, scores_figure
    >>> res = LeagueResults.load("out/paper-fig2a")        # results.jsonl, manifest, the resolved league
    >>> cumulative_goals_figure(res).savefig("fig2a.png")

Everything is read through the league's public API (:func:`tpot.league.load_results`,
:func:`tpot.league.load_manifest`, :func:`tpot.league.load_league` on ``league.resolved.yaml``), so a
missing, foreign or unfinished folder fails with its :class:`tpot.league.ResultsError` message.

- **Fig. 2(a)** (:func:`cumulative_goals_figure`): per pairing, the cumulative goals of both teams over
  the training games of every repeat, the learners' exploration breakpoints (the games where their
  schedule changes slope, 40/80/120 in the paper) as dotted lines.
- **Fig. 2(b)** (:func:`scores_figure`): per pairing (a configuration), the cumulative score of both
  teams over the evaluation games: the mean over repeats, and the band from the lowest to the highest.
- **Learning** (:func:`q_figure`, :func:`actions_figure`): a learner's Q[P][a][e] after each game, per
  position and action (one line per action, one line style per feature value e, the values in W
  drawn solid); and per game how often each action was available (in B(s)), chosen and filtered out.
  :func:`action_summary` gives the paper's two numbers of section 4: the share of the forward actions
  chosen when available, and the share of action options the filter W removed.

Figures are plain ``matplotlib.figure.Figure`` objects (no pyplot state) of a fixed size in inches at
:data:`DPI`, so a saved PNG is exactly ``figure.get_size_inches() * DPI`` pixels.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from .league.config import load_league
from .league.results import ResultsError, load_manifest, load_results
from .league.yamlio import ConfigError
from .learner import PAPER_SCHEDULE
from .match import DEFAULT_TARGETS, make_params

__all__ = ["LeagueResults", "RunInfo", "cumulative_goals", "cumulative_goals_figure", "scores_figure", "q_figure",
           "actions_figure", "action_summary", "summary_line", "rate", "fig2b_figure", "fig2b_scores", "paper_figure",
           "game_length_text", "q_over_games", "learning_teams", "breakpoints", "save_figure", "DPI",
           "PANEL_IN"]

DPI = 100
PANEL_IN = (6.4, 4.0)            # inches per panel of Fig. 2(a)/(b)
COLUMNS = 3                      # panels per row
HOME_COLOR, AWAY_COLOR = "#1f5fbf", "#d62728"
RESOLVED_FILE = "league.resolved.yaml"


@dataclass
class RunInfo:
    """One run (a pairing x a repeat) and its games by phase, in game order."""

    run: int
    pairing: int
    repeat: int
    home: str
    away: str
    games: dict = field(default_factory=dict)     # phase -> [record, ...]


@dataclass
class LeagueResults:
    """A results folder as the plots read it: its games, manifest and league."""

    out: Path
    records: list
    manifest: dict
    league: object                                # tpot.league.League (league.resolved.yaml)

    @classmethod
    def load(cls, out_dir: str | os.PathLike, allow_partial: bool = False) -> "LeagueResults":
        out = Path(out_dir)
        records = load_results(out, allow_partial=allow_partial)     # ResultsError: missing / partial
        manifest = load_manifest(out)
        resolved = out / RESOLVED_FILE
        if not resolved.is_file():
            raise ResultsError(f"{out}: no {RESOLVED_FILE}: not a complete tpot-tournament results folder")
        try:
            league = load_league(resolved)
        except ConfigError as e:
            raise ResultsError(f"{resolved}: cannot be read back ({e})") from None
        if not records:
            raise ResultsError(f"{out}: holds no games yet")
        return cls(out, records, manifest, league)

    def runs(self) -> list[RunInfo]:
        by_run: dict[int, RunInfo] = {}
        for r in self.records:
            info = by_run.get(r["run"])
            if info is None:
                info = by_run[r["run"]] = RunInfo(r["run"], r["pairing"], r["repeat"], r["home"], r["away"])
            info.games.setdefault(r["phase"], []).append(r)
        for info in by_run.values():
            for games in info.games.values():
                games.sort(key=lambda r: r["game"])
        return [by_run[k] for k in sorted(by_run)]

    def pairings(self) -> list[list[RunInfo]]:
        """The runs grouped by pairing (a configuration), repeats in order."""
        groups: dict[int, list[RunInfo]] = {}
        for info in self.runs():
            groups.setdefault(info.pairing, []).append(info)
        return [sorted(groups[k], key=lambda i: i.repeat) for k in sorted(groups)]

    def spec(self, team: str):
        entry = self.league.teams.get(team)
        return None if entry is None else entry.spec

    def game_minutes(self) -> float:
        """Simulated minutes per game (10 in the paper)."""
        lg = self.league
        cycle_ms = make_params(lg.preset, lg.params_overrides()).cycle_ms
        return lg.game_cycles * cycle_ms / 60000.0


def breakpoints(spec) -> list[tuple[float, float]]:
    """The (game, value) points after the first of a learner's exploration schedule ([] if it has none)."""
    sched = getattr(spec, "schedule", None)
    if not sched:
        return []
    return [(float(g), float(v)) for g, v in list(sched)[1:]]


def cumulative_goals(games: list[dict]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(games played 0..n, home's cumulative goals, away's), each of length n + 1, starting at 0."""
    home = np.concatenate([[0], np.cumsum([g["home_goals"] for g in games])])
    away = np.concatenate([[0], np.cumsum([g["away_goals"] for g in games])])
    return np.arange(len(games) + 1), home, away


def _figure(width_in: float, height_in: float, rows: int, top_in: float) -> Figure:
    """A figure with fixed margins in inches (a layout engine would redo its sums at every save)."""
    fig = Figure(figsize=(width_in, height_in), dpi=DPI)
    fig.subplots_adjust(left=0.75 / width_in, right=1 - 0.25 / width_in, bottom=0.55 / height_in,
                        top=1 - top_in / height_in, wspace=0.28, hspace=0.5 if rows > 1 else 0.2)
    return fig


def _goals(x: float) -> str:
    """A (mean) number of goals: whole numbers as such, else one decimal."""
    return f"{x:g}" if float(x).is_integer() else f"{x:.1f}"


def _whole_ticks(ax) -> None:
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))


def _grid(n_panels: int, panel_in=PANEL_IN) -> tuple[Figure, list]:
    cols = min(n_panels, COLUMNS)
    rows = math.ceil(n_panels / cols)
    fig = _figure(panel_in[0] * cols, panel_in[1] * rows, rows, top_in=0.95)
    axes = [fig.add_subplot(rows, cols, k + 1) for k in range(n_panels)]
    return fig, axes


def game_length_text(minutes: float) -> str:
    """A game's simulated length for a label: "10-minute", "200-second", "3.3-minute"."""
    if abs(minutes - round(minutes)) < 1e-9:
        return f"{round(minutes)}-minute"
    seconds = minutes * 60.0
    if abs(seconds - round(seconds)) < 1e-6 and minutes < 10:
        return f"{round(seconds)}-second"
    return f"{minutes:.1f}-minute"


def _games_label(res: LeagueResults) -> str:
    minutes = res.game_minutes()
    return "10-minute games played" if abs(minutes - 10) < 1e-9 else \
        f"games played ({game_length_text(minutes)} games)"


def paper_figure(res: LeagueResults) -> str | None:
    """"fig2a" / "fig2b" when the league says (its paper_figure key) that it is that figure of the paper."""
    return getattr(res.league, "paper_figure", None)


def rate(num: float, den: float, digits: int = 1) -> str:
    """A share with what it is made of: "6437/9967 = 64.6 %" ("0/0: none" without a denominator)."""
    num, den = int(num), int(den)
    if den <= 0:
        return f"{num}/{den}: none"
    return f"{num}/{den} = {100.0 * num / den:.{digits}f} %"


def cumulative_goals_figure(res: LeagueResults, phase: str = "training") -> Figure:
    """Fig. 2(a): one panel per pairing; per repeat, two lines (home's and away's cumulative goals over
    the phase's games); the learners' exploration breakpoints as dotted vertical lines. Lines carry
    labels ``"<team> r<run>"`` and breakpoints ``"breakpoint <team> <game>"`` (gid) for tests and tools."""
    groups = [g for g in res.pairings() if any(phase in i.games for i in g)]
    if not groups:
        raise ResultsError(f"{res.out}: no {phase} games")
    fig, axes = _grid(len(groups))
    for ax, runs in zip(axes, groups):
        alpha = 1.0 if len(runs) == 1 else 0.55
        n_max = 0
        for info in runs:
            x, home, away = cumulative_goals(info.games.get(phase, []))
            n_max = max(n_max, x[-1])
            ax.plot(x, home, color=HOME_COLOR, alpha=alpha, lw=1.6, label=f"{info.home} r{info.run:03d}")
            ax.plot(x, away, color=AWAY_COLOR, alpha=alpha, lw=1.6, ls="--", label=f"{info.away} r{info.run:03d}")
        info = runs[0]
        if paper_figure(res) == "fig2a":
            _mark_paper_breakpoints(ax, n_max)
        else:
            _mark_breakpoints(ax, res, (info.home, info.away), n_max)
        totals = np.array([[sum(g["home_goals"] for g in i.games.get(phase, [])),
                            sum(g["away_goals"] for g in i.games.get(phase, []))] for i in runs])
        score = (f"{totals[0, 0]}-{totals[0, 1]}" if len(runs) == 1 else
                 f"mean {_goals(totals[:, 0].mean())}-{_goals(totals[:, 1].mean())} over {len(runs)} repeats")
        ax.set_title(f"{info.home} vs {info.away}: {score}")
        ax.set_xlabel(_games_label(res))
        ax.set_ylabel("cumulative goals")
        ax.set_xlim(0, max(n_max, 1))
        ax.set_ylim(0, max(ax.get_ylim()[1], 1.0))     # no goals yet: 0..1, not 0..0.05
        _whole_ticks(ax)
        ax.grid(alpha=0.3)
        ax.legend(ax.lines[:2], [f"{info.home} (home)", f"{info.away} (away)"], loc="upper left", fontsize=9)
    label = " (the paper's Fig. 2(a); dotted: its exploration breakpoints)" if paper_figure(res) == "fig2a" else ""
    fig.suptitle(f"{res.league.name}: cumulative goals over the {phase} games{label}")
    return fig


def _mark_paper_breakpoints(ax, n_max: int) -> None:
    """The paper's schedule (1 -> .5 at game 40 -> .1 at 80 -> .01 at 120), as Fig. 2(a) describes it."""
    ticks, labels = [], []
    for game, value in PAPER_SCHEDULE[1:]:
        if 0 < game <= n_max:
            line = ax.axvline(game, color="0.35", ls=":", lw=1.2)
            line.set_gid(f"breakpoint paper {game:g}")
            ticks.append(game)
            labels.append(f"ε={value:g}")
    if ticks:
        top = ax.secondary_xaxis("top")
        top.set_xticks(ticks, labels=labels)
        top.tick_params(labelsize=8, length=3)


def _mark_breakpoints(ax, res: LeagueResults, teams, n_max: int) -> None:
    """Dotted lines at the learners' breakpoints; the value reached there as a tick label on top."""
    ticks, labels, colors = [], [], []
    for team, color in zip(teams, (HOME_COLOR, AWAY_COLOR)):
        spec = res.spec(team)
        symbol = "T" if getattr(spec, "exploration", "epsilon") == "boltzmann" else "ε"   # temperature or P(random)
        for game, value in breakpoints(spec):
            if 0 < game <= n_max:
                line = ax.axvline(game, color=color, ls=":", lw=1.2, alpha=0.9)
                line.set_gid(f"breakpoint {team} {game:g}")
                ticks.append(game)
                labels.append(f"{symbol}={value:g}")
                colors.append(color)
    if ticks:
        top = ax.secondary_xaxis("top")
        top.set_xticks(ticks, labels=labels)
        top.tick_params(labelsize=8, length=3)
        for label, color in zip(top.get_xticklabels(), colors):
            label.set_color(color)


def scores_figure(res: LeagueResults, phase: str = "evaluation") -> Figure:
    """Fig. 2(b): one panel per pairing (configuration): both teams' cumulative score over the phase's
    games, the mean over repeats as a line and the range (lowest to highest repeat) as a band. The mean
    lines are labelled ``"<team> mean"``; the title gives the mean final score."""
    groups = [g for g in res.pairings() if any(phase in i.games for i in g)]
    if not groups:
        raise ResultsError(f"{res.out}: no {phase} games (the league has no {phase} phase, or it has not "
                           f"reached it)")
    fig, axes = _grid(len(groups))
    for k, (ax, runs) in enumerate(zip(axes, groups)):
        n = min(len(i.games.get(phase, [])) for i in runs)
        series = [cumulative_goals(i.games.get(phase, [])[:n]) for i in runs]
        x = np.arange(n + 1)
        info = runs[0]
        for side, (team, color) in enumerate(((info.home, HOME_COLOR), (info.away, AWAY_COLOR))):
            ys = np.array([s[1 + side] for s in series], float)
            mean = ys.mean(axis=0)
            ax.plot(x, mean, color=color, lw=2, ls="-" if side == 0 else "--", label=f"{team} mean")
            if len(runs) > 1:
                ax.fill_between(x, ys.min(axis=0), ys.max(axis=0), color=color, alpha=0.2, lw=0,
                                label=f"{team} min-max")
        final = np.array([[s[1][-1], s[2][-1]] for s in series], float)
        # the title's numbers are goals summed over the phase's games (and a mean over repeats), not a game's score
        spread = f"\ngoals in {n} {phase} games" + ("" if len(runs) == 1 else (
            f", mean over {len(runs)} repeats (ranges {final[:, 0].min():g} to {final[:, 0].max():g} / "
            f"{final[:, 1].min():g} to {final[:, 1].max():g})"))
        panel = f"(b.{k + 1}) " if paper_figure(res) == "fig2b" else ""
        ax.set_title(f"{panel}{info.home} {_goals(final[:, 0].mean())} - {_goals(final[:, 1].mean())} "
                     f"{info.away}{spread}", fontsize=9)
        ax.set_xlabel(f"{phase} games played")
        ax.set_ylabel("cumulative goals")
        ax.set_xlim(0, max(n, 1))
        ax.set_ylim(0, max(ax.get_ylim()[1], 1.0))     # no goals yet: 0..1, not 0..0.05
        _whole_ticks(ax)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=9)
    label = " (the paper's Fig. 2(b) configurations)" if paper_figure(res) == "fig2b" else ""
    fig.suptitle(f"{res.league.name}: cumulative scores over the {phase} games{label}")
    return fig


# The paper's Fig. 2(b): the learner's and the switching team's goals over the 40 test games, where the
# text gives them (section 4), and what it says of the others.
PAPER_FIG2B = (
    ("b.1", "|U| = 1", (127, 139), "loses 139-127"),
    ("b.2", "e = DT, |W| = 1", (172, 113), "wins 172-113"),
    ("b.3", "e = DT, W = U", None, "between (b.1) and (b.2)"),
    ("b.4", "e = rand, |W| = 2", None, "noticeably worse than DT"),
    ("b.5", "e = heur", None, "worse than DT"),
)


def fig2b_scores(res: LeagueResults, phase: str = "evaluation") -> list[dict]:
    """Per pairing of a Fig. 2(b) league, (b.1) to (b.5) in its order: the final scores of every repeat
    over the phase ("for", "against": arrays over repeats), the number of games, and the paper's entry."""
    out = []
    for k, runs in enumerate(res.pairings()):
        n = min(len(i.games.get(phase, [])) for i in runs)
        scores = np.array([[sum(g["home_goals"] for g in i.games.get(phase, [])[:n]),
                            sum(g["away_goals"] for g in i.games.get(phase, [])[:n])] for i in runs], float)
        out.append({"panel": PAPER_FIG2B[k] if k < len(PAPER_FIG2B) else (f"b.{k + 1}", "", None, ""),
                    "home": runs[0].home, "away": runs[0].away, "games": n, "repeats": len(runs),
                    "for": scores[:, 0], "against": scores[:, 1]})
    return out


PAPER_TEST_GAMES = 40          # Fig. 2(b)'s scores are over 40 test games after 160 of training


def fig2b_figure(res: LeagueResults, phase: str = "evaluation") -> Figure:
    """Fig. 2(b) as the paper drew it: per configuration, grouped bars of the learner's and the opponent's
    goals over the test games, ours (the mean over repeats; whiskers from the lowest to the highest
    repeat, a dot per repeat) beside the paper's (hatched) where its text gives them. With other than
    the paper's 40 test games both are drawn per test game (the paper's totals / 40), so that the bars
    compare. Bars carry gids ``"ours for b.1"``, ``"paper against b.2"``, ..."""
    rows = fig2b_scores(res, phase)
    if not rows or not rows[0]["games"]:
        raise ResultsError(f"{res.out}: no {phase} games (the league has not reached its test games)")
    n = rows[0]["games"]
    per_game = any(r["games"] != PAPER_TEST_GAMES for r in rows)
    fig = _figure(12.8, 5.0, 1, top_in=0.95)
    ax = fig.add_subplot(1, 1, 1)
    width = 0.2
    for k, row in enumerate(rows):
        label, config, paper, text = row["panel"]
        top = 0.0
        for j, (side, color) in enumerate((("for", HOME_COLOR), ("against", AWAY_COLOR))):
            vals = row[side] / row["games"] if per_game else row[side]
            top = max(top, float(vals.max()))
            who = "learner" if j == 0 else "opponent"
            x = k + (2 * j - 1.5) * width
            bar = ax.bar(x, vals.mean(), width, color=color, alpha=0.85, label=None if k else f"ours: {who}")[0]
            bar.set_gid(f"ours {side} {label}")
            if len(vals) > 1:
                ax.errorbar(x, vals.mean(), yerr=[[vals.mean() - vals.min()], [vals.max() - vals.mean()]],
                            color="0.15", capsize=3, lw=1)
                ax.plot(np.full(len(vals), x), vals, "o", ms=3, color="0.15", alpha=0.6)
            ax.annotate(f"{vals.mean():.2f}" if per_game else _goals(vals.mean()), (x, vals.max()), ha="center",
                        va="bottom", fontsize=8, xytext=(0, 2), textcoords="offset points")
            if paper is not None:
                xp = k + (2 * j - 0.5) * width
                value = paper[j] / PAPER_TEST_GAMES if per_game else paper[j]
                pb = ax.bar(xp, value, width, color="white", edgecolor=color, hatch="///", lw=1.2,
                            label=None if k else f"paper: {who}")[0]
                pb.set_gid(f"paper {side} {label}")
                ax.annotate(f"{value:.2f}" if per_game else f"{paper[j]}", (xp, value), ha="center", va="bottom",
                            fontsize=8, xytext=(0, 2), textcoords="offset points")
        if paper is None:
            ax.annotate(f"paper: {text}\n(no score given)", (k, top), xytext=(0, 16), textcoords="offset points",
                        ha="center", va="bottom", fontsize=7.5, color="0.35")
    ax.set_xticks(range(len(rows)), [f"({r['panel'][0]}) {r['panel'][1]}\n{r['home']}" for r in rows], fontsize=9)
    ax.set_ylabel(f"goals per {phase} game" if per_game else f"goals over the {n} {phase} games")
    ax.set_ylim(0, max(ax.get_ylim()[1], 1.0) * 1.1)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, ncol=2)
    reps = rows[0]["repeats"]
    spread = f"the mean of {reps} runs, whiskers from the lowest to the highest" if reps > 1 else "one run"
    unit = (f"per test game: ours over {n} games, the paper's 40-game totals / 40" if per_game else
            f"over the {n} test games")
    fig.suptitle(f"{res.league.name}: Fig. 2(b) as the paper drew it, against {rows[0]['away']}: goals {unit}\n"
                 f"ours: {spread}; hatched: the paper's (section 4 gives (b.1) and (b.2))", fontsize=10)
    return fig


# ---- learning diagnostics --------------------------------------------------------------------------

def _side(info: RunInfo, team: str) -> str:
    if team == info.home:
        return "home"
    if team == info.away:
        return "away"
    raise ValueError(f"team {team!r} does not play in run {info.run} ({info.home} vs {info.away})")


def _ordered_games(info: RunInfo) -> list[tuple[str, dict]]:
    order = {"training": 0, "evaluation": 1}
    return [(p, g) for p in sorted(info.games, key=lambda p: order.get(p, 9)) for g in info.games[p]]


def q_over_games(info: RunInfo, team: str) -> np.ndarray:
    """Q[game][P][a][e] after each game of the run, training then evaluation (ValueError if the results
    hold no per-game tables for this team: a scripted team, or a league older than stats["q"])."""
    side = _side(info, team)
    qs = [g["stats"][side].get("q") for _, g in _ordered_games(info)]
    if not qs or any(q is None for q in qs):
        raise ValueError(f"run {info.run}: the results hold no per-game Q-table for {team}")
    return np.array(qs, float)


def _action_labels(spec, n_actions: int) -> list[str]:
    targets = getattr(spec, "targets", None)
    pts = np.asarray(targets if targets is not None else DEFAULT_TARGETS, float)
    if len(pts) != n_actions:
        return [f"a{k}" for k in range(n_actions)]
    return [f"a{k} ({x:g}, {y:g})" for k, (x, y) in enumerate(pts)]


def _learner_config(res: LeagueResults, team: str):
    spec = res.spec(team)
    make = getattr(spec, "learner_config", None)
    return spec, (make() if make is not None else None)


def _phase_boundaries(info: RunInfo, axes) -> None:
    n = len(info.games.get("training", []))
    if n and "evaluation" in info.games:
        for ax in axes:
            ax.axvspan(n + 0.5, n + len(info.games["evaluation"]) + 0.5, color="0.85", alpha=0.5, lw=0)


def q_figure(res: LeagueResults, info: RunInfo, team: str) -> Figure:
    """One panel per position P (11) and a legend panel: Q[P][a][e] after each game, a colour per action,
    a line style per feature value e (solid for the values in W, which the learner chooses by).
    Evaluation games are shaded (the table is frozen there). Line labels: ``"a<k> e=<u>"``."""
    q = q_over_games(info, team)
    n_games, n_pos, n_actions, n_values = q.shape
    spec, cfg = _learner_config(res, team)
    W = set(cfg.W) if cfg is not None else set(range(n_values))
    labels = _action_labels(spec, n_actions)
    cols = 4
    rows = math.ceil((n_pos + 1) / cols)
    fig = _figure(4.0 * cols, 2.8 * rows, rows, top_in=0.75)
    axes = [fig.add_subplot(rows, cols, k + 1) for k in range(n_pos)]
    x = np.arange(1, n_games + 1)
    colors = [f"C{k % 10}" for k in range(n_actions)]
    styles = ["-", "--", ":", "-."]
    for p, ax in enumerate(axes):
        for a in range(n_actions):
            for u in range(n_values):
                ls = "-" if u in W else styles[1 + u % 3]
                ax.plot(x, q[:, p, a, u], color=colors[a], ls=ls, lw=1.2 if u in W else 0.9,
                        label=f"a{a} e={u}")
        ax.set_title(f"position {p}" + (" (goalie)" if p == getattr(spec, "goalie", 0) else ""), fontsize=9)
        ax.axhline(0, color="0.5", lw=0.6)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=8)
    _phase_boundaries(info, axes)
    for ax in axes[-cols:]:
        ax.set_xlabel("games played", fontsize=9)
    legend_ax = fig.add_subplot(rows, cols, n_pos + 1)
    legend_ax.axis("off")
    handles = [legend_ax.plot([], [], color=colors[a], lw=2)[0] for a in range(n_actions)]
    names = list(labels)
    for u in range(n_values):
        handles.append(legend_ax.plot([], [], color="0.3", ls="-" if u in W else styles[1 + u % 3])[0])
        names.append(f"e = {u}" + (" (in W)" if u in W else " (filtered)"))
    legend_ax.legend(handles, names, loc="center", fontsize=8, title="action (target, team frame)")
    fig.suptitle(f"{team} in run r{info.run:03d} ({info.home} vs {info.away}): Q[position][action][e] after each "
                 f"game", fontsize=11)
    return fig


def _stat_series(info: RunInfo, team: str, key: str) -> np.ndarray:
    side = _side(info, team)
    rows = [g["stats"][side].get(key) for _, g in _ordered_games(info)]
    if not rows or any(r is None for r in rows):
        raise ValueError(f"run {info.run}: the results hold no per-game {key!r} counts for {team}")
    return np.array(rows, np.int64)


def action_summary(info: RunInfo, team: str, phase: str = "evaluation") -> dict:
    """The paper's checks of section 4 over one phase: the forward actions chosen from B(s) / the times
    they were in B(s) (after the filter), and the share of action options filtered out; also the
    decisions where all were filtered out, and the choices made then (``chosen_empty``: counted apart,
    never in the forward share, so no share exceeds 1). A folder written before ``chosen_empty``
    existed counted those choices in ``chosen``: its forward share is then unknown (nan) whenever some
    B(s) was empty, and ``forward_chosen`` is None."""
    side = _side(info, team)
    games = info.games.get(phase, [])
    if not games:
        raise ValueError(f"run {info.run} has no {phase} games")
    st = [g["stats"][side] for g in games]
    if any("available" not in s for s in st):
        raise ValueError(f"run {info.run}: the results hold no action counts for {team}")
    avail = np.sum([s["available"] for s in st], axis=0)
    chosen = np.sum([s["chosen"] for s in st], axis=0)
    filtered = np.sum([s["filtered"] for s in st], axis=0)
    all_filtered = int(sum(s["all_filtered"] for s in st))
    separate = all("chosen_empty" in s for s in st)
    empty = np.sum([s["chosen_empty"] for s in st], axis=0) if separate else np.zeros_like(chosen)
    fwd = list(st[0].get("forward_actions", [0, 1, 2]))
    decisions = int(sum(s["decisions"] for s in st))
    options = len(avail) * decisions                  # docs/league.md: sum(filtered) / (|A| decisions)
    known = separate or all_filtered == 0
    f_chosen, f_avail = int(chosen[fwd].sum()), int(avail[fwd].sum())
    return {"phase": phase, "games": len(games), "decisions": decisions,
            "reinforcements": int(sum(s.get("reinforcements", 0) for s in st)),
            "forward_actions": fwd, "forward_chosen": f_chosen if known else None,
            "forward_available": f_avail,
            "forward_share": f_chosen / f_avail if known and f_avail else float("nan"),
            "options": options, "filtered": int(filtered.sum()),
            "filtered_share": float(filtered.sum() / options) if options else float("nan"),
            "all_filtered": all_filtered,
            "all_filtered_share": all_filtered / decisions if decisions else float("nan"),
            "chosen_empty": int(empty.sum()) if separate else None,
            "chosen_empty_forward": int(empty[fwd].sum()) if separate else None}


def summary_line(s: dict) -> str:
    """action_summary as one line, every share with its numerator and denominator."""
    if s["forward_chosen"] is None:
        fwd = (f"forward actions chosen from B(s): unknown ({s['forward_available']} times available; this folder "
               f"counts the {s['all_filtered']} choices from an empty B(s) with them)")
    else:
        fwd = f"forward actions chosen {rate(s['forward_chosen'], s['forward_available'])} of the times available"
    empty = "" if not s["chosen_empty"] else \
        f" (then chosen from all: {s['chosen_empty_forward']} of {s['chosen_empty']} forward)"
    return (f"{fwd}; action options filtered {rate(s['filtered'], s['options'])}; all filtered in "
            f"{rate(s['all_filtered'], s['decisions'])} of the decisions{empty}")


def actions_figure(res: LeagueResults, info: RunInfo, team: str) -> Figure:
    """Three panels, per action and game: times available (in B(s)), chosen, and filtered out (e(s, a)
    not in W). Line labels: ``"<panel> a<k>"``; evaluation games shaded."""
    series = {k: _stat_series(info, team, k) for k in ("available", "chosen", "filtered")}
    n_games, n_actions = series["available"].shape
    try:
        empty = _stat_series(info, team, "chosen_empty")
    except ValueError:           # a folder written before the count existed
        empty = None
    spec, _ = _learner_config(res, team)
    labels = _action_labels(spec, n_actions)
    fig = _figure(15.0, 4.2, 1, top_in=0.85)
    axes = [fig.add_subplot(1, 3, k + 1) for k in range(3)]
    x = np.arange(1, n_games + 1)
    for ax, (name, s) in zip(axes, series.items()):
        for a in range(n_actions):
            ax.plot(x, s[:, a], color=f"C{a % 10}", lw=1.2, label=f"{name} a{a}")
        if name == "chosen" and empty is not None and empty.any():
            for a in range(n_actions):
                ax.plot(x, empty[:, a], color=f"C{a % 10}", lw=0.8, ls=":", label=f"chosen_empty a{a}")
            name = "chosen (dotted: from an empty B(s))"
        elif name == "chosen":
            name = "chosen from B(s)"
        ax.set_title(f"{name} per game", fontsize=10)
        ax.set_xlabel("games played")
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
    axes[0].set_ylabel("times (all positions)")
    _phase_boundaries(info, axes)
    axes[2].legend(axes[2].lines[:n_actions], labels, fontsize=8, loc="upper right")
    title = f"{team} in run r{info.run:03d} ({info.home} vs {info.away}): actions available, chosen, filtered"
    phase = "evaluation" if "evaluation" in info.games else "training"
    title += f"\n{phase}: {summary_line(action_summary(info, team, phase))}"
    fig.suptitle(title, fontsize=10)
    return fig


def learning_teams(info: RunInfo) -> list[str]:
    """The teams of a run whose statistics are a learner's (non-empty)."""
    out = []
    for team, side in ((info.home, "home"), (info.away, "away")):
        if info.games and all(g["stats"].get(side) for _, g in _ordered_games(info)):
            out.append(team)
    return out


def save_figure(fig: Figure, out_dir: str | os.PathLike, stem: str, formats=("png", "svg")) -> list[Path]:
    """Saves `fig` as out_dir/stem.<format> for each format; returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        path = out / f"{stem}.{fmt}"
        fig.savefig(path, format=fmt, dpi=DPI)
        paths.append(path)
    return paths
