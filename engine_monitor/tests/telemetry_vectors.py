#!/usr/bin/python3
"""Independent test vectors for the telemetry decoders.

Written apart from the C++ code, from the published rules:
  * J1939: packed and scaled by Debian's python3-canmatrix from
    telemetry_j1939.dbc (J1939-71 positions and scaling, docs/can-notes.md 3b);
    expectations are the physical values put in, converted to SI here.
  * DroneCAN: serialised by the small DSDL encoder below (bit-packed MSB
    first, little-endian scalars with a left-aligned last byte, IEEE half
    floats via struct 'e', tail-array optimisation, multi-frame split with
    the signature-seeded CRC-16/CCITT-FALSE). Before writing anything the
    encoder must reproduce the docs/can-notes.md Appendix A frames byte for byte.
  * Native: packed here by hand from the bit layout of
    hal/protocol/native_table.hpp, CRC-8/SAE-J1850 computed here.

Output, one record per line (read by telemetry_peer_vectors_test.cpp):
  V <name>                     start of a vector (fresh monitor)
  F <port> <cansend frame>     a frame, fed 1 ms after the previous one
  E <key> <value> [<tol>]      expectation after update()
Keys: a TelemetryState quantity name (to_string(Quantity)), or
source:<q>, validity:<q>, estimated:<q>, coarse:<q>, goal_id, fault_flags,
warning_flags, engine_state, fuel_low, status (FrameStatus of the last frame).

Usage: telemetry_vectors.py OUTPUT_FILE
"""
import math
import struct
import pathlib
import sys
from decimal import Decimal

import canmatrix.formats

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tests" / "support"))
from uav_crc import crc16_ccitt_false, native_e2e_crc  # noqa: E402 (after the path)

HERE = __file__.rsplit("/", 1)[0]

# CRCs: tests/support/uav_crc.py

# ------------------------------------------------------------ DroneCAN

ICE_SIG = 0xD38AA3EE75537EC6
PRESSURE_SIG = 0xCDC7C43412BDC89A
TEMPERATURE_SIG = 0x49272A6477D96271


