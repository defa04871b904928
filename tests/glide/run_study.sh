#!/bin/sh
# The engine-out study (issue 11) for both aircraft, then the independent
# offline check of its result (offline_check.py). Usage:
#   run_study.sh UAV_SIM SOURCE_DIR OUT_DIR TIMES
# TIMES failure instants per day and wind (the full study: 52; CI: fewer).
set -eu
sim=$1
src=$2
out=$3
times=$4
mkdir -p "$out"
# Bad options are usage errors (exit 2), not a crash.
if "$sim" --engine-out-study --scenario "$src/scenarios/paper-uav1.toml" --profile "$src/profiles/uav1.toml" \
     --study-times 0 --quiet 2>/dev/null; then
  echo "run_study.sh: --study-times 0 was accepted" >&2
  exit 1
else
  rc=$?
  [ "$rc" -eq 2 ] || { echo "run_study.sh: --study-times 0 gave exit $rc, expected 2" >&2; exit 1; }
fi
for a in 1 2; do
  "$sim" --engine-out-study --scenario "$src/scenarios/paper-uav$a.toml" --profile "$src/profiles/uav$a.toml" \
    --study-times "$times" --study-aircraft "UAV$a" --json "$out/study-uav$a.json" --markdown "$out/study-uav$a.md"
  cat "$out/study-uav$a.md"
done
# Each study names its scenario (the world the check rebuilds); every
# criterion decides (footprint, 98 % gate rate, clearance, no-site report).
python3 "$src/tests/glide/offline_check.py" \
  --json "$out/offline-check.json" "$out/study-uav1.json" "$out/study-uav2.json"
