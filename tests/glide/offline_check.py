#!/usr/bin/env python3
"""Offline check of the engine-out study (issue 11), independent of the C++ code.

It reads the scenario (TOML) and the study's JSON (uav-sim --engine-out-study --json)
and, for every case, from what the onboard application measured at the detection
(position, track, wind, the glide model's speed, sink rate, turn radius and height
per radian of turn):

1. computes the glide footprint again, another way: the turn onto each ray flown
   in 0.25 deg steps with the ground speed of each step's track, then the ray
   marched in 2 m steps (no table, no bisection), and compares the reach with
   the onboard footprint (within 2 % required);
2. says whether a landing site is reachable with margin: a direct path (the
   turn from the track towards a point F 2 turn radii before the approach gate
   on the landing course, straight to F, the turn onto the final, straight to
   the gate) keeps the clearance all the way and arrives at the gate at least
   --margin-m above the height the gate requires;
3. judges the outcome flown by the simulator: the gate reached in >= 98 % of the
   cases with a reachable site, the required clearance kept before the gate on
   every site route, and every case without a gate reported "no_reachable_site".

Exit status 0 when every criterion holds, 1 otherwise, 2 on bad input.
Usage: offline_check.py [--scenario S.toml] STUDY.json [STUDY2.json ...] [--json OUT]
"""

import argparse
import json
import math
import sys

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    tomllib = None


def load_toml(path):
    if tomllib is None:
        sys.exit("offline_check.py: needs Python 3.11 (tomllib)")
    with open(path, "rb") as f:
        return tomllib.load(f)


class World:
    def __init__(self, scen):
        w = scen["world"]
        self.x0, self.x1 = w["x_m"]
        self.y0, self.y1 = w["y_m"]
        self.clearance = float(w["clearance_m"])
        self.peaks = [(p["x_m"], p["y_m"], p["height_m"], p["spread_m"]) for p in w.get("peak", [])]
        self.sites = w.get("landing_site", [])

    def terrain(self, x, y):
        return sum(h * math.exp(-((x - px) ** 2 + (y - py) ** 2) / (s * s)) for px, py, h, s in self.peaks)

    def inside(self, x, y):
        return self.x0 <= x <= self.x1 and self.y0 <= y <= self.y1


class Glide:
    """The glide of one case: per-metre losses in the wind (ground speed by the wind triangle)."""

    def __init__(self, det, cfg):
        self.vh = det["horizontal_speed_mps"]
        self.sink = det["sink_rate_mps"]
        self.r_air = det["turn_radius_m"]
        self.hpr = det["height_per_rad_m"]
        self.we, self.wn = det["wind_en_mps"]
        self.f = cfg["height_loss_factor"]
        w = math.hypot(self.we, self.wn)
        # The turn's ground radius: at the tailwind's ground speed (the onboard model's rule).
        self.r = self.r_air * ((self.vh + w) / self.vh) ** 2
        self.extra = max(0.0, self.hpr - self.r_air * self.sink / self.vh) * self.f

    def gs(self, course):
        te, tn = math.sin(course), math.cos(course)
        along = self.we * te + self.wn * tn
        across = te * self.wn - tn * self.we
        if across * across >= self.vh * self.vh:
            return None
        g = along + math.sqrt(self.vh * self.vh - across * across)
        return g if g > 1.0 else None

    def per_m(self, course):
        g = self.gs(course)
        return None if g is None else self.sink / g * self.f

    def arc(self, x, y, course, side, angle, step=math.radians(0.25)):
        """Points (x, y, course, height lost so far) along a turn of `angle` to `side` (+1 right)."""
        cx = x + side * self.r * math.cos(course)
        cy = y - side * self.r * math.sin(course)
        n = max(1, int(math.ceil(angle / step)))
        d = angle / n
        lost = 0.0
        out = []
        for i in range(1, n + 1):
            mid = course + side * d * (i - 0.5)
            h = self.per_m(mid)
            if h is None:
                h = self.sink * self.f  # a track the wind forbids: 1 m/s over the ground
            lost += h * self.r * d + self.extra * d
            c = course + side * d * i
            # The point: the centre plus the radius towards the aircraft.
            px = cx - side * self.r * math.cos(c)
            py = cy + side * self.r * math.sin(c)
            out.append((px, py, c, lost))
        return out


def wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def shorter_turn(course, target):
    d = wrap(target - course)
    return (1, d) if d >= 0.0 else (-1, -d)


def required(world, det, cfg):
    """The clearance kept (the onboard rule, as glide_planner.hpp states it): the world's plus the
    margin, or, for an aircraft already lower than that, its height above the terrain less 1 m."""
    x0, y0, z0 = det["position_m"]
    req = world.clearance + cfg["clearance_margin_m"]
    agl = z0 - world.terrain(x0, y0)
    return req if agl >= req + 1.0 else max(agl - 1.0, 0.0)


