"""The HIL host checkers' one way to report (tests/hil, tests/hil_mission):
a PASS or FAIL line per check, and the number that failed."""


class Checks:
    """check(ok, what) prints "PASS: what" or "FAIL: what"; failures counts the FAILs."""

    def __init__(self):
        self.failures = 0

    def __call__(self, ok, what):
        print(("PASS: " if ok else "FAIL: ") + what)
        if not ok:
            self.failures += 1
