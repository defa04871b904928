#!/usr/bin/python3
"""hil_mission, host side: what came back from the two-process mission on a
real vcan, checked with independent tools: python-can reads the candump -L
logs, canmatrix decodes every frame with the project's DBC
(hal/dbc/uav_native.dbc), and this script reassembles the route transfers
itself (CRC-16/CCITT-FALSE over HDR and WP data, as docs/bus-protocol.md
specifies).

Usage: check_mission.py OUT_DIR SOURCE_DIR UAV_SIM [TOLERANCE_M [START_TOLERANCE_M]]

Pass when:
- every frame of the recording decodes with the DBC; every protected frame's
  CRC-8 is valid and its counter in sequence;
- routes arrived with a valid CRC-16 and the autopilot answered each with
  PLN_ROUTE_ACK ACCEPTED and the same CRC;
- the engine's available power (ENG_AUX) dropped by ~30 %, the planner's
  PLN_LIMITS_A moved to a new epoch with theta_max lower by more than 5 deg,
  and a route with ReplanReason LIMITS_CHANGED followed and was accepted;
- the simulator's summary (sim.json): goal reached, the required terrain
  clearance kept, the mission passed;
- replay: (a) `uav-sim --replay` of the recording on the host into a fresh
  in-process planner and (b) Debian's canplayer into a fresh uav-planner in
  the guest (replay.log) both yield the recorded planner's routes: same
  count, replan reasons and waypoint counts, every waypoint but the first
  within TOLERANCE_M (default 25 m) and the first (the aircraft's position
  when the plan began) within START_TOLERANCE_M (default 60 m). The replay
  cannot reproduce the original planner's exact timing: its loop phase
  against the frames is unknown, and a processing stall of the original
  restarts its 1 s wait for settled inputs, so a plan may begin up to about
  one second of flight (51 m) later than in the replay.
Exit 0 when all hold, 1 otherwise, 77 when python-can / canmatrix are missing.
"""
import json
import pathlib
import subprocess
import sys

try:
    import can
    import canmatrix
    import canmatrix.formats
except ImportError as e:  # pragma: no cover
    print("SKIP: %s (install python3-can python3-canmatrix)" % e)
    sys.exit(77)

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[3] / "tests" / "support"))
from hil_checks import Checks  # noqa: E402 (after the path)
from uav_crc import crc16_ccitt_false, native_e2e_crc  # noqa: E402 (after the path)


class Bus:
    """One recording, decoded."""

    def __init__(self, path, db):
        self.frames = []  # (t, name, decoded dict name -> phys/raw, data, id)
        self.unknown = 0
        self.crc_bad = 0
        self.counter_gaps = 0
        last_counter = {}
        for msg in can.LogReader(str(path)):
            if msg.is_error_frame:
                continue
            f = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id, extended=msg.is_extended_id))
            if f is None:
                self.unknown += 1
                continue
            data = bytes(msg.data)
            dec = f.decode(data)
            if "Crc8" in dec:
                cid = msg.arbitration_id
                if native_e2e_crc(cid, data[:7]) != data[7]:
                    self.crc_bad += 1
                c = dec["Counter"].raw_value
                if cid in last_counter and c != (last_counter[cid] + 1) % 16:
                    self.counter_gaps += 1
                last_counter[cid] = c
            self.frames.append((msg.timestamp, f.name, dec, data))

    def of(self, name):
        return [x for x in self.frames if x[1] == name]

    def routes(self):
        """Distinct routes with a valid CRC-16, in order of first transfer."""
        out = []
        bad = 0
        cur = None
        for t, name, dec, data in self.frames:
            if name == "PLN_ROUTE_HDR":
                cur = {"t": t, "hdr": dec, "crc": crc16_ccitt_false(data), "wps": []}
            elif name == "PLN_ROUTE_WP" and cur is not None:
                if int(dec["WpIndex"].raw_value) != len(cur["wps"]):
                    bad += 1
                    cur = None
                    continue
                cur["crc"] = crc16_ccitt_false(data, cur["crc"])
                cur["wps"].append((float(dec["WpEast"].phys_value), float(dec["WpNorth"].phys_value),
                                   float(dec["WpUp"].phys_value)))
            elif name == "PLN_ROUTE_END" and cur is not None:
                hdr = cur["hdr"]
                ok = (int(dec["RouteId"].raw_value) == int(hdr["RouteId"].raw_value)
                      and int(dec["NumWaypoints"].raw_value) == len(cur["wps"]) == int(hdr["NumWaypoints"].raw_value)
                      and int(dec["RouteCrc16"].raw_value) == cur["crc"])
                if not ok:
                    bad += 1
                else:
                    key = (int(hdr["RouteId"].raw_value), cur["crc"])
                    if not any(r["key"] == key for r in out):
                        out.append({"key": key, "t": cur["t"], "id": key[0], "crc": key[1],
                                    "reason": str(hdr["ReplanReason"].signal.values.get(
                                        int(hdr["ReplanReason"].raw_value), hdr["ReplanReason"].raw_value)),
                                    "epoch": int(hdr["LimitsEpoch"].raw_value), "wps": cur["wps"]})
                cur = None
        return out, bad


