"""The frame protocol of app/protocol/PROTOCOL.md, written again in Python for the
tests (an implementation independent of the C++ codec): COBS, CRC-32C, frames, a few messages."""
import struct


def _crc_table():
    t = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = (c >> 1) ^ 0x82F63B78 if c & 1 else c >> 1
        t.append(c)
    return t


_TABLE = _crc_table()


def crc32c(data: bytes) -> int:
    c = 0xFFFFFFFF
    for b in data:
        c = _TABLE[(c ^ b) & 0xFF] ^ (c >> 8)
    return c ^ 0xFFFFFFFF


assert crc32c(b"123456789") == 0xE3069283


def cobs_encode(data: bytes) -> bytes:
    out, block = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
            if len(block) == 254:
                out += b"\xff" + block
                block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out)


def cobs_decode(data: bytes) -> bytes:
    out, i = bytearray(), 0
    while i < len(data):
        code = data[i]
        if code == 0 or i + code > len(data) + (0 if code > 1 else 1):
            raise ValueError("bad COBS")
        out += data[i + 1:i + code]
        i += code
        if code != 0xFF and i < len(data):
            out.append(0)
    return bytes(out)


def frame(msg_id: int, seq: int, payload: bytes) -> bytes:
    body = struct.pack("<BBH", 1, msg_id, seq & 0xFFFF) + payload
    return cobs_encode(body + struct.pack("<I", crc32c(body))) + b"\x00"


class Receiver:
    """Splits a byte stream into checked frames: yields (msg_id, seq, payload)."""

    def __init__(self):
        self.buf = bytearray()
        self.bad = 0

    def feed(self, data: bytes):
        self.buf += data
        while True:
            end = self.buf.find(b"\x00")
            if end < 0:
                return
            chunk, self.buf = bytes(self.buf[:end]), self.buf[end + 1:]
            if not chunk:
                continue
            try:
                raw = cobs_decode(chunk)
            except ValueError:
                self.bad += 1
                continue
            if len(raw) < 8 or crc32c(raw[:-4]) != struct.unpack("<I", raw[-4:])[0] or raw[0] != 1:
                self.bad += 1
                continue
            yield raw[1], struct.unpack("<H", raw[2:4])[0], raw[4:-4]


MSG_FIX, MSG_STATUS, MSG_ACK, MSG_NAK, MSG_SETTINGS = 0x01, 0x02, 0x03, 0x04, 0x05
MSG_CALIBRATION_COV = 0x08
CMD_SET_CALIBRATION, CMD_SET_CALIBRATION_COV, CMD_GET_SETTINGS = 0x13, 0x1D, 0x1E
COV_PART_ENTRIES = (53, 52)  # the factor's 105 packed entries in SET_CALIBRATION_COV's two parts
STATUS_SLOT_RECOVERED = 1 << 6


def calibration_payload(dt_s: float) -> bytes:
    """SET_CALIBRATION: r_x(3) r_y(3) dt dphi S(2) K_S(2) K_Z(2) T_cal, f64 each."""
    return struct.pack("<15d", 0, 0, 0, 0, 0, 0, dt_s, 0, 1, 1, 0, 0, 0, 0, 20)


def calibration_cov_payloads(entries):
    """SET_CALIBRATION_COV parts 0 and 1: u8 part, then that part's entries (f32)."""
    first = COV_PART_ENTRIES[0]
    return (bytes([0]) + struct.pack(f"<{first}f", *entries[:first]),
            bytes([1]) + struct.pack(f"<{COV_PART_ENTRIES[1]}f", *entries[first:]))


def calibration_cov_part(payload: bytes):
    """CALIBRATION_COV: (part, present, entries of that part)."""
    part, present = payload[0], payload[1]
    return part, present, list(struct.unpack_from(f"<{COV_PART_ENTRIES[part]}f", payload, 2))


def settings_dt_s(payload: bytes) -> float:
    return struct.unpack_from("<d", payload, 6 * 8)[0]


def status_flags(payload: bytes) -> int:
    return struct.unpack_from("<H", payload, 24)[0]


def status_settings_sequence(payload: bytes) -> int:
    return struct.unpack_from("<I", payload, 16)[0]
