#!/usr/bin/env bash
# End to end: a synthetic strapdown and an articulate campaign written as observation logs
# (dss_calib_synth --log, injected errors synth::typical_errors(), 7.2"/3.6" noise, temperature
# drift, outlier stars), fitted by `dss calibrate`; checks every parameter within 3 sigma of the
# injection, sigma_T within 25 % of the noise-alone prediction, the articulate flags, --omit,
# the report file, the plot, the scipy peer on the dumped campaign, and refused arguments.
# usage: cli_calibrate_test.sh DSS DSS_CALIB_SYNTH SOURCE_DIR
set -euo pipefail
dss=$1 synth=$2 src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
site=43.6577,-79.3788,0
py=/usr/bin/python3

"$synth" --log --frames 5 --outliers 4 --seed 3 "$work/strap.jsonl" "$work/cfg.json"
"$dss" calibrate --config "$work/cfg.json" --log "$work/strap.jsonl" --site "$site" \
  --report "$work/strap.txt" > "$work/strap.json" 2> "$work/strap.err"
grep -q "outlier stars gated" "$work/strap.err"
# The same problem fitted by scipy from the dumped campaign reaches the same optimum.
"$dss" calibrate --config "$work/cfg.json" --log "$work/strap.jsonl" --site "$site" \
  --dump-campaign "$work/strap_campaign.json" > "$work/strap2.json" 2> /dev/null
# Its output goes to a file first: a reader that stops early (head) would break its pipe and fail it.
"$py" "$src/scripts/peer-calibrate-scipy" "$work/strap_campaign.json" --result "$work/strap2.json" \
  > "$work/peer.txt"
sed -n 1,3p "$work/peer.txt"
grep -q "correlation of the fitted parameters" "$work/strap.txt"
"$py" - "$work/strap.json" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
d = math.pi / 180
truth = {"r_x": [0.05 * d, -0.03 * d, 0.04 * d], "r_y": [0.02 * d, -0.05 * d, -0.03 * d],
         "dt_s": 0.3, "dphi_rad": math.pi / 648000, "S": [1 + 1e-3, 1 - 8e-4],
         "K_S": [3e-4, -2e-4], "K_Z": [0.002 * d, -0.0015 * d]}
assert list(r["calibration"]) == ["r_x", "r_y", "dt_s", "dphi_rad", "S", "K_S", "K_Z", "T_cal_c"]
bad = []
for k, t in truth.items():
    fit, sig = r["calibration"][k], r["sigma"][k]
    if not isinstance(t, list):
        t, fit, sig = [t], [fit], [sig]
    for i, (a, b, s) in enumerate(zip(t, fit, sig)):
        if not (s > 0 and abs(a - b) < 3 * s):
            bad.append(f"{k}[{i}]: fit {b:.6g} truth {a:.6g} sigma {s:.3g}")
assert not bad, bad
after = r["metrics"]["after"]
ratio = after["sigma_T_m"] / after["predicted_sigma_T_m"]
assert abs(ratio - 1) < 0.25, ratio
assert r["metrics"]["before"]["sigma_T_m"] > 5 * after["sigma_T_m"]
assert r["unobservable"] == [], r["unobservable"]
assert len(r["svd"]["vt"]) == len(r["svd"]["singular_values"]) == len(r["svd"]["names"]) == 14
print(f"strapdown: 14 parameters within 3 sigma, sigma_T {after['sigma_T_m']:.0f} m vs "
      f"{after['predicted_sigma_T_m']:.0f} m predicted")
PY

# calibration_cov: the 14 x 14 in the flight code's order, symmetric; the result read as a
# configuration by dss solve widens every pooled fix's sigma_geo (the calibration term), and
# the same configuration without it gives the noise-only figure.
"$py" - "$work/strap.json" "$work/strap_nocov.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
c = r["calibration_cov"]
assert c["names"] == ["r_x1", "r_x2", "r_x3", "r_y1", "r_y2", "r_y3", "dt_s", "dphi_rad", "S_x", "S_y",
                      "K_S_x", "K_S_y", "K_Z_x", "K_Z_y"], c["names"]
