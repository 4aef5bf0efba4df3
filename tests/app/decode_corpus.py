#!/usr/bin/env python3
"""decode_corpus.py OWT_HIL SRC: issue 19's "decoding of the test-corpus logs in every format
gives the same values as python-can". Every CAN log of tests/data/can/logs (Vector ASC written
by python-can, candump -l logs converted by asc2log and recorded by ICSim) is read by
python-can (the independent reader; a candump log with the _N raw-DLC suffix, which it does
not read, without the suffixes), and decoded by `owt-hil dbc decode --csv --raw` with a
DBC made here for the log: one message per identifier, a signal per data byte (B0.., the
shortest data frame of that id). The candump logs are also given in candump's console
formats (default and -t). Every decoded byte equals python-can's, frame by frame, with the
same time stamps (candump) or time offsets (ASC); remote and error frames carry no signals.
Exit 77 (skip) without python-can."""
import csv
import glob
import io
import os
import re
import subprocess
import sys
import tempfile

OWT, SRC = sys.argv[1], sys.argv[2]
try:
    import can
except ImportError:
    print("SKIP: python-can not installed (apt-get install python3-can)")
    sys.exit(77)
fails = passes = 0
tmp = tempfile.mkdtemp()


def check(cond, what):
    global fails, passes
    if cond:
        passes += 1
    else:
        fails += 1
        print("FAIL:", what)


def frames_of(path):
    """python-can's data frames of path: (timestamp, id, extended, fd, data)."""
    out = []
    with can.LogReader(path) as r:
        for m in r:
            if m.is_error_frame or m.is_remote_frame:
                continue
            out.append((m.timestamp, m.arbitration_id, m.is_extended_id, m.is_fd, bytes(m.data)))
    return out


def dbc_for(frames):
    lens = {}
    for _, fid, ext, fd, data in frames:
        k = (fid, ext)
        lens[k] = min(lens.get(k, 64), len(data))
    lines = ['VERSION ""', "BU_: X"]
    for (fid, ext), n in sorted(lens.items()):
        if n == 0:
            continue
        raw = fid | (0x80000000 if ext else 0)
        lines.append("BO_ %d M%X%s: %d X" % (raw, fid, "x" if ext else "", n))
        for b in range(n):
            lines.append(' SG_ B%d : %d|8@1+ (1,0) [0|255] "" X' % (b, 8 * b))
    return "\n".join(lines) + "\n"


def console(frames, with_time):
    """candump's console output (default and -t a) for classic frames; FD frames as candump
    prints them ([NN] with two digits)."""
    out = []
    for ts, fid, ext, fd, data in frames:
        i = ("%08X" % fid) if ext else ("%03X" % fid)
        n = ("[%02d]" % len(data)) if fd else ("[%d]" % len(data))
        t = " (%.6f) " % ts if with_time else "  "
        out.append("%svcan0  %s   %s  %s\n" % (t, i.rjust(8 if ext else 3), n,
                                                " ".join("%02X" % b for b in data)))
    return "".join(out)


def decoded(dbc, log=None, stdin=None):
    args = [OWT, "dbc", "decode", dbc] + ([log] if log else []) + ["--csv", "--raw"]
    p = subprocess.run(args, input=stdin, capture_output=True, text=True)
    rows = list(csv.reader(io.StringIO(p.stdout)))
    return p.returncode, rows, p.stderr


logs = sorted(glob.glob(os.path.join(SRC, "tests", "data", "can", "logs", "*", "*.asc")) +
              glob.glob(os.path.join(SRC, "tests", "data", "can", "logs", "*", "*.log")))
check(len(logs) >= 8, "%d corpus logs" % len(logs))
read_ok = 0
for path in logs:
    name = os.path.relpath(path, os.path.join(SRC, "tests", "data", "can", "logs"))
    try:
        fr = frames_of(path)
    except ValueError:
        # python-can does not read candump's _N raw-DLC suffix (8 data bytes, DLC 9..15):
        # give it the same log without the suffix (the data bytes are the same)
        plain = os.path.join(tmp, os.path.basename(path))
        with open(path) as f, open(plain, "w") as g:
            g.write(re.sub(r"(#[0-9A-Fa-f]{16})_[0-9A-Fa-f]", r"\1", f.read()))
        fr = frames_of(plain)
        print("%-40s python-can read it without the _N suffixes" % name)
    read_ok += 1
    dbc = os.path.join(tmp, "corpus.dbc")
    with open(dbc, "w") as f:
        f.write(dbc_for(fr))
    # (what, file, stdin, time check: "abs" stamps, "rel" offsets (ASC), None: no stamps)
    inputs = [(name, path, None, "rel" if path.endswith(".asc") else "abs")]
    if path.endswith(".log"):
        inputs += [(name + " (console)", None, console(fr, False), None),
                   (name + " (console -t)", None, console(fr, True), "abs")]
    for what, log, text, tmode in inputs:
        rc, rows, err = decoded(dbc, log, text)
        check(rc == 0, "%s: decode exit %d: %s" % (what, rc, err.strip()[-200:]))
        check(all(len(r) == 7 for r in rows), "%s: 7 columns on every csv row" % what)
        # rows of one frame are consecutive with the same time and id: regroup into frames
        got, key = [], None
        for r in rows[1:]:
            k = (r[0], r[2])
            if k != key or int(r[4][1:]) == 0:
                got.append([r[0], int(r[2], 16), {}])
                key = k
            got[-1][2][int(r[4][1:])] = int(r[5])
        want = [(ts, fid, data) for ts, fid, ext, fd, data in fr if data]
        check(len(got) == len(want), "%s: %d frames decoded, python-can %d" % (what, len(got), len(want)))
        t0g = float(got[0][0]) if got and got[0][0] else 0.0
        t0w = want[0][0] if want else 0.0
        bad, nbytes = 0, 0
        for g, (ts, fid, data) in zip(got, want):
            if tmode == "abs":
                same_t = abs(float(g[0]) - ts) < 1e-6
            elif tmode == "rel":
                same_t = abs((float(g[0]) - t0g) - (ts - t0w)) < 1e-6
            else:
                same_t = True
            nbytes += len(g[2])
            if g[1] != fid or not same_t or not g[2] or any(g[2][b] != data[b] for b in g[2]):
                bad += 1
        check(bad == 0, "%s: %d of %d frames differ from python-can" % (what, bad, len(want)))
        print("%-40s %5d frames, %6d bytes: same as python-can" % (what, len(got), nbytes)
              if bad == 0 and len(got) == len(want) else "%-40s differs" % what)
check(read_ok >= 8, "%d logs compared" % read_ok)
print("%d passed, %d failed" % (passes, fails))
sys.exit(1 if fails else 0)
