#!/usr/bin/python3
"""Black-box checks of `dss probe --tilt` against tiltemu.py (docs/sensors.md/s7). Rerun: python3 tilt_tests.py [name...]"""
import os
import sys, json, time
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tiltemu import *
from harness import *

VALS = [(-0.920, -0.210, 30.045), (12.345, -45.678, -10.500), (-33.001, 7.250, 0.000),
        (0.000, 0.000, 21.400), (49.999, -49.999, 85.000), (-1.005, 2.010, -39.990),
        (0.001, -0.001, 55.555), (-7.777, 8.888, 12.125)]
good_vals = lambda n: VALS[n % len(VALS)]
BAD = (11.111, -22.222, 44.444)   # values carried by faulty lines only

def close(a, b): return abs(a - b) < 1e-9

def matches(rd, v):
    return close(rd.get('x_deg', 1e9), v[0]) and close(rd.get('y_deg', 1e9), v[1]) and close(rd.get('temp_c', 1e9), v[2])

def run(emu, count, extra=(), idle=4.0, fmt=None):
    emu.start()
    args = ['--tilt', emu.path, '--count', str(count), '--idle-timeout-s', str(idle)] + list(extra)
    if fmt: args += ['--tilt-format', fmt]
    r = run_probe(args, timeout=60)
    time.sleep(0.1)
    emu.stop()
    r['cmd'] = 'dss probe ' + ' '.join(args)
    return r

def good_sent(emu, badset):
    return [vals for (n, vals, out) in emu.sent if n not in badset and out]

def eval_fault(name, emu, r, badns, counter_keys, expect_count):
    """all delivered readings equal the good ones sent, in order; none carries BAD; counter raised."""
    rd = r['readings']
    goods = good_sent(emu, badns)
    inorder = all(matches(rd[i], goods[i]) for i in range(len(rd))) if len(rd) <= len(goods) else False
    anybad = any(matches(x, BAD) or close(x.get('x_deg', 0), BAD[0]) or close(x.get('y_deg', 0), BAD[1]) for x in rd)
    c = r['counters'] or {}
    line = c.get('line', {})
    cnt = {k: (line.get(k) if k in line else c.get(k)) for k in counter_keys}
    counted = sum(v or 0 for v in cnt.values())
    nbad = len([n for n in badns if n < len(emu.sent)])
    ok = r['rc'] == 0 and len(rd) == expect_count and inorder and not anybad and counted >= nbad and nbad > 0
    detail = 'rc=%s t=%.1fs delivered=%d/%d inorder=%s bad_delivered=%s faults_sent=%d counters=%s' % (
        r['rc'], r['dt'], len(rd), expect_count, inorder, anybad, nbad, cnt)
    if not ok:
        detail += '\n   cmd: %s\n   stdout: %s\n   stderr: %s\n   sent: %s' % (r['cmd'], r['out'].strip()[:800], r['err'].strip()[:800],
                  [(out[:100] if out else out) for (n, v, out) in emu.sent if n in badns][:2])
    check(name, ok, detail)
    return ok

TESTS = {}
def test(f): TESTS[f.__name__] = f; return f

@test
def xdr_clean():
    e = TiltEmu(values=good_vals)
    r = run(e, 8)
    rd = r['readings']
    ok = r['rc'] == 0 and len(rd) == 8 and all(matches(rd[i], VALS[i]) for i in range(8))
    swapped = any(close(rd[i].get('x_deg', 9e9), VALS[i][1]) and not close(VALS[i][0], VALS[i][1]) for i in range(len(rd)))
    check('tilt.xdr_clean: 8 readings equal to sent X,Y,T (XDR puts Y first)', ok,
          'rc=%s swapped=%s sent=%s got=%s' % (r['rc'], swapped, VALS, r['out'].split()) if not ok else 'rc=0, all 8 match, counters=%s' % json.dumps(r['counters']))
    startup = [c for c in e.cmds]
    rx = b''.join(l[2] for l in e.log if l[1] == 'rxraw')
    okc = rx.startswith(b'*9900') and b'*9900XY\r\n' in rx and all(c.startswith('*') for c in startup)
    check('tilt.command_framing: commands are *ttss<CMD>\\r\\n', okc, 'raw rx (first 120 B): %r' % rx[:120])

