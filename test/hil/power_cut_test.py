#!/usr/bin/python3
"""Power cut during a settings write, on the emulated board: the firmware in QEMU stores a new
calibration (two-slot store, flash programming slowed to 3 ms per 32 bytes so a store, extension and record, lasts ~100 ms)
and QEMU is killed (SIGKILL) at a range of moments inside that write. After every reboot the
firmware must come up with either the previous or the new calibration — never defaults, never
anything else — and at least one of the cuts must have torn a slot (STATUS bit 6 at the next boot),
so the test really cut inside writes. Then the same for an upload of the calibration covariance
(SET_CALIBRATION_COV, stored in the extension block beside the slot, written before the slot's
record): after every cut the covariance read back is the previous or the new one, with the
calibration it belongs to. Each cut is timed from the first change of the settings file, so the
cuts land inside the store whatever the machine's load.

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


def cut_into_write(b, storage, delay_s):
    """Kills the board `delay_s` after the settings file first changes: a cut at a chosen point
    of the store however long the command took to arrive (the machine's load does not matter).
    The store lasts about 100 ms (two 512-byte blocks at 3 ms per 32 bytes)."""
    before = open(storage, "rb").read()
    end = time.time() + 10.0
    while time.time() < end and open(storage, "rb").read() == before:
        time.sleep(0.0005)
    time.sleep(delay_s)
    b.kill()


def read_back(b):
    """GET_SETTINGS: (dt_s, the covariance's present flag, its first entry)."""
    b.send(df.CMD_GET_SETTINGS)
    dt = df.settings_dt_s(b.wait_for(df.MSG_SETTINGS))
    parts = dict((p, (present, e)) for p, present, e in
                 (df.calibration_cov_part(b.wait_for(df.MSG_CALIBRATION_COV)) for _ in range(2)))
    assert set(parts) == {0, 1} and parts[0][0] == parts[1][0], f"covariance read-back parts {parts}"
    return dt, parts[0][0], parts[0][1][0]


def covariance_cuts(elf, storage, cuts, dt):
    """Cuts during the covariance's store: its first entry marks the upload."""
    current, torn = None, 0
    for i in range(cuts):
        new = struct.unpack("<f", struct.pack("<f", 1e-6 * (i + 1)))[0]  # as float32 carries it
        b = Board(elf, storage)
        if df.status_flags(b.wait_for(df.MSG_STATUS)) & df.STATUS_SLOT_RECOVERED:
            torn += 1
        got_dt, present, first = read_back(b)
        assert got_dt == dt and (current is None and present == 0 or present == 1 and first == current), \
            f"boot {i}: dt {got_dt}, covariance {present} {first}; expected dt {dt}, covariance {current}"
        entries = [0.0] * 105
        entries[0] = new
        p0, p1 = df.calibration_cov_payloads(entries)
        b.send(df.CMD_SET_CALIBRATION_COV, p0)
        b.wait_for(df.MSG_ACK)
        b.send(df.CMD_SET_CALIBRATION_COV, p1)
        cut_into_write(b, storage, 0.012 * i)  # 0, 12, ... 108 ms into its store
        b = Board(elf, storage)
        status = b.wait_for(df.MSG_STATUS)
        got_dt, present, first = read_back(b)
        b.kill()
        assert got_dt == dt, f"covariance cut {i}: the calibration changed ({got_dt}, not {dt})"
        assert (present == 1 and first == new) or \
               (current is None and present == 0) or (present == 1 and first == current), \
            f"covariance cut {i}: covariance {present} {first}, neither old {current} nor new {new}"
        if df.status_flags(status) & df.STATUS_SLOT_RECOVERED:
            torn += 1
        survived = "new" if present == 1 and first == new else "old"
        print(f"covariance cut {i} at {12 * i} ms into the store: {survived} covariance survived, "
              f"torn slot at boot: {bool(df.status_flags(status) & df.STATUS_SLOT_RECOVERED)}")
        current = first if present == 1 else None
    return torn


def store_calibration(elf, storage, dt):
    """A boot that stores a calibration (dt_s marks it) in both slots, so that every later store
    overwrites a valid record and its extension (a cut anywhere in it then shows as a torn slot),
    and powers off cleanly after the ACKs."""
    b = Board(elf, storage)
    b.wait_for(df.MSG_STATUS)
    for _ in range(2):
        b.send(df.CMD_SET_CALIBRATION, df.calibration_payload(dt))
        b.wait_for(df.MSG_ACK)
    b.kill()


def calibration_cuts(elf, storage, cuts, current):
    """Cuts during a calibration's store: returns the boots that found a torn slot."""
    torn = 0
    for i in range(cuts):
        new = 10.0 + i
        b = Board(elf, storage)
        status = b.wait_for(df.MSG_STATUS)
        if df.status_flags(status) & df.STATUS_SLOT_RECOVERED:
            torn += 1
        b.send(df.CMD_GET_SETTINGS)
        dt = df.settings_dt_s(b.wait_for(df.MSG_SETTINGS))
        assert dt == current, f"boot {i}: calibration dt_s = {dt}, expected {current}"
        b.send(df.CMD_SET_CALIBRATION, df.calibration_payload(new))
        cut_into_write(b, storage, 0.012 * i)  # 0, 12, ... 108 ms into its store
        # Find out what survived (the next iteration checks it again).
        b = Board(elf, storage)
        status = b.wait_for(df.MSG_STATUS)
        b.send(df.CMD_GET_SETTINGS)
        dt = df.settings_dt_s(b.wait_for(df.MSG_SETTINGS))
        assert dt in (current, new), f"cut {i}: dt_s = {dt}, neither old {current} nor new {new}"
        if df.status_flags(status) & df.STATUS_SLOT_RECOVERED:
            torn += 1
        print(f"cut {i} at {12 * i} ms into the store: {'new' if dt == new else 'old'} calibration survived, "
              f"torn slot at boot: {bool(df.status_flags(status) & df.STATUS_SLOT_RECOVERED)}")
        current = dt
        b.kill()
    return torn


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("elf")
    ap.add_argument("--cuts", type=int, default=10)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        # First boot: blank storage; store a known calibration, then cut its successors' stores.
        storage = os.path.join(tmp, "settings.bin")
        store_calibration(args.elf, storage, 1.0)
        torn = calibration_cuts(args.elf, storage, args.cuts, 1.0)
        assert torn >= 1, "no cut landed inside a write: nothing was tested"
        # The covariance on a storage of its own, so that only its cuts can tear a slot.
        cov_storage = os.path.join(tmp, "settings-cov.bin")
        store_calibration(args.elf, cov_storage, 2.0)
        cov_torn = covariance_cuts(args.elf, cov_storage, args.cuts, 2.0)
        assert cov_torn >= 1, "no covariance cut landed inside a write: nothing was tested"
        print(f"power cut test: {args.cuts} cuts of a calibration and {args.cuts} of a covariance, "
              f"{torn} and {cov_torn} boots found a torn slot, nothing lost")


if __name__ == "__main__":
    main()
