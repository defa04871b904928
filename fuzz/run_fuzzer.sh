#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time (ctest label fuzz):
#   run_fuzzer.sh FUZZER SEED_CORPUS_DIR ARTIFACT_DIR MAX_LEN
# The committed seed corpus is only read: new inputs go to a temporary
# corpus, so a run never changes the repository. A crash, a failed invariant
# (__builtin_trap), an ASan/UBSan report, a leak or a unit slower than 10 s
# fails the test; the input is kept in ARTIFACT_DIR and its path printed.
# UAV_FUZZ_SECONDS (default 60) bounds the run; UAV_FUZZ_JOBS > 1 runs that
# many processes in parallel (libFuzzer -fork), e.g. for the longer run of
# docs/robustness.md; UAV_FUZZ_VALUE_PROFILE=1 adds -use_value_profile (guides
# the search through comparisons such as CRCs, at about a third of the speed).
# The last line gives the executions: "fuzz: NAME: N runs in S s, 0 crashes".
set -euo pipefail
if [ $# -ne 4 ]; then
  echo "usage: run_fuzzer.sh FUZZER SEED_CORPUS_DIR ARTIFACT_DIR MAX_LEN" >&2
  exit 2
fi
fuzzer=$1
seeds=$2
artifacts=$3
max_len=$4
seconds=${UAV_FUZZ_SECONDS:-60}
jobs=${UAV_FUZZ_JOBS:-1}
name=$(basename "$fuzzer")
[ -x "$fuzzer" ] || { echo "run_fuzzer.sh: $fuzzer is not an executable" >&2; exit 2; }
[ -d "$seeds" ] || { echo "run_fuzzer.sh: no seed corpus $seeds" >&2; exit 2; }
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus"
opts=(-max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
      -artifact_prefix="$artifacts/$name-")
if [ "$jobs" -gt 1 ]; then
  opts+=(-fork="$jobs" -ignore_crashes=0)
fi
if [ "${UAV_FUZZ_VALUE_PROFILE:-0}" = 1 ]; then
  opts+=(-use_value_profile=1)
fi
set +e
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$fuzzer" "$work/corpus" "$seeds" "${opts[@]}" >"$work/log" 2>&1
rc=$?
set -e
runs=$(grep -E "stat::number_of_executed_units" "$work/log" | awk '{s += $2} END {print s + 0}')
if [ "$jobs" -gt 1 ]; then
  # -fork prints the total in its last status line: "#N ... DONE" / "#N: cov..."
  runs=$(grep -oE "^#[0-9]+" "$work/log" | tail -n 1 | tr -d '#')
fi
if [ $rc -ne 0 ]; then
  tail -n 60 "$work/log"
  echo "fuzz: $name: FAILED (exit $rc) after ${runs:-?} runs; reproduce with: $fuzzer $artifacts/$name-<crash file>"
  exit 1
fi
grep -E "^#[0-9]+[[:space:]]+DONE|stat::" "$work/log" | tail -n 8
echo "fuzz: $name: ${runs:-?} runs in $seconds s, 0 crashes ($(find "$work/corpus" -type f | wc -l) new corpus inputs)"
