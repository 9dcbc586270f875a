"""The ABI describes itself, and the binding holds: enum and struct tables against the header and the
library, statuses, close and the context manager, one thread per match, integers range-checked before
they reach C, and random arguments at every public entry point (also run under ASan/UBSan by
tools/bootstrap.sh test)."""

import ctypes
import gc
import math
import re
import threading
import weakref
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from tpot import _core, passdt
from tpot._core import CoreError
from tpot.match import Match, Team

HEADER = (Path(__file__).resolve().parents[1] / "csrc/include/tpot/tpot.h").read_text()
SHORT = {"half_cycles": 40}


# ---- the tables against the header ---------------------------------------------------------------

def header_lists() -> dict[str, list[tuple[str, int, str]]]:
    """Every X-macro list of tpot.h: its name -> [(constant, value, name)], as the header spells them."""
    lists = {}
    for m in re.finditer(r"#define (TP_\w+_LIST)\(X\)((?:.*\\\n)*.*)", HEADER):
        body = re.sub(r"/\*.*?\*/", "", m.group(2).replace("\\\n", "\n"))
        lists[m.group(1)] = [(c, v, n) for c, v, n in re.findall(r"X\((\w+),\s*([\w]+),\s*\"?([^\")]*)\"?\)", body)]
    return lists


def header_structs() -> dict[str, list[str]]:
    """Every typedef struct of tpot.h: its name -> its field names in order."""
    out = {}
    for m in re.finditer(r"typedef struct (tp_\w+) \{(.*?)\} \1;", HEADER, re.S):
        body = re.sub(r"/\*.*?\*/", "", m.group(2), flags=re.S)
        body = re.sub(r"#define.*|#include.*|#undef.*", "", body)
        names = []
        for decl in body.split(";"):
            decl = re.sub(r"\[[^\]]*\]", "", decl).strip()
            if decl and not decl.startswith("TP_PARAM"):
                names += [re.search(r"(\w+)\s*$", piece).group(1) for piece in decl.split(",")]
        out[m.group(1)] = [n for n in names if n]
    return out


def test_every_enum_of_the_header_is_in_the_library_table():
    lists = header_lists()
    listed = re.findall(r"X\((tp_\w+), (TP_\w+_LIST)\)", re.search(r"#define TP_ENUM_LIST\(X\)((?:.*\\\n)*.*)",
                                                                    HEADER).group(1))
    assert [t for t, _ in listed][:3] == ["tp_limit", "tp_status", "tp_preset"]
    assert {lst for _, lst in listed} == set(lists) - {"TP_ENUM_LIST", "TP_STRUCT_LIST"}
    expected = []
    for type_name, lst in listed:
        for constant, value, name in lists[lst]:
            value = _core.CONSTANTS[value] if not value.lstrip("-").isdigit() else int(value)
            expected.append((type_name, constant, name, value))
    assert [tuple(e) for e in _core.ENUM_ITEMS] == expected
    # today's constants keep their values (other code names them)
    assert _core.CONSTANTS["TP_MODE_KICK_OFF"] == 2 and _core.CONSTANTS["TP_TEAM_EXTERNAL"] == 5
    assert _core.CONSTANTS["TP_OUTCOME_CUT"] == 4 and _core.CONSTANTS["TP_ERR_STATE"] == 4
    assert _core.CONSTANTS["TP_NUM_PLAYERS"] == 22 and _core.CONSTANTS["TP_ABI_VERSION"] == _core.ABI_VERSION


def test_the_python_names_come_from_the_library():
    assert _core.MODE_NAMES[3] == "kick_in" and _core.MODE["time_over"] == 8
    assert _core.TEAM_KINDS == {"commands": 0, "idle": 1, "random": 2, "switching": 3, "forward": 4, "external": 5}
    assert _core.SCRIPTED_KINDS == ("idle", "random", "switching", "forward")
    assert _core.EVENT_NAMES[8] == "decision" and _core.RUN_REASONS == ("cycles", "decision", "game_over")
    assert _core.OUTCOME_CASE_NAMES == {1: "out", 2: "return", 3: "t_lim", 4: "cut"}
    assert _core.PRESETS == {"rcss-1998": 0, "rcss-19": 1} and _core.VIEW_MODES["wide"] == 2
    assert (_core.CMD_NONE, _core.CMD_KICK, _core.CMD_MOVE) == (0, 3, 5)