m = c["matrix"]
assert len(m) == 14 and all(len(row) == 14 for row in m)
assert all(m[i][j] == m[j][i] for i in range(14) for j in range(14))
assert abs(m[6][6] ** 0.5 - r["sigma"]["dt_s"]) < 1e-9 * r["sigma"]["dt_s"]
del r["calibration_cov"]
json.dump(r, open(sys.argv[2], "w"))
PY
"$dss" solve --config "$work/strap.json" --log "$work/strap.jsonl" --per-orientation > "$work/fix_cov.jsonl" 2> /dev/null
"$dss" solve --config "$work/strap_nocov.json" --log "$work/strap.jsonl" --per-orientation > "$work/fix_nocov.jsonl" 2> /dev/null
"$py" - "$work/fix_cov.jsonl" "$work/fix_nocov.jsonl" <<'PY'
import json, sys
a = [json.loads(l) for l in open(sys.argv[1])]
b = [json.loads(l) for l in open(sys.argv[2])]
assert len(a) == len(b) == 20, (len(a), len(b))
assert all(x["valid"] and y["valid"] for x, y in zip(a, b))
assert all(x["lat_deg"] == y["lat_deg"] for x, y in zip(a, b))
assert all(x["sigma_geo_m"] > y["sigma_geo_m"] for x, y in zip(a, b))
mean = lambda v: sum(v) / len(v)
print(f"dss solve with calibration_cov: mean sigma_geo {mean([x['sigma_geo_m'] for x in a]):.1f} m, "
      f"without {mean([y['sigma_geo_m'] for y in b]):.1f} m")
PY

"$synth" --log --articulate --frames 20 --seed 4 "$work/art.jsonl" "$work/cfg.json"
"$dss" calibrate --config "$work/cfg.json" --log "$work/art.jsonl" --site "$site" \
  > "$work/art.json" 2> "$work/art.err"
"$py" - "$work/art.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
want = {"S_x", "S_y", "K_S_x", "K_S_y", "r_x2", "r_y1", "r_x3", "r_y3"}
assert set(r["unobservable"]) == want, r["unobservable"]
# The flagged parameters are held (at variance 0: no prior) in calibration_cov.
cov = r["calibration_cov"]["matrix"]
assert cov[8][8] == 0 and cov[10][10] == 0 and cov[0][0] > 0, (cov[8][8], cov[0][0])
print("articulate: flagged", " ".join(sorted(r["unobservable"])))
PY
"$py" "$src/scripts/plot-observability" "$work/art.json" -o "$work/art.png"
test -s "$work/art.png"

"$dss" calibrate --config "$work/cfg.json" --log "$work/art.jsonl" --site "$site" \
  --omit S,K_S,r_x2,r_y1,r_x3,r_y3 > "$work/art_omit.json" 2> /dev/null
"$py" - "$work/art_omit.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["unobservable"] == [], r["unobservable"]
assert r["sigma"]["S"] == [0, 0] and r["calibration"]["S"] == [1, 1]
assert len(r["svd"]["names"]) == 6
print("articulate --omit: nothing flagged, 6 parameters fitted")
PY

# Without --site: the site is fitted with the orientation parameters, dt and dphi held. With
# them configured from the known-site fit, the site comes back within 3 sigma of the known one
# and the parameters within the known-site fit's 3 sigma of the injection.
"$py" - "$work/cfg.json" "$work/strap.json" "$work/cfg_free.json" <<'PY'
import json, sys
cfg, known = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
cfg["calibration"] = {"dt_s": known["calibration"]["dt_s"], "dphi_rad": known["calibration"]["dphi_rad"]}
json.dump(cfg, open(sys.argv[3], "w"))
PY
"$dss" calibrate --config "$work/cfg_free.json" --log "$work/strap.jsonl" --h-m 0 \
  > "$work/free.json" 2> "$work/free.err"
