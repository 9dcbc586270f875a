#!/usr/bin/env bash
# Sets up what a fresh Debian machine lacks, then runs the main job or the test suite.
#
#   bash tools/bootstrap.sh league [ARGS...]   the default league (tournaments/quickstart.yaml)
#   bash tools/bootstrap.sh test [PYTEST ARGS...]   the whole test suite, the core's tests also under ASan/UBSan
#   bash tools/bootstrap.sh rcssserver   the real RoboCup soccer server, built from source into .venv/bin (optional)
#   bash tools/bootstrap.sh fuzz [MINUTES [PYTEST ARGS...]]   the property tests with fresh seeds, round after
#                                round, for MINUTES (default 10); stops at the first failure, with its seed
#
# It installs Debian's Box2D (and, for the tests, Chromium), makes a virtual environment in .venv, and
# builds and installs the package with its native library into it, with the extras the docs use: env
# (PettingZoo, Gymnasium: tpot.env) for the league, test (pytest, hypothesis, Ray, and env's) for the tests. Run it as root (apt-get), or with
# those Debian packages already installed.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-league}"
shift || true

# rcssserver 19.0.0 (LGPL-3.0), which neither Debian nor PyPI packages: built from its source, found in
# RCSSSERVER_SOURCE (a tarball or a folder), else in ../shared/vendor/ beside the checkout, else downloaded
# from RCSSSERVER_URL (the release tag's archive). rcss_source prints the source it finds, "" if none
# (with allow_download=0: no download).
rcss_version=19.0.0
rcss_url_default="https://github.com/rcsoccersim/rcssserver/archive/refs/tags/rcssserver-$rcss_version.tar.gz"
rcss_source() {
  local allow_download=$1
  if [ -n "${RCSSSERVER_SOURCE:-}" ]; then echo "$RCSSSERVER_SOURCE"; return; fi
  local vendored="../shared/vendor/rcssserver-$rcss_version.tar.gz"
  if [ -f "$vendored" ]; then echo "$(cd ../shared/vendor && pwd)/rcssserver-$rcss_version.tar.gz"; return; fi
  if [ "$allow_download" = 1 ]; then echo "${RCSSSERVER_URL:-$rcss_url_default}"; return; fi
  echo ""
}
rcss_install() {
  local src=$1
  if [ -x .venv/bin/rcssserver ]; then
    echo "bootstrap: rcssserver $rcss_version is already installed (.venv/bin/rcssserver)"
    return
  fi
  local deps=(bison flex libfl-dev libboost-system-dev zlib1g-dev cmake g++ make) need=()
  for p in "${deps[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || need+=("$p"); done
  if [ "${#need[@]}" -gt 0 ]; then
    if [ "$(id -u)" -ne 0 ]; then
      echo "bootstrap: rcssserver needs the Debian packages ${need[*]}: run as root, or apt-get install them first" >&2
      exit 1
    fi
    DEBIAN_FRONTEND=noninteractive apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
  fi
  if [ ! -x .venv/bin/python ]; then "${PYTHON:-python3}" -m venv .venv; fi
  # Built outside the checkout (only the installed server lands in .venv); the folder goes when it is done.
  local work
  work=$(mktemp -d "${TMPDIR:-/tmp}/tpot-rcssserver.XXXXXX")
  case "$src" in
    http://*|https://*)
      .venv/bin/python -c 'import sys, urllib.request; urllib.request.urlretrieve(sys.argv[1], sys.argv[2])' \
        "$src" "$work/src.tar.gz" 2>/dev/null \
        || { echo "bootstrap: could not download rcssserver from $src (set RCSSSERVER_SOURCE to a tarball or folder)" >&2; exit 1; }
      src="$work/src.tar.gz" ;;
  esac
  if [ -d "$src" ]; then cp -r "$src" "$work/src"
  elif [ -f "$src" ]; then mkdir -p "$work/src" && tar -xzf "$src" -C "$work/src" --strip-components=1
  else echo "bootstrap: RCSSSERVER_SOURCE=$src is neither a folder nor a tarball" >&2; exit 1
  fi
  local log="$work/build.log"
  if ! { cmake -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$PWD/.venv" \
           -DCMAKE_INSTALL_RPATH='$ORIGIN/../lib' && cmake --build "$work/build" -j"$(nproc)" \
           && cmake --install "$work/build"; } >"$log" 2>&1; then
    echo "bootstrap: building rcssserver failed; the log is $log" >&2
    exit 1
  fi
  rm -rf "$work"
  echo "bootstrap: rcssserver $rcss_version built from $src into .venv/bin/rcssserver"
}
if [ "$mode" = rcssserver ]; then
  rcss_install "$(rcss_source 1)"
  exit 0
fi

apt_packages=(libbox2d-dev)
if [ "$mode" = test ] || [ "$mode" = fuzz ]; then apt_packages+=(chromium patch); fi
missing=()
for p in "${apt_packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "bootstrap: needs the Debian packages ${missing[*]}: run as root, or apt-get install them first" >&2
    exit 1
  fi
  echo "bootstrap: apt-get install ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "bootstrap: creating .venv"
  "$python" -m venv .venv
fi
pip=(.venv/bin/python -m pip --disable-pip-version-check -q)
"${pip[@]}" install --upgrade pip >/dev/null
# The build tools go into the venv once, so that rebuilding after a change is incremental.
"${pip[@]}" install "scikit-build-core>=0.10" "cmake>=3.18" ninja
extras="[env]"
if [ "$mode" = test ] || [ "$mode" = fuzz ]; then extras="[test]"; fi
echo "bootstrap: building and installing tpot-rl$extras"
"${pip[@]}" install --no-build-isolation ".$extras"

# The real-server tests (tests/test_rcss*.py) need rcssserver: built when its source is at hand.
if [ "$mode" = test ] && [ -n "$(rcss_source 0)" ]; then rcss_install "$(rcss_source 0)"; fi

case "$mode" in
  league)
    exec .venv/bin/tpot-tournament tournaments/quickstart.yaml "$@"
    ;;
  test)
    echo "bootstrap: the core's tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    .venv/bin/cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTPOT_SANITIZE=ON \
      -DTPOT_COPY_TO_SOURCE=OFF -DCMAKE_MAKE_PROGRAM="$PWD/.venv/bin/ninja" >/dev/null
    .venv/bin/cmake --build build/asan >/dev/null
    TPOT_CORE_LIB="$PWD/build/asan/libtpot_core.so" LD_PRELOAD="$(gcc -print-file-name=libasan.so)" \
      ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      .venv/bin/pytest -q -p no:cacheprovider tests/test_core.py tests/test_players.py tests/test_abi.py tests/test_stats.py tests/test_passdt.py tests/test_rcss_parse.py \
      "tests/test_fuzz.py::test_a_damaged_pass_model" "tests/test_fuzz.py::test_a_damaged_replay"
    echo "bootstrap: the whole test suite"
    exec .venv/bin/pytest -q "$@"
    ;;
  fuzz)
    # The default run's examples are fixed (tests/conftest.py); here each round draws new ones from its seed.
    minutes="${1:-10}"
    shift || true
    end=$(( $(date +%s) + 60 * minutes ))
    round=0
    while [ "$(date +%s)" -lt "$end" ]; do
      round=$((round + 1))
      seed=$(od -An -N4 -tu4 /dev/urandom | tr -d ' ')
      echo "bootstrap: fuzz round $round, pytest -m hypothesis --hypothesis-profile=fuzz --hypothesis-seed=$seed"
      if ! .venv/bin/pytest -q -p no:cacheprovider -m "hypothesis and not slow" --hypothesis-profile=fuzz \
          --hypothesis-seed="$seed" "$@"; then
        echo "bootstrap: fuzz round $round failed; rerun it with --hypothesis-profile=fuzz --hypothesis-seed=$seed" >&2
        exit 1
      fi
    done
    echo "bootstrap: fuzz: $round rounds in $minutes minutes, nothing found"
    ;;
  *)
    echo "bootstrap: unknown mode '$mode' (league, test, fuzz or rcssserver)" >&2
    exit 2
    ;;
esac
