#!/usr/bin/env bash
# Campaign checks on logs from `dss simulate` (quick sizes): a strapdown and an articulate
# campaign with a random injected calibration (Table 1 errors), the sensors' noise and
# temperature drift, fitted by `dss calibrate` from the nominal calibration. Checks: every fitted
# parameter within 3 sigma of the injection, sigma_T after
# calibration within 25 % of the covariance model's prediction for the noise alone, and on the
# articulate data the flags S, K_S, r_x2, r_y1, r_x3, r_y3.
# usage: cli_simulate_campaign_test.sh DSS
set -euo pipefail
dss=$1
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo '{}' > "$work/nominal.json"

run() {  # plan seed duration_s
  "$dss" simulate --plan "$1" --random-calibration --seed "$2" --duration-s "$3" --rate-hz 1 \
    --temp-drift-c-per-h 2 --log "$work/$1.jsonl" --truth "$work/$1_truth.json" 2> "$work/$1_sim.err"
  local site
  site=$("$py" -c 'import json,sys; t=json.load(open(sys.argv[1])); print("%r,%r,%r" % (t["lat_deg"], t["lon_deg"], t["h_m"]))' "$work/$1_truth.json")
  "$dss" calibrate --config "$work/nominal.json" --log "$work/$1.jsonl" --site "$site" \
    --report "$work/$1_report.txt" > "$work/$1.json" 2> "$work/$1_cal.err"
}

check() {  # plan
  "$py" - "$work/$1.json" "$work/$1_truth.json" "$1" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = json.load(open(sys.argv[2])); plan = sys.argv[3]
flat = lambda o: o["r_x"] + o["r_y"] + [o["dt_s"], o["dphi_rad"]] + o["S"] + o["K_S"] + o["K_Z"]
names = ["r_x1", "r_x2", "r_x3", "r_y1", "r_y2", "r_y3", "dt_s", "dphi_rad", "S_x", "S_y",
         "K_S_x", "K_S_y", "K_Z_x", "K_Z_y"]
fit, sig, truth = flat(r["calibration"]), flat(r["sigma"]), flat(t["calibration"])
# Parameters the campaign cannot observe are held at the configured value and listed as held
# (docs/host-inputs.md); every other one is within 3 sigma of the injection.
held = set(r.get("held", []))
assert held <= set(r["unobservable"]), (held, r["unobservable"])
bad = [f"{n}: fit {f:.6g} truth {x:.6g} sigma {s:.3g}" for n, f, s, x in zip(names, fit, sig, truth)
       if n not in held and not abs(f - x) < 3 * s]
assert not bad, bad
a = r["metrics"]["after"]
ratio = a["sigma_T_m"] / a["predicted_sigma_T_m"]
assert abs(ratio - 1) < 0.25, (plan, a)
print(f"{plan}: {r['fit']['n_frames']} frames; {14 - len(held)} parameters within 3 sigma, {len(held)} held; sigma_T "
      f"{r['metrics']['before']['sigma_T_m']:.0f} m -> {a['sigma_T_m']:.0f} m "
      f"(noise alone {a['predicted_sigma_T_m']:.0f} m); unobservable: {' '.join(r['unobservable']) or 'none'}")
if plan == "articulate":
    assert set(r["unobservable"]) == {"S_x", "S_y", "K_S_x", "K_S_y", "r_x2", "r_y1", "r_x3", "r_y3"}, r["unobservable"]
PY
}

run strapdown 11 400
check strapdown
run articulate 12 240
check articulate
echo "cli_simulate_campaign_test: ok"