grep -q "no site given: starting at" "$work/free.err"
grep -q "site (fitted, no truth)" "$work/free.err"
"$py" - "$work/free.json" "$work/strap.json" "$work/cfg_free.json" <<'PY'
import json, math, sys
r, known, cfg = (json.load(open(p)) for p in sys.argv[1:4])
site = r["site"]
assert list(site)[:3] == ["lat_deg", "lon_deg", "h_m"], list(site)
cov = site["cov_north_east_m2"]
assert cov[0][1] == cov[1][0] and cov[0][0] > 0 and cov[1][1] > 0
assert r["held"] == ["dt_s", "dphi_rad"], r["held"]
assert r["calibration"]["dt_s"] == cfg["calibration"]["dt_s"]
assert r["calibration"]["dphi_rad"] == cfg["calibration"]["dphi_rad"]
assert r["sigma"]["dt_s"] == 0 and r["sigma"]["dphi_rad"] == 0
after = r["metrics"]["after"]
assert after["sigma_T_m"] is None and "no truth" in after["sigma_T_undefined"]
assert r["svd"]["names"][-2:] == ["site_lat", "site_lon"]
lat0, lon0 = 43.6577, -79.3788
m_per_deg = math.pi / 180 * 6367e3
dn = (site["lat_deg"] - lat0) * m_per_deg
de = (site["lon_deg"] - lon0) * m_per_deg * math.cos(math.radians(lat0))
assert abs(dn) < 3 * math.sqrt(cov[0][0]) and abs(de) < 3 * math.sqrt(cov[1][1]), (dn, de, cov)
bad = []
for k in ["r_x", "r_y", "S", "K_S", "K_Z"]:
    for i, (a, b) in enumerate(zip(r["calibration"][k], known["calibration"][k])):
        if abs(a - b) > 3 * known["sigma"][k][i]:
            bad.append(f"{k}[{i}] {a:.6g} vs known-site {b:.6g}")
assert not bad, bad
print(f"free site: {dn:+.1f} m north, {de:+.1f} m east of the known site "
      f"(1 sigma {math.sqrt(cov[0][0]):.1f}, {math.sqrt(cov[1][1]):.1f} m)")
PY
# A partial site is still refused: --lat-deg alone is neither a known site nor none.
if "$dss" calibrate --config "$work/cfg.json" --log "$work/strap.jsonl" --lat-deg 43 2> "$work/e8"; then exit 1; fi
grep -q "the site is required" "$work/e8"

# Refused arguments: exit status 2 and a message naming the problem.
if "$dss" calibrate --config "$work/cfg.json" --log "$work/art.jsonl" --site 91,0,0 2> "$work/e1"; then exit 1; fi
grep -q "latitude" "$work/e1"
if "$dss" calibrate --config "$work/cfg.json" --log "$work/art.jsonl" --site "$site" --fit r_z1 2> "$work/e2"; then exit 1; fi
grep -q "r_z1" "$work/e2"
if "$dss" calibrate --config "$work/cfg.json" --log "$work/missing.jsonl" --site "$site" 2> "$work/e3"; then exit 1; fi
grep -q "missing.jsonl" "$work/e3"
if "$dss" calibrate --config "$work/cfg.json" --log "$work/art.jsonl" --site "$site,5" 2> "$work/e5"; then exit 1; fi
grep -q "3 fields" "$work/e5"
printf '{"calibration": {"T_cal_c": 1e308}}' > "$work/absurd.json"
if "$dss" calibrate --config "$work/absurd.json" --log "$work/art.jsonl" --site "$site" 2> "$work/e6"; then exit 1; fi
grep -q "calibration.T_cal_c" "$work/e6"
# A frame without its temperature is used at T_cal_c, and said so.
"$py" - "$work/art.jsonl" "$work/notemp.jsonl" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
del lines[0]["incl"]["temp_c"]
open(sys.argv[2], "w").write("".join(json.dumps(l) + "\n" for l in lines))
PY
"$dss" calibrate --config "$work/cfg.json" --log "$work/notemp.jsonl" --site "$site" > /dev/null 2> "$work/e7"
grep -q "1 frames without incl.temp_c" "$work/e7"
printf '{"t": "2021-06-01T04:12:00Z", "stars": [' > "$work/broken.jsonl"
if "$dss" calibrate --config "$work/cfg.json" --log "$work/broken.jsonl" --site "$site" 2> "$work/e4"; then exit 1; fi
grep -q "line 1" "$work/e4"
echo "cli_calibrate_test: ok"
