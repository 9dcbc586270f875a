"""Leagues of soccer teams: YAML in, games played serially, in processes or on Ray, results out.

    tpot-tournament tournaments/quickstart.yaml          # the command (tpot.league.cli)

    >>> from tpot.league import load_league, play_league, load_results
    >>> league = load_league("tournaments/quickstart.yaml", sets=["phases.training.games=4"])
    >>> games = load_results("out/quickstart")           # results.jsonl as dicts (tpot.league.results)

Modules, each using only those before it: yamlio (YAML with lines) -> fields -> kinds (the table of team
kinds), schedule (pairings and runs) -> config (a League) -> seeds -> runner (one run, in a worker) ->
executors -> results, standings -> tournament (the results folder, resume) -> cli. docs/league.md is the user's guide.
"""

from .config import League, load_league
from .results import ResultsError, load_failures, load_manifest, load_results
from .tournament import GamesFailed, LeagueError, RunFailed, play_league
from .yamlio import ConfigError

__all__ = ["ConfigError", "GamesFailed", "League", "LeagueError", "ResultsError", "RunFailed", "load_failures",
           "load_league", "load_manifest", "load_results", "play_league"]
