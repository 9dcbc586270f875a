"""tpot-tournament LEAGUE.yaml: plays a league of soccer teams and writes its results folder.

Exit status: 0 done; 1 a run failed (its traceback is printed), games on rcssserver failed (one line: how
many, which and why, and the command that plays them again; the other runs played on) or the results folder
could not be written (one line naming the file); 2 bad input (one line ``FILE[:LINE]: where: what is wrong``, nothing written),
or the folder is in use by another tpot-tournament; 130 interrupted (finish it with --resume).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import shlex
import sys
from pathlib import Path

from .config import load_league
from .executors import EXECUTORS, ExecutorError
from .results import resume_command
from .tournament import (FolderFault, GamesFailed, LeagueError, RunFailed, default_out, describe_plan, plan,
                         play_league, report, schedule_warnings)
from .yamlio import ConfigError

PROG = "tpot-tournament"

EPILOG = """\
examples:
  tpot-tournament tournaments/quickstart.yaml
  tpot-tournament tournaments/paper-fig2b.yaml --jobs 2 --out out/fig2b
  tpot-tournament tournaments/quickstart.yaml --set phases.training.games=10 --seed 7 --dry-run
  tpot-tournament tournaments/quickstart.yaml --out out/quickstart --resume     # after a crash or Ctrl-C
  tpot-tournament league.yaml --executor ray --address auto                     # on a Ray cluster

docs/league.md describes the league and team files, the results folder and results.jsonl."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, like every other bad input
        self.exit(2, f"{self.prog}: {' '.join(message.split())}\n")


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {n}")
    return n


def _seed(text: str) -> int:
    try:
        return int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None


def parser() -> argparse.ArgumentParser:
    ap = _Parser(prog=PROG, description="Plays a league of soccer teams (TPOT-RL learners, scripted and frozen "
                                        "teams): training runs, then evaluation games; writes results.jsonl, "
                                        "standings.csv, learned tables and a manifest.",
                 epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("league", metavar="LEAGUE.yaml", help="the league file")
    ap.add_argument("--out", "-o", metavar="DIR", help="results folder (default out/NAME, NAME the league's name)")
    ap.add_argument("--jobs", "-j", type=_positive, metavar="N",
                    help="runs played at once (default: the CPUs here, at most the number of runs)")
    ap.add_argument("--executor", choices=EXECUTORS,
                    help="where runs are played: serial (here), process (worker processes) or ray "
                         "(default: serial for one job, else process)")
    ap.add_argument("--address", metavar="ADDR", help="an existing Ray cluster (e.g. auto or ray://host:10001); "
                                                      "implies --executor ray")
    ap.add_argument("--resume", action="store_true", help="finish the league already in DIR (after a crash or a kill)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a league key, e.g. phases.training.games=10 or teams.learner.alpha=0.05 "
                         "(repeatable; VALUE is YAML)")
    ap.add_argument("--seed", type=_seed, metavar="N", help="the league's seed (replaces the file's)")
    ap.add_argument("--dry-run", action="store_true", help="validate, print the schedule, play nothing")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument("--no-report", action="store_true",
                    help="do not write DIR/report.html at the end (python tools/report.py DIR writes it later)")
    return ap


def main(argv=None) -> int:
    """tpot-tournament ARGS: the exit status. A Ctrl-C ends in one line: with the command that finishes the
    league once it has started, else (still validating, or already printing the standings) a bare one."""
    try:
        return _main(argv)
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted", file=sys.stderr)
        return 130


def _main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = parser().parse_args(argv)
    except SystemExit as e:          # --help, or a bad flag (already reported in one line)
        return int(e.code or 0)
    if args.address and args.executor not in (None, "ray"):
        print(f"{PROG}: --address is for --executor ray, not {args.executor}", file=sys.stderr)
        return 2
    try:
        league = load_league(args.league, args.set, args.seed)
    except ConfigError as e:
        print(e, file=sys.stderr)
        return 2
    if args.dry_run:
        print(describe_plan(league))
        for line in schedule_warnings(league):       # a real run prints them as it starts (play_league)
            print(f"{PROG}: {line}", file=sys.stderr)
        return 0
    n_runs = len(plan(league))
    executor = "ray" if args.address else args.executor
    jobs = args.jobs
    if jobs is None:
        jobs = min(n_runs, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)
        if args.address:
            jobs = n_runs            # a cluster: as many runs at once as Ray will place
    executor = executor or ("serial" if min(jobs, n_runs) == 1 else "process")
    if executor == "ray" and importlib.util.find_spec("ray") is None:
        print(f"{PROG}: --executor ray needs Ray: pip install 'tpot-rl[ray]'", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else default_out(league)

    def again() -> str:
        return resume_command({"command": shlex.join([PROG, *argv]), "league_file": args.league}, out)

    try:
        outcome = play_league(league, out, executor=executor, jobs=jobs, resume=args.resume, address=args.address,
                              argv=argv, progress=not args.no_progress, log=lambda line: print(line, file=sys.stderr),
                              report=not args.no_report)
    except LeagueError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    except GamesFailed as e:         # games on rcssserver: recorded as failed, the other runs played on
        print(f"{PROG}: {e}; finish the league with: {again()}", file=sys.stderr)
        return 1
    except RunFailed as e:
        if e.detail:
            print(e.detail.rstrip(), file=sys.stderr)
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    except ExecutorError as e:
        print(f"{PROG}: {e}; finish the league with: {again()}", file=sys.stderr)
        return 1
    except FolderFault as e:
        fix = f"; fix that and finish the league with: {again()}" if e.resumable else ""
        print(f"{PROG}: {e}{fix}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted; finish the league with: {again()}", file=sys.stderr)
        return 130
    print(report(outcome))
    return 0


if __name__ == "__main__":
    sys.exit(main())
