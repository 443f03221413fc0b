"""`"deflection": {"source": "model"}` end to end: dss simulate puts the sensors under the EGM96
plumb line of a Himalayan site (about 52" from the ellipsoid normal), noise-free; dss solve with
the same configuration recovers the site within 1 m and adds the model's uncertainty to
sigma_geo; without it the fix lands where the deflection puts it (about 1.6 km off).
Usage: check_solve_with_model.py DSS WORKDIR   (exit 1 naming each failure)
"""
import json
import math
import os
import subprocess
import sys

LAT, LON = 28.0, 86.0


def run(*args):
    return subprocess.run(list(args), capture_output=True, text=True, timeout=60, check=True).stdout


def fixes(dss, log, config):
    out = run(dss, "solve", "--log", log, *(["--config", config] if config else []))
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def error_m(fix):
    dn = math.radians(fix["lat_deg"] - LAT) * 6.37e6
    de = math.radians(fix["lon_deg"] - LON) * 6.37e6 * math.cos(math.radians(LAT))
    return math.hypot(dn, de)


def main(dss, work):
    os.makedirs(work, exist_ok=True)
    config = os.path.join(work, "model.json")
    with open(config, "w") as f:
        json.dump({"deflection": {"source": "model"}}, f)
    log = os.path.join(work, "log.jsonl")
    run(dss, "simulate", "--lat-deg", str(LAT), "--lon-deg", str(LON), "--sigma-star-arcsec", "0",
        "--sigma-incl-arcsec", "0", "--duration-s", "3", "--orientations", "3", "--config", config, "--log", log,
        "--truth", os.path.join(work, "truth.json"))
    d = json.loads(run(dss, "deflection", "--body", "earth", "--lat-deg", str(LAT), "--lon-deg", str(LON), "--json"))
    with_model, without = fixes(dss, log, config), fixes(dss, log, None)
    failures = []
    expected_off = d["deflection_arcsec"] * math.pi / 648000 * 6.37e6
    for a, b in zip(with_model, without):
        print(f"with the model {error_m(a):8.3f} m (sigma_geo {a['sigma_geo_m']:.1f} m), without "
              f"{error_m(b):8.1f} m (sigma_geo {b['sigma_geo_m']:.1f} m)")
        if not (a["valid"] and b["valid"]):
            failures.append("a fix was not valid")
            continue
        if error_m(a) > 1.0:
            failures.append(f"fix with the model {error_m(a):.3f} m from the site")
        if abs(error_m(b) - expected_off) > 0.05 * expected_off:
            failures.append(f"fix without the model {error_m(b):.1f} m off, expected {expected_off:.1f} m")
        added = math.sqrt(max(a["sigma_geo_m"] ** 2 - b["sigma_geo_m"] ** 2, 0.0))
        if abs(added - d["sigma_ground_m"]) > 0.02 * d["sigma_ground_m"]:
            failures.append(f"sigma_geo grew by {added:.1f} m, the model's uncertainty is {d['sigma_ground_m']} m")
    if not with_model:
        failures.append("no fixes")
    for f in failures:
        print("FAIL:", f)
    print("check_solve_with_model: " + ("failed" if failures else "passed"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
