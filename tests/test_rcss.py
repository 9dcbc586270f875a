"""Games on the real rcssserver (tpot/rcss.py, the bridge of csrc/src/rcss_game.cpp): a full game of
scripted teams with its score read from the server's own log, the players' self-localisation against the
true positions in that log, the parameter check, and a server that dies or never starts. They need
.venv/bin/rcssserver (bash tools/bootstrap.sh rcssserver; the test mode builds it when its source is at
hand)."""

import gzip
import os
import re
import signal
import socket
import time

import numpy as np
import pytest

from tpot import _core
from tpot.match import Match, Team, make_params
from tpot.rcss import RcssError, RcssMatch, RcssServer, _udp_bound, netns_available, rcg_score, rcssserver_path

pytestmark = pytest.mark.skipif(rcssserver_path() is None, reason="needs rcssserver (bash tools/bootstrap.sh rcssserver)")


def shows(path, cycles):
    """The true (x, y, body) of every player at the given cycles, from an .rcg's show lines."""
    out = {}
    with gzip.open(path, "rt") as f:
        for line in f:
            if line.startswith("(show ") and int(line.split()[1]) in cycles:
                rows = re.findall(r"\(\((l|r) (\d+)\) \S+ \S+ (\S+) (\S+) \S+ \S+ (\S+)", line)
                out[int(line.split()[1])] = {(s == "r") * 11 + int(u) - 1: (float(x), float(y), float(b))
                                             for s, u, x, y, b in rows}
    return out


@pytest.mark.parametrize("home", ["forward", "random"])
def test_a_full_game_of_scripted_teams_scores_as_the_servers_log(tmp_path, home):
    t0 = time.perf_counter()
    with RcssMatch(Team(home, name=home), Team("switching", name="switching"), log_dir=tmp_path,
                   name="g", seed=3) as m:
        score = m.play()
    wall = time.perf_counter() - t0
    names, logged, last = rcg_score(tmp_path / "g.rcg.gz")
    assert names == (home, "switching") and last == 6000 and m.cycle == 6000
    assert score == logged == m.called_score          # every goal the referee called, as the log has it
    with gzip.open(tmp_path / "g.rcl.gz", "rt") as f:
        rcl = f.read()
    for team in (home, "switching"):
        for unum in (1, 6, 11):
            assert f"Recv {team}_{unum}: (dash" in rcl or f"Recv {team}_{unum}: (turn" in rcl
        assert f"Recv {team}_" in rcl and re.search(rf"Recv {team}_\d+: \(kick ", rcl)   # both teams played the ball
    assert "(error" not in rcl
    assert wall < 60


def test_the_players_know_where_they_are(tmp_path):
    taken = {}
    with RcssMatch(Team("forward", name="a"), Team("random", name="b"), log_dir=tmp_path, name="g",
                   params={"half_cycles": 300}, seed=1) as m:
        while m.run_raw(40).reason != _core.RUN_GAME_OVER:
            taken[m.cycle] = [m.world_model(i) for i in range(22)]
    truth = shows(tmp_path / "g.rcg.gz", set(taken))
    pos, body = [], []
    assert set(taken) - set(truth) <= {300}
    for c, wms in taken.items():
        if c not in truth:        # the half's last cycle, which rcssserver's log has no show of (a run may stop there)
            continue
        for i, w in enumerate(wms):
            x, y, b = truth[c][i]
            pos.append(np.hypot(w["self_pos"][0] - x, w["self_pos"][1] - y))
            body.append(abs((w["self_body"] - b + 180) % 360 - 180))
    assert len(pos) >= 22 * 12
    assert np.median(pos) < 0.3 and np.percentile(pos, 95) < 1.5      # metres (measured: 0.13, 0.39)
    # Degrees (measured: median 0.2-0.3, 95th percentile 2-8): the body is seen every other cycle (synch_see's
    # normal view) and dead-reckoned between, where the server's turn noise (player_rand: up to 10 % of the
    # moment) is not known to the player until its next sight.
    assert np.median(body) < 1.0 and np.percentile(body, 95) < 15.0


