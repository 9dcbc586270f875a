"""A real two-node Ray cluster on this machine: `ray start --head` and a second `ray start --address` with
resources of its own, as a user's cluster would be started (docs/league.md). The head offers no CPUs,
so every run is played on the second node; the league's files (a frozen table, a pass model) are
deleted once the runs' tasks are made, so the runs can only have what travelled with their tasks. The
results must equal a serial run's. Both nodes are stopped at the end (each `ray start --block` process
takes its node's processes with it). About 30-60 s on two cores."""

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from tpot import passmodel
from tpot.league import load_league, load_results, play_league
from tpot.league.fields import to_plain
from tpot.teams import TPOTSpec

ray = pytest.importorskip("ray")
RAY = Path(sys.executable).with_name("ray")

LEAGUE = """\
name: cluster
seed: 3
game_cycles: 200
teams:
  old: {kind: frozen, table: files/old.json}
  dt: {kind: tpot-rl, feature: dt, pass_model: files/model.json}
  random: {kind: random}
phases:
  training: {games: 2}
  evaluation: {games: 1}
pairings:
  pairs: [[dt, random], [old, dt]]
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _folder(out: Path) -> dict:
    return {"games": load_results(out), **{p.relative_to(out).as_posix(): p.read_bytes()
                                           for p in sorted((out / "tables").rglob("*.json"))}}


@pytest.mark.cluster
@pytest.mark.skipif(not RAY.exists(), reason="the ray command is not installed beside this Python")
def test_a_two_node_ray_cluster_plays_what_serial_plays(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "files").mkdir()
    spec = TPOTSpec(name="old")
    table = spec.runtime(0).learner.to_json()
    table["meta"] = {"spec": to_plain(spec.to_dict())}
    (tmp_path / "files" / "old.json").write_text(json.dumps(table))
    passmodel.save_model(tmp_path / "files" / "model.json", passmodel.load_nodes())
    (tmp_path / "league.yaml").write_text(LEAGUE)
    league = load_league("league.yaml")
    play_league(league, "serial", executor="serial", progress=False, log=lambda s: None)

    port = _free_port()
    address = f"127.0.0.1:{port}"
    # A Ray folder of its own (short: Ray's sockets live there), so that this cluster is never the one
    # another ray.init() on this machine finds in /tmp/ray/ray_current_cluster.
    ray_tmp = tempfile.mkdtemp(prefix="tpr", dir="/tmp")
    env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}
    env.update(RAY_USAGE_STATS_ENABLED="0", RAY_ENABLE_UV_RUN_RUNTIME_ENV="0", RAY_TMPDIR=ray_tmp)
    common = ["--block", "--disable-usage-stats"]
    nodes = [subprocess.Popen([str(RAY), "start", "--head", f"--port={port}", "--node-ip-address=127.0.0.1",
                               "--num-cpus=0", "--resources={\"head_node\": 1}", "--include-dashboard=false",
                               *common], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)]
    try:
        deadline = time.monotonic() + 90
        while True:               # the head is up when the second node can join it
            probe = subprocess.run([str(RAY), "status", f"--address={address}"], env=env, capture_output=True)
            if probe.returncode == 0:
                break
            assert time.monotonic() < deadline, "the head node did not start"
            time.sleep(1)
        nodes.append(subprocess.Popen([str(RAY), "start", f"--address={address}", "--node-ip-address=127.0.0.1",
                                       "--num-cpus=1", "--resources={\"second_node\": 1}", *common], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True))
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
        try:
            while ray.cluster_resources().get("second_node", 0) < 1:
                assert time.monotonic() < deadline, "the second node did not join"
                time.sleep(0.5)
            assert ray.cluster_resources().get("CPU") == 1.0          # the second node's, only
            import tpot.league.tournament as tournament
            real_execute = tournament.execute

            def files_gone(tasks, *args):
                assert all(t["files"] for t in tasks)     # every run carries the files its teams read
                shutil.rmtree(tmp_path / "files")
                return real_execute(tasks, *args)
            monkeypatch.setattr(tournament, "execute", files_gone)
            play_league(league, "cluster", executor="ray", jobs=2, address=address, progress=False,
                        log=lambda s: None)
        finally:
            ray.shutdown()
    finally:
        for p in reversed(nodes):            # the second node, then the head
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        shutil.rmtree(ray_tmp, ignore_errors=True)
    assert not (tmp_path / "files").exists()
    assert _folder(tmp_path / "cluster") == _folder(tmp_path / "serial")
    assert len(load_results(tmp_path / "cluster")) == 6