def footprint(world, gl, det, cfg, n_dirs):
    x0, y0, z0 = det["position_m"]
    track = det["track_rad"]
    req = required(world, det, cfg)
    reach = []
    for i in range(n_dirs):
        course = 2.0 * math.pi * i / n_dirs
        h = gl.per_m(course)
        if h is None:
            reach.append(0.0)
            continue
        side, ang = shorter_turn(track, course)
        # A turn to the right is clockwise from north: +angle.
        pts = gl.arc(x0, y0, track, side, ang) if ang > 1e-12 else []
        ok = True
        for px, py, _, lost in pts:
            if not world.inside(px, py) or z0 - lost < world.terrain(px, py) + req:
                ok = False
                break
        if not ok:
            reach.append(0.0)
            continue
        qx, qy = (pts[-1][0], pts[-1][1]) if pts else (x0, y0)
        z = z0 - (pts[-1][3] if pts else 0.0)
        te, tn = math.sin(course), math.cos(course)
        if not world.inside(qx, qy) or z < world.terrain(qx, qy) + req:
            reach.append(0.0)
            continue
        s = 0.0
        step = 2.0
        while True:
            s2 = s + step
            px, py = qx + te * s2, qy + tn * s2
            if not world.inside(px, py) or z - s2 * h < world.terrain(px, py) + req:
                break
            s = s2
            if s > 80000.0:
                break
        reach.append(math.hypot(qx + te * s - x0, qy + tn * s - y0))
    return reach


def straight_ok(world, gl, ax, ay, z, bx, by, req, step=20.0):
    """Height at b flying straight a -> b from height z, or None when the clearance is lost."""
    d = math.hypot(bx - ax, by - ay)
    if d < 1e-6:
        return z
    course = math.atan2(bx - ax, by - ay)
    h = gl.per_m(course)
    if h is None:
        return None
    n = max(1, int(math.ceil(d / step)))
    for i in range(n + 1):
        f = i / n
        px, py = ax + (bx - ax) * f, ay + (by - ay) * f
        if not world.inside(px, py) or z - f * d * h < world.terrain(px, py) + req:
            return None
    return z - d * h


def turn_towards(gl, x, y, course, side, tx, ty):
    """The turn on the ground circle until the track points at (tx, ty): its points, or None."""
    cx = x + side * gl.r * math.cos(course)
    cy = y - side * gl.r * math.sin(course)
    if math.hypot(tx - cx, ty - cy) <= gl.r * 1.001:
        return None  # inside the circle: the track never points at it

    def off(px, py, c):  # the target's bearing relative to the track, positive on the turn's side
        return side * wrap(math.atan2(tx - px, ty - py) - c)

    prev = off(x, y, course)
    if abs(prev) < 1e-9:
        return []
    full = gl.arc(x, y, course, side, 2.0 * math.pi)
    for i, (px, py, c, _) in enumerate(full):
        cur = off(px, py, c)
        if prev > 0.0 >= cur and prev - cur < math.pi:
            return full[: i + 1]
        prev = cur
    return None


def site_margin(world, gl, det, cfg, site):
    """Best height margin at the gate over the direct paths to the site (None: not reachable)."""
    x0, y0, z0 = det["position_m"]
    track = det["track_rad"]
    req = required(world, det, cfg)
    if "heading_deg" in site:
        courses = [math.radians(site["heading_deg"]), math.radians(site["heading_deg"]) + math.pi]
    else:
        courses = [math.radians(15.0 * k) for k in range(24)]
    best = None
    for u in courses:
        hf = gl.per_m(u)
        if hf is None:
            continue
        ue, un = math.sin(u), math.cos(u)
        gx, gy = site["x_m"] - ue * cfg["final_length_m"], site["y_m"] - un * cfg["final_length_m"]
        if not world.inside(gx, gy):
            continue
        need = max(site["elevation_m"] + cfg["final_length_m"] * hf + cfg["gate_margin_m"],
                   world.terrain(gx, gy) + req)
        fx, fy = gx - ue * 2.0 * gl.r, gy - un * 2.0 * gl.r
        for side in (1, -1):
            arc = turn_towards(gl, x0, y0, track, side, fx, fy)
            if arc is None:
                continue
            ok = all(world.inside(px, py) and z0 - lost >= world.terrain(px, py) + req for px, py, _, lost in arc)
            if not ok:
                continue
            ax, ay, ac, lost = arc[-1] if arc else (x0, y0, track, 0.0)
            z = straight_ok(world, gl, ax, ay, z0 - lost, fx, fy, req)
            if z is None:
                continue
            leg = math.atan2(fx - ax, fy - ay)
            z -= abs(wrap(u - leg)) * gl.hpr * gl.f  # the turn onto the final at F
            z2 = straight_ok(world, gl, fx, fy, z, gx, gy, req)
            if z2 is None:
                continue
            m = z2 - need
            best = m if best is None or m > best else best
    return best


