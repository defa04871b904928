# shellcheck shell=bash
# The command line that run-in-vm.sh and run-native.sh share (one parser, so
# hil-test.sh can hand the same options to either; run-in-vm.sh --help says
# what each means). Sourced by both after they set RUNNER (the name in their
# messages).
#
# parse_runner_options ARG...: sets out, bins, files, vcans, mtu, timeout_s,
# mem_mb, smp, icount, offline, quiet, keep (defaults below); --help prints
# the sourcing script's header and exits 0; bad usage (also: no guest script)
# exits 2. The guest script and its arguments are left in the array guest_args.

out="" timeout_s=120 mem_mb=256 smp=1 mtu=16 offline=0 quiet=0 keep=0 icount=off
bins=() files=() vcans=()

bad_usage() { echo "$RUNNER: $*" >&2; exit 2; }
need_arg() { [ $# -ge 2 ] || bad_usage "$1 needs a value"; }
# A missing prerequisite: exit 77 (a skip), or 1 where CI must not skip.
skip() {
  if [ "${UAV_HIL_REQUIRE:-0}" = 1 ]; then
    echo "$RUNNER: FAILED (UAV_HIL_REQUIRE=1): $*" >&2
    exit 1
  fi
  echo "$RUNNER: SKIPPED: $*" >&2
  exit 77
}

parse_runner_options() {
  while [ $# -gt 0 ]; do
    case "$1" in
      --out) need_arg "$@"; out="$2"; shift ;;
      --bin) need_arg "$@"; bins+=("$2"); shift ;;
      --file) need_arg "$@"; files+=("$2"); shift ;;
      --vcan) need_arg "$@"; vcans+=("$2"); shift ;;
      --mtu) need_arg "$@"; mtu="$2"; shift ;;
      --timeout) need_arg "$@"; timeout_s="$2"; shift ;;
      --mem) need_arg "$@"; mem_mb="$2"; shift ;;
      --smp) need_arg "$@"; smp="$2"; shift ;;
      --icount) need_arg "$@"; icount="$2"; shift ;;
      --offline) offline=1 ;;
      --quiet) quiet=1 ;;
      --keep) keep=1 ;;
      -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
      --) shift; break ;;
      -*) bad_usage "unknown option '$1' (see --help)" ;;
      *) break ;;
    esac
    shift
  done
  [ $# -ge 1 ] || bad_usage "no guest script given (see --help)"
  guest_args=("$@")
}
