#!/usr/bin/python3
"""What `dss hil` and `dss decode` print: the live table on a terminal, JSON lines through a pipe.

  live_output_test.py DSS hil      dss hil --host under a pseudo-terminal (TERM=xterm: header, one
                                   row per fix, the status line rewritten in place, the summary;
                                   TERM=dumb: the same without an escape sequence), --json on the
                                   terminal and the piped run give JSON lines only
  live_output_test.py DSS follow   dss decode -f on a file that grows while it reads (table on a
                                   terminal) and on a FIFO whose writer goes and comes back (JSON
                                   through a pipe): every fix shows up, SIGINT ends it cleanly
"""
import fcntl
import json
import os
import pty
import re
import select
import signal
import struct
import subprocess
import sys
import tempfile
import termios
import time

ROW = re.compile(r"^\s*(\d+)\s+\d\d:\d\d:\d\d\.\d{3}\s+(-|-?\d+\.\d{6})\s+(-|-?\d+\.\d{6})\s")
ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


def check(cond, what):
    if not cond:
        print(f"FAIL: {what}")
        sys.exit(1)
    print(f"ok: {what}")


class PtyRun:
    """A command with its stdout on a pseudo-terminal (stderr on a pipe of its own)."""

    def __init__(self, args, term, cols=0):
        self.master, slave = pty.openpty()
        if cols:
            fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 50, cols, 0, 0))
        env = dict(os.environ, TERM=term)
        # A process group of its own, as a shell's foreground job: Ctrl-C goes to the whole group.
        self.p = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=slave, stderr=subprocess.PIPE,
                                  env=env, start_new_session=True)
        os.close(slave)
        self.out = b""

    def read_until(self, predicate, timeout):
        end = time.time() + timeout
        while time.time() < end and not predicate(self.text()):
            r, _, _ = select.select([self.master], [], [], 0.2)
            if r:
                try:
                    chunk = os.read(self.master, 65536)
                except OSError:  # EIO: the other side closed
                    break
                if not chunk:
                    break
                self.out += chunk
        return predicate(self.text())

    def finish(self, timeout):
        self.read_until(lambda _: False if self.p.poll() is None else True, timeout)
        self.read_until(lambda _: False, 0.5)  # what is left after the exit
        rc = self.p.wait(timeout=10)
        err = self.p.stderr.read().decode()
        os.close(self.master)
        return rc, err

    def text(self):
        return self.out.decode(errors="replace")


def rows_of(text):
    plain = ANSI.sub("", text).replace("\r", "\n")
    return [m for m in (ROW.match(l) for l in plain.splitlines()) if m]