def test_a_server_with_other_parameters_is_refused_in_one_line(tmp_path):
    core = Match(Team("forward"), Team("switching"), preset="rcss-1998")
    with RcssServer(make_params("rcss-19"), tmp_path, "g") as server:
        with pytest.raises(_core.CoreError) as e:
            _core.RcssHandle(core._def, "127.0.0.1", server.port, 3, ("a", "b"), 5000, server.netns)
    assert str(e.value) == ("rcssserver's parameters differ from the preset: parameter ball_decay: the server "
                            "has ball_decay = 0.94, the preset ball_decay = 0.96")


@pytest.mark.parametrize("how, message, within_s", [
    # killed: noticed at once when the kernel reports the port closed, or at the bridge's timeout
    ("kill", r".*(the server is gone|it hangs or is gone).*", 3.0),
    # stopped (SIGSTOP), a server that hangs: no more (think), so the game fails at the timeout
    ("stop", r"no \(think\) from the server for 1\.5 s \(cycle \d+\): it hangs or is gone", 15.0),
])
def test_a_server_that_dies_or_hangs_fails_the_game_in_one_line(tmp_path, how, message, within_s):
    m = RcssMatch(Team("forward"), Team("switching"), log_dir=tmp_path, name="g", timeout_s=1.5)
    assert m.run_raw(200).reason == _core.RUN_CYCLES
    pid = m.server.proc.pid
    if how == "kill":
        os.killpg(pid, signal.SIGKILL)
    else:
        os.kill(pid, signal.SIGSTOP)
    t0 = time.perf_counter()
    with pytest.raises(RcssError) as e:
        while True:
            m.run_raw(100)
    assert time.perf_counter() - t0 < within_s
    msg = str(e.value)
    assert "\n" not in msg and re.fullmatch(message, msg), msg
    assert m.server.proc.poll() is not None           # killed (a stopped one too) and reaped
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)


def test_a_server_that_never_starts(tmp_path, monkeypatch):
    monkeypatch.setenv("RCSSSERVER", "/bin/false")
    with pytest.raises(RcssError, match="^rcssserver did not start on a free port: no output$"):
        RcssMatch(Team("forward"), Team("switching"), log_dir=tmp_path, name="g")


@pytest.mark.skipif(not netns_available(), reason="needs root, unshare and ip (a network namespace for the server)")
def test_the_server_listens_only_inside_its_own_network_namespace(tmp_path):
    with RcssServer(make_params("rcss-1998"), tmp_path, "g") as server:
        assert server.isolated and server.netns == f"/proc/{server.proc.pid}/ns/net"
        assert _udp_bound(server.port, server.proc.pid)       # bound in its namespace ...
        assert not _udp_bound(server.port)                    # ... and not in ours
        ns = os.readlink(server.netns)
        assert ns != os.readlink("/proc/self/ns/net")


def test_a_port_in_use_is_tried_again_with_new_ports(tmp_path, monkeypatch):
    """Without a network namespace of its own the server binds ports on this machine: one taken between
    the probe and the bind makes it exit, and it is started again on new ports (a cause of ours)."""
    monkeypatch.setenv("TPOT_RCSS_NETNS", "0")
    import tpot.rcss as rcss
    holder = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    holder.bind(("0.0.0.0", 0))
    taken = holder.getsockname()[1]
    probes, free = [], rcss._free_udp_ports
    monkeypatch.setattr(rcss, "_free_udp_ports", lambda n: probes.append(n) or ([taken] + free(n - 1) if len(probes) == 1
                                                                               else free(n)))
    try:
        with RcssServer(make_params("rcss-1998"), tmp_path, "g") as server:
            assert not server.isolated and len(probes) == 2 and server.port != taken
            assert _udp_bound(server.port, owner=server.proc.pid)
    finally:
        holder.close()
