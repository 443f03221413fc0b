#!/usr/bin/python3
"""Conformance checks for `dss decode` against app/protocol/PROTOCOL.md (frames built by hand)."""
import atexit, calendar, json, math, os, random, shutil, struct, subprocess, sys, tempfile
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from proto import *

DSS = os.environ['DSS']  # the dss binary under test (set by ctest)
WD = tempfile.mkdtemp(prefix='dss-spec-')
atexit.register(shutil.rmtree, WD, True)
os.makedirs(WD, exist_ok=True)
RESULTS = []


def check(name, ok, detail=""):
    RESULTS.append((name, bool(ok), detail))
    print(("PASS " if ok else "FAIL ") + name + ("  -- " + detail if detail else ""), flush=True)


def decode(data, args=(), name='in.bin', stdin=False):
    p = os.path.join(WD, name)
    open(p, 'wb').write(data)
    if stdin:
        r = subprocess.run([DSS, 'decode'] + list(args) + ['-'], input=data, capture_output=True, timeout=60)
    else:
        r = subprocess.run([DSS, 'decode'] + list(args) + [p], capture_output=True, timeout=60)
    out = r.stdout.decode('utf-8', 'replace')
    lines, nonjson = [], []
    for l in out.splitlines():
        if l.strip():
            try:
                lines.append(json.loads(l))
            except Exception:
                nonjson.append(l)
    return lines, r, nonjson


T = calendar.timegm((2021, 6, 1, 4, 12, 0)) * 1000000 + 250000
LAT, LON = math.radians(43.6577), math.radians(-79.3788)


def fixp(t=T, lat=LAT, lon=LON, nn=30000.1, ne=120.2, ee=15000.3, sg=212.4, rms=6.1, ns=10, nf=1, flags=1):
    return fix_payload(t, lat, lon, nn, ne, ee, sg, rms, ns, nf, flags)


def f32(x):
    return struct.unpack('<f', struct.pack('<f', x))[0]


