#!/usr/bin/python3
"""The watchdog resets a hung firmware, which comes back with its settings and resumes fixes.

  watchdog_test.py DSS FAULTS_ELF hang|stack|assert

Boots the fault-hook test image (dss-firmware-faults.elf) under `dss hil` with hang_at_s=8 (its
superloop stops 8 s after boot) or smash_stack_at_s=8 (the stack guard band is overwritten 8 s
after boot, as an overflowing stack would: the loop must notice, stop and wait) or assert_at_s=8
(a DSS_ASSERT fails in the superloop 8 s after boot: FAULT and STATUS must say where, no fix may
follow it until the reset, and the loop must stop feeding the watchdog). The CMSDK watchdog (4 s, reset on the second expiry) must reset
the board within 4-8 s, and after the reset the firmware must load the calibration `dss hil`
uploaded before the hang from its storage (no command is sent again) and deliver valid fixes.
"""
import json
import subprocess
import sys


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        sys.exit(1)


dss, elf, fault = sys.argv[1], sys.argv[2], sys.argv[3]
board = {"hang": "hang_at_s=8", "stack": "smash_stack_at_s=8", "assert": "assert_at_s=8"}[fault]
p = subprocess.run([dss, "hil", "--elf", elf, "--board", board, "--seed", "2", "--frames", "36",
                    "--timeout-s", "60"], capture_output=True, text=True, timeout=120)
sys.stderr.write(p.stderr)
lines = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]
check(p.returncode == 0, "dss hil ran to the end (36 fixes) across the hang")
status = [(i, l) for i, l in enumerate(lines) if l["type"] == "status"]
resets = [k for k in range(1, len(status)) if status[k][1]["uptime_s"] < status[k - 1][1]["uptime_s"]]
check(len(resets) >= 1, f"the board was reset ({len(resets)} reset(s) seen in STATUS uptime)")
before, after = status[resets[0] - 1], status[resets[0]]
last_up = before[1]["uptime_s"]
# A hung or stopped loop sends nothing more; the safe state of a failed assert keeps sending
# STATUS until the watchdog (4 s, reset on its second expiry) resets the board 4-8 s later.
lo, hi = (7.0, 8.5) if fault != "assert" else (10.5, 16.5)
check(lo <= last_up <= hi, f"the last STATUS before the reset at uptime {last_up:.1f} s (fault at 8 s)")
check(not before[1]["default_calibration"], "the calibration was uploaded before the hang")
check(after[1]["settings_from_storage"] and not after[1]["default_calibration"],
      "after the reset the firmware loaded the uploaded calibration from its storage")
check(after[1]["settings_crc"] == before[1]["settings_crc"], "the same settings (CRC) as before the hang")
check(after[1]["commands_ok"] == 0, "no command was needed after the reset")
fixes_after = [l for l in lines[after[0]:] if l["type"] == "fix"]
valid_after = [f for f in fixes_after if f["valid"] and not f["default_calibration"]]
check(len(valid_after) >= 5 and all(f["within_3_sigma"] for f in valid_after),
      f"{len(valid_after)} valid fixes after the reset, each within 3 sigma_geo")
if fault == "assert":
    faults = [(i, l) for i, l in enumerate(lines) if l["type"] == "fault" and i < after[0]]
    check(len(faults) >= 1, f"{len(faults)} FAULT messages before the reset")
    a = faults[0][1]["assert"]
    check(a["file"] == "main_mcu.cpp" and a["value"] == 8 and a["line"] > 0,
          f"FAULT names the failed assert: {a['file']}:{a['line']} value {a['value']}")
    check(before[1]["faulted"] and before[1]["assert"]["line"] == a["line"],
          "the last STATUS before the reset is flagged faulted and latches the same line")
    fixes_faulted = [l for l in lines[faults[0][0]:after[0]] if l["type"] == "fix"]
    check(not fixes_faulted, f"{len(fixes_faulted)} fixes between the FAULT and the reset")
if fault == "stack":
    check("stack guard overwritten" in p.stdout + p.stderr, "the firmware reported the overwritten stack guard")
print(f"watchdog test ({fault}): passed")
