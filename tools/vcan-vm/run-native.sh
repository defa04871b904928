#!/usr/bin/env bash
# Run a hil guest script directly on a Linux host that has SocketCAN vcan,
# with the same environment the VM gives it (HIL_OUT, HIL_FILES, HIL_LIB,
# HIL_VCANS, HIL_MTU, the --bin programs first in PATH).
#
# Usage: run-native.sh [options] GUEST_SCRIPT [ARG...]
# Takes the options of run-in-vm.sh: --out, --bin, --file, --vcan, --mtu and
# --timeout mean the same; --mem, --smp, --icount, --offline, --keep are
# accepted and ignored (a native run is on real time); --quiet only stops the echo of the script's output.
#
# The interfaces are not created here (that needs root): each --vcan
# interface must exist, be up and have the --mtu MTU, e.g.
#   sudo modprobe vcan
#   sudo ip link add dev vcan0 type vcan
#   sudo ip link set vcan0 mtu 16
#   sudo ip link set up vcan0
# otherwise the script exits 77 (skip) and says what is missing (exit 1 with
# UAV_HIL_REQUIRE=1). Guest scripts that create or take down interfaces of
# their own need root here as well.
#
# Output: DIR/hil-console.log (the script's output), DIR/hil-result
# (mode=native, status, seconds). Exit status: the script's, 2 bad usage,
# 77 skip, 124 timeout.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
RUNNER=run-native
# shellcheck source-path=SCRIPTDIR source=runner-options.sh
. "$HERE/runner-options.sh"
# --mem, --smp, --icount, --offline and --keep are parsed and not used.
parse_runner_options "$@"
set -- "${guest_args[@]}"
script="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; shift
[ -f "$script" ] || bad_usage "guest script '$script' not found"
case "$timeout_s" in ''|*[!0-9]*) bad_usage "--timeout must be a number of seconds" ;; esac
[ ${#vcans[@]} -gt 0 ] || vcans=(vcan0)
if [ "${vcans[*]}" = none ]; then vcans=(); fi

[ -d /proc/net/can ] || skip "this kernel has no SocketCAN loaded (/proc/net/can missing; sudo modprobe vcan, or use run-in-vm.sh)"
for v in "${vcans[@]}"; do
  d="/sys/class/net/$v"
  [ -d "$d" ] || skip "no interface $v (sudo ip link add dev $v type vcan && sudo ip link set $v mtu $mtu && sudo ip link set up $v)"
  [ "$(cat "$d/type")" = 280 ] || skip "$v is not a CAN interface"
  [ "$(cat "$d/mtu")" = "$mtu" ] || skip "$v has MTU $(cat "$d/mtu"), the test wants $mtu (sudo ip link set $v down mtu $mtu up)"
  [ $(( $(cat "$d/flags") & 1 )) -eq 1 ] || skip "$v is down (sudo ip link set up $v)"
done

if [ -z "$out" ]; then
  out="$(mktemp -d "${TMPDIR:-/tmp}/uav-hil-out.XXXXXX")"
else
  mkdir -p "$out"
  if [ -n "$(ls -A "$out")" ]; then
    [ -f "$out/.uav-vm-out" ] || { echo "run-native: --out $out is not empty and not an earlier run's output; refusing to empty it" >&2; exit 2; }
    find "$out" -mindepth 1 -delete
  fi
fi
out="$(cd "$out" && pwd)"
touch "$out/.uav-vm-out"

work="$(mktemp -d "${TMPDIR:-/tmp}/uav-hil-native.XXXXXX")"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin" "$work/files"
for b in "${bins[@]}"; do
  [ -f "$b" ] && [ -x "$b" ] || bad_usage "--bin '$b' is not an executable file"
  ln -s "$(cd "$(dirname "$b")" && pwd)/$(basename "$b")" "$work/bin/$(basename "$b")"
done
for f in "${files[@]}"; do
  src="${f%%=*}"
  dest="${f#*=}"; [ "$dest" = "$f" ] && dest="$(basename "$src")"
  [ -f "$src" ] || bad_usage "--file '$src' not found"
  case "$dest" in /*|*..*|'') bad_usage "--file destination '$dest' must be a relative path without '..'" ;; esac
  mkdir -p "$work/files/$(dirname "$dest")"
  cp -L "$src" "$work/files/$dest"
done

export HIL_OUT="$out" HIL_FILES="$work/files" HIL_LIB="$HERE/guest-lib.sh"
export HIL_VCANS="${vcans[*]}" HIL_MTU="$mtu" PATH="$work/bin:$PATH"
console="$out/hil-console.log"
t0="$(date +%s.%N)"
set +e
if [ "$quiet" = 1 ]; then
  (cd "$out" && timeout -k 5 "$timeout_s" sh "$script" "$@") </dev/null >"$console" 2>&1
  rc=$?
else
  (cd "$out" && timeout -k 5 "$timeout_s" sh "$script" "$@") </dev/null 2>&1 | tee "$console"
  rc=${PIPESTATUS[0]}
fi
set -e
secs="$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')"
printf 'mode=native\nstatus=%s\nseconds=%s\n' "$rc" "$secs" >"$out/hil-result"
if [ "$rc" -eq 124 ]; then
  echo "run-native: TIMEOUT: the script did not finish within $timeout_s s" >&2
else
  echo "run-native: script exited $rc after $secs s (output in $out)" >&2
fi
exit "$rc"
