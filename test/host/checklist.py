"""The PASS/FAIL list the host-input check scripts print, and their exit status."""
import sys

_failures = 0


def check(name, ok, detail=""):
    global _failures
    print(("PASS " if ok else "FAIL ") + name + ("" if ok else "  -- " + detail))
    if not ok:
        _failures += 1


def finish():
    """Prints the count of failed checks and exits non-zero when there was one."""
    print("%d failed" % _failures)
    sys.exit(1 if _failures else 0)
