"""A league's report page: ``DIR/report.html``, one page to look at before reading anything else.

    >>> from tpot.report import write_report
    >>> write_report("out/quickstart")                 # -> out/quickstart/report.html (and report/*.png)

``tpot-tournament`` writes it when a league ends (also after ``--resume``); ``python tools/report.py DIR``
rewrites it, also while the league runs (then it says "partial" and shows the games so far). The page
reads nothing from the network and works from ``file://``: its figures are PNG files in ``DIR/report/``,
the recorded games are HTML players in ``DIR/report/replays/`` (:func:`tpot.replay_view.write_html`),
and every link is relative. Sections:

- **standings** per phase (:mod:`tpot.league.standings`: W-D-L, goals, points, score, Elo with its 95 %
  margin, LOS), ranked by score per game when the teams played different numbers of games;
- **cross-table** per phase: each team's W-D-L and goals against each other team;
- **pairings**: per pairing and phase, every repeat's cumulative score, their mean and spread, and the
  figures (cumulative goals over the training games, cumulative scores over the evaluation games; for
  a league marked ``paper_figure``, the paper's Fig. 2(a) or Fig. 2(b) as the paper drew it);
- **learning**: per learning team and phase, the paper's statistics of section 4 (reinforcements per
  player and game, forward actions chosen when available, options filtered, empty B(s)), each as
  numerator / denominator; for its first run (:data:`MAX_RUN_FIGURES`), its Q-values over games and its
  actions available, chosen and filtered;
- **replays**, the **league as resolved** (``league.resolved.yaml``) and the **manifest**'s sessions.

Numbers come from ``results.jsonl`` through :mod:`tpot.league`'s reading API; table cells carry
``data-*`` attributes (team, opponent, phase, run) so that a test can check them against the journal.
"""

from __future__ import annotations

import html
import math
import os
import statistics
from pathlib import Path

from .league.replays import list_recordings
from .league.results import load_failures, load_manifest, load_results, resume_command, write_atomic
from .league.standings import RANKING_NOTE, ranked_by_score, run_scores, standings
from .plots import (LeagueResults, action_summary, actions_figure, cumulative_goals_figure, fig2b_figure,
                    fig2b_scores, game_length_text, learning_teams, paper_figure, q_figure, rate, scores_figure)
from .replay import Replay
from .replay_view import write_html

__all__ = ["write_report", "REPORT_FILE", "ASSETS_DIR", "MAX_RUN_FIGURES"]

REPORT_FILE = "report.html"
ASSETS_DIR = "report"               # the figures and replay pages, beside report.html
MAX_RUN_FIGURES = 1                 # Q and action figures per team: its first run (tools/plot_learning.py: all)
N_PLAYERS = 11

_CSS = """
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;color:#1d2330;background:#f6f7f9}
header,main{max-width:1240px;margin:0 auto;padding:0 20px}
header{padding-top:18px}
h1{font-size:22px;margin:0 0 4px}
h2{font-size:18px;margin:28px 0 8px;border-bottom:1px solid #d5d9e0;padding-bottom:4px}
h3{font-size:15px;margin:18px 0 6px}
nav a{margin-right:14px}
a{color:#1f5fbf}
.meta{color:#555;margin:2px 0}
.banner{background:#fff4d6;border:1px solid #e0b84c;padding:8px 12px;margin:10px 0;border-radius:4px}
.warn{background:#fde2e1;border:1px solid #d9534f;padding:8px 12px;margin:10px 0;border-radius:4px}
.scroll{overflow-x:auto}
table{border-collapse:collapse;margin:6px 0 12px;background:#fff}
th,td{border:1px solid #dde1e7;padding:3px 6px;text-align:right;white-space:nowrap}
th{white-space:normal;vertical-align:bottom}
th{background:#eef1f5}
td.name,th.name{text-align:left}
tr:nth-child(even) td{background:#fafbfc}
td.self{background:#e9ecf1 !important}
.note{color:#555;font-size:13px}
figure{margin:8px 0 16px}
figure img{max-width:100%;height:auto;border:1px solid #dde1e7;background:#fff}
figcaption{color:#555;font-size:13px}
pre{background:#fff;border:1px solid #dde1e7;padding:8px;overflow:auto;max-height:420px;font-size:12px}
"""

