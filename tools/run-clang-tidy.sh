#!/usr/bin/env bash
# Runs clang-tidy 14 with the repository's .clang-tidy over the flight sources
# (detmath, hal core, hal_linux, perf_model, engine_monitor, planner, firmware_core, firmware/linux)
# and the project headers they include. Needs a configured build directory for
# its compile_commands.json (CMAKE_EXPORT_COMPILE_COMMANDS is on by default).
#
#   tools/run-clang-tidy.sh [BUILD_DIR] [-j N] [FILE_REGEX]
#
# Exit status: 0 clean, 1 findings (listed on stdout, one summary line per check
# at the end), 2 bad usage or missing tool. About 70 s with -j 2 on the
# 2-core build machine (planner/src/default_instances.cpp, which instantiates
# the whole planner template, takes the longest).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=""
jobs=2
filter='/(detmath/src|hal/src/(core|linux)|perf_model/src|engine_monitor/src|planner/src|firmware/src|firmware/linux)/[^/]+\.cpp$'
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -j) [[ $# -ge 2 ]] || { echo "run-clang-tidy.sh: -j needs a number" >&2; exit 2; }
        jobs="$2"; shift 2 ;;
    -*) echo "run-clang-tidy.sh: unknown option $1" >&2; exit 2 ;;
    *) if [[ -z "$build" ]]; then build="$1"; else filter="$1"; fi; shift ;;
  esac
done
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "run-clang-tidy.sh: -j needs a positive number" >&2; exit 2; }
build="${build:-$here/build}"

tidy="$(command -v clang-tidy-14 || command -v clang-tidy || true)"
runner="$(command -v run-clang-tidy-14 || command -v run-clang-tidy || true)"
if [[ -z "$tidy" || -z "$runner" ]]; then
  echo "run-clang-tidy.sh: clang-tidy 14 not found (Debian: apt-get install clang-tidy-14)" >&2
  exit 2
fi
if [[ ! -f "$build/compile_commands.json" ]]; then
  echo "run-clang-tidy.sh: $build/compile_commands.json missing; configure that build first" >&2
  exit 2
fi

out="$(mktemp)"
trap 'rm -f "$out" "$out.raw"' EXIT
start=$(date +%s)
# GCC-only warning flags in the compile commands are not clang-tidy's business,
# and -Werror must not turn clang's own warnings into tool errors.
set +e
"$runner" -quiet -j "$jobs" -clang-tidy-binary "$tidy" -p "$build" \
  -extra-arg=-Wno-unknown-warning-option -extra-arg=-Wno-error \
  "$filter" >"$out.raw" 2>/dev/null
rc=$?
# The runner always asks for colour; strip it.
sed 's/\x1b\[[0-9;]*m//g' "$out.raw" >"$out"
rm -f "$out.raw"
set -e
elapsed=$(( $(date +%s) - start ))

# One line per finding, deduplicated (a header seen from several files is
# reported once), relative to the repository.
findings="$(grep -E '^/[^ ]+:[0-9]+:[0-9]+: (warning|error):' "$out" | sed "s#^$here/##" | sort -u || true)"
if [[ -n "$findings" ]]; then
  # Print each finding with the lines clang-tidy showed under it.
  awk -v root="$here/" -v tidy="$tidy " '
    index($0, tidy) == 1 { show = 0; next }  # the runner echoes each command line
    /^\/[^ ]+:[0-9]+:[0-9]+: (warning|error):/ { sub(root, ""); show = !($0 in seen); seen[$0] = 1 }
    /^\/[^ ]+:[0-9]+:[0-9]+: note:/ { sub(root, "") }
    show { print }' "$out"
  echo
  echo "clang-tidy findings by check:"
  sed -E 's/.*\[([^]]+)\]$/\1/' <<<"$findings" | sort | uniq -c | sort -rn
  echo "run-clang-tidy.sh: $(wc -l <<<"$findings") finding(s) in ${elapsed}s"
  exit 1
fi
if [[ $rc -ne 0 ]]; then
  echo "run-clang-tidy.sh: clang-tidy failed (exit $rc) without a finding; output:" >&2
  cat "$out" >&2
  exit 2
fi
echo "run-clang-tidy.sh: clean ($(grep -cE "$filter" <(python3 -c 'import json,sys; [print(e["file"]) for e in json.load(open(sys.argv[1]))]' "$build/compile_commands.json" | sort -u)) files, ${elapsed}s)"