def check(scen_path, studies, margin_m):
    rows = []
    clearance = None
    worst_rel = 0.0
    worst_abs = 0.0
    rays = 0
    for st in studies:
        world = World(load_toml(scen_path or st["scenario"]))
        clearance = world.clearance if clearance is None else min(clearance, world.clearance)
        cfg = st["glide_config"]
        n_dirs = st["footprint_directions"]
        for c in st["cases"]:
            det = c["detection"]
            if c["status"] == "no_glide_route" or det["horizontal_speed_mps"] <= 0.0:
                rows.append({"case": c, "reachable": False, "margin": None, "best_site": None})
                continue
            gl = Glide(det, cfg)
            ref = footprint(world, gl, det, cfg, n_dirs)
            for a, b in zip(det["reach_m"], ref):
                rays += 1
                worst_abs = max(worst_abs, abs(a - b))
                if b >= 500.0:
                    worst_rel = max(worst_rel, abs(a - b) / b)
            best = None
            best_site = None
            for s in world.sites:
                m = site_margin(world, gl, det, cfg, s)
                if m is not None and (best is None or m > best):
                    best, best_site = m, s["name"]
            rows.append({"case": c, "reachable": best is not None and best >= margin_m, "margin": best,
                         "best_site": best_site})
    reachable = [r for r in rows if r["reachable"]]
    reached = [r for r in reachable if r["case"]["reached_gate"]]
    clearance_bad = [r for r in rows if r["case"]["final_status"] == "site_route"
                     and r["case"]["min_clearance_m"] < clearance]
    not_reported = [r for r in rows if not r["case"]["reached_gate"]
                    and r["case"]["final_status"] != "no_reachable_site"]
    reached_all = [r for r in rows if r["case"]["reached_gate"]]
    min_clear = min((r["case"]["min_clearance_m"] for r in reached_all), default=float("nan"))
    rate = len(reached) / len(reachable) if reachable else 1.0
    res = {
        "cases": len(rows),
        "footprint_rays": rays,
        "footprint_max_rel_error": worst_rel,
        "footprint_max_abs_error_m": worst_abs,
        "reachable_with_margin": len(reachable),
        "reached_of_reachable": len(reached),
        "success_rate": rate,
        "gate_reached_total": len(reached_all),
        "min_clearance_reached_m": min_clear,
        "site_routes_below_clearance": len(clearance_bad),
        "not_reached_not_reported": len(not_reported),
        "margin_m": margin_m,
        "missed": [{"aircraft": r["case"]["aircraft"], "isa_offset_k": r["case"]["isa_offset_k"],
                    "wind_from_deg": r["case"]["wind_from_deg"], "fail_at_s": r["case"]["fail_at_s"],
                    "oracle_margin_m": r["margin"], "oracle_site": r["best_site"],
                    "status": r["case"]["status"], "final_status": r["case"]["final_status"]}
                   for r in reachable if not r["case"]["reached_gate"]],
        "clearance_violations": [{"aircraft": r["case"]["aircraft"], "isa_offset_k": r["case"]["isa_offset_k"],
                                  "wind_from_deg": r["case"]["wind_from_deg"], "fail_at_s": r["case"]["fail_at_s"],
                                  "min_clearance_m": r["case"]["min_clearance_m"]} for r in clearance_bad],
    }
    res["passed"] = (worst_rel <= 0.02 and rate >= 0.98 and not clearance_bad and not not_reported)
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", help="the world (default: each study's own scenario file)")
    ap.add_argument("--margin-m", type=float, default=50.0,
                    help="a site is reachable with margin when the direct path arrives this high above the gate")
    ap.add_argument("--json", help="write the result as JSON here")
    ap.add_argument("studies", nargs="+")
    a = ap.parse_args()
    try:
        studies = [json.load(open(p)) for p in a.studies]
        res = check(a.scenario, studies, a.margin_m)
    except (OSError, ValueError, KeyError) as e:
        print(f"offline_check.py: error: {e}", file=sys.stderr)
        return 2
    print(f"cases {res['cases']}; footprint: {res['footprint_rays']} rays, max error "
          f"{100.0 * res['footprint_max_rel_error']:.2f} % (reach >= 500 m), {res['footprint_max_abs_error_m']:.1f} m")
    print(f"reachable with {a.margin_m:.0f} m margin: {res['reachable_with_margin']}; gate reached in "
          f"{res['reached_of_reachable']} ({100.0 * res['success_rate']:.1f} %); gate reached in all "
          f"{res['gate_reached_total']}, min clearance before the gate {res['min_clearance_reached_m']:.1f} m")
    print(f"site routes below the clearance: {res['site_routes_below_clearance']}; without a gate and not "
          f"reported no_reachable_site: {res['not_reached_not_reported']}")
    for m in res["missed"]:
        print(f"  missed: {m}")
    for m in res["clearance_violations"]:
        print(f"  clearance: {m}")
    print("PASSED" if res["passed"] else "FAILED")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    return 0 if res["passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
