#!/usr/bin/python3
"""firmware_hil_smoke, host side: decode what uav-planner put on vcan0 with an
independent decoder (canmatrix, Debian python3-canmatrix) and the project's
DBC (hal/dbc/uav_native.dbc), and read its JSON summary.

Usage: check_planner_smoke.py OUT_DIR SOURCE_DIR

With no telemetry on the bus the planner must:
- send PLN_HEARTBEAT about once per second of flight time (the run used
  --time-scale 2: ~2 per wall second), PlannerState DEGRADED, every Stale*
  bit set, a valid CRC-8 and rolling counter in every frame;
- send PLN_LIMITS_A at 10 Hz flight time with Degraded = 1, LimitsSource =
  FALLBACK_TABLE and the profile's [fallback] values (5 deg climb, 29 deg
  turn, l_min 1200 m), PLN_LIMITS_B with range 140 km;
- stop on SIGTERM with a JSON summary whose counters match the bus.
Exit 0 when all hold, 1 otherwise, 77 when canmatrix is missing.
"""
import json
import pathlib
import re
import sys

try:
    import canmatrix
    import canmatrix.formats
except ImportError:
    print("SKIP: python3-canmatrix missing")
    sys.exit(77)

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[3] / "tests" / "support"))
from uav_crc import native_e2e_crc  # noqa: E402 (after the path)
from hil_checks import Checks  # noqa: E402 (after the path)

LINE = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-F]{3})#([0-9A-F]*)$")


def main():
    if len(sys.argv) != 3:
        print("usage: check_planner_smoke.py OUT_DIR SOURCE_DIR", file=sys.stderr)
        return 2
    out = pathlib.Path(sys.argv[1])
    src = pathlib.Path(sys.argv[2])
    check = Checks()

    db = canmatrix.formats.loadp_flat(str(src / "hal/dbc/uav_native.dbc"))
    frames = {}  # id -> list of (t, decoded, data)
    crc_bad = 0
    counter_bad = 0
    last_counter = {}
    for line in (out / "bus.log").read_text().splitlines():
        m = LINE.match(line)
        if not m:
            continue
        t = int(m.group(1)) + int(m.group(2)) * 1e-6
        cid = int(m.group(4), 16)
        data = bytes.fromhex(m.group(5))
        f = db.frame_by_id(canmatrix.ArbitrationId(cid))
        if f is None:
            continue
        dec = f.decode(data)
        if "Crc8" in dec:
            if native_e2e_crc(cid, data[:7]) != data[7]:
                crc_bad += 1
            c = dec["Counter"].raw_value
            if cid in last_counter and c != (last_counter[cid] + 1) % 16:
                counter_bad += 1
            last_counter[cid] = c
        frames.setdefault(cid, []).append((t, dec, data))

    hb = frames.get(0x33F, [])
    la = frames.get(0x300, [])
    lb = frames.get(0x301, [])
    check(crc_bad == 0, "every protected frame has a valid CRC-8 (%d bad)" % crc_bad)
    check(counter_bad == 0, "rolling counters advance by one per frame (%d breaks)" % counter_bad)
    check(len(hb) >= 4, "heartbeats received: %d" % len(hb))
    if len(hb) >= 2:
        span = hb[-1][0] - hb[0][0]
        rate = (len(hb) - 1) / span if span > 0 else 0.0
        check(1.5 <= rate <= 2.5, "heartbeat rate %.2f /s wall at time scale 2 (1 Hz flight time)" % rate)
    states = {str(d["PlannerState"].named_value) for _, d, _ in hb}
    check(states == {"DEGRADED"}, "PlannerState always DEGRADED (saw %s)" % sorted(states))
    stale_names = ["StaleEngFast", "StaleEngTemp", "StaleEngAux", "StaleFuel", "StaleAirData", "StaleAirSpeed",
                   "StaleNav", "StaleGoal"]
    check(all(all(d[n].raw_value == 1 for n in stale_names) for _, d, _ in hb), "every Stale* bit set")
    check(all(str(d["CanErrorState"].named_value) == "ERROR_ACTIVE" for _, d, _ in hb), "CanErrorState ERROR_ACTIVE")
    uptimes = [d["Uptime"].raw_value for _, d, _ in hb]
    check(uptimes == sorted(uptimes) and uptimes[-1] >= 4, "Uptime counts flight seconds: %s" % uptimes)
    check(len(la) >= 40, "PLN_LIMITS_A frames: %d" % len(la))
    check(all(d["Degraded"].raw_value == 1 for _, d, _ in la), "LIMITS_A Degraded = 1")
    check(all(str(d["LimitsSource"].named_value) == "FALLBACK_TABLE" for _, d, _ in la), "LimitsSource FALLBACK_TABLE")
    if la:
        d = la[-1][1]
        check(abs(float(d["MaxClimbAngle"].phys_value) - 5.0) < 0.006, "MaxClimbAngle = 5 deg (profile fallback)")
        check(abs(float(d["MaxTurnAngle"].phys_value) - 29.0) < 0.006, "MaxTurnAngle = 29 deg (profile fallback)")
        check(abs(float(d["MinSegmentLength"].phys_value) - 1200.0) < 0.5, "MinSegmentLength = 1200 m")
        check(d["LimitsValid"].raw_value == 1, "LimitsValid = 1 (the fallback table is usable)")
    check(len(lb) >= 8, "PLN_LIMITS_B frames: %d" % len(lb))
    if lb:
        d = lb[-1][1]
        check(abs(float(d["RangeRemaining"].phys_value) - 140000.0) < 50.0, "RangeRemaining = 140 km (fallback)")
        check(d["LimitsEpoch"].raw_value == la[-1][1]["LimitsEpoch"].raw_value if la else False,
              "LIMITS_A and _B carry the same epoch")

    summary = json.loads((out / "planner.json").read_text())
    check(summary["stop"] == "SIGTERM", "JSON: stopped by SIGTERM")
    check(summary["counters"]["heartbeats_sent"] == len(hb),
          "JSON heartbeats_sent %d = heartbeats on the bus %d" % (summary["counters"]["heartbeats_sent"], len(hb)))
    check(summary["counters"]["limits_a_sent"] == len(la),
          "JSON limits_a_sent %d = LIMITS_A on the bus %d" % (summary["counters"]["limits_a_sent"], len(la)))
    check(summary["route"]["valid"] is False, "JSON: no route (no navigation)")
    check(summary["planner_state"] == 3, "JSON: planner state DEGRADED")
    print("hil planner smoke: %d failure(s)" % check.failures)
    return 1 if check.failures else 0


if __name__ == "__main__":
    sys.exit(main())
