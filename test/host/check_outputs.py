#!/usr/bin/python3
"""The outputs of the dss tools (docs/host-inputs.md): every write checked (a full disk, /dev/full,
is a non-zero exit naming the path and strerror), no output over an input of the same run, files
replaced only when written whole, and one exit-code policy (0 success, 1 input rejected or no
result, 2 usage) for every subcommand.

usage: check_outputs.py DSS   (exits non-zero on any failed check)
DSS_SKIP_DEVICE_OUTPUTS=1 skips the cases that give /dev/full as an output FILE: a dss that
writes a temporary beside its output and renames it (as main did before these checks) would
replace the device node."""
import json
import os
import subprocess
import sys
import tempfile

DSS = sys.argv[1]
WORK = tempfile.mkdtemp(prefix="dss_outputs_")
SKIP_DEVICE = os.environ.get("DSS_SKIP_DEVICE_OUTPUTS") == "1"
failures = 0


def check(name, ok, detail=""):
    global failures
    print(("PASS " if ok else "FAIL ") + name + ("" if ok else "  -- " + detail))
    if not ok:
        failures += 1


def run(args, stdout=subprocess.PIPE):
    p = subprocess.run([DSS] + args, stdout=stdout, stderr=subprocess.PIPE, timeout=300)
    out = p.stdout.decode("utf-8", "replace") if p.stdout is not None else ""
    return p.returncode, out, p.stderr.decode("utf-8", "replace")


def path(name):
    return os.path.join(WORK, name)


def write(name, text):
    with open(path(name), "w") as f:
        f.write(text)
    return path(name)


LAT, LON, H = 43.7735, -79.5019, 200.0
log = path("good.jsonl")
rc, _, err = run(["simulate", "--log", log, "--truth", path("truth.json"), "--duration-s", "8",
                  "--rate-hz", "1", "--orientations", "4"])
assert rc == 0, err
good = open(log).read().splitlines()
cfg = write("cfg.json", "{}")

# Full disk: stdout.
def full_stdout(name, args):
    with open("/dev/full", "w") as full:
        rc, _, err = run(args, stdout=full)
    check(name, rc == 1 and "No space left on device" in err and "stdout" in err,
          "rc=%d stderr=%s" % (rc, err[-300:]))


full_stdout("dss solve > /dev/full: exit 1, says so", ["solve", "--log", log])
full_stdout("dss demo > /dev/full: exit 1, says so", ["demo", "--frames", "3"])
camp = path("camp.jsonl")
rc, _, err = run(["simulate", "--log", camp, "--truth", path("camp_truth.json"), "--plan", "strapdown",
                  "--duration-s", "120", "--rate-hz", "0.5", "--lat-deg", str(LAT), "--lon-deg", str(LON),
                  "--h-m", str(H)])
assert rc == 0, err
site = "%s,%s,%s" % (LAT, LON, H)
full_stdout("dss calibrate > /dev/full: exit 1, says so",
            ["calibrate", "--config", cfg, "--log", camp, "--site", site,
             "--report", path("rep.txt")])

# Full disk: files.
if not SKIP_DEVICE:
    rc, _, err = run(["simulate", "--log", "/dev/full", "--truth", path("t2.json"), "--duration-s", "4", "--orientations", "2"])
    check("dss simulate --log /dev/full: exit 1 naming the path and strerror",
          rc == 1 and "/dev/full" in err and "No space left on device" in err and "written" not in err,
          "rc=%d %s" % (rc, err[-300:]))
    check("dss simulate --log /dev/full leaves /dev/full a device",
          os.path.exists("/dev/full") and not os.path.isfile("/dev/full"))
    rc, _, err = run(["record-frame", "/dev/full"])
    check("dss record-frame /dev/full: exit 1 naming the path and strerror",
          rc == 1 and "No space left on device" in err, "rc=%d %s" % (rc, err[-300:]))
    rc, _, err = run(["calibrate", "--config", cfg, "--log", camp, "--site", site,
                      "--report", "/dev/full"], stdout=subprocess.DEVNULL)
    check("dss calibrate --report /dev/full: exit 1 naming the path",
          rc == 1 and "/dev/full" in err and "No space left on device" in err, "rc=%d %s" % (rc, err[-300:]))

