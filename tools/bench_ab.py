#!/usr/bin/env python3
"""A/B timing of two builds of the core in one process, for changes that must not slow it down.

    python tools/bench_ab.py OLD.so NEW.so [--repeats 15]

Loads both libraries with ctypes (only the C ABI: each library's own sizes and default defs, so the
two may differ in struct layout) and plays the workloads of `tools/bench.py core` and `match` on each,
alternating old and new run by run (old, new / new, old / ...). Times are the thread's CPU time, not wall
time, because these machines are shared; each figure is a median, and `*_new_over_old` is the median of
the paired ratios. `same_games` says whether both libraries played every game to the same state hash (a
refactoring should). The last line printed is one JSON object.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import statistics
import time

import numpy as np

CYCLES = 6000
COMMAND = np.dtype([("kind", "<i4"), ("a", "<f4"), ("b", "<f4"), ("neck", "<f4")])
KIND = {"commands": 0, "random": 2, "switching": 3, "external": 5}
SIZEOF_PARAMS, SIZEOF_TEAM_DEF, SIZEOF_MATCH_DEF = 0, 1, 2
MODE_PLAY_ON, RUN_GAME_OVER = 1, 2


class Core:
    def __init__(self, path: str):
        self.lib = lib = ctypes.CDLL(path)
        lib.tp_sizeof.restype = ctypes.c_size_t
        lib.tp_sizeof.argtypes = [ctypes.c_int32]
        lib.tp_match_create.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p), ctypes.c_char_p,
                                        ctypes.c_size_t]
        lib.tp_match_step.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int32]
        lib.tp_match_run.argtypes = [ctypes.c_void_p, ctypes.c_int32, ctypes.c_void_p]
        lib.tp_match_decide.argtypes = [ctypes.c_void_p, ctypes.c_int32, ctypes.c_void_p, ctypes.c_void_p]
        lib.tp_match_trainer_mode.argtypes = [ctypes.c_void_p, ctypes.c_int32, ctypes.c_int32]
        lib.tp_match_hash.restype = ctypes.c_uint64
        lib.tp_match_hash.argtypes = [ctypes.c_void_p]
        lib.tp_match_destroy.argtypes = [ctypes.c_void_p]
        self.params = lib.tp_sizeof(SIZEOF_PARAMS)
        self.team_def = lib.tp_sizeof(SIZEOF_TEAM_DEF)
        self.match_def = lib.tp_sizeof(SIZEOF_MATCH_DEF)

    def create(self, home: str, away: str, seed: int) -> ctypes.c_void_p:
        d = ctypes.create_string_buffer(self.match_def)
        assert self.lib.tp_match_def_default(d, 0) == 0
        for k, kind in enumerate((home, away)):   # tp_team_def.kind is its first field
            ctypes.c_int32.from_buffer(d, self.params + k * self.team_def).value = KIND[kind]
        ctypes.c_uint64.from_buffer(d, (self.params + 2 * self.team_def + 7) // 8 * 8).value = seed
        h = ctypes.c_void_p()
        err = ctypes.create_string_buffer(256)
        assert self.lib.tp_match_create(d, ctypes.byref(h), err, 256) == 0, err.value
        return h

    def finish(self, h, t0: float) -> tuple[float, int]:
        dt = time.thread_time() - t0
        state = self.lib.tp_match_hash(h)
        self.lib.tp_match_destroy(h)
        return dt, state


def script(seed: int) -> np.ndarray:
    """tools/bench.py's fixed random script: every player dashes, turns or kicks every cycle."""
    rng = np.random.default_rng(seed)
    c = np.zeros((CYCLES, 22), COMMAND)
    c["kind"] = rng.integers(1, 4, size=c.shape)
    dash, turn, kick = rng.uniform(-30, 100, c.shape), rng.uniform(-180, 180, c.shape), rng.uniform(0, 100, c.shape)
    c["a"] = np.where(c["kind"] == 1, dash, np.where(c["kind"] == 2, turn, kick))
    c["b"] = rng.uniform(-180, 180, c.shape)
    return c


def core_game(core: Core, seed: int, commands: np.ndarray):
    h = core.create("commands", "commands", seed)
    core.lib.tp_match_trainer_mode(h, MODE_PLAY_ON, -1)
    t0 = time.thread_time()
    assert core.lib.tp_match_step(h, commands.ctypes.data, CYCLES) == 0
    return core.finish(h, t0)


def played_game(core: Core, seed: int, home: str):
    """A full game against the switching team; an external home team gets uniformly random answers."""
    h = core.create(home, "switching", seed)
    rng = np.random.default_rng(seed)
    info = (ctypes.c_int32 * 4)()
    t0 = time.thread_time()
    while True:
        assert core.lib.tp_match_run(h, 1 << 30, info) == 0
        if info[0] == RUN_GAME_OVER:
            return core.finish(h, t0)
        n = info[2]
        answers = (ctypes.c_int32 * n)(*(int(a) for a in rng.integers(0, 8, n)))
        assert core.lib.tp_match_decide(h, n, answers, None) == 0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--repeats", type=int, default=15)
    args = ap.parse_args()
    cores = {"old": Core(args.old), "new": Core(args.new)}
    commands = script(1)
    games = {"core": lambda c, r: core_game(c, r, commands),
             "native": lambda c, r: played_game(c, r, "random"),
             "driven": lambda c, r: played_game(c, r, "external")}
    times = {k: {g: [] for g in games} for k in cores}
    same = True
    for r in range(args.repeats):
        for g, play in games.items():
            states = {}
            for k in ("old", "new") if r % 2 == 0 else ("new", "old"):
                dt, states[k] = play(cores[k], r)
                times[k][g].append(dt)
            same &= states["old"] == states["new"]
    out = {"benchmark": "ab", "repeats": args.repeats, "same_games": same}
    for g in games:
        for k in cores:
            out[f"{g}_ms_{k}"] = round(statistics.median(times[k][g]) * 1000, 1)
        out[f"{g}_new_over_old"] = round(statistics.median(
            [n / o for n, o in zip(times["new"][g], times["old"][g])]), 3)
    print("core: the scripted 6000-cycle game; native: random vs switching; driven: external vs switching")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
