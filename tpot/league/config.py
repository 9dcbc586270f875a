"""A league file, validated into a :class:`League` (docs/league.md describes every key, with examples).

    name: quickstart                  # default: the file's stem
    seed: 1                           # one seed for the whole league (numpy SeedSequence)
    preset: rcss-1998                 # physics preset (tpot.match); rcss-19 is today's server
    game_cycles: 6000                 # cycles per game (two halves); 6000 = a 10-minute game
    physics: {ball_decay: 0.94}       # parameter overrides (tpot.match.param_table)
    teams:
      learner: teams/tpot-u1.yaml     # a team file, relative to this file
      heur: {include: teams/tpot-heur.yaml, alpha: 0.05}   # a team file with overrides
      random: {kind: random}          # inline
    phases:
      training: {games: 160}          # learning on; the games of a run are one continuous run
      evaluation: {games: 40}         # learning frozen (greedy)
    pairings:
      pairs: [[learner, random], [heur, random]]   # or round_robin: all (or a list), sides: both | one
    repeats: 1                        # runs per pairing
    replays: {training: [0, -1], evaluation: [0]}   # games to record (tools/replay.py); runs: [...] to choose

Team files hold ``kind`` and the fields of that kind's spec dataclass (:data:`tpot.league.kinds.TEAM_KINDS`),
and may ``include`` another team file whose keys they override. Errors are one line,
``FILE:LINE: where: what is wrong``, raised as :class:`~tpot.league.yamlio.ConfigError`; nothing is
written while loading.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import re
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from .. import _core
from ..match import make_params
from ..reward import RewardConfig

from .fields import Context, coerce, got, required, settable_fields, to_plain
from .kinds import R_O_NAMES, TEAM_KINDS
from .schedule import Pairings, pairings as pairing_records
from .yamlio import ConfigError, Loc, YDict, YList, display_path, parse_yaml, read_yaml, suggest

LEAGUE_KEYS = ("name", "description", "seed", "preset", "server", "game_cycles", "physics", "teams", "phases", "pairings",
               "repeats", "replays", "paper_figure")
R_O_DEFAULTS = {k: getattr(RewardConfig(), k) for k in R_O_NAMES}   # what an r_o entry left out is
PAPER_FIGURES = ("fig2a", "fig2b")         # the paper's figures a league reproduces (its report draws them so)
TEAM_META_KEYS = ("kind", "include", "description")
PHASES = {"training": True, "evaluation": False}       # phase -> learning on; played in this order
PHASE_KEYS = ("games",)
SERVERS = ("core", "rcssserver")   # core: the core's own server; rcssserver: the real one (tpot.rcss)
PAIRING_KEYS = ("round_robin", "pairs", "sides")
REPLAY_KEYS = (*PHASES, "runs")
SIDES = ("both", "one")
NAME_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]{0,39}")
NAME_RULE = "letters, digits, '-' and '_', at most 40, starting with a letter or digit"
MAX_GAMES = 1_000_000
MAX_REPEATS = 10_000
SEED_MAX = 2 ** 63 - 1
MAX_INCLUDE_DEPTH = 16
MAX_TEAMS = 1_000               # teams in one league
MAX_ROUND_ROBIN = 100           # teams in a round robin: 9,900 runs with both sides
MAX_RUNS = 100_000              # runs (pairings x repeats) in one league
MAX_LIST = 5_000                # items in one list of a league file (pairs, replays' games and runs)


@dataclass(frozen=True)
class TeamEntry:
    """One team of a league: its name, kind, the spec built from its YAML, and where it came from."""

    name: str
    kind: str
    spec: Any                 # the kind's spec dataclass (e.g. tpot.teams.TPOTSpec)
    fields: dict              # the YAML-settable fields of the spec, all of them, as the spec holds them
    source: str | None        # the team file it was read from (as errors show it), None when inline


@dataclass(frozen=True)
class Phase:
    name: str                 # "training" or "evaluation"
    games: int                # games each run plays in this phase
    learning: bool            # learners update their tables (training) or play greedily (evaluation)
    clock_offset: int         # the exploration clock of the phase's first game (the training games before it)


@dataclass(frozen=True)
class League:
    name: str
    description: str
    file: str                                  # the league file as shown in messages
    seed: int
    preset: str
    game_cycles: int                           # cycles per game (two halves of game_cycles / 2)
    physics: dict                              # parameter overrides beyond the preset (not half_cycles)
    teams: dict                                # name -> TeamEntry, in the file's order
    phases: tuple[Phase, ...]                  # the phases that play games, in order
    pairings: Pairings
    repeats: int
    inputs: dict = field(default_factory=dict)  # files the league reads (frozen tables): path -> sha256
    replays: dict = field(default_factory=dict)  # games to record: phase -> game indices, "runs" -> run
                                                 # indices or None (every run); {} records nothing
    paper_figure: str | None = None            # "fig2a" / "fig2b": the league is that figure of the paper
    server: str = "core"                       # who plays the games: the core, or rcssserver (tpot.rcss)

    def params_overrides(self) -> dict:
        """The physics overrides a game is played with, game length included."""
        return {**self.physics, "half_cycles": self.game_cycles // 2}

    def games_per_run(self) -> int:
        return sum(p.games for p in self.phases)

    def resolved(self) -> dict:
        """The league as plain data with every default filled in: itself a valid league file."""
        d: dict = {"name": self.name}
        if self.description:
            d["description"] = self.description
        d.update({"seed": self.seed, "preset": self.preset, "game_cycles": self.game_cycles,
                  "physics": dict(self.physics), "repeats": self.repeats,
                  "phases": {p.name: {"games": p.games} for p in self.phases}})
        pr = self.pairings
        if pr.mode == "round_robin":
            d["pairings"] = {"round_robin": list(pr.teams), "sides": pr.sides}
        else:
            d["pairings"] = {"pairs": [list(p) for p in pr.pairs], "sides": pr.sides}
        d["teams"] = {t.name: {"kind": t.kind, **to_plain(t.fields)} for t in self.teams.values()}
        for t in d["teams"].values():
            if "r_o" in t:          # name -> value, every entry (reward.RewardConfig's defaults filled in)
                t["r_o"] = {**R_O_DEFAULTS, **dict(t["r_o"])}
        if self.replays:            # only when set: the fingerprint of a league without it is unchanged
            d["replays"] = {k: (None if v is None else list(v)) for k, v in self.replays.items()}
        if self.paper_figure:
            d["paper_figure"] = self.paper_figure
        if self.server != "core":   # only when set: the fingerprint of a core league is unchanged
            d["server"] = self.server
        return d

    def recorded_games(self, run: int) -> dict:
        """The games of run `run` to record: phase -> set of game indices (empty when none)."""
        runs = self.replays.get("runs")
        if not self.replays or (runs is not None and run not in runs):
            return {}
        return {p.name: set(self.replays.get(p.name, ())) for p in self.phases if self.replays.get(p.name)}

    def config_sha256(self) -> str:
        """A fingerprint of what decides the results: the resolved league and the files it reads."""
        league = self.resolved()
        league.pop("paper_figure", None)   # how the report draws the league, not what it plays
        blob = json.dumps({"league": league, "inputs": self.inputs}, sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()


# ---- the league file -----------------------------------------------------------------------------

def load_league(path: str | Path, sets: Sequence[str] = (), seed: int | None = None) -> League:
    """Reads and validates a league file; `sets` are ``KEY=VALUE`` overrides (``--set``), `seed` replaces
    the file's seed. Raises ConfigError (one line) on any problem."""
    path = Path(path)
    shown = display_path(path)
    if not path.is_file():
        what = "no such file" if not path.exists() else "not a file"
        raise ConfigError(Loc(shown, 1), "league", what + _suggest_file(path.name, path.parent))
    doc = read_yaml(path, shown)
    if doc is None:
        raise ConfigError(Loc(shown, 1), "league", "the league plays no games: the file is empty")
    if not isinstance(doc, YDict):
        raise ConfigError(Loc(shown, 1), "league", f"must be a mapping of {', '.join(LEAGUE_KEYS)}, got {got(doc)}")
    apply_sets(doc, sets, path.resolve().parent)
    if seed is not None:
        doc["seed"] = seed
        doc.key_locs["seed"] = doc.value_locs["seed"] = Loc("--seed", 1)
    _check_keys(doc, LEAGUE_KEYS, "league")

    name = _take(doc, "name", str, "league", _default_name(path))
    if not NAME_RE.fullmatch(name):
        raise ConfigError(doc.value_loc("name"), "name", f"must be {NAME_RULE}, got {got(name)}")
    description = _take(doc, "description", str, "league", "")
    league_seed = _take(doc, "seed", int, "league", 0)
    if not 0 <= league_seed <= SEED_MAX:
        raise ConfigError(doc.value_loc("seed"), "seed", f"must be within [0, 2^63 - 1], got {got(league_seed)}")
    preset = _take(doc, "preset", str, "league", "rcss-1998")
    if preset not in _core.PRESETS:
        raise ConfigError(doc.value_loc("preset"), "preset", f"must be one of {', '.join(_core.PRESETS)}, got "
                                                             f"{got(preset)}{suggest(preset, _core.PRESETS)}")
    physics, game_cycles, ctx = _physics(doc, preset)
    server = _take(doc, "server", str, "league", "core")
    if server not in SERVERS:
        raise ConfigError(doc.value_loc("server"), "server", f"must be one of {', '.join(SERVERS)}, got "
                                                             f"{got(server)}{suggest(server, SERVERS)}")

    inputs: dict = {}
    teams = _teams(doc, ctx, inputs)
    for t in teams.values():
        if t.kind == "external" and server != "rcssserver":
            raise ConfigError(doc.value_loc("server") if "server" in doc else Loc(shown, 1), "server",
                              f"team {t.name} is of kind external: it plays only on the real server "
                              f"(server: rcssserver), got {got(server)}")
    phases = _phases(doc)
    pairings = _pairings(doc, teams)
    repeats = _take(doc, "repeats", int, "league", 1)
    if not 1 <= repeats <= MAX_REPEATS:
        raise ConfigError(doc.value_loc("repeats"), "repeats",
                          f"must be within [1, {MAX_REPEATS}], got {got(repeats)}")
    _check_size(doc, pairings, repeats)
    replays = _replays(doc, phases, pairings, repeats)
    paper_figure = _paper_figure(doc, phases, pairings)
    return League(name=name, description=description, file=shown, seed=league_seed, preset=preset,
                  game_cycles=game_cycles, physics=physics, teams=teams, phases=phases, pairings=pairings,
                  repeats=repeats, inputs=inputs, replays=replays, paper_figure=paper_figure, server=server)


