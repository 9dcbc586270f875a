"""The plots of tools/ (Fig. 2(a), Fig. 2(b), learning diagnostics), each made from a tiny league and
checked for its size and its series against results.jsonl; the tools end to end, and their errors on
a missing or partial results folder."""

import importlib
import json
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tpot.game import play_game
from tpot.league import ResultsError, load_league, load_results, play_league
from tpot.plots import (DPI, LeagueResults, action_summary, actions_figure, breakpoints, cumulative_goals_figure,
                        learning_teams, q_figure, save_figure, scores_figure)
from tpot.teams import ScriptedSpec, TPOTSpec

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

# Two pairings x 2 repeats; 6 training games (exploration breakpoints at games 2 and 4, resp. 3) and 3
# evaluation games of 600 cycles (1 simulated minute): about 3 s on one core.
TINY = """\
name: tiny
seed: 5
game_cycles: 600
teams:
  learner: {kind: tpot-rl, feature: none, schedule: [[0, 1.0], [2, 0.5], [4, 0.1]]}
  heur: {kind: tpot-rl, feature: heur, schedule: [[0, 1.0], [3, 0.1]]}
  random: {kind: random}
  switching: {kind: switching}
phases:
  training: {games: 6}
  evaluation: {games: 3}
pairings:
  pairs: [[learner, random], [heur, switching]]
repeats: 2
"""


@pytest.fixture(scope="module")
def league_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("league")
    (base / "tiny.yaml").write_text(TINY)
    out = base / "out"
    play_league(load_league(base / "tiny.yaml"), out, progress=False, log=lambda s: None)
    return out


@pytest.fixture(scope="module")
def res(league_dir):
    return LeagueResults.load(league_dir)


def _records(league_dir, run, phase):
    return [g for g in load_results(league_dir) if g["run"] == run and g["phase"] == phase]


def _cum(values):
    return np.concatenate([[0], np.cumsum(values)])


def _png_size(path):
    with Image.open(path) as im:
        return im.size


def test_game_stats_carry_the_table_after_the_game():
    learner = TPOTSpec("t", feature="none").runtime(0)
    rnd = ScriptedSpec("random", kind="random").runtime(0)
    res = play_game((learner, rnd), params={"half_cycles": 200}, seed=1)
    q = res.stats[0]["q"]
    assert np.asarray(q).shape == (11, 8, 1) and res.stats[1] == {}
    assert np.allclose(q, learner.learner.q, atol=5e-5)
    assert res.stats[0]["reinforcements"] > 0 and np.abs(np.asarray(q)).max() > 0   # it learned something
    json.dumps(res.stats)                                                           # a results.jsonl line


def test_results_as_the_plots_read_them(res):
    assert [(r.run, r.pairing, r.repeat, r.home, r.away) for r in res.runs()] == [
        (0, 0, 0, "learner", "random"), (1, 1, 0, "heur", "switching"), (2, 0, 1, "learner", "random"),
        (3, 1, 1, "heur", "switching")]
    assert [[r.run for r in g] for g in res.pairings()] == [[0, 2], [1, 3]]
    assert [len(r.games["training"]) for r in res.runs()] == [6] * 4
    assert res.game_minutes() == pytest.approx(1.0)
    assert breakpoints(res.spec("learner")) == [(2.0, 0.5), (4.0, 0.1)] and breakpoints(res.spec("random")) == []
    assert learning_teams(res.runs()[1]) == ["heur"]


def test_cumulative_goals_figure(res, league_dir, tmp_path):
    fig = cumulative_goals_figure(res)
    assert tuple(fig.get_size_inches()) == pytest.approx((12.8, 4.0))    # two panels of 6.4 x 4.0 in
    axes = fig.axes
    assert len(axes) == 2
    for ax, runs, team in ((axes[0], (0, 2), "learner"), (axes[1], (1, 3), "heur")):
        lines = {ln.get_label(): ln for ln in ax.lines}
        for run in runs:
            games = _records(league_dir, run, "training")
            home, away = lines[f"{team} r{run:03d}"], lines[f"{games[0]['away']} r{run:03d}"]
            assert list(home.get_xdata()) == list(range(7))
            assert list(home.get_ydata()) == list(_cum([g["home_goals"] for g in games]))
            assert list(away.get_ydata()) == list(_cum([g["away_goals"] for g in games]))
        marks = sorted(ln.get_gid() for ln in ax.lines if ln.get_gid())
        assert marks == (["breakpoint learner 2", "breakpoint learner 4"] if team == "learner" else
                         ["breakpoint heur 3"])
        top = ax.child_axes[0]                                          # the values reached, on top
        assert [t.get_text() for t in top.get_xticklabels()] == (["ε=0.5", "ε=0.1"] if team == "learner" else
                                                                 ["ε=0.1"])
        assert ax.get_xlabel() == "games played (1-minute games)"
    png, svg = save_figure(fig, tmp_path, "fig2a")
    assert _png_size(png) == (1280, 400)
    assert ET.parse(svg).getroot().tag.endswith("svg")


