#!/usr/bin/python3
"""Tuff Tilt Digital emulator written from docs/sensors.md only.

Commands: *ttss<CMD>\r\n.  Replies: SIM `$-00.920,-00.210,030.045,N1212\r\n` (default) or,
after SO-XDR, `$YXXDR,A,<Y>,D,N,A,<X>,D,E,C,<T>,C,T-<sn>*hh\r\n` (NMEA XOR checksum over the chars
between $ and *).  Unknown commands -> `ERR ...`.  XYC-OFF polled, XYC0/1/2 continuous.  Echo of
the command optional.

A `policy(n, emu)` hook decides what is sent for the n-th XY poll (or continuous tick): it returns
bytes to send, or None for silence; the default sends a good line.  Everything sent and received
is logged in emu.log.
"""
import os, pty, tty, termios, select, threading, time, sys

def nmea_cs(body: str) -> str:
    c = 0
    for ch in body.encode('ascii'):
        c ^= ch
    return '%02X' % c

def fmt(v: float) -> str:
    # SIM example: -00.920, 030.045 : sign or leading zero, 3 integer digits incl. sign, 3 decimals
    s = '%07.3f' % v          # -00.920 / 030.045 / 012.345
    return s

def sim_line(x, y, t, sn='N1212'):
    return ('$%s,%s,%s,%s\r\n' % (fmt(x), fmt(y), fmt(t), sn)).encode()

def xdr_line(x, y, t, sn='N1212', cs=None):
    body = 'YXXDR,A,%s,D,N,A,%s,D,E,C,%s,C,T-%s' % (fmt(y), fmt(x), fmt(t), sn)
    if cs is None:
        cs = nmea_cs(body)
    return ('$%s*%s\r\n' % (body, cs)).encode()

class TiltEmu(threading.Thread):
    def __init__(self, policy=None, values=None, echo=True, fmt_xdr=False, continuous=None,
                 my_id='01', accept_targets=('99', '01'), cont_period_s=0.1, cmd_reply=None):
        super().__init__(daemon=True)
        self.master, self.slave = pty.openpty()
        tty.setraw(self.slave)
        self.path = os.ttyname(self.slave)
        self.policy = policy
        self.values = values or (lambda n: (-0.920 + 0.011 * n, -0.210 - 0.007 * n, 30.045 + 0.001 * n))
        self.echo = echo
        self.xdr = fmt_xdr
        self.continuous = continuous
        self.accept = accept_targets
        self.cont_period_s = cont_period_s
        self.cmd_reply = cmd_reply      # hook(cmd, emu) -> bytes|None|'default' for non-XY cmds
        self.n = 0                      # XY readings emitted (poll or continuous)
        self.log = []                   # (time, 'rx'|'tx', bytes, note)
        self.sent = []                  # (n, (x,y,t) or None, bytes)  for XY replies
        self.cmds = []
        self.stop_ev = threading.Event()
        self.rxbuf = b''
        self.t0 = time.monotonic()

    def tx(self, b, note=''):
        if b:
            os.write(self.master, b)
            self.log.append((time.monotonic() - self.t0, 'tx', b, note))

    def reading(self):
        n = self.n
        self.n += 1
        vals = self.values(n)
        if self.policy is not None:
            out = self.policy(n, self)
        else:
            out = self.good(n)
        self.sent.append((n, vals, out))
        self.tx(out, 'reading %d' % n)

    def good(self, n):
        x, y, t = self.values(n)
        return xdr_line(x, y, t) if self.xdr else sim_line(x, y, t)

    def handle(self, line: bytes):
        self.log.append((time.monotonic() - self.t0, 'rx', line, ''))
        s = line.decode('ascii', 'replace')
        self.cmds.append(s)
        if self.echo:
            self.tx(line + b'\r\n', 'echo')
        if not s.startswith('*') or len(s) < 5:
            self.tx(b'ERR SYNTAX\r\n', 'err'); return
        tt, ss, cmd = s[1:3], s[3:5], s[5:]
        if tt not in self.accept:
            return
        if cmd != 'XY' and self.cmd_reply is not None:
            r = self.cmd_reply(cmd, self)
            if r != 'default':
                if r: self.tx(r, 'cmd-reply')
                return
        if cmd == 'XY':
            self.reading()
        elif cmd == 'SO-XDR':
            self.xdr = True
        elif cmd == 'SO-SIM':
            self.xdr = False
        elif cmd == 'XYC-OFF':
            self.continuous = None
        elif cmd in ('XYC0', 'XYC1', 'XYC2'):
            self.continuous = cmd
        elif cmd == 'ECHO-OFF':
            self.echo = False
        elif cmd == 'ECHO-ON':
            self.echo = True
        else:
            self.tx(('ERR UNKNOWN COMMAND %s\r\n' % cmd).encode(), 'err')

    def run(self):
        next_cont = time.monotonic()
        while not self.stop_ev.is_set():
            r, _, _ = select.select([self.master], [], [], 0.02)
            if r:
                try:
                    d = os.read(self.master, 4096)
                except OSError:
                    d = b''
                if d: self.log.append((time.monotonic() - self.t0, 'rxraw', d, ''))
                self.rxbuf += d
                while True:
                    i = min([k for k in (self.rxbuf.find(b'\r'), self.rxbuf.find(b'\n')) if k >= 0], default=-1)
                    if i < 0: break
                    line, self.rxbuf = self.rxbuf[:i], self.rxbuf[i+1:]
                    if line:
                        self.handle(line)
            if self.continuous and time.monotonic() >= next_cont:
                next_cont = time.monotonic() + self.cont_period_s
                self.reading()

    def stop(self):
        self.stop_ev.set()
        self.join(2)
        os.close(self.master); os.close(self.slave)

if __name__ == '__main__':
    e = TiltEmu(fmt_xdr='--xdr' in sys.argv)
    e.start()
    print('pty', e.path, flush=True)
    try:
        while True: time.sleep(1)
    except KeyboardInterrupt:
        e.stop()
        for l in e.log: print(l)
