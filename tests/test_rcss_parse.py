"""The bridge's reading of rcssserver's messages without a server: a transcript recorded from the real
server (tests/data/rcss/, the right team's goalie of a short game against the forward team), every prefix
of its messages, damaged copies, and the preset written as the server's configuration."""

import re
import time
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from tpot import _core
from tpot.match import make_params

TRANSCRIPT = Path(__file__).parent / "data" / "rcss" / "transcript-right-goalie.txt"
LINES = TRANSCRIPT.read_text().splitlines()
KINDS = {1: "init", 2: "sense_body", 3: "see", 4: "hear", 5: "think", 6: "server_param", 7: "player_param",
         8: "player_type", 9: "ok"}


def test_every_message_of_the_transcript_parses_as_its_kind():
    kinds = Counter(KINDS.get(_core.rcss_parse(line.encode()), "?") for line in LINES)
    assert kinds == {"init": 1, "server_param": 1, "player_param": 1, "player_type": 1, "ok": 1,
                     "sense_body": 61, "see": 31, "hear": 9, "think": 61}


def test_every_prefix_parses_or_is_refused_with_a_reason():
    refused = 0
    for line in LINES[4:60]:
        for k in range(len(line)):
            try:
                _core.rcss_parse(line[:k].encode())
            except ValueError as e:
                assert str(e) and "\n" not in str(e)
                refused += 1
    assert refused > 1000


@pytest.mark.parametrize("msg, why", [
    (b"(see 12 ((f c) 1e999 0))", "see: wrong count of numbers"),
    (b'(see 12 ((p "A" 99) 3 4))', "see: uniform number outside 1..11"),
    (b"(see 12 ((f q z) 3 4))", "see: unknown flag"),
    (b"(see 12 ((f c) 3 400))", "see: distance or direction out of range"),
    (b"(sense_body 3 (stamina 1 1))", "sense_body: stamina, speed or head_angle missing"),
    (b"(init x 1 play_on)", "init: no side l or r"),
    (b"(init l 12 play_on)", "init: uniform number outside 1..11"),
    (b"(hear 3 referee)", "hear: no referee message"),
    (b"(server_param (a 1)(b", "parameters: malformed item"),
    (b"(see -4 )", "no time"),
])
def test_a_malformed_message_is_refused_with_its_reason(msg, why):
    with pytest.raises(ValueError, match=f"^{why}$"):
        _core.rcss_parse(msg)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(LINES[4:]), st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 255)), max_size=8),
       st.integers(0, 10**6))
def test_damaged_messages_never_crash_the_parser(line, flips, cut):
    data = bytearray(line.encode())
    for at, byte in flips:
        data[at % len(data)] = byte
    data = bytes(data[:cut % (len(data) + 1)])
    try:
        kind = _core.rcss_parse(data)
    except ValueError as e:
        assert "\n" not in str(e)
    else:
        assert 0 <= kind <= 12


def test_the_preset_as_rcssservers_configuration():
    server = _core.rcss_conf(make_params("rcss-1998"), 0).splitlines()
    assert "server::ball_decay = 0.96" in server and "server::player_size = 0.8" in server
    assert "server::half_time = 300" in server and "server::simulator_step = 100" in server
    assert "server::ball_speed_max = 1000" in server and "server::minpower = -30" in server  # 0 = unlimited
    assert "server::min_dash_power = -30" in server and "server::maxneckang = 0" in server
    assert _core.rcss_conf(make_params("rcss-19"), 0).count("server::ball_decay = 0.94") == 1
    assert _core.rcss_conf(make_params("rcss-19"), 1).splitlines()[0] == "player::player_types = 1"


@pytest.mark.parametrize("overrides, why", [
    ({"pitch_length": 90.0}, "pitch_length = 90: rcssserver fixes it at 105"),
    ({"half_cycles": 305}, "half_cycles = 305 cycles: rcssserver's half_time is whole seconds (100 ms a cycle)"),
])
def test_what_rcssserver_cannot_express_is_refused_in_one_line(overrides, why):
    with pytest.raises(ValueError, match=f"^{re.escape(why)}$"):
        _core.rcss_conf(make_params("rcss-1998", overrides), 0)