# Counts the figures that did not load (a moved or deleted file) and says so at the top of the page.
_SCRIPT = """
window.addEventListener("load", function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  document.body.setAttribute("data-images", ok + "/" + imgs.length);
  if (ok < imgs.length) {
    var w = document.getElementById("missing");
    w.textContent = (imgs.length - ok) + " of " + imgs.length + " figures did not load: rewrite the page with " +
      "python tools/report.py on this folder";
    w.hidden = false;
  }
});
"""


def _e(x) -> str:
    return html.escape(str(x), quote=True)


def _num(x: float, digits: int = 1) -> str:
    if isinstance(x, float) and math.isnan(x):
        return "nan"
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}f}"


def _mean_sd(values) -> str:
    values = [float(v) for v in values]
    if len(values) == 1:
        return f"{values[0]:g}"
    return f"{statistics.fmean(values):.1f} ± {statistics.stdev(values):.1f}"


def _table(head: list[str], rows: list[str], cls: str = "") -> str:
    ths = "".join(f'<th class="name">{h}</th>' if i == 0 or h in ("team", "run", "pairing") else f"<th>{h}</th>"
                  for i, h in enumerate(head))
    return (f'<div class="scroll"><table class="{cls}"><thead><tr>{ths}</tr></thead><tbody>{"".join(rows)}</tbody>'
            f'</table></div>')


# ---- sections --------------------------------------------------------------------------------------

def _standings_section(records: list, phases: list[str]) -> str:
    parts = ['<h2 id="standings">Standings</h2>',
             '<p class="note">Score s = (W + D/2) / games; Elo = −400 log10(1/s − 1), the rating difference to the '
             'opponents the team met (not comparable between teams that met different opponents), with its 95 % '
             'margin; LOS the likelihood that the team is the stronger (docs/league.md).</p>']
    for phase in phases:
        rows = standings(records, phase)
        note = f" — {RANKING_NOTE}" if ranked_by_score(rows) else " — ranked by points (3 a win, 1 a draw)"
        parts.append(f'<h3>{_e(phase)}{_e(note)}</h3>')
        body = []
        for rank, r in enumerate(rows, 1):
            e, m = r.elo
            elo = _num(e, 0) if math.isinf(e) or math.isnan(e) else f"{e:+.0f}"
            score = f"{r.wins + r.draws / 2:g}/{r.games} = {r.score:.3f}"
            body.append(
                f'<tr data-phase="{_e(phase)}" data-team="{_e(r.team)}"><td>{rank}</td><td class="name">{_e(r.team)}'
                f'</td><td class="games">{r.games}</td><td class="w">{r.wins}</td><td class="d">{r.draws}</td>'
                f'<td class="l">{r.losses}</td><td class="gf">{r.goals_for}</td><td class="ga">{r.goals_against}</td>'
                f'<td>{r.goal_diff:+d}</td><td class="pts">{r.points}</td><td class="score">{score}</td>'
                f'<td class="elo">{elo} ± {_num(m, 0)}</td><td>{r.los:.3f}</td></tr>')
        parts.append(_table(["#", "team", "games", "W", "D", "L", "GF", "GA", "GD", "points", "score",
                             "Elo ± 95 %", "LOS"], body, "standings"))
    return "\n".join(parts)


def _cross_section(records: list, phases: list[str]) -> str:
    parts = ['<h2 id="cross-table">Cross-table</h2>',
             '<p class="note">Row team against column team, all their games of the phase (both sides): '
             'W-D-L, then goals for-against.</p>']
    for phase in phases:
        cells: dict = {}
        for r in records:
            if r["phase"] != phase:
                continue
            for me, other, gf, ga in ((r["home"], r["away"], r["home_goals"], r["away_goals"]),
                                      (r["away"], r["home"], r["away_goals"], r["home_goals"])):
                c = cells.setdefault((me, other), [0, 0, 0, 0, 0])
                c[0 if gf > ga else 1 if gf == ga else 2] += 1
                c[3] += gf
                c[4] += ga
        teams = [row.team for row in standings(records, phase)]
        body = []
        for a in teams:
            tds = []
            for b in teams:
                c = cells.get((a, b))
                if a == b:
                    tds.append('<td class="self"></td>')
                elif c is None:
                    tds.append("<td></td>")
                else:
                    tds.append(f'<td class="cell" data-team="{_e(a)}" data-opponent="{_e(b)}">{c[0]}-{c[1]}-{c[2]} '
                               f'({c[3]}-{c[4]})</td>')
            body.append(f'<tr><td class="name">{_e(a)}</td>{"".join(tds)}</tr>')
        parts.append(f"<h3>{_e(phase)}</h3>")
        parts.append(_table(["team"] + [_e(t) for t in teams], body, f"cross {_e(phase)}"))
    return "\n".join(parts)


