#!/usr/bin/python3
"""Black-box checks of `dss probe --st16` against st16emu.py. Rerun: /usr/bin/python3 st16_tests.py [name...]"""
import os
import sys, json, time, struct
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from st16emu import *
from harness import *

BAD_FC = 0x0BAD0BAD

def bad_record(nstars=3, **kw):
    return make_result(77, nstars=nstars, frame_counter=BAD_FC, **kw)

def same(res, truth):
    try:
        if res['frame_counter'] != truth['frame_counter'] or res['t_exposure_us'] != truth['t_exposure_us']: return False
        if res.get('exposure_us', truth['exposure_us']) != truth['exposure_us']: return False
        if any(a != b for a, b in zip(res['q_si'], truth['q_si'])) or len(res['q_si']) != 4: return False
        if len(res['stars']) != len(truth['stars']): return False
        for a, b in zip(res['stars'], truth['stars']):
            if a['id'] != b['id'] or a['mag'] != b['mag'] or a['v'] != b['v']: return False
        return True
    except Exception:
        return False

def run(emu, count, idle=5.0, extra=()):
    emu.start()
    args = ['--st16', emu.path, '--count', str(count), '--idle-timeout-s', str(idle)] + list(extra)
    r = run_probe(args, timeout=90)
    time.sleep(0.1); emu.stop()
    r['cmd'] = 'dss probe ' + ' '.join(args)
    return r

def eval_run(name, emu, r, count, counter_keys, expect_faults=True):
    rd = r['readings']
    goods = [t for (n, a, t, ch) in emu.sent if t is not None and t['frame_counter'] != BAD_FC]
    # every delivered result equals a good truth, strictly increasing in send order
    idx = -1; inorder = True
    for x in rd:
        j = next((k for k in range(idx + 1, len(goods)) if same(x, goods[k])), None)
        if j is None: inorder = False; break
        idx = j
    anybad = any(x.get('frame_counter') == BAD_FC for x in rd)
    c = r['counters'] or {}
    link = c.get('link', {})
    cnt = {k: (link[k] if k in link else c.get(k)) for k in counter_keys}
    counted = sum(v or 0 for v in cnt.values())
    nfault = sum(1 for (n, a, t, ch) in emu.sent if (t is None) or t['frame_counter'] == BAD_FC)
    acct = c.get('requests', -1) - c.get('results', 0) - c.get('lost', 0)
    ok = (r['rc'] == 0 and len(rd) == count and inorder and not anybad and
          (counted >= 1 if expect_faults else True) and acct in (0, 1))
    d = 'rc=%s t=%.1fs delivered=%d/%d exact=%s bad_delivered=%s faulty_replies_sent=%d counters=%s req-res-lost=%s' % (
        r['rc'], r['dt'], len(rd), count, inorder, anybad, nfault, cnt, acct)
    if not ok:
        fb = [ch for (n, a, t, ch) in emu.sent if t is not None and t['frame_counter'] == BAD_FC][:1]
        d += '\n   cmd: %s\n   stdout: %s\n   stderr: %s\n   faulty bytes sent: %s' % (
            r['cmd'], r['out'].strip()[:1500], r['err'].strip()[:900], [[c.hex(' ') for c in x] for x in fb])
    check(name, ok, d)

TESTS = {}
def test(f): TESTS[f.__name__] = f; return f

def fault_test(name, faulty, counter_keys, count=4, nstars=3, period=2):
    """request n with n%period==1: attempt 0 gets faulty(req, emu) -> chunks; everything else good"""
    def pol(req, emu):
        if req['n'] % period == 1 and req['attempt'] == 0:
            ch = faulty(req, emu)
            if ch is None: return None
            return ch, dict(frame_counter=BAD_FC)
        return emu.good(req)
    e = St16Emu(policy=pol, nstars=nstars)
    r = run(e, count)
    eval_run(name, e, r, count, counter_keys)
    return e, r

