#!/usr/bin/python3
"""The firmware's NMEA 0183 output against a real gpsd (docs/nmea.md).

  gpsd_test.py DSS [--host]

Runs `dss hil` (the firmware in QEMU, or the host build with --host) with --nmea and --raw, then
replays the NMEA capture into gpsd through `gpsfake -1 -p` on a free port (its own gpsd, never a
system one) and matches gpsd's TPV and GST records to the FIX frames of the fix link (decoded
by `dss decode`) by time:
  - every TPV at the time of a fix that reports a position lies within 0.5 m of the FIX;
  - TPVs at the time of a fix that reports none carry no position;
  - every GST's lat/lon sigma is within 2 % of sqrt(cov_nn) / sqrt(cov_ee), its ellipse has
    the covariance's trace;
  - gpsd's eph is 2 sigma_geo within 2 % (the HDOP rule);
  - `dss decode --nmea` of the fix link gives the very sentences the firmware sent.
"""
import json
import math
import os
import socket
import subprocess
import sys
import tempfile

WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563


def check(cond, what):
    if not cond:
        print(f"FAIL: {what}")
        sys.exit(1)
    print(f"ok: {what}")


def utc_us(iso):
    """'2021-06-01T04:12:00.250Z' (any number of decimals) to integer microseconds since 1970."""
    date, time = iso.rstrip("Z").split("T")
    y, mo, d = (int(x) for x in date.split("-"))
    hh, mm, ss = time.split(":")
    sec, _, frac = ss.partition(".")
    # days from civil (proleptic Gregorian)
    y2 = y - (mo <= 2)
    era = y2 // 400
    yoe = y2 - era * 400
    doy = (153 * (mo + (-3 if mo > 2 else 9)) + 2) // 5 + d - 1
    doe = yoe * 365 + yoe // 4 - yoe // 100 + doy
    days = era * 146097 + doe - 719468
    us = int((frac + "000000")[:6]) if frac else 0
    return ((days * 24 + int(hh)) * 60 + int(mm)) * 60 * 1000000 + int(sec) * 1000000 + us


def ground_distance_m(lat1, lon1, lat2, lon2):
    """North/east offset on the WGS 84 ellipsoid (small distances), metres."""
    phi = math.radians(lat1)
    e2 = WGS84_F * (2 - WGS84_F)
    w = math.sqrt(1 - e2 * math.sin(phi) ** 2)
    m = WGS84_A * (1 - e2) / w ** 3
    n = WGS84_A / w
    dlon = (lon2 - lon1 + 540.0) % 360.0 - 180.0
    return math.hypot(math.radians(lat2 - lat1) * m, math.radians(dlon) * n * math.cos(phi))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def reports_position(fix):
    return fix["valid"] and not fix.get("stale") and not fix.get("moving")


def run_gpsfake(capture):
    env = dict(os.environ, PATH="/usr/sbin:/usr/bin:/sbin:/bin:" + os.environ.get("PATH", ""))
    for attempt in range(3):  # a port taken between the probe and gpsd's bind: try another
        port = free_port()
        p = subprocess.run(["gpsfake", "-1", "-p", "-q", "-c", "0.02", "-P", str(port), capture],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=600, env=env)
        records = []
        for line in p.stdout.splitlines():
            if line.startswith("{"):
                records.append(json.loads(line))
        if any(r["class"] == "TPV" for r in records):
            return records
        sys.stderr.write(p.stderr)
    return []


def main():
    with tempfile.TemporaryDirectory(prefix="dss-nmea-") as work:
        run_in(work, sys.argv[1], "--host" in sys.argv[2:])


