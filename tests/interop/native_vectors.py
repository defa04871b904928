"""Independent reference encoder for the native bus profile, and the golden
vectors shared by the C++ unit test (hal/tests/native_golden_test.cpp) and the
interop tests.

Nothing here comes from the C++ encoder: signal layout and scaling come from
hal/dbc/uav_native.dbc through canmatrix (Debian python3-canmatrix 0.9.5),
raw values are computed with Decimal arithmetic from the physical values,
and the CRC-8/SAE-J1850 and the counter are computed by the functions below
(CRC checked against the catalogue check value 0x4B).

Run `/usr/bin/python3 native_vectors.py` to print the vectors as cansend
strings (this is how the hex in native_golden_test.cpp was produced).
"""
import decimal
import json
import os
import random
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tests" / "support"))
from uav_crc import native_e2e_crc  # noqa: E402 (after the path)

try:
    import canmatrix
    import canmatrix.formats
except ImportError:  # pragma: no cover - reported by the tests as a skip
    canmatrix = None

HERE = os.path.dirname(os.path.abspath(__file__))
DBC = os.path.normpath(os.path.join(HERE, "..", "..", "hal", "dbc", "uav_native.dbc"))
NA = "NA"

# (message, {signal: physical value as text, or NA}, counter or None)
VECTORS = [
    ("PLN_LIMITS_A", {"MaxClimbAngle": "26.87", "MaxTurnAngle": "47.34", "MinSegmentLength": "1200",
                      "LimitsEpoch": "1", "LimitsValid": "1", "Degraded": "0", "LimitsSource": "0"}, 7),
    ("PLN_LIMITS_A", {"MaxClimbAngle": "12.5", "MaxTurnAngle": "30", "MinSegmentLength": "1500",
                      "LimitsEpoch": "15", "LimitsValid": "1", "Degraded": "1", "LimitsSource": "1"}, 0),
    ("PLN_LIMITS_B", {"RangeRemaining": "285000", "EnduranceRemaining": "9000", "MaxClimbRate": "6.5",
                      "PlanningAirspeed": "38.89", "LimitsEpoch": "1"}, 2),
    ("PLN_ROUTE_REQ", {"RequestedRouteId": "255", "RequestType": "1"}, 0),
    ("PLN_ROUTE_ACK", {"RouteId": "17", "AckStatus": "1", "WaypointsReceived": "4", "ReceivedCrc16": "48879"}, 15),
    ("ENG_FAST", {"EngineSpeed": "5200", "ShaftPower": "38500", "Throttle": "62", "EngineState": "2",
                  "PowerSource": "0", "GeneralError": "0", "Detonation": "0", "Misfire": "0", "Overheat": "0"}, 3),
    ("ENG_FAST", {"EngineSpeed": "2345.625", "ShaftPower": "12340", "Throttle": "18.4", "EngineState": "3",
                  "PowerSource": "2", "GeneralError": "1", "Detonation": "0", "Misfire": "0", "Overheat": "1"}, 15),
    ("ENG_FAST", {"EngineSpeed": NA, "ShaftPower": NA, "Throttle": NA, "EngineState": "0",
                  "PowerSource": "3", "GeneralError": "0", "Detonation": "1", "Misfire": "1", "Overheat": "0"}, 9),
    ("ENG_TEMP", {"CylHeadTempMax": "453.1", "ExhaustGasTempMax": "973.2", "OilTemp": "368.1"}, 3),
    ("ENG_AUX", {"MaxAvailablePower": "52000", "FuelFlow": "250", "CoolantTemp": NA,
                 "OilPressureLow": "0", "FuelPressureLow": "0"}, 3),
    ("FUEL_STATE", {"FuelRemaining": "123.45", "FuelSource": "1", "FuelLow": "1"}, 9),
    ("AIR_DATA", {"StaticPressure": "89874.6", "OutsideAirTemp": "281.65", "OatSource": "0"}, 3),
    ("AIR_SPEED", {"TrueAirspeed": "41.23", "IndicatedAirspeed": NA, "WindEast": NA, "WindNorth": NA}, 4),
    ("AIR_SPEED", {"TrueAirspeed": "30.5", "IndicatedAirspeed": "28.75", "WindEast": "-7.25", "WindNorth": "10"}, 11),
    ("NAV_POS", {"PositionEast": "-1234.56", "PositionNorth": "45000.07"}, 5),
    ("NAV_ALT", {"PositionUp": "812.5", "Heading": "271.3", "NavStatus": "2"}, 6),
    ("NAV_VEL", {"VelocityEast": "-12.34", "VelocityNorth": "30.01", "VelocityUp": "-2.5"}, 8),
    ("NAV_VEL", {"VelocityEast": "0", "VelocityNorth": "-300", "VelocityUp": NA}, 14),
    ("MSN_GOAL_H", {"GoalEast": "7000", "GoalNorth": "-7000.5", "GoalId": "3"}, 10),
    ("MSN_GOAL_V", {"GoalUp": "800", "GoalId": "3"}, 11),
    ("PLN_ROUTE_HDR", {"RouteId": "1", "NumWaypoints": "5", "LimitsEpoch": "1", "ReplanReason": "1",
                       "RouteLength": "8941", "PlanTime": "4.31", "CoordFrame": "1", "EmergencyRoute": "0"}, None),
    ("PLN_ROUTE_HDR", {"RouteId": "7", "NumWaypoints": "12", "LimitsEpoch": "3", "ReplanReason": "6",
                       "RouteLength": "5210", "PlanTime": "0.02", "CoordFrame": "0", "EmergencyRoute": "1"}, None),
    ("PLN_ROUTE_ORIGIN", {"OriginLatitude": "47.3977419", "OriginLongitude": "-8.5455938"}, None),
    ("PLN_ROUTE_WP", {"WpIndex": "2", "WpEast": "5737.8", "WpNorth": "-2607.8", "WpUp": "1399.625"}, None),
    ("PLN_ROUTE_END", {"RouteId": "1", "NumWaypoints": "5", "RouteCrc16": "40704"}, None),
    ("PLN_HEARTBEAT", {"Uptime": "42", "PlannerState": "1", "Health": "0", "CanErrorState": "2",
                       "TxOverflowSeen": "1", "RxDropSeen": "0", "HoldingLastRoute": "1", "StaleEngFast": "0",
                       "StaleEngTemp": "0", "StaleEngAux": "0", "StaleFuel": "0", "StaleAirData": "0",
                       "StaleAirSpeed": "1", "StaleNav": "0", "StaleGoal": "1"}, 12),
]


