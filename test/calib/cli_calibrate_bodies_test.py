#!/usr/bin/python3
"""dss calibrate on Mars and the Moon without a known site (docs/calibration.md, "Calibration
without a known site"; docs/bodies.md).

A rover campaign is simulated with a random injected calibration (`dss simulate --body B --plan
spin --random-calibration`) and fitted twice: (a) without the site, from nothing but the
campaign, and (b) at the known (true) site. A second log is then simulated with the same true
calibration at orientations the campaign never visited (random tilts and headings, another
seed), and its per-orientation fixes are solved with (a), with (b) and with the nominal
calibration. Checks:
  - the orientation-dependent parameters (r_x, r_y, S, K_S, K_Z) of (a) are within 3 sigma of
    the injection, dt and dphi held at the configured values;
  - the fitted site is within 3 sigma of where the sky puts it with dt, dphi held (the truth moved
    north by -dphi and east by omega_body dt), with its latitude planetocentric;
  - the fixes of (a) scatter about their own mean no more than 1.2 times those of (b), and the
    nominal calibration's scatter is at least twice (b)'s (the check can fail).

usage: cli_calibrate_bodies_test.py DSS [mars|moon ...]  (default: mars moon)
"""
import json
import math
import os
import subprocess
import sys
import tempfile

# Per body: site (planetocentric lat, lon, height), configuration extras, rotation rate (rad/s),
# mean radius (m), campaign seed. Jezero crater on Mars (with its thin CO2 air), the Apollo 15
# site on the Moon.
BODIES = {
    "mars": {"site": (18.44, 77.45, -2600.0), "extra": {"atmosphere": {"pressure_hpa": 7.0, "temp_c": -60.0}},
             "omega": 350.891982443297 * math.pi / 180 / 86400, "radius": 3389.5e3, "seed": 21},
    "moon": {"site": (26.13, 3.63, 0.0), "extra": {},
             "omega": 13.17635815 * math.pi / 180 / 86400, "radius": 1737.4e3, "seed": 22},
}
ORIENTATION_KEYS = ["r_x", "r_y", "S", "K_S", "K_Z"]
CAMPAIGN_S = 360      # spin: 18 orientations x 20 frames at 1 Hz
NEW_ORIENTATIONS = 16
NEW_FRAMES = 10


def run(cmd, **kw):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {r.returncode}\n{r.stderr[-3000:]}")
    return r.stdout


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)


def fixes_ne_m(fix_lines, radius, lat0_deg):
    """(north, east) metres of each valid fix from (0, 0) on the sphere of `radius`."""
    fixes = [json.loads(l) for l in fix_lines.splitlines() if l.strip()]
    fixes = [f for f in fixes if f.get("valid", True) and "lat_deg" in f]
    c = math.cos(math.radians(lat0_deg))
    return [(math.radians(f["lat_deg"]) * radius, math.radians(f["lon_deg"]) * radius * c) for f in fixes]


def scatter_m(ne):
    """2-D RMS of points about their own mean."""
    mn, me = sum(p[0] for p in ne) / len(ne), sum(p[1] for p in ne) / len(ne)
    return math.sqrt(sum((p[0] - mn) ** 2 + (p[1] - me) ** 2 for p in ne) / len(ne))


def minus(a, b):
    return [(p[0] - q[0], p[1] - q[1]) for p, q in zip(a, b)]


