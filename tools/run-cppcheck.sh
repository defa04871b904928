#!/usr/bin/env bash
# Runs cppcheck (Debian 12: 2.10) over the flight sources -- hal core, hal_linux,
# perf_model, engine_monitor, planner, firmware_core and firmware/linux -- and the project
# headers they include, with the suppressions in tools/cppcheck-suppressions.txt
# and the inline ones (// cppcheck-suppress <id>, each with its reason).
#
#   tools/run-cppcheck.sh [-j N]
#
# Exit status: 0 clean, 1 findings (printed as file:line: severity: message [id]),
# 2 bad usage, 77 cppcheck not installed (ctest: skipped). About 30 s with -j 2
# on the 2-core build machine. ctest runs it as static_analysis_cppcheck.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs=2
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -j) [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || { echo "run-cppcheck.sh: -j needs a positive number" >&2; exit 2; }
        jobs="$2"; shift 2 ;;
    *) echo "run-cppcheck.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done

if ! command -v cppcheck >/dev/null 2>&1; then
  # A skip, or a failure where UAV_REQUIRE_STATIC_ANALYSIS=1 (CI).
  . "$(dirname "${BASH_SOURCE[0]}")/../tests/support/skip_or_fail.sh"
  skip_or_fail UAV_REQUIRE_STATIC_ANALYSIS "run-cppcheck.sh: cppcheck is not installed (Debian: apt-get install cppcheck)"
fi

cd "$root"
sources=(detmath/src hal/src/core hal/src/linux perf_model/src engine_monitor/src planner/src firmware/src
         firmware/linux/flight_loop.cpp firmware/linux/main.cpp firmware/linux/setup.cpp
         firmware/linux/stderr_log.cpp)
includes=(-I detmath/include -I base/include -I hal/include -I perf_model/include -I perf_model/src -I engine_monitor/include
          -I planner/include
          -I firmware/include -I firmware/linux/include -I tools/config/include -I tools/cli/include
          -I tools/export/include)

start=$(date +%s)
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
# -D__GNUC__ -D__linux__: the one configuration we build (no #ifdef sweep);
# --library=posix: return values and arguments of the syscalls in hal_linux.
set +e
cppcheck --std=c++20 --language=c++ --library=posix -D__GNUC__ -D__linux__ \
  --enable=warning,style,performance,portability --inline-suppr \
  --suppressions-list=tools/cppcheck-suppressions.txt \
  --error-exitcode=1 --quiet -j "$jobs" \
  --template='{file}:{line}: {severity}: {message} [{id}]' \
  "${includes[@]}" "${sources[@]}" 2>"$out"
rc=$?
set -e
elapsed=$(( $(date +%s) - start ))
if [[ -s "$out" ]]; then
  sort -u "$out"
  echo "run-cppcheck.sh: $(sort -u "$out" | grep -c ': .*\[' || true) finding(s) in ${elapsed}s"
  exit 1
fi
if [[ $rc -ne 0 ]]; then
  echo "run-cppcheck.sh: cppcheck failed (exit $rc) without a finding" >&2
  exit 2
fi
echo "run-cppcheck.sh: clean (${elapsed}s)"
