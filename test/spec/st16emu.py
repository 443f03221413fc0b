#!/usr/bin/python3
"""ST-16RT NSP emulator from docs/sensors.md + the documented result layout (st16rt_wire.hpp comment).
policy(req_index, attempt_frame, emu) -> list of raw bytes chunks to send (or None for silence)."""
import os, pty, tty, select, threading, time, struct, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nsp import *
import numpy as np

HOST, TRK = 0x11, 0x51

def f32(x): return float(np.float32(x))

def unit(v):
    v = np.array(v, float); return v / np.linalg.norm(v)

def make_result(n, nstars=3, frame_counter=None, t_us=None, exposure_us=None, q=None, stars=None,
                version=1, flags=1, reserved=0, n_stars_field=None):
    if frame_counter is None: frame_counter = 1000 + n
    if t_us is None: t_us = 1622520720000000 + 250000 * n
    if exposure_us is None: exposure_us = 100000 + n
    if q is None:
        q = unit([0.9 + 0.01 * n, 0.1, -0.2, 0.3 + 0.001 * n])
    if stars is None:
        stars = []
        for i in range(nstars):
            v = unit([0.01 * (i + 1) - 0.05, -0.02 + 0.003 * i + 0.0001 * n, 1.0])
            stars.append((10000 + 37 * i + n, [f32(c) for c in v], f32(1.5 + 0.25 * (i % 40))))
    b = struct.pack('<BBBBIqI', version, flags, len(stars) if n_stars_field is None else n_stars_field,
                    reserved, frame_counter & 0xFFFFFFFF, t_us, exposure_us)
    b += struct.pack('<4d', *q)
    for (sid, v, mag) in stars:
        b += struct.pack('<I4f', sid, v[0], v[1], v[2], mag)
    truth = dict(frame_counter=frame_counter, t_exposure_us=t_us, exposure_us=exposure_us,
                 q_si=list(map(float, q)), stars=[dict(id=s[0], v=list(s[1]), mag=s[2]) for s in stars])
    return b, truth

def fragments(rec, size=240):
    return [bytes([i]) + rec[k:k + size] for i, k in enumerate(range(0, max(len(rec), 1), size))]

def reply_frames(req, rec, ack=True, B=None, code=None, final_last=True, dest=HOST, src=TRK, frag_size=240):
    """good reply frames for request dict req (parsed)."""
    Bbit = (0x40 if req['B'] else 0) if B is None else (0x40 if B else 0)
    c = req['code'] if code is None else code
    frs = fragments(rec, frag_size)
    out = []
    for i, d in enumerate(frs):
        ctrl = c | Bbit | (0x20 if ack else 0) | (0x80 if (final_last and i == len(frs) - 1) else 0)
        out.append(frame(dest, src, ctrl, d))
    return out

class St16Emu(threading.Thread):
    def __init__(self, policy=None, nstars=3):
        super().__init__(daemon=True)
        self.master, self.slave = pty.openpty(); tty.setraw(self.slave)
        self.path = os.ttyname(self.slave)
        self.policy = policy; self.nstars = nstars
        self.rx = bytearray(); self.rxraw = bytearray()
        self.reqs = []        # parsed requests
        self.sent = []        # (req_index, B, truth or None, [chunks])
        self.lastB = None; self.newreq = -1
        self.stop_ev = threading.Event()
        self.bad_req = []

    def tx(self, chunks):
        for c in chunks:
            os.write(self.master, c)

    def on_request(self, content):
        try:
            req = parse(content)
        except Exception as ex:
            self.bad_req.append((content, repr(ex))); return
        self.reqs.append(req)
        if req['B'] != self.lastB:
            self.newreq += 1; self.lastB = req['B']; req['attempt'] = 0
        else:
            req['attempt'] = self.reqs[-2]['attempt'] + 1 if len(self.reqs) > 1 else 0
        req['n'] = self.newreq
        if self.policy:
            r = self.policy(req, self)
            if r is None:
                self.sent.append((req['n'], req['attempt'], None, None)); return
            chunks, truth = r
        else:
            chunks, truth = self.good(req)
        self.sent.append((req['n'], req['attempt'], truth, chunks))
        self.tx(chunks)

    def good(self, req, **kw):
        rec, truth = make_result(req['n'] * 10 + req['attempt'], nstars=self.nstars, **kw)
        return reply_frames(req, rec), truth

    def run(self):
        while not self.stop_ev.is_set():
            r, _, _ = select.select([self.master], [], [], 0.02)
            if not r: continue
            try: d = os.read(self.master, 4096)
            except OSError: continue
            self.rxraw += d; self.rx += d
            while True:
                try:
                    a = self.rx.index(FEND)
                    b = self.rx.index(FEND, a + 1)
                except ValueError:
                    break
                content = bytes(self.rx[a + 1:b])
                if not content:               # empty frame (FEND FEND): treat second FEND as start
                    del self.rx[:a + 1]; continue
                del self.rx[:b + 1]
                self.on_request(content)

    def stop(self):
        self.stop_ev.set(); self.join(2)
        os.close(self.master); os.close(self.slave)
