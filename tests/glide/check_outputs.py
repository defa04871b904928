#!/usr/bin/env python3
"""uav-sim's engine-out outputs (issue 11), checked from the outside:
 - --json has "engine_out" with exactly the keys the issue names, of the right types;
 - the picture has the glide layer (footprint, every site, the glide routes, the gate);
 - bad landing sites in a scenario (outside the box, below the terrain, a duplicate, more than
   the capacity) end in exit 2 with a message naming the key.
Usage: check_outputs.py UAV_SIM SOURCE_DIR OUT_DIR"""
import json
import os
import re
import subprocess
import sys

sim, src, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
fails = []


def check(cond, what):
    if not cond:
        fails.append(what)
        print("FAIL:", what)


scen = os.path.join(src, "scenarios/paper-uav1.toml")
prof = os.path.join(src, "profiles/uav1.toml")
faults = os.path.join(src, "scenarios/faults/engine-failure.toml")
js, svg = os.path.join(out, "eo.json"), os.path.join(out, "eo.svg")
r = subprocess.run([sim, "--lockstep", "--scenario", scen, "--profile", prof, "--faults", faults,
                    "--json", js, "--svg", svg, "--quiet"], capture_output=True, text=True)
check(r.returncode == 0, f"engine-failure mission exit {r.returncode}: {r.stderr}")
d = json.load(open(js))
eo = d.get("engine_out")
check(isinstance(eo, dict), "no engine_out object")
want = {"detected_at_s": float, "site": str, "reached_gate": bool, "gate_lateral_error_m": float,
        "gate_height_error_m": float, "min_clearance_m": float, "status": str}
if isinstance(eo, dict):
    check(set(eo) == set(want), f"engine_out keys {sorted(eo)}")
    for k, t in want.items():
        v = eo.get(k)
        check(isinstance(v, t) or (t is float and isinstance(v, int) and not isinstance(v, bool)),
              f"engine_out.{k} = {v!r} is not {t.__name__}")
    check(eo.get("status") in ("site_route", "no_reachable_site"), f"status {eo.get('status')}")
    check(eo.get("reached_gate") is True and eo.get("site") != "", "the seed failure reaches a site's gate")
    check(60.0 < eo.get("detected_at_s", 0) < 61.0, f"detected_at_s {eo.get('detected_at_s')}")
    check(eo.get("min_clearance_m", 0) >= 100.0, f"min_clearance_m {eo.get('min_clearance_m')}")
text = open(svg).read()
check('id="glide"' in text, "no glide layer in the picture")
check('class="glide-footprint"' in text, "no footprint polygon")
check(len(re.findall(r'class="landing-site"', text)) == 3, "not every landing site drawn")
check('class="glide-route"' in text, "no glide route")
check('class="glide-gate"' in text, "no gate")

base = open(scen).read()
site = '\n[[world.landing_site]]\nname = "{n}"\nx_m = {x}\ny_m = {y}\nelevation_m = {e}\nlength_m = 400\n'
nine = "".join(site.format(n=f"s{i}", x=500 + 800 * i, y=7800, e=5) for i in range(9))
cases = {
    "outside": (site.format(n="far", x=9000, y=500, e=2), "x_m"),
    "below": (site.format(n="low", x=3000, y=4000, e=100), "elevation_m"),
    "duplicate": (site.format(n="east strip", x=500, y=7800, e=5), "name"),
    "capacity": (nine, "landing_site"),
}
for name, (extra, key) in cases.items():
    # The new sites go before [mission] so they stay in the world table's array.
    bad = base.replace("\n[mission]", extra + "\n[mission]", 1)
    p = os.path.join(out, f"bad-{name}.toml")
    open(p, "w").write(bad)
    r = subprocess.run([sim, "--lockstep", "--scenario", p, "--profile", prof, "--quiet"],
                       capture_output=True, text=True)
    check(r.returncode == 2, f"bad site ({name}): exit {r.returncode}")
    check("world.landing_site" in r.stderr and key in r.stderr, f"bad site ({name}): message {r.stderr.strip()!r}")
    check(r.stderr.count("\n") <= 3, f"bad site ({name}): a short message, not a dump")
print("check_outputs:", "FAILED" if fails else "PASSED")
sys.exit(1 if fails else 0)
