"""canframes.py: helpers of the ops vcan tests: read CAN logs with python-can (the independent
reader), compare frame sequences, and alter one command frame of a candump log with a valid
CRC-8 SAE J1850 (so that the emulator accepts it and only its value differs)."""
import io
import os
import sys

import can

# the CRC of the bus contract, from the controller-side reference of the bus tests
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bus"))
from owtbus import crc8_j1850  # noqa: E402


def read(path, skip_ids=()):
    """Frames of a candump log or Vector ASC file as comparable tuples, error frames left out
    (they cannot be sent onto a bus), ids in skip_ids left out."""
    if path.lower().endswith(".asc"):
        reader = can.ASCReader(path)
    else:
        # the emulator's log has comment lines ('#' header, "# SYNC deferred" notes when frames
        # were lost under load, docs/bus.md 4.5) that python-can 4.1's reader does not skip
        with open(path) as f:
            text = "".join(line for line in f if not line.lstrip().startswith("#"))
        reader = can.CanutilsLogReader(io.StringIO(text))
    out = []
    for m in reader:
        if m.is_error_frame or m.arbitration_id in skip_ids:
            continue
        data = b"" if m.is_remote_frame else bytes(m.data)
        out.append((m.arbitration_id, bool(m.is_extended_id), bool(m.is_remote_frame),
                    bool(m.is_fd), data, m.dlc if m.is_remote_frame else len(data)))
    return out


def alter(src, dst, frame_id, nth, byte, delta):
    """Copy the candump log src to dst with payload byte `byte` of the nth (0-based) frame of
    frame_id changed by delta, and its CRC (byte 0; over data id lo, hi and the other bytes)
    recomputed. Prints the line number changed and the sequence number of the first SYNC
    (0x080) after it: the step that applies the altered command (under load a controller's
    resent commands shift the count, so the step is read from the log, not assumed)."""
    seen = 0
    want_sync = False
    with open(src) as f, open(dst, "w") as g:
        for no, line in enumerate(f, 1):
            parts = line.split()
            if len(parts) >= 3 and "#" in parts[2]:
                ident, data = parts[2].split("#", 1)
                if int(ident, 16) == frame_id:
                    if seen == nth:
                        p = bytearray.fromhex(data)
                        p[byte] = (p[byte] + delta) & 0xFF
                        p[0] = crc8_j1850(bytes([frame_id & 0xFF, frame_id >> 8]) + bytes(p[1:]))
                        line = "%s %s %s#%s\n" % (parts[0], parts[1], ident, p.hex().upper())
                        print("altered line", no)
                        want_sync = True
                    seen += 1
                elif want_sync and int(ident, 16) == 0x080 and not line.lstrip().startswith("#"):
                    p = bytes.fromhex(data)
                    print("applied at step", p[2] | p[3] << 8)
                    want_sync = False
            g.write(line)


def compare(exp_path, got_path, skip, prefix=False):
    """(ok, message): got_path holds the frames of exp_path in order (ids in skip ignored).
    prefix: compare id and the common data prefix only (readers that differ on the length)."""
    exp, got = read(exp_path), read(got_path, skip)
    msg = "%d frames expected, %d got" % (len(exp), len(got))
    for i, (a, b) in enumerate(zip(exp, got)):
        same = (a[0] == b[0] and a[4][:len(b[4])] == b[4][:len(a[4])]) if prefix else a == b
        if not same:
            return False, "%s; first difference at frame %d: expected %r got %r" % (msg, i, a, b)
    return len(exp) == len(got), msg


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "batch":
        # batch MANIFEST: lines "EXPECTED GOT exact|prefix|none LABEL"; "none": the log holds
        # no sendable frame and nothing may arrive. Prints ok/FAIL lines; exit 1 on a failure.
        failed = 0
        for line in open(sys.argv[2]):
            exp_path, got_path, mode, label = line.rstrip("\n").split(" ", 3)
            if mode == "none":
                n = len(read(got_path, (0x7FF,)))
                good, msg = len(read(exp_path)) == 0 and n == 0, "%d frames arrived" % n
            else:
                good, msg = compare(exp_path, got_path, (0x7FF,), mode == "prefix")
            print("%s: %s: %s" % ("ok" if good else "FAIL", label, msg))
            failed += not good
        sys.exit(1 if failed else 0)
    if cmd == "compare":
        # compare EXPECTED GOT [SKIP_ID_HEX]: same frames in the same order
        skip = tuple(int(x, 16) for x in sys.argv[4:])
        exp, got = read(sys.argv[2]), read(sys.argv[3], skip)
        print("expected %d frames, got %d" % (len(exp), len(got)))
        for i, (a, b) in enumerate(zip(exp, got)):
            if a != b:
                print("first difference at frame %d: expected %r got %r" % (i, a, b))
                sys.exit(1)
        sys.exit(0 if len(exp) == len(got) and exp else 1)
    elif cmd == "count":
        print(len(read(sys.argv[2])))
    elif cmd == "alter":
        alter(sys.argv[2], sys.argv[3], int(sys.argv[4], 16), int(sys.argv[5]), int(sys.argv[6]),
              int(sys.argv[7]))
