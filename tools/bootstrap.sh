#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (run as root, or with sudo):
#   tools/bootstrap.sh mission   install, build uav-sim, fly the seed mission (picture + summary)
#   tools/bootstrap.sh test      install, build Release, ASan+UBSan and the fuzz build, run ctest on all three
#   tools/bootstrap.sh deps      only install the Debian packages
#   tools/bootstrap.sh build     only configure and build (Release, build/)
# Builds print progress and errors only; the whole build output is in
# <build dir>/bootstrap-build.log.
# Environment: UAV_JOBS (parallel jobs, default nproc), UAV_SKIP_DEPS=1,
# UAV_FUZZ_SECONDS (test: seconds per fuzz target, default 60).
# CI (.ci/run) sets UAV_REQUIRE_{TIMING,MCU,STATIC_ANALYSIS,TOOLS,FUZZ}=1 and
# UAV_HIL_REQUIRE=1: a test of those kinds that would skip fails instead, and a
# build that registers none of them fails `test`.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
JOBS="${UAV_JOBS:-$(nproc)}"
cd "$ROOT"

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else
    echo "bootstrap: need root (or sudo) to install packages" >&2; exit 2; fi
}

deps() {
  if [ "${UAV_SKIP_DEPS:-0}" = 1 ]; then return 0; fi
  local pkgs missing=()
  pkgs=$(grep -v '^\s*#' tools/debian-packages.txt | awk 'NF{print $1}')
  for p in $pkgs; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "bootstrap: installing ${missing[*]}"
    as_root env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# Runs a build step with its output in a log: one progress line per step,
# and on failure the compiler's errors (or the log's end) and the log's path.
quiet_step() {  # log, what, command...
  local log=$1 what=$2 t0 rc
  shift 2
  t0=$(date +%s)
  printf 'bootstrap: %s ... ' "$what"
  if "$@" >>"$log" 2>&1; then
    echo "ok ($(($(date +%s) - t0)) s)"
    return 0
  else
    rc=$?
  fi
  echo "FAILED (exit $rc)"
  { grep -E "error|Error|CMake Error" "$log" | head -n 40 || true; } >&2
  echo "bootstrap: last lines of $log:" >&2
  tail -n 20 "$log" >&2
  return "$rc"
}

configure_build() {  # dir, what, targets (space-separated, "" = all), extra cmake args...
  local dir=$1 what=$2 targets=$3
  shift 3
  mkdir -p "$ROOT/$dir"
  local log="$ROOT/$dir/bootstrap-build.log"
  : >"$log"
  quiet_step "$log" "configuring $dir ($what)" cmake -S "$ROOT" -B "$ROOT/$dir" -DCMAKE_BUILD_TYPE=Release "$@"
  local target_args=()
  for t in $targets; do target_args+=(--target "$t"); done
  quiet_step "$log" "building $dir${targets:+ ($targets)}" cmake --build "$ROOT/$dir" -j "$JOBS" "${target_args[@]}"
}

build() { configure_build build "Release" ""; }

# CI: every kind of test it requires must be registered in the build at all
# (a build without them would pass by having none).
require_labels() {  # dir, label:VAR...
  local dir=$1 n label var
  shift
  for pair in "$@"; do
    label=${pair%%:*}
    var=${pair#*:}
    [ "${!var:-0}" = 1 ] || continue
    n=$(cd "$dir" && ctest -N -L "^${label}\$" | awk '/Total Tests:/{print $3}')
    if [ "${n:-0}" -eq 0 ]; then
      echo "bootstrap: FAILED: $var=1 requires '$label' tests, but $dir registers none" >&2
      return 1
    fi
  done
}

have_fuzz_compiler() { command -v clang++-14 >/dev/null && command -v clang-14 >/dev/null; }

fuzz_build() {
  configure_build build-fuzz "clang 14, libFuzzer + ASan + UBSan" uav_fuzz_targets \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DUAV_FUZZ=ON -DUAV_BUILD_TESTS=OFF \
    -DUAV_BUILD_MCU=OFF -DUAV_BUILD_HIL=OFF -DUAV_BUILD_BENCH=OFF
}

run_tests() {
  build
  configure_build build-asan "ASan + UBSan" "" -DUAV_SANITIZE=ON -DUAV_BUILD_MCU=OFF -DUAV_BUILD_HIL=OFF \
    -DUAV_BUILD_BENCH=OFF
  local fuzz=0
  if have_fuzz_compiler; then
    fuzz_build
    fuzz=1
  elif [ "${UAV_REQUIRE_FUZZ:-0}" = 1 ]; then
    echo "bootstrap: FAILED: UAV_REQUIRE_FUZZ=1 but clang-14 is missing (apt-get install clang-14 libclang-rt-14-dev)" >&2
    return 1
  else
    echo "bootstrap: clang-14 not found: no fuzz build (apt-get install clang-14 libclang-rt-14-dev)"
  fi
  local rc=0
  require_labels build timing:UAV_REQUIRE_TIMING mcu:UAV_REQUIRE_MCU hil:UAV_HIL_REQUIRE || rc=1
  echo "=== ctest: Release (unit, sim, hil, timing, mcu) ==="
  (cd build && ctest --output-on-failure -j "$JOBS") || rc=1
  echo "=== ctest: ASan + UBSan (host tests) ==="
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     ctest --output-on-failure -j "$JOBS") || rc=1
  if [ $fuzz = 1 ]; then
    require_labels build-fuzz fuzz:UAV_REQUIRE_FUZZ || rc=1
    echo "=== ctest: fuzz (libFuzzer, ${UAV_FUZZ_SECONDS:-60} s per target) ==="
    # Each target's result line ("fuzz: NAME: N runs in S s, 0 crashes"); the
    # whole output (with a crash's stack and input) in build-fuzz/fuzz-ctest.log.
    local frc=0
    (cd build-fuzz && ctest -V -j "$JOBS" -L fuzz >fuzz-ctest.log 2>&1) || frc=1
    grep -E "^[0-9]+: fuzz: |tests passed|tests failed" build-fuzz/fuzz-ctest.log || true
    if [ $frc -ne 0 ]; then
      tail -n 80 build-fuzz/fuzz-ctest.log
      rc=1
    fi
  fi
  return $rc
}

mission() {
  # The main job (docs/simulator.md): the onboard application and the
  # simulator in lockstep on the seed scenario, UAV1, a hot day (ISA+20 K)
  # and a 30 % power loss in flight; prints the summary (limits before and
  # after, replans, route cost, tracking error, clearance) and writes the
  # picture, the JSON summary and the bus log. Builds only uav-sim (in build/,
  # shared with `build` and `test`). Extra arguments go to uav-sim (e.g.
  # --seed 7). Exit status: uav-sim's (0 = goal reached, clearance kept).
  configure_build build "Release" uav-sim
  mkdir -p out
  if [ ! -x build/bin/uav-sim ]; then
    echo "bootstrap: build/bin/uav-sim was not built" >&2; exit 1
  fi
  local png=(--png out/mission.png)
  command -v rsvg-convert >/dev/null || { png=(); echo "bootstrap: rsvg-convert missing, no PNG" >&2; }
  build/bin/uav-sim --lockstep --scenario scenarios/paper-uav1.toml --profile profiles/uav1.toml \
    --faults scenarios/faults/hot-day-power-loss.toml --log out/mission.log --json out/mission.json \
    --svg out/mission.svg "${png[@]}" "$@"
}

cmd="${1:-}"; shift || true
case "$cmd" in
  deps) deps ;;
  build) deps; build ;;
  test) deps; run_tests ;;
  mission) deps; mission "$@" ;;
  *) echo "usage: tools/bootstrap.sh mission|test|deps|build" >&2; exit 2 ;;
esac