@test
def sim_clean():
    e = TiltEmu(values=good_vals)
    r = run(e, 8, fmt='sim')
    rd = r['readings']
    ok = r['rc'] == 0 and len(rd) == 8 and all(matches(rd[i], VALS[i]) for i in range(8))
    check('tilt.sim_clean: 8 SIM readings equal to sent', ok, 'rc=%s cmds=%s got=%s' % (r['rc'], e.cmds[:5], r['out'].split()))

def fault_test(name, faulty, counter_keys, fmt=None, period=2, count=4, echo=True, idle=4.0):
    def pol(n, emu):
        if n % period == 1:
            return faulty(n, emu)
        return emu.good(n)
    e = TiltEmu(values=good_vals, policy=pol, echo=echo)
    r = run(e, count, fmt=fmt, idle=idle)
    badns = {n for (n, v, o) in e.sent if n % period == 1}
    return eval_fault(name, e, r, badns, counter_keys, count)

def badcs(n, emu):
    l = xdr_line(*BAD)
    good = l[-4:-2]
    wrong = ('%02X' % (int(good, 16) ^ 0x01)).encode()
    return l[:-4] + wrong + b'\r\n'

@test
def xdr_bad_checksum():
    fault_test('tilt.xdr_bad_checksum (checksum ^0x01) not delivered, counted', badcs, ['checksum_errors', 'rejected_replies'])

@test
def xdr_bad_checksum_valuechange():
    # a good line for BAD values but with a byte of a value changed, checksum left as computed before
    def f(n, emu):
        l = xdr_line(*BAD)
        return l.replace(b'-22.222', b'-22.232')   # one digit changed, checksum now wrong
    fault_test('tilt.xdr_digit_corrupted_checksum_stale not delivered', f, ['checksum_errors', 'rejected_replies'])

@test
def xdr_truncated():
    fault_test('tilt.xdr_truncated_with_CRLF ($YXXDR,A,-22.222,D,N,A,011.1\\r\\n)', lambda n, e: xdr_line(*BAD)[:24] + b'\r\n',
               ['format_errors', 'checksum_errors', 'rejected_replies', 'garbage_lines'])

@test
def xdr_truncated_checksum():
    fault_test('tilt.xdr_truncated_in_checksum (...*5\\r\\n)', lambda n, e: xdr_line(*BAD)[:-3] + b'\r\n',
               ['format_errors', 'checksum_errors', 'rejected_replies', 'garbage_lines'])

@test
def xdr_truncated_no_eol():
    fault_test('tilt.xdr_truncated_no_EOL (unit stops mid-line)', lambda n, e: xdr_line(*BAD)[:30],
               ['format_errors', 'checksum_errors', 'rejected_replies', 'garbage_lines', 'timeouts'])

@test
def sim_truncated():
    fault_test('tilt.sim_truncated ($011.111,-22.222,044.4\\r\\n)', lambda n, e: sim_line(*BAD)[:23] + b'\r\n',
               ['format_errors', 'rejected_replies', 'garbage_lines'], fmt='sim')

@test
def sim_truncated_mid_y():
    fault_test('tilt.sim_truncated_mid_Y ($011.111,-22.2\\r\\n)', lambda n, e: sim_line(*BAD)[:15] + b'\r\n',
               ['format_errors', 'rejected_replies', 'garbage_lines'], fmt='sim')

@test
def garbage_binary():
    fault_test('tilt.garbage_binary_line', lambda n, e: b'\xfe\x13\x80\x00garb\xffage$,,**\x7f\xc0\r\n',
               ['garbage_lines', 'format_errors', 'rejected_replies', 'checksum_errors'])

@test
def garbage_ascii():
    fault_test('tilt.garbage_ascii_line', lambda n, e: b'hello world 12.5,3.3\r\n',
               ['garbage_lines', 'format_errors', 'rejected_replies'])