@test
def request_framing():
    e = St16Emu(); r = run(e, 3)
    raw = bytes(e.rxraw)
    frames = split_frames(raw)
    okcrc = all(parse(f)['crc_ok'] for f in frames) and not e.bad_req
    starts = raw.startswith(b'\xc0') and raw.endswith(b'\xc0')
    fields = all(q['dest'] == 0x51 and q['src'] == 0x11 and q['poll'] and not q['ack'] for q in e.reqs)
    Bs = [q['B'] for q in e.reqs]
    toggles = all(Bs[i] != Bs[i + 1] for i in range(len(Bs) - 1))
    # byte-by-byte check of the first request against my own encoder
    q = e.reqs[0]
    mine = frame(0x51, 0x11, q['ctrl'], q['data'])
    check('st16.request_framing: C0|51|11|ctrl|data|crc_lo|crc_hi|C0, CRC-16/MCRF4XX LE, poll bit, B toggles per new request',
          okcrc and starts and fields and toggles and mine == b'\xc0' + frames[0] + b'\xc0',
          'first request %s == my encoding %s; ctrl=0x%02X code=0x%02X data=%s; B sequence %s' % (
              (b'\xc0' + frames[0] + b'\xc0').hex(' '), mine.hex(' '), q['ctrl'], q['code'], q['data'].hex(), Bs))

@test
def clean_3stars():
    e = St16Emu(nstars=3); r = run(e, 5)
    eval_run('st16.clean_3_stars: 5 results equal to what was sent (ids, f32 vectors, mags, q_si, times)', e, r, 5, [], expect_faults=False)

@test
def clean_20stars():
    e = St16Emu(nstars=20); r = run(e, 4)
    eval_run('st16.clean_20_stars (2 fragments)', e, r, 4, [], expect_faults=False)

@test
def clean_64stars():
    e = St16Emu(nstars=64); r = run(e, 3)
    eval_run('st16.clean_64_stars (6 fragments)', e, r, 3, [], expect_faults=False)

@test
def clean_0stars():
    e = St16Emu(nstars=0); r = run(e, 3)
    eval_run('st16.clean_0_stars', e, r, 3, [], expect_faults=False)

@test
def crc_escaped():
    # choose exposure_us so that the CRC low or high byte is C0 or DB (CRC bytes must be escaped too)
    def pol(req, emu):
        for ex in range(100000, 200000):
            rec, truth = make_result(req['n'] * 10 + req['attempt'], nstars=2, exposure_us=ex)
            fr = fragments(rec)[0]
            ctrl = req['code'] | (0x40 if req['B'] else 0) | 0x20 | 0x80
            c = crc16_mcrf4xx(bytes([0x11, 0x51, ctrl]) + fr)
            if (c & 0xFF) in (0xC0, 0xDB) or (c >> 8) in (0xC0, 0xDB):
                return [frame(0x11, 0x51, ctrl, fr)], truth
    e = St16Emu(policy=pol); r = run(e, 3)
    eval_run('st16.clean_with_escaped_CRC_bytes', e, r, 3, [], expect_faults=False)
    print('   e.g. sent', e.sent[0][3][0][-8:].hex(' '))

def bad_frames(req, rec, **kw):
    return reply_frames(req, rec, **kw)

@test
def bad_crc():
    def f(req, emu):
        fr = bad_frames(req, bad_record()[0])[0]
        return [fr[:-3] + bytes([fr[-3] ^ 0x01]) + fr[-2:]] if fr[-3] not in (0xC0 ^ 1, 0xDB ^ 1, 0xDC, 0xDD) else [fr[:-2] + bytes([fr[-2] ^ 1]) + fr[-1:]]
    fault_test('st16.bad_crc (CRC byte ^0x01) not delivered, counted', f, ['crc_errors'])

@test
def bad_crc_data_flip_fragment2():
    def f(req, emu):
        frs = bad_frames(req, bad_record(nstars=20)[0])
        x = bytearray(frs[1]); x[10] ^= 0x04            # flip a bit in fragment 1's data, CRC left stale
        return [frs[0], bytes(x)]
    fault_test('st16.bad_crc_in_2nd_fragment (data bit flipped)', f, ['crc_errors', 'fragment_errors'], nstars=20)

@test
def invalid_escape_lenient_crc_ok():
    # encode a 0x00 data byte as DB 00 (invalid escape); a lenient decoder that maps DB xx -> xx would see a valid CRC
    def f(req, emu):
        fr = bad_frames(req, bad_record()[0])[0]
        i = fr.index(b'\x00', 6)
        return [fr[:i] + b'\xdb' + fr[i:]]
    fault_test('st16.invalid_escape DB 00 (CRC valid if escape ignored)', f, ['framing_errors'])

