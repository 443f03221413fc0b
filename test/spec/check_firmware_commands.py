#!/usr/bin/python3
"""Conformance checks for the firmware's command link against app/protocol/PROTOCOL.md alone:
GET_SETTINGS (SETTINGS, CALIBRATION_COV parts 0 and 1, ACK), settings_crc (ACK and STATUS),
SET_CALIBRATION_COV (0x1D: two-part upload, refusals, clear form), SET_CALIBRATION clearing the
covariance, and the covariance kept across a restart. Frames are built by proto.py (COBS, CRC-32C)
and spoken over the TCP link of the firmware's Linux host build ($DSS_FIRMWARE_HOST)."""
import atexit, math, os, shutil, signal, socket, struct, subprocess, sys, tempfile, time
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from proto import crc32c, cobs_decode, frame

FW = os.environ['DSS_FIRMWARE_HOST']  # the firmware host build under test (set by ctest)
WD = tempfile.mkdtemp(prefix='dss-spec-fwcmd-')
atexit.register(shutil.rmtree, WD, True)
RESULTS = []

# Message / command ids (PROTOCOL.md)
STATUS, ACK, NAK, SETTINGS, CAL_COV = 0x02, 0x03, 0x04, 0x05, 0x08
SET_TIME, SET_CALIBRATION, SET_CAL_COV, GET_SETTINGS = 0x10, 0x13, 0x1D, 0x1E
# NAK reasons
BAD_LENGTH, OUT_OF_RANGE, NOT_FINITE, INCONSISTENT = 5, 6, 7, 8
REASONS = {1: 'bad_crc', 2: 'bad_framing', 3: 'bad_version', 4: 'unknown_command', 5: 'bad_length',
           6: 'out_of_range', 7: 'not_finite', 8: 'inconsistent', 9: 'storage_failed'}
N = 14            # calibration parameters covered by the covariance (SET_CALIBRATION fields 0-13)
NE = N * (N + 1) // 2   # 105 packed entries
P0 = 53           # entries in part 0 (0-52); part 1 has 53-104
# Half-range of SET_CALIBRATION's field i (row i of L): r_x, r_y 0.2; dt_s 60; dphi 0.01; S 0.5;
# K_S 0.01; K_Z 1e-3.
HALF = [0.2] * 6 + [60.0, 0.01, 0.5, 0.5, 0.01, 0.01, 1e-3, 1e-3]


def check(name, ok, detail=""):
    RESULTS.append((name, bool(ok), detail))
    print(("PASS " if ok else "FAIL ") + name + ("  -- " + detail if detail and not ok else ""), flush=True)


def info(text):
    print("INFO " + text, flush=True)


def idx(i, j):
    return i * (i + 1) // 2 + j


def row_of(k):
    for i in range(N):
        if idx(i, 0) <= k <= idx(i, i):
            return i
    raise ValueError(k)


def f32bits(x):
    return struct.pack('<f', x)


def make_factor(scale=1.0):
    """A lower-triangular factor well inside every row's range: diagonal 0.3 of the half-range,
    off-diagonals small signed fractions of it. Returned as 105 f32 byte strings (exact bits)."""
    ent = []
    for i in range(N):
        for j in range(i + 1):
            if i == j:
                v = 0.3 * HALF[i] * scale
            else:
                v = HALF[i] * scale * (0.01 * ((i * 7 + j * 3) % 11) - 0.05)
            ent.append(f32bits(v))
    assert len(ent) == NE
    return ent


def part0_payload(ent):
    return bytes([0]) + b''.join(ent[:P0])


def part1_payload(ent):
    return bytes([1]) + b''.join(ent[P0:])


def fmt_bytes(b, n=24):
    h = b.hex()
    return h if len(b) <= n else h[:2 * n] + '...(%d bytes)' % len(b)