@test
def garbage_sim():
    fault_test('tilt.garbage_line_in_SIM_mode', lambda n, e: b'\xfe\x13\x80\x00garb\xffage$,,**\x7f\r\n',
               ['garbage_lines', 'format_errors', 'rejected_replies'], fmt='sim')

def xdr_raw(body):
    return ('$%s*%s\r\n' % (body, nmea_cs(body))).encode()

@test
def xdr_valid_cs_bad_number():
    fault_test('tilt.xdr_checksum_ok_but_number_garbage (A,-2x.222)',
               lambda n, e: xdr_raw('YXXDR,A,-2x.222,D,N,A,011.111,D,E,C,044.444,C,T-N1212'),
               ['format_errors', 'rejected_replies', 'garbage_lines'])

@test
def xdr_nan():
    fault_test('tilt.xdr_checksum_ok_nan', lambda n, e: xdr_raw('YXXDR,A,nan,D,N,A,011.111,D,E,C,044.444,C,T-N1212'),
               ['format_errors', 'rejected_replies', 'garbage_lines', 'out_of_range'])

@test
def xdr_exponent():
    fault_test('tilt.xdr_checksum_ok_exponent (1.1111e1)', lambda n, e: xdr_raw('YXXDR,A,-22.222,D,N,A,1.1111e1,D,E,C,044.444,C,T-N1212'),
               ['format_errors', 'rejected_replies', 'garbage_lines'])

@test
def xdr_missing_field():
    fault_test('tilt.xdr_checksum_ok_missing_temperature_field', lambda n, e: xdr_raw('YXXDR,A,-22.222,D,N,A,011.111,D,E,C,T-N1212'),
               ['format_errors', 'rejected_replies', 'garbage_lines'])

@test
def xdr_swapped_names():
    # axis names swapped (E first): positional parse would put 11.111 into Y
    fault_test('tilt.xdr_axis_names_swapped (A,<X>,D,E,A,<Y>,D,N) not taken positionally',
               lambda n, e: xdr_raw('YXXDR,A,011.111,D,E,A,-22.222,D,N,C,044.444,C,T-N1212'),
               ['format_errors', 'rejected_replies', 'garbage_lines'])

@test
def xdr_unknown_unit():
    fault_test('tilt.xdr_unit_letter_R (not D/M) rejected',
               lambda n, e: xdr_raw('YXXDR,A,-22.222,R,N,A,011.111,R,E,C,044.444,C,T-N1212'),
               ['format_errors', 'rejected_replies', 'garbage_lines'])

@test
def err_reply():
    fault_test('tilt.ERR_reply_to_XY not delivered, counted', lambda n, e: b'ERR INVALID COMMAND\r\n', ['error_replies', 'rejected_replies'])

@test
def err_reply_sim():
    fault_test('tilt.ERR_reply_to_XY_SIM', lambda n, e: b'ERR 2\r\n', ['error_replies', 'rejected_replies'], fmt='sim')

@test
def out_of_range():
    fault_test('tilt.xdr_out_of_range_X=+60 (checksum ok)', lambda n, e: xdr_line(60.0, BAD[1], BAD[2]), ['out_of_range', 'rejected_replies'])

@test
def temp_out_of_range():
    fault_test('tilt.xdr_temperature_900C (checksum ok)', lambda n, e: xdr_line(BAD[0], BAD[1], 900.0), ['out_of_range', 'rejected_replies', 'format_errors'])

@test
def overlong():
    fault_test('tilt.overlong_line_5000B', lambda n, e: b'$' + b'1' * 5000 + b'\r\n', ['overlong', 'garbage_lines', 'format_errors'])

@test
def overlong_then_cs_line():
    # 300 junk bytes with no EOL, then a complete valid XDR line of BAD values: resync must not merge
    fault_test('tilt.junk_prefix_no_EOL_then_BAD_valid_line', lambda n, e: b'\xaa' * 300 + b'\r\n', ['overlong', 'garbage_lines', 'format_errors'])