def main():
    # D1: one FIX frame
    fr = frame(1, 7, fixp())
    L, r, nj = decode(fr)
    fx = [x for x in L if x.get('type') == 'fix']
    exp = {"type": "fix", "t": "2021-06-01T04:12:00.250Z", "valid": True, "n_stars": 10, "n_frames": 1}
    ok = len(fx) == 1 and all(fx[0].get(k) == v for k, v in exp.items())
    if ok:
        x = fx[0]
        ok = abs(x['lat_deg'] - 43.6577) < 1e-12 and abs(x['lon_deg'] + 79.3788) < 1e-12 \
            and x['cov_north_east_m2'] == [[f32(30000.1), f32(120.2)], [f32(120.2), f32(15000.3)]] \
            and x['sigma_geo_m'] == f32(212.4) and x['rms_residual_arcsec'] == f32(6.1)
        missing = [k for k in ("t", "lat_deg", "lon_deg", "sigma_geo_m", "cov_north_east_m2", "n_stars", "n_frames",
                               "rms_residual_arcsec", "valid") if k not in x]
        ok = ok and not missing and 'heading_deg' not in x
    check('D1 hand-built FIX (COBS, 0x00, LE, CRC-32C) decodes to a §4 fix line with "type":"fix", exact values, no heading_deg',
          ok and r.returncode == 0 and not nj, 'stdout=%s' % r.stdout.decode()[:600])

    # D2: flags: each bit by name
    names = {}
    for bit in range(6):
        L, r, nj = decode(frame(1, bit, fixp(flags=(1 << bit))))
        x = [y for y in L if y.get('type') == 'fix']
        names[bit] = {k: v for k, v in (x[0].items() if x else []) if isinstance(v, bool) and v}
    ok = names[0] == {'valid': True} and all(len(names[b]) == 1 and 'valid' not in names[b] for b in range(1, 6))
    check('D2 each flag bit 0..5 decoded separately (bit0 -> valid; bits 1-5 -> one distinct named flag each)',
          ok, 'true booleans per bit: %s' % names)
    spec_words = {1: 'outlier', 2: 'calib', 3: 'ill', 4: 'stale', 5: 'mov'}
    ok = all(any(spec_words[b] in k for k in names[b]) for b in range(1, 6))
    check('D2b flag names match §5 meanings (1 outliers, 2 default calibration, 3 ill-conditioned, 4 stale, 5 moving)', ok, str(names))

    # D3: invalid fix (bit 0 clear)
    L, r, nj = decode(frame(1, 9, fixp(flags=0x0008, lat=float('nan'), lon=float('nan'), sg=float('nan'))))
    x = [y for y in L if y.get('type') == 'fix']
    ok = len(x) == 1 and x[0].get('valid') is False and not nj
    check('D3 FIX with bit 0 clear (NaN lat/lon): still one valid-JSON line with "valid": false', ok,
          'stdout=%s stderr=%s' % (r.stdout.decode()[:400], r.stderr.decode()[:300]))
    check('D3b invalid decoded fix carries an "error" string (§4: "A fix that cannot be computed is still one line, with t, valid false and an error string")',
          len(x) == 1 and isinstance(x[0].get('error'), str), 'line=%s' % (x[0] if x else None))

    # D4: stream of frames, seq wrap, unknown id skipped, leading delimiters
    s = b'\x00\x00'
    seqs = [65534, 65535, 0, 1]
    for i, q in enumerate(seqs):
        s += frame(1, q, fixp(t=T + i * 500000))
        if i == 1:
            s += frame(0x7E, 2, b'\x01\x02\x03\x00\x00\x05')   # unknown message id
    L, r, nj = decode(s)
    x = [y for y in L if y.get('type') == 'fix']
    ts = [y.get('t') for y in x]
    ok = [y.get('seq') for y in x] == seqs and ts == ["2021-06-01T04:12:00.250Z", "2021-06-01T04:12:00.750Z",
                                                     "2021-06-01T04:12:01.250Z", "2021-06-01T04:12:01.750Z"]
    check('D4 four FIX frames with seq 65534,65535,0,1 (wrap), an unknown id 0x7E between, leading 0x00s: 4 fixes in order, unknown skipped',
          ok and r.returncode == 0 and not nj, 'seqs=%s ts=%s stderr=%s' % ([y.get('seq') for y in x], ts, r.stderr.decode().strip()[:300]))

    # D5: corrupted byte -> CRC failure counted, neighbours decoded
    good1 = frame(1, 1, fixp())
    bad = bytearray(frame(1, 2, fixp()))
    bad[12] ^= 0x40
    if bad[12] == 0:
        bad[12] = 0x55
    good3 = frame(1, 3, fixp())
    L, r, nj = decode(good1 + bytes(bad) + good3)
    x = [y for y in L if y.get('type') == 'fix']
    err = r.stderr.decode()
    ok = [y.get('seq') for y in x] == [1, 3] and r.returncode == 0 and ('crc 1' in err or 'crc' in err.lower())
    check('D5 one corrupted byte in the middle frame: dropped and counted (CRC), frames before/after decoded, exit 0',
          ok, 'seqs=%s rc=%d stderr=%s' % ([y.get('seq') for y in x], r.returncode, err.strip()[:400]))
    # corrupt a data byte (not a COBS code byte) so only the CRC can catch it
    enc = bytearray(frame(1, 2, fixp()))
    codes, i = set(), 0
    while i < len(enc) - 1:
        codes.add(i); i += enc[i]
    pos = [k for k in range(20, len(enc) - 1) if k not in codes][0]
    enc[pos] = enc[pos] ^ 0x01 or 0x03
    L, r, nj = decode(good1 + bytes(enc) + good3)
    x = [y for y in L if y.get('type') == 'fix']
    err = r.stderr.decode()
    check('D5a one flipped bit in a payload byte (COBS structure intact): CRC failure counted, neighbours decoded',
          [y.get('seq') for y in x] == [1, 3] and r.returncode == 0 and 'crc 1' in err,
          'seqs=%s rc=%d stderr=%s' % ([y.get('seq') for y in x], r.returncode, err.strip()[:400]))
    L, r2, nj = decode(good1 + bytes(bad) + good3, ['--strict'])
    check('D5b --strict exits 1 when a bad frame was seen', r2.returncode == 1, 'rc=%d' % r2.returncode)
    L, r3, nj = decode(good1 + good3, ['--strict'])
    check('D5c --strict exits 0 on a clean stream', r3.returncode == 0, 'rc=%d' % r3.returncode)

    # D6: CRC byte order: CRC written big-endian must be rejected
    body = struct.pack('<BBH', 1, 1, 5) + fixp()
    be = cobs_encode(body + struct.pack('>I', crc32c(body))) + b'\x00'
    L, r, nj = decode(be)
    check('D6 CRC written big-endian is rejected (little-endian CRC required)', not [y for y in L if y.get('type') == 'fix'],
          'stdout=%s' % r.stdout.decode()[:200])
    # CRC over bytes 0..3+n only (not including CRC): a frame whose CRC covers only payload must be rejected
    crc_payload_only = cobs_encode(body + struct.pack('<I', crc32c(fixp()))) + b'\x00'
    L, r, nj = decode(crc_payload_only)
    check('D6b CRC over payload only (not header) rejected', not [y for y in L if y.get('type') == 'fix'], '')

    # D7: wrong version, truncated, too short, payload length wrong (CRC ok), overlong frame, missing final 0x00
    body_v2 = struct.pack('<BBH', 2, 1, 5) + fixp()
    v2 = cobs_encode(body_v2 + struct.pack('<I', crc32c(body_v2))) + b'\x00'
    body_47 = struct.pack('<BBH', 1, 1, 6) + fixp()[:47]
    p47 = cobs_encode(body_47 + struct.pack('<I', crc32c(body_47))) + b'\x00'
    body_49 = struct.pack('<BBH', 1, 1, 7) + fixp() + b'\x01'
    p49 = cobs_encode(body_49 + struct.pack('<I', crc32c(body_49))) + b'\x00'
    trunc = frame(1, 8, fixp())[:20] + b'\x00'
    tiny = b'\x02\x01\x00'
    huge_body = struct.pack('<BBH', 1, 1, 9) + bytes(range(1, 256)) * 8
    huge = cobs_encode(huge_body + struct.pack('<I', crc32c(huge_body))) + b'\x00'
    cases = [('version 2', v2), ('FIX payload 47 bytes with valid CRC', p47), ('FIX payload 49 bytes with valid CRC', p49),
             ('truncated frame', trunc), ('3-byte frame', tiny), ('2 KiB frame', huge),
             ('COBS code pointing past the delimiter', b'\x30\x01\x02\x00')]
    for name, data in cases:
        stream = frame(1, 100, fixp()) + data + frame(1, 101, fixp())
        L, r, nj = decode(stream)
        x = [y for y in L if y.get('type') == 'fix']
        seqs = [y.get('seq') for y in x]
        err = r.stderr.decode()
        ok = seqs == [100, 101] and r.returncode == 0 and not nj and ('1 bad frame' in err or '1 unknown' in err)
        check('D7 %s between two good frames: dropped/counted, neighbours decoded, no crash' % name, ok,
              'seqs=%s rc=%d stderr=%s' % (seqs, r.returncode, err.strip()[-300:]))
    # trailing frame without the final 0x00
    L, r, nj = decode(frame(1, 1, fixp()) + frame(1, 2, fixp())[:-1])
    x = [y for y in L if y.get('type') == 'fix']
    check('D7b stream ends without the final 0x00: complete frames decoded, partial one not decoded as a fix (or reported)',
          [y.get('seq') for y in x] in ([1], [1, 2]) and r.returncode == 0, 'seqs=%s stderr=%s' % ([y.get('seq') for y in x], r.stderr.decode().strip()[:300]))

    # D8: stdin
    L, r, nj = decode(frame(1, 42, fixp()), stdin=True)
    check('D8 decode - reads stdin', [y.get('seq') for y in L if y.get('type') == 'fix'] == [42], r.stderr.decode()[:200])

    # D9: times: POSIX microseconds, before/after a leap second, sub-ms
    tests = [(calendar.timegm((2016, 12, 31, 23, 59, 59)) * 1000000 + 500000, "2016-12-31T23:59:59.500"),
             (calendar.timegm((2017, 1, 1, 0, 0, 0)) * 1000000, "2017-01-01T00:00:00"),
             (1, "1970-01-01T00:00:00.000001"),
             (T + 123, "2021-06-01T04:12:00.250")]
    outs = []
    ok = True
    for tu, prefix in tests:
        L, r, nj = decode(frame(1, 1, fixp(t=tu)))
        x = [y for y in L if y.get('type') == 'fix']
        got = x[0].get('t') if x else None
        outs.append(got)
        if not (got and got.startswith(prefix) and got.endswith('Z')):
            ok = False
    check('D9 t_utc_us -> ISO 8601 Z (POSIX; 2016 leap-second neighbourhood, epoch 0, +123 us)', ok, 'got %s' % outs)

    L, r, nj = decode(frame(1, 1, fixp(t=0)))
    x = [y for y in L if y.get('type') == 'fix']
    check('D9b t_utc_us = 0 (1970-01-01T00:00:00Z, a valid value per §5) prints "t"', x and x[0].get('t', '').startswith('1970-01-01T00:00:00'),
          'line keys=%s' % (sorted(x[0].keys()) if x else None))
    # D9c: NaN / out-of-range latitude with the valid bit set
    L, r, nj = decode(frame(1, 1, fixp(lat=float('nan'))) + frame(1, 2, fixp(lat=4.0)))
    x = [y for y in L if y.get('type') == 'fix']
    check('D9c FIX with valid bit set but lat NaN / lat 4 rad: not passed on as a valid fix (§7 "never a silent wrong fix"; §4 lat_deg is a number)',
          all(y.get('valid') is False for y in x) or len(x) == 0,
          'lines=%s' % [{k: y.get(k) for k in ('seq', 'lat_deg', 'valid', 'error')} for y in x])

    # D10: extreme values
    L, r, nj = decode(frame(1, 1, fixp(lat=-math.pi / 2, lon=math.pi, ns=255, nf=255, flags=0xFFFF)))
    x = [y for y in L if y.get('type') == 'fix']
    ok = len(x) == 1 and x[0].get('n_stars') == 255 and x[0].get('n_frames') == 255 and abs(x[0]['lat_deg'] + 90) < 1e-12 \
        and abs(abs(x[0]['lon_deg']) - 180) < 1e-12 and x[0].get('valid') is True
    check('D10 lat -pi/2, lon pi, n_stars 255, n_frames 255, flags 0xFFFF (reserved bits set) decoded', ok, 'line=%s stderr=%s' % (x, r.stderr.decode()[:200]))

    # D11: random garbage / fuzz (no crash, no hang)
    random.seed(1)
    crashes = []
    for i in range(200):
        n = random.randint(0, 3000)
        data = bytearray(random.getrandbits(8) for _ in range(n))
        # splice in some valid frames and corrupted frames
        for _ in range(random.randint(0, 5)):
            f = bytearray(frame(random.choice([1, 1, 2, 3, 0x7f, 0xff]), random.getrandbits(16), fixp() if random.random() < 0.7 else bytes(random.getrandbits(8) for _ in range(random.randint(0, 80)))))
            if random.random() < 0.5 and len(f) > 2:
                f[random.randrange(len(f) - 1)] = random.getrandbits(8)
            pos = random.randint(0, len(data))
            data[pos:pos] = f
        L, r, nj = decode(bytes(data), name='fuzz.bin')
        if r.returncode not in (0, 1) or nj:
            crashes.append((i, r.returncode, nj[:2]))
            open(os.path.join(WD, 'fuzz_fail_%d.bin' % i), 'wb').write(bytes(data))
    check('D11 200 random streams with spliced valid/corrupted frames: no crash, JSON-only stdout', not crashes, str(crashes[:5]))

    # D12: empty input
    L, r, nj = decode(b'')
    check('D12 empty input: exit 0, no lines', r.returncode == 0 and not L, 'rc=%d' % r.returncode)

    print()
    print('%d/%d PASS' % (sum(1 for x in RESULTS if x[1]), len(RESULTS)))
    sys.exit(0 if all(x[1] for x in RESULTS) else 1)


if __name__ == '__main__':
    main()