def _paper_figure(doc: YDict, phases: tuple, pairings: Pairings) -> str | None:
    """paper_figure: fig2a (the pairs learn in a training phase) or fig2b (five pairs, (b.1) to (b.5) in
    the paper's order, each with an evaluation phase)."""
    fig = _take(doc, "paper_figure", str, "league", None)
    if fig is None:
        return None
    loc = doc.value_loc("paper_figure")
    if fig not in PAPER_FIGURES:
        raise ConfigError(loc, "paper_figure", f"must be one of {', '.join(PAPER_FIGURES)}, got {got(fig)}"
                                               f"{suggest(fig, PAPER_FIGURES)}")
    names = {p.name for p in phases}
    if fig == "fig2a" and "training" not in names:
        raise ConfigError(loc, "paper_figure", "fig2a plots training games: the league has no training phase")
    if fig == "fig2b":
        if "evaluation" not in names:
            raise ConfigError(loc, "paper_figure", "fig2b plots the test games: the league has no evaluation phase")
        if pairings.mode != "pairs" or len(pairings.pairs) != 5 or pairings.sides != "one":
            raise ConfigError(loc, "paper_figure", "fig2b needs pairings.pairs of five [learner, opponent] pairs, "
                                                   "(b.1) to (b.5) in the paper's order, sides: one")
    return fig