class DsdlWriter:
    def __init__(self):
        self.bits = []

    def uint(self, value, nbits):
        assert 0 <= value < (1 << nbits)
        raw = bytearray(value.to_bytes((nbits + 7) // 8, "little"))
        if nbits % 8:
            raw[-1] = (raw[-1] << (8 - nbits % 8)) & 0xFF
        for i in range(nbits):
            self.bits.append((raw[i // 8] >> (7 - i % 8)) & 1)

    def f16(self, x):
        self.uint(struct.unpack("<H", struct.pack("<e", x))[0], 16)

    def f32(self, x):
        self.uint(struct.unpack("<I", struct.pack("<f", x))[0], 32)

    def data(self):
        bits = self.bits + [0] * (-len(self.bits) % 8)
        return bytes(int("".join(map(str, bits[i:i + 8])), 2) for i in range(0, len(bits), 8))


def f16(x):
    """The value a float16 field carries (what the decoder must return)."""
    return struct.unpack("<e", struct.pack("<e", x))[0]


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def ice_status(state, flags, load, rpm, baro_kpa, coolant_k, oil_k, fuel_cm3pm, throttle, ecu, cylinders,
               dwell=float("nan"), map_kpa=85.0, mat_k=300.0, oil_kpa=350.0, fuel_kpa=300.0, consumed=1200.0,
               plugs=3):
    w = DsdlWriter()
    w.uint(state, 2)
    w.uint(flags, 30)
    w.uint(0, 16)
    w.uint(load, 7)
    w.uint(rpm, 17)
    for v in (dwell, baro_kpa, map_kpa, mat_k, coolant_k, oil_kpa, oil_k, fuel_kpa):
        w.f16(v)
    w.f32(fuel_cm3pm)
    w.f32(consumed)
    w.uint(throttle, 7)
    w.uint(ecu, 6)
    w.uint(plugs, 3)
    for c in cylinders:  # tail array: no length prefix
        for v in c:
            w.f16(v)
    return w.data()


def dronecan_frames(prio, type_id, node, tid, payload, signature):
    can_id = (prio << 24) | (type_id << 8) | node
    if len(payload) <= 7:
        return [(can_id, payload + bytes([0xC0 | tid]))]
    seed = crc16_ccitt_false(signature.to_bytes(8, "little"))
    buf = crc16_ccitt_false(payload, seed).to_bytes(2, "little") + payload
    out, toggle = [], 0
    for i in range(0, len(buf), 7):
        chunk = buf[i:i + 7]
        tail = (0x80 if i == 0 else 0) | (0x40 if i + 7 >= len(buf) else 0) | (toggle << 5) | tid
        out.append((can_id, chunk + bytes([tail])))
        toggle ^= 1
    return out


def cansend(can_id, data, extended):
    return ("%08X" % can_id if extended else "%03X" % can_id) + "#" + data.hex().upper()


NAN = float("nan")

# Appendix A reproduction (published vectors): the encoder is trusted only
# if it produces exactly these frames.
APPENDIX_A_ICE = [
    "10046014#6FE4820000000085", "10046014#006EA028007EA025", "10046014#555055B05C007E05",
    "10046014#785DC05DB05C0025", "10046014#007A430000964405", "10046014#7C03404E007E1425",
    "10046014#5F9A63007E45",
]
_appx = ice_status(2, 8, 55, 5200, 90.0, NAN, 368.0, 250.0, 62, 0, [(25.0, NAN, 453.0, 973.0, NAN)])
assert len(_appx) == 45
_got = [cansend(i, d, True) for i, d in dronecan_frames(16, 1120, 20, 5, _appx, ICE_SIG)]
assert _got == APPENDIX_A_ICE, _got
_sp = DsdlWriter(); _sp.f32(89874.6); _sp.f16(4.0)
assert cansend(*dronecan_frames(16, 1028, 21, 0, _sp.data(), PRESSURE_SIG)[0], True) == "10040415#4D89AF470044C0"
_st = DsdlWriter(); _st.f16(281.65); _st.f16(0.25)
assert cansend(*dronecan_frames(16, 1029, 21, 0, _st.data(), TEMPERATURE_SIG)[0], True) == "10040515#675C0034C0"

# -------------------------------------------------------------- native

def native_frame(can_id, fields, counter):
    """fields: (start_bit, length, raw) with raw already an integer."""
    v = 0
    for start, length, raw in fields:
        raw &= (1 << length) - 1
        v |= raw << start
    v |= (counter & 0xF) << 48
    data = bytearray(v.to_bytes(8, "little"))
    data[7] = native_e2e_crc(can_id, data[:7])
    return can_id, bytes(data)


def raw(phys, factor, offset=0.0):
    return int(math.floor((phys - offset) / factor + 0.5))


# ---------------------------------------------------------------- output

class Out:
    def __init__(self, path):
        self.f = open(path, "w")

    def vector(self, name):
        self.f.write("V %s\n" % name)

    def frame(self, port, can_id, data, extended):
        self.f.write("F %d %s\n" % (port, cansend(can_id, data, extended)))

    def expect(self, key, value, tol=None):
        if tol is None:
            self.f.write("E %s %s\n" % (key, value))
        else:
            self.f.write("E %s %.17g %.3g\n" % (key, value, tol))


def c2k(c):
    return c + 273.15


def main(path):
    o = Out(path)
    DC, J = 0, 1  # ports: 0 = flight bus (native + DroneCAN), 1 = engine bus (J1939)

    # --- DroneCAN ---------------------------------------------------------
    o.vector("dronecan_appendix_a")
    for s in APPENDIX_A_ICE:
        i, d = s.split("#")
        o.frame(DC, int(i, 16), bytes.fromhex(d), True)
    o.frame(DC, 0x10040415, bytes.fromhex("4D89AF470044C0"), True)
    o.frame(DC, 0x10040515, bytes.fromhex("675C0034C0"), True)
    o.expect("engine_speed_rpm", 5200.0, 0)
    o.expect("engine_state", 2)
    o.expect("throttle_fraction", 0.62, 1e-12)
    o.expect("shaft_power_w", 0.55 * 60000.0, 1e-9)  # rated power 60 kW in the test config
    o.expect("estimated:shaft_power_w", 1)
    o.expect("oil_temp_k", f16(368.0), 0)
    o.expect("validity:coolant_temp_k", "not-available")
    o.expect("cht_max_k", f16(453.0), 0)
    o.expect("egt_max_k", f16(973.0), 0)
    o.expect("fuel_flow_cm3_per_min", 250.0, 0)
    o.expect("static_pressure_pa", f32(89874.6), 0)
    o.expect("coarse:static_pressure_pa", 0)  # 1028 wins over the ECU baro
    o.expect("oat_k", f16(281.65), 0)
    o.expect("source:oat_k", "dronecan")
    o.expect("fault_flags", 0)
    o.expect("status", "accepted")

    # Four cylinders, hottest head on #3, hottest exhaust on #2, assorted flags.
    cyl = [(20.0, 2.5, 430.0, 900.0, 0.95), (21.0, 2.5, 441.5, 1010.0, 0.97),
           (22.0, 2.5, 455.25, 940.0, 0.96), (23.0, 2.5, 438.0, NAN, 0.98)]
    flags = (1 | 2048 | 4096 | 16384 | 32768 | 65536 | 256)  # GENERAL, DETONATION_SUPPORTED+OBSERVED,
    # MISFIRE_OBSERVED without SUPPORTED (must be ignored), OIL_PRESSURE_SUPPORTED+BELOW, FUEL_PRESSURE_SUPPORTED
    p = ice_status(2, flags, 80, 6100, 95.5, 361.0, 380.5, 410.5, 97, 0, cyl)
    assert len(p) == 75
    o.vector("dronecan_four_cylinders")
    for i, d in dronecan_frames(8, 1120, 20, 17, p, ICE_SIG):
        o.frame(DC, i, d, True)
    o.expect("engine_speed_rpm", 6100.0, 0)
    o.expect("throttle_fraction", 0.97, 1e-12)
    o.expect("shaft_power_w", 0.80 * 60000.0, 1e-9)
    o.expect("cht_max_k", f16(455.25), 0)
    o.expect("egt_max_k", f16(1010.0), 0)
    o.expect("coolant_temp_k", f16(361.0), 0)
    o.expect("oil_temp_k", f16(380.5), 0)
    o.expect("fuel_flow_cm3_per_min", f32(410.5), 0)
    o.expect("fault_flags", 1 | 2)  # general error | detonation; misfire not supported
    o.expect("warning_flags", 1)    # oil pressure low
    o.expect("static_pressure_pa", f16(95.5) * 1000.0, 1e-9)  # ECU baro: fallback grade
    o.expect("coarse:static_pressure_pa", 1)
    o.expect("source:static_pressure_pa", "dronecan")

    # Sixteen cylinders: the largest transfer (195 B + 2 B CRC = 29 frames).
    cyl16 = [(10.0 + k, 1.0, 400.0 + 3.5 * k, 850.0 + 7.0 * k, 1.0) for k in range(16)]
    p = ice_status(1, 0, 10, 1500, 99.0, NAN, NAN, 0.0, 5, 0, cyl16)
    assert len(p) == 195
    frames = dronecan_frames(16, 1120, 20, 31, p, ICE_SIG)
    assert len(frames) == 29
    o.vector("dronecan_sixteen_cylinders")
    for i, d in frames:
        o.frame(DC, i, d, True)
    o.expect("engine_state", 1)
    o.expect("engine_speed_rpm", 1500.0, 0)
    o.expect("cht_max_k", f16(400.0 + 3.5 * 15), 0)
    o.expect("egt_max_k", f16(850.0 + 7.0 * 15), 0)
    o.expect("validity:oil_temp_k", "not-available")

    # No cylinder records at all (35-byte payload): CHT/EGT not available.
    p = ice_status(0, 0, 0, 0, 101.0, 290.0, 290.0, 0.0, 0, 0, [])
    o.vector("dronecan_no_cylinders")
    for i, d in dronecan_frames(16, 1120, 20, 0, p, ICE_SIG):
        o.frame(DC, i, d, True)
    o.expect("engine_state", 0)
    o.expect("engine_speed_rpm", 0.0, 0)
    o.expect("validity:cht_max_k", "not-available")
    o.expect("validity:egt_max_k", "not-available")

    # Air data at sea level; static pressure NaN in a second vector.
    sp = DsdlWriter(); sp.f32(101325.0); sp.f16(9.0)
    st = DsdlWriter(); st.f16(288.15); st.f16(0.5)
    o.vector("dronecan_air_data_sea_level")
    o.frame(DC, *dronecan_frames(20, 1028, 33, 3, sp.data(), PRESSURE_SIG)[0], True)
    o.frame(DC, *dronecan_frames(20, 1029, 33, 4, st.data(), TEMPERATURE_SIG)[0], True)
    o.expect("static_pressure_pa", 101325.0, 0)
    o.expect("oat_k", f16(288.15), 0)
    o.expect("source:static_pressure_pa", "dronecan")

    sp = DsdlWriter(); sp.f32(NAN); sp.f16(NAN)
    o.vector("dronecan_static_pressure_nan")
    o.frame(DC, *dronecan_frames(20, 1028, 33, 9, sp.data(), PRESSURE_SIG)[0], True)
    o.expect("validity:static_pressure_pa", "not-available")
    o.expect("status", "accepted")

    # --- J1939 (canmatrix) ---------------------------------------------------
    db = canmatrix.formats.loadp_flat(HERE + "/telemetry_j1939.dbc")

    def j(name, values, sa=0x00, prio=None):
        """Physical values in (canmatrix scales them with the DBC factor/offset)."""
        fr = db.frame_by_name(name)
        raws = {}
        for sig in fr.signals:
            # Decimal keeps the scaling exact (phys2raw truncates to int).
            raws[sig.name] = sig.phys2raw(Decimal(str(values[sig.name])))
        data = bytes(fr.encode(raws))
        can_id = fr.arbitration_id.id
        if prio is not None:
            can_id = (can_id & ~(0x7 << 26)) | (prio << 26)
        can_id = (can_id & ~0xFF) | sa
        return can_id, data

    eec1_na = {"EngineTorqueMode": 15, "Eec1Reserved1": 15, "DriversDemandEnginePercentTorque": 130,
               "SourceAddressOfControllingDevice": 255, "EngineStarterMode": 15, "Eec1Reserved2": 15,
               "EngineDemandPercentTorque": 130}
    et1_na = {"EngineFuelTemperature1": 215, "EngineTurbochargerOilTemperature": 1774.96875,
              "EngineIntercoolerTemperature": 215, "EngineIntercoolerThermostatOpening": 102}
    amb_na = {"CabInteriorTemperature": 1774.96875, "EngineAirInletTemperature": 215,
              "RoadSurfaceTemperature": 1774.96875}
    lfe_na = {"EngineInstantaneousFuelEconomy": 127.998046875, "EngineAverageFuelEconomy": 127.998046875,
              "EngineThrottle2Position": 102}

    o.vector("j1939_all_groups")
    o.frame(J, *j("EEC1", dict(eec1_na, ActualEnginePercentTorque=75, EngineSpeed=2400.5)), True)
    o.frame(J, *j("ET1", dict(et1_na, EngineCoolantTemperature=90, EngineOilTemperature1=101.25)), True)
    o.frame(J, *j("AMB", dict(amb_na, BarometricPressure=97.5, AmbientAirTemperature=-12.5)), True)
    o.frame(J, *j("LFE", dict(lfe_na, EngineFuelRate=22.35, EngineThrottlePosition=48.4)), True)
    o.expect("engine_speed_rpm", 2400.5, 0)
    o.expect("source:engine_speed_rpm", "j1939")
    o.expect("engine_state", 2)  # 2400 rpm >= running threshold
    o.expect("estimated:engine_state", 1)
    # Reference torque 250 Nm, friction 0 % in the test config.
    o.expect("shaft_power_w", 0.75 * 250.0 * 2400.5 * 2.0 * math.pi / 60.0, 1e-6)
    o.expect("estimated:shaft_power_w", 1)
    o.expect("coolant_temp_k", c2k(90.0), 1e-9)
    o.expect("oil_temp_k", c2k(101.25), 1e-9)
    o.expect("static_pressure_pa", 97500.0, 1e-9)
    o.expect("coarse:static_pressure_pa", 1)
    o.expect("oat_k", c2k(-12.5), 1e-9)
    o.expect("fuel_flow_cm3_per_min", 22.35 * 1000.0 / 60.0, 1e-9)
    o.expect("throttle_fraction", 0.484, 1e-12)

    # PGN match ignores priority and the source address filter is applied:
    # EEC1 at priority 6 from SA 0x00 is accepted.
    o.vector("j1939_other_priority")
    o.frame(J, *j("EEC1", dict(eec1_na, ActualEnginePercentTorque=10, EngineSpeed=812.25), prio=6), True)
    o.expect("engine_speed_rpm", 812.25, 0)
    o.expect("status", "accepted")

    o.vector("j1939_other_source_address")
    o.frame(J, *j("EEC1", dict(eec1_na, ActualEnginePercentTorque=10, EngineSpeed=812.25), sa=0x17), True)
    o.expect("validity:engine_speed_rpm", "missing")
    o.expect("status", "foreign")

    # Not available (0xFF / 0xFFFF) and error (0xFE) raw values.
    o.vector("j1939_not_available_and_error")
    o.frame(J, *j("ET1", dict(et1_na, EngineCoolantTemperature=214, EngineOilTemperature1=1774.96875)), True)
    o.frame(J, *j("EEC1", dict(eec1_na, ActualEnginePercentTorque=130, EngineSpeed=8191.875)), True)
    o.expect("validity:coolant_temp_k", "not-available")  # 0xFE: error indicator
    o.expect("validity:oil_temp_k", "not-available")      # 0xFFFF
    o.expect("validity:engine_speed_rpm", "not-available")
    o.expect("validity:engine_state", "not-available")
    o.expect("status", "accepted")

    # Appendix A J1939 frames (published).
    o.vector("j1939_appendix_a")
    for s in ("0CF00400#FFB9B980A2FFFFFF", "18FEEE00#7DFF002EFFFFFFFF", "18FEF200#2C01FFFFFFFF9BFF",
              "18FEF500#B4FFFF30233CFFFF"):
        i, d = s.split("#")
        o.frame(J, int(i, 16), bytes.fromhex(d), True)
    o.expect("engine_speed_rpm", 5200.0, 0)
    o.expect("coolant_temp_k", c2k(85.0), 1e-9)
    o.expect("oil_temp_k", c2k(95.0), 1e-9)
    o.expect("fuel_flow_cm3_per_min", 250.0, 1e-9)
    o.expect("throttle_fraction", 0.62, 1e-12)
    o.expect("static_pressure_pa", 90000.0, 1e-9)
    o.expect("oat_k", c2k(8.5), 1e-9)

    # --- native (hand-packed from the table layout) -------------------------
    N = DC
    o.vector("native_appendix_a")
    for s in ("310#80A20A0F9B02030A", "311#B3110426610E03A5", "312#5014C409FFFF035F", "318#BAB60D056E000383"):
        i, d = s.split("#")
        o.frame(N, int(i, 16), bytes.fromhex(d), False)
    o.expect("engine_speed_rpm", 5200.0, 0)
    o.expect("shaft_power_w", 38500.0, 1e-9)
    o.expect("estimated:shaft_power_w", 0)
    o.expect("throttle_fraction", 0.62, 1e-12)
    o.expect("engine_state", 2)
    o.expect("cht_max_k", 453.1, 1e-9)
    o.expect("egt_max_k", 973.2, 1e-9)
    o.expect("oil_temp_k", 368.1, 1e-9)
    o.expect("available_power_w", 52000.0, 1e-9)
    o.expect("fuel_flow_cm3_per_min", 250.0, 1e-9)
    o.expect("validity:coolant_temp_k", "not-available")
    o.expect("static_pressure_pa", 89874.6, 1e-9)
    o.expect("oat_k", 281.65, 1e-9)
    o.expect("source:static_pressure_pa", "native")

    o.vector("native_nav_goal_fuel_airspeed")
    o.frame(N, *native_frame(0x313, [(0, 20, raw(37.42, 0.01)), (20, 2, 0), (22, 1, 1)], 4), False)  # FUEL_STATE gauged, low
    o.frame(N, *native_frame(0x319, [(0, 16, raw(41.37, 0.01)), (16, 16, raw(36.05, 0.01))], 9), False)
    o.frame(N, *native_frame(0x31C, [(0, 24, raw(-12345.67, 0.01)), (24, 24, raw(23456.78, 0.01))], 0), False)
    o.frame(N, *native_frame(0x31D, [(0, 20, raw(1234.56, 0.01, -1000.0)), (20, 16, raw(271.5, 0.01)),
                                     (36, 2, 2)], 0), False)
    o.frame(N, *native_frame(0x31E, [(0, 16, raw(-21.5, 0.01)), (16, 16, raw(30.25, 0.01)),
                                     (32, 16, raw(-2.75, 0.01))], 15), False)
    o.frame(N, *native_frame(0x328, [(0, 20, raw(-4321.3, 0.1)), (20, 20, raw(17654.9, 0.1)), (40, 8, 42)], 1), False)
    o.frame(N, *native_frame(0x329, [(0, 20, raw(850.25, 0.01, -1000.0)), (20, 8, 42)], 1), False)
    o.expect("fuel_remaining_kg", 37.42, 1e-9)
    o.expect("fuel_low", 1)
    o.expect("estimated:fuel_remaining_kg", 0)
    o.expect("tas_mps", 41.37, 1e-9)
    o.expect("ias_mps", 36.05, 1e-9)
    o.expect("position_enu_m.0", -12345.67, 1e-9)
    o.expect("position_enu_m.1", 23456.78, 1e-9)
    o.expect("position_enu_m.2", 1234.56, 1e-9)
    o.expect("heading_rad", math.radians(271.5), 1e-12)
    o.expect("velocity_enu_mps.0", -21.5, 1e-9)
    o.expect("velocity_enu_mps.1", 30.25, 1e-9)
    o.expect("velocity_enu_mps.2", -2.75, 1e-9)
    o.expect("goal_enu_m.0", -4321.3, 1e-9)
    o.expect("goal_enu_m.1", 17654.9, 1e-9)
    o.expect("goal_enu_m.2", 850.25, 1e-9)
    o.expect("goal_id", 42)

    # ENG_FAST with PowerSource = ESTIMATED and fault flags; ENG_AUX warnings.
    o.vector("native_estimated_power_and_flags")
    o.frame(N, *native_frame(0x310, [(0, 16, raw(4100.0, 0.125)), (16, 16, raw(21340.0, 10.0)),
                                     (32, 8, raw(100.0, 0.4)), (40, 2, 3), (42, 2, 2), (44, 1, 1), (47, 1, 1)], 7),
            False)
    o.frame(N, *native_frame(0x312, [(0, 16, 0xFFFF), (16, 16, raw(123.4, 0.1)), (32, 16, raw(355.5, 0.1)),
                                     (53, 1, 1)], 2), False)
    o.expect("engine_state", 3)
    o.expect("shaft_power_w", 21340.0, 1e-9)
    o.expect("estimated:shaft_power_w", 1)
    o.expect("throttle_fraction", 1.0, 1e-12)
    o.expect("fault_flags", 1 | 8)   # general error | overheat
    o.expect("warning_flags", 2)     # fuel pressure low
    o.expect("validity:available_power_w", "not-available")
    o.expect("coolant_temp_k", 355.5, 1e-9)

    # AIR_DATA with OatSource = ISA_ASSUMED: no OAT by default.
    o.vector("native_oat_isa_assumed")
    o.frame(N, *native_frame(0x318, [(0, 24, raw(70121.0, 0.1)), (24, 16, raw(268.0, 0.01)), (40, 2, 2)], 5), False)
    o.expect("static_pressure_pa", 70121.0, 1e-9)
    o.expect("validity:oat_k", "not-available")

    o.f.close()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write("usage: telemetry_vectors.py OUTPUT_FILE\n")
        sys.exit(2)
    main(sys.argv[1])
