"""Pinned results: the shipped quickstart league must give the same results.jsonl, byte for byte (timing
fields aside), whatever is restructured in the core. The default run plays a shortened quickstart: the
same league file, teams, pairings, seed and phases, with 3 training games and 1 evaluation game of 600
cycles per run (learning with heur and with |U| = 1, the random and the switching teams, frozen
evaluation, every decision and outcome record path); `pytest -m slow` plays the full one. The hashes were
recorded with the core of commit 7e3152f, before the core was split into server, senses and players, and
taken again when the learners' statistics began to count choices from an empty B(s) apart (`chosen_empty`;
with chosen + chosen_empty put back into `chosen`, the new results hash to the old pins exactly), and
again after issue 13's rule fixes, which change play (the fidelity-port merge of main), after issue 14's
players (hard kicks, stamina, the switching team, the retrained pass model), and after issue 17's quiet
cycles (Box2D solves touching contacts in another order; docs/core.md).
Change them only in a commit that changes play, and say so there."""

import hashlib
import json
import shutil
from pathlib import Path

import pytest
import yaml

from tpot.league.cli import main

ROOT = Path(__file__).resolve().parents[1]
QUICKSTART = ROOT / "tournaments" / "quickstart.yaml"
TIMING_KEYS = {"seconds", "wall_s", "elapsed_s", "started", "finished", "time"}

SHORT_SHA256 = "978f03a19b34bf800faf5954971e51d85d3326808a1e4c658f81aeed51bf0275"
FULL_SHA256 = "78df596ccbc836d97b8bb5d20cb66da1f0204b73b0b15a3a1537b4f7fa1c9d2b"


def results_sha256(path: Path) -> str:
    """sha256 of results.jsonl with timing fields removed, its records in game order (the journal's order
    is the order games finished in, which depends on the workers)."""
    recs = [{k: v for k, v in json.loads(line).items() if k not in TIMING_KEYS}
            for line in path.read_text().splitlines()]
    recs.sort(key=lambda r: (r["run"], r["repeat"], r["phase"], r["game"]))
    h = hashlib.sha256()
    for rec in recs:
        h.update(json.dumps(rec, separators=(",", ":")).encode() + b"\n")
    return h.hexdigest()


def play(tmp_path: Path, short: bool) -> Path:
    league_dir = tmp_path / "league"
    shutil.copytree(QUICKSTART.parent / "teams", league_dir / "teams")
    cfg = yaml.safe_load(QUICKSTART.read_text())
    if short:
        cfg["game_cycles"] = 600
        cfg["phases"] = {"training": {"games": 3}, "evaluation": {"games": 1}}
    (league_dir / "league.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    out = tmp_path / "out"
    assert main([str(league_dir / "league.yaml"), "--out", str(out), "--no-progress"]) == 0
    return out / "results.jsonl"


def test_short_quickstart_results_are_pinned(tmp_path):
    assert results_sha256(play(tmp_path, short=True)) == SHORT_SHA256


@pytest.mark.slow
def test_quickstart_results_are_pinned(tmp_path):
    assert results_sha256(play(tmp_path, short=False)) == FULL_SHA256
