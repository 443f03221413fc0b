#!/usr/bin/python3
"""dss solve and dss calibrate under hostile input (docs/host-inputs.md): every configuration and
log field is checked against its range with the file, line and field named; bytes that are not
UTF-8 and numbers that overflow a double are per-line errors, never an abort; unknown keys inside
known objects are errors with a suggestion; duplicate keys are errors; times outside the span of
the leap-second table are refused with that reason.

usage: check_hostile_inputs.py DSS   (exits non-zero on any failed check)"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checklist import check, finish  # noqa: E402

DSS = sys.argv[1]
WORK = tempfile.mkdtemp(prefix="dss_hostile_")


def run(args, stdin=None):
    p = subprocess.run([DSS] + args, input=stdin, capture_output=True, timeout=120)
    return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")


def write(name, data):
    path = os.path.join(WORK, name)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    return path


def fixes(out):
    lines = []
    for l in out.splitlines():
        try:
            lines.append(json.loads(l))
        except ValueError:
            lines.append({"unparseable": l})
    return lines


# A good simulated log to corrupt line by line.
log = os.path.join(WORK, "good.jsonl")
rc, _, err = run(["simulate", "--log", log, "--truth", os.path.join(WORK, "truth.json"),
                  "--duration-s", "6", "--rate-hz", "1", "--orientations", "3"])
assert rc == 0, err
good = open(log, "rb").read().splitlines()
frame = json.loads(good[0])


def solve_lines(bad_line, config=None, extra=()):
    """Solves [good, bad, good]; returns (rc, fix lines, stderr)."""
    path = write("case.jsonl", good[0] + b"\n" + bad_line + b"\n" + good[1] + b"\n")
    args = ["solve", "--log", path] + list(extra)
    if config is not None:
        args += ["--config", write("case_cfg.json", config)]
    rc, out, err = run(args)
    return rc, fixes(out), err


def line_refused(name, bad_line, pattern):
    rc, f, err = solve_lines(bad_line)
    ok = (rc >= 0 and len(f) == 3 and f[0].get("valid") is True and f[2].get("valid") is True
          and f[1].get("valid") is False and pattern in f[1].get("error", "") and
          "line 2" in f[1].get("error", ""))
    check(name, ok, "rc=%d lines=%s stderr=%s" % (rc, f[1:2], err[-300:]))


def with_field(mutate):
    d = json.loads(good[0])
    mutate(d)
    return json.dumps(d).encode()


# Bytes and numbers the parser must survive.
line_refused("a byte that is not UTF-8 inside a string: that line refused, the others solved",
             good[0].replace(b'"t":"', b'"t":"\xff', 1), "UTF-8")
line_refused("a byte that is not UTF-8 outside any string", b'{"t": \xc3\x28}', "not valid JSON")
line_refused("a number that overflows a double (incl.x_deg 1e400)",
             good[0].replace(b'"x_deg":', b'"x_deg":1e400,"y":', 1), "overflow")
line_refused("an integer that overflows every integer type (orientation 1e30 digits)",
             good[0].replace(b'"orientation":', b'"orientation":' + b"9" * 30 + b',"o":', 1),
             "orientation")
line_refused("a duplicate key in a frame", good[0].replace(b'{"t":', b'{"t":"2021-06-01T04:00:00Z","t":', 1),
             "duplicate key \"t\"")
line_refused("nesting deeper than the limit", b"[" * 100000 + b"]" * 100000, "nested deeper")

# Star and inclinometer fields outside their physical range.
def set_star(key, value):
    return with_field(lambda d: d["stars"][1].__setitem__(key, value))


line_refused("stars[].ra = 1e6 deg", set_star("ra", 1e6), "stars[1].ra = 1000000 is outside [0, 360] deg")
line_refused("stars[].pmra = 1e12 mas/yr", set_star("pmra", 1e12), "stars[1].pmra")
line_refused("stars[].plx = 1e9 mas", set_star("plx", 1e9), "stars[1].plx")
line_refused("stars[].mag = -40", set_star("mag", -40), "stars[1].mag")
line_refused("incl.x_deg = 1e5", with_field(lambda d: d["incl"].__setitem__("x_deg", 1e5)), "incl.x_deg")
line_refused("a misspelt key inside a star record, with a suggestion", set_star("pmdecc", 1.0),
             'unknown key "pmdecc" in stars[1] (did you mean "pmdec"?)')
line_refused("a misspelt key inside incl", with_field(lambda d: d["incl"].__setitem__("tempc", 1.0)),
             '(did you mean "temp_c"?)')

# Times.
def at(t):
    return with_field(lambda d: d.__setitem__("t", t))


line_refused("a time centuries after the leap-second table", at("2400-01-01T00:00:00Z"),
             "leap-second table expires")
line_refused("a time before 1972 (no leap-second table)", at("1900-06-01T00:00:00Z"), "before 1972-01-01")
line_refused("23:59:60 on a day without a leap second says so", at("2021-06-01T23:59:60Z"),
             "2021-06-01 does not end with a leap second")
rc, f, err = solve_lines(at("2016-12-31T23:59:60.500Z"))
check("23:59:60 on a leap-second day (2016-12-31) is read", len(f) == 3 and "leap second" not in
      f[1].get("error", ""), str(f[1:2]))

# A top-level key the table does not know: a warning, the frame still solved.
rc, f, err = solve_lines(with_field(lambda d: d.__setitem__("exposure_ms", 50)))
check("an unknown top-level key in a frame is a warning, the frame is solved",
      len(f) == 3 and f[1].get("valid") is True and "exposure_ms" in err, err[-300:])

# Configuration fields.
def config_refused(name, text, pattern, rc_expected=1):
    rc, f, err = solve_lines(good[2], config=text)
    ok = rc == rc_expected and not any(x.get("valid") for x in f) and pattern in err
    check(name, ok, "rc=%d valid=%d stderr=%s" % (rc, sum(1 for x in f if x.get("valid")), err[-300:]))


config_refused("config deflection.xi_arcsec = 1e9 refused with file, line and field",
               '{\n "deflection": {\n  "xi_arcsec": 1e9}}',
               "case_cfg.json: config: line 3: deflection.xi_arcsec = 1000000000 is outside")
config_refused("config noise.sigma_star_arcsec = 1e300 refused", '{"noise": {"sigma_star_arcsec": 1e300}}',
               "noise.sigma_star_arcsec")
config_refused("config a number that overflows a double refused, no abort",
               '{"noise": {"sigma_star_arcsec": 1e999}}', "overflow")
config_refused("config a misspelt key inside calibration: error with a suggestion",
               '{"calibration": {"T_cal": 15}}', 'unknown key "T_cal" in calibration (did you mean "T_cal_c"?)')
config_refused("config a duplicate key", '{"calibration": {"dt_s": 0,\n "dt_s": 0.5}}',
               'line 2: duplicate key "dt_s" in calibration')
config_refused("config eop.dut1_s = 5 (IERS keeps |UT1-UTC| < 0.9 s)", '{"eop": {"dut1_s": 5}}', "eop.dut1_s")
config_refused("config atmosphere.rh = 7", '{"atmosphere": {"rh": 7}}', "atmosphere.rh")
config_refused("config bytes that are not UTF-8", b'{"body": "\xff"}'.decode("latin-1"), "config")
rc, f, err = solve_lines(good[2], config='{"generator": "dss calibrate", "body": "earth"}')
check("config an unknown top-level key: a warning, the run goes on",
      rc == 0 and len(f) == 3 and all(x.get("valid") for x in f) and 'unknown top-level key "generator"' in err,
      "rc=%d %s" % (rc, err[-300:]))
rc, f, err = run(["solve", "--log", WORK])
check("a directory given as --log is refused (not read as an empty log)",
      rc != 0 and "directory" in err and not f, "rc=%d %s" % (rc, err[-200:]))

finish()