def test_scores_figure(res, league_dir, tmp_path):
    fig = scores_figure(res)
    assert tuple(fig.get_size_inches()) == pytest.approx((12.8, 4.0))
    for k, (ax, runs) in enumerate(zip(fig.axes, ((0, 2), (1, 3)))):
        evals = [_records(league_dir, r, "evaluation") for r in runs]
        home = np.array([_cum([g["home_goals"] for g in e]) for e in evals], float)
        away = np.array([_cum([g["away_goals"] for g in e]) for e in evals], float)
        lines = {ln.get_label(): ln for ln in ax.lines}
        h, a = evals[0][0]["home"], evals[0][0]["away"]
        assert np.allclose(lines[f"{h} mean"].get_ydata(), home.mean(axis=0))
        assert np.allclose(lines[f"{a} mean"].get_ydata(), away.mean(axis=0))
        bands = [c for c in ax.collections if c.get_label().endswith("min-max")]
        assert len(bands) == 2                                         # the spread over the 2 repeats
        lo, hi = home.min(axis=0), home.max(axis=0)
        ys = bands[0].get_paths()[0].vertices[:, 1]
        assert ys.min() == lo.min() and ys.max() == hi.max()
        mean = [f"{m:g}" if m.is_integer() else f"{m:.1f}" for m in (home[:, -1].mean(), away[:, -1].mean())]
        assert ax.get_title().startswith(f"{h} {mean[0]} - {mean[1]} {a}")     # not the paper's: no "(b.k)"
    [png] = save_figure(fig, tmp_path, "fig2b", formats=("png",))
    assert _png_size(png) == (1280, 400)


def test_q_figure(res, league_dir, tmp_path):
    for info in res.runs()[:2]:
        team = info.home
        fig = q_figure(res, info, team)
        assert tuple(fig.get_size_inches()) == pytest.approx((16.0, 8.4))   # 3 rows of 4 panels
        assert len(fig.axes) == 12                                     # 11 positions and the legend
        games = _records(league_dir, info.run, "training") + _records(league_dir, info.run, "evaluation")
        q = np.array([g["stats"]["home"]["q"] for g in games])
        n_values = 1 if team == "learner" else 2
        assert q.shape == (9, 11, 8, n_values)
        for p, ax in enumerate(fig.axes[:11]):
            lines = {ln.get_label(): ln for ln in ax.lines if ln.get_label().startswith("a")}
            assert len(lines) == 8 * n_values
            for a in range(8):
                for u in range(n_values):
                    assert np.allclose(lines[f"a{a} e={u}"].get_ydata(), q[:, p, a, u])
                    assert lines[f"a{a} e={u}"].get_linestyle() == ("-" if u == n_values - 1 else "--")  # W
        assert np.allclose(q[6:], q[5])                                # frozen in the evaluation games
    [png] = save_figure(fig, tmp_path, "q", formats=("png",))
    assert _png_size(png) == (1600, 840)


def test_actions_figure_and_summary(res, league_dir, tmp_path):
    info = res.runs()[1]                                               # heur: the filter W removes some
    fig = actions_figure(res, info, "heur")
    assert tuple(fig.get_size_inches()) == pytest.approx((15.0, 4.2)) and len(fig.axes) == 3
    games = _records(league_dir, 1, "training") + _records(league_dir, 1, "evaluation")
    for ax, key in zip(fig.axes, ("available", "chosen", "filtered")):
        lines = {ln.get_label(): ln for ln in ax.lines}
        for a in range(8):
            assert list(lines[f"{key} a{a}"].get_ydata()) == [g["stats"]["home"][key][a] for g in games]
    ev = [g["stats"]["home"] for g in _records(league_dir, 1, "evaluation")]
    s = action_summary(info, "heur", "evaluation")
    decisions = sum(e["decisions"] for e in ev)
    assert s["decisions"] == decisions and s["games"] == 3
    assert s["forward_chosen"] == sum(e["chosen"][a] for e in ev for a in (0, 1, 2))
    assert s["forward_available"] == sum(e["available"][a] for e in ev for a in (0, 1, 2))
    assert s["filtered_share"] == pytest.approx(sum(sum(e["filtered"]) for e in ev) / (8 * decisions))
    assert 0 < s["filtered_share"] < 1
    assert action_summary(res.runs()[0], "learner", "evaluation")["filtered_share"] == 0   # |U| = 1: W = U
    [png] = save_figure(fig, tmp_path, "actions", formats=("png",))
    assert _png_size(png) == (1500, 420)


