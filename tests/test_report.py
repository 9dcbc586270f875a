"""The league report page (tpot.report, tools/report.py): written at the end of a league, self-contained,
rendered by headless Chromium with every figure and link resolving, its numbers those of results.jsonl;
partial while a league runs. Also the statistics that cannot mislead (no share above 100 %, choices
from an empty B(s) counted apart) and the paper's figures drawn only for leagues marked as such."""

import json
import re
import shutil
import subprocess
import sys
from collections import defaultdict
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tpot.league import load_league, load_results, play_league
from tpot.plots import (LeagueResults, RunInfo, action_summary, actions_figure, cumulative_goals_figure, fig2b_figure,
                        game_length_text, scores_figure, summary_line)

from browser import dump_dom, needs_chromium, screenshot

ROOT = Path(__file__).resolve().parents[1]
TOURNAMENTS = ROOT / "tournaments"

# Two learners against one random team (which so plays twice as many games); "picky" keeps an action
# only when its random feature (|U| = 4) has the top value, so its B(s) is empty in (3/4)^8 = 10 % of the
# decisions. 2 repeats, 4 + 2 games of 600 cycles.
LEAGUE = """\
name: rep
seed: 3
game_cycles: 600
teams:
  learner: {kind: tpot-rl, feature: none, schedule: [[0, 1.0], [2, 0.5], [4, 0.1]]}
  picky: {kind: tpot-rl, feature: rand, n_values: 4, W: [3], schedule: [[0, 1.0], [3, 0.1]]}
  random: {kind: random}
phases:
  training: {games: 4}
  evaluation: {games: 2}
pairings:
  pairs: [[learner, random], [picky, random]]
repeats: 2
replays: {evaluation: [-1], runs: [0]}
"""
PERCENT = re.compile(r"(\d+(?:\.\d+)?)\s?%")


@pytest.fixture(scope="module")
def league_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("report")
    (base / "rep.yaml").write_text(LEAGUE)
    out = base / "out"
    log = []
    play_league(load_league(base / "rep.yaml"), out, progress=False, log=log.append)
    assert log == []
    return out


class _Dom(HTMLParser):
    """Every element as (tag, attrs, text inside it)."""

    def __init__(self, text: str):
        super().__init__()
        self.elements, self._open = [], []
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        el = [tag, dict(attrs), ""]
        self.elements.append(el)
        if tag not in ("img", "meta", "input", "br", "link"):
            self._open.append(el)

    def handle_endtag(self, tag):
        while self._open:
            if self._open.pop()[0] == tag:
                break

    def handle_data(self, data):
        for el in self._open:
            el[2] += data

    def find(self, tag, **attrs):
        return [e for e in self.elements if e[0] == tag and all(e[1].get(k.replace("_", "-")) == v
                                                               for k, v in attrs.items())]

    def cells(self, tr) -> dict:
        """The cells of a table row by class: {class: text}."""
        i = next(k for k, e in enumerate(self.elements) if e is tr)
        out = {}
        for e in self.elements[i + 1:]:
            if e[0] == "tr":
                break
            if e[0] == "td" and e[1].get("class"):
                out[e[1]["class"]] = e[2]
        return out


def _expected_standings(records, phase):
    rows = defaultdict(lambda: [0] * 6)       # games, W, D, L, GF, GA
    for r in records:
        if r["phase"] != phase:
            continue
        for me, gf, ga in ((r["home"], r["home_goals"], r["away_goals"]),
                           (r["away"], r["away_goals"], r["home_goals"])):
            row = rows[me]
            row[0] += 1
            row[1 if gf > ga else 2 if gf == ga else 3] += 1
            row[4] += gf
            row[5] += ga
    return rows


def _links(page: Path) -> list[str]:
    text = page.read_text()
    return re.findall(r'(?:src|href)="([^"#][^"]*)"', text)


def test_the_league_writes_a_self_contained_page(league_dir):
    page = league_dir / "report.html"
    text = page.read_text()
    for ref in ("http://", "https://", "<link", "@import", "url("):
        assert ref not in text, ref
    links = _links(page)
    assert links, "no links"
    for link in links:
        assert not link.startswith("/") and ":" not in link, link        # relative: works from file://
        assert (league_dir / link).is_file(), link
    figures = sorted(p.name for p in (league_dir / "report").glob("*.png"))
    assert figures == ["actions-r000-learner.png", "actions-r001-picky.png", "cumulative-goals.png",
                       "q-r000-learner.png", "q-r001-picky.png", "scores.png"]       # each learner's first run
    assert 'href="report/replays/r000-learner-vs-random/evaluation-g0001.html"' in text
    assert 'data-partial="false"' in text and "Partial" not in text