@test
def invalid_escape_db_c0():
    # FESC directly followed by FEND
    def f(req, emu):
        fr = bad_frames(req, bad_record()[0])[0]
        return [fr[:-1] + b'\xdb\xc0']
    fault_test('st16.invalid_escape DB at end of frame (DB C0)', f, ['framing_errors', 'crc_errors'])

@test
def invalid_escape_db_db():
    def f(req, emu):
        fr = bad_frames(req, bad_record()[0])[0]
        return [fr[:8] + b'\xdb\xdb' + fr[8:]]
    fault_test('st16.invalid_escape DB DB', f, ['framing_errors'])

@test
def runt_3():
    fault_test('st16.runt_frame 3 bytes (C0 11 51 E7 C0)', lambda req, emu: [bytes([0xC0, 0x11, 0x51, 0xE7 if req['B'] else 0xA7, 0xC0])], ['runts', 'framing_errors'])

@test
def runt_4():
    fault_test('st16.runt_frame 4 bytes', lambda req, emu: [bytes([0xC0, 0x11, 0x51, 0xE7 if req['B'] else 0xA7, 0x12, 0xC0])], ['runts', 'framing_errors'])

@test
def runt_valid_crc_no_data():
    # 5 bytes with a correct CRC but no data at all (no fragment index)
    def f(req, emu):
        ctrl = req['code'] | (0x40 if req['B'] else 0) | 0xA0
        return [frame(0x11, 0x51, ctrl, b'')]
    e, r = fault_test('st16.reply_without_data (valid CRC, no fragment index)', f, ['runts', 'fragment_errors', 'bad_results'])

@test
def nak():
    fault_test('st16.ACK_bit_clear (NAK) with a CRC-valid record', lambda req, emu: bad_frames(req, bad_record()[0], ack=False), ['naks'])

@test
def nak_multiframe():
    fault_test('st16.ACK_clear_on_one_fragment_only', lambda req, emu: (lambda frs: [frs[0], reply_frames(req, bad_record(nstars=20)[0], ack=False)[1]])(bad_frames(req, bad_record(nstars=20)[0])), ['naks', 'fragment_errors'], nstars=20)

@test
def b_not_echoed():
    fault_test('st16.B_bit_not_echoed (CRC-valid record)', lambda req, emu: bad_frames(req, bad_record()[0], B=not req['B']), ['stale_replies'])

@test
def wrong_code():
    fault_test('st16.reply_with_wrong_command_code (PING)', lambda req, emu: bad_frames(req, bad_record()[0], code=0x00), ['misaddressed', 'stale_replies', 'fragment_errors', 'bad_results'])

@test
def wrong_dest():
    fault_test('st16.reply_to_wrong_dest 0x12', lambda req, emu: bad_frames(req, bad_record()[0], dest=0x12), ['misaddressed'])

@test
def wrong_src():
    fault_test('st16.reply_from_wrong_src 0x52', lambda req, emu: bad_frames(req, bad_record()[0], src=0x52), ['misaddressed'])

@test
def poll_bit_reply_never_final():
    fault_test('st16.reply_never_final (bit7 clear), then retry', lambda req, emu: bad_frames(req, bad_record()[0], final_last=False), ['fragment_errors', 'timeouts'])

@test
def missing_fragment():
    def f(req, emu):
        frs = reply_frames(req, bad_record(nstars=20)[0], frag_size=150)   # 452 B -> 4 fragments
        return [frs[0], frs[2], frs[3]]
    fault_test('st16.missing_fragment (0,2,3 final)', f, ['fragment_errors'], nstars=20)