def _figure(src: str, caption: str, alt: str) -> str:
    return f'<figure><img src="{_e(src)}" alt="{_e(alt)}"><figcaption>{caption}</figcaption></figure>'


def _pairings_section(res: LeagueResults, records: list, figures: dict) -> str:
    parts = ['<h2 id="pairings">Pairings: cumulative goals and scores</h2>']
    scores = run_scores(records)
    by_pairing: dict = {}
    for s in scores:
        pairing = next(r["pairing"] for r in records if r["run"] == s["run"])
        by_pairing.setdefault(pairing, []).append(s)
    body = []
    for pairing in sorted(by_pairing):
        rows = by_pairing[pairing]
        for phase in [p for p in ("training", "evaluation") if any(s["phase"] == p for s in rows)]:
            ps = [s for s in rows if s["phase"] == phase]
            per_run = ", ".join(f'<span data-run="{s["run"]}" data-phase="{_e(phase)}">{s["home_goals"]}-'
                                f'{s["away_goals"]}</span>' for s in ps)
            games = sorted({s["games"] for s in ps})
            body.append(f'<tr><td class="name">{pairing}</td><td class="name">{_e(ps[0]["home"])} vs '
                        f'{_e(ps[0]["away"])}</td><td class="name">{_e(phase)}</td><td>{len(ps)}</td>'
                        f'<td>{"/".join(map(str, games))}</td><td>{_mean_sd([s["home_goals"] for s in ps])} – '
                        f'{_mean_sd([s["away_goals"] for s in ps])}</td><td class="name">{per_run}</td></tr>')
    parts.append(_table(["pairing", "home vs away", "phase", "repeats", "games", "score: mean ± sd over repeats",
                         "per repeat (run order)"], body, "pairings"))
    fig = paper_figure(res)
    if "fig2b" in figures:
        parts.append(_figure(figures["fig2b"], _fig2b_caption(res), "Fig. 2(b) as the paper drew it"))
    if "cumulative-goals" in figures:
        what = ("the paper's Fig. 2(a): cumulative goals over the training games, with the paper's exploration "
                "breakpoints (ε = .5 at game 40, .1 at 80, .01 at 120)" if fig == "fig2a" else
                "cumulative goals over the training games, per pairing (home solid, away dashed, one line per "
                "repeat; dotted: the learners' exploration breakpoints)")
        parts.append(_figure(figures["cumulative-goals"], _e(what), "cumulative goals"))
    if "scores" in figures:
        parts.append(_figure(figures["scores"], "cumulative scores over the evaluation games, per pairing: the mean "
                                                "over repeats and the range from the lowest to the highest",
                             "cumulative scores"))
    return "\n".join(parts)


def _fig2b_caption(res: LeagueResults) -> str:
    rows = fig2b_scores(res)
    cells = []
    for r in rows:
        label, config, paper, text = r["panel"]
        ours = f"{_mean_sd(r['for'])} – {_mean_sd(r['against'])}"
        theirs = f"{paper[0]}-{paper[1]}" if paper else _e(text)
        cells.append(f"<tr><td class=\"name\">({label}) {_e(config)}</td><td class=\"name\">{_e(r['home'])}</td>"
                     f"<td>{r['games']}</td><td>{r['repeats']}</td><td>{ours}</td>"
                     f"<td class=\"name\">{theirs}</td></tr>")
    return ("Fig. 2(b) as the paper drew it: the goals of each configuration and of its opponent over the test "
            "games after training (paper: 40 games after 160), ours beside the paper's." +
            _table(["configuration", "team", "test games", "runs", "ours: mean ± sd", "paper (40 games)"], cells,
                   "fig2b"))


