#!/usr/bin/python3
"""Calibration results that cannot be trusted say so (docs/host-inputs.md): a parameter the data
cannot observe is held at its configured value and listed in "held" (a strapdown plan tilted
along the sensor axes cannot see r_x2: it ended on its 0.05 bound before); a parameter still on
a bound makes "usable": false and exit 1 unless --allow-partial; upload-calibration refuses such
a result before it opens the link.

usage: check_calibration_trust.py DSS   (exits non-zero on any failed check)"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checklist import check, finish  # noqa: E402

DSS = sys.argv[1]
WORK = tempfile.mkdtemp(prefix="dss_caltrust_")


def run(args):
    p = subprocess.run([DSS] + args, capture_output=True, timeout=300)
    return p.returncode, p.stdout.decode(), p.stderr.decode()


def path(n):
    return os.path.join(WORK, n)


site = "43.7735,-79.5019,200"
rc, _, err = run(["simulate", "--log", path("sd.jsonl"), "--truth", path("sd.json"), "--plan", "strapdown",
                  "--duration-s", "600", "--rate-hz", "0.5", "--random-calibration"])
assert rc == 0, err
with open(path("cfg.json"), "w") as f:
    f.write("{}")
truth = json.load(open(path("sd.json")))["calibration"]
rc, out, err = run(["calibrate", "--config", path("cfg.json"), "--log", path("sd.jsonl"), "--site", site])
res = json.loads(out) if out.strip() else {}
r_x2 = res.get("calibration", {}).get("r_x", [None, None])[1]
check("strapdown: the unobservable r_x2 is held at the configured 0 and reported as held",
      rc == 0 and "r_x2" in res.get("held", []) and r_x2 == 0.0 and res.get("usable") is True,
      "rc=%d r_x2=%s (truth %g) held=%s" % (rc, r_x2, truth["r_x"][1], res.get("held")))
check("strapdown: the observable r_x1 still fitted to its truth (within 2e-5 rad)",
      abs(res.get("calibration", {}).get("r_x", [9])[0] - truth["r_x"][0]) < 2e-5, str(res.get("calibration")))

lines = open(path("sd.jsonl")).read().splitlines()
with open(path("two.jsonl"), "w") as f:
    f.write("\n".join(lines[:2]) + "\n")
rc, out, err = run(["calibrate", "--config", path("cfg.json"), "--log", path("two.jsonl"), "--site", site])
res = json.loads(out) if out.strip() else {}
check("two frames: a parameter on its bound -> \"usable\": false, exit 1",
      rc == 1 and res.get("usable") is False and res.get("at_bound"), "rc=%d %s" % (rc, err[-300:]))
with open(path("unusable.json"), "w") as f:
    f.write(out)
rc2, _, _ = run(["calibrate", "--config", path("cfg.json"), "--log", path("two.jsonl"), "--site", site,
                 "--allow-partial"])
check("two frames with --allow-partial: exit 0", rc2 == 0, "rc=%d" % rc2)
rc, _, err = run(["upload-calibration", path("unusable.json"), "--port", "tcp:127.0.0.1:9"])
check("upload-calibration refuses an unusable result, naming why, before opening the link",
      rc == 1 and "unusable" in err and "tcp" not in err.lower().split("unusable")[0][-40:], "rc=%d %s" % (rc, err[-300:]))

finish()
