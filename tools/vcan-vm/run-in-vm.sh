#!/usr/bin/env bash
# Run a guest shell script inside a QEMU VM (stock Debian kernel, busybox
# initramfs) that has real SocketCAN vcan interfaces, and return its status.
#
# Usage: run-in-vm.sh [options] GUEST_SCRIPT [ARG...]
#
# Options:
#   --out DIR          host directory shared with the guest at /hil/out (9p);
#                      logs and results land here. Emptied first if it is an
#                      earlier run's output (marker .uav-vm-out) or empty;
#                      any other non-empty directory is refused.
#                      Default: a new directory under ${TMPDIR:-/tmp}.
#   --bin PATH         host executable to put into the guest as
#                      /hil/bin/<name> (in PATH), with every shared library
#                      ldd lists, at the same path. Repeatable.
#   --file SRC[=DEST]  host file to put into the guest at /hil/files/DEST
#                      (default DEST: the file's name). Repeatable.
#   --vcan NAME        vcan interface to create and bring up (repeatable;
#                      default: vcan0). --vcan none creates none.
#   --mtu N            MTU of the vcan interfaces: 16 (classic CAN, default)
#                      or 72 (CAN FD).
#   --timeout S        wall-clock limit for the whole VM (default 120 s);
#                      exceeding it kills QEMU and exits 124.
#   --mem MB           guest memory (default 256)
#   --smp N            guest CPUs (default 1)
#   --icount SHIFT     run the guest on virtual time: QEMU -icount
#                      shift=SHIFT,sleep=off. The guest clock advances 2^SHIFT
#                      ns per executed instruction and jumps over idle time,
#                      so guest programs see an unloaded machine (no host
#                      scheduling stalls) and idle waits cost no wall time.
#                      SHIFT 0..10; "off" (default) = wall-clock time.
#                      Overridden by UAV_HIL_ICOUNT (same values) if set.
#   --offline          use only the cached kernel, never ask apt
#   --quiet            do not echo the guest console (it is still saved;
#                      its last 40 lines are printed if the script fails)
#   --keep             keep the per-run work directory (initramfs parts)
#   -h, --help
#
# In the guest: the script runs as root under busybox sh with the working
# directory /hil/out; environment HIL_OUT=/hil/out, HIL_FILES=/hil/files,
# HIL_LIB=/hil/lib.sh (helpers, see guest-lib.sh), HIL_VCANS, HIL_MTU.
# Available: busybox, candump, cansend, canplayer, cangen, the --bin programs.
#
# Output: DIR/hil-console.log (the whole serial console), DIR/hil-result
# (mode=vm, status=..., seconds=...), plus whatever the guest script writes.
#
# Exit status: the guest script's own status, or
#   2   bad usage
#   77  a prerequisite is missing (qemu, busybox-static, can-utils, no kernel
#       could be fetched, not an x86-64 host): the message says which. ctest
#       treats it as a skip (SKIP_RETURN_CODE 77). With UAV_HIL_REQUIRE=1 the
#       same conditions exit 1 instead, for CI that must not skip.
#   124 the VM exceeded --timeout
#   125 the harness or the VM failed (no result line on the console)
# Environment: UAV_VM_CACHE (cache directory, default
# $HOME/.cache/uav-vcan-vm), UAV_HIL_REQUIRE, UAV_HIL_ICOUNT (see --icount), UAV_VM_BOOT=bzimage (boot the
# compressed image instead of the PVH vmlinux), and those of fetch-kernel.sh.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
CACHE="${UAV_VM_CACHE:-${HOME:-/tmp}/.cache/uav-vcan-vm}"
export UAV_VM_CACHE="$CACHE"
# Bump when the base initramfs layout changes (part of its cache key).
LAYOUT=1
CAN_UTILS="candump cansend canplayer cangen"

is_uint() { case "$1" in ''|*[!0-9]*) return 1 ;; esac; }