def _check_size(doc: YDict, pairings: Pairings, repeats: int) -> None:
    """The caps on a league's size (far beyond any league that can be played), so that a typo such as
    repeats: 10000 with a round robin of 100 teams gets one line instead of a schedule that never ends."""
    if pairings.mode == "round_robin":
        n = len(pairings.teams)
        if n > MAX_ROUND_ROBIN:
            raise ConfigError(doc.value_loc("pairings") if "pairings" in doc else doc.loc, "pairings.round_robin",
                              f"a round robin of at most {MAX_ROUND_ROBIN} teams, got {n}")
        per_cycle = n * (n - 1) // 2
    else:
        per_cycle = len(pairings.pairs)
    n_runs = per_cycle * (2 if pairings.sides == "both" else 1) * repeats
    if n_runs > MAX_RUNS:
        raise ConfigError(doc.value_loc("repeats") if "repeats" in doc else doc.loc, "repeats",
                          f"the schedule has {n_runs} runs (pairings x repeats), more than {MAX_RUNS}")


def load_team(path: str | Path, name: str | None = None, ctx: Context | None = None) -> TeamEntry:
    """One team file (kind and its fields, includes merged) as a league would load it; errors are
    ConfigError lines."""
    p = Path(path).expanduser().resolve()
    body, source = _team_file(str(p), "team", Loc(display_path(p), 1), p.parent, [])
    return _build_team(name or p.stem, body, source, "team", ctx or Context(), {})


