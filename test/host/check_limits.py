#!/usr/bin/python3
"""Limits of the dss tools (docs/host-inputs.md): a log line longer than the limit is refused
without being held whole (a 50 MB line of '[' ran out of a 1 GB address space before), runs of
simulate/montecarlo whose estimated work is above the limit are refused with the estimate
printed unless --force, long runs show a progress bar with an ETA, and a Monte Carlo whose sky
cannot give a fix fails instead of writing tables of zeros.

usage: check_limits.py DSS   (exits non-zero on any failed check)"""
import os
import resource
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checklist import check, finish  # noqa: E402
import time

DSS = sys.argv[1]
WORK = tempfile.mkdtemp(prefix="dss_limits_")


def limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))


def run(args, timeout=120, **kw):
    t0 = time.monotonic()
    try:
        p = subprocess.run([DSS] + args, capture_output=True, timeout=timeout, **kw)
    except subprocess.TimeoutExpired:
        return -1, "", "timed out after %d s" % timeout, time.monotonic() - t0
    return (p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace"),
            time.monotonic() - t0)


good = os.path.join(WORK, "good.jsonl")
rc, _, err, _ = run(["simulate", "--log", good, "--truth", os.path.join(WORK, "t.json"),
                     "--duration-s", "4", "--rate-hz", "1", "--orientations", "2"])
assert rc == 0, err
first = open(good).read().splitlines()[0]
huge = os.path.join(WORK, "huge.jsonl")
with open(huge, "w") as f:
    f.write(first + "\n" + "[" * (50 << 20) + "\n" + first + "\n")
rc, out, err, secs = run(["solve", "--log", huge], preexec_fn=limit_memory)
check("a 50 MB line of '[' in 1 GB of address space: that line refused, the others solved, exit 1",
      rc == 1 and out.count('"valid":true') == 2 and "longer than 1048576 bytes" in err,
      "rc=%d %.1f s stderr=%s" % (rc, secs, err[-300:]))

rc, out, err, secs = run(["simulate", "--log", os.path.join(WORK, "big.jsonl"), "--truth",
                          os.path.join(WORK, "big.json"), "--duration-s", "1e7", "--rate-hz", "1000"], timeout=30)
check("simulate 1e7 s at 1000 Hz (inside --help ranges) refused at once with the estimate, exit 2",
      rc == 2 and "estimate: 1e+10 frames" in err and "--force" in err and secs < 10 and
      not os.path.exists(os.path.join(WORK, "big.jsonl")), "rc=%d %.1f s %s" % (rc, secs, err[-300:]))
rc, out, err, secs = run(["montecarlo", "--figure", "10", "--grid", "1000", "--trials", "1000000",
                          "--out", os.path.join(WORK, "mc_big")], timeout=30)
check("montecarlo fig 10 --grid 1000 --trials 1e6 refused at once with the estimate, exit 2",
      rc == 2 and "estimate: 2e+12 solves" in err and secs < 10, "rc=%d %.1f s %s" % (rc, secs, err[-300:]))
rc, out, err, secs = run(["montecarlo", "--figure", "7", "--quick", "--mag-limit", "2", "--out",
                          os.path.join(WORK, "mc_dark")])
check("montecarlo --mag-limit 2 (no image has 3 stars): exit 1, says why, writes no table",
      rc == 1 and "no image gave a fix" in err and not os.path.exists(os.path.join(WORK, "mc_dark", "fig7.csv")),
      "rc=%d %s" % (rc, err[-300:]))
rc, out, err, secs = run(["montecarlo", "--figure", "7", "--steps", "50", "--images", "40000",
                          "--threads", "1", "--out", os.path.join(WORK, "mc_slow")], timeout=300)
check("a montecarlo run of more than a second shows a progress bar with an ETA",
      rc == 0 and "ETA" in err and "100%" in err, "rc=%d %.1f s %s" % (rc, secs, err[-300:]))

finish()
