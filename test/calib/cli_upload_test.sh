#!/usr/bin/env bash
# dss upload-calibration against the running firmware (host build, TCP command link): a fitted
# calibration and its covariance (SET_CALIBRATION_COV's two parts) are acknowledged, read back
# bit for bit, marked in use (STATUS), and kept across a restart (settings file); a value outside
# the firmware's range is refused locally, and when sent anyway it is NAKed naming the field and
# changes nothing, the covariance included.
# usage: cli_upload_test.sh DSS DSS_FIRMWARE_HOST DSS_CALIB_SYNTH
set -euo pipefail
dss=$1 fw=$2 synth=$3
py=/usr/bin/python3
work=$(mktemp -d)
fw_pid=""
cleanup() { [[ -n "$fw_pid" ]] && kill "$fw_pid" 2>/dev/null; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT

start_fw() {
  "$fw" --tracker listen:0 --inclinometer listen:0 --link listen:0 --storage "$work/store.bin" \
    --duration-s 60 > "$work/fw.out" 2> "$work/fw.err" &
  fw_pid=$!
  for _ in $(seq 100); do
    port=$(awk '/^link tcp/{split($3, a, ":"); print a[2]}' "$work/fw.out")
    [[ -n "$port" ]] && return 0
    sleep 0.05
  done
  echo "firmware did not start" >&2
  exit 1
}
stop_fw() { kill "$fw_pid"; wait "$fw_pid" 2>/dev/null || true; fw_pid=""; }

"$synth" --frames 5 "$work/campaign.json" "$work/result.json"
"$py" - "$work/result.json" "$work/bad.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
bad = dict(r["calibration"]); bad["dt_s"] = 100.0
json.dump({"calibration": bad}, open(sys.argv[2], "w"))
PY

start_fw
"$dss" upload-calibration --port "tcp:127.0.0.1:$port" "$work/result.json" > "$work/good.out"
"$py" - "$work/good.out" "$work/result.json" <<'PY'
import json, sys
o = json.loads(open(sys.argv[1]).read()); r = json.load(open(sys.argv[2]))
assert o["ack"] and o["verified"] and o["calibration_set"], o
assert o["in_use"] == r["calibration"], (o["in_use"], r["calibration"])
assert o.get("default_calibration_in_use") is False, o
assert "calibration_cov" in r and o["calibration_cov_sent"] and o["calibration_cov"]["ack"], o
assert o["calibration_cov_in_use"] and 0 <= o["calibration_cov"]["max_relative_error"] < 1e-6, o
print("upload: calibration and covariance acknowledged, read back bit for bit, in use")
PY

if "$dss" upload-calibration --port "tcp:127.0.0.1:$port" "$work/bad.json" 2> "$work/local.err"; then exit 1; fi
grep -q "calibration.dt_s = .* is outside the firmware.s range" "$work/local.err"
if "$dss" upload-calibration --port "tcp:127.0.0.1:$port" --no-local-check "$work/bad.json" > "$work/nak.out" 2>/dev/null; then exit 1; fi
check_nak() {
  "$py" - "$work/nak.out" "$work/result.json" <<'PY'
import json, sys
o = json.loads(open(sys.argv[1]).read()); r = json.load(open(sys.argv[2]))
assert o["ack"] is False and o["nak"] and o["field"] == "dt_s", o
assert o["in_use"] == r["calibration"] and not o["verified"], o
assert o["calibration_cov_in_use"] and not o["calibration_cov_sent"], o
print(f"bad upload: NAK ({o['nak']}, field {o['field']}), calibration and covariance unchanged")
PY
}
check_nak

# Restart on the same settings file: the calibration survives.
stop_fw
start_fw
if "$dss" upload-calibration --port "tcp:127.0.0.1:$port" --no-local-check "$work/bad.json" > "$work/nak.out" 2>/dev/null; then exit 1; fi
check_nak
# A calibration without a covariance replaces both: the old covariance is not the new one's.
"$py" - "$work/result.json" "$work/plain.json" <<'PY'
import json, sys
json.dump({"calibration": json.load(open(sys.argv[1]))["calibration"]}, open(sys.argv[2], "w"))
PY
"$dss" upload-calibration --port "tcp:127.0.0.1:$port" "$work/plain.json" > "$work/plain.out"
"$py" - "$work/plain.out" <<'PY'
import json, sys
o = json.loads(open(sys.argv[1]).read())
assert o["verified"] and not o["calibration_cov_sent"] and not o["calibration_cov_in_use"], o
print("plain upload: the covariance is cleared with the new calibration")
PY
echo "cli_upload_test: ok (the calibration and its covariance survived a restart)"