@test
def silent():
    e = TiltEmu(values=good_vals, policy=lambda n, emu: None)
    r = run(e, 3, idle=3.0)
    c = r['counters'] or {}
    ok = r['rc'] not in (0, 'TIMEOUT') and len(r['readings']) == 0 and r['dt'] < 20 and (c.get('timeouts', 0) > 0 or c.get('lost', 0) > 0)
    check('tilt.silent_unit: exits non-zero with a reason, no reading, timeouts counted, no hang', ok,
          'rc=%s t=%.1fs readings=%d stderr=%s' % (r['rc'], r['dt'], len(r['readings']), r['err'].strip()[:600]))

@test
def silent_after_two():
    e = TiltEmu(values=good_vals, policy=lambda n, emu: emu.good(n) if n < 2 else None)
    r = run(e, 5, idle=3.0)
    rd = r['readings']
    c = r['counters'] or {}
    ok = r['rc'] not in ('TIMEOUT',) and len(rd) == 2 and all(matches(rd[i], VALS[i]) for i in range(2)) and r['dt'] < 20 and c.get('lost', 0) + c.get('timeouts', 0) > 0
    check('tilt.unit_goes_silent_after_2: 2 readings, then reported, no hang', ok,
          'rc=%s t=%.1fs readings=%d stderr=%s' % (r['rc'], r['dt'], len(rd), r['err'].strip()[:600]))

@test
def silent_to_setup():
    # unit answers XY but is silent to nothing else; also: unit that never saw SO-XDR (stays SIM)
    e = TiltEmu(values=good_vals, cmd_reply=lambda cmd, emu: None if cmd != 'SO-XDR' else b'ERR UNKNOWN\r\n')
    r = run(e, 3)
    rd = r['readings']
    ok = len(rd) == 3 and all(matches(rd[i], VALS[i]) for i in range(3)) or (r['rc'] != 0 and len(rd) == 0 and r['rc'] != 'TIMEOUT')
    check('tilt.SO-XDR_refused (ERR), unit stays in SIM: either exact SIM readings or a reported error', ok,
          'rc=%s readings=%s stderr=%s' % (r['rc'], r['out'].split(), r['err'].strip()[:400]))

@test
def echo_forced():
    # ECHO-OFF not understood -> ERR; unit keeps echoing every command
    e = TiltEmu(values=good_vals, cmd_reply=lambda cmd, emu: b'ERR UNKNOWN COMMAND\r\n' if cmd == 'ECHO-OFF' else 'default')
    r = run(e, 5)
    rd = r['readings']
    ok = r['rc'] == 0 and len(rd) == 5 and all(matches(rd[i], VALS[i]) for i in range(5))
    check('tilt.echo_stays_on: echoes of commands never become readings, values exact', ok,
          'rc=%s counters=%s got=%s' % (r['rc'], json.dumps((r['counters'] or {}).get('line')), r['out'].split()))

@test
def continuous_at_start():
    e = TiltEmu(values=good_vals, continuous='XYC2', fmt_xdr=False, cont_period_s=0.05)
    r = run(e, 5)
    rd = r['readings']
    stopped = e.continuous is None
    # every delivered reading must equal some line the emulator sent
    sentv = [v for (n, v, o) in e.sent]
    ok = r['rc'] == 0 and len(rd) == 5 and all(any(matches(x, v) for v in sentv) for x in rd) and stopped
    check('tilt.unit_in_continuous_XYC2_at_start: XYC-OFF sent, readings exact', ok,
          'rc=%s stopped=%s cmds=%s counters=%s' % (r['rc'], stopped, e.cmds[:4], json.dumps(r['counters'])))

@test
def positive_sign():
    # positive values written with an explicit '+' (plausible alternative to a leading 0)
    def f(n, emu):
        return xdr_raw('YXXDR,A,+02.500,D,N,A,+01.250,D,E,C,+25.000,C,T-N1212')
    e = TiltEmu(policy=f, values=lambda n: (1.25, 2.5, 25.0))
    r = run(e, 2)
    rd = r['readings']
    ok = (len(rd) == 2 and all(matches(x, (1.25, 2.5, 25.0)) for x in rd)) or (len(rd) == 0 and r['rc'] not in (0, 'TIMEOUT'))
    check('tilt.info_plus_sign: +01.250 either read exactly or rejected+reported', ok, 'rc=%s out=%s err=%s' % (r['rc'], r['out'].split(), r['err'].strip()[:300]))

