"""NSP framing helpers written from docs/sensors.md."""
FEND, FESC, TFEND, TFESC = 0xC0, 0xDB, 0xDC, 0xDD

def crc16_mcrf4xx(data: bytes, crc=0xFFFF) -> int:
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0x8408 if crc & 1 else crc >> 1
    return crc

def escape(body: bytes) -> bytes:
    out = bytearray()
    for b in body:
        if b == FEND: out += bytes([FESC, TFEND])
        elif b == FESC: out += bytes([FESC, TFESC])
        else: out.append(b)
    return bytes(out)

def frame(dest, src, ctrl, data=b'', crc=None):
    body = bytes([dest, src, ctrl]) + bytes(data)
    c = crc16_mcrf4xx(body) if crc is None else crc
    return bytes([FEND]) + escape(body + bytes([c & 0xFF, c >> 8])) + bytes([FEND])

def unescape(s: bytes):
    out = bytearray(); i = 0
    while i < len(s):
        b = s[i]
        if b == FESC:
            if i + 1 >= len(s): raise ValueError('FESC at end')
            n = s[i + 1]
            if n == TFEND: out.append(FEND)
            elif n == TFESC: out.append(FESC)
            else: raise ValueError('bad escape %02X' % n)
            i += 2
        else:
            out.append(b); i += 1
    return bytes(out)

def split_frames(stream: bytes):
    """returns list of raw (escaped) frame contents between FENDs (empty ones skipped)."""
    return [p for p in stream.split(bytes([FEND])) if p]

def parse(content: bytes):
    b = unescape(content)
    if len(b) < 5: raise ValueError('runt %d' % len(b))
    body, crc = b[:-2], b[-2] | (b[-1] << 8)
    ok = crc16_mcrf4xx(body) == crc
    return dict(dest=body[0], src=body[1], ctrl=body[2], poll=bool(body[2] & 0x80), B=bool(body[2] & 0x40),
                ack=bool(body[2] & 0x20), code=body[2] & 0x1F, data=body[3:], crc=crc, crc_ok=ok)
