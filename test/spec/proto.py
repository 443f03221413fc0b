import struct

def crc32c(data: bytes) -> int:
    crc = 0xFFFFFFFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ (0x82F63B78 if crc & 1 else 0)
    return crc ^ 0xFFFFFFFF

assert crc32c(b"123456789") == 0xE3069283

def cobs_encode(data: bytes) -> bytes:
    out = bytearray()
    idx = 0
    n = len(data)
    while True:
        block = bytearray()
        while idx < n and data[idx] != 0 and len(block) < 254:
            block.append(data[idx]); idx += 1
        if len(block) == 254:
            out.append(255); out += block
            if idx == n:
                break
        elif idx < n and data[idx] == 0:
            out.append(len(block) + 1); out += block; idx += 1
            if idx == n:
                out.append(1)  # trailing zero -> final empty block
                break
        else:  # end of data
            out.append(len(block) + 1); out += block
            break
    return bytes(out)

def cobs_decode(enc: bytes) -> bytes:
    out = bytearray(); i = 0
    while i < len(enc):
        code = enc[i]; i += 1
        out += enc[i:i + code - 1]; i += code - 1
        if code < 255 and i < len(enc):
            out.append(0)
    return bytes(out)

def frame(msg_id, seq, payload, version=1):
    body = struct.pack('<BBH', version, msg_id, seq & 0xFFFF) + payload
    body += struct.pack('<I', crc32c(body))
    return cobs_encode(body) + b'\x00'

def fix_payload(t_utc_us, lat_rad, lon_rad, cov_nn, cov_ne, cov_ee, sigma_geo, rms, n_stars, n_frames, flags):
    p = struct.pack('<qddfffffBBH', t_utc_us, lat_rad, lon_rad, cov_nn, cov_ne, cov_ee, sigma_geo, rms,
                    n_stars, n_frames, flags)
    assert len(p) == 48, len(p)
    return p

if __name__ == '__main__':
    import os
    for L in (0, 1, 5, 253, 254, 255, 300, 600):
        import random
        d = bytes(random.choice([0, 1, 2, 255]) for _ in range(L))
        for d in (d, bytes([1]*254+[0]+[1]*3), bytes([1]*254), bytes([1]*508+[0])):
            assert cobs_decode(cobs_encode(d)) == d, L
            assert 0 not in cobs_encode(d)
    print('ok')
