#!/usr/bin/env bash
# CI never passes a test by skipping it (issue 12): the scripts and the
# configure-time placeholders that skip (exit 77) where a tool is missing must
# fail (exit 1) when the matching UAV_REQUIRE_* variable is 1, and still skip
# without it. The tools are hidden by a PATH with every /usr/bin program but
# the one the script needs.
set -u
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

# The programs the scripts use up to their skip; a PATH of only these (not a
# copy of /usr/bin: that took 25 s) hides every other tool.
basic_tools="bash sh env dirname basename sed grep awk cat mktemp rm mkdir ls printf readlink realpath tr head tail wc"

path_without() {  # tool -> a PATH directory with the basic tools but not it
  local d="$tmp/without-$1" t
  mkdir -p "$d"
  for t in $basic_tools; do
    if [ "$t" != "$1" ] && command -v "$t" >/dev/null 2>&1; then
      ln -sf "$(command -v "$t")" "$d/$t"
    fi
  done
  echo "$d"
}

expect() {  # what, wanted status, command...
  local what=$1 want=$2 rc
  shift 2
  "$@" >"$tmp/out" 2>&1
  rc=$?
  if [ "$rc" -eq "$want" ]; then
    echo "ok: $what (exit $rc)"
  else
    echo "FAIL: $what: exit $rc, wanted $want"
    sed 's/^/    /' "$tmp/out"
    fail=1
  fi
}

no_cppcheck=$(path_without cppcheck)
expect "cppcheck missing: skip" 77 env -u UAV_REQUIRE_STATIC_ANALYSIS PATH="$no_cppcheck" \
  bash "$root/tools/run-cppcheck.sh"
expect "cppcheck missing, UAV_REQUIRE_STATIC_ANALYSIS=1: fail" 1 env UAV_REQUIRE_STATIC_ANALYSIS=1 PATH="$no_cppcheck" \
  bash "$root/tools/run-cppcheck.sh"

no_valgrind=$(path_without valgrind)
budget=(bash "$root/tests/timing/callgrind_budget.sh" --name x --entry y --limit 1 -- /bin/true)
expect "valgrind missing: skip" 77 env -u UAV_REQUIRE_TIMING PATH="$no_valgrind" "${budget[@]}"
expect "valgrind missing, UAV_REQUIRE_TIMING=1: fail" 1 env UAV_REQUIRE_TIMING=1 PATH="$no_valgrind" "${budget[@]}"

# The placeholder tests CMake registers for a missing cross compiler, a
# compiler the budgets were not measured with, a missing clang-tidy.
for var in UAV_REQUIRE_MCU UAV_REQUIRE_TIMING UAV_REQUIRE_STATIC_ANALYSIS; do
  expect "placeholder, $var unset: skip" 77 env -u "$var" bash "$root/tests/support/skip_or_fail.sh" "$var" "a reason"
  expect "placeholder, $var=1: fail" 1 env "$var=1" bash "$root/tests/support/skip_or_fail.sh" "$var" "a reason"
done

# The python peers' skip (a missing Debian module).
expect "python module missing: skip" 77 env -u UAV_REQUIRE_TOOLS /usr/bin/python3 -c \
  "import sys; sys.path.insert(0, '$root/tests/interop'); import native_vectors; native_vectors.require_modules('uav_no_such_module')"
expect "python module missing, UAV_REQUIRE_TOOLS=1: fail" 1 env UAV_REQUIRE_TOOLS=1 /usr/bin/python3 -c \
  "import sys; sys.path.insert(0, '$root/tests/interop'); import native_vectors; native_vectors.require_modules('uav_no_such_module')"
exit $fail
