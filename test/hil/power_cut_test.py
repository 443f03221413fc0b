#!/usr/bin/python3
"""Power cut during a settings write, on the emulated board: the firmware in QEMU stores a new
calibration (two-slot store, flash programming slowed to 3 ms per 32 bytes so a write lasts ~50 ms)
and QEMU is killed (SIGKILL) at a range of moments inside that write. After every reboot the
firmware must come up with either the previous or the new calibration — never defaults, never
anything else — and at least one of the cuts must have torn a slot (STATUS bit 6 at the next boot),
so the test really cut inside writes.

usage: power_cut_test.py FIRMWARE_ELF [--cuts N]"""
import argparse
import os
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dss_frames as df  # noqa: E402

CHUNK_DELAY_US = 3000


class Board:
    def __init__(self, elf, storage):
        self.srv = socket.socket()
        self.srv.bind(("127.0.0.1", 0))
        self.srv.listen(1)
        port = self.srv.getsockname()[1]
        self.proc = subprocess.Popen(
            ["qemu-system-arm", "-M", "mps2-an500", "-display", "none", "-monitor", "none",
             "-semihosting-config", "enable=on,target=native", "-kernel", elf,
             "-serial", f"tcp:127.0.0.1:{port},nodelay=on", "-serial", "null", "-serial", "null",
             "-append", f"storage={storage} chunk_delay_us={CHUNK_DELAY_US}"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.srv.settimeout(20)
        self.conn, _ = self.srv.accept()
        self.conn.settimeout(0.05)
        self.rx = df.Receiver()
        self.seq = 0

    def send(self, msg_id, payload=b""):
        self.conn.sendall(df.frame(msg_id, self.seq, payload))
        self.seq += 1

    def wait_for(self, msg_id, timeout=10.0):
        end = time.time() + timeout
        while time.time() < end:
            try:
                data = self.conn.recv(4096)
            except socket.timeout:
                continue
            if not data:
                break
            for mid, _, payload in self.rx.feed(data):
                if mid == msg_id:
                    return payload
        raise RuntimeError(f"no message 0x{msg_id:02x} within {timeout} s")

    def kill(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait()
        self.conn.close()
        self.srv.close()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("elf")
    ap.add_argument("--cuts", type=int, default=10)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        storage = os.path.join(tmp, "settings.bin")
        # First boot: blank storage; store a known calibration.
        b = Board(args.elf, storage)
        b.wait_for(df.MSG_STATUS)
        b.send(df.CMD_SET_CALIBRATION, df.calibration_payload(1.0))
        b.wait_for(df.MSG_ACK)
        b.kill()
        current, torn = 1.0, 0
        for i in range(args.cuts):
            new = 10.0 + i
            b = Board(args.elf, storage)
            status = b.wait_for(df.MSG_STATUS)
            if df.status_flags(status) & df.STATUS_SLOT_RECOVERED:
                torn += 1
            b.send(df.CMD_GET_SETTINGS)
            dt = df.settings_dt_s(b.wait_for(df.MSG_SETTINGS))
            assert dt == current, f"boot {i}: calibration dt_s = {dt}, expected {current}"
            b.send(df.CMD_SET_CALIBRATION, df.calibration_payload(new))
            time.sleep(0.007 * i)  # cut at 0, 7, 14, ... ms into the command and its write
            b.kill()
            # Find out what survived (the next iteration checks it again).
            b = Board(args.elf, storage)
            status = b.wait_for(df.MSG_STATUS)
            b.send(df.CMD_GET_SETTINGS)
            dt = df.settings_dt_s(b.wait_for(df.MSG_SETTINGS))
            assert dt in (current, new), f"cut {i}: dt_s = {dt}, neither old {current} nor new {new}"
            if df.status_flags(status) & df.STATUS_SLOT_RECOVERED:
                torn += 1
            print(f"cut {i} at {7 * i} ms: {'new' if dt == new else 'old'} calibration survived, "
                  f"torn slot at boot: {bool(df.status_flags(status) & df.STATUS_SLOT_RECOVERED)}")
            current = dt
            b.kill()
        assert torn >= 1, "no cut landed inside a write: nothing was tested"
        print(f"power cut test: {args.cuts} cuts, {torn} boots found a torn slot, nothing lost")


if __name__ == "__main__":
    main()