def hil(dss):
    args = [dss, "hil", "--host", "--frames", "8", "--seed", "3"]
    run = PtyRun(args, "xterm", cols=100)
    rc, err = run.finish(120)
    out = run.text()
    sys.stderr.write(err)
    check(rc == 0, "dss hil ran to the end on a terminal")
    plain = ANSI.sub("", out)
    check(re.search(r"#\s+time UTC\s+lat deg\s+lon deg\s+sigma m\s+error m\s+err/sig\s+3sig\s+stars\s+"
                    r"tracker\s+incl\s+flags", plain) is not None, "the table header")
    rows = rows_of(out)
    check([int(r.group(1)) for r in rows] == list(range(1, 9)), f"one row per fix, numbered 1..8 ({len(rows)} rows)")
    check(any(r.group(2) != "-" for r in rows), "rows with a position")
    check("\x1b[7mstatus: up " in out and "\r\x1b[K" in out, "the status line, erased and redrawn in place")
    drawn = re.findall(r"\x1b\[7m(.*?)\x1b\[0m", out)
    check(drawn and max(len(s) for s in drawn) == 99, "the status line cut to the 100-column terminal")
    check(re.search(r"8 fixes, \d+ valid; RMS error [\d.]+ m; worst [\d.]+ sigma; \d+ of \d+ within 3 sigma",
                    plain) is not None, "the summary")
    check("{" not in plain, "no JSON on the terminal")
    check("bad frames on the fix link" in err, "the run's summary on stderr as before")

    run = PtyRun([dss, "hil", "--host", "--frames", "1000", "--seed", "3"], "xterm")
    check(run.read_until(lambda t: len(rows_of(t)) >= 3, 60), "a long run under way")
    os.killpg(run.p.pid, signal.SIGINT)  # Ctrl-C: dss hil and the firmware it started
    rc, err = run.finish(60)
    plain = ANSI.sub("", run.text())
    n = len(rows_of(run.text()))
    check(rc == 130 and f"interrupted after {n} of 1000 fixes" in err,
          f"Ctrl-C ends the run (status 130) after {n} fixes, saying so")
    check(re.search(rf"{n} fixes, \d+ valid; RMS error", plain) is not None, "Ctrl-C: the summary still printed")

    run = PtyRun(args, "dumb")
    rc, _ = run.finish(120)
    out = run.text()
    check(rc == 0 and "\x1b" not in out, "TERM=dumb: no escape sequences")
    check(len(rows_of(out)) == 8 and "status: up " in out, "TERM=dumb: the rows and the status as lines")

    run = PtyRun(args + ["--json", "--quiet-status"], "xterm")
    rc, _ = run.finish(120)
    lines = [json.loads(l) for l in run.text().splitlines() if l.strip()]
    check(rc == 0 and sum(1 for l in lines if l["type"] == "fix") == 8, "--json on a terminal: JSON lines")

    p = subprocess.run(args + ["--quiet-status"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       timeout=120)
    lines = [json.loads(l) for l in p.stdout.splitlines()]
    fixes = [l for l in lines if l["type"] == "fix"]
    check(p.returncode == 0 and len(fixes) == 8, "piped: JSON lines, 8 fix lines")
    check(not any(l["type"] == "status" for l in lines), "piped with --quiet-status: no status lines")
    check(all("error_m" in f and "within_3_sigma" in f for f in fixes if f["valid"]),
          "piped: valid fixes carry error_m and within_3_sigma")


def split_at_frame(raw, fraction):
    """The stream cut just after the 0x00 that ends a frame, near `fraction` of its length."""
    cut = raw.index(b"\x00", int(len(raw) * fraction)) + 1
    return raw[:cut], raw[cut:]


def follow(dss):
    with tempfile.TemporaryDirectory(prefix="dss-follow-") as tmp:
        follow_in(dss, tmp)


def follow_in(dss, tmp):
    raw_path, truth = os.path.join(tmp, "raw.bin"), os.path.join(tmp, "truth.json")
    p = subprocess.run([dss, "hil", "--host", "--frames", "10", "--seed", "4", "--raw", raw_path,
                        "--truth", truth, "--quiet-status"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=120)
    check(p.returncode == 0, "a stream recorded by dss hil --raw")
    raw = open(raw_path, "rb").read()
    whole = subprocess.run([dss, "decode", raw_path, "--fixes-only"], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=60)
    n_fixes = len(whole.stdout.splitlines())
    first, rest = split_at_frame(raw, 0.5)
    n_first = len(subprocess.run([dss, "decode", "--fixes-only", "-"], input=first, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, timeout=60).stdout.splitlines())
    check(0 < n_first < n_fixes, f"the stream cut after {n_first} of its {n_fixes} fixes")

    grow = os.path.join(tmp, "grow.bin")
    with open(grow, "wb") as f:
        f.write(first)
    png = os.path.join(tmp, "follow.png")
    run = PtyRun([dss, "decode", "-f", grow, "--truth", truth, "--plot", png], "xterm")
    check(run.read_until(lambda t: len(rows_of(t)) == n_first, 30), f"decode -f: {n_first} rows from what is there")
    with open(grow, "ab") as f:
        f.write(rest)
    check(run.read_until(lambda t: len(rows_of(t)) == n_fixes, 30),
          f"decode -f: the rest as the file grows ({n_fixes} rows)")
    check(run.p.poll() is None, "decode -f still running at the end of the file")
    run.p.send_signal(signal.SIGINT)
    rc, err = run.finish(30)
    plain = ANSI.sub("", run.text())
    check(rc == 0, "decode -f: SIGINT ends it with status 0")
    check(re.search(rf"{n_fixes} fixes, \d+ valid; RMS error", plain) is not None,
          "decode -f: the summary, with errors against --truth")
    check(f"dss decode: {n_fixes} fixes" in err, "decode -f: the decode summary on stderr")
    check(os.path.getsize(png) > 0 and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n" and f"drawn to {png}" in err,
          "decode -f --plot: the PNG written at the end, and where it went")

    fifo = os.path.join(tmp, "link.fifo")
    os.mkfifo(fifo)
    d = subprocess.Popen([dss, "decode", "-f", fifo, "--fixes-only"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    for part in (first, rest):  # the writer goes away and comes back
        with open(fifo, "wb") as w:
            w.write(part)
        time.sleep(0.5)
    time.sleep(0.5)
    check(d.poll() is None, "decode -f on a FIFO keeps reading after its writer closed")
    d.send_signal(signal.SIGINT)
    out, err = d.communicate(timeout=30)
    lines = [json.loads(l) for l in out.splitlines()]
    check(d.returncode == 0 and len(lines) == n_fixes and all(l["type"] == "fix" for l in lines),
          f"decode -f on a FIFO through a pipe: {len(lines)} JSON fix lines")

    # A serial port (here a pseudo-terminal) is set raw, so CR and NUL bytes reach the decoder.
    master, slave = pty.openpty()
    d = subprocess.Popen([dss, "decode", "-f", os.ttyname(slave), "--fixes-only"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    end = time.time() + 10
    while termios.tcgetattr(slave)[3] & termios.ICANON and time.time() < end:
        time.sleep(0.05)
    check(not termios.tcgetattr(slave)[3] & termios.ICANON, "decode -f sets a serial port raw")
    check(b"\r" in raw, "the stream holds CR bytes a cooked tty would change")
    for i in range(0, len(raw), 4096):
        os.write(master, raw[i:i + 4096])
        time.sleep(0.02)
    time.sleep(1.0)
    d.send_signal(signal.SIGINT)
    out, err = d.communicate(timeout=30)
    os.close(master)
    os.close(slave)
    lines = [json.loads(l) for l in out.splitlines()]
    check(d.returncode == 0 and len(lines) == n_fixes and " 0 bad frames" in err,
          f"decode -f on a serial port: {len(lines)} fix lines, no bad frame")


if __name__ == "__main__":
    dss, mode = sys.argv[1], sys.argv[2]
    {"hil": hil, "follow": follow}[mode](dss)
    print(f"live output {mode}: passed")
