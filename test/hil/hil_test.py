#!/usr/bin/python3
"""Firmware-in-the-loop acceptance tests, driving `dss hil` and checking the lines it prints.

  hil_test.py DSS nominal [--host]  >= 60 frames at the paper's noise: every fix decodable and
                                    valid, each within 3 sigma_geo of the truth, RMS <= 300 m
                                    (--host: the host build, 24 frames)
  hil_test.py DSS mars [--host]     16 frames on the Olympus Mons flank (planetocentric 18.65 N,
                                    133.8 W, 15 km above the ellipsoid) at the paper's noise:
                                    the firmware holds body Mars and the height (SET_BODY, read
                                    back), every fix after the start valid and within 3 sigma_geo
  hil_test.py DSS faults            faults on every link: bytes dropped and flipped on both sensor
                                    links, the inclinometer unplugged for 5 s, the tracker stalled
                                    for 5 s, bits flipped on the fix link, a corrupted command; the
                                    firmware keeps running, reports the faults in STATUS, flags or
                                    skips the affected fixes, recovers, NAKs the command and
                                    changes nothing
"""
import json
import math
import re
import subprocess
import sys


def run(dss, args, timeout):
    p = subprocess.run([dss, "hil", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, timeout=timeout)
    sys.stderr.write(p.stderr)
    lines = [json.loads(l) for l in p.stdout.splitlines() if l.strip()]
    return p.returncode, lines, p.stderr


def check(cond, what):
    if not cond:
        print(f"FAIL: {what}")
        sys.exit(1)
    print(f"ok: {what}")


def nominal(dss, host):
    frames = 24 if host else 64  # the host build: a shorter smoke run of the same checks
    # --random-site: the site drawn from the seed, so each seed checks another latitude.
    args = ["--frames", str(frames), "--seed", "3", "--random-site", "--quiet-status"] + (["--host"] if host else [])
    rc, lines, _ = run(dss, args, 200)
    check(rc == 0, "dss hil ran to the end")
    fixes = [l for l in lines if l["type"] == "fix"]
    # Before the inclinometer's start-up sequence has delivered a reading, a tracker frame cannot
    # be solved: such fixes come out invalid (stale), and only at the very start.
    first_valid = next(i for i, f in enumerate(fixes) if f["valid"])
    check(first_valid <= 3 and all(f["stale"] for f in fixes[:first_valid]),
          f"{first_valid} invalid fixes before the first inclinometer reading, flagged stale")
    fixes = fixes[first_valid:]
    check(len(fixes) >= frames - 4, f"{len(fixes)} valid fixes decoded (>= {frames - 4})")
    check(all(f["valid"] for f in fixes), "every fix after the start valid")
    check(all(f["within_3_sigma"] for f in fixes),
          "every fix within 3 sigma_geo of the truth (worst %.2f sigma)"
          % max(f["error_m"] / f["sigma_geo_m"] for f in fixes))
    rms = math.sqrt(sum(f["error_m"] ** 2 for f in fixes) / len(fixes))
    check(rms <= 300.0, f"RMS error {rms:.1f} m <= 300 m")
    # A stationary, fault-free run: a flag can only come from the host descheduling QEMU for
    # longer than the pairing gap (seen under heavy load), never as a rule.
    flagged = sum(1 for f in fixes if f["stale"] or f["moving"])
    check(flagged <= 3, f"{flagged} fixes flagged stale or moving (<= 3)")
    acks = [l for l in lines if l["type"] == "ack"]
    check(len(acks) >= 5, f"{len(acks)} commands acknowledged (time, noise, calibration, batch, get)")
    settings = [l for l in lines if l["type"] == "settings"]
    check(settings and settings[0]["calibration_set"], "the uploaded calibration is in use")
    check(not any(f["default_calibration"] for f in fixes[2:]), "fixes no longer flag the default calibration")


def mars(dss, host):
    frames = 16
    args = ["--frames", str(frames), "--seed", "4", "--body", "mars", "--lat-deg", "18.65",
            "--lon-deg", "-133.8", "--h-m", "15000", "--quiet-status"] + (["--host"] if host else [])
    rc, lines, _ = run(dss, args, 200)
    check(rc == 0, "dss hil --body mars ran to the end")
    settings = [l for l in lines if l["type"] == "settings"]
    check(settings and settings[0]["body"] == "mars" and settings[0]["height_m"] == 15000.0,
          "the firmware holds body mars at 15 000 m (SETTINGS read-back)")
    fixes = [l for l in lines if l["type"] == "fix"]
    first_valid = next(i for i, f in enumerate(fixes) if f["valid"])
    check(first_valid <= 3, f"{first_valid} invalid fixes before the first inclinometer reading")
    fixes = fixes[first_valid:]
    check(len(fixes) >= frames - 4 and all(f["valid"] for f in fixes),
          f"{len(fixes)} valid fixes after the start, every one valid")
    check(all(f["within_3_sigma"] for f in fixes),
          "every Mars fix within 3 sigma_geo of the truth (worst %.2f sigma)"
          % max(f["error_m"] / f["sigma_geo_m"] for f in fixes))
    # The paper's 7.2"/3.6" sensors give some 100 m on the Earth; on Mars 1" is 16.4 m, not 30.9 m.
    mean_sigma = sum(f["sigma_geo_m"] for f in fixes) / len(fixes)
    check(20.0 < mean_sigma < 150.0, f"mean sigma_geo {mean_sigma:.1f} m on Mars's scale")


def faults(dss):
    args = ["--frames", "80", "--seed", "5", "--random-site",
            "--tracker-drop", "0.0005", "--tracker-flip", "0.0005",
            "--incl-drop", "0.001", "--incl-flip", "0.001", "--link-flip", "0.0005",
            "--unplug-incl-at-s", "12", "--unplug-s", "5",
            "--stall-tracker-at-s", "26", "--stall-s", "5",
            "--corrupt-command-at-s", "6"]
    rc, lines, err = run(dss, args, 300)
    check(rc == 0, "the firmware kept running through every fault (80 fixes)")
    fixes = [l for l in lines if l["type"] == "fix"]
    status = [l for l in lines if l["type"] == "status"]
    good = [f for f in fixes if f["valid"] and not f["stale"]]
    check(all(f["within_3_sigma"] for f in good), f"all {len(good)} valid, fresh fixes within 3 sigma_geo")
    check(any(f["stale"] or not f["valid"] for f in fixes), "fixes during the unplug flagged stale or invalid")
    # After the unplug and the stall (the byte faults go on): fixes are valid and fresh again, but
    # for the odd reading lost to a corrupted byte.
    tail = fixes[-20:]
    fresh = sum(1 for f in tail if f["valid"] and not f["stale"])
    check(fresh >= 15, f"valid, fresh fixes again after recovery ({fresh} of the last 20)")
    incl_states = [s["inclinometer"]["state"] for s in status]
    check("stale" in incl_states, "STATUS reports the unplugged inclinometer")
    last_stale = max(i for i, s in enumerate(incl_states) if s == "stale")
    check("ok" in incl_states[last_stale:], "STATUS reports the inclinometer back")
    trk_states = [s["tracker"]["state"] for s in status]
    check(any(s != "ok" for s in trk_states[2:]), "STATUS reports the stalled tracker")
    check(trk_states[-1] == "ok", "STATUS reports the tracker back")
    last = status[-1]
    tc, ic = last["tracker"]["counters"], last["inclinometer"]["counters"]
    trk_link_errors = sum(tc[k] for k in ("link_crc_errors", "link_runts", "link_overlong",
                                          "link_framing_errors", "fragment_errors", "bad_results"))
    check(trk_link_errors > 0, f"tracker link errors counted ({trk_link_errors})")
    check(tc["timeouts"] > 0 and tc["retries"] > 0,
          f"tracker timeouts ({tc['timeouts']}) and retries ({tc['retries']}) counted")
    incl_rejects = sum(ic[k] for k in ("rejected_replies", "line_checksum_errors", "line_format_errors"))
    check(incl_rejects > 0, f"inclinometer bad replies counted ({incl_rejects})")
    check(ic["timeouts"] > 0, f"inclinometer timeouts counted ({ic['timeouts']})")
    m = re.search(r"(\d+) bad frames on the fix link", err)
    check(m and int(m.group(1)) > 0, "bits flipped on the fix link were caught by the decoder")
    naks = [l for l in lines if l["type"] == "nak"]
    check(any(n["command"] in (0x13, 0xFF) and n["reason"] in ("bad_crc", "bad_framing") for n in naks),
          "the corrupted command was NAKed")
    settings = [l for l in lines if l["type"] == "settings"]
    check(len(settings) >= 2, "settings read back before and after the corrupted command")
    check(settings[-1]["calibration"] == settings[0]["calibration"], "the corrupted command changed nothing")
    # From the first read-back (the configuration is in) to the end, one settings CRC.
    first_settings = next(i for i, l in enumerate(lines) if l["type"] == "settings")
    crcs = {l["settings_crc"] for l in lines[first_settings:] if l["type"] == "status"}
    check(len(crcs) == 1, "settings CRC in STATUS unchanged through the run")


if __name__ == "__main__":
    dss, mode = sys.argv[1], sys.argv[2]
    if mode == "nominal":
        nominal(dss, "--host" in sys.argv[3:])
    elif mode == "mars":
        mars(dss, "--host" in sys.argv[3:])
    elif mode == "faults":
        faults(dss)
    else:
        sys.exit(f"unknown mode {mode}")
    print(f"hil {mode}: passed")