@test
def duplicate_fragment():
    # fragment 0 of record A, fragment 0 of record B, fragment 1 of record B (final): must give B exactly or
    # nothing -- never A's header/first stars joined to B's tail.  A and B both carry BAD_FC, so check by content.
    def f(req, emu):
        A = bad_frames(req, bad_record(nstars=20)[0])
        recB, tB = make_result(55, nstars=20, frame_counter=BAD_FC, exposure_us=123456)
        B = bad_frames(req, recB)
        emu._B = tB
        return [A[0], B[0], B[1]]
    def pol(req, emu):
        if req['n'] % 2 == 1 and req['attempt'] == 0:
            return f(req, emu), dict(frame_counter=BAD_FC)
        return emu.good(req)
    e = St16Emu(policy=pol, nstars=20); r = run(e, 4)
    rd = [x for x in r['readings'] if x.get('frame_counter') == BAD_FC]
    ok = r['rc'] == 0 and all(same(x, e._B) for x in rd)
    check('st16.duplicate_fragment0 from another record (A0,B0,B1 final): B exactly or dropped, never a mix', ok,
          'rc=%s delivered_dup=%d all_equal_B=%s counters=%s' % (r['rc'], len(rd), all(same(x, e._B) for x in rd), json.dumps(r['counters'])))
    # also: fragment 1 first then fragment 0 (out of order)
    def pol2(req, emu):
        if req['n'] % 2 == 1 and req['attempt'] == 0:
            A = bad_frames(req, bad_record(nstars=20)[0])
            return [A[1], A[0]], dict(frame_counter=BAD_FC)
        return emu.good(req)
    e = St16Emu(policy=pol2, nstars=20); r = run(e, 4)
    eval_run('st16.fragments_out_of_order (1 final, then 0)', e, r, 4, ['fragment_errors', 'timeouts'])

def bad_rec_test(name, **kw):
    fault_test(name, lambda req, emu: bad_frames(req, bad_record(**kw)[0]), ['bad_results'])

@test
def rec_version():
    bad_rec_test('st16.record_version_2', version=2)

@test
def rec_nstars_mismatch():
    bad_rec_test('st16.record_n_stars=5_but_3_present', n_stars_field=5)

@test
def rec_nstars_short():
    bad_rec_test('st16.record_n_stars=2_but_3_present (extra bytes)', n_stars_field=2)

@test
def rec_quat():
    bad_rec_test('st16.record_quaternion_norm_1.01', q=[1.01, 0, 0, 0])

@test
def rec_quat_nan():
    bad_rec_test('st16.record_quaternion_NaN', q=[float('nan'), 0, 0, 1])

@test
def rec_star_norm():
    bad_rec_test('st16.record_star_vector_norm_1.1', stars=[(5, [0.0, 0.0, 1.1], 2.0)])

@test
def rec_star_nan():
    bad_rec_test('st16.record_star_vector_NaN', stars=[(5, [float('nan'), 0.0, 1.0], 2.0)])

@test
def rec_mag():
    bad_rec_test('st16.record_magnitude_30', stars=[(5, [0.0, 0.0, 1.0], 30.0)])

@test
def rec_mag_inf():
    bad_rec_test('st16.record_magnitude_inf', stars=[(5, [0.0, 0.0, 1.0], float('inf'))])

@test
def rec_65_stars():
    fault_test('st16.record_65_stars (> 64)', lambda req, emu: bad_frames(req, bad_record(stars=[(5 + i, [0.0, 0.0, 1.0], 2.0) for i in range(65)])[0]), ['bad_results', 'fragment_errors', 'overlong'])

@test
def rec_truncated_header():
    def f(req, emu):
        return bad_frames(req, bad_record()[0][:30])
    fault_test('st16.record_truncated_to_30_bytes', f, ['bad_results'])

@test
def overlong():
    def f(req, emu):
        ctrl = req['code'] | (0x40 if req['B'] else 0) | 0xA0
        return [frame(0x11, 0x51, ctrl, b'\x00' + bytes(range(256)) * 2)]
    fault_test('st16.overlong_frame 513 data bytes (valid CRC)', f, ['overlong'])

@test
def overlong_no_fend():
    fault_test('st16.5000_bytes_without_FEND', lambda req, emu: [b'\x55' * 5000], ['overlong', 'garbage_bytes', 'framing_errors', 'crc_errors'])