def test_status_names_and_messages_are_exported():
    assert _core.lib.tp_status_name(3) == b"TP_ERR_RANGE" and _core.lib.tp_status_name(99) == b"TP_UNKNOWN"
    assert _core.lib.tp_status_message(4) == b"call not allowed in this state"
    assert _core.lib.tp_status_message(99) == b"unknown status"
    assert _core.STATUS_NAMES[2] == "TP_ERR_ARG" and _core.STATUS_MESSAGES[5] == "out of memory"
    item = _core._EnumItemC()
    assert _core.lib.tp_enum_item_get(_core.lib.tp_enum_item_count(), ctypes.byref(item)) == 3   # TP_ERR_RANGE
    assert _core.lib.tp_field_info_get(-1, ctypes.byref(_core._FieldInfoC())) == 3
    assert _core.lib.tp_struct_info_get(0, None) == 1                                           # TP_ERR_NULL


def test_every_struct_of_the_header_has_its_field_table():
    structs = header_structs()
    assert set(structs) == set(_core.STRUCTS)
    params = [p.name for p in sorted(_core.PARAMS, key=lambda p: p.offset)]
    for name, info in _core.STRUCTS.items():
        assert [f.name for f in info.fields] == (params if name == "tp_params" else structs[name]), name
        end = 0
        for f in info.fields:                   # the fields tile the struct: no field is missing
            sizes = {"f64": 8, "u64": 8, "str": 8, "i16": 2, "f32": 4, "i32": 4}
            align = sizes[f.type] if f.type in sizes else _core.STRUCTS[f.type].align
            assert f.offset == -(-end // align) * align, (name, f.name)
            end = f.offset + f.size
        assert -(-end // info.align) * info.align == info.size == _core.lib.tp_sizeof(list(_core.STRUCTS).index(name))


def test_the_ctypes_structures_are_laid_out_from_the_table():
    s = _core.STRUCTS["tp_state"]
    pos = next(f for f in s.fields if f.name == "player_pos")
    assert (pos.type, pos.shape, pos.unit, pos.size) == ("f32", (22, 2), "m", 22 * 2 * 4)
    assert _core.State.player_pos.offset == pos.offset and ctypes.sizeof(_core.State) == s.size
    assert _core.State.UNITS["ball_vel"] == "m/cycle" and _core.Frame.UNITS["pos"] == "cm"
    team = {f.name: f for f in _core.STRUCTS["tp_match_def"].fields}["team"]
    assert (team.type, team.shape) == ("tp_team_def", (2,))
    assert _core.MatchDef.seed.offset == -(-(team.offset + team.size) // 8) * 8   # at the u64's alignment
    assert _core.DECISION_DTYPE.itemsize == _core.lib.tp_sizeof(list(_core.STRUCTS).index("tp_decision"))
    # the handle is a typed pointer: an untyped one is refused by ctypes before it reaches C
    with pytest.raises(ctypes.ArgumentError):
        _core.lib.tp_match_hash(ctypes.c_void_p(0))


def test_state_and_range_errors_have_their_status():
    m = Match(Team("external"), Team("random"), seed=1, params=SHORT)
    info = m.run()
    assert info.reason == "decision"
    with pytest.raises(CoreError, match=r"^\d+ decisions are pending: answer them with tp_match_decide first$") as e:
        m.run()
    assert e.value.status == "TP_ERR_STATE"
    with pytest.raises(CoreError, match="decisions are pending") as e:
        m.step()
    assert e.value.status == "TP_ERR_STATE"
    with pytest.raises(CoreError, match=r"action 99 outside 0\.\.7") as e:
        m.decide([99] * info.n_decisions)
    assert e.value.status == "TP_ERR_RANGE"
    with pytest.raises(CoreError, match=r"^player index 22 out of range 0\.\.21$") as e:
        m.world_model(22)
    assert e.value.status == "TP_ERR_RANGE"
    with pytest.raises(CoreError, match="play mode 9 is not a tp_mode") as e:
        m._handle.trainer_mode(9, -1)
    assert e.value.status == "TP_ERR_RANGE"
    m.decide([0] * info.n_decisions)
    with pytest.raises(CoreError, match="0 decisions are pending, but 1 answers were given") as e:
        m.decide([0])
    assert e.value.status == "TP_ERR_STATE"
    m.play(lambda match, ds: [0] * len(ds))
    with pytest.raises(CoreError, match="the game is over") as e:
        m.set_play_mode("play_on")
    assert e.value.status == "TP_ERR_STATE"
    with pytest.raises(CoreError, match="kind commands: drive it with tp_match_step") as e:
        Match(Team("commands"), Team("random")).run()
    assert e.value.status == "TP_ERR_STATE"


# ---- close, the context manager ------------------------------------------------------------------

def test_close_and_the_context_manager():
    with Match("random", "switching", seed=2, params=SHORT) as m:
        m.step(cycles=5)
        handle = weakref.ref(m._handle)
        assert not m.closed and m.cycle == 5
    assert m.closed
    gc.collect()
    assert handle() is None                       # the core's match is gone at once
    for call in (lambda: m.step(), lambda: m.run(), lambda: m.hash, lambda: m.cycle, lambda: m.events(),
                 lambda: m.world_model(0), lambda: m.decide([]), lambda: m.decisions, lambda: m.state.ball_pos,
                 lambda: m.state.cycle, lambda: m.place_ball(0, 0), lambda: m.recording(), lambda: m.score):
        with pytest.raises(CoreError, match="^the match is closed$") as e:
            call()
        assert e.value.status == "TP_ERR_STATE"
    m.close()                                     # idempotent
    assert m.targets(0).shape == (8, 2)           # what lives in Python only still answers


def test_a_view_taken_before_close_never_reads_freed_memory():
    m = Match("random", "random", seed=3, params=SHORT)
    m.step(cycles=7)
    pos, last = m.state.player_pos, m.state.player_pos.copy()
    handle = weakref.ref(m._handle)
    m.close()
    gc.collect()
    assert handle() is not None and (pos == last).all()    # the view keeps the memory, showing the last state
    del pos
    gc.collect()
    assert handle() is None


def test_the_decision_loops_fast_paths_read_and_write_the_same_memory():
    """DecisionSlots reads every field of every live decision as the structured records hold it (the same
    memory, no copy); outcome_rows() drains what outcomes() would, as tuples; answer_buffers() and
    decide_buffered(n) answer as decide() does, and a value outside int32 is refused as it is written."""
    from tpot.match import DecisionSlots
    a, b = (Match(Team("external"), "switching", seed=5, params={"half_cycles": 600}) for _ in range(2))
    slots = a.decision_slots
    assert slots is a.decision_slots and slots.records is a.decisions
    actions, features = a.answer_buffers()
    checked = 0
    while True:
        ia, ib = a.run_raw(), b.run_raw()
        assert (ia.reason, ia.n_decisions, ia.n_outcomes) == (ib.reason, ib.n_decisions, ib.n_outcomes)
        rows, recs = a.outcome_rows(1), b.outcomes(1)        # capacity 1: drained in several calls
        assert rows == recs.tolist() and len(rows) == ib.n_outcomes
        if ia.reason == _core.RUN_GAME_OVER:
            break
        n = ia.n_decisions
        for k in range(n):
            rec = a.decisions[k]
            for name in _core.DECISION_DTYPE.names:
                field = np.asarray(rec[name])
                if field.shape:
                    assert slots.floats(k, name, field.size) == field.reshape(-1).tolist(), name
                else:
                    assert getattr(slots, name)[k] == field.item(), name
            actions[k], features[k] = (k + checked) % 8, k
        checked += n
        a.decide_buffered(n)
        b.decide([(k + checked - n) % 8 for k in range(n)], list(range(n)))
    assert checked > 20 and a.hash == b.hash and a.score == b.score
    with pytest.raises(ValueError, match="dt_success has 16 values, not 17"):
        slots.floats(0, "dt_success", 17)
    with pytest.raises(ValueError):
        actions[0] = 2 ** 31
    with pytest.raises(ValueError, match=r"^n must be within \[0, 22\], got 23$"):
        a.decide_buffered(23)
    with pytest.raises(ValueError, match="^decision field y is not made of aligned int32 or float32 values$"):
        DecisionSlots(np.zeros(2, [("x", np.int32), ("y", np.float64)]))


# ---- one thread per match ------------------------------------------------------------------------

def test_a_match_refuses_a_second_thread():
    m = Match("random", "random", seed=4, params=SHORT)
    errors = []

    def other():
        try:
            m.run(max_cycles=10)
        except CoreError as e:
            errors.append(e)

    t = threading.Thread(target=other)
    t.start()
    t.join()
    assert len(errors) == 1 and errors[0].status == "TP_ERR_STATE"
    assert re.fullmatch(r"this match belongs to thread \d+ and was called from thread \d+: a match may be used by "
                        r"one thread only \(make one match per thread\)", str(errors[0]))
    m.run(max_cycles=10)                          # its own thread still may
    assert m.cycle == 10


def test_separate_matches_in_separate_threads():
    def play(seed, out):
        m = Match("random", "switching", seed=seed, params={"half_cycles": 300})
        m.play()
        out[seed] = (m.score, m.hash)

    serial, threaded = {}, {}
    for s in (1, 2, 3):
        play(s, serial)
    threads = [threading.Thread(target=play, args=(s, threaded)) for s in (1, 2, 3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert threaded == serial


# ---- integers at the boundary --------------------------------------------------------------------

def test_integers_that_would_wrap_are_refused_with_their_range():
    m = Match("commands", "commands", seed=0, params=SHORT)
    with pytest.raises(ValueError, match=r"^player must be within \[-2147483648, 2147483647\], got 4294967299$"):
        m.world_model(2 ** 32 + 3)
    with pytest.raises(ValueError, match=r"^t_lim_cycles must be within \[-2147483648, 2147483647\], got 4294967596$"):
        Match(Team("external", t_lim_cycles=2 ** 32 + 300), "random")
    with pytest.raises(ValueError, match=r"^seed must be within \[0, 18446744073709551615\], got -1$"):
        Match("random", "random", seed=-1)
    with pytest.raises(ValueError, match=r"^max_cycles must be within \[-2147483648, 2147483647\], got 2147483648$"):
        Match("random", "random").run(2 ** 31)
    with pytest.raises(ValueError, match=r"^cycles must be within \[-2147483648, 2147483647\], got -2147483649$"):
        Match("random", "random").step(cycles=-2 ** 31 - 1)
    with pytest.raises(ValueError, match=r"^player must be an integer, got 1\.5$"):
        m.place_player(1.5, 0, 0)
    with pytest.raises(ValueError, match=r"^active position must be within \[0, 10\], got 11$"):
        Team("random", active=[0, 11]).fill(_core.new_match_def().team[0], (1.0, 1.0))
    with pytest.raises(ValueError, match=r"^players must be within \[-2147483648, 2147483647\]$"):
        m.world_models(np.array([2 ** 40]))
    with pytest.raises(ValueError, match=r"^first must be within \[0, 9223372036854775807\], got -1$"):
        _core.run_drills(_core.new_drill_def(), -1, 1)
    with pytest.raises(ValueError, match=r"^n must be within \[0, 4194304\], got 4294967296$"):
        _core.run_drills(_core.new_drill_def(), 0, 2 ** 32)
    e = Match(Team("external"), "random", seed=1, params=SHORT)
    n = e.run().n_decisions
    with pytest.raises(ValueError, match=r"^actions and features must be integers within \[-2147483648, 2147483647\]: "
                                         r"Python integer 4294967296 out of bounds for int32$"):
        e.decide([2 ** 32] * n)
    with pytest.raises(ValueError, match=r"^actions must be within \[-2147483648, 2147483647\]$"):
        e.decide(np.full(n, 2 ** 32 + 1, np.int64))       # numpy would have wrapped it to action 1
    e.decide(np.zeros(n, np.int64))


# ---- random arguments at every entry point -------------------------------------------------------

INTS = st.one_of(st.integers(-3, 30), st.integers(-2 ** 70, 2 ** 70), st.sampled_from([2 ** 31, -2 ** 31 - 1, 2 ** 32 + 3,
                                                                                       2 ** 63, 2 ** 64]))
FLOATS = st.one_of(st.floats(-200, 200), st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300]))
ARGS = st.one_of(INTS, FLOATS, st.booleans(), st.none(), st.text(max_size=3))


def _entry_points(m: Match, ext: Match):
    return [
        ("world_model", lambda a: m.world_model(a[0])),
        ("world_models", lambda a: m.world_models(a[:2])),
        ("place_ball", lambda a: m.place_ball(*a[:4])),
        ("place_player", lambda a: m.place_player(*a[:6])),
        ("set_play_mode", lambda a: m.set_play_mode(a[0] if isinstance(a[0], str) else "play_on", a[1])),
        ("set_play_mode_name", lambda a: m.set_play_mode(a[0], -1)),
        ("targets", lambda a: m.targets(a[0])),
        ("step", lambda a: m.step(cycles=a[0] if not isinstance(a[0], int) or a[0] < 50 else 3)),
        ("step_buffer", lambda a: m.step(Match.commands(2), cycles=a[0])),
        ("run", lambda a: ext.run(a[0] if not isinstance(a[0], int) or a[0] < 50 else 5)),
        ("decide", lambda a: ext.decide(list(a[:ext._run_info.n_decisions]))),
        ("decide_features", lambda a: ext.decide([0] * ext._run_info.n_decisions,
                                                 list(a[:ext._run_info.n_decisions]))),
        ("decide_buffered", lambda a: ext.decide_buffered(a[0])),
        ("pass_attributes", lambda a: ext.pass_attributes(a[0])),
        ("set_pass_model", lambda a: m.set_pass_model(a[0], None)),
        ("events", lambda a: m.events(a[0] if not isinstance(a[0], int) or a[0] < 10 ** 4 or a[0] > 1 << 30 else 8)),
        ("outcomes", lambda a: ext.outcomes(a[0] if not isinstance(a[0], int) or a[0] > 1 << 30 else 8)),
        ("outcome_rows", lambda a: ext.outcome_rows(a[0] if not isinstance(a[0], int) or a[0] > 1 << 30 else 8)),
        ("match", lambda a: Match(Team("random", goalie=a[0], t_lim_cycles=a[1], sample_cycles=a[2],
                                       switch_interval_cycles=a[3], active=[a[4]] if isinstance(a[4], int) else None),
                                  "random", seed=a[5], params=SHORT).close()),
        ("drills", lambda a: passdt.run_drills(passdt.DrillConfig(seed=a[0], n_mates=(a[1], a[2]), n_opps=(1, 2),
                                                                  warmup_cycles=a[3], pressure_percent=a[4]),
                                               2 if not isinstance(a[5], int) else a[5] % 3)),
        ("run_drills", lambda a: _core.run_drills(_core.new_drill_def(), a[0], a[1] if not isinstance(a[1], int) or
                                                   a[1] < 0 or a[1] > 1 << 22 else a[1] % 3)),
    ]


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(ARGS, min_size=6, max_size=6))
def test_random_arguments_end_in_a_return_or_a_clear_error(args):
    m = Match("commands", "commands", seed=1, params=SHORT)
    ext = Match(Team("external"), "random", seed=1, params=SHORT)
    ext.run()
    for name, call in _entry_points(m, ext):
        try:
            call(args)
        except (ValueError, CoreError) as e:
            assert str(e), name
        except TypeError as e:            # the call itself was malformed (wrong arity): not the ABI's concern
            assert "argument" in str(e), (name, e)
