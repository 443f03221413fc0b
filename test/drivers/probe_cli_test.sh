#!/usr/bin/env bash
# `dss probe` against the emulators started as a user would (README): over a pty for the
# inclinometer, over TCP for the tracker. Checks the JSON lines and the counters line.
# Usage: probe_cli_test.sh BIN_DIR
set -euo pipefail
bin="$1"
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT

"$bin/dss-emu-tilt" --duration-s 20 >"$tmp/tilt.out" 2>"$tmp/tilt.err" &
"$bin/dss-emu-st16" --tcp 0 --stars 7 --duration-s 20 >"$tmp/st16.out" 2>"$tmp/st16.err" &
for _ in $(seq 100); do
  [[ -s "$tmp/tilt.out" && -s "$tmp/st16.out" ]] && break
  sleep 0.05
done
read -r kind pty <"$tmp/tilt.out"
[[ "$kind" == pty ]]
read -r kind addr <"$tmp/st16.out"
[[ "$kind" == tcp ]]

"$bin/dss" probe --tilt "$pty" --count 4 --period-s 0.05 >"$tmp/tilt.jsonl" 2>"$tmp/tilt.counters"
"$bin/dss" probe --st16 "tcp:$addr" --count 3 --period-s 0.05 >"$tmp/st16.jsonl" 2>"$tmp/st16.counters"

/usr/bin/python3 - "$tmp" <<'PY'
import json, math, sys
d = sys.argv[1]
tilt = [json.loads(l) for l in open(d + "/tilt.jsonl")]
assert len(tilt) == 4, tilt
for r in tilt:
    assert list(r) == ["x_deg", "y_deg", "temp_c"], r
    assert abs(r["x_deg"]) <= 50 and abs(r["y_deg"]) <= 50
c = json.loads(open(d + "/tilt.counters").read().strip().splitlines()[-1])["counters"]
assert c["readings"] == 4 and c["lost"] == 0, c
st = [json.loads(l) for l in open(d + "/st16.jsonl")]
assert len(st) == 3, st
for r in st:
    assert len(r["stars"]) == 7
    assert abs(math.sqrt(sum(q * q for q in r["q_si"])) - 1) < 1e-9
    for s in r["stars"]:
        assert abs(math.sqrt(sum(v * v for v in s["v"])) - 1) < 1e-6
    assert r["t"].endswith("Z")
assert [r["frame_counter"] for r in st] == [1, 2, 3]
c = json.loads(open(d + "/st16.counters").read().strip().splitlines()[-1])["counters"]
assert c["results"] == 3 and c["lost"] == 0, c
print("probe against emulators: ok")
PY

# A noisy line: every reply preceded by a garbage line and a truncated copy of the reading. Every
# reading is still delivered, none lost, none retried, none dropped as unsolicited.
"$bin/dss-emu-tilt" --noise-prefix 1 --duration-s 30 >"$tmp/noisy.out" 2>"$tmp/noisy.err" &
for _ in $(seq 100); do [[ -s "$tmp/noisy.out" ]] && break; sleep 0.05; done
read -r kind pty <"$tmp/noisy.out"
"$bin/dss" probe --tilt "$pty" --count 50 --period-s 0.05 >"$tmp/noisy.jsonl" 2>"$tmp/noisy.counters"
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
tilt = [json.loads(l) for l in open(d + "/noisy.jsonl")]
assert len(tilt) == 50, len(tilt)
c = json.loads(open(d + "/noisy.counters").read().strip().splitlines()[-1])["counters"]
assert c["readings"] == 50 and c["lost"] == 0 and c["retries"] == 0 and c["unsolicited"] == 0, c
assert c["rejected_replies"] + c["line"]["garbage_lines"] >= 50, c
print("probe on a noisy line: 50 of 50 readings")
PY

# A port that does not exist is a clear error, not a hang.
if "$bin/dss" probe --tilt /dev/dss-no-such-port 2>"$tmp/err"; then exit 1; fi
grep -q "cannot open '/dev/dss-no-such-port'" "$tmp/err"
