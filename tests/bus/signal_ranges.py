#!/usr/bin/env python3
"""signal_ranges.py OWT_HIL SOURCE_DIR: no case in config/ saturates the default CAN matrices.

For can/owt.dbc with config/busmap.yaml and can/owt_fd.dbc with config/busmap_fd.yaml, every
TX signal mapped to a model output must hold the extremes of that output over every case of
tests/bus/signal_extremes.csv (written by tools/signal-extremes: the paper's load cases over
their full 600 s record, every experiment's matrix, config/default.yaml, all simulated offline)
with HEADROOM to spare at both ends (the table's offline active-damper cases are their passive
twins). The table must list exactly the cases tools/signal-extremes --list names today, so a
new case in config/ fails here until the table is regenerated. Angles of a full turn (rotor
azimuth) are taken modulo the turn by the emulator and are not checked."""
import csv
import json
import math
import os
import subprocess
import sys

HEADROOM = 0.05  # of the range's half-width at each end

hil, src = sys.argv[1], sys.argv[2]
fails = []


def fail(msg):
    fails.append(msg)
    print("FAIL: " + msg)


def read_extremes(path):
    with open(path, newline="") as f:
        rows = [l for l in f if not l.startswith("#")]
    ext = {}
    for r in csv.DictReader(rows):
        ext.setdefault(r["case"], {})[r["column"]] = (float(r["min"]), float(r["max"]))
    return ext


def vector_names():
    """C form field[i] -> element name, from the V(...) rows of include/owt/quantities.h."""
    import re
    text = open(os.path.join(src, "include", "owt", "quantities.h")).read()
    out = {}
    for m in re.finditer(r'V\((\w+),\s*(\d+),((?:\s*"\w+",)+)', text.replace("\\\n", " ")):
        for i, n in enumerate(re.findall(r'"(\w+)"', m.group(3))[:int(m.group(2))]):
            out["%s[%d]" % (m.group(1), i)] = n
    return out


VEC = vector_names()


def column_of(q):
    """busmap quantity -> timeseries.csv column (owt/quantities.h names; C form field[i])."""
    return VEC.get(q, q)


def unit_factor(col, unit):
    """DBC unit per SI unit of the column (the units the shipped matrices use)."""
    if col.endswith("_rad"):
        return {"deg": 180.0 / math.pi, "rad": 1.0}[unit]
    if col.endswith("_radps"):
        return {"rad/s": 1.0, "rpm": 30.0 / math.pi}[unit]
    si = {"_Nm": ("N.m",), "_N": ("N",), "_m": ("m",), "_mps": ("m/s",), "_mps2": ("m/s^2",),
          "_W": ("W",)}
    for suf, units in si.items():
        if col.endswith(suf) and unit in units:
            return 1.0
    raise KeyError("%s in %r" % (col, unit))


table = os.path.join(src, "tests", "bus", "signal_extremes.csv")
ext = read_extremes(table)
listed = subprocess.run([sys.executable, os.path.join(src, "tools", "signal-extremes"), "--list"],
                        stdout=subprocess.PIPE, check=True, text=True).stdout
want = [l.split(": sim ")[0] for l in listed.splitlines() if l.strip()]
for c in want:
    if c not in ext:
        fail("case %s is not in %s: run tools/signal-extremes" % (c, table))
for c in ext:
    if c not in want:
        fail("case %s of %s no longer exists: run tools/signal-extremes" % (c, table))
for must in ("paper/c25_fixed", "experiments/damper_matrix/off_spi0.8_parked30", "default"):
    if must not in ext:
        fail("the table lacks %s" % must)

import yaml  # noqa: E402

checked = 0
MAPS = [("can/owt.dbc", "config/busmap.yaml"), ("can/owt_fd.dbc", "config/busmap_fd.yaml")]
for extra in (("can/owt.dbc", "config/busmap_discon.yaml"), ("can/owt_fd.dbc", "config/busmap_discon_fd.yaml"),
              ("can/owt.dbc", "config/paper/busmap.yaml")):
    if os.path.exists(os.path.join(src, extra[1])):
        MAPS.append(extra)
for dbc, busmap in MAPS:
    js = json.loads(subprocess.run([hil, "dbc", "show", "--json", os.path.join(src, dbc)],
                                   stdout=subprocess.PIPE, check=True).stdout)
    sigs = {s["name"]: s for m in js["messages"] for s in m["signals"]}
    with open(os.path.join(src, busmap)) as f:
        bm = yaml.safe_load(f)
    for m in bm["tx"]:
        for sname, q in m["signals"].items():
            if isinstance(q, dict):
                q = q["quantity"]
            if q.startswith("status.") or "azimuth" in q:
                continue
            s = sigs[sname]
            col = column_of(q)
            try:
                k = unit_factor(col, s["unit"])
            except KeyError as e:
                fail("%s %s: no unit conversion for %s" % (dbc, sname, e))
                continue
            lo, hi = s["minimum"], s["maximum"]
            margin = HEADROOM * (hi - lo) / 2
            worst_lo, worst_hi = math.inf, -math.inf
            ncases = 0
            for case, cols in ext.items():
                if col not in cols:
                    # every case of the table is simulated by today's model: a case without
                    # a mapped output is a stale row (regenerate with tools/signal-extremes)
                    fail("%s: case %s has no column %s (stale: rerun tools/signal-extremes)"
                         % (table, case, col))
                    continue
                ncases += 1
                vlo, vhi = cols[col][0] * k, cols[col][1] * k
                worst_lo, worst_hi = min(worst_lo, vlo), max(worst_hi, vhi)
                # a range starting at 0 (speeds, torque) holds values that are never negative
                floor = lo if lo == 0 else lo + margin
                if vlo < floor or vhi > hi - margin:
                    fail("%s %s (%s): case %s spans [%.6g, %.6g] %s, range [%g|%g] with %.0f %% headroom"
                         % (dbc, sname, q, case, vlo, vhi, s["unit"], lo, hi, HEADROOM * 100))
            if not ncases:
                fail("%s %s (%s): no case of the table has column %s" % (busmap, sname, q, col))
                continue
            checked += 1
            print("%-26s %-22s %-26s %2d cases [%.5g, %.5g] in [%g|%g] %s (%.0f %% of the range used)"
                  % (busmap, sname, q, ncases, worst_lo, worst_hi, lo, hi, s["unit"],
                     100 * max(abs(worst_lo), abs(worst_hi)) / max(abs(lo), abs(hi))))
print("%d signal(s) checked against %d case(s)" % (checked, len(ext)))
if not checked:
    fail("no signal checked")
sys.exit(1 if fails else 0)
