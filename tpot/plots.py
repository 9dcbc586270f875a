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

from .league import ConfigError, ResultsError, load_league, load_manifest, load_results
from .match import DEFAULT_TARGETS, make_params

__all__ = ["LeagueResults", "RunInfo", "cumulative_goals", "cumulative_goals_figure", "scores_figure", "q_figure",
           "actions_figure", "action_summary", "q_over_games", "learning_teams", "breakpoints", "save_figure", "DPI",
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


def _games_label(res: LeagueResults) -> str:
    minutes = res.game_minutes()
    return "10-minute games played" if abs(minutes - 10) < 1e-9 else f"games played ({minutes:g}-minute games)"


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
    fig.suptitle(f"{res.league.name}: cumulative goals over the {phase} games (Fig. 2(a))")
    return fig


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
        spread = "" if len(runs) == 1 else (f" (mean of {len(runs)}; {final[:, 0].min():g}-{final[:, 0].max():g} / "
                                            f"{final[:, 1].min():g}-{final[:, 1].max():g})")
        ax.set_title(f"(b.{k + 1}) {info.home} {_goals(final[:, 0].mean())} - {_goals(final[:, 1].mean())} "
                     f"{info.away}{spread}", fontsize=10)
        ax.set_xlabel(f"{phase} games played")
        ax.set_ylabel("cumulative goals")
        ax.set_xlim(0, max(n, 1))
        ax.set_ylim(0, max(ax.get_ylim()[1], 1.0))     # no goals yet: 0..1, not 0..0.05
        _whole_ticks(ax)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=9)
    fig.suptitle(f"{res.league.name}: cumulative scores over the {phase} games (Fig. 2(b))")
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
    """The paper's checks of section 4 over one phase: forward actions chosen / available (after the
    filter), and the share of action options filtered out; also the decisions where all were."""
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
    fwd = list(st[0].get("forward_actions", [0, 1, 2]))
    decisions = int(sum(s["decisions"] for s in st))
    options = len(avail) * decisions                  # docs/league.md: sum(filtered) / (|A| decisions)
    return {"phase": phase, "games": len(games), "decisions": decisions,
            "forward_actions": fwd, "forward_chosen": int(chosen[fwd].sum()),
            "forward_available": int(avail[fwd].sum()),
            "forward_share": float(chosen[fwd].sum() / avail[fwd].sum()) if avail[fwd].sum() else float("nan"),
            "options": options, "filtered": int(filtered.sum()),
            "filtered_share": float(filtered.sum() / options) if options else float("nan"),
            "all_filtered": int(sum(s["all_filtered"] for s in st))}


def actions_figure(res: LeagueResults, info: RunInfo, team: str) -> Figure:
    """Three panels, per action and game: times available (in B(s)), chosen, and filtered out (e(s, a)
    not in W). Line labels: ``"<panel> a<k>"``; evaluation games shaded."""
    series = {k: _stat_series(info, team, k) for k in ("available", "chosen", "filtered")}
    n_games, n_actions = series["available"].shape
    spec, _ = _learner_config(res, team)
    labels = _action_labels(spec, n_actions)
    fig = _figure(15.0, 4.2, 1, top_in=0.85)
    axes = [fig.add_subplot(1, 3, k + 1) for k in range(3)]
    x = np.arange(1, n_games + 1)
    for ax, (name, s) in zip(axes, series.items()):
        for a in range(n_actions):
            ax.plot(x, s[:, a], color=f"C{a % 10}", lw=1.2, label=f"{name} a{a}")
        ax.set_title(f"{name} per game", fontsize=10)
        ax.set_xlabel("games played")
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
    axes[0].set_ylabel("times (all positions)")
    _phase_boundaries(info, axes)
    axes[2].legend(axes[2].lines[:n_actions], labels, fontsize=8, loc="upper right")
    title = f"{team} in run r{info.run:03d} ({info.home} vs {info.away}): actions available, chosen, filtered"
    phase = "evaluation" if "evaluation" in info.games else "training"
    s = action_summary(info, team, phase)
    if s["forward_available"]:
        title += (f"\n{phase}: forward actions chosen {s['forward_chosen']}/{s['forward_available']} = "
                  f"{100 * s['forward_share']:.1f}% of the times available; {100 * s['filtered_share']:.1f}% of "
                  f"action options filtered; all filtered in {s['all_filtered']} of {s['decisions']} decisions")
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
