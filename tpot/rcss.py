"""Games on the real RoboCup soccer server (rcssserver 19): the server process and a match on it.

    >>> from tpot.match import Team
    >>> from tpot.rcss import RcssMatch
    >>> with RcssMatch(Team("forward"), Team("switching"), log_dir="out/rcss", seed=1) as m:
    ...     m.play()                      # the players of the core, as the server's clients

:class:`RcssServer` owns one rcssserver process: free ports (player, coach, online coach), its own
configuration folder (``RCSS_CONF_DIR``) with the preset's parameters (tp_rcss_conf: one source,
params.inc), headless, synch mode, homogeneous players, logs (``.rcg`` game log and ``.rcl`` command log,
gzip) in ``log_dir``; start, wait, reap. :class:`RcssMatch` plays a game on it with the same calls a core
:class:`tpot.match.Match` offers the decision loop (tpot.game.play_game), and its score is the score of
the server's own game log (:func:`rcg_score`).

The server binary is ``.venv/bin/rcssserver`` (``bash tools/bootstrap.sh rcssserver``), or
``RCSSSERVER`` (a path)."""

from __future__ import annotations

import gzip
import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from . import _core
from .match import Match, Team, make_params

__all__ = ["RcssServer", "RcssMatch", "RcssError", "ExternalRuntime", "rcssserver_path", "rcg_score", "team_name"]


class RcssError(RuntimeError):
    """A game on rcssserver failed; the message is one line with the reason. before_kick_off: it failed
    before any player thought, for a cause of ours (the server did not start, or did not let our teams
    in): the game may be tried again as it was (an external team's failure is not)."""

    def __init__(self, message: str, before_kick_off: bool = False):
        super().__init__(message)
        self.before_kick_off = before_kick_off


def rcssserver_path() -> Path | None:
    """The rcssserver binary: RCSSSERVER, else the one beside this interpreter (.venv/bin), else PATH."""
    env = os.environ.get("RCSSSERVER")
    if env:
        return Path(env) if Path(env).is_file() else None
    here = Path(sys.executable).parent / "rcssserver"
    if here.is_file():
        return here
    found = shutil.which("rcssserver")
    return Path(found) if found else None


def team_name(name: str) -> str:
    """A league's team name as the server knows it: letters, digits, '_' and '-', cut to 15 characters."""
    cleaned = re.sub(r"[^A-Za-z0-9_-]", "_", name) or "team"
    return cleaned[:15]


def _free_udp_ports(n: int) -> list[int]:
    """n distinct UDP ports free on this machine now (bound once to port 0 and released)."""
    socks, ports = [], []
    try:
        while len(ports) < n:
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            s.bind(("127.0.0.1", 0))
            socks.append(s)
            ports.append(s.getsockname()[1])
    finally:
        for s in socks:
            s.close()
    return ports