def _learning_section(res: LeagueResults, figures: dict) -> str:
    parts = ['<h2 id="learning">Learning</h2>',
             '<p class="note">Per learning team, summed over its runs: the paper\'s checks of section 4. '
             '“Forward” are the first three kick targets (the opponents\' goal and far corners); chosen counts '
             'only choices from B(s), the actions the filter W kept, so it never exceeds available; the '
             'choices made when the filter left nothing (an empty B(s)) are counted apart.</p>']
    runs = res.runs()
    teams: dict = {}
    for info in runs:
        for team in learning_teams(info):
            teams.setdefault(team, []).append(info)
    if not teams:
        parts.append("<p>No learning team in this league.</p>")
        return "\n".join(parts)
    body = []
    for team, infos in teams.items():
        for phase in ("training", "evaluation"):
            sums = _sum_summaries([action_summary(i, team, phase) for i in infos if phase in i.games])
            if sums is None:
                continue
            n = sums["games"]
            per = (f"{sums['reinforcements']}/({N_PLAYERS} × {n}) = {sums['reinforcements'] / (N_PLAYERS * n):.1f}"
                   if n else "—")
            fwd = rate(sums["forward_chosen"], sums["forward_available"]) if sums["forward_chosen"] is not None \
                else "unknown (an old folder: choices from an empty B(s) counted with them)"
            empty = "—" if sums["chosen_empty"] is None else \
                f"{sums['chosen_empty']} ({sums['chosen_empty_forward']})"
            body.append(f'<tr data-team="{_e(team)}" data-phase="{_e(phase)}"><td class="name">{_e(team)}</td>'
                        f'<td class="name">{_e(phase)}</td><td>{len([i for i in infos if phase in i.games])}</td>'
                        f'<td>{n}</td><td class="decisions">{sums["decisions"]}</td><td>{per}</td>'
                        f'<td class="forward">{fwd}</td><td class="filtered">{rate(sums["filtered"], sums["options"])}'
                        f'</td><td class="all-filtered">{rate(sums["all_filtered"], sums["decisions"])}</td>'
                        f'<td class="chosen-empty">{empty}</td></tr>')
    parts.append(_table(["team", "phase", "runs", "games", "decisions", "reinforcements per player per game",
                         "forward chosen / available", "options filtered / |A| × decisions",
                         "empty B(s) / decisions", "choices from an empty B(s) (forward)"], body, "learning"))
    for team, infos in teams.items():
        parts.append(f"<h3>{_e(team)}</h3>")
        for info in infos[:MAX_RUN_FIGURES]:
            stem = f"r{info.run:03d}-{team}"
            for kind, caption in (("q", "Q[position][action][e] after each game (solid: e in W; shaded: "
                                        "evaluation, the table frozen)"),
                                  ("actions", "per game and action: times available (in B(s)), chosen, filtered")):
                if f"{kind}-{stem}" in figures:
                    parts.append(_figure(figures[f"{kind}-{stem}"], f"run r{info.run:03d} ({_e(info.home)} vs "
                                                                    f"{_e(info.away)}): {caption}", f"{kind} {stem}"))
        if len(infos) > MAX_RUN_FIGURES:
            parts.append(f'<p class="note">Figures of its first {MAX_RUN_FIGURES} of {len(infos)} runs; '
                         f'<code>python tools/plot_learning.py DIR --team {_e(team)}</code> draws them all.</p>')
    return "\n".join(parts)


def _sum_summaries(summaries: list[dict]) -> dict | None:
    if not summaries:
        return None
    out = {k: sum(s[k] for s in summaries) for k in ("games", "decisions", "reinforcements", "forward_available",
                                                    "filtered", "options", "all_filtered")}
    for k in ("forward_chosen", "chosen_empty", "chosen_empty_forward"):
        out[k] = None if any(s[k] is None for s in summaries) else sum(s[k] for s in summaries)
    return out