RUNNER=run-in-vm
# shellcheck source-path=SCRIPTDIR source=runner-options.sh
. "$HERE/runner-options.sh"
parse_runner_options "$@"
set -- "${guest_args[@]}"
script="$1"; shift
[ -f "$script" ] || bad_usage "guest script '$script' not found"
case "$mtu" in 16|72) ;; *) bad_usage "--mtu must be 16 or 72, not '$mtu'" ;; esac
is_uint "$timeout_s" && [ "$timeout_s" -gt 0 ] || bad_usage "--timeout must be a positive number of seconds"
is_uint "$mem_mb" && [ "$mem_mb" -ge 64 ] || bad_usage "--mem must be at least 64 (MB)"
is_uint "$smp" && [ "$smp" -ge 1 ] && [ "$smp" -le 8 ] || bad_usage "--smp must be 1..8"
icount="${UAV_HIL_ICOUNT:-$icount}"
if [ "$icount" != off ]; then
  is_uint "$icount" && [ "$icount" -le 10 ] || bad_usage "--icount must be 0..10 or off, not '$icount'"
fi
[ ${#vcans[@]} -gt 0 ] || vcans=(vcan0)
if [ "${vcans[*]}" = none ]; then vcans=(); fi
for v in "${vcans[@]}"; do
  [[ "$v" =~ ^[a-zA-Z][a-zA-Z0-9_]{0,14}$ ]] || bad_usage "bad interface name '$v'"
done
for b in "${bins[@]}"; do
  [ -f "$b" ] && [ -x "$b" ] || bad_usage "--bin '$b' is not an executable file"
  missing_libs="$(ldd "$b" 2>/dev/null | awk '/=> not found/ {print $1}' | tr '\n' ' ' || true)"
  [ -z "$missing_libs" ] || bad_usage "--bin '$b' needs libraries ldd cannot find: $missing_libs"
done
for f in "${files[@]}"; do
  src="${f%%=*}"
  [ -f "$src" ] || bad_usage "--file '$src' not found"
  dest="${f#*=}"; [ "$dest" = "$f" ] && dest="$(basename "$src")"
  case "$dest" in /*|*..*|'') bad_usage "--file destination '$dest' must be a relative path without '..'" ;; esac
done

fail() { echo "run-in-vm: $*" >&2; exit 125; }

# --- prerequisites --------------------------------------------------------
[ "$(uname -m)" = x86_64 ] || skip "host is $(uname -m); the test VM runs x86-64 host binaries"
QEMU="$(command -v qemu-system-x86_64 || true)"
[ -n "$QEMU" ] || skip "qemu-system-x86_64 not found (apt-get install qemu-system-x86)"
BUSYBOX=/bin/busybox
[ -x "$BUSYBOX" ] && ! ldd "$BUSYBOX" >/dev/null 2>&1 ||
  skip "$BUSYBOX is missing or not static (apt-get install busybox-static)"
command -v cpio >/dev/null 2>&1 || skip "cpio not found (apt-get install cpio)"
for u in $CAN_UTILS; do
  command -v "$u" >/dev/null 2>&1 || skip "$u not found (apt-get install can-utils)"
done
command -v timeout >/dev/null 2>&1 || skip "timeout (coreutils) not found"

fetch_args=(--quiet)
[ "$offline" = 1 ] && fetch_args+=(--offline)
set +e
fetch_msg="$("$HERE/fetch-kernel.sh" "${fetch_args[@]}" 2>&1)"
fetch_rc=$?
set -e
if [ $fetch_rc -ne 0 ]; then
  skip "no VM kernel: ${fetch_msg:-fetch-kernel.sh exited $fetch_rc}"
fi
KDIR="$(readlink -f "$CACHE/kernel")"  # resolved once: a kernel update cannot swap it mid-run

# --- output directory -----------------------------------------------------
if [ -z "$out" ]; then
  out="$(mktemp -d "${TMPDIR:-/tmp}/uav-vm-out.XXXXXX")"
else
  mkdir -p "$out"
  if [ -n "$(ls -A "$out")" ]; then
    [ -f "$out/.uav-vm-out" ] || fail "--out $out is not empty and not an earlier run's output; refusing to empty it"
    find "$out" -mindepth 1 -delete
  fi
fi
out="$(cd "$out" && pwd)"
touch "$out/.uav-vm-out"

work="$(mktemp -d "${TMPDIR:-/tmp}/uav-vm-work.XXXXXX")"
cleanup() { if [ "$keep" = 1 ]; then echo "run-in-vm: work directory kept: $work" >&2; else rm -rf "$work"; fi; }
trap cleanup EXIT

# --- helpers for building initramfs trees ---------------------------------
# Copy a host executable and every shared library it needs (ldd) into ROOT,
# keeping absolute library paths so the guest's loader finds them by default.
copy_libs() {  # root binary
  local root="$1" bin="$2" lib
  # "not a dynamic executable" (static) gives no paths and a non-zero status.
  for lib in $(ldd "$bin" 2>/dev/null | grep -o '/[^ )]*' || true); do
    [ -e "$root$lib" ] && continue
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  done
}
pack() {  # root out-file
  (cd "$1" && find . -mindepth 1 -print0 | LC_ALL=C sort -z |
     cpio --null --create --format=newc --owner=0:0 --quiet) >"$2"
}

# --- base initramfs (cached) ----------------------------------------------
# Everything that does not change from run to run: busybox, the modules,
# can-utils and their libraries, /init and the guest helpers.
base_key="$( {
  echo "layout=$LAYOUT"
  cat "$KDIR/STAMP" "$KDIR/modules.load"
  sha256sum "$BUSYBOX" "$HERE/guest-init.sh" "$HERE/guest-lib.sh"
  for u in $CAN_UTILS; do sha256sum "$(command -v "$u")"; done
  for lib in $(ldd "$(command -v candump)" | grep -o '/[^ )]*'); do sha256sum "$lib"; done
} | sha256sum | cut -c1-16)"
base="$CACHE/initramfs/base-$base_key.cpio.gz"
if [ ! -s "$base" ]; then
  mkdir -p "$CACHE/initramfs"
  exec 8>"$CACHE/initramfs/.lock"
  command -v flock >/dev/null 2>&1 && flock 8
  if [ ! -s "$base" ]; then
    broot="$work/base"
    mkdir -p "$broot"/{bin,sbin,usr/bin,usr/sbin,lib/modules,etc/uav-vm,proc,sys,dev,tmp,run,root,hil/out,hil/bin,hil/files}
    cp "$BUSYBOX" "$broot/bin/busybox"
    for applet in $("$BUSYBOX" --list-full); do
      [ -e "$broot/$applet" ] || ln -s /bin/busybox "$broot/$applet"
    done
    for u in $CAN_UTILS; do
      rm -f "$broot/usr/bin/$u"
      cp "$(command -v "$u")" "$broot/usr/bin/$u"
      copy_libs "$broot" "$(command -v "$u")"
    done
    cp "$KDIR"/modules/*.ko "$broot/lib/modules/"
    cp "$KDIR/modules.load" "$broot/etc/uav-vm/modules.load"
    cp "$HERE/guest-init.sh" "$broot/init"
    cp "$HERE/guest-lib.sh" "$broot/hil/lib.sh"
    chmod 755 "$broot/init"
    pack "$broot" "$work/base.cpio"
    gzip -1 -n <"$work/base.cpio" >"$base.tmp.$$"
    # An uncompressed archive that follows must start 4-byte aligned; the
    # kernel skips the zero padding.
    pad=$(( (4 - $(stat -c %s "$base.tmp.$$") % 4) % 4 ))
    head -c "$pad" /dev/zero >>"$base.tmp.$$"
    mv "$base.tmp.$$" "$base"
    # Keep the cache small: only the current base.
    find "$CACHE/initramfs" -name 'base-*.cpio.gz' ! -name "base-$base_key.cpio.gz" -delete
  fi
  exec 8>&-
fi

# --- per-run initramfs part -----------------------------------------------
# Appended to the base as a second cpio archive (the kernel unpacks a
# concatenation in order).
rroot="$work/run"
mkdir -p "$rroot/hil/bin" "$rroot/hil/files"
cp "$script" "$rroot/hil/run.sh"
for b in "${bins[@]}"; do
  cp -L "$b" "$rroot/hil/bin/$(basename "$b")"
  copy_libs "$rroot" "$b"
done
for f in "${files[@]}"; do
  src="${f%%=*}"
  dest="${f#*=}"; [ "$dest" = "$f" ] && dest="$(basename "$src")"
  mkdir -p "$rroot/hil/files/$(dirname "$dest")"
  cp -L "$src" "$rroot/hil/files/$dest"
done
nonce="$(od -An -N8 -tx8 /dev/urandom | tr -d ' \n')"
sq() { local s="$1"; printf "'%s'" "${s//\'/\'\\\'\'}"; }
{
  echo "HIL_NONCE=$nonce"
  echo "HIL_VCANS='${vcans[*]}'"
  echo "HIL_MTU=$mtu"
} >"$rroot/hil/config"
{
  printf 'set --'
  for a in "$@"; do printf ' %s' "$(sq "$a")"; done
  printf '\n'
} >"$rroot/hil/args.sh"
pack "$rroot" "$work/run.cpio"
cat "$base" "$work/run.cpio" >"$work/initrd.img"

# --- boot -----------------------------------------------------------------
console="$out/hil-console.log"
: >"$console"
# The decompressed kernel boots through its PVH entry (no BIOS, no in-guest
# decompression): about 3 s instead of 6 s under TCG. KVM is not used: a KVM
# guest hung at boot on this project's machines.
kernel="$KDIR/vmlinuz"
if [ -s "$KDIR/vmlinux" ] && [ "${UAV_VM_BOOT:-pvh}" = pvh ]; then kernel="$KDIR/vmlinux"; fi
qemu_args=(
  -accel tcg -machine pc -m "$mem_mb" -smp "$smp"
  -nodefaults -no-user-config -display none -no-reboot
  -serial stdio -monitor none
  -kernel "$kernel" -initrd "$work/initrd.img"
  -append "console=ttyS0 quiet loglevel=3 panic=-1 mitigations=off 8250.nr_uarts=1 rdinit=/init"
  -virtfs "local,path=$out,mount_tag=hilout,security_model=none,id=hilout"
)
if [ "$icount" != off ]; then qemu_args+=(-icount "shift=$icount,sleep=off"); fi
t0="$(date +%s.%N)"
# --foreground keeps QEMU in this shell's process group, so Ctrl-C and
# ctest's kill reach it; it has no children that could escape the limit.
set +e
if [ "$quiet" = 1 ]; then
  timeout --foreground -k 5 "$timeout_s" "$QEMU" "${qemu_args[@]}" </dev/null >"$console" 2>&1
  qrc=$?
else
  timeout --foreground -k 5 "$timeout_s" "$QEMU" "${qemu_args[@]}" </dev/null 2>&1 | tee "$console"
  qrc=${PIPESTATUS[0]}
fi
set -e
t1="$(date +%s.%N)"
secs="$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')"

# Serial lines end in CR LF.
# A kernel message may share the line, so look for the marker anywhere in it.
status="$(tr -d '\r' <"$console" | awk -v m="UAV-VM-RESULT $nonce " '
  { i = index($0, m); if (i > 0) { r = substr($0, i + length(m)); sub(/[^0-9].*$/, "", r); s = r } }
  END { print s }')"
# A result line counts even if QEMU then failed to power off in time.
if [ -z "$status" ] && { [ "$qrc" -eq 124 ] || [ "$qrc" -eq 137 ]; }; then
  printf 'mode=vm\nstatus=124\nseconds=%s\n' "$secs" >"$out/hil-result"
  echo "run-in-vm: TIMEOUT: the VM did not finish within $timeout_s s (console: $console)" >&2
  if [ "$quiet" = 1 ]; then tr -d '\r' <"$console" | tail -n 20 | sed 's/^/  | /' >&2; fi
  exit 124
fi
if [ -z "$status" ] || ! is_uint "$status"; then
  printf 'mode=vm\nstatus=125\nseconds=%s\n' "$secs" >"$out/hil-result"
  echo "run-in-vm: the VM ended (qemu status $qrc) without a result line; last console lines:" >&2
  tr -d '\r' <"$console" | tail -n 20 | sed 's/^/  | /' >&2
  exit 125
fi
printf "mode=vm\nstatus=%s\nseconds=%s\n" "$status" "$secs" >"$out/hil-result"
if [ "$status" != 0 ] && [ "$quiet" = 1 ]; then
  echo "run-in-vm: last console lines:" >&2
  tr -d '\r' <"$console" | tail -n 40 | sed 's/^/  | /' >&2
fi
echo "run-in-vm: guest script exited $status after $secs s (output in $out)" >&2
exit "$status"