def run_in(work, dss, host):
    frames = 24 if host else 40
    cap, raw = os.path.join(work, "cap.nmea"), os.path.join(work, "link.bin")
    args = [dss, "hil", "--frames", str(frames), "--seed", "11", "--quiet-status",
            "--nmea", cap, "--raw", raw] + (["--host"] if host else [])
    p = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=400)
    sys.stderr.write(p.stderr)
    check(p.returncode == 0, "dss hil ran to the end with --nmea")

    d = subprocess.run([dss, "decode", "--fixes-only", raw], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, check=True)
    fixes = [json.loads(l) for l in d.stdout.splitlines() if l.strip()]
    by_time = {utc_us(f["t"]): f for f in fixes if "t" in f}
    check(len(by_time) >= frames - 1, f"{len(by_time)} FIX frames with a time on the fix link")

    with open(cap, "rb") as f:
        sentences = f.read().decode("ascii").splitlines(keepends=True)
    if sentences and not sentences[-1].endswith("\r\n"):
        sentences.pop()  # cut by the end of the run
    check(len(sentences) >= 4 * (frames // 2), f"{len(sentences)} NMEA sentences captured")
    bridge = subprocess.run([dss, "decode", "--nmea", raw], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, check=True).stdout.decode("ascii")
    bridged = bridge.splitlines(keepends=True)
    # The firmware's output starts with the first fix after SET_NMEA and may lack the sentences
    # of the last fix (the run stops): a contiguous run of the bridge's sentences.
    start = bridged.index(sentences[0]) if sentences[0] in bridged else -1
    check(start >= 0 and bridged[start:start + len(sentences)] == sentences,
          f"dss decode --nmea gives the firmware's {len(sentences)} sentences byte for byte")

    records = run_gpsfake(cap)
    tpv = [r for r in records if r["class"] == "TPV" and "time" in r]
    gst = [r for r in records if r["class"] == "GST" and "time" in r]

    def fix_at(iso):
        t = utc_us(iso)
        best = min(by_time, key=lambda k: abs(k - t))
        return by_time[best] if abs(best - t) <= 5000 else None  # NMEA carries centiseconds

    with_pos = [r for r in tpv if "lat" in r]
    matched = [(r, fix_at(r["time"])) for r in with_pos]
    check(all(f is not None and reports_position(f) for _, f in matched),
          f"each of gpsd's {len(with_pos)} TPV positions has the time of a FIX that reports a position")
    seen = {f["t"] for _, f in matched}
    check(len(seen) >= frames // 2, f"{len(seen)} distinct fixes reached gpsd as positions")
    worst = max(ground_distance_m(f["lat_deg"], f["lon_deg"], r["lat"], r["lon"]) for r, f in matched)
    check(worst <= 0.5, f"every TPV within 0.5 m of its FIX (worst {worst * 1000:.2f} mm)")
    no_pos = [r for r in tpv if (f := fix_at(r["time"])) is not None and not reports_position(f)]
    check(all("lat" not in r for r in no_pos), f"{len(no_pos)} TPVs of fixes without a position carry none")

    eph = [(r["eph"], fix_at(r["time"])) for r in with_pos if "eph" in r]
    check(eph and all(abs(e - 2 * f["sigma_geo_m"]) <= 0.02 * 2 * f["sigma_geo_m"] for e, f in eph),
          f"{len(eph)} TPV eph = 2 sigma_geo within 2 % (HDOP = sigma_geo / 9.5 m, gpsd's 19 m UERE)")

    gst_pos = [r for r in gst if "lat" in r]
    check(len(gst_pos) >= frames // 2, f"gpsd reported {len(gst_pos)} GST records with sigmas")
    worst = 0.0
    for r in gst_pos:
        f = fix_at(r["time"])
        if f is None or not reports_position(f):
            check(False, f"GST {r['time']} has the time of a FIX that reports a position")
        c = f["cov_north_east_m2"]
        s_lat, s_lon = math.sqrt(c[0][0]), math.sqrt(c[1][1])
        worst = max(worst, abs(r["lat"] / s_lat - 1), abs(r["lon"] / s_lon - 1),
                    abs((r["major"] ** 2 + r["minor"] ** 2) / (c[0][0] + c[1][1]) - 1))
    check(worst <= 0.02, f"every GST sigma lat/lon (and ellipse trace) within 2 % of the FIX covariance "
                         f"(worst {worst * 100:.3f} %)")
    print(f"nmea {'host' if host else 'qemu'}: passed")


if __name__ == "__main__":
    main()