def test_the_pages_numbers_are_those_of_results_jsonl(league_dir):
    records = load_results(league_dir)
    dom = _Dom((league_dir / "report.html").read_text())
    for phase in ("training", "evaluation"):
        expected = _expected_standings(records, phase)
        shown = {}
        for tr in dom.find("tr", data_phase=phase):
            cells = dom.cells(tr)
            if "gf" in cells:
                shown[tr[1]["data-team"]] = [int(cells[k]) for k in ("games", "w", "d", "l", "gf", "ga")]
        assert shown == {team: row for team, row in expected.items()}
        # random played twice the games of each learner: ranked by score per game, and the header says so
        assert expected["random"][0] == 2 * expected["learner"][0]
    assert "ranked by score per game (W + D/2) / games: the teams played different numbers of games" in \
        (league_dir / "report.html").read_text()
    # the cross-table: the learner against random, all phases' games
    for team, opp in (("learner", "random"), ("random", "picky")):
        games = [r for r in records if r["phase"] == "training" and {r["home"], r["away"]} == {team, opp}]
        gf = sum(r["home_goals"] if r["home"] == team else r["away_goals"] for r in games)
        ga = sum(r["away_goals"] if r["home"] == team else r["home_goals"] for r in games)
        w = sum((r["home_goals"] - r["away_goals"]) * (1 if r["home"] == team else -1) > 0 for r in games)
        d = sum(r["home_goals"] == r["away_goals"] for r in games)
        cell = [e for e in dom.find("td", data_team=team, data_opponent=opp)][0]     # training comes first
        assert cell[2] == f"{w}-{d}-{len(games) - w - d} ({gf}-{ga})"
    # every run's cumulative score per phase
    for run in range(4):
        for phase in ("training", "evaluation"):
            games = [r for r in records if r["run"] == run and r["phase"] == phase]
            span = dom.find("span", data_run=str(run), data_phase=phase)
            assert [s[2] for s in span] == [f"{sum(g['home_goals'] for g in games)}-"
                                            f"{sum(g['away_goals'] for g in games)}"]
    # the learning statistics: decisions and the empty B(s) of each team
    for team in ("learner", "picky"):
        for phase in ("training", "evaluation"):
            st = [r["stats"]["home"] for r in records if r["home"] == team and r["phase"] == phase]
            cells = [c for c in map(dom.cells, dom.find("tr", data_team=team, data_phase=phase)) if "decisions" in c][0]
            decisions, empty = sum(s["decisions"] for s in st), sum(s["all_filtered"] for s in st)
            assert cells["decisions"] == str(decisions)
            assert cells["all-filtered"] == f"{empty}/{decisions} = {100 * empty / decisions:.1f} %"


@needs_chromium
def test_the_page_in_headless_chromium(league_dir, tmp_path):
    page = league_dir / "report.html"
    dom = dump_dom(page.as_uri(), tmp_path / "profile")
    n_img = page.read_text().count("<img ")
    assert n_img == 6
    assert f'data-images="{n_img}/{n_img}"' in dom            # every figure loaded from file://
    assert re.search(r'<p class="warn" id="missing" hidden="">', dom)
    assert "<h2 id=\"standings\">Standings</h2>" in dom and "Cross-table" in dom
    shot = screenshot(page.as_uri(), tmp_path / "shot.png", tmp_path / "profile", size=(1280, 900))
    rgb = np.asarray(Image.open(shot).convert("RGB"))
    assert rgb.shape == (900, 1280, 3)
    assert (rgb.reshape(-1, 3) != 255).any(axis=1).mean() > 0.3      # laid out: text, tables, the page colour
    # The recorded game's link opens the replay player.
    replay = league_dir / "report" / "replays" / "r000-learner-vs-random" / "evaluation-g0001.html"
    player = dump_dom(replay.as_uri() + "#frame=10&pause", tmp_path / "profile")
    assert '<span id="frame">cycle 10 / 600</span>' in player


