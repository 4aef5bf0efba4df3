#!/usr/bin/env python3
"""asc_log.py OWT_HIL SRC: the Vector ASC writer (issue 19), read back by python-can.

`owt-hil replay LOG --out FILE.asc` converts a candump -l log (classic standard, extended,
remote, CAN FD with and without BRS/ESI, 64 bytes, two interfaces) to ASC; python-can's
ASCReader reads every frame back with the same id, flags, data and time offset; `replay
FILE.asc --out FILE.log` converts it back to the same frames (FD flags in the canonical
FDF form, direction R); an existing output needs --force. (`run --log FILE.asc` uses the
same writer: bus_vcan_saturation reads one back with python-can.)"""
import os
import subprocess
import sys
import tempfile

OWT, SRC = sys.argv[1], sys.argv[2]
fails = passes = 0


def check(cond, what):
    global fails, passes
    if cond:
        passes += 1
    else:
        fails += 1
        print("FAIL:", what)


try:
    import can
except ImportError:
    print("SKIP: python-can is not installed (tools/ensure-deps)")
    sys.exit(77)

tmp = tempfile.mkdtemp()
frames = [  # (t, iface, text, id, ext, rtr, fd, brs, esi, data)
    (1.0, "vcan0", "203#0000102700000000", 0x203, 0, 0, 0, 0, 0, "0000102700000000"),
    (1.5, "vcan0", "1F334455#DEADBEEF", 0x1F334455, 1, 0, 0, 0, 0, "DEADBEEF"),
    (2.0, "vcan1", "123##1" + "A5" * 12, 0x123, 0, 0, 1, 1, 0, "A5" * 12),
    (2.25, "vcan0", "7FF#R", 0x7FF, 0, 1, 0, 0, 0, ""),
    (2.5, "vcan0", "100##2" + "".join("%02X" % i for i in range(64)), 0x100, 0, 0, 1, 0, 1,
     "".join("%02X" % i for i in range(64))),
    (3.000001, "vcan1", "18FEF100##3" + "11" * 8, 0x18FEF100, 1, 0, 1, 1, 1, "11" * 8),
]
src = os.path.join(tmp, "in.log")
with open(src, "w") as f:
    for t, ifc, text, *_ in frames:
        f.write("(%.6f) %s %s\n" % (t, ifc, text))
asc = os.path.join(tmp, "out.asc")
r = subprocess.run([OWT, "replay", src, "--out", asc], capture_output=True, text=True)
check(r.returncode == 0 and "6 frames written" in r.stderr, "replay --out .asc: %d %s" % (r.returncode, r.stderr))
r2 = subprocess.run([OWT, "replay", src, "--out", asc], capture_output=True, text=True)
check(r2.returncode == 2 and os.path.getsize(asc) > 0, "existing output without --force: %d %s" % (r2.returncode, r2.stderr))
msgs = list(can.ASCReader(asc))
check(len(msgs) == len(frames), "python-can read %d frames, want %d" % (len(msgs), len(frames)))
for m, (t, ifc, text, fid, ext, rtr, fd, brs, esi, data) in zip(msgs, frames):
    what = "frame %s" % text
    check(m.arbitration_id == fid and bool(m.is_extended_id) == bool(ext), what + ": id %x" % m.arbitration_id)
    check(bool(m.is_remote_frame) == bool(rtr), what + ": remote")
    check(bool(m.is_fd) == bool(fd), what + ": fd")
    if fd:
        check(bool(m.bitrate_switch) == bool(brs) and bool(m.error_state_indicator) == bool(esi),
              what + ": brs %s esi %s" % (m.bitrate_switch, m.error_state_indicator))
    check(bytes(m.data).hex().upper() == data, what + ": data %s" % bytes(m.data).hex())
    check(abs(m.timestamp - (t - 1.0)) < 1e-6, what + ": time %.6f, want %.6f" % (m.timestamp, t - 1.0))
chans = [m.channel for m in msgs]
check(chans[0] == chans[1] == chans[3] and chans[2] == chans[5] and chans[0] != chans[2],
      "two interfaces, two channels: %s" % chans)
back = os.path.join(tmp, "back.log")
r = subprocess.run([OWT, "replay", asc, "--out", back], capture_output=True, text=True)
check(r.returncode == 0, "replay .asc --out .log: %s" % r.stderr)
lines = open(back).read().split("\n")[:-1]
check(len(lines) == len(frames), "%d lines back" % len(lines))
for line, (t, ifc, text, fid, ext, rtr, fd, brs, esi, data) in zip(lines, frames):
    p = line.split()
    want = text if not fd else text.replace("##%d" % (brs | esi << 1), "##%d" % (4 | brs | esi << 1))
    check(p[2] == want and abs(float(p[0].strip("()")) - t) < 1e-6, "back: %s, want %s at %.6f" % (line, want, t))
print("%d passed, %d failed" % (passes, fails))
sys.exit(1 if fails else 0)