def _default_name(path: Path) -> str:
    stem = re.sub(r"[^A-Za-z0-9_-]", "-", path.stem)[:40].lstrip("-_")
    return stem if stem and NAME_RE.fullmatch(stem) else "league"


def _check_keys(d: YDict, allowed, where: str, hint: str = "") -> None:
    for k in d:
        if not isinstance(k, str):
            raise ConfigError(d.key_loc(k), where, f"keys must be names, got {got(k)}")
        if k not in allowed:
            close = suggest(k, allowed)
            raise ConfigError(d.key_loc(k), where, f"unknown key {k!r}" + (close or hint or
                                                   f" (keys: {', '.join(allowed)})"))


def _take(d: YDict, key: str, tp, where: str, default):
    if key not in d or d[key] is None:
        return default
    w = key if where == "league" else f"{where}.{key}"
    return coerce(d[key], tp, w, d.value_loc(key))


def _mapping(d: YDict, key: str, where: str, what: str) -> YDict | None:
    v = d.get(key)
    if v is None:
        return None
    if not isinstance(v, YDict):
        w = key if where == "league" else f"{where}.{key}"
        raise ConfigError(d.value_loc(key), w, f"must be a mapping of {what}, got {got(v)}")
    return v


def _suggest_file(name: str, folder: Path, shown_prefix: str = "") -> str:
    """' (did you mean 'teams/x.yaml'?)' for the YAML file in `folder` whose stem is closest to `name`'s."""
    try:
        options = {p.stem: p.name for p in folder.iterdir() if p.suffix in (".yaml", ".yml") and p.is_file()}
    except OSError:
        return ""
    close = difflib.get_close_matches(Path(name).stem, sorted(options), n=1, cutoff=0.6)
    return f" (did you mean {shown_prefix + options[close[0]]!r}?)" if close else ""


# ---- physics and game length ---------------------------------------------------------------------

