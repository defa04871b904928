#!/usr/bin/python3
"""hil_vm_smoke, host side: what the guest wrote reached the host intact.

Usage: check_smoke.py OUT_DIR

- blob.bin (1 MiB written in the guest) matches the SHA-256 the guest
  computed: the file channel loses and changes nothing.
- rec.log, the guest's candump -L recording, read with python-can's
  can-utils log reader (an independent parser), holds exactly the frames
  the guest sent, with non-decreasing timestamps.
Exit 0 when all hold, 1 otherwise.
"""
import hashlib
import pathlib
import sys

import can

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "support"))
from hil_checks import Checks  # noqa: E402 (after the path)

# (arbitration id, extended, remote, data) in the order the guest sent them;
# written from the cansend arguments in tests/hil/guest/smoke.sh.
EXPECTED = [
    (0x123, False, False, bytes.fromhex("DEADBEEF")),
    (0x1F334455, True, False, bytes.fromhex("1122334455667788")),
    (0x321, False, True, b""),
    (0x7FF, False, False, b""),
    (0x000, False, False, bytes.fromhex("00")),
    (0x305, False, False, bytes.fromhex("0102030405060708")),
]


def main() -> int:
    if len(sys.argv) != 2:
        print("usage: check_smoke.py OUT_DIR", file=sys.stderr)
        return 2
    out = pathlib.Path(sys.argv[1])
    check = Checks()
    blob = out / "blob.bin"
    sums = out / "blob.sha256"
    if blob.is_file() and sums.is_file():
        want = sums.read_text().split()[0]
        got = hashlib.sha256(blob.read_bytes()).hexdigest()
        check(got == want and blob.stat().st_size == 1 << 20,
              f"blob.bin came back intact ({blob.stat().st_size} bytes, sha256 {got[:16]}...)")
    else:
        check(False, "blob.bin and blob.sha256 came back")

    rec = out / "rec.log"
    if not rec.is_file():
        check(False, "rec.log came back")
        return 1
    msgs = list(can.CanutilsLogReader(str(rec)))
    got = [(m.arbitration_id, m.is_extended_id, m.is_remote_frame, bytes(m.data)) for m in msgs]
    check(got == EXPECTED, f"python-can reads the {len(EXPECTED)} frames sent, in order (read {len(got)})")
    if got != EXPECTED:
        for g in got:
            print(f"  read: {g}")
    check(all(m.channel == "vcan0" for m in msgs), "every frame was recorded on vcan0")
    stamps = [m.timestamp for m in msgs]
    check(stamps == sorted(stamps) and all(t > 1e9 for t in stamps),
          "timestamps are epoch seconds and non-decreasing")
    return 1 if check.failures else 0


if __name__ == "__main__":
    sys.exit(main())
