#!/usr/bin/python3
"""Writes the seed corpora of the fuzz targets (fuzz/corpus/<target>/).

    fuzz/make_corpus.py BUILD_DIR

BUILD_DIR is a Release build with bin/uav-sim (simulator bus logs are the
frame seeds). The seeds are small on purpose: the shipped scenarios and
profiles, a few seconds of the simulated bus, the published DroneCAN vector
and one frame per J1939 message. Records use the format of
fuzz/frame_stream.hpp. Deterministic: the same build gives the same files.
"""
import pathlib
import re
import struct
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "fuzz" / "corpus"
EFF = 0x80000000
LINE = re.compile(r"^\((\d+)\.(\d+)\) \S+ ([0-9A-Fa-f]+)#([0-9A-Fa-f]*)$")


def record(can_id, data, port=0, evaluate=False, advance_ms=0):
    ctl = (port & 1) | (2 if evaluate else 0) | (min(advance_ms // 5, 63) << 2)
    return struct.pack("<BIB", ctl, can_id, len(data)) + bytes(data[:8])


def log_records(path, step_ms=50, port=0, limit=None):
    """candump -L lines -> records, evaluating at every step_ms boundary."""
    out = bytearray()
    last_us = None
    next_step_us = None
    n = 0
    for line in open(path):
        m = LINE.match(line.strip())
        if not m:
            continue
        t_us = int(m.group(1)) * 1000000 + int(m.group(2))
        hexid = m.group(3)
        can_id = int(hexid, 16) | (EFF if len(hexid) == 8 else 0)
        data = bytes.fromhex(m.group(4))
        advance = 0 if last_us is None else (t_us - last_us) // 1000
        last_us = t_us if last_us is None else last_us + (advance // 5) * 5000
        if next_step_us is None:
            next_step_us = t_us + step_ms * 1000
        evaluate = t_us >= next_step_us
        if evaluate:
            next_step_us += step_ms * 1000
        out += record(can_id, data, port, evaluate, advance)
        n += 1
        if limit is not None and n >= limit:
            break
    return bytes(out)


def sim_log(build, seconds, faults=None):
    with tempfile.TemporaryDirectory() as d:
        log = pathlib.Path(d) / "bus.log"
        cmd = [str(build / "bin" / "uav-sim"), "--lockstep", "--scenario", str(ROOT / "scenarios/paper-uav1.toml"),
               "--profile", str(ROOT / "profiles/uav1.toml"), "--duration-s", str(seconds), "--quiet",
               "--log", str(log)]
        if faults:
            cmd += ["--faults", str(ROOT / "scenarios/faults" / faults)]
        subprocess.run(cmd, check=False)
        return log.read_text()


def write(target, name, data):
    d = OUT / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    build = pathlib.Path(sys.argv[1]).resolve()
    for t in ("scenario_plan", "telemetry", "app_step"):
        for f in (OUT / t).glob("*"):
            f.unlink()

    # 1. scenarios (and profiles after the separator line)
    sep = b"\n%%profile%%\n"
    for s in sorted((ROOT / "scenarios").glob("*.toml")):
        text = s.read_bytes()
        write("scenario_plan", s.stem, text)
    for p in sorted((ROOT / "profiles").glob("*.toml")):
        write("scenario_plan", "profile-" + p.stem, (ROOT / "scenarios/paper-uav1-profile.toml").read_bytes() + sep +
              p.read_bytes())

    # 2. telemetry: the simulated flight bus, the DroneCAN Appendix A ICE
    #    status transfer, one frame per J1939 message on the engine bus.
    with tempfile.NamedTemporaryFile("w", suffix=".log") as f:
        f.write(sim_log(build, 2))
        f.flush()
        write("telemetry", "sim-2s", log_records(f.name, step_ms=50, limit=400))
    ice = ["10046014#6FE4820000000085", "10046014#006EA028007EA025", "10046014#555055B05C007E05",
           "10046014#785DC05DB05C0025", "10046014#007A430000964405", "10046014#7C03404E007E1425",
           "10046014#5F9A63007E45"]
    rec = b"".join(record(int(s.split("#")[0], 16) | EFF, bytes.fromhex(s.split("#")[1]), 0, i == len(ice) - 1, 1)
                   for i, s in enumerate(ice))
    write("telemetry", "dronecan-ice-appendix-a", rec)
    j1939 = [(0x0CF00400, "F07D7D00A0F07DFF"),  # EEC1: torque, speed 5200 rpm
             (0x18FEEE00, "5A28FFFF5A00FFFF"),  # ET1: coolant, oil
             (0x18FEF500, "C3FFFF4023FFFFFF"),  # AMB: baro 97.5 kPa, ambient
             (0x18FEF200, "2001FFFFFFFF40FF")]  # LFE: fuel rate, throttle
    write("telemetry", "j1939", b"".join(record(i | EFF, bytes.fromhex(d), 1, True, 50) for i, d in j1939))

    # 3. App::step: the simulator's side of the bus (every frame of the log),
    #    one step per 50 ms, from the start of the seed mission.
    with tempfile.NamedTemporaryFile("w", suffix=".log") as f:
        f.write(sim_log(build, 3))
        f.flush()
        write("app_step", "sim-3s", log_records(f.name, step_ms=50, limit=600))
    return 0


if __name__ == "__main__":
    sys.exit(main())
