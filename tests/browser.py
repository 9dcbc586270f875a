"""Headless Chromium for the tests of HTML pages (the replay player, the league report): a screenshot,
or the DOM after some virtual time (timers and load events run; nothing waits for real time)."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest


def chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


# Without Chromium the browser checks are skipped, except in CI, where tools/bootstrap.sh test installs it.
needs_chromium = pytest.mark.skipif(chromium() is None and not os.environ.get("CI"),
                                    reason="chromium is not installed (tools/bootstrap.sh test installs it)")


def _base(profile: Path) -> list[str]:
    return [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
            "--hide-scrollbars", f"--user-data-dir={profile}"]


def screenshot(url: str, shot: Path, profile: Path, size=(1000, 700), budget_ms: int = 2000) -> Path:
    """A PNG of the page at `url` in a window of `size` pixels."""
    cmd = _base(profile) + [f"--window-size={size[0]},{size[1]}", f"--virtual-time-budget={budget_ms}",
                            f"--screenshot={shot}", url]
    subprocess.run(cmd, check=True, capture_output=True, timeout=120)
    return shot


def dump_dom(url: str, profile: Path, budget_ms: int = 3000) -> str:
    """The page's DOM after `budget_ms` of virtual time."""
    cmd = _base(profile) + [f"--virtual-time-budget={budget_ms}", "--dump-dom", url]
    return subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=120).stdout