class Firmware:
    """One run of the firmware host build on a storage file, with a TCP connection to its link."""

    def __init__(self, storage, tag):
        self.storage = storage
        self.out = os.path.join(WD, tag + '.out')
        self.err = os.path.join(WD, tag + '.err')
        self.proc = subprocess.Popen([FW, '--tracker', 'listen:0', '--inclinometer', 'listen:0',
                                      '--link', 'listen:0', '--storage', storage, '--duration-s', '120'],
                                     stdout=open(self.out, 'wb'), stderr=open(self.err, 'wb'))
        port = None
        t0 = time.time()
        while time.time() - t0 < 15 and port is None:
            for l in open(self.out, 'rb').read().decode('utf-8', 'replace').splitlines():
                if l.startswith('link tcp'):
                    port = int(l.split()[2].rsplit(':', 1)[1])
            if port is None:
                if self.proc.poll() is not None:
                    break
                time.sleep(0.05)
        if port is None:
            self.stop()
            raise RuntimeError('firmware did not print "link tcp HOST:PORT"; stderr: %s'
                               % open(self.err, 'rb').read()[-400:])
        self.sock = None
        for _ in range(100):
            try:
                self.sock = socket.create_connection(('127.0.0.1', port), timeout=2)
                break
            except OSError:
                time.sleep(0.05)
        if self.sock is None:
            self.stop()
            raise RuntimeError('cannot connect to the link port %d' % port)
        self.buf = bytearray()
        self.seq = 100
        self.bad_rx = 0

    def stop(self):
        try:
            if getattr(self, 'sock', None):
                self.sock.close()
        except OSError:
            pass
        self.sock = None
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()

    def send(self, msg_id, payload):
        self.seq = (self.seq + 1) & 0xFFFF
        self.sock.sendall(frame(msg_id, self.seq, payload))
        return self.seq

    def recv_frame(self, deadline):
        """Next decoded frame (msg_id, seq, payload) or None at the deadline."""
        while True:
            z = self.buf.find(0)
            if z >= 0:
                enc = bytes(self.buf[:z])
                del self.buf[:z + 1]
                if not enc:
                    continue
                try:
                    d = cobs_decode(enc)
                except Exception:
                    self.bad_rx += 1
                    continue
                if len(d) < 8 or struct.unpack('<I', d[-4:])[0] != crc32c(d[:-4]) or d[0] != 1:
                    self.bad_rx += 1
                    continue
                return d[1], struct.unpack('<H', d[2:4])[0], d[4:-4]
            left = deadline - time.time()
            if left <= 0:
                return None
            self.sock.settimeout(left)
            try:
                chunk = self.sock.recv(65536)
            except socket.timeout:
                return None
            if not chunk:
                raise RuntimeError('the firmware closed the link')
            self.buf += chunk

    def command(self, msg_id, payload, timeout=5.0):
        """Send a command; return (frames before its reply, ('ack', payload) or ('nak', payload) or
        None). STATUS frames are kept aside in self.last_status."""
        seq = self.send(msg_id, payload)
        deadline = time.time() + timeout
        before = []
        while True:
            f = self.recv_frame(deadline)
            if f is None:
                return before, None, seq
            mid, fseq, p = f
            if mid == STATUS:
                self.last_status = p
                continue
            if mid in (ACK, NAK) and len(p) >= 3 and p[0] == msg_id and struct.unpack('<H', p[1:3])[0] == seq:
                return before, ('ack' if mid == ACK else 'nak', p), seq
            before.append(f)

    def status(self, timeout=3.5):
        deadline = time.time() + timeout
        while True:
            f = self.recv_frame(deadline)
            if f is None:
                return None
            if f[0] == STATUS:
                return f[2]


