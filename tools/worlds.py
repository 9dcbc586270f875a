"""The worlds of issue 29's map: the free choices no source settles, each a switch of the shipped leagues.

A world is one value of each choice below; ``league_sets(world, league, models)`` turns it into the
``--set`` overrides of a league file, for the teams that league has. The main world is the shipped default:
its choices are what the shipped files say (tournaments/teams/*.yaml, params.inc, tpot/data/pass_dt.json),
so its overrides are empty. docs/claims-map.md says what each choice is and why it is free.

- ``passing``: the switching team's receiver up its side, by a clear kick line (``clear-line``, the
  reconstruction of issue 14) or by its pass model (``pass-model``: CMUnited's players chose receivers with
  their pass tree, client.conf's use_DT and the PC_DT_Thresh pass choice);
- ``contested``: a player whose ball an opponent can reach within a cycle decides at once (``at-once``:
  the quickest release, CMUnited's BestKickModeAbs) or first turns the ball away from that opponent for up
  to HOLD_CYCLES cycles and decides once it has room (``secure``: CMUnited's hold_ball), for every player;
- ``empty``: a TPOT-RL team whose filter W empties B(s) takes a random action (``random``) or the rough
  Q estimates of the filtered actions (``estimate``), the paper's two options;
- ``goal_label``: the pass tree's label of the kick at the opponent goal: a success when it scores
  (``shot``) or when the ball reaches the point it is aimed at (``pass``).
"""

from __future__ import annotations

import itertools
import subprocess
import sys
from pathlib import Path

HOLD_CYCLES = 4   # "secure": CMUnited's config has time_for_full_rotation 12; hold_ball's "room" is 12 / 3 cycles

CHOICES = {
    "passing": ("clear-line", "pass-model"),
    "contested": ("at-once", "secure"),
    "empty": ("random", "estimate"),
    "goal_label": ("shot", "pass"),
}

# The shipped default (the "main world" commit fixed it before any Fig. 2(b) league was played on it).
MAIN = {"passing": "pass-model", "contested": "secure", "empty": "random", "goal_label": "shot"}

FILTERING_TEAMS = ("tpot-dt-w1", "tpot-heur")    # the Fig. 2(b) teams whose W can empty B(s)
DT_TEAMS = ("tpot-dt-w1", "tpot-dt-wu")          # the Fig. 2(b) teams with e = DT


def all_worlds() -> list[dict]:
    """Every combination of the choices, the main world first."""
    worlds = [dict(zip(CHOICES, values)) for values in itertools.product(*CHOICES.values())]
    worlds.sort(key=lambda w: w != MAIN)
    return worlds


def name(world: dict) -> str:
    return "-".join(world[k] for k in CHOICES)


def parse(text: str) -> dict:
    """A world from its name, or from "key=value,..." over the main world."""
    if text and "=" not in text:
        for world in all_worlds():
            if name(world) == text:
                return world
        raise ValueError(f"no world is named {text!r} (names are {'-'.join('|'.join(v) for v in CHOICES.values())})")
    world = dict(MAIN)
    for item in filter(None, text.split(",")):
        key, _, value = item.partition("=")
        if key not in CHOICES or value not in CHOICES[key]:
            raise ValueError(f"world {text!r}: {item!r} is not one of "
                             + "; ".join(f"{k}={'|'.join(v)}" for k, v in CHOICES.items()))
        world[key] = value
    return world


def league_sets(world: dict, teams: set[str], models: dict[str, Path]) -> list[str]:
    """The --set overrides that play `world` with a league whose teams are `teams` (names). `models` maps a
    goal label to its pass model file; the main world's label is the shipped default model."""
    sets = []
    if world["contested"] != MAIN["contested"]:
        sets.append(f"physics.hold_contested={HOLD_CYCLES if world['contested'] == 'secure' else 0}")
    if "switching" in teams and world["passing"] != MAIN["passing"]:
        sets.append(f"teams.switching.passing={world['passing']}")
    model = None if world["goal_label"] == MAIN["goal_label"] else str(models[world["goal_label"]])
    if model:
        for t in DT_TEAMS:
            if t in teams:
                sets.append(f"teams.{t}.pass_model={model}")
        if "switching" in teams and world["passing"] == "pass-model":
            sets.append(f"teams.switching.pass_model={model}")
    if world["empty"] != MAIN["empty"]:
        for t in FILTERING_TEAMS:
            if t in teams:
                sets.append(f"teams.{t}.empty={world['empty']}")
    return sets


def team_key(world: dict, team: str) -> tuple:
    """The choices a Fig. 2(b) team's games against the switching team depend on: two worlds with the same
    key play that team's runs identically (same seeds), so the map plays them once."""
    key = {"contested": world["contested"], "passing": world["passing"]}
    if team in DT_TEAMS or world["passing"] == "pass-model":
        key["goal_label"] = world["goal_label"]
    if team in FILTERING_TEAMS:
        key["empty"] = world["empty"]
    return tuple(sorted(key.items()))


def ensure_models(labels, folder: Path, workers: int = 2) -> dict[str, Path]:
    """The pass model of each goal label other than the main world's, trained into `folder` as the shipped
    one is (tpot-train-pass-dt's defaults: 100,000 drills, seed 1998) unless it is there already."""
    models = {}
    for label in sorted(set(labels) - {MAIN["goal_label"]}):
        path = folder / f"pass_dt_goal-{label}.json"
        if not path.is_file():
            folder.mkdir(parents=True, exist_ok=True)
            cmd = [sys.executable, "-m", "tpot.passdt", "--goal-label", label, "--out", str(path),
                   "--workers", str(workers), "--no-progress"]
            with open(folder / f"pass_dt_goal-{label}.log", "w", encoding="utf-8") as log:
                if subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode != 0:
                    sys.exit(f"worlds: {' '.join(cmd)} failed; see {folder / f'pass_dt_goal-{label}.log'}")
        models[label] = path
    return models