def _replays_section(out: Path, res: LeagueResults) -> str:
    parts = ['<h2 id="replays">Recorded games</h2>']
    try:
        recs = list_recordings(out)
    except Exception as e:  # noqa: BLE001 - a damaged recording: say so, keep the rest of the page
        return "\n".join(parts + [f'<p class="warn">The recordings cannot be read: {_e(e)}</p>'])
    if not recs:
        parts.append('<p class="note">None: the league\'s <code>replays</code> key chooses games to record '
                     '(docs/league.md).</p>')
        return "\n".join(parts)
    body = []
    for r in recs:
        rel = f"{ASSETS_DIR}/replays/{r['name']}.html"
        page = out / rel
        if not page.is_file() or page.stat().st_mtime < Path(r["path"]).stat().st_mtime:
            page.parent.mkdir(parents=True, exist_ok=True)
            write_html(Replay.load(r["path"]), page, title=f"{res.league.name} {r['name']}")
        body.append(f'<tr><td class="name">r{r["run"]:03d}</td><td class="name">{_e(r["phase"])}</td>'
                    f'<td>{r["game"]}</td><td class="name">{_e(r["home"])} {r["score"][0]} - {r["score"][1]} '
                    f'{_e(r["away"])}</td><td class="name"><a href="{_e(rel)}">watch</a> · '
                    f'<a href="{_e(Path(r["path"]).relative_to(out).as_posix())}">.replay.npz</a></td></tr>')
    parts.append(_table(["run", "phase", "game", "score", "replay"], body, "replays"))
    parts.append('<p class="note">The player: space plays and pauses, the arrow keys step, the slider seeks '
                 '(docs/tools.md).</p>')
    return "\n".join(parts)


def _resolved_section(out: Path) -> str:
    path = out / "league.resolved.yaml"
    text = path.read_text(encoding="utf-8") if path.is_file() else "(missing)"
    return ('<h2 id="league">The league as resolved</h2><p class="note">Every default filled in '
            '(<a href="league.resolved.yaml">league.resolved.yaml</a>, itself a league file).</p>'
            f"<pre>{_e(text)}</pre>")


def _manifest_section(manifest: dict) -> str:
    body = []
    for s in manifest.get("sessions", []):
        body.append(f'<tr><td class="name">{_e(s.get("started"))}</td>'
                    f'<td class="name">{_e(" ".join(s.get("argv", [])))}</td>'
                    f'<td class="name">{_e(s.get("executor"))}</td><td>{_e(s.get("jobs"))}</td>'
                    f'<td>{_e(s.get("games_played"))}</td><td>{_e(s.get("elapsed_s"))}</td>'
                    f'<td class="name">{_e(s.get("status"))}</td></tr>')
    keys = ("package_version", "seed", "config_sha256", "python", "numpy", "platform", "created", "finished")
    meta = "".join(f'<tr><td class="name">{k}</td><td class="name">{_e(manifest.get(k))}</td></tr>' for k in keys)
    return ('<h2 id="manifest">Sessions</h2>' +
            _table(["started", "command line", "executor", "jobs", "games played", "seconds", "status"], body) +
            _table(["manifest", "value"], [meta]) +
            '<p class="note"><a href="manifest.json">manifest.json</a> · <a href="results.jsonl">results.jsonl</a> · '
            '<a href="standings.csv">standings.csv</a> (once the league is complete)</p>')


# ---- figures ---------------------------------------------------------------------------------------

def _draw_figures(res: LeagueResults, assets: Path) -> dict:
    """Draws every figure the page shows into `assets`; returns stem -> path relative to the page."""
    from .plots import DPI
    made: dict = {}

    def save(stem: str, fig) -> None:
        path = assets / f"{stem}.png"
        fig.savefig(path, format="png", dpi=DPI)
        made[stem] = f"{ASSETS_DIR}/{stem}.png"

    assets.mkdir(parents=True, exist_ok=True)
    phases = {r["phase"] for r in res.records}
    if "training" in phases:
        save("cumulative-goals", cumulative_goals_figure(res, "training"))
    if "evaluation" in phases:
        save("scores", scores_figure(res, "evaluation"))
        if paper_figure(res) == "fig2b":
            save("fig2b", fig2b_figure(res, "evaluation"))
    counts: dict = {}
    for info in res.runs():
        for team in learning_teams(info):
            counts[team] = counts.get(team, 0) + 1
            if counts[team] > MAX_RUN_FIGURES:
                continue
            stem = f"r{info.run:03d}-{team}"
            try:
                save(f"q-{stem}", q_figure(res, info, team))
            except ValueError:            # no per-game Q-table (a baseline learner, an older folder)
                pass
            save(f"actions-{stem}", actions_figure(res, info, team))
    return made


