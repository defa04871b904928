# hil_mission, guest side: the planner and the simulator as two processes on
# a real vcan (in the VM, or a host with vcan), a whole mission on a hot day
# with a 30 % power loss, time-scaled for the emulated CPU; candump -L
# records the bus; then canplayer replays the simulator's side of the
# recording into a fresh planner on vcan1 (candump records what it sends).
# The host check (host/check_mission.py) decodes the logs with the project's
# DBC, checks routes, limits and the replan, and compares the routes.
#
# Arguments: TIME_SCALE (default 1; the VM runs on virtual time, ICOUNT in
# ../CMakeLists.txt) REPLAY_FLIGHT_S (default 65: flight seconds of the
# recording given to canplayer; the planner's routes of the mission come in
# its first 61 s).
# shellcheck source=tools/vcan-vm/guest-lib.sh
. "$HIL_LIB"

cd "$HIL_OUT" || hil_die "no output directory"
X="${1:-1}"
REPLAY_S="${2:-65}"
P="$HIL_FILES/profiles/uav1.toml"
S="$HIL_FILES/scenarios/paper-uav1.toml"
F="$HIL_FILES/scenarios/faults/hot-day-power-loss.toml"
# Logs on the guest's tmpfs while the processes run (9p is slow); copied to $HIL_OUT.
W=$(mktemp -d /tmp/hil-mission.XXXXXX) || hil_die "cannot create a work directory"
printf "time_scale=%s\nreplay_flight_s=%s\n" "$X" "$REPLAY_S" >"$W/params.txt"

# Both planners (the mission's, the replay's) start and stop the same way.
# candump on IFACE into LOG, then a uav-planner on IFACE with its JSON and
# stderr in $W/NAME.json, $W/NAME.err, once it has bound IFACE (WHO: the
# planner in the failure message). Sets dump and planner_pid.
start_recorded_planner() {  # IFACE LOG NAME WHO
  hil_candump_start "$2" "$1" || hil_die "candump did not start on $1"
  dump=$HIL_PID
  _before=$(hil_receivers "$1")
  uav-planner --can "$1" --profile "$P" --scenario "$S" --time-scale "$X" --log-level info \
    --json "$W/$3.json" 2>"$W/$3.err" &
  planner_pid=$!
  hil_wait_receivers "$1" $((_before + 1)) 20 || hil_die "$4 did not bind $1"
}
# SIGTERM to that planner, which must stop cleanly (WHAT: the check's text),
# then candump stopped once the last frames are written.
stop_recorded_planner() {  # WHAT
  kill -TERM "$planner_pid"
  hil_wait_exit "$planner_pid" 10
  _rc=$?
  hil_check "$1 (exit $_rc)" test "$_rc" -eq 0
  sleep 0.2
  hil_stop "$dump"
}

# --- 1. the mission ------------------------------------------------------------
start_recorded_planner vcan0 "$W/mission.log" planner uav-planner
t0=$(hil_now_cs)
uav-sim --can vcan0 --scenario "$S" --profile "$P" --faults "$F" --time-scale "$X" --duration-s 400 \
  --json "$W/sim.json" --log "$W/sim.log" >"$W/sim.out" 2>"$W/sim.err"
rc=$?
t1=$(hil_now_cs)
echo "mission_wall_cs=$((t1 - t0))" >>"$W/params.txt"
hil_check "uav-sim flew the mission: goal reached, clearance kept (exit $rc)" test "$rc" -eq 0
stop_recorded_planner "uav-planner stops cleanly on SIGTERM"
hil_check "every candump line is well formed (6 decimals)" test -z "$(hil_bad_log_lines "$W/mission.log")"
hil_check "route transfers on the bus" grep -q ' vcan0 320#' "$W/mission.log"
hil_check "route ACKs on the bus" grep -q ' vcan0 309#' "$W/mission.log"

# --- 2. canplayer into a fresh planner --------------------------------------------
# The simulator's side: everything but the planner's own frames (limits
# 300/301, route 320-323, heartbeat 33F), for the first REPLAY_S flight
# seconds (REPLAY_S / X wall seconds of the recording).
awk -v span="$REPLAY_S" -v x="$X" '
  /^\(/ { t = substr($1, 2, length($1) - 2) + 0; if (t0 == "") t0 = t; if ((t - t0) * x > span) exit }
  $3 !~ /^(300|301|32[0-3]|33F)#/ { print }' "$W/mission.log" >"$W/sim-side.log"
hil_check "the simulator's side of the recording is not empty" test -s "$W/sim-side.log"
start_recorded_planner vcan1 "$W/replay.log" replay-planner "the fresh uav-planner"
canplayer -I "$W/sim-side.log" vcan1=vcan0
crc=$?
hil_check "canplayer replayed the recording (exit $crc)" test "$crc" -eq 0
sleep 0.5
stop_recorded_planner "the fresh uav-planner stops cleanly"
hil_check "the fresh planner sent routes" grep -q ' vcan1 320#' "$W/replay.log"

cp "$W"/* "$HIL_OUT"/ || hil_fail "cannot copy the logs to the host"
echo "--- uav-sim summary"
cat "$W/sim.out"
echo "--- uav-planner stderr (last lines)"
tail -n 5 "$W/planner.err"
cat "$W/params.txt"
hil_done
