#!/usr/bin/env python3
"""accuracy.py LABEL REF.csv RUN.csv: the accuracy of a speed choice (tools/bench section 5).

Prints "bench accuracy label=LABEL moment_pct=.. accel_pct=.. moment_ss_pct=.. accel_ss_pct=.."
with the RMS difference of the tower-base moment and the nacelle acceleration (fore-aft, then
side-side) of RUN against REF (the exact configuration), in % of REF's standard deviation,
over the rows both have."""
import csv
import math
import sys

COLS = (("moment_pct", "tower_base_moment_fa_Nm"), ("accel_pct", "nacelle_accel_fa_mps2"),
        ("moment_ss_pct", "tower_base_moment_ss_Nm"), ("accel_ss_pct", "nacelle_accel_ss_mps2"))


def column(path, name):
    with open(path, newline="") as f:
        return [float(r[name]) for r in csv.DictReader(f)]


def rms_pct(a, b):
    n = min(len(a), len(b))
    if n == 0:
        return float("nan")
    m = sum(a[:n]) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in a[:n]) / n)
    e = math.sqrt(sum((y - x) ** 2 for x, y in zip(a[:n], b[:n])) / n)
    return 100.0 * e / sd if sd > 0 else float("nan")


def main():
    label, ref, run = sys.argv[1:4]
    out = [f"label={label}"]
    for key, col in COLS:
        out.append(f"{key}={rms_pct(column(ref, col), column(run, col)):.4f}")
    print("bench accuracy " + " ".join(out))


if __name__ == "__main__":
    main()
