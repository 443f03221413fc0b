#!/usr/bin/python3
"""`dss hil --host` in lockstep is a pure function of its seed and options (docs/hil.md).

  lockstep_test.py DSS

Runs `dss hil --host --frames 20 --seed 4` three times, the third while CPU-bound processes keep
every core busy, and compares the FIX frames on the fix link (--raw, split with the independent
decoder of dss_frames.py) byte for byte; the whole fix-link stream must match too. A run with
another seed must differ (the comparison can fail).
"""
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


def run(dss, seed, raw):
    p = subprocess.run([dss, "hil", "--host", "--frames", "20", "--seed", str(seed), "--json",
                        "--quiet-status", "--raw", raw],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120)
    check(p.returncode == 0, f"dss hil --host --seed {seed} ran to the end")
    data = open(raw, "rb").read()
    rx = Receiver()
    fixes = [payload for msg_id, _, payload in rx.feed(data) if msg_id == MSG_FIX]
    check(rx.bad == 0 and len(fixes) == 20, f"{len(fixes)} FIX frames decoded, {rx.bad} bad")
    return data, fixes


def busy_processes():
    # One spinning process per core: the firmware and the emulators then share the CPUs with
    # them, which in real time makes replies late and flags fixes stale.
    spin = "import time\nt = time.time() + 120\nwhile time.time() < t: pass\n"
    return [subprocess.Popen([sys.executable, "-c", spin]) for _ in range(os.cpu_count() or 2)]


def main():
    dss = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        first, fixes_a = run(dss, 4, os.path.join(d, "a.raw"))
        second, fixes_b = run(dss, 4, os.path.join(d, "b.raw"))
        check(fixes_a == fixes_b, "two runs give the same FIX frames byte for byte")
        hogs = busy_processes()
        try:
            loaded, fixes_c = run(dss, 4, os.path.join(d, "c.raw"))
        finally:
            for h in hogs:
                h.kill()
                h.wait()
        check(fixes_c == fixes_a, "the same FIX frames with every core kept busy")
        check(first == second == loaded, f"the whole fix-link stream identical ({len(first)} bytes)")
        _, fixes_other = run(dss, 5, os.path.join(d, "d.raw"))
        check(fixes_other != fixes_a, "another seed gives other FIX frames")
    print("lockstep: passed")


if __name__ == "__main__":
    main()
