#!/usr/bin/env bash
# Host instruction budget of one workload entry, counted by callgrind.
#   callgrind_budget.sh --budgets FILE --name NAME --entry SYMBOL [--limit N] -- PROBE ARGS...
# Counts instructions (Ir) only inside SYMBOL and its callees
# (--collect-atstart=no --toggle-collect=SYMBOL), parses `totals:` of the
# callgrind output, prints the count and fails above the budget (budgets.txt
# entry NAME, or --limit N for the runner's own negative controls) or on a
# zero count. Exit 77 (ctest skip) when valgrind is not installed.
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
. "$here/budgets.sh"
budgets="" name="" entry="" limit=""
while [ $# -gt 0 ]; do
  case "$1" in
    --budgets) budgets=$2; shift 2 ;;
    --name) name=$2; shift 2 ;;
    --entry) entry=$2; shift 2 ;;
    --limit) limit=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "usage error: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ -z "$name" ] || [ -z "$entry" ] || [ $# -eq 0 ] || { [ -z "$budgets" ] && [ -z "$limit" ]; }; then
  echo "usage: callgrind_budget.sh --budgets FILE --name NAME --entry SYMBOL [--limit N] -- PROBE ARGS..." >&2
  exit 2
fi
if ! command -v valgrind >/dev/null 2>&1; then
  # shellcheck source=../support/skip_or_fail.sh
  . "$(dirname "${BASH_SOURCE[0]}")/../support/skip_or_fail.sh"
  skip_or_fail UAV_REQUIRE_TIMING "valgrind not installed (apt-get install valgrind)"
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A private output file: parallel ctest runs never share one.
valgrind --tool=callgrind --callgrind-out-file="$tmp/callgrind.out" --collect-atstart=no \
  --toggle-collect="$entry" --cache-sim=no --branch-sim=no "$@" >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
cat "$tmp/stdout"
if [ "$rc" -ne 0 ]; then
  cat "$tmp/stderr"
  echo "FAIL: the probe ended with status $rc under callgrind"
  exit 1
fi
count=$(awk '/^totals:/ { print $2; found = 1; exit } END { if (!found) exit 1 }' "$tmp/callgrind.out" 2>/dev/null) ||
  count=$(awk '/^summary:/ { print $2; exit }' "$tmp/callgrind.out")
case "$count" in
  ''|*[!0-9]*) cat "$tmp/stderr"; echo "FAIL: no totals/summary line in the callgrind output"; exit 1 ;;
esac
if [ -n "$limit" ]; then
  echo "timing_budget: $name Ir=$count limit=$limit (from the command line)"
  [ "$count" -eq 0 ] && { echo "FAIL: $name counted 0 Ir: the entry $entry never ran (renamed or inlined?)"; exit 1; }
  [ "$count" -gt "$limit" ] && { echo "FAIL: $name: $count Ir exceeds the budget $limit"; exit 1; }
  exit 0
fi
budget_check "callgrind.$name" "$count" Ir "$budgets"