# An output over an input of the same run.
same = path("same.jsonl")
rc, _, err = run(["simulate", "--log", same, "--truth", same, "--duration-s", "4", "--orientations", "2"])
check("simulate --log X --truth X refused (exit 2), X not written",
      rc == 2 and "same file" in err and not os.path.exists(same), "rc=%d %s" % (rc, err[-200:]))
rc, _, err = run(["simulate", "--log", cfg, "--truth", path("t3.json"), "--config", cfg, "--duration-s", "4",
                  "--orientations", "2"])
check("simulate --log over its own --config refused, the config kept",
      rc == 2 and "also an input" in err and open(cfg).read() == "{}", "rc=%d %s" % (rc, err[-200:]))
rc, _, err = run(["calibrate", "--config", cfg, "--log", camp, "--site", site, "--report",
                  os.path.join(WORK, ".", "camp.jsonl")])
check("calibrate --report over its own --log refused, the log kept",
      rc == 2 and "also an input" in err and len(open(camp).read().splitlines()) > 10, "rc=%d %s" % (rc, err[-200:]))

# A failed run leaves an existing output as it was (temporary + rename).
keep = write("keep.jsonl", "keep\n")
rc, _, err = run(["simulate", "--log", keep, "--truth", path("no/such/dir/t.json"), "--duration-s", "4",
                  "--orientations", "2"])
check("simulate that cannot write its truth leaves the existing log untouched, exit 1 with strerror",
      rc == 1 and open(keep).read() == "keep\n" and "No such file or directory" in err,
      "rc=%d %s" % (rc, err[-200:]))
check("no temporary is left behind", not [f for f in os.listdir(WORK) if ".tmp" in f], str(os.listdir(WORK)))

# Exit codes of dss solve.
def solve_text(text, extra=()):
    p = write("s.jsonl", text)
    rc, out, err = run(["solve", "--log", p] + list(extra))
    return rc, [json.loads(l) for l in out.splitlines()], err


rc, f, err = solve_text("\n".join(good) + "\n")
check("solve: every line good -> exit 0", rc == 0 and all(x["valid"] for x in f), "rc=%d" % rc)
rc, f, err = solve_text("not json\n{\"t\": 1}\n")
check("solve: every line malformed -> exit 1", rc == 1 and len(f) == 2, "rc=%d %s" % (rc, err[-200:]))
rc, f, err = solve_text(good[0] + "\nnot json\n" + good[1] + "\n")
check("solve: some lines rejected -> exit 1, the good lines still solved",
      rc == 1 and [x["valid"] for x in f] == [True, False, True], "rc=%d %s" % (rc, f))
rc, f, err = solve_text("")
check("solve: an empty log -> exit 1 (no result)", rc == 1 and "no frames" in err, "rc=%d %s" % (rc, err[-200:]))
rc, f, err = solve_text(good[0] + "\nnot json\n" + good[1] + "\n", ["--strict"])
check("solve --strict stops at the first bad line (exit 1, nothing after it)",
      rc == 1 and [x["valid"] for x in f] == [True, False] and "line 2" in err, "rc=%d %s" % (rc, f))

# Usage errors are 2 for every subcommand.
for cmd in ["solve", "simulate", "calibrate", "decode", "demo", "montecarlo", "record-frame",
            "upload-calibration", "probe", "hil"]:
    rc, _, err = run([cmd, "--no-such-option"])
    check("dss %s --no-such-option -> exit 2" % cmd, rc == 2, "rc=%d %s" % (rc, err[-120:]))
rc, out, _ = run(["--help"])
check("dss --help states the exit-code policy", rc == 0 and "exit status" in out and "2  usage" in out, out[-300:])
rc, out, _ = run(["solve", "--help"])
check("dss solve --help states its exit status", rc == 0 and "Exit status" in out, out[-300:])

print("%d failed" % failures)
sys.exit(1 if failures else 0)
