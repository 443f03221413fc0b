#!/usr/bin/python3
"""QEMU runs of `dss hil` on QEMU's virtual clock (docs/hil.md, "QEMU time").

  qemu_clock_test.py DSS load     two runs of one seed, the second beside a spinning process
                                  per core: the same validity, star count and flags per fix
  qemu_clock_test.py DSS replay   a run recorded with --qemu-record and replayed with
                                  --qemu-replay: the same bytes on the fix link
"""
import json
import os
import subprocess
import sys
import tempfile

from dss_frames import MSG_FIX, Receiver


def check(cond, what):
    if not cond:
        print(f"FAIL: {what}")
        sys.exit(1)
    print(f"ok: {what}")


def hil(dss, frames, *extra, timeout=120):
    p = subprocess.run([dss, "hil", "--frames", str(frames), "--seed", "4", "--json", "--quiet-status", *extra],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    check(p.returncode == 0, f"dss hil {' '.join(extra)} ran to the end")
    check("QEMU (icount" in p.stderr, "QEMU ran on its instruction count")
    fixes = [json.loads(line) for line in p.stdout.splitlines() if '"type":"fix"' in line]
    return [(f["valid"], f["n_stars"], f["flags"]) for f in fixes]


def busy_processes():
    spin = "import time\nt = time.time() + 120\nwhile time.time() < t: pass\n"
    return [subprocess.Popen([sys.executable, "-c", spin]) for _ in range(os.cpu_count() or 2)]


def load(dss):
    frames = 6
    quiet = hil(dss, frames)
    check(len(quiet) == frames and all(v for v, _, _ in quiet), f"{frames} valid fixes: {quiet}")
    hogs = busy_processes()
    try:
        loaded = hil(dss, frames)
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    check(loaded == quiet, f"beside a spinning process per core, the same (valid, stars, flags) per fix: {loaded}")
    print("qemu clock (load): passed")


def replay(dss):
    with tempfile.TemporaryDirectory() as d:
        log, rec, rep = (os.path.join(d, n) for n in ("run.rr", "record.raw", "replay.raw"))
        hil(dss, 1, "--qemu-record", log, "--raw", rec, timeout=180)
        hil(dss, 1, "--qemu-replay", log, "--raw", rep, timeout=180)
        a, b = open(rec, "rb").read(), open(rep, "rb").read()
        # Both runs stop after their first fix; QEMU may have sent a few bytes more by then.
        n = min(len(a), len(b))
        fixes = [m for m, _, _ in Receiver().feed(a[:n]) if m == MSG_FIX]
        check(len(fixes) == 1, f"the common {n} bytes hold the fix")
        check(a[:n] == b[:n], f"the replayed fix link equals the recorded one ({n} of {len(a)} and {len(b)} bytes)")
    print("qemu clock (replay): passed")


if __name__ == "__main__":
    {"load": load, "replay": replay}[sys.argv[2]](sys.argv[1])