def _main(tool, *args):
    return importlib.import_module(tool).main([str(a) for a in args])


def test_tools_write_their_figures(league_dir, tmp_path, capsys):
    out = tmp_path / "figs"
    assert _main("plot_cumulative_goals", league_dir, "-o", out) == 0
    assert _main("plot_scores", league_dir, "-o", out, "--formats", "png") == 0
    assert _main("plot_learning", league_dir, "-o", out, "--run", 1, "--formats", "png") == 0
    printed = capsys.readouterr().out.split("\n")
    assert sorted(p.name for p in out.iterdir()) == [
        "actions-r001-heur.png", "cumulative-goals.png", "cumulative-goals.svg", "q-r001-heur.png", "scores.png"]
    assert any(line.startswith("r001 heur (evaluation, 3 games): forward actions chosen ") for line in printed)
    assert _png_size(out / "cumulative-goals.png") == (1280, 400)
    assert _main("plot_learning", league_dir, "--run", 9) == 2
    assert "no run 9 in" in capsys.readouterr().err


@pytest.mark.parametrize("tool", ["plot_cumulative_goals", "plot_scores", "plot_learning"])
def test_tool_help(tool, capsys):
    with pytest.raises(SystemExit) as e:
        _main(tool, "--help")
    assert e.value.code == 0
    text = capsys.readouterr().out
    assert text.startswith(f"usage: {tool}.py") and "DIR" in text and "--partial" in text and "--out" in text


def test_a_tool_runs_as_a_script(league_dir, tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "plot_scores.py"), str(league_dir), "-o",
                        str(tmp_path), "--formats", "svg"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout.strip() == str(tmp_path / "scores.svg"), r.stderr


def test_tools_refuse_a_missing_or_partial_folder(league_dir, tmp_path, capsys):
    assert _main("plot_scores", tmp_path / "nowhere") == 2
    assert "nowhere: no such results folder" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert _main("plot_cumulative_goals", tmp_path / "empty") == 2
    assert "not a tpot-tournament results folder" in capsys.readouterr().err
    part = tmp_path / "part"
    shutil.copytree(league_dir, part)
    lines = (part / "results.jsonl").read_text().splitlines(keepends=True)
    (part / "results.jsonl").write_text("".join(lines[:-5]))
    assert _main("plot_learning", part) == 2
    assert f"holds {len(lines) - 5} of {len(lines)} games: the league is unfinished" in capsys.readouterr().err
    assert _main("plot_cumulative_goals", part, "--partial", "-o", tmp_path / "p") == 0
    (part / "results.jsonl").write_text("".join(lines[:-5]) + lines[-5][:40])   # a kill mid-line
    assert _main("plot_scores", part, "--partial", "-o", tmp_path / "p") == 0
    assert _main("plot_scores", part) == 2
    assert "half-written line" in capsys.readouterr().err
    (part / "league.resolved.yaml").unlink()
    with pytest.raises(ResultsError, match="no league.resolved.yaml"):
        LeagueResults.load(part, allow_partial=True)


def test_reproduce_report_only_refuses_a_folder_not_played(tmp_path, capsys):
    doc = tmp_path / "doc" / "reproduction.md"
    assert _main("reproduce", "--report-only", "--out", tmp_path / "nowhere", "--doc", doc) == 2
    assert capsys.readouterr().err == (
        f"reproduce: {tmp_path / 'nowhere'}: leagues fig2a, fig2b, baselines, sens-r-o, sens-switching, "
        f"sens-actions, sens-formation, sens-empty-heur, sens-pass-model not finished there; play them first: "
        f"python tools/reproduce.py --out {tmp_path / 'nowhere'}\n")
    assert not (tmp_path / "nowhere").exists() and not doc.parent.exists()