def test_the_bridge_is_built_without_the_cores_server():
    """csrc/src/rcss/ and the game on rcssserver see only the players' include path (and csrc/src for
    their own headers): none of the core's server or senses headers."""
    import subprocess
    from test_structure import CXX, ROOT, SRC, players_include_dirs
    if CXX is None:
        pytest.skip("needs a C++ compiler")
    text = (ROOT / "CMakeLists.txt").read_text()
    assert "set(TPOT_RCSS_INCLUDES ${TPOT_PLAYERS_INCLUDES} ${TPOT_SRC})" in text
    assert "target_include_directories(tpot_rcss PRIVATE ${TPOT_RCSS_INCLUDES})" in text
    sources = sorted((SRC / "rcss").glob("*.cpp")) + [SRC / "rcss_game.cpp", SRC / "rcss_api.cpp"]
    for source in sources:
        for inc in re.findall(r'#include\s+"([^"]+)"', source.read_text()):
            assert inc in ("rcss.hpp", "rcss_game.hpp", "rcss/rcss.hpp", "players.hpp", "sensation.hpp",
                           "tpot/tpot.h"), f"{source.name} includes {inc}"
        args = [CXX, "-std=c++17", "-fsyntax-only", "-Wall"] + [f"-I{d}" for d in players_include_dirs()]
        r = subprocess.run(args + [f"-I{SRC}", str(source)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("args, why", [
    (("127.0.0.1", 0, 3, ("a", "b"), 5000), "port 0 outside 1..65535"),
    (("127.0.0.1", 6000, 5, ("a", "b"), 5000), "sides 5 must be 1 (left), 2 (right), 3 (both) or TP_RCSS_ANY_SIDE, "
                                               "with TP_RCSS_TRIVIAL or not"),
    (("127.0.0.1", 6000, 3, ("a b", "b"), 5000), "team 0: name 'a b' may hold only letters, digits, '_' and '-' "
                                                 "(rcssserver's rule)"),
    (("127.0.0.1", 6000, 3, ("a", "b" * 16), 5000), f"team 1: name '{'b' * 16}' must have 1..15 characters"),
    (("127.0.0.1", 6000, 3, ("same", "same"), 5000), "the two teams need different names ('same')"),
    (("127.0.0.1", 6000, 3, ("a", "b"), 50), "timeout_ms 50 outside 100..600000"),
    (("localhost", 6000, 3, ("a", "b"), 5000), "host 'localhost' is not an IPv4 address"),
    (("127.0.0.1", 6000, 3, ("a", "b"), 5000, "/nonexistent/ns"),
     "cannot enter the server's network namespace /nonexistent/ns: No such file or directory"),
])
def test_a_bad_argument_across_the_abi_gets_a_status_and_a_message(args, why):
    from tpot.match import Match, Team
    core = Match(Team("forward"), Team("switching"))
    with pytest.raises(_core.CoreError, match=f"^{re.escape(why)}$") as e:
        _core.RcssHandle(core._def, *args)
    assert e.value.status == ("TP_ERR_STATE" if "namespace" in why else "TP_ERR_ARG")


class FakeServer:
    """A stand-in for rcssserver that replays the transcript to the bridge's 11 clients: init replies from
    a port per client, the transcript's server_param and player_param, then each cycle a sense_body and a
    (think) to every client, and what the clients answer. `bad`: a datagram sent to client 0 at cycle 5;
    `lose_think`: client 0's (think) of cycle 5 is lost on its way (not sent, and no answer awaited);
    `lose_body`: client 0's sense_body of cycle 5 is lost (its think comes, and is answered)."""

    def __init__(self, cycles: int, bad: bytes | None = None, lose_think: bool = False, lose_body: bool = False):
        import socket
        import threading
        self.main = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.main.bind(("127.0.0.1", 0))
        self.main.settimeout(10)
        self.port = self.main.getsockname()[1]
        self.cycles, self.bad, self.answers, self.inits = cycles, bad, [], []
        self.lose_think, self.lose_body = lose_think, lose_body
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        import socket
        params = [ln.encode() + b"\0" for ln in LINES if ln.startswith(("(server_param", "(player_param"))]
        bodies = [ln.encode() + b"\0" for ln in LINES if ln.startswith("(sense_body")]
        clients = []
        try:
            for k in range(11):
                data, addr = self.main.recvfrom(8192)
                self.inits.append(data.rstrip(b"\0").decode())
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                s.bind(("127.0.0.1", 0))
                s.settimeout(10)
                clients.append((s, addr))
                s.sendto(b"(init l %d before_kick_off)\0" % (k + 1), addr)
                if k == 0:
                    for p in params:
                        s.sendto(p, addr)
            for c in range(self.cycles):
                time.sleep(0.05)   # before the kick-off rcssserver sleeps 50 ms between its rounds of thinks
                for k, (s, addr) in enumerate(clients):
                    if not (self.lose_body and c == 5 and k == 0):
                        s.sendto(bodies[c % len(bodies)], addr)
                    if c == 5 and k == 0 and self.bad is not None:
                        s.sendto(self.bad, addr)
                    if not (self.lose_think and c == 5 and k == 0):
                        s.sendto(b"(think)\0", addr)
                row = []
                for k, (s, addr) in enumerate(clients):
                    if self.lose_think and c == 5 and k == 0:
                        continue
                    while True:
                        msg = s.recvfrom(8192)[0].rstrip(b"\0").decode()
                        if msg.endswith("(done)"):
                            row.append(msg)
                            break
                self.answers.append(row)
        except OSError:
            pass


def test_the_bridge_plays_a_recorded_transcript_and_answers_every_think():
    from tpot.match import Match, Team
    core = Match(Team("forward"), Team("idle"), params={"half_cycles": 100})
    fake = FakeServer(cycles=20)
    h = _core.RcssHandle(core._def, "127.0.0.1", fake.port, 1, ("TPOT", "OTHER"), 3000)
    assert h.run(19).cycles_run == 19
    fake.thread.join(5)
    assert fake.inits[0] == "(init TPOT (version 15) (goalie))" and fake.inits[1] == "(init TPOT (version 15))"
    assert len(fake.answers) == 19 and all(len(row) == 11 for row in fake.answers)
    assert all(a.startswith("(move ") for a in fake.answers[0])      # placed for the kick-off at the first think
    h.close()


def test_a_malformed_datagram_mid_game_fails_it_in_one_line():
    from tpot.match import Match, Team
    core = Match(Team("forward"), Team("idle"), params={"half_cycles": 100})
    fake = FakeServer(cycles=20, bad=b"(see 5 ((f c) 3\0")
    h = _core.RcssHandle(core._def, "127.0.0.1", fake.port, 1, ("TPOT", "OTHER"), 3000)
    with pytest.raises(_core.CoreError) as e:
        h.run(19)
    assert str(e.value) == ("player 0: a malformed see message from the server at cycle 0 (see: truncated object): "
                            "'(see 5 ((f c) 3...'")
    assert e.value.status == "TP_ERR_STATE"
    with pytest.raises(_core.CoreError, match="^player 0: a malformed see"):   # the game stays failed
        h.run(1)
    h.close()


def test_a_lost_think_fails_the_game_in_one_line_at_the_timeout():
    # rcssserver's (think) to one client never arrives: the bridge, which answers a cycle once all its
    # clients were asked, waits for it no longer than its timeout and fails the game in one line (a league
    # then records the game as failed, and --resume plays it again). docs/fidelity.md says why it does not
    # carry on as librcsc does.
    from tpot.match import Match, Team
    core = Match(Team("forward"), Team("idle"), params={"half_cycles": 100})
    fake = FakeServer(cycles=20, lose_think=True)
    h = _core.RcssHandle(core._def, "127.0.0.1", fake.port, 1, ("TPOT", "OTHER"), 1500)
    t0 = time.perf_counter()
    with pytest.raises(_core.CoreError) as e:
        h.run(19)
    assert time.perf_counter() - t0 < 4.0
    assert str(e.value) == "no (think) from the server for 1.5 s (cycle 0): it hangs or is gone"
    assert e.value.status == "TP_ERR_STATE"
    assert [len(row) for row in fake.answers] == [11] * 5          # every think before the lost one answered
    h.close()



def test_a_lost_sense_body_is_carried_on():
    # A client's sense_body of cycle 5 never arrives, its think does: that player thinks on what it knew
    # (its body dead-reckoned, as between sights), as a librcsc client would, and every think is answered.
    from tpot.match import Match, Team
    core = Match(Team("forward"), Team("idle"), params={"half_cycles": 100})
    fake = FakeServer(cycles=20, lose_body=True)
    h = _core.RcssHandle(core._def, "127.0.0.1", fake.port, 1, ("TPOT", "OTHER"), 3000)
    assert h.run(19).cycles_run == 19
    fake.thread.join(5)
    assert len(fake.answers) == 19 and all(len(row) == 11 for row in fake.answers)
    h.close()