@test
def truncated_frame():
    def f(req, emu):
        fr = bad_frames(req, bad_record()[0])[0]
        return [fr[:len(fr) // 2]]
    fault_test('st16.truncated_frame (first half, no closing FEND)', f, ['crc_errors', 'framing_errors', 'runts', 'timeouts'])

@test
def garbage_before_good():
    def pol(req, emu):
        ch, t = emu.good(req)
        return [b'\x13\x37\xfe\xff\x00\x55garbage'] + ch, t
    e = St16Emu(policy=pol); r = run(e, 3)
    eval_run('st16.garbage_bytes_before_each_good_reply: results exact, garbage counted', e, r, 3, ['garbage_bytes'])

@test
def silent():
    e = St16Emu(policy=lambda req, emu: None); r = run(e, 2, idle=3.0)
    c = r['counters'] or {}
    ok = r['rc'] not in (0, 'TIMEOUT') and not r['readings'] and r['dt'] < 20 and (c.get('lost', 0) > 0 or c.get('timeouts', 0) > 0)
    check('st16.silent_tracker: exit non-zero with reason, lost/timeouts counted, no hang', ok,
          'rc=%s t=%.1fs stderr=%s' % (r['rc'], r['dt'], r['err'].strip()[:500]))

@test
def stale_late_reply():
    # request n odd: attempt 0 silent; attempt 1 first gets a late reply carrying the *previous* request's B bit, then a good one
    def pol(req, emu):
        if req['n'] % 2 == 1 and req['attempt'] == 0:
            return None
        if req['n'] % 2 == 1 and req['attempt'] == 1:
            stale = reply_frames(req, bad_record()[0], B=not req['B'])
            ch, t = emu.good(req)
            emu.sent.append((req['n'], -1, dict(frame_counter=BAD_FC), stale))
            return stale + ch, t
        return emu.good(req)
    e = St16Emu(policy=pol); r = run(e, 4)
    eval_run('st16.late_reply_of_previous_command_before_good_one', e, r, 4, ['stale_replies'])

@test
def mixed():
    faults = [lambda req: [frame(0x11, 0x51, 0xE7, b'\x00\x01')[:-3] + b'\x00\x00\xc0'],
              lambda req: reply_frames(req, bad_record()[0], ack=False),
              lambda req: reply_frames(req, bad_record()[0], B=not req['B']),
              lambda req: [b'\xc0\x11\x51\xc0'],
              lambda req: None,
              lambda req: reply_frames(req, bad_record(version=3)[0])]
    def pol(req, emu):
        if req['n'] % 2 == 1 and req['attempt'] == 0:
            ch = faults[(req['n'] // 2) % len(faults)](req)
            return None if ch is None else (ch, dict(frame_counter=BAD_FC))
        return emu.good(req)
    e = St16Emu(policy=pol, nstars=10); r = run(e, 12, idle=6)
    eval_run('st16.mixed_faults_run (12 results)', e, r, 12, ['crc_errors', 'naks', 'stale_replies', 'runts', 'timeouts', 'bad_results'])
    print('   counters:', json.dumps(r['counters']))

@test
def hangup():
    import threading, os
    e = St16Emu()
    def killer():
        while len([x for x in e.sent if x[2]]) < 2: time.sleep(0.01)
        time.sleep(0.05); e.stop_ev.set(); time.sleep(0.1)
        os.close(e.master); os.close(e.slave)
    e.start(); threading.Thread(target=killer, daemon=True).start()
    r = run_probe(['--st16', e.path, '--count', '5', '--idle-timeout-s', '3'], timeout=60)
    rd = r['readings']
    goods = [t for (n, a, t, ch) in e.sent if t]
    ok = r['rc'] not in (0, 'TIMEOUT') and r['rc'] >= 0 and len(rd) == 2 and all(same(rd[i], goods[i]) for i in range(2)) and r['dt'] < 20
    check('st16.pty_hangup_after_2: 2 exact results, then reported (no crash/hang)', ok,
          'rc=%s t=%.1fs n=%d stderr=%s' % (r['rc'], r['dt'], len(rd), r['err'].strip()[:500]))

if __name__ == '__main__':
    print('CRC-16/MCRF4XX check("123456789") = 0x%04X (expect 0x6F91)' % crc16_mcrf4xx(b'123456789'))
    check('st16.own_crc_check_value', crc16_mcrf4xx(b'123456789') == 0x6F91)
    names = sys.argv[1:] or list(TESTS)
    for n in names:
        try:
            TESTS[n]()
        except Exception as ex:
            import traceback; traceback.print_exc()
            check('st16.' + n, False, 'harness exception %r' % ex)
    print('\nSUMMARY: %d PASS, %d FAIL' % (sum(1 for r in RESULTS if r[1]), sum(1 for r in RESULTS if not r[1])))
    sys.exit(0 if RESULTS and all(r[1] for r in RESULTS) else 1)