class Readback:
    """GET_SETTINGS' reply, parsed and checked for shape."""

    def __init__(self, fw):
        before, reply, seq = fw.command(GET_SETTINGS, b'')
        self.frames = before
        self.reply = reply
        self.problems = []
        self.settings = None
        self.parts = {}
        self.ack_crc = None
        before = [f for f in before if f[0] in (SETTINGS, CAL_COV)]   # others (FAULT, ...) are not ours
        self.frames = before
        order = [f[0] for f in before]
        if reply is None:
            self.problems.append('no ACK/NAK to GET_SETTINGS (seq %d) within 5 s; frames seen: %s'
                                 % (seq, [hex(m) for m in order]))
            return
        kind, p = reply
        if kind != 'ack':
            self.problems.append('GET_SETTINGS NAKed: %s' % fmt_bytes(p))
            return
        if len(p) != 7:
            self.problems.append('ACK payload %d bytes, not 7: %s' % (len(p), p.hex()))
        else:
            self.ack_crc = struct.unpack('<I', p[3:7])[0]
        if order != [SETTINGS, CAL_COV, CAL_COV]:
            self.problems.append('frames before the ACK are %s, not [0x05, 0x08, 0x08]' % [hex(m) for m in order])
        for mid, _, pl in before:
            if mid == SETTINGS:
                if len(pl) != 398:
                    self.problems.append('SETTINGS payload %d bytes, not 398' % len(pl))
                self.settings = pl
            elif mid == CAL_COV:
                if len(pl) < 2:
                    self.problems.append('CALIBRATION_COV payload of %d bytes' % len(pl))
                    continue
                self.parts[pl[0]] = pl
        cov = [f[2] for f in before if f[0] == CAL_COV]
        if len(cov) == 2:
            if cov[0][:1] != b'\x00' or cov[1][:1] != b'\x01':
                self.problems.append('CALIBRATION_COV part bytes are %d, %d (expected 0 then 1)'
                                     % (cov[0][0], cov[1][0]))
            if len(cov[0]) != 214:
                self.problems.append('CALIBRATION_COV part 0 payload %d bytes, not 214' % len(cov[0]))
            if len(cov[1]) != 210:
                self.problems.append('CALIBRATION_COV part 1 payload %d bytes, not 210' % len(cov[1]))
            if cov[0][1:2] != cov[1][1:2]:
                self.problems.append('present bytes differ between parts: %d, %d' % (cov[0][1], cov[1][1]))
            if cov[0][1] not in (0, 1):
                self.problems.append('present byte %d' % cov[0][1])

    @property
    def ok(self):
        return not self.problems

    def present(self):
        return self.parts[0][1] if 0 in self.parts else None

    def entries(self):
        """105 entries as raw 4-byte strings."""
        if 0 not in self.parts or 1 not in self.parts:
            return None
        raw = self.parts[0][2:] + self.parts[1][2:]
        return [raw[4 * k:4 * k + 4] for k in range(len(raw) // 4)]

    def group(self):
        """The 421-byte covariance group: present then the 105 f32 entries."""
        e = self.entries()
        if e is None:
            return None
        return bytes([self.present()]) + b''.join(e)

    def expected_crc(self):
        g = self.group()
        if self.settings is None or g is None:
            return None
        return crc32c(self.settings + g)

    def state(self):
        """What a refusal must leave unchanged."""
        return (self.settings, self.group(), self.ack_crc)


def ack_crc_of(reply):
    if reply and reply[0] == 'ack' and len(reply[1]) == 7:
        return struct.unpack('<I', reply[1][3:7])[0]
    return None


def describe(reply):
    if reply is None:
        return 'no reply'
    kind, p = reply
    if kind == 'nak' and len(p) == 5:
        return 'NAK %s reason %d (%s) field %d [%s]' % (p.hex(), p[3], REASONS.get(p[3], '?'), p[4], p.hex())
    return '%s %s' % (kind.upper(), p.hex())


def run_group(name, fn, *args):
    try:
        fn(*args)
    except Exception as e:  # one failing group must not stop the others
        import traceback
        check(name + ': ran to the end', False, '%s: %s | %s' % (type(e).__name__, e,
                                                                  traceback.format_exc().splitlines()[-3:]))


def fresh(tag):
    st = os.path.join(WD, tag + '.store')
    if os.path.exists(st):
        os.remove(st)
    return Firmware(st, tag), st


def upload(fw, ent):
    """Part 0 then part 1; returns both replies."""
    _, r0, _ = fw.command(SET_CAL_COV, part0_payload(ent))
    _, r1, _ = fw.command(SET_CAL_COV, part1_payload(ent))
    return r0, r1


# ---------------------------------------------------------------------------------------------
def g1_defaults():
    fw, _ = fresh('g1')
    try:
        rb = Readback(fw)
        check('C1a GET_SETTINGS -> SETTINGS (398 B), CALIBRATION_COV part 0 (214 B), part 1 (210 B), then ACK '
              'of 0x1E with its sequence', rb.ok, '; '.join(rb.problems))
        e = rb.entries()
        ok = rb.present() == 0 and e is not None and len(e) == NE and all(x == b'\0\0\0\0' for x in e)
        nz = [k for k, x in enumerate(e or []) if x != b'\0\0\0\0']
        check('C1b fresh storage: covariance absent (present 0 in both parts, all 105 entries 0)', ok,
              'present=%s, nonzero entries at %s' % (rb.present(), nz[:10]))
        exp = rb.expected_crc()
        check('C2a defaults: ACK settings_crc == CRC-32C(SETTINGS payload || present || 105 f32)',
              exp is not None and rb.ack_crc == exp,
              'ACK crc=%s, computed=%s' % (rb.ack_crc and hex(rb.ack_crc), exp and hex(exp)))
        st = fw.status()
        scrc = struct.unpack('<I', st[20:24])[0] if st and len(st) >= 24 else None
        check('C2b defaults: STATUS settings_crc (offset 20) == ACK settings_crc', st is not None and scrc == rb.ack_crc,
              'STATUS crc=%s, ACK crc=%s' % (scrc and hex(scrc), rb.ack_crc and hex(rb.ack_crc)))
    finally:
        fw.stop()


def g3_upload():
    fw, _ = fresh('g3')
    try:
        base = Readback(fw)
        ent = make_factor()
        # Part 0 alone: ACKed, nothing changes.
        _, r0, _ = fw.command(SET_CAL_COV, part0_payload(ent))
        c0 = ack_crc_of(r0)
        check('C3a part 0 (213 B) is ACKed with the settings_crc unchanged', c0 is not None and c0 == base.ack_crc,
              '%s; crc before %s' % (describe(r0), base.ack_crc and hex(base.ack_crc)))
        st = fw.status()
        scrc = struct.unpack('<I', st[20:24])[0] if st and len(st) >= 24 else None
        check('C3b after a staged part 0: STATUS settings_crc unchanged', scrc == base.ack_crc,
              'STATUS crc=%s, before %s' % (scrc and hex(scrc), base.ack_crc and hex(base.ack_crc)))
        rb = Readback(fw)   # GET_SETTINGS is another command: it discards the staged part 0
        check('C3c after a staged part 0: GET_SETTINGS reads back the same settings, covariance still absent, same CRC',
              rb.ok and rb.state() == base.state() and rb.present() == 0,
              'present=%s, crc %s vs %s; %s' % (rb.present(), rb.ack_crc and hex(rb.ack_crc),
                                                base.ack_crc and hex(base.ack_crc), '; '.join(rb.problems)))
        # The real upload: part 0, then part 1 straight after.
        r0, r1 = upload(fw, ent)
        c1 = ack_crc_of(r1)
        check('C3d part 0 then part 1 (209 B): both ACKed, the part-1 ACK carries a changed settings_crc',
              ack_crc_of(r0) == base.ack_crc and c1 is not None and c1 != base.ack_crc,
              'part 0: %s; part 1: %s; crc before %s' % (describe(r0), describe(r1), base.ack_crc and hex(base.ack_crc)))
        rb = Readback(fw)
        e = rb.entries()
        diff = [k for k in range(NE) if e is None or k >= len(e) or e[k] != ent[k]]
        check('C3e GET_SETTINGS reads back present 1 and exactly the 105 f32 bit patterns sent',
              rb.ok and rb.present() == 1 and not diff,
              'present=%s, differing entries %s (first: sent %s got %s); %s'
              % (rb.present(), diff[:10], diff and ent[diff[0]].hex(),
                 diff and e and diff[0] < len(e) and e[diff[0]].hex(), '; '.join(rb.problems)))
        check('C3f SETTINGS payload itself unchanged by the covariance upload', rb.settings == base.settings,
              'SETTINGS differ')
        exp = rb.expected_crc()
        check('C2c after an upload: ACK settings_crc == CRC-32C(SETTINGS || covariance group) and == the part-1 ACK crc',
              exp is not None and rb.ack_crc == exp == c1,
              'GET ACK crc=%s, computed=%s, part-1 ACK crc=%s' % (rb.ack_crc and hex(rb.ack_crc), exp and hex(exp),
                                                                c1 and hex(c1)))
        st = fw.status()
        scrc = struct.unpack('<I', st[20:24])[0] if st and len(st) >= 24 else None
        check('C2d after an upload: STATUS settings_crc == ACK settings_crc', scrc is not None and scrc == rb.ack_crc,
              'STATUS crc=%s, ACK crc=%s' % (scrc and hex(scrc), rb.ack_crc and hex(rb.ack_crc)))
        # A repeated part 1 completes the same upload again (documented): part 0, part 1, part 1 with no
        # other command between (GET_SETTINGS would be one, and would make the part 1 inconsistent).
        r0, r1 = upload(fw, ent)
        _, r1b, _ = fw.command(SET_CAL_COV, part1_payload(ent))
        rb2 = Readback(fw)
        check('C3g part 0, part 1, part 1 again: the repeat is ACKed with the same settings_crc and leaves the same '
              'covariance', ack_crc_of(r1) == rb.ack_crc and ack_crc_of(r1b) == rb.ack_crc and rb2.state() == rb.state(),
              'part 0: %s; part 1: %s; repeat: %s; crc after %s, before %s'
              % (describe(r0), describe(r1), describe(r1b), rb2.ack_crc and hex(rb2.ack_crc), rb.ack_crc and hex(rb.ack_crc)))
    finally:
        fw.stop()


def refusal(fw, name, base, steps, want_reason, want_field):
    """steps: list of (msg_id, payload); the last one must be NAKed with want_reason/want_field and
    the whole sequence must leave the state of `base` unchanged."""
    replies = []
    for mid, pl in steps:
        _, r, _ = fw.command(mid, pl)
        replies.append(r)
    last = replies[-1]
    ok = last is not None and last[0] == 'nak' and len(last[1]) == 5 and last[1][3] == want_reason \
        and last[1][4] == want_field
    check(name + ': NAK reason %d (%s) field %s' % (want_reason, REASONS[want_reason],
                                                    'none (0xFF)' if want_field == 0xFF else want_field),
          ok, 'got %s; earlier replies %s; command payload %s' % (describe(last), [describe(r) for r in replies[:-1]],
                                                                  fmt_bytes(steps[-1][1])))
    rb = Readback(fw)
    same = rb.ok and rb.state() == base.state()
    what = []
    if rb.settings != base.settings:
        what.append('SETTINGS differ')
    if rb.group() != base.group():
        what.append('covariance group differs (present %s -> %s)' % (base.present(), rb.present()))
    if rb.ack_crc != base.ack_crc:
        what.append('crc %s -> %s' % (base.ack_crc and hex(base.ack_crc), rb.ack_crc and hex(rb.ack_crc)))
    check(name + ': changes nothing (same SETTINGS, covariance group and settings_crc)', same,
          '; '.join(what + rb.problems))
    return rb


def g4_refusals(with_cov):
    tag = 'g4' + ('p' if with_cov else 'a')
    fw, _ = fresh(tag)
    pre = 'C4%s ' % ('p' if with_cov else 'a') + ('(covariance present) ' if with_cov else '(covariance absent) ')
    try:
        good = make_factor()
        if with_cov:
            other = make_factor(0.5)
            r0, r1 = upload(fw, other)
            if ack_crc_of(r1) is None:
                info(pre + 'could not upload a starting covariance (%s / %s): refusals run against it anyway'
                     % (describe(r0), describe(r1)))
        base = Readback(fw)
        if not base.ok:
            check(pre + 'baseline read back', False, '; '.join(base.problems))
        ts = struct.pack('<q', 1622520720 * 1000000)   # SET_TIME 2021-06-01, in range, not stored

        refusal(fw, pre + 'part 1 without a part 0 before it', base,
                [(SET_CAL_COV, part1_payload(good))], INCONSISTENT, 0xFF)
        refusal(fw, pre + 'part 0, SET_TIME, then part 1', base,
                [(SET_CAL_COV, part0_payload(good)), (SET_TIME, ts), (SET_CAL_COV, part1_payload(good))],
                INCONSISTENT, 0xFF)
        refusal(fw, pre + 'part 0, GET_SETTINGS, then part 1', base,
                [(SET_CAL_COV, part0_payload(good)), (GET_SETTINGS, b''), (SET_CAL_COV, part1_payload(good))],
                INCONSISTENT, 0xFF)
        # "any refused one discards a staged part 0": never half of one factor and half of another.
        other_b = make_factor(0.6)
        nan_b = list(other_b); nan_b[idx(2, 1)] = struct.pack('<I', 0x7FC00000)
        refusal(fw, pre + 'part 0 of A, part 0 of B refused (NaN), part 1 of B', base,
                [(SET_CAL_COV, part0_payload(good)), (SET_CAL_COV, part0_payload(nan_b)),
                 (SET_CAL_COV, part1_payload(other_b))], INCONSISTENT, 0xFF)
        refusal(fw, pre + 'part 0 of A, part 0 of B refused for its length (212 B), part 1 of B', base,
                [(SET_CAL_COV, part0_payload(good)), (SET_CAL_COV, part0_payload(other_b)[:212]),
                 (SET_CAL_COV, part1_payload(other_b))], INCONSISTENT, 0xFF)
        refusal(fw, pre + 'part 0, part 1 refused for its length (213 B), part 1', base,
                [(SET_CAL_COV, part0_payload(good)), (SET_CAL_COV, part1_payload(good) + b'\0' * 4),
                 (SET_CAL_COV, part1_payload(good))], INCONSISTENT, 0xFF)
        refusal(fw, pre + 'part 0, SET_TIME refused for its length (7 B), part 1', base,
                [(SET_CAL_COV, part0_payload(good)), (SET_TIME, b'\0' * 7), (SET_CAL_COV, part1_payload(good))],
                INCONSISTENT, 0xFF)
        # "judged on the float's value": the float nearest 0.2 is 0.2000000030, beyond row 1's 0.2.
        edge = list(good); edge[idx(1, 0)] = f32bits(0.2)
        refusal(fw, pre + 'f32(0.2) at (1,0), beyond its row\'s half-range as a float', base,
                [(SET_CAL_COV, part0_payload(edge))], OUT_OF_RANGE, 1 + idx(1, 0))
        refusal(fw, pre + 'part byte 3 (payload of the part byte alone)', base,
                [(SET_CAL_COV, b'\x03')], OUT_OF_RANGE, 0)
        # Wrong lengths.
        refusal(fw, pre + 'part 0 with 209 bytes', base,
                [(SET_CAL_COV, part0_payload(good)[:209])], BAD_LENGTH, 0xFF)
        refusal(fw, pre + 'part 0 with 214 bytes', base,
                [(SET_CAL_COV, part0_payload(good) + b'\0')], BAD_LENGTH, 0xFF)
        refusal(fw, pre + 'part 0 then part 1 with 213 bytes', base,
                [(SET_CAL_COV, part0_payload(good)), (SET_CAL_COV, part1_payload(good) + b'\0' * 4)],
                BAD_LENGTH, 0xFF)
        refusal(fw, pre + 'part 2 (clear) with 2 bytes', base,
                [(SET_CAL_COV, b'\x02\x00')], BAD_LENGTH, 0xFF)
        refusal(fw, pre + 'empty payload', base, [(SET_CAL_COV, b'')], BAD_LENGTH, 0xFF)
        # Negative diagonal in part 0: entry (3,3) = 9, field 1 + 9 = 10.
        e = list(good); k = idx(3, 3); e[k] = f32bits(-0.01)
        refusal(fw, pre + 'part 0 with diagonal (3,3) = -0.01 (entry %d)' % k, base,
                [(SET_CAL_COV, part0_payload(e))], OUT_OF_RANGE, 1 + k)
        # Negative diagonal in part 1: entry (11,11) = 77, field 1 + (77 - 53) = 25.
        e = list(good); k = idx(11, 11); e[k] = f32bits(-1e-4)
        refusal(fw, pre + 'part 0 then part 1 with diagonal (11,11) = -1e-4 (entry %d)' % k, base,
                [(SET_CAL_COV, part0_payload(e)), (SET_CAL_COV, part1_payload(e))], OUT_OF_RANGE, 1 + k - P0)
        # Off-diagonal beyond its row's half-range: row 7 (dphi, 0.01): (7,2) = 0.02, entry 30, field 31.
        e = list(good); k = idx(7, 2); e[k] = f32bits(0.02)
        refusal(fw, pre + 'part 0 with off-diagonal (7,2) = 0.02 > 0.01 (entry %d)' % k, base,
                [(SET_CAL_COV, part0_payload(e))], OUT_OF_RANGE, 1 + k)
        # Row 6 (dt_s, 60): (6,1) = -61, entry 22, field 23 (negative side).
        e = list(good); k = idx(6, 1); e[k] = f32bits(-61.0)
        refusal(fw, pre + 'part 0 with off-diagonal (6,1) = -61 < -60 (entry %d)' % k, base,
                [(SET_CAL_COV, part0_payload(e))], OUT_OF_RANGE, 1 + k)
        # Part 1: row 12 (K_Z, 1e-3): (12,5) = 0.002, entry 83, field 1 + 30 = 31.
        e = list(good); k = idx(12, 5); e[k] = f32bits(0.002)
        refusal(fw, pre + 'part 0 then part 1 with off-diagonal (12,5) = 2e-3 > 1e-3 (entry %d)' % k, base,
                [(SET_CAL_COV, part0_payload(e)), (SET_CAL_COV, part1_payload(e))], OUT_OF_RANGE, 1 + k - P0)
        # A row-0 value legal for row 6 but not for row 0: (1,0) = 0.5 > 0.2 (entry 1, field 2).
        e = list(good); k = idx(1, 0); e[k] = f32bits(0.5)
        refusal(fw, pre + 'part 0 with off-diagonal (1,0) = 0.5 > 0.2 (entry %d)' % k, base,
                [(SET_CAL_COV, part0_payload(e))], OUT_OF_RANGE, 1 + k)
        # NaN / Inf.
        e = list(good); k = idx(5, 2); e[k] = struct.pack('<I', 0x7FC00000)
        refusal(fw, pre + 'part 0 with NaN at (5,2) (entry %d)' % k, base,
                [(SET_CAL_COV, part0_payload(e))], NOT_FINITE, 1 + k)
        e = list(good); k = idx(13, 13); e[k] = struct.pack('<I', 0x7F800000)
        refusal(fw, pre + 'part 0 then part 1 with +Inf at (13,13) (entry %d)' % k, base,
                [(SET_CAL_COV, part0_payload(e)), (SET_CAL_COV, part1_payload(e))], NOT_FINITE, 1 + k - P0)
        # Informational: part byte 3 with a part-0-sized payload (which reason wins is not specified).
        _, r, _ = fw.command(SET_CAL_COV, b'\x03' + b''.join(good[:P0]))
        info(pre + 'part byte 3 with 213 bytes: %s' % describe(r))
    finally:
        fw.stop()


def g5_clear():
    fw, _ = fresh('g5')
    try:
        ent = make_factor()
        r0, r1 = upload(fw, ent)
        up = Readback(fw)
        if up.present() != 1:
            info('C5 could not set up a covariance to clear (%s / %s)' % (describe(r0), describe(r1)))
        _, rc, _ = fw.command(SET_CAL_COV, b'\x02')
        rb = Readback(fw)
        e = rb.entries()
        absent = rb.ok and rb.present() == 0 and e is not None and all(x == b'\0\0\0\0' for x in e)
        check('C5a part 2 (payload b"\\x02") is ACKed and removes the covariance (present 0, entries 0)',
              rc is not None and rc[0] == 'ack' and absent,
              '%s; present %s; %s' % (describe(rc), rb.present(), '; '.join(rb.problems)))
        exp = rb.expected_crc()
        check('C5b after the clear: ACK crc == CRC-32C(SETTINGS || group), the clear ACK carries it, '
              'SETTINGS unchanged', exp is not None and rb.ack_crc == exp == ack_crc_of(rc) and rb.settings == up.settings,
              'GET crc %s, computed %s, clear ACK %s' % (rb.ack_crc and hex(rb.ack_crc), exp and hex(exp), describe(rc)))

        # SET_CALIBRATION also removes it.
        r0, r1 = upload(fw, ent)
        up = Readback(fw)
        if up.present() != 1:
            info('C5 could not set up a covariance before SET_CALIBRATION (%s / %s)' % (describe(r0), describe(r1)))
        cal = [0.001, -0.002, 0.0005, 0.0015, 0.001, -0.0007, 0.25, 1e-4, 1.001, 0.999, 1e-4, -2e-4, 1e-5, -2e-5, 21.5]
        calp = struct.pack('<15d', *cal)
        _, rs, _ = fw.command(SET_CALIBRATION, calp)
        rb = Readback(fw)
        e = rb.entries()
        absent = rb.ok and rb.present() == 0 and e is not None and all(x == b'\0\0\0\0' for x in e)
        check('C5c SET_CALIBRATION (in range) is ACKed and removes the covariance (present 0, entries 0)',
              rs is not None and rs[0] == 'ack' and absent,
              '%s; present %s; %s' % (describe(rs), rb.present(), '; '.join(rb.problems)))
        check('C5d SET_CALIBRATION is in use: SETTINGS bytes 0-119 are the sent f64s, calibration_set (byte 120) = 1',
              rb.settings is not None and rb.settings[:120] == calp and rb.settings[120] == 1,
              'SETTINGS[0:121] = %s' % (rb.settings[:121].hex() if rb.settings else None))
        exp = rb.expected_crc()
        check('C5e after SET_CALIBRATION: ACK crc == CRC-32C(SETTINGS || group) == SET_CALIBRATION ACK crc',
              exp is not None and rb.ack_crc == exp == ack_crc_of(rs),
              'GET crc %s, computed %s, SET_CALIBRATION %s' % (rb.ack_crc and hex(rb.ack_crc), exp and hex(exp),
                                                            describe(rs)))
        # A covariance sent after the calibration is kept with it (the documented order).
        r0, r1 = upload(fw, ent)
        rb2 = Readback(fw)
        check('C5f a covariance uploaded after SET_CALIBRATION is in use beside it',
              rb2.present() == 1 and rb2.entries() == ent and rb2.settings == rb.settings,
              'present %s; %s / %s' % (rb2.present(), describe(r0), describe(r1)))
    finally:
        fw.stop()


def g6_persist():
    st = os.path.join(WD, 'g6.store')
    if os.path.exists(st):
        os.remove(st)
    fw = Firmware(st, 'g6a')
    try:
        ent = make_factor(0.7)
        r0, r1 = upload(fw, ent)
        before = Readback(fw)
        check('C6a upload before the restart ACKed and read back', ack_crc_of(r1) is not None and before.present() == 1
              and before.entries() == ent, '%s / %s; present %s' % (describe(r0), describe(r1), before.present()))
    finally:
        fw.stop()
    rc = fw.proc.returncode
    fw = Firmware(st, 'g6b')
    try:
        after = Readback(fw)
        e = after.entries()
        diff = [k for k in range(NE) if e is None or k >= len(e) or e[k] != ent[k]]
        check('C6b after SIGTERM (exit %s) and a restart on the same storage: present 1 and the 105 f32 bits identical'
              % rc, after.ok and after.present() == 1 and not diff,
              'present %s, differing entries %s; %s' % (after.present(), diff[:10], '; '.join(after.problems)))
        check('C6c after the restart: SETTINGS and settings_crc identical to before',
              after.settings == before.settings and after.ack_crc == before.ack_crc and after.ack_crc is not None,
              'crc %s -> %s' % (before.ack_crc and hex(before.ack_crc), after.ack_crc and hex(after.ack_crc)))
        s = fw.status()
        scrc = struct.unpack('<I', s[20:24])[0] if s and len(s) >= 24 else None
        flags = struct.unpack('<H', s[24:26])[0] if s and len(s) >= 26 else None
        check('C6d after the restart: STATUS settings_crc == ACK crc, flag bit 2 (settings loaded from storage) set',
              scrc == after.ack_crc and flags is not None and flags & 4,
              'STATUS crc %s, flags %s' % (scrc and hex(scrc), flags is not None and hex(flags)))
    finally:
        fw.stop()


def g7_edges():
    """Documented edges as checks; undocumented ones only reported (INFO), they decide no pass."""
    fw, _ = fresh('g7')
    try:
        ent = make_factor()
        e = list(ent); e[idx(3, 3)] = f32bits(0.0); e[idx(11, 11)] = f32bits(0.0)
        r0, r1 = upload(fw, e)
        rb = Readback(fw)
        check('C3h diagonal entries of exactly 0 (the range is "diagonal >= 0", inclusive) are accepted and read back',
              ack_crc_of(r0) is not None and ack_crc_of(r1) is not None and rb.entries() == e and rb.present() == 1,
              '%s / %s; present %s' % (describe(r0), describe(r1), rb.present()))
        base = Readback(fw)

        def probe(label, steps):
            rs = [fw.command(mid, pl)[1] for mid, pl in steps]
            after = Readback(fw)
            info('%s: %s; state %s' % (label, ' / '.join(describe(r) for r in rs),
                                       'unchanged' if after.state() == base.state() else
                                       'CHANGED (present %s, crc %s -> %s)' % (after.present(), base.ack_crc and hex(base.ack_crc),
                                                                             after.ack_crc and hex(after.ack_crc))))
            return after

        base = probe('-0.0 on the diagonal (3,3)', [(SET_CAL_COV, part0_payload(list(ent[:idx(3, 3)]) + [struct.pack('<I', 0x80000000)] + list(ent[idx(3, 3) + 1:]))),
                                                     (SET_CAL_COV, part1_payload(ent))])
        # A frame outside 0x10-0x1F gets no reply: sent raw, then part 1.
        _, r0, _ = fw.command(SET_CAL_COV, part0_payload(ent))
        fw.send(0x01, b'\0' * 48)
        time.sleep(0.3)
        _, r1, _ = fw.command(SET_CAL_COV, part1_payload(ent))
        info('part 0, an ignored non-command frame (id 0x01), part 1: %s / %s' % (describe(r0), describe(r1)))
    finally:
        fw.stop()


def main():
    run_group('C1/C2 defaults', g1_defaults)
    run_group('C3 upload', g3_upload)
    run_group('C4 refusals (absent)', g4_refusals, False)
    run_group('C4 refusals (present)', g4_refusals, True)
    run_group('C5 clear', g5_clear)
    run_group('C6 persistence', g6_persist)
    run_group('C3h/INFO edges', g7_edges)
    nfail = sum(1 for r in RESULTS if not r[1])
    print('%d checks, %d failed' % (len(RESULTS), nfail))
    sys.exit(1 if nfail else 0)


if __name__ == '__main__':
    main()