def check_body(dss, work, name):
    b = BODIES[name]
    lat, lon, h = b["site"]
    nominal = dict({"body": name, "height_m": h}, **b["extra"])
    nominal_path = os.path.join(work, f"{name}_nominal.json")
    write_json(nominal_path, nominal)
    camp, camp_truth = os.path.join(work, f"{name}_campaign.jsonl"), os.path.join(work, f"{name}_truth.json")
    run([dss, "simulate", "--config", nominal_path, "--plan", "spin", "--random-calibration",
         "--seed", str(b["seed"]), "--duration-s", str(CAMPAIGN_S), "--rate-hz", "1",
         "--temp-drift-c-per-h", "20", "--lat-deg", repr(lat), "--lon-deg", repr(lon),
         "--log", camp, "--truth", camp_truth])
    truth = json.load(open(camp_truth))
    free = json.loads(run([dss, "calibrate", "--config", nominal_path, "--log", camp, "--allow-partial"]))
    known = json.loads(run([dss, "calibrate", "--config", nominal_path, "--log", camp, "--allow-partial",
                            "--site", f"{lat!r},{lon!r},{h!r}"]))

    # (1) orientation parameters of the free-site fit within 3 sigma of the injection.
    held = set(free["held"])
    assert {"dt_s", "dphi_rad"} <= held, free["held"]
    bad, n_checked = [], 0
    for key in ORIENTATION_KEYS:
        for i, (f, s, t) in enumerate(zip(free["calibration"][key], free["sigma"][key], truth["calibration"][key])):
            pname = f"{key}{i + 1}" if key.startswith("r_") else f"{key}_{'xy'[i]}"
            if pname in held:
                continue
            n_checked += 1
            if not abs(f - t) < 3 * s:
                bad.append(f"{pname}: fit {f:.6g} truth {t:.6g} sigma {s:.3g}")
    assert not bad, (name, bad)
    for k in ("dt_s", "dphi_rad"):
        assert free["calibration"][k] == 0.0, (name, k, free["calibration"][k])

    # (2) the site: planetocentric, within 3 sigma of where the held dt, dphi put it.
    site = free["site"]
    assert site["latitude"] == "planetocentric" and site["body"] == name, site
    dphi, dt = truth["calibration"]["dphi_rad"], truth["calibration"]["dt_s"]
    dn = (math.radians(site["lat_deg"] - lat) + dphi) * b["radius"]
    de = (math.radians(site["lon_deg"] - lon) - b["omega"] * dt) * b["radius"] * math.cos(math.radians(lat))
    sn, se = site["sigma_north_m"], site["sigma_east_m"]
    assert abs(dn) < 3 * sn and abs(de) < 3 * se, (name, dn, de, sn, se)

    # (3) fixes at new orientations with the same true calibration.
    true_cfg = dict(nominal, calibration=truth["calibration"])
    true_path = os.path.join(work, f"{name}_true.json")
    write_json(true_path, true_cfg)
    new, new_truth = os.path.join(work, f"{name}_new.jsonl"), os.path.join(work, f"{name}_new_truth.json")
    run([dss, "simulate", "--config", true_path, "--plan", "random", "--orientations", str(NEW_ORIENTATIONS),
         "--tilt-sigma-deg", "6", "--seed", str(b["seed"] + 1000), "--temp-c", "21",
         "--duration-s", str(NEW_ORIENTATIONS * NEW_FRAMES), "--rate-hz", "1",
         "--lat-deg", repr(lat), "--lon-deg", repr(lon), "--log", new, "--truth", new_truth])
    fixes = {}
    for label, cal in (("free-site", free["calibration"]), ("known-site", known["calibration"]),
                       ("nominal", None), ("true", truth["calibration"])):
        cfg = dict(nominal) if cal is None else dict(nominal, calibration=cal)
        path = os.path.join(work, f"{name}_{label}.json")
        write_json(path, cfg)
        fixes[label] = fixes_ne_m(run([dss, "solve", "--config", path, "--log", new, "--per-orientation"]),
                                  b["radius"], lat)
        assert len(fixes[label]) == NEW_ORIENTATIONS, (name, label, len(fixes[label]))
    s_a, s_b, s_0 = (scatter_m(fixes[k]) for k in ("free-site", "known-site", "nominal"))
    # What each calibration's own error adds: the same frames' fixes with the true calibration
    # taken off (the sensors' noise cancels).
    c_a = scatter_m(minus(fixes["free-site"], fixes["true"]))
    c_b = scatter_m(minus(fixes["known-site"], fixes["true"]))
    ratio = s_a / s_b
    print(f"{name}: {free['fit']['n_frames']} frames, {n_checked} orientation parameters within 3 sigma "
          f"({' '.join(sorted(held)) or 'none'} held); site {dn:+.1f} m N {de:+.1f} m E of the implied one "
          f"(1 sigma {sn:.1f} / {se:.1f} m); fixes at {NEW_ORIENTATIONS} new orientations scatter {s_a:.1f} m "
          f"(free site) / {s_b:.1f} m (known site) = {ratio:.3f}; nominal calibration {s_0:.1f} m; "
          f"calibration error alone {c_a:.2f} m / {c_b:.2f} m")
    assert ratio <= 1.2, (name, ratio)
    assert s_0 >= 2 * s_b, (name, s_0, s_b)


def main():
    dss = sys.argv[1]
    bodies = sys.argv[2:] or ["mars", "moon"]
    with tempfile.TemporaryDirectory() as work:
        for name in bodies:
            check_body(dss, work, name)
    print("cli_calibrate_bodies_test: ok")


if __name__ == "__main__":
    main()