def _udp_bound(port: int, pid: int | None = None, owner: int | None = None) -> bool:
    """Whether a UDP socket is bound to this port, in this process's network namespace or in process
    pid's, and (owner) whether process owner holds it (read from /proc: no datagram sent). Another
    game's server on a port probed free a moment before is not ours."""
    hexport = f":{port:04X}"
    base = f"/proc/{pid}/net" if pid else "/proc/net"
    inodes = set()
    for table in (f"{base}/udp", f"{base}/udp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            if len(f) > 9 and f[1].endswith(hexport):
                inodes.add(f[9])
    if not inodes or owner is None:
        return bool(inodes)
    try:
        fds = os.listdir(f"/proc/{owner}/fd")
    except OSError:
        return False
    for fd in fds:
        try:
            link = os.readlink(f"/proc/{owner}/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:[") and link[8:-1] in inodes:
            return True
    return False


def rcg_score(path: Path) -> tuple[tuple[str, str], tuple[int, int], int]:
    """The team names, the final score and the last cycle of an rcssserver game log (.rcg, plain or gzip,
    version 5: the last ``(team CYCLE LEFT RIGHT SCORE_L SCORE_R)`` and ``(show CYCLE ...)`` lines)."""
    opener = gzip.open if path.suffix == ".gz" else open
    names, score, last = ("", ""), None, 0
    if not path.is_file():
        raise RcssError(f"{path}: the server wrote no game log")
    team_re = re.compile(rb"^\(team (\d+) (\S+) (\S+) (\d+) (\d+)")
    show_re = re.compile(rb"^\(show (\d+) ")
    try:
        lines = list(opener(path, "rb"))
    except (OSError, EOFError) as e:
        raise RcssError(f"{path}: a damaged game log ({' '.join(str(e).split())})") from None
    if True:
        for line in lines:
            if line.startswith(b"(team "):
                m = team_re.match(line)
                if m:
                    names = (m.group(2).decode(), m.group(3).decode())
                    score = (int(m.group(4)), int(m.group(5)))
            elif line.startswith(b"(show "):
                m = show_re.match(line)
                if m:
                    last = int(m.group(1))
    if score is None:
        raise RcssError(f"{path}: no (team ...) line: not a finished rcssserver game log")
    return names, score, last


def netns_available() -> bool:
    """Whether rcssserver can run in a network namespace of its own (root, util-linux's unshare and
    iproute2's ip; TPOT_RCSS_NETNS=0 turns it off): it then listens on that namespace's loopback only."""
    if os.environ.get("TPOT_RCSS_NETNS", "1") == "0" or os.geteuid() != 0:
        return False
    if not (shutil.which("unshare") and shutil.which("ip")):
        return False
    r = subprocess.run(["unshare", "--net", "--", "true"], capture_output=True)
    return r.returncode == 0


class RcssServer:
    """One rcssserver process for one game. ``with RcssServer(params, log_dir, name) as s:`` starts it
    (its ports in ``s.port``), and on leaving stops and reaps it; ``s.wait()`` waits for it to end the
    game itself. The logs are ``log_dir/NAME.rcg.gz`` and ``NAME.rcl.gz``; its own output is
    ``log_dir/NAME.server.log``."""

    def __init__(self, params, log_dir: Path, name: str, *, binary: Path | None = None, start_timeout_s: float = 10.0):
        self.binary = binary or rcssserver_path()
        if self.binary is None:
            raise RcssError("rcssserver is not installed: run `bash tools/bootstrap.sh rcssserver` (or set RCSSSERVER)")
        self.params = params
        self.log_dir = Path(log_dir).resolve()   # the server runs in its conf folder
        self.name = name
        self.start_timeout_s = start_timeout_s
        self.proc: subprocess.Popen | None = None
        self.port = 0
        self._conf_dir: Path | None = None
        # rcssserver binds its ports on every address: where the kernel allows, it runs in a network
        # namespace of its own, whose only interface is its loopback (the clients' sockets are made there).
        self.isolated = netns_available()

    @property
    def netns(self) -> str | None:
        """The server's network namespace (/proc/PID/ns/net) when it runs in its own, else None."""
        return f"/proc/{self.proc.pid}/ns/net" if self.isolated and self.proc is not None else None

    @property
    def rcg(self) -> Path:
        return self.log_dir / f"{self.name}.rcg.gz"

    @property
    def rcl(self) -> Path:
        return self.log_dir / f"{self.name}.rcl.gz"

    def _write_conf(self, ports: list[int]) -> Path:
        conf = Path(tempfile.mkdtemp(prefix="tpot-rcss-conf-"))
        server = _core.rcss_conf(self.params, 0)
        # The game's own settings: headless synch mode, the referee kicking off by itself once everyone is
        # in (auto_mode), two halves and no extra time or penalties, the logs here and gzip-compressed.
        server = "server::version = '19.0.0'\n" + server + "\n".join([
            f"server::port = {ports[0]}", f"server::coach_port = {ports[1]}", f"server::olcoach_port = {ports[2]}",
            "server::synch_mode = true", "server::auto_mode = true", "server::kick_off_wait = 10",
            "server::connect_wait = 300", "server::game_over_wait = 1", "server::nr_extra_halfs = 0",
            "server::penalty_shoot_outs = false", "server::coach = false", "server::verbose = false",
            "server::game_logging = true", "server::text_logging = true", "server::game_log_version = 5",
            f"server::game_log_dir = '{self.log_dir}'", f"server::text_log_dir = '{self.log_dir}'",
            "server::game_log_fixed = true", "server::text_log_fixed = true",
            f"server::game_log_fixed_name = '{self.name}'", f"server::text_log_fixed_name = '{self.name}'",
            "server::game_log_dated = false", "server::text_log_dated = false",
            "server::game_log_compression = 6", "server::text_log_compression = 6",
            "server::keepaway = false", f"server::landmark_file = '{conf / 'no-landmarks.xml'}'", "server::send_comms = false",
            "server::profile = false", "server::record_messages = false",
        ]) + "\n"
        (conf / "server.conf").write_text(server)
        (conf / "player.conf").write_text("player::version = '19.0.0'\n" + _core.rcss_conf(self.params, 1))
        (conf / "CSVSaver.conf").write_text("CSVSaver::version = '19.0.0'\nCSVSaver::save = false\n")
        return conf

    def start(self) -> "RcssServer":
        self.log_dir.mkdir(parents=True, exist_ok=True)
        last_error = ""
        for _attempt in range(3):   # a port taken between the probe and the bind: new ports, once more
            ports = _free_udp_ports(3)
            self._conf_dir = self._write_conf(ports)
            env = dict(os.environ, RCSS_CONF_DIR=str(self._conf_dir))
            out = open(self.log_dir / f"{self.name}.server.log", "wb")
            argv = [str(self.binary)]
            if self.isolated:   # unshare and sh exec in place: the process is the server's own
                argv = ["unshare", "--net", "--", "sh", "-c", 'ip link set lo up && exec "$0"', str(self.binary)]
            self.proc = subprocess.Popen(argv, cwd=self._conf_dir, env=env, stdout=out,
                                         stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True,
                                         preexec_fn=_core.die_with_parent)
            out.close()
            self.port = ports[0]
            deadline = time.monotonic() + self.start_timeout_s
            while time.monotonic() < deadline:
                if self.proc.poll() is not None:
                    break
                if _udp_bound(self.port, self.proc.pid if self.isolated else None, owner=self.proc.pid):
                    return self
                time.sleep(0.02)
            last_error = self._tail()
            self.stop()
        raise RcssError(f"rcssserver did not start on a free port: {last_error or 'no output'}", True)

    def _tail(self) -> str:
        try:
            text = (self.log_dir / f"{self.name}.server.log").read_text(errors="replace").strip().splitlines()
        except OSError:
            return ""
        lines = [ln.strip() for ln in text if ln.strip() and "CTRL-C" not in ln]
        return lines[-1] if lines else ""

    def wait(self, timeout_s: float = 10.0) -> int | None:
        """Waits for the server to end by itself (it does after the game); None if it did not."""
        if self.proc is None:
            return None
        try:
            return self.proc.wait(timeout_s)
        except subprocess.TimeoutExpired:
            return None

    def stop(self) -> None:
        """Stops the server (SIGINT: it writes its logs, then SIGKILL) and reaps it; removes its conf folder."""
        p = self.proc
        if p is not None and p.poll() is None:
            try:
                os.killpg(p.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
            try:
                p.wait(5.0)
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait()
        if self._conf_dir is not None:
            shutil.rmtree(self._conf_dir, ignore_errors=True)
            self._conf_dir = None

    def __enter__(self) -> "RcssServer":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


class ExternalRuntime:
    """A league's team of kind external: another program, started per game by its command (tpot.league
    kinds.ExternalSpec); the game on rcssserver starts it and plays only the other side."""

    learner = None

    def __init__(self, spec):
        self.spec = spec
        self.command = spec.command
        self.connect_timeout_s = spec.connect_timeout_s

    def team(self) -> Team:
        return Team("idle", name=self.spec.name)   # (its place in the core's def: not played here)

    def begin_game(self, match, side: int, game: float, seed: int) -> None:
        pass

    # Nothing carries from game to game here (its program starts afresh each game): a run of it resumes
    # from its checkpoint like a scripted team's.
    def state_dict(self) -> None:
        return None

    def load_state_dict(self, state) -> None:
        pass


def _connected_players(log: Path) -> int:
    """Players the server has let in so far, from its own output ("A new (v15) player (NAME 3) connected.")."""
    try:
        return log.read_text(errors="replace").count(" connected.")
    except OSError:
        return 0


class RcssMatch:
    """A game of two teams (tpot.match.Team) on a fresh rcssserver, played by the core's players as its
    clients. It offers the decision loop's calls of tpot.match.Match (run_raw, decision_slots,
    answer_buffers, decide_buffered, outcome_rows, score, cycle, params). ``score`` after the game is the
    score in the server's own game log."""

    def __init__(self, home: Team, away: Team, *, preset: str = "rcss-1998", params=None, seed: int = 0,
                 log_dir: Path | str = ".", name: str = "game", names: tuple[str, str] | None = None,
                 timeout_s: float = 5.0, trivial: bool = False, external: tuple[int, ExternalRuntime] | None = None):
        # The core's match def (validated by the core) is the one source of the teams and parameters.
        core = Match(home, away, preset=preset, params=params, seed=seed)
        self._def = core._def
        core.close()
        self.names = tuple(team_name(n) for n in (names or (home.name or "home", away.name or "away")))
        if self.names[0] == self.names[1]:
            self.names = (self.names[0][:13] + "_l", self.names[1][:13] + "_r")
        self.server = RcssServer(self._def.params, Path(log_dir), name)
        self.server.start()
        self.external = external
        self._ext_proc: subprocess.Popen | None = None
        self._handle = None
        try:
            # trivial: 22 clients that only answer each think with one command (tools/bench.py rcss's floor);
            # external (side, runtime): that side is another program, started here (the first team to
            # connect is the server's left team).
            sides = 3 | (_core.RCSS_TRIVIAL if trivial else 0)
            if external is not None:
                sides = 2 if external[0] == 0 else 1
                if external[0] == 0:
                    self._start_external(11)
            self._handle = _core.RcssHandle(self._def, "127.0.0.1", self.server.port, sides, self.names,
                                            int(timeout_s * 1000), self.server.netns)
            if external is not None and external[0] == 1:
                self._start_external(22)
        except _core.CoreError as e:
            self.close()
            raise RcssError(_one_line(e), True) from None
        except RcssError:
            self.close()
            raise
        self._slots = None
        self._actions, self._features = self._handle.actions, self._handle.features
        self._score_log: tuple[int, int] | None = None
        self.called_score: tuple[int, int] | None = None   # the referee's calls as the players heard them
        self.wall_s = 0.0
        self._t0 = time.perf_counter()

    @property
    def params(self):
        return self._def.params

    def _start_external(self, players_in: int) -> None:
        """Starts the external team's command and waits until the server has players_in players."""
        side, rt = self.external
        command = rt.command.replace("{host}", "127.0.0.1").replace("{port}", str(self.server.port))
        if self.server.netns:   # the team joins the server's namespace (its loopback is the server's)
            command = f"exec nsenter --net={self.server.netns} -- sh -c {shlex.quote(command)}"
        log = self.server.log_dir / f"{self.server.name}.external.log"
        with open(log, "wb") as out:
            self._ext_proc = subprocess.Popen(command, shell=True, cwd=self.server.log_dir, stdout=out,
                                              stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                              start_new_session=True, preexec_fn=_core.die_with_parent)
        server_log = self.server.log_dir / f"{self.server.name}.server.log"
        deadline = time.monotonic() + rt.connect_timeout_s
        while _connected_players(server_log) < players_in:
            status = self._ext_proc.poll()
            if status is not None:
                raise RcssError(f"the external team {rt.spec.name} exited with status {status} before its 11 "
                                f"players connected ({_last_line(log) or 'no output'})")
            if self.server.proc.poll() is not None:
                raise RcssError("rcssserver exited while the external team connected", True)
            if time.monotonic() > deadline:
                raise RcssError(f"the external team {rt.spec.name} did not connect its 11 players within "
                                f"{rt.connect_timeout_s:g} s ({_connected_players(server_log)} of {players_in} "
                                f"players in)")
            time.sleep(0.05)

    def _check_external(self) -> None:
        if self._ext_proc is not None:
            status = self._ext_proc.poll()
            if status is not None and status != 0:
                log = self.server.log_dir / f"{self.server.name}.external.log"
                raise RcssError(f"the external team {self.external[1].spec.name} exited with status {status} at "
                                f"cycle {self._handle.score()[2]} ({_last_line(log) or 'no output'})")

    @property
    def cycle(self) -> int:
        if self._score_log is not None:
            return self._last_cycle
        return self._handle.score()[2]

    def world_model(self, player: int) -> dict:
        """A copy of one player's world model (rcssserver's field frame)."""
        wm = self._handle.world_model(player)
        return {"self_pos": np.array(wm.self_pos), "self_body": wm.self_body, "ball_pos": np.array(wm.ball_pos),
                "ball_conf": wm.ball_conf, "player_pos": np.array(wm.player_pos),
                "player_conf": np.array(wm.player_conf), "sights": wm.sights}

    @property
    def score(self) -> tuple[int, int]:
        """The score of the server's game log once the game is over (the referee's calls before)."""
        if self._score_log is not None:
            return self._score_log
        left, right, _ = self._handle.score()
        return left, right

    def run_raw(self, max_cycles: int = 1 << 30):
        try:
            if self._ext_proc is None:
                info = self._handle.run(max_cycles)
            else:   # the external team watched between stretches of 100 cycles
                while True:
                    self._check_external()
                    info = self._handle.run(min(max_cycles, 100))
                    if info.reason != _core.RUN_CYCLES or info.cycles_run >= max_cycles:
                        break
                    max_cycles -= info.cycles_run
        except _core.CoreError as e:
            reason = _one_line(e)
            try:
                self._check_external()
            except RcssError as ext:
                reason = str(ext)
            self.close()
            raise RcssError(reason) from None
        except RcssError:
            self.close()
            raise
        if info.reason == _core.RUN_GAME_OVER:
            self._finish()
        return info

    def _finish(self) -> None:
        if self._ext_proc is not None:
            try:
                self._ext_proc.wait(10.0)
            except subprocess.TimeoutExpired:
                pass
        left, right, self._last_cycle = self._handle.score()
        self.called_score = (left, right)   # (the clients said bye at the game's end: the handle stays for its records)
        if self.server.wait(10.0) is None:
            self.server.stop()
        self.server.stop()
        self.wall_s = time.perf_counter() - self._t0
        names, score, last = rcg_score(self.server.rcg)
        ours = tuple(n for n, side in zip(self.names, (0, 1)) if self.external is None or self.external[0] != side)
        if not all(n in names for n in ours):
            raise RcssError(f"{self.server.rcg}: the server's log names the teams {names[0]} and {names[1]}, "
                            f"not {' and '.join(ours)}: another game's server answered")
        self._score_log = score
        self._last_cycle = last

    @property
    def decision_slots(self):
        from .match import DecisionSlots
        if self._slots is None:
            self._slots = DecisionSlots(self._handle.decisions)
        return self._slots

    def answer_buffers(self):
        return memoryview(self._actions), memoryview(self._features)

    def decide_buffered(self, n: int) -> None:
        try:
            self._handle.decide(n)
        except _core.CoreError as e:
            self.close()
            raise RcssError(_one_line(e)) from None

    def outcome_rows(self, capacity: int = 256) -> list[tuple]:
        return self._handle.outcome_rows()

    def pass_attributes(self, k: int) -> np.ndarray:
        out = np.zeros((_core.MAX_TARGETS, _core.NUM_PASS_ATTRS), np.float32)
        self._handle.pass_attrs(k, out)
        return out[:int(self._handle.decisions[k]["n_targets"])]

    def set_pass_model(self, team: int, nodes) -> None:
        """Loads a pass-evaluation tree (structured array of tp_pass_model_node) for one team (e = dt)."""
        if nodes is None or len(nodes) == 0:
            self._handle.set_pass_model(team, None)
            return
        self._handle.set_pass_model(team, np.ascontiguousarray(nodes, _core.PASS_NODE_DTYPE))

    def play(self, decide=None) -> tuple[int, int]:
        while True:
            info = self.run_raw()
            if info.reason == _core.RUN_DECISION:
                if decide is None:
                    raise RuntimeError("an external team needs a decide function")
                n = info.n_decisions
                self._actions[:n] = decide(self, self._handle.decisions[:n])
                self.decide_buffered(n)
            elif info.reason == _core.RUN_GAME_OVER:
                return self.score

    def close(self) -> None:
        if self._handle is not None:
            self._handle.close()
        p = self._ext_proc
        if p is not None and p.poll() is None:   # its process group: the start script and its players
            for sig, wait in ((signal.SIGTERM, 3.0), (signal.SIGKILL, None)):
                try:
                    os.killpg(p.pid, sig)
                except ProcessLookupError:
                    break
                try:
                    p.wait(wait)
                    break
                except subprocess.TimeoutExpired:
                    continue
        self.server.stop()

    def __enter__(self) -> "RcssMatch":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _last_line(path: Path) -> str:
    try:
        lines = [ln.strip() for ln in path.read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return ""
    return lines[-1][:200] if lines else ""


def _one_line(e: Exception) -> str:
    return " ".join(str(e).split())