def compare(a, b, tol, start_tol):
    if len(a) != len(b):
        return False, "%d routes vs %d" % (len(a), len(b))
    worst = 0.0
    worst_start = 0.0
    for i, (p, q) in enumerate(zip(a, b)):
        if p["reason"] != q["reason"]:
            return False, "route %d: reason %s vs %s" % (i, p["reason"], q["reason"])
        if len(p["wps"]) != len(q["wps"]):
            return False, "route %d: %d vs %d waypoints" % (i, len(p["wps"]), len(q["wps"]))
        for k, (u, v) in enumerate(zip(p["wps"], q["wps"])):
            d = sum((x - y) ** 2 for x, y in zip(u, v)) ** 0.5
            if k == 0:
                worst_start = max(worst_start, d)
            else:
                worst = max(worst, d)
    ok = worst <= tol and worst_start <= start_tol
    return ok, "largest difference: start %.2f m (tolerance %.0f m), other waypoints %.2f m (tolerance %.0f m)" % (
        worst_start, start_tol, worst, tol)


def main():
    if len(sys.argv) not in (4, 5, 6):
        print("usage: check_mission.py OUT_DIR SOURCE_DIR UAV_SIM [TOLERANCE_M [START_TOLERANCE_M]]",
              file=sys.stderr)
        return 2
    out = pathlib.Path(sys.argv[1])
    src = pathlib.Path(sys.argv[2])
    uav_sim = sys.argv[3]
    tol = float(sys.argv[4]) if len(sys.argv) >= 5 else 25.0
    start_tol = float(sys.argv[5]) if len(sys.argv) >= 6 else 60.0
    check = Checks()

    params = dict(line.split("=", 1) for line in (out / "params.txt").read_text().split())
    scale = float(params["time_scale"])
    replay_s = float(params["replay_flight_s"])
    print("info: time scale %g, mission %.1f s wall" % (scale, int(params.get("mission_wall_cs", "0")) / 100.0))
    db = canmatrix.formats.loadp_flat(str(src / "hal/dbc/uav_native.dbc"))
    bus = Bus(out / "mission.log", db)
    check(len(bus.frames) > 10000, "the recording holds %d decoded frames" % len(bus.frames))
    check(bus.unknown == 0, "every frame decodes with the project's DBC (%d unknown)" % bus.unknown)
    check(bus.crc_bad == 0, "every CRC-8 valid (%d bad)" % bus.crc_bad)
    check(bus.counter_gaps == 0, "every rolling counter in sequence (%d gaps)" % bus.counter_gaps)

    routes, bad = bus.routes()
    check(bad == 0, "every route transfer complete with a valid CRC-16 (%d bad)" % bad)
    check(len(routes) >= 2, "%d distinct routes on the bus" % len(routes))
    acks = [(int(d["RouteId"].raw_value), str(d["AckStatus"].signal.values.get(int(d["AckStatus"].raw_value))),
             int(d["ReceivedCrc16"].raw_value)) for _, _, d, _ in bus.of("PLN_ROUTE_ACK")]
    for r in routes:
        ok = any(a[0] == r["id"] and a[1] == "ACCEPTED" and a[2] == r["crc"] for a in acks)
        check(ok, "route %d (%s, CRC 0x%04X) acknowledged ACCEPTED" % (r["id"], r["reason"], r["crc"]))
    check(all(a[1] == "ACCEPTED" for a in acks), "no rejected transfer (%d ACKs)" % len(acks))

    # The power loss on the bus, the limits before and after, the replan.
    aux = [(t, float(d["MaxAvailablePower"].phys_value)) for t, _, d, _ in bus.of("ENG_AUX")]
    t_loss = None
    for (t0, p0), (t1, p1) in zip(aux, aux[1:]):
        if p1 < 0.8 * p0:
            t_loss, p_before, p_after = t1, p0, p1
            break
    check(t_loss is not None, "ENG_AUX shows the power loss")
    if t_loss is not None:
        check(abs(p_after / p_before - 0.7) < 0.02, "available power %.0f -> %.0f W (x %.3f)" %
              (p_before, p_after, p_after / p_before))
        lim = [(t, float(d["MaxClimbAngle"].phys_value), int(d["LimitsEpoch"].raw_value))
               for t, _, d, _ in bus.of("PLN_LIMITS_A")]
        before = [x for x in lim if x[0] < t_loss]
        after = [x for x in lim if x[0] >= t_loss and before and x[2] != before[-1][2]]
        check(bool(before) and bool(after), "a new limits epoch after the loss")
        if before and after:
            b, a = before[-1], after[0]
            check(a[1] < b[1] - 5.0, "theta_max %.2f -> %.2f deg (epoch %d -> %d), %.2f flight s after the loss" %
                  (b[1], a[1], b[2], a[2], (a[0] - t_loss) * scale))
            replans = [r for r in routes if r["t"] >= a[0] and r["reason"] == "LIMITS_CHANGED"]
            check(bool(replans), "a LIMITS_CHANGED replan followed")
            if replans:
                check((replans[0]["t"] - t_loss) * scale < 5.0,
                      "... %.2f flight s after the loss, epoch %d" % ((replans[0]["t"] - t_loss) * scale,
                                                                      replans[0]["epoch"]))

    sim = json.loads((out / "sim.json").read_text())
    check(sim["result"]["goal_reached"], "sim.json: goal reached at %s s" % sim["time_to_goal_s"])
    check(sim["result"]["clearance_kept"] and sim["clearance"]["min_m"] >= sim["clearance"]["required_m"],
          "sim.json: clearance kept (min %.1f m, required %.0f m)" % (sim["clearance"]["min_m"],
                                                                     sim["clearance"]["required_m"]))
    check(sim["result"]["passed"], "sim.json: mission passed")
    planner = json.loads((out / "planner.json").read_text())
    print("info: planner: %d steps, %d timer overruns, %d fallback entries, %d replans, %d no solution" %
          (planner["counters"]["steps"], planner["timer_overruns"], planner["counters"]["fallback_entries"],
           planner["counters"]["replans_started"], planner["counters"]["no_solution"]))
    check(planner["counters"]["fallback_entries"] == 0, "the planner never fell back (inputs always fresh)")
    replay_planner = json.loads((out / "replay-planner.json").read_text())
    print("info: fresh planner: %d steps, %d fallback entries, %d replans" %
          (replay_planner["counters"]["steps"], replay_planner["counters"]["fallback_entries"],
           replay_planner["counters"]["replans_started"]))

    # (a) the recording into a fresh in-process planner on the host.
    cmd = [uav_sim, "--replay", str(out / "mission.log"), "--scenario", str(src / "scenarios/paper-uav1.toml"),
           "--profile", str(src / "profiles/uav1.toml"), "--time-scale", str(scale),
           "--replay-tolerance-m", str(tol), "--replay-start-tolerance-m", str(start_tol),
           "--json", str(out / "replay-host.json")]
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    print(res.stdout, end="")
    check(res.returncode == 0, "uav-sim --replay of the recording yields the same routes (exit %d)" % res.returncode)

    # (b) canplayer into a fresh uav-planner in the guest.
    fresh = Bus(out / "replay.log", db)
    fresh_routes, fresh_bad = fresh.routes()
    check(fresh_bad == 0 and fresh.crc_bad == 0, "the fresh planner's frames are valid")
    t_first = bus.frames[0][0]
    recorded = [r for r in routes if (r["t"] - t_first) * scale <= replay_s - 2.0]
    ok, detail = compare(recorded, fresh_routes, tol, start_tol)
    check(ok, "canplayer into a fresh uav-planner: %d routes as recorded; %s" % (len(fresh_routes), detail))

    print("host check: %s" % ("all passed" if check.failures == 0 else "%d failed" % check.failures))
    return 0 if check.failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
