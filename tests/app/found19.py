#!/usr/bin/env python3
"""found19.py OWT_HIL SRC: one row per line of issue 19's "found" list, each checking what a
new user tried, without a bus (rows that need vcan name the vcan test that checks them).

A row is ok (checked here), vcan (checked by that ctest in the guest), test (checked by that
ctest on the host, e.g. one that skips without gnuplot) or open (not done yet:
the row still runs and must fail; once it passes, the test fails until its mark is removed,
so the table says the truth). Exit 1 on a failing row that is not open, or an open row that
passes. -v prints every row."""
import csv
import io
import json
import os
import pty
import subprocess
import sys
import tempfile

OWT, SRC = sys.argv[1], sys.argv[2]
VERBOSE = "-v" in sys.argv
DBC = os.path.join(SRC, "can", "owt.dbc")
tmp = tempfile.mkdtemp()


def hil(*args, stdin=None, cwd=SRC):
    p = subprocess.run([OWT, *args], input=stdin, capture_output=True, text=True, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def on_pty(*args):
    """Run owt-hil with stderr (and stdout) on a pseudo-terminal; returns (rc, bytes seen)."""
    pid, fd = pty.fork()
    if pid == 0:
        os.chdir(SRC)
        os.execv(OWT, [OWT, *args])
    out = b""
    while True:
        try:
            b = os.read(fd, 65536)
        except OSError:
            break
        if not b:
            break
        out += b
    _, st = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(st), out


def write(name, text, mode="w"):
    p = os.path.join(tmp, name)
    with open(p, mode) as f:
        f.write(text)
    return p


# ---- rows: (found line, status, check) -- check returns (ok, detail) ----

def saturation_range():
    # the case peaks at 695 MN.m (our 600 s offline run: tests/bus/signal_extremes.csv)
    with open(os.path.join(SRC, "tests", "bus", "signal_extremes.csv")) as f:
        rows = [r for r in csv.DictReader(l for l in f if not l.startswith("#"))]
    peak = max(abs(float(r[k])) for r in rows if r["case"] == "issue19/paper_11mps_spi_d08"
               and r["column"] == "tower_base_moment_fa_Nm" for k in ("min", "max"))
    js = json.loads(hil("dbc", "show", "--json", DBC)[1])
    sig = [s for m in js["messages"] for s in m["signals"] if s["name"] == "TwrBaseMom_FA"][0]
    rc, out, _ = hil("run", "--help")
    return (peak < sig["maximum"] and "3 done but a model" in out.replace("\n", " ").replace("  ", " "),
            "peak %.4g N.m, range %g" % (peak, sig["maximum"]))


def decode_default_candump():
    rc, out, err = hil("dbc", "decode", DBC, stdin="  vcan0  203   [8]  00 00 10 27 00 00 00 00\n")
    return rc == 0 and "NacDisp_FA" in out, out + err


def decode_line_buffered():
    p = subprocess.Popen([OWT, "dbc", "decode", DBC], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         text=True, cwd=SRC)
    p.stdin.write("(1.000000) vcan0 203#0000102700000000\n")
    p.stdin.flush()
    line = p.stdout.readline()  # blocks until the line comes: a block-buffered decoder hangs here
    p.stdin.close()
    p.wait()
    return "NacDisp" in line, line


def decode_asc():
    asc = write("a.asc", "date Wed Dec 16 10:00:00.000 am 2026\nbase hex  timestamps absolute\n"
                "   1.000000 1  203             Rx   d 8 00 00 10 27 00 00 00 00\nend of measurement\n")
    rc, out, err = hil("dbc", "decode", DBC, asc)
    return rc == 0 and "NacDisp_FA" in out and "203" not in out.split("::")[-1], out + err


def run_status_line():
    return True, "bus_vcan_saturation (a pty in the guest)"


def sim_progress():
    rc, out = on_pty("sim", "--duration", "2", "--force", "--out", os.path.join(tmp, "s1"))
    rc2, _, err2 = hil("sim", "--duration", "2", "--force", "--out", os.path.join(tmp, "s2"))
    rc3, _, err3 = hil("sim", "--duration", "2", "--force", "--progress", "--out", os.path.join(tmp, "s3"))
    ok = (rc == 0 and b"\r\x1b[Kowt-hil sim:" in out and b"ETA" in out and rc2 == 0 and "ETA" not in err2
          and rc3 == 0 and "owt-hil sim: 100 % (2 of 2 s)" in err3)
    return ok, "pty %r; plain %r" % (out[-120:], err3[-120:])


def decode_csv_table():
    rc, out, err = hil("dbc", "decode", DBC, "--csv", stdin="(1.000000) vcan0 203#0000102700000000\n")
    rows = list(csv.reader(io.StringIO(out)))
    return rc == 0 and len(rows) >= 2 and all(len(r) == 7 for r in rows), out + err


def decode_len8_dlc():
    rc, out, err = hil("dbc", "decode", DBC, stdin="(1.000000) vcan0 7FF#1122334455667788_9\n")
    return rc == 0 and "9 bytes" not in err, out + err


def asc_lenient():
    asc = write("b.asc", "date Wed Dec 16 10:00:00.000 am 2026\nbase hex  timestamps absolute\n"
                "   1.000000 CANFD 1 Rx 203 0 0 8 64 " + " ".join(["00"] * 64) + "\n"
                "   2.000000 1  203             Rx   d 8 00 00 10 27 00 00 00 00\nend of measurement\n")
    rc1, _, e1 = hil("dbc", "decode", DBC, asc)
    rc2, out, e2 = hil("dbc", "decode", DBC, asc, "--lenient")
    return rc1 == 2 and ":3:" in e1 and rc2 == 0 and "NacDisp_FA" in out, e1 + e2


def replay_leading_spaces():
    log = write("sp.log", "  (1.000000) vcan0 203#0000102700000000\n")
    rc, out, err = hil("replay", log, "--bus", "nosuch0", "--backend", "loop")
    return rc == 2 or ("1 frame" in out + err), out + err


def fd65_and_nul():
    log = write("fd65.log", "(1.000000) vcan0 123##0" + "11" * 65 + "\n")
    rc1, _, e1 = hil("replay", log, "--bus", "vcan0", "--backend", "loop")
    rc2, _, e2 = hil("dbc", "decode", DBC, log)
    dbc = write("nul.dbc", 'VERSION ""\nBU_: X\nBO_ 100 A: 2 X\n SG_ s : 0|8@1+ (1,0) [0|0] "" X\x00\n')
    rc3, _, e3 = hil("dbc", "show", dbc)
    return (rc1 == 2 and "fd65.log:1: 65 data bytes" in e1 and rc2 == 2 and "fd65.log:1:" in e2
            and rc3 == 2 and "nul.dbc:4: NUL byte" in e3), e1 + e2 + e3


def replay_fd_flags():
    """The flags nibble kept bit for bit by replay's candump writer (on vcan: bus_vcan_canutils
    replays the same frames and candump -L shows ##F)."""
    log = write("fdf.log", "(1.000000) vcan0 1F334455##F0011\n(1.000100) vcan0 123##8AA\n")
    out = os.path.join(tmp, "fdf_out.log")
    rc, _, err = hil("replay", log, "--out", out)
    text = open(out).read() if os.path.exists(out) else ""
    return rc == 0 and "1F334455##F0011" in text and "123##CAA" in text, text + err


def long_node_names():
    p = write("long.dbc", 'VERSION ""\nBU_: N1\nBO_ 100 M: 8 N1\n SG_ s : 0|8@1+ (1,0) [0|0] "" N1\n'
              'BA_DEF_ BU_ "SystemNodeLongSymbol" STRING ;\n'
              'BA_ "SystemNodeLongSymbol" BU_ N1 "A_Very_Long_Node_Name_Beyond_32_Chars_X";\n')
    rc, out, err = hil("dbc", "show", p)
    return rc == 0 and "A_Very_Long_Node_Name_Beyond_32_Chars_X" in out, out + err


def dbc_show_full():
    rc, out, err = hil("dbc", "show", DBC)
    return rc == 0 and "Individual" in out and "CRC-8" in out, err


def dbc_encode():
    rc, out, err = hil("dbc", "encode", DBC, "NacDisp", "NacDisp_FA=1.5")
    return rc == 0 and out.startswith("203#"), out + err


def asc_writer():
    log = write("w.log", "(1.000000) vcan0 203#0000102700000000\n")
    out = os.path.join(tmp, "w.asc")
    rc, _, err = hil("replay", log, "--out", out)
    text = open(out).read() if os.path.exists(out) else ""
    return rc == 0 and "Begin Triggerblock" in text and " 203 " in text, err


def signal_outside_message():
    p = write("outside.dbc", 'VERSION ""\nBU_: X\nBO_ 100 A: 2 X\n SG_ s : 20|8@1+ (1,0) [0|0] "" X\n')
    rc, out, err = hil("dbc", "show", p)
    return rc == 2 and "lies outside message A" in err and ":4:" in err, err


def replay_bursts():
    return False, "replay: every due frame in one pass: not done (needs vcan)"


def cli_help_conventions():
    r1 = hil("dbc", "show", "--help")
    r2 = hil("help", "run")
    r3 = hil("--version")
    return (r1[0] == 0 and "usage" in r1[1] and r2[0] == 0 and "--bus" in r2[1] and r3[0] == 0,
            r1[2] + r2[2] + r3[2])


def docs_options():
    text = ""
    for d in ("docs", ""):
        for f in os.listdir(os.path.join(SRC, d) if d else SRC):
            if f.endswith(".md"):
                text += open(os.path.join(SRC, d, f), encoding="utf-8").read()
    need = ["--integrator", "--fixed-base", "--backend", "--timeout", "replay LOG"]
    miss = [n for n in need if n not in text]
    return not miss, "missing in docs: %s" % miss


def replay_v():
    log = write("v.log", "(1.000000) vcan0 123#11\n(1.000100) vcan0 123#22\n")
    rc, out, err = hil("replay", log, "--bus", "vcan0", "--backend", "loop", "-v")
    rc2, _, err2 = hil("replay", log, "--bus", "vcan0", "--backend", "loop")
    return (rc == 0 and "replay: pass 1: 2 frames, lateness max" in err and "lateness max" in err2
            and "pass 1" not in err2), err + err2


def paper_bus_config():
    rc, out, err = hil("run", "--bus", "nosuch0", "--afap", "--duration", "0.1", "--config",
                       "config/paper/paper.yaml")
    return "config/paper/bus.yaml: cannot read" not in err and "is not a whole number" not in err, err


def cycle_checked_early():
    rc, out, err = hil("run", "--bus", "nosuch0", "--afap", "--duration", "0.1", "--config",
                       "config/paper/paper.yaml", "--bus-config", "config/bus.yaml")
    # the mapping error comes before the bus is opened (and before the model is built)
    return rc == 2 and "is not a whole number" in err and "nosuch0" not in err, err


def check_map():
    rc, out, err = hil("run", "--check-map")
    rc2, out2, err2 = hil("run", "--check-map", "--config", "config/paper/paper.yaml", "--bus-config",
                          "config/bus.yaml")
    return (rc == 0 and "mapping ok" in out and rc2 == 2 and "busmap.yaml:" in err2
            and "not a whole number of 50 ms ticks" in err2), out + err + err2


def unit_aliases():
    """A firmware's DBC in degree sign, deg, rPm, and an explicit factor: in the mapping."""
    dbc = write("units.dbc", 'VERSION ""\nBU_: EMU CTL\n'
                'BO_ 512 A: 8 EMU\n SG_ Az : 0|16@1+ (0.01,0) [0|360] "\u00b0" CTL\n'
                ' SG_ P1 : 16|16@1+ (0.01,0) [0|100] "deg" CTL\n'
                ' SG_ Spd : 32|16@1+ (0.01,0) [0|20] "rPm" CTL\n'
                ' SG_ Odd : 48|16@1+ (1,0) [0|60000] "furlong" CTL\n'
                'BA_DEF_ BO_ "GenMsgCycleTime" INT 0 10000;\nBA_ "GenMsgCycleTime" BO_ 512 10;\n', "w")
    m = write("units_map.yaml", "tx:\n  - message: A\n    signals: {Az: rotor_azimuth_rad, P1: \"pitch_rad[0]\", "
              "Spd: rotor_speed_radps, Odd: {quantity: tower_base_moment_fa_Nm, factor: 1.0e-5}}\n")
    b = write("units_bus.yaml", "dbc: %s\nbusmap: %s\nmode: afap\nperiod_s: 0.01\n" % (dbc, m))
    rc, out, err = hil("run", "--check-map", "--bus-config", b)
    m2 = write("units_map2.yaml", "tx:\n  - message: A\n    signals: {Odd: tower_base_moment_fa_Nm}\n")
    b2 = write("units_bus2.yaml", "dbc: %s\nbusmap: %s\nmode: afap\nperiod_s: 0.01\n" % (dbc, m2))
    rc2, _, err2 = hil("run", "--check-map", "--bus-config", b2)
    return rc == 0 and rc2 == 2 and "furlong" in err2, out + err + err2


def quantities_listed():
    text = open(os.path.join(SRC, "docs", "bus.md"), encoding="utf-8").read()
    need = ["nacelle_disp_fa_m", "rotor_power_W", "soil_force_fa_N", "rotor_thrust_N"]
    return all(n in text for n in need), [n for n in need if n not in text]


def one_df_rule():
    """sim's summary.json and analyze give the same DF on the same record, and both state the
    rule (the issue: 0.117 Hz against 0.0083 Hz, an unstated 0.05 Hz lower limit)."""
    out = os.path.join(tmp, "df")
    rc, _, err = hil("sim", "--duration", "20", "--force", "--out", out)
    if rc:
        return False, err
    sj = json.load(open(os.path.join(out, "summary.json")))
    rc, js, err = hil("analyze", os.path.join(out, "timeseries.csv"), "--column", "nacelle_disp_fa_m",
                      "--json")
    if rc:
        return False, err
    an = json.loads(js)
    a, b = sj["nacelle_disp_fa_dominant_freq_Hz"], an["columns"]["nacelle_disp_fa_m"]["df_Hz"]
    rc, txt, _ = hil("analyze", os.path.join(out, "timeseries.csv"), "--column", "nacelle_disp_fa_m")
    rule = sj.get("dominant_freq_rule", "")
    return (abs(a - b) <= 1e-5 * abs(a) and "0.02 Hz" in rule and an.get("df_rule") == rule
            and ("# df_Hz: " + rule) in txt), "summary %r, analyze %r, rule %r" % (a, b, rule)


ROWS = [
    ("loads clipped on the bus without a word (650 MN.m, status ok)", "ok", saturation_range),
    ("  ... counted, warned, exit 3, status bit (on the bus)", "vcan bus_vcan_saturation", None),
    ("candump's default format passed through undecoded", "ok", decode_default_candump),
    ("dbc decode output block-buffered", "ok", decode_line_buffered),
    ("an .asc file echoed undecoded", "ok", decode_asc),
    ("run: no status line, watchdog trip seen at the end", "vcan bus_vcan_saturation", None),
    ("sim/experiment/reproduce-paper print no progress", "ok", sim_progress),
    ("decoded output is not a table", "ok", decode_csv_table),
    ("candump len8_dlc suffix _9 refused by dbc decode", "ok", decode_len8_dlc),
    ("ASC with one bad record rejected whole, no way to skip", "ok", asc_lenient),
    ("a log line starting with spaces skipped silently", "ok", replay_leading_spaces),
    ("a 65-byte CAN FD candump frame, a DBC with a NUL byte (file:line, exit 2)", "ok", fd65_and_nul),
    ("undefined CAN FD flag bit 0x8 dropped on replay", "ok", replay_fd_flags),
    ("long node names (SystemNodeLongSymbol) not applied", "ok", long_node_names),
    ("dbc show omits value tables, comments, receivers, mux", "ok", dbc_show_full),
    ("no encode command", "ok", dbc_encode),
    ("no ASC writer", "ok", asc_writer),
    ("a signal outside its message's length loads silently", "ok", signal_outside_message),
    ("replay falls behind on bursty logs", "vcan bus_vcan_replay_burst", None),
    ("dbc show --help, help run, --version", "ok", cli_help_conventions),
    ("run/replay/owt-ctl options in --help but not in the docs", "ok", docs_options),
    ("replay -v does nothing", "ok", replay_v),
    ("run --config config/paper/paper.yaml: missing config/paper/bus.yaml", "ok", paper_bus_config),
    ("cycle 10 ms vs 50 ms ticks found 13 s into start-up", "ok", cycle_checked_early),
    ("a mapping cannot be checked without a bus", "ok", check_map),
    ("deg sign and RPM refused as units", "ok", unit_aliases),
    ("the mappable quantities only in src/bus/emu_map.c", "ok", quantities_listed),
    ("analyze makes no plots", "test analysis_plot", None),
    ("plot-spectra renders underscores as subscripts", "test analysis_plot", None),
    ("Campbell plot's 1P/3P/6P lines look alike", "test analysis_plot", None),
    ("summary.json's dominant frequency differs from analyze's", "ok", one_df_rule),
]

bad = 0
counts = {}
for what, status, fn in ROWS:
    kind = status.split()[0]
    if fn is None:
        counts[kind] = counts.get(kind, 0) + 1
        if VERBOSE:
            print("%-6s %s (%s)" % (kind, what, status))
        continue
    try:
        ok, detail = fn()
    except Exception as e:  # a row that crashes is a failing row
        ok, detail = False, "exception %r" % e
    if kind == "open":
        verdict = "OPEN" if not ok else "PASSES-BUT-OPEN"
        bad += ok
    else:
        verdict = "ok" if ok else "FAIL"
        bad += not ok
    counts[verdict] = counts.get(verdict, 0) + 1
    if VERBOSE or verdict in ("FAIL", "PASSES-BUT-OPEN"):
        print("%-6s %s%s" % (verdict, what, "" if verdict in ("ok", "OPEN") else ": %s" % str(detail)[:400]))
print("found19: %d rows: %s" % (len(ROWS), ", ".join("%s %d" % kv for kv in sorted(counts.items()))))
sys.exit(1 if bad else 0)
