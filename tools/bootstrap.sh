#!/usr/bin/env bash
# Sets up what a fresh Debian machine lacks, then runs the main job or the test suite.
#
#   bash tools/bootstrap.sh league [ARGS...]   the default league (tournaments/quickstart.yaml)
#   bash tools/bootstrap.sh test [PYTEST ARGS...]   the whole test suite, the core's tests also under ASan/UBSan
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
      .venv/bin/pytest -q -p no:cacheprovider tests/test_core.py tests/test_players.py tests/test_abi.py tests/test_stats.py tests/test_passdt.py \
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
    echo "bootstrap: unknown mode '$mode' (league, test or fuzz)" >&2
    exit 2
    ;;
esac
