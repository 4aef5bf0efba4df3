"""owtbus.py: the controller side of the bus contract (docs/bus.md) for the vcan tests,
written independently of the C code: CRC-8 SAE J1850 over data id + payload without the
CRC byte, 4-bit alive counter, and the few can/owt.dbc signals the tests use (Intel,
16-bit fields at bits 16/32/48, byte 0 = CRC, bits 8..11 = counter, 12..15 = mode)."""
import struct


def crc8_j1850(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


assert crc8_j1850(b"123456789") == 0x4B  # the standard check value


def protect(can_id, payload, counter):
    """Write the counter (bits 8..11) and the CRC (byte 0) into payload (bytearray)."""
    payload[1] = (payload[1] & 0xF0) | (counter & 0x0F)
    did = can_id & 0x7FF
    payload[0] = crc8_j1850(bytes([did & 0xFF, did >> 8]) + bytes(payload[1:]))
    return payload


def check(can_id, payload):
    did = can_id & 0x7FF
    return payload[0] == crc8_j1850(bytes([did & 0xFF, did >> 8]) + bytes(payload[1:]))


def s16(payload, byte):
    return struct.unpack_from("<h", payload, byte)[0]


def u16(payload, byte):
    return struct.unpack_from("<H", payload, byte)[0]


def u32(payload, byte):
    return struct.unpack_from("<I", payload, byte)[0]


class Sender:
    """Builds E2E-protected command frames with one alive counter per id."""

    def __init__(self):
        self.ctr = {}

    def frame(self, can_id, payload):
        c = self.ctr.get(can_id, 0)
        self.ctr[can_id] = (c + 1) & 15
        return protect(can_id, bytearray(payload), c)

    def pitch(self, deg, mode=0):
        raw = round((deg + 10.0) / 0.002)
        p = bytearray(8)
        p[1] = (mode & 3) << 4
        struct.pack_into("<HHH", p, 2, raw, raw, raw)
        return self.frame(0x100, p)

    def damper(self, force_fa_N, force_ss_N=0.0, mode=1, raw_fa=None):
        p = bytearray(8)
        p[1] = (mode & 15) << 4
        fa = raw_fa if raw_fa is not None else round(force_fa_N / 100.0)
        struct.pack_into("<hh", p, 2, fa, round(force_ss_N / 100.0))
        return self.frame(0x101, p)

    def sync(self, seq):
        p = bytearray(4)
        struct.pack_into("<H", p, 2, seq & 0xFFFF)
        return self.frame(0x080, p)

    def heartbeat(self, state=1):
        p = bytearray(4)
        p[2] = state
        return self.frame(0x701, p)


if __name__ == "__main__":
    # owtbus.py KIND VALUE [--ctr N] [--mode M] [--badcrc]: print a cansend frame (ID#HEX)
    #   KIND pitch (deg, all blades) | damper_raw (raw Force_FA, 100 N per bit)
    import argparse
    ap = argparse.ArgumentParser()
    ap.add_argument("kind", choices=["pitch", "damper_raw"])
    ap.add_argument("value", type=float)
    ap.add_argument("--ctr", type=int, default=0)
    ap.add_argument("--mode", type=int, default=None)
    ap.add_argument("--badcrc", action="store_true")
    a = ap.parse_args()
    s = Sender()
    if a.kind == "pitch":
        s.ctr[0x100] = a.ctr
        f, i = s.pitch(a.value, 0 if a.mode is None else a.mode), 0x100
    else:
        s.ctr[0x101] = a.ctr
        f, i = s.damper(0, raw_fa=int(a.value), mode=1 if a.mode is None else a.mode), 0x101
    if a.badcrc:
        f[0] ^= 0x5A
    print("%03X#%s" % (i, f.hex().upper()))
