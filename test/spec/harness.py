import subprocess, time, json, sys, os
DSS = os.environ['DSS']  # the dss binary under test (set by ctest)

def run_probe(args, timeout=60):
    t0 = time.monotonic()
    try:
        p = subprocess.run([DSS, 'probe'] + args, capture_output=True, timeout=timeout)
        rc, out, err = p.returncode, p.stdout.decode(errors='replace'), p.stderr.decode(errors='replace')
    except subprocess.TimeoutExpired as e:
        rc, out, err = 'TIMEOUT', (e.stdout or b'').decode(errors='replace'), (e.stderr or b'').decode(errors='replace')
    dt = time.monotonic() - t0
    readings = []
    for l in out.splitlines():
        try: readings.append(json.loads(l))
        except Exception: readings.append({'_unparsed': l})
    counters = None
    for l in err.splitlines():
        try:
            counters = json.loads(l)
            if isinstance(counters, dict) and 'counters' in counters: counters = counters['counters']
        except Exception:
            pass
    return dict(rc=rc, out=out, err=err, readings=readings, counters=counters, dt=dt)

RESULTS = []
def check(name, ok, detail=''):
    RESULTS.append((name, ok, detail))
    print(('PASS ' if ok else 'FAIL ') + name + ('  -- ' + detail if detail else ''), flush=True)