def test_a_running_league_gets_a_partial_page(league_dir, tmp_path):
    out = tmp_path / "running"
    shutil.copytree(league_dir, out, ignore=shutil.ignore_patterns("report*"))
    lines = (out / "results.jsonl").read_bytes().split(b"\n")
    (out / "results.jsonl").write_bytes(b"\n".join(lines[:5]) + b"\n" + lines[5][:40])
    manifest = json.loads((out / "manifest.json").read_text())
    manifest["status"] = "running"
    (out / "manifest.json").write_text(json.dumps(manifest))
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "report.py"), str(out)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == str(out / "report.html")
    text = (out / "report.html").read_text()
    assert 'data-partial="true"' in text and "<b>Partial</b>: 5 of 24 games (running)" in text
    assert '<p class="meta">1 of 4 runs started · training 4, evaluation 2 games per run · ' in text   # serial: r000
    for link in _links(out / "report.html"):
        assert (out / link).is_file(), link
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "report.py"), str(tmp_path / "none")],
                       capture_output=True, text=True, timeout=60)
    assert (r.returncode, r.stderr) == (2, f"report.py: error: {tmp_path / 'none'}: no such results folder\n")


def test_resume_writes_the_page_again(league_dir, tmp_path):
    out = tmp_path / "again"
    shutil.copytree(league_dir, out, ignore=shutil.ignore_patterns("report*"))
    outcome = play_league(load_league(league_dir.parent / "rep.yaml"), out, resume=True, progress=False,
                          log=lambda s: None)
    assert outcome.played == 0 and (out / "report.html").is_file()
    assert 'data-partial="false"' in (out / "report.html").read_text()


# ---- statistics that cannot mislead -------------------------------------------------------------------

def test_choices_from_an_empty_B_are_counted_apart(league_dir):
    records = load_results(league_dir)
    empty = 0
    for r in records:
        s = r["stats"]["home"]
        assert all(c <= a for c, a in zip(s["chosen"], s["available"]))
        assert sum(s["chosen"]) + sum(s["chosen_empty"]) == s["decisions"]
        assert sum(s["chosen_empty"]) == s["all_filtered"]
        empty += s["all_filtered"]
    assert empty > 20          # the picky team met an empty B(s): the case the shares must survive


def _texts(fig) -> list[str]:
    return [t.get_text() for t in fig.findobj(lambda a: hasattr(a, "get_text"))]


def test_no_printed_or_plotted_share_exceeds_100_percent(league_dir):
    res = LeagueResults.load(league_dir)
    shares = []
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "plot_learning.py"), str(league_dir), "-o",
                        str(league_dir.parent / "plots"), "--formats", "png", "--run", "1"], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert len(lines) == 3 and lines[0].startswith("r001 picky (evaluation, 2 games): forward actions chosen ")
    shares += PERCENT.findall(r.stdout)
    for info in res.runs():
        team = info.home
        shares += PERCENT.findall("\n".join(_texts(actions_figure(res, info, team))))
        for phase in ("training", "evaluation"):
            s = action_summary(info, team, phase)
            assert s["forward_chosen"] <= s["forward_available"] and s["chosen_empty"] == s["all_filtered"]
            shares += PERCENT.findall(summary_line(s))
    shares += PERCENT.findall((league_dir / "report.html").read_text())
    assert len(shares) > 40
    assert max(float(x) for x in shares) <= 100.0


