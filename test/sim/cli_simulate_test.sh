#!/usr/bin/env bash
# `dss simulate` end to end: the log has exactly docs/file-formats.md's fields, the truth file exactly
# {"lat_deg", "lon_deg", "h_m", "calibration"}; `dss solve` configured with the truth's
# calibration recovers the site from a noise-free log with calibration errors, refraction and
# temperature drift (to < 1 m), and does not without it; --ids-only; bad arguments are refused
# and leave no output. Usage: cli_simulate_test.sh DSS_BINARY
set -euo pipefail
dss=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
py=/usr/bin/python3

"$dss" simulate --log "$work/log.jsonl" --truth "$work/truth.json" --plan strapdown \
  --lat-deg -31.5 --lon-deg 115.8 --h-m 30 --start 2021-06-01T12:00:00Z --duration-s 20 \
  --rate-hz 2 --sigma-star-arcsec 0 --sigma-incl-arcsec 0 --random-calibration --seed 3 \
  --pressure-hpa 1005 --air-temp-c 12 --temp-c 15 --temp-drift-c-per-h 30 2>"$work/err.txt" ||
  fail "simulate: $(cat "$work/err.txt")"

$py - "$work" <<'PY' || exit 1
import json, sys
work = sys.argv[1]
truth = json.load(open(f"{work}/truth.json"))
assert list(truth) == ["lat_deg", "lon_deg", "h_m", "calibration"], list(truth)
cal = truth["calibration"]
assert set(cal) == {"r_x", "r_y", "dt_s", "dphi_rad", "S", "K_S", "K_Z", "T_cal_c"}, cal
assert cal["dt_s"] != 0 and cal["S"] != [1, 1], "random calibration not applied"
lines = open(f"{work}/log.jsonl").read().splitlines()
assert len(lines) == 40, len(lines)
orients = set()
prev_t = ""
for n, line in enumerate(lines, 1):
    f = json.loads(line)
    assert set(f) == {"t", "stars", "incl", "q_si", "orientation"}, (n, list(f))
    assert f["t"].endswith("Z") and f["t"] > prev_t, f["t"]
    prev_t = f["t"]
    assert set(f["incl"]) == {"x_deg", "y_deg", "temp_c"}
    assert len(f["q_si"]) == 4 and abs(sum(q * q for q in f["q_si"]) - 1) < 1e-12
    assert len(f["stars"]) == 10
    for s in f["stars"]:
        assert set(s) == {"id", "v", "ra", "dec", "pmra", "pmdec", "plx", "mag"}, s
        assert abs(sum(x * x for x in s["v"]) - 1) < 1e-12
    orients.add(f["orientation"])
assert orients == set(range(20)), orients
# Temperature drifts 30 degC/h from 15 degC over 19.5 s.
t0 = json.loads(lines[0])["incl"]["temp_c"]; t1 = json.loads(lines[-1])["incl"]["temp_c"]
assert abs(t0 - 15) < 1e-12 and abs(t1 - (15 + 30 * 19.5 / 3600)) < 1e-9, (t0, t1)
# The configuration the simulated sextant is correct for.
cfg = {"calibration": cal,
       "atmosphere": {"pressure_hpa": 1005, "temp_c": 12, "rh": 0.0, "wavelength_um": 0.55}}
json.dump(cfg, open(f"{work}/config.json", "w"))
json.dump({"atmosphere": cfg["atmosphere"]}, open(f"{work}/uncalibrated.json", "w"))
PY

check_fixes() {  # fixes file, max error (m), min error (m)
  $py - "$work/truth.json" "$1" "$2" "$3" <<'PY'
import json, math, sys
truth = json.load(open(sys.argv[1]))
fixes = [json.loads(l) for l in open(sys.argv[2]) if l.strip()]
lo, hi = float(sys.argv[4]), float(sys.argv[3])
assert len(fixes) == 40, len(fixes)
lat0, lon0 = math.radians(truth["lat_deg"]), math.radians(truth["lon_deg"])
errs = []
for f in fixes:
    assert f["valid"], f
    dn = math.radians(f["lat_deg"]) - lat0
    de = (math.radians(f["lon_deg"]) - lon0) * math.cos(lat0)
    errs.append(6371000.0 * math.hypot(dn, de))
print(f"fix errors: max {max(errs):.3f} m, min {min(errs):.3f} m")
assert max(errs) < hi and min(errs) >= lo, (max(errs), min(errs))
PY
}
"$dss" solve --config "$work/config.json" --log "$work/log.jsonl" >"$work/fixes.jsonl" ||
  fail "solve with the truth's calibration"
