#!/usr/bin/env python3
"""dbc_cli.py OWT_HIL SRC: `owt-hil dbc show|encode|decode` as a user of can-utils and
python-can meets them (issue 19):

- frames made by `dbc encode` (physical values, E2E counter and CRC filled) decode back to
  the same values from every input format: candump -L/-l log lines, the _N raw-DLC suffix,
  candump console output without and with -t, and Vector ASC written by python-can;
- --csv loads in Python's csv module with 7 columns on every row; --wide has one column per
  signal of the DBC and one row per time stamp;
- a malformed frame line stops with file:line and exit 2; --lenient skips and counts it;
- output is line-buffered: a frame written to a pipe is decoded before the input ends;
- `dbc show --json` is JSON with every message; `dbc show` lists value tables and comments.
Never asserts on timing (the pipe check waits up to 60 s for a line that must come)."""
import csv
import io
import json
import os
import select
import subprocess
import sys
import tempfile

OWT, SRC = sys.argv[1], sys.argv[2]
DBC = os.path.join(SRC, "can", "owt.dbc")
fails = passes = 0


def check(cond, what):
    global fails, passes
    if cond:
        passes += 1
    else:
        fails += 1
        print("FAIL:", what)


def run(*args, stdin=None):
    p = subprocess.run([OWT, "dbc", *args], input=stdin, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


# frames with known values (message, {signal: value}, expected decoded {signal: value})
CASES = [
    ("PitchCmd", {"PitchCmd_Mode": "Individual", "PitchCmd_B1": "21.92", "PitchCmd_B2": "10",
                  "PitchCmd_B3": "-1", "PitchCmd_Counter": "3"},
     {"PitchCmd_Mode": 1, "PitchCmd_B1": 21.92, "PitchCmd_B2": 10.0, "PitchCmd_B3": -1.0,
      "PitchCmd_Counter": 3}),
    ("SYNC", {"SYNC_Seq": "4242", "SYNC_Counter": "7"}, {"SYNC_Seq": 4242, "SYNC_Counter": 7}),
]
frames = []
for msg, sets, want in CASES:
    rc, out, err = run("encode", DBC, msg, *[f"{k}={v}" for k, v in sets.items()])
    check(rc == 0 and "#" in out, f"encode {msg}: rc {rc} {err}")
    frames.append((msg, out.strip(), want))
# the E2E CRC is filled: the check of tests/bus/owtbus.py (written from docs/bus.md) agrees
sys.path.insert(0, os.path.join(SRC, "tests", "bus"))
import owtbus  # noqa: E402

for msg, text, _ in frames:
    fid, data = text.split("#")
    check(owtbus.check(int(fid, 16), bytearray.fromhex(data)), f"{msg}: E2E CRC of {text}")

t0 = 1700000000.000100


def log_lines(suffix=""):
    """candump -L lines; suffix (the raw DLC _N, legal on 8-byte classic frames) on those."""
    return "".join(f"({t0 + i:.6f}) vcan0 {text}{suffix if len(text.split('#')[1]) == 16 else ''}\n"
                   for i, (_, text, _) in enumerate(frames))


def console_lines(with_time):
    out = []
    for i, (_, text, _) in enumerate(frames):
        fid, data = text.split("#")
        b = " ".join(data[k:k + 2] for k in range(0, len(data), 2))
        ts = f" ({t0 + i:.6f}) " if with_time else "  "
        out.append(f"{ts} vcan0  {fid:>3}   [{len(data) // 2}]  {b}\n")
    return "".join(out)


def asc_file(path):
    import can

    with can.ASCWriter(path) as w:
        for i, (_, text, _) in enumerate(frames):
            fid, data = text.split("#")
            w.on_message_received(can.Message(timestamp=t0 + i, arbitration_id=int(fid, 16),
                                              is_extended_id=len(fid) == 8, data=bytes.fromhex(data),
                                              channel=0))


def decoded_csv(args, stdin=None):
    rc, out, err = run("decode", DBC, *args, "--csv", stdin=stdin)
    rows = list(csv.reader(io.StringIO(out)))
    return rc, rows, err


tmp = tempfile.mkdtemp()
inputs = {"candump -L": ([], log_lines()), "_N suffix": ([], log_lines("_9")),
          "console": ([], console_lines(False)), "console -t": ([], console_lines(True))}
asc = os.path.join(tmp, "frames.asc")
try:
    asc_file(asc)
    inputs["ASC (python-can)"] = ([asc], None)
except Exception as e:  # python-can is a dependency; say so if it is missing
    check(False, f"python-can ASCWriter: {e}")
results = {}
for name, (args, text) in inputs.items():
    rc, rows, err = decoded_csv(args, stdin=text)
    check(rc == 0, f"{name}: decode rc {rc} {err}")
    check(rows and rows[0] == ["time_s", "interface", "id", "message", "signal", "value", "unit"],
          f"{name}: csv header {rows[:1]}")
    check(all(len(r) == 7 for r in rows), f"{name}: every csv row has 7 columns")
    got = {(r[3], r[4]): float(r[5]) for r in rows[1:] if r[5] != ""}
    for msg, _, want in frames:
        for sig, v in want.items():
            check(abs(got.get((msg, sig), float("nan")) - v) <= 1e-9 + 0.001 * abs(v),
                  f"{name}: {msg}.{sig} = {got.get((msg, sig))}, want {v}")
    results[name] = got
    if name != "console":
        times = sorted({r[0] for r in rows[1:]})
        # python-can's ASC writer dates the file when it writes it: compare spacing there
        t_first = float(times[0]) if times else float("nan")
        ok = len(times) == len(frames) and (abs(t_first - t0) < 1e-6 or name.startswith("ASC"))
        ok = ok and abs(float(times[-1]) - t_first - (len(frames) - 1)) < 1e-6
        check(ok, f"{name}: time stamps {times}")
ref = results.get("candump -L")
for name, got in results.items():
    check(got == ref, f"{name}: same values as the candump -L log")

# --wide
rc, out, err = run("decode", DBC, "--wide", stdin=log_lines())
rows = list(csv.reader(io.StringIO(out)))
js = json.loads(run("show", "--json", DBC)[1])
nsig = sum(len(m["signals"]) for m in js["messages"])
check(rc == 0 and len(rows) == 1 + len(frames), f"--wide: {len(rows)} rows")
check(all(len(r) == 2 + nsig for r in rows), f"--wide: {2 + nsig} columns on every row")
check("PitchCmd.PitchCmd_B1" in rows[0], "--wide: Msg.Sig column names")

# strict and lenient
bad = log_lines() + "(1700000009.000000) vcan0 12G#00\n"
rc, out, err = run("decode", DBC, stdin=bad)
check(rc == 2 and "<stdin>:3:" in err, f"strict: rc {rc} {err!r}")
rc, out, err = run("decode", DBC, "--lenient", stdin=bad)
check(rc == 0 and "1 malformed line" in err and out.count(" :: ") == len(frames),
      f"lenient: rc {rc} {err!r}")

# line-buffered: the first frame's decode comes out while the pipe is still open
p = subprocess.Popen([OWT, "dbc", "decode", DBC], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                     text=True)
p.stdin.write(log_lines().splitlines()[0] + "\n")
p.stdin.flush()
ready, _, _ = select.select([p.stdout], [], [], 60)
line = p.stdout.readline() if ready else ""
check(" :: PitchCmd(" in line, f"line-buffered: got {line!r} before the input ended")
p.stdin.close()
p.wait()

# show: value tables and comments; JSON has every message
rc, out, err = run("show", DBC)
check(rc == 0 and 'values: 1 "Individual", 0 "Collective"' in out and "comment:" in out,
      "show: value tables and comments")
check(len(js["messages"]) == int(out.split(": ")[1].split()[0]), "show --json: every message")
rc, out, err = run("encode", DBC, "PitchCmd", "PitchCmd_B9=1")
check(rc == 2 and "no signal" in err, f"encode unknown signal: {rc} {err}")
rc, out, err = run("encode", DBC, "PitchCmd", "PitchCmd_B1=abc")
check(rc == 2, f"encode bad value: {rc}")
print(f"{passes} passed, {fails} failed")
sys.exit(1 if fails else 0)