def test_an_empty_B_s_never_counts_as_chosen_when_available():
    # 4 decisions; in 3 of them B(s) was empty and a forward action was taken.
    stats = {"decisions": 4, "reinforcements": 4, "all_filtered": 3, "available": [1, 0, 0, 0, 0, 0, 0, 0],
             "chosen": [1, 0, 0, 0, 0, 0, 0, 0], "chosen_empty": [2, 1, 0, 0, 0, 0, 0, 0],
             "filtered": [3, 4, 4, 4, 4, 4, 4, 4], "forward_actions": [0, 1, 2]}
    game = {"phase": "evaluation", "game": 0, "home": "t", "away": "o", "home_goals": 0, "away_goals": 0,
            "stats": {"home": stats, "away": {}}}
    info = RunInfo(0, 0, 0, "t", "o", {"evaluation": [game]})
    s = action_summary(info, "t")
    assert (s["forward_chosen"], s["forward_available"], s["chosen_empty"], s["chosen_empty_forward"]) == (1, 1, 3, 3)
    assert summary_line(s) == ("forward actions chosen 1/1 = 100.0 % of the times available; action options filtered "
                               "31/32 = 96.9 %; all filtered in 3/4 = 75.0 % of the decisions (then chosen from all: "
                               "3 of 3 forward)")
    # A folder from before chosen_empty counted those in chosen (4 chosen of 1 available): no share, no 400 %.
    old = {k: v for k, v in stats.items() if k != "chosen_empty"}
    old["chosen"] = [3, 1, 0, 0, 0, 0, 0, 0]
    info.games["evaluation"][0]["stats"]["home"] = old
    s = action_summary(info, "t")
    assert s["forward_chosen"] is None and np.isnan(s["forward_share"])
    assert max(float(x) for x in PERCENT.findall(summary_line(s))) <= 100.0
    assert "unknown" in summary_line(s)


# ---- the paper's figures only for the paper's leagues ---------------------------------------------------

@pytest.fixture(scope="module")
def fig2b_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("fig2b") / "out"
    league = load_league(TOURNAMENTS / "paper-fig2b.yaml", sets=["game_cycles=600", "phases.training.games=2",
                                                                  "phases.evaluation.games=2", "repeats=2"])
    assert league.paper_figure == "fig2b"
    play_league(league, out, progress=False, log=lambda s: None)
    return out


def test_fig2b_as_the_paper_drew_it(fig2b_dir):
    res = LeagueResults.load(fig2b_dir)
    fig = fig2b_figure(res)
    bars = {p.get_gid(): p.get_height() for p in fig.axes[0].patches if p.get_gid()}
    records = load_results(fig2b_dir)
    for k, team in enumerate(["tpot-u1", "tpot-dt-w1", "tpot-dt-wu", "tpot-rand-w2", "tpot-heur"]):
        ours = [sum(r["home_goals"] for r in records if r["home"] == team and r["phase"] == "evaluation" and
                    r["repeat"] == rep) for rep in (0, 1)]
        assert bars[f"ours for b.{k + 1}"] == pytest.approx(np.mean(ours) / 2)     # 2 test games: per game
    # the paper's 40-game totals, per game beside ours
    assert (bars["paper for b.1"], bars["paper against b.1"]) == (127 / 40, 139 / 40)
    assert (bars["paper for b.2"], bars["paper against b.2"]) == (172 / 40, 113 / 40)
    assert not any(g.startswith("paper") and g.endswith(("b.3", "b.4", "b.5")) for g in bars)
    assert "Fig. 2(b)" in fig._suptitle.get_text()
    titles = [ax.get_title() for ax in scores_figure(res).axes]
    assert [t[:6] for t in titles] == ["(b.1) ", "(b.2) ", "(b.3) ", "(b.4) ", "(b.5) "]
    text = (fig2b_dir / "report.html").read_text()
    assert 'src="report/fig2b.png"' in text and "<td class=\"name\">127-139</td>" in text


def test_other_leagues_get_neutral_titles(league_dir):
    res = LeagueResults.load(league_dir)
    texts = _texts(cumulative_goals_figure(res)) + _texts(scores_figure(res))
    assert texts and not any("Fig. 2" in t or "(b." in t for t in texts)
    assert not (league_dir / "report" / "fig2b.png").exists()


def test_fig2a_marks_the_papers_breakpoints(tmp_path):
    league = load_league(TOURNAMENTS / "paper-fig2a.yaml", sets=["game_cycles=100", "phases.training.games=42"])
    play_league(league, tmp_path / "a", progress=False, log=lambda s: None)
    fig = cumulative_goals_figure(LeagueResults.load(tmp_path / "a"))
    gids = [line.get_gid() for line in fig.axes[0].lines if line.get_gid()]
    assert gids == ["breakpoint paper 40"]
    assert "Fig. 2(a)" in fig._suptitle.get_text()


def test_game_lengths_are_round_in_labels():
    assert [game_length_text(m) for m in (10, 5, 2000 * 0.1 / 60, 0.5, 12.345)] == \
        ["10-minute", "5-minute", "200-second", "30-second", "12.3-minute"]