def _physics(doc: YDict, preset: str):
    physics = _mapping(doc, "physics", "league", "parameter names to values") or YDict(loc=doc.loc)
    overrides: dict = {}
    for k, v in physics.items():
        if not isinstance(k, str):
            raise ConfigError(physics.key_loc(k), "physics", f"keys must be parameter names, got {got(k)}")
        try:
            make_params(preset, {k: v})
        except KeyError as e:
            raise ConfigError(physics.key_loc(k), "physics", e.args[0]) from None
        except (ValueError, TypeError, OverflowError, _core.CoreError) as e:
            raise ConfigError(physics.value_loc(k), f"physics.{k}", " ".join(str(e).split())) from None
        overrides[k] = v
    if "game_cycles" in doc and doc["game_cycles"] is not None:
        if "half_cycles" in overrides:
            raise ConfigError(doc.key_loc("game_cycles"), "game_cycles",
                              "game_cycles and physics.half_cycles both set the game length; keep one")
        game_cycles = coerce(doc["game_cycles"], int, "game_cycles", doc.value_loc("game_cycles"))
        if not 2 <= game_cycles <= 2_000_000 or game_cycles % 2:
            raise ConfigError(doc.value_loc("game_cycles"), "game_cycles",
                              f"must be an even number of cycles within [2, 2000000], got {got(game_cycles)}")
    else:
        half = overrides.pop("half_cycles", None)
        game_cycles = 2 * int(half) if half is not None else 2 * int(make_params(preset).half_cycles)
    overrides.pop("half_cycles", None)
    try:
        params = make_params(preset, {**overrides, "half_cycles": game_cycles // 2})
    except (KeyError, ValueError, _core.CoreError) as e:
        raise ConfigError(physics.loc, "physics", str(e)) from None
    ctx = Context(half_length_m=float(params.pitch_length) / 2, half_width_m=float(params.pitch_width) / 2,
                  build_team=_build_team)
    return overrides, game_cycles, ctx


# ---- teams ---------------------------------------------------------------------------------------

def _teams(doc: YDict, ctx: Context, inputs: dict) -> dict:
    if "teams" not in doc or doc["teams"] is None:
        raise ConfigError(doc.key_loc("teams") if "teams" in doc else doc.loc, "teams",
                          "the league plays no games: it has no teams")
    teams_doc = _mapping(doc, "teams", "league", "team names to team files or team mappings")
    if not teams_doc:
        raise ConfigError(teams_doc.loc, "teams", "the league plays no games: it has no teams")
    if len(teams_doc) > MAX_TEAMS:
        raise ConfigError(teams_doc.loc, "teams", f"at most {MAX_TEAMS} teams, got {len(teams_doc)}")
    out = {}
    for name, value in teams_doc.items():
        if not isinstance(name, str) or not NAME_RE.fullmatch(name):
            raise ConfigError(teams_doc.key_loc(name), "teams", f"team name {got(name)} must be {NAME_RULE}")
        where = f"teams.{name}"
        body, source = _team_body(value, where, teams_doc.value_loc(name), teams_doc.base_dir_of(name), [])
        out[name] = _build_team(name, body, source, where, ctx, inputs)
    return out


def _team_body(value, where: str, loc: Loc, base_dir: Path, chain: list) -> tuple[YDict, str | None]:
    """The team's YAML mapping with its includes merged in (the including file's keys win)."""
    if isinstance(value, str):
        return _team_file(value, where, loc, base_dir, chain)
    if not isinstance(value, YDict):
        raise ConfigError(loc, where, f"must be a team: the path of a team file, or a mapping with kind and its "
                                      f"fields, got {got(value)}")
    if "include" not in value:
        return value, None
    inc = value["include"]
    if not isinstance(inc, str):
        raise ConfigError(value.value_loc("include"), f"{where}.include",
                          f"must be the path of a team file, got {got(inc)}")
    parent, source = _team_file(inc, where, value.value_loc("include"), value.base_dir_of("include"), chain)
    merged = YDict(loc=value.loc, base_dir=value.base_dir)
    for src in (parent, value):
        for k, v in src.items():
            if src is value and k == "include":
                continue
            merged[k] = v
            merged.key_locs[k], merged.value_locs[k] = src.key_loc(k), src.value_loc(k)
            merged.base_dirs[k] = src.base_dir_of(k)
    return merged, source


def _team_file(ref: str, where: str, loc: Loc, base_dir: Path, chain: list) -> tuple[YDict, str]:
    path = Path(ref).expanduser()
    path = (path if path.is_absolute() else base_dir / path).resolve()
    if path in chain:
        cycle = " -> ".join(display_path(p) for p in chain + [path])
        raise ConfigError(loc, where, f"circular team file include: {cycle}")
    if len(chain) >= MAX_INCLUDE_DEPTH:
        raise ConfigError(loc, where, f"team files include each other more than {MAX_INCLUDE_DEPTH} deep")
    if not path.is_file():
        prefix = ref[: len(ref) - len(Path(ref).name)]
        close = _suggest_file(Path(ref).name, path.parent, prefix)
        raise ConfigError(loc, where, f"team file {ref!r} not found{close}")
    shown = display_path(path)
    doc = read_yaml(path, shown, root=where)
    if not isinstance(doc, YDict):
        raise ConfigError(Loc(shown, 1), where, f"a team file must be a mapping of kind and its fields, got {got(doc)}")
    body, _ = _team_body(doc, where, doc.loc, path.parent, chain + [path])
    return body, shown


def _build_team(name: str, body: YDict, source, where: str, ctx: Context, inputs: dict) -> TeamEntry:
    for k in body:
        if not isinstance(k, str):
            raise ConfigError(body.key_loc(k), where, f"keys must be names, got {got(k)}")
    kinds = sorted(TEAM_KINDS)
    if "kind" not in body:
        raise ConfigError(body.loc, where, f"missing key 'kind' (one of {', '.join(kinds)})")
    kind = body["kind"]
    if not isinstance(kind, str) or kind not in TEAM_KINDS:
        hint = suggest(kind, kinds) or f" (kinds: {', '.join(kinds)})"
        raise ConfigError(body.value_loc("kind"), f"{where}.kind", f"unknown team kind {got(kind)}{hint}")
    if "description" in body and not isinstance(body["description"], str):
        raise ConfigError(body.value_loc("description"), f"{where}.description",
                          f"must be a string, got {got(body['description'])}")
    team_kind = TEAM_KINDS[kind]
    cls, fixed, rules = team_kind.spec, team_kind.fixed, team_kind.rules
    settable = settable_fields(cls, fixed, rules.hidden)
    hints = typing.get_type_hints(cls)
    values = {}
    for key, raw in body.items():
        if key in TEAM_META_KEYS:
            continue
        if key not in settable:
            if key == "name":
                what = "unknown key 'name' (a team's name is its key under teams)"
            else:
                what = f"unknown key {key!r} for a {kind} team" + (suggest(key, settable) or
                                                                   f" (its keys: {', '.join(settable) or 'none'})")
            raise ConfigError(body.key_loc(key), where, what)
        w, loc = f"{where}.{key}", body.value_loc(key)
        value = coerce(raw, hints[key], w, loc)
        if settable[key].metadata.get("path") and value is not None:
            value = _input_file(value, body.base_dir_of(key), w, loc, inputs)
        rule = rules.fields.get(key)
        if rule is not None:
            rule(value, w, loc, ctx, raw)
        values[key] = value
    for f in settable.values():
        if required(f) and f.name not in values:
            raise ConfigError(body.loc, where, f"missing key {f.name!r} for a {kind} team")
    try:
        spec = cls(name=name, **fixed, **values)
    except (TypeError, ValueError) as e:
        raise ConfigError(body.loc, where, " ".join(str(e).split())) from None
    for check in rules.checks:
        check(spec, body, where, ctx)
    try:
        spec.check()              # whatever the kind's runtime would refuse, refused now
    except ConfigError:
        raise
    except Exception as e:  # noqa: BLE001 - any kind's refusal becomes one line
        raise ConfigError(body.loc, where, " ".join(str(e).split()) or type(e).__name__) from None
    return TeamEntry(name=name, kind=kind, spec=spec, source=source,
                     fields={k: getattr(spec, k) for k in settable})


def _input_file(ref: str, base_dir: Path, where: str, loc: Loc, inputs: dict) -> str:
    path = Path(ref).expanduser()
    path = (path if path.is_absolute() else base_dir / path).resolve()
    if not path.is_file():
        raise ConfigError(loc, where, f"file {ref!r} not found (looked for {display_path(path)})")
    inputs[str(path)] = hashlib.sha256(path.read_bytes()).hexdigest()
    return str(path)


# ---- phases, pairings ----------------------------------------------------------------------------

def _phases(doc: YDict) -> tuple[Phase, ...]:
    if "phases" not in doc:
        raise ConfigError(doc.loc, "league", "missing key 'phases' (training and/or evaluation, each with games)")
    ph = _mapping(doc, "phases", "league", "phase names (training, evaluation) to {games: N}")
    if not ph:
        raise ConfigError(doc.value_loc("phases"), "phases", "the league plays no games: it has no phases")
    _check_keys(ph, tuple(PHASES), "phases")
    games = {}
    for name in PHASES:
        if name not in ph:
            continue
        where = f"phases.{name}"
        body = ph[name]
        if not isinstance(body, YDict):
            raise ConfigError(ph.value_loc(name), where, f"must be a mapping with games, got {got(body)}")
        _check_keys(body, PHASE_KEYS, where)
        if "games" not in body:
            raise ConfigError(body.loc, where, "missing key 'games'")
        n = coerce(body["games"], int, f"{where}.games", body.value_loc("games"))
        if not 0 <= n <= MAX_GAMES:
            raise ConfigError(body.value_loc("games"), f"{where}.games",
                              f"must be within [0, {MAX_GAMES}], got {got(n)}")
        games[name] = n
    if not any(games.values()):
        raise ConfigError(doc.value_loc("phases"), "phases", "the league plays no games: every phase has 0 games")
    out, clock = [], 0
    for name, learning in PHASES.items():
        if games.get(name):
            out.append(Phase(name, games[name], learning, clock))
            clock += games[name]
    return tuple(out)


# ---- replays -------------------------------------------------------------------------------------

def _replays(doc: YDict, phases: tuple[Phase, ...], pairings: Pairings, repeats: int) -> dict:
    """replays: {training: [games], evaluation: [games], runs: [runs]}; a negative game counts from the
    phase's end (-1: its last game). Returns phase -> sorted game indices, and "runs" -> run indices or
    None (every run)."""
    rp = _mapping(doc, "replays", "league", "phases (training, evaluation) to game indices, and runs")
    if not rp:
        return {}
    _check_keys(rp, REPLAY_KEYS, "replays")
    n_games = {p.name: p.games for p in phases}
    out: dict = {}
    for name in PHASES:
        if name not in rp or rp[name] is None:
            continue
        where = f"replays.{name}"
        n = n_games.get(name, 0)
        if not n:
            raise ConfigError(rp.key_loc(name), where, f"the league plays no {name} games")
        games = set()
        for i, g in enumerate(_int_list(rp, name, where)):
            if not -n <= g < n:
                raise ConfigError(rp[name].item_loc(i), f"{where}[{i}]",
                                  f"must be a game index within [{-n}, {n - 1}] ({n} {name} games), got {g}")
            games.add(g % n)
        out[name] = tuple(sorted(games))
    out["runs"] = None
    if rp.get("runs") is not None:
        n_runs = _count_runs(pairings, repeats)
        runs = _int_list(rp, "runs", "replays.runs")
        for i, r in enumerate(runs):
            if not 0 <= r < n_runs:
                raise ConfigError(rp["runs"].item_loc(i), f"replays.runs[{i}]",
                                  f"must be a run within [0, {n_runs - 1}], got {r}")
        out["runs"] = tuple(sorted(set(runs)))
    if not any(out.get(p) for p in PHASES):
        raise ConfigError(rp.loc, "replays", "records nothing: give training and/or evaluation game indices")
    return out


def _int_list(d: YDict, key: str, where: str) -> list[int]:
    v = d[key]
    if not isinstance(v, YList):
        raise ConfigError(d.value_loc(key), where, f"must be a list of whole numbers, got {got(v)}")
    if len(v) > MAX_LIST:
        raise ConfigError(d.value_loc(key), where, f"at most {MAX_LIST} items, got {len(v)}")
    return [coerce(x, int, f"{where}[{i}]", v.item_loc(i)) for i, x in enumerate(v)]


def _count_runs(pairings: Pairings, repeats: int) -> int:
    return sum(1 for _ in pairing_records(pairings)) * repeats


def _team_ref(value, teams: dict, where: str, loc: Loc) -> str:
    if not isinstance(value, str) or value not in teams:
        raise ConfigError(loc, where, f"unknown team {got(value)}{suggest(value, teams)}")
    return value


def _pairings(doc: YDict, teams: dict) -> Pairings:
    p = doc.get("pairings")
    if p is None:
        if len(teams) < 2:
            raise ConfigError(doc.loc, "pairings", f"the league plays no games: a round robin of all teams needs at "
                                                   f"least 2 teams, got {len(teams)}")
        return Pairings("round_robin", teams=tuple(teams), sides="both")
    loc = doc.value_loc("pairings")
    if isinstance(p, YList):
        p = YDict({"pairs": p}, loc=loc)
        p.key_locs["pairs"] = p.value_locs["pairs"] = loc
    if not isinstance(p, YDict):
        raise ConfigError(loc, "pairings", f"must be a mapping with round_robin or pairs, got {got(p)}")
    _check_keys(p, PAIRING_KEYS, "pairings")
    if "round_robin" in p and "pairs" in p:
        raise ConfigError(p.key_loc("pairs"), "pairings", "round_robin and pairs exclude each other; keep one")
    sides = p.get("sides")
    if sides is not None and sides not in SIDES:
        raise ConfigError(p.value_loc("sides"), "pairings.sides",
                          f"must be one of {', '.join(SIDES)}, got {got(sides)}{suggest(sides, SIDES)}")
    if "pairs" in p:
        raw = p["pairs"]
        if not isinstance(raw, YList):
            raise ConfigError(p.value_loc("pairs"), "pairings.pairs",
                              f"must be a list of [home, away] pairs, got {got(raw)}")
        if not raw:
            raise ConfigError(p.value_loc("pairs"), "pairings.pairs", "the league plays no games: no pairs")
        if len(raw) > MAX_LIST:
            raise ConfigError(p.value_loc("pairs"), "pairings.pairs", f"at most {MAX_LIST} pairs, got {len(raw)}")
        pairs = []
        for i, pair in enumerate(raw):
            w, at = f"pairings.pairs[{i}]", raw.item_loc(i)
            if not isinstance(pair, YList) or len(pair) != 2:
                raise ConfigError(at, w, f"must be a [home, away] pair of team names, got {got(pair)}")
            home = _team_ref(pair[0], teams, f"{w}[0]", pair.item_loc(0))
            away = _team_ref(pair[1], teams, f"{w}[1]", pair.item_loc(1))
            if home == away:
                raise ConfigError(at, w, f"a team cannot play itself ({home})")
            pairs.append((home, away))
        return Pairings("pairs", pairs=tuple(pairs), sides=sides or "one")
    if "round_robin" not in p:
        raise ConfigError(p.loc, "pairings", "needs round_robin (all, or a list of teams) or pairs")
    rr = p["round_robin"]
    at = p.value_loc("round_robin")
    if rr == "all":
        names = tuple(teams)
    elif isinstance(rr, YList):
        if len(rr) > MAX_ROUND_ROBIN:
            raise ConfigError(at, "pairings.round_robin", f"a round robin of at most {MAX_ROUND_ROBIN} teams, "
                                                          f"got {len(rr)}")
        names = tuple(_team_ref(v, teams, f"pairings.round_robin[{i}]", rr.item_loc(i)) for i, v in enumerate(rr))
        dup = next((n for i, n in enumerate(names) if n in names[:i]), None)
        if dup:
            raise ConfigError(at, "pairings.round_robin", f"team {dup!r} is listed twice")
    else:
        raise ConfigError(at, "pairings.round_robin", f"must be all or a list of team names, got {got(rr)}"
                                                      f"{suggest(rr, ['all'])}")
    if len(names) < 2:
        raise ConfigError(at, "pairings.round_robin",
                          f"the league plays no games: a round robin needs at least 2 teams, got {len(names)}")
    return Pairings("round_robin", teams=names, sides=sides or "both")


# ---- --set KEY=VALUE -----------------------------------------------------------------------------

def apply_sets(doc: YDict, sets: Sequence[str], base_dir: Path | None = None) -> None:
    """Applies ``KEY=VALUE`` overrides to a league document before validation. KEY is a dotted path
    (``phases.training.games``, ``teams.learner.alpha``, list items by index); VALUE is YAML. Setting a
    key inside a team given by its file turns it into ``{include: FILE, KEY: VALUE}``. Relative paths in
    a VALUE start from `base_dir`, the league file's folder, as the paths written in the file do."""
    cwd = base_dir or doc.base_dir
    for i, item in enumerate(sets, 1):
        loc = Loc("--set", i)
        key, sep, text = item.partition("=")
        key = re.sub(r"\[(\d+)\]", r".\1", key.strip())     # pairs[0][1] = pairs.0.1
        if not sep or not key:
            raise ConfigError(loc, key or "--set", f"expected KEY=VALUE (e.g. phases.training.games=10), got {item!r}")
        parts = key.split(".")
        if not all(parts):
            raise ConfigError(loc, key, "a key's parts must not be empty")
        value = parse_yaml("\n" * (i - 1) + text, "--set", root=key, base_dir=cwd)
        node, done = doc, []
        for part in parts[:-1]:
            done.append(part)
            if isinstance(node, YList):
                child = node[_index(node, part, ".".join(done[:-1]), loc)]
            else:
                child = node.get(part)
                if child is None:
                    child = YDict(loc=loc, base_dir=cwd)
                    _put(node, part, child, loc, cwd)
                elif isinstance(child, str) and done[:-1] == ["teams"]:
                    inc = YDict({"include": child}, loc=node.value_loc(part), base_dir=node.base_dir_of(part))
                    inc.key_locs["include"] = inc.value_locs["include"] = node.value_loc(part)
                    node[part] = inc
                    child = inc
            if not isinstance(child, (YDict, YList)):
                raise ConfigError(loc, ".".join(done), f"is {got(child)}, not a mapping: cannot set {key}")
            node = child
        if isinstance(node, YList):
            idx = _index(node, parts[-1], ".".join(parts[:-1]), loc)
            node[idx] = value
            node.item_locs[idx] = loc
        else:
            _put(node, parts[-1], value, loc, cwd)


def _put(node: YDict, key: str, value, loc: Loc, base_dir: Path) -> None:
    node[key] = value
    node.key_locs[key] = node.value_locs[key] = loc
    node.base_dirs[key] = base_dir


def _index(node: YList, part: str, where: str, loc: Loc) -> int:
    if not part.isdigit():
        raise ConfigError(loc, where, f"is a list: use an item's index, not {part!r}")
    idx = int(part)
    if idx >= len(node):
        raise ConfigError(loc, where, f"index {idx} is out of range (the list has {len(node)} items)")
    return idx
