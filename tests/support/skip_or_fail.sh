#!/usr/bin/env bash
# A test that cannot run here: skip (exit 77, ctest reports "Skipped") with
# the reason, unless the environment variable VAR is 1, in which case the
# skip is a failure (exit 1). CI (.ci/run) sets the UAV_REQUIRE_* variables,
# so a test CI depends on never passes by being skipped.
#   skip_or_fail.sh VAR REASON...
# Scripts that can skip source this file and call skip_or_fail VAR REASON.
skip_or_fail() {
  local var=$1
  shift
  if [ "${!var:-0}" = 1 ]; then
    echo "FAILED ($var=1 requires this test to run): $*" >&2
    exit 1
  fi
  echo "SKIP: $*"
  exit 77
}
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  if [ $# -lt 2 ]; then
    echo "usage: skip_or_fail.sh VAR REASON..." >&2
    exit 2
  fi
  skip_or_fail "$@"
fi