# ---- the page --------------------------------------------------------------------------------------

def write_report(out_dir: str | os.PathLike) -> Path:
    """Writes DIR/report.html (and its figures in DIR/report/) from the league's results folder, finished
    or not; returns the page's path. ResultsError for a folder that is not a league's."""
    out = Path(out_dir)
    manifest = load_manifest(out)
    records = load_results(out, allow_partial=True)
    total = manifest.get("games_total") or 0
    partial = manifest.get("status") != "complete" or len(records) < total
    name = manifest.get("league", out.name)
    head = [f"<h1>{_e(name)}</h1>"]
    if not records:
        head += _failed_banner(out, manifest)
        body = '<p class="banner">No games yet: the league has just started.</p>' if len(head) == 1 else ""
        return _write_page(out, name, head, body, [])
    res = LeagueResults.load(out, allow_partial=True)
    lg = res.league
    phases = [p.name for p in lg.phases if any(r["phase"] == p.name for r in records)]
    if lg.description:
        head.append(f'<p class="meta">{_e(lg.description)}</p>')
    phase_text = ", ".join(f"{p.name} {p.games}" for p in lg.phases)
    started, planned = len(res.runs()), manifest.get("runs")
    runs_text = (f"{started} of {planned} runs started" if partial and isinstance(planned, int) and planned != started
                 else f"{started} runs")
    head.append(f'<p class="meta">{runs_text} · {_e(phase_text)} games per run · '
                f'{lg.game_cycles}-cycle games ({_e(game_length_text(res.game_minutes()))}) · preset '
                f'{_e(lg.preset)} · seed {lg.seed} · tpot-rl {_e(manifest.get("package_version"))} · '
                f'status <b>{_e(manifest.get("status"))}</b></p>')
    if partial:
        head.append(f'<p class="banner" id="partial"><b>Partial</b>: {len(records)} of {total} games '
                    f'({_e(manifest.get("status"))}). The page shows the games so far; the league rewrites it '
                    f'when it ends, and <code>python tools/report.py {_e(out)}</code> rewrites it now.</p>')
    head += _failed_banner(out, manifest)
    figures = _draw_figures(res, out / ASSETS_DIR)
    sections = [("standings", "standings"), ("cross-table", "cross-table"), ("pairings", "pairings"),
                ("learning", "learning"), ("replays", "replays"), ("league", "league"), ("manifest", "sessions")]
    body = "\n".join([_standings_section(records, phases), _cross_section(records, phases),
                      _pairings_section(res, records, figures), _learning_section(res, figures),
                      _replays_section(out, res), _resolved_section(out), _manifest_section(manifest)])
    return _write_page(out, name, head, body, sections, partial)


def _failed_banner(out: Path, manifest: dict) -> list[str]:
    """The games on rcssserver that failed (their journal lines), and the command that plays them again."""
    failures = load_failures(out)
    if not failures:
        return []
    n = len(failures)
    items = "".join(f"<li>r{f['run']:03d} {_e(f['phase'])} game {f['game']} ({_e(f['home'])} vs {_e(f['away'])}): "
                    f"{_e(f['failed'])}</li>" for f in failures)
    return [f'<div class="banner" id="failed"><b>{n} game{"s" * (n != 1)} failed</b> on rcssserver, and '
            f'{"its run" if n == 1 else "their runs"} stopped there (not in the figures):<ul>{items}</ul>'
            f'<code>{_e(resume_command(manifest, out))}</code> plays {"it" if n == 1 else "them"} again.</div>']


def _write_page(out: Path, name: str, head: list, body: str, sections: list, partial: bool = True) -> Path:
    nav = " ".join(f'<a href="#{a}">{t}</a>' for a, t in sections)
    page = (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f'<title>{_e(name)}{" (partial)" if partial else ""} — tpot-tournament report</title>'
            f'<style>{_CSS}</style></head>\n<body data-partial="{"true" if partial else "false"}">'
            f'<header>{"".join(head)}<nav>{nav}</nav><p class="warn" id="missing" hidden></p></header>\n'
            f'<main>\n{body}\n</main><script>{_SCRIPT}</script></body></html>\n')
    path = out / REPORT_FILE
    write_atomic(path, page)
    return path