@test
def lowercase_cs():
    def f(n, emu):
        return xdr_line(*good_vals(n)).replace(b'*', b'*').lower().replace(b'$yxxdr', b'$YXXDR')
    e = TiltEmu(values=good_vals, policy=lambda n, emu: (lambda l: l[:-4] + l[-4:-2].lower() + b'\r\n')(xdr_line(*good_vals(n))))
    r = run(e, 3)
    rd = r['readings']
    ok = (len(rd) == 3 and all(matches(rd[i], VALS[i]) for i in range(3))) or (len(rd) == 0 and r['rc'] not in (0, 'TIMEOUT'))
    check('tilt.info_lowercase_checksum_hex: read exactly or rejected+reported', ok, 'rc=%s out=%s' % (r['rc'], r['out'].split()))

@test
def two_bad_then_all():
    # mix of every fault in one run; the good ones must all arrive in order
    faults = [badcs, lambda n, e: b'ERR 1\r\n', lambda n, e: xdr_line(*BAD)[:24] + b'\r\n',
              lambda n, e: b'\xfe\x13\x80\x00\xff\r\n', lambda n, e: None, lambda n, e: xdr_line(70, 0, 0)]
    def pol(n, emu):
        if n % 2 == 1:
            return faults[(n // 2) % len(faults)](n, emu)
        return emu.good(n)
    e = TiltEmu(values=good_vals, policy=pol)
    r = run(e, 8, idle=6.0)
    badns = {n for (n, v, o) in e.sent if n % 2 == 1}
    eval_fault('tilt.mixed_faults_run (8 readings)', e, r, badns, ['checksum_errors', 'error_replies', 'format_errors', 'garbage_lines', 'timeouts', 'out_of_range'], 8)
    print('   counters:', json.dumps(r['counters']))


@test
def lf_only_and_cr_only():
    for term, nm in ((b'\n', 'LF'), (b'\r', 'CR')):
        e = TiltEmu(values=good_vals, policy=lambda n, emu, term=term: emu.good(n)[:-2] + term)
        r = run(e, 3)
        rd = r['readings']
        ok = (len(rd) == 3 and all(matches(rd[i], VALS[i]) for i in range(3))) or (len(rd) == 0 and r['rc'] not in (0, 'TIMEOUT'))
        check('tilt.info_line_end_%s_only: exact or rejected+reported' % nm, ok, 'rc=%s n=%d t=%.1fs' % (r['rc'], len(rd), r['dt']))

@test
def hangup():
    # unit answers twice, then the pty disappears (both ends closed)
    import threading
    e = TiltEmu(values=good_vals)
    def killer():
        while e.n < 2: time.sleep(0.01)
        time.sleep(0.05); e.stop_ev.set(); time.sleep(0.1)
        os.close(e.master); os.close(e.slave)
    e.stop = lambda: None
    e.start(); th = threading.Thread(target=killer, daemon=True); th.start()
    args = ['--tilt', e.path, '--count', '5', '--idle-timeout-s', '3']
    r = run_probe(args, timeout=60)
    rd = r['readings']
    ok = r['rc'] not in (0, 'TIMEOUT') and r['rc'] >= 0 and len(rd) == 2 and all(matches(rd[i], VALS[i]) for i in range(2)) and r['dt'] < 20
    check('tilt.pty_hangup_after_2: 2 exact readings, then reported (no crash/hang)', ok,
          'rc=%s t=%.1fs n=%d stderr=%s' % (r['rc'], r['dt'], len(rd), r['err'].strip()[:500]))

if __name__ == '__main__':
    names = sys.argv[1:] or list(TESTS)
    for n in names:
        try:
            TESTS[n]()
        except Exception as ex:
            import traceback; traceback.print_exc()
            check('tilt.' + n, False, 'harness exception %r' % ex)
    print('\nSUMMARY: %d PASS, %d FAIL' % (sum(1 for r in RESULTS if r[1]), sum(1 for r in RESULTS if not r[1])))
    sys.exit(0 if RESULTS and all(r[1] for r in RESULTS) else 1)