def load_db(path=DBC):
    return canmatrix.formats.loadp_flat(path)


def is_protected(frame):
    return any(s.name == "Crc8" for s in frame.signals)


def na_raw(signal):
    return -(1 << (signal.size - 1)) if signal.is_signed else (1 << signal.size) - 1


def to_raw(signal, text):
    """Raw value of a physical value given as text; must be exactly representable."""
    if text == NA:
        return na_raw(signal)
    phys = decimal.Decimal(text)
    raw = (phys - decimal.Decimal(str(signal.offset))) / decimal.Decimal(str(signal.factor))
    if raw != raw.to_integral_value():
        raise ValueError("%s=%s is not a multiple of the factor" % (signal.name, text))
    return int(raw)


def encode(db, name, values, counter, base=0x300):
    """(can_id, data bytes) of a message, reference implementation."""
    frame = db.frame_by_name(name)
    raws = {}
    for s in frame.signals:
        if s.name == "Counter":
            raws[s.name] = counter
        elif s.name == "Crc8":
            raws[s.name] = 0
        else:
            raws[s.name] = to_raw(s, values[s.name])
    data = bytearray(frame.encode(raws))
    can_id = base + (frame.arbitration_id.id - 0x300)
    if is_protected(frame):
        data[7] = native_e2e_crc(can_id, data[:7])
    return can_id, bytes(data)


def cansend(can_id, data):
    return "%03X#%s" % (can_id, data.hex().upper())


# ---- helpers for the interop test scripts ---------------------------------------

SKIP = 77


def require_modules(*names):
    """Exit with ctest's skip code when a Debian package is missing."""
    for n in names:
        try:
            __import__(n)
        except ImportError:
            why = "python module %s missing (apt-get install python3-%s)" % (n, n.split(".")[0])
            if os.environ.get("UAV_REQUIRE_TOOLS") == "1":  # CI: a skip is a failure
                print("FAILED (UAV_REQUIRE_TOOLS=1 requires this test to run): " + why)
                sys.exit(1)
            print("SKIP: " + why)
            sys.exit(SKIP)


def peer_path(argv):
    if len(argv) < 2 or not os.path.exists(argv[1]):
        print("usage: %s <path to native_peer>" % argv[0])
        sys.exit(2)
    return argv[1]


def run_peer(peer, args, stdin_text=None):
    r = subprocess.run([peer] + args, input=stdin_text, capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        raise RuntimeError("native_peer %s failed (%d): %s" % (args[:1], r.returncode, r.stderr))
    return r.stdout


def json_lines(text):
    return [json.loads(l) for l in text.splitlines() if l.strip()]


class Checker:
    def __init__(self, name):
        self.name = name
        self.failures = 0
        self.checks = 0

    def expect(self, cond, what):
        self.checks += 1
        if not cond:
            self.failures += 1
            print("FAIL:", what)

    def close(self):
        print("%s: %d checks, %d failures" % (self.name, self.checks, self.failures))
        return 0 if self.failures == 0 and self.checks > 0 else 1


def random_physical(signal, rng):
    """A random in-range physical value (not necessarily a multiple of the factor)."""
    lo, hi = float(signal.min), float(signal.max)
    return lo + rng.random() * (hi - lo)


if __name__ == "__main__":
    db = load_db()
    for name, values, counter in VECTORS:
        cid, data = encode(db, name, values, counter)
        print("%-16s %s" % (name, cansend(cid, data)))
    sys.exit(0)