check_fixes "$work/fixes.jsonl" 1.0 0.0 || fail "calibrated fixes are off the site"
"$dss" solve --config "$work/uncalibrated.json" --log "$work/log.jsonl" >"$work/raw.jsonl" ||
  fail "solve without calibration"
check_fixes "$work/raw.jsonl" 1e9 50.0 || fail "calibration errors were not applied"

# --config: the simulated sextant is the one this configuration is right for (mounting C_SA,
# calibration, atmosphere, noise), and the truth file repeats its calibration.
$py - "$work" <<'PY'
import json, math, sys
work = sys.argv[1]
a = math.radians(1.5)
cfg = {"c_sa": [[1, 0, 0], [0, math.cos(a), math.sin(a)], [0, -math.sin(a), math.cos(a)]],
       "calibration": {"r_x": [0.001, -0.002, 0.0005], "r_y": [0, 0.0015, -0.001], "dt_s": -0.4,
                       "dphi_rad": 3e-5, "S": [1.002, 0.999], "K_S": [1e-4, 0], "K_Z": [0, 2e-6],
                       "T_cal_c": 18},
       "atmosphere": {"pressure_hpa": 850, "temp_c": -5, "rh": 0.3, "wavelength_um": 0.6},
       "noise": {"sigma_star_arcsec": 0.01, "sigma_incl_arcsec": 0.01}}  # the smallest the range allows
json.dump(cfg, open(f"{work}/cfg2.json", "w"))
PY
"$dss" simulate --config "$work/cfg2.json" --log "$work/log2.jsonl" --truth "$work/truth2.json" \
  --plan random --orientations 8 --tilt-sigma-deg 5 --duration-s 4 --rate-hz 2 --temp-c 30 \
  2>/dev/null || fail "simulate --config"
"$dss" solve --config "$work/cfg2.json" --log "$work/log2.jsonl" >"$work/fixes2.jsonl" 2>/dev/null
$py - "$work" <<'PY' || fail "--config round trip"
import json, math, sys
work = sys.argv[1]
truth = json.load(open(f"{work}/truth2.json"))
cfg = json.load(open(f"{work}/cfg2.json"))
assert truth["calibration"] == cfg["calibration"], (truth["calibration"], cfg["calibration"])
fixes = [json.loads(l) for l in open(f"{work}/fixes2.jsonl")]
assert len(fixes) == 8 and all(f["valid"] for f in fixes)
lat0 = math.radians(truth["lat_deg"])
for f in fixes:
    dn = math.radians(f["lat_deg"] - truth["lat_deg"])
    de = math.radians(f["lon_deg"] - truth["lon_deg"]) * math.cos(lat0)
    assert 6371000 * math.hypot(dn, de) < 1.0, f
PY

# --ids-only: star records carry id, v and mag only (readers look the id up in the catalog).
"$dss" simulate --log "$work/ids.jsonl" --truth "$work/t2.json" --plan articulate \
  --duration-s 3 --rate-hz 2 --ids-only 2>/dev/null
$py - "$work/ids.jsonl" <<'PY' || fail "--ids-only records"
import json, sys
frames = [json.loads(l) for l in open(sys.argv[1])]
assert len(frames) == 6 and sorted({f["orientation"] for f in frames}) == list(range(6))
for f in frames:
    for s in f["stars"]:
        assert set(s) == {"id", "v", "mag"}, s
PY

# Refused, with nothing written.
rm -f "$work/x.jsonl" "$work/x.json"
! "$dss" simulate --log "$work/x.jsonl" --truth "$work/x.json" --plan sideways 2>/dev/null ||
  fail "--plan sideways accepted"
! "$dss" simulate --log "$work/x.jsonl" --truth "$work/x.json" --start yesterday 2>/dev/null ||
  fail "--start yesterday accepted"
! "$dss" simulate --log "$work/x.jsonl" --truth "$work/x.json" --plan strapdown \
  --duration-s 2 2>/dev/null || fail "too short a span for the plan accepted"
[[ ! -e "$work/x.jsonl" && ! -e "$work/x.json" ]] || fail "a refused run wrote output"
# (the help goes to a file first: grep -q closing the pipe early would kill dss with SIGPIPE)
"$dss" simulate --help > "$work/help.txt" || fail "--help failed"
grep -q -- "--plan" "$work/help.txt" || fail "--help lacks --plan"
echo "cli_simulate_test: ok"
