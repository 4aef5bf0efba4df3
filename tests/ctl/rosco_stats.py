#!/usr/bin/env python3
"""rosco_stats.py T0 CASE TABLE ABOVE_RATED [CASE TABLE ABOVE_RATED ...]: statistics of ROSCO
runs from t >= T0 s (rotor speed, electrical power, pitch), one line per case, and the checks
of issue 16: always no runaway (rotor speed < 1.15 x rated 0.7394 rad/s at every sample);
above rated (ABOVE_RATED = 1) mean rotor speed within 3 % of rated and mean electrical power
within 5 % of 22 MW. TABLE is either an `owt-hil sim` timeseries.csv or the emulator's bus
log decoded by `owt-hil dbc decode DBC LOG --wide` (columns Msg.Signal, pitch in deg; rows
without the plant's frames are skipped). Exit 1 when a check fails."""
import csv
import math
import sys

RATED_RADPS, RATED_W = 0.7394, 22.0e6


def load(path, t0):
    w_all, w, p, pitch = [], [], [], []
    with open(path, newline="") as f:
        rd = csv.DictReader(f)
        cols = rd.fieldnames
        if "rotor_speed_radps" in cols:
            tk, wk, pk = "t_s", "rotor_speed_radps", "gen_power_elec_W"
            bk, deg = ["pitch1_rad", "pitch2_rad", "pitch3_rad"], False
        else:
            def col(sig):
                return next(c for c in cols if c.endswith("." + sig))
            tk, wk, pk = "time_s", col("Rotor_Speed"), col("GenState_PowerElec")
            bk, deg = [col("PitchAct_B%d" % i) for i in (1, 2, 3)], True
        for r in rd:
            if not r[wk] or not r[pk] or not r[bk[0]]:
                continue
            ws = float(r[wk])
            w_all.append(ws)
            if float(r[tk]) >= t0:
                w.append(ws)
                p.append(float(r[pk]))
                b = sum(float(r[k]) for k in bk) / 3
                pitch.append(b if deg else math.degrees(b))
    return w_all, w, p, pitch


def mean(x):
    return sum(x) / len(x)


def std(x):
    m = mean(x)
    return math.sqrt(sum((v - m) ** 2 for v in x) / len(x))


t0 = float(sys.argv[1])
nbad = 0
for i in range(2, len(sys.argv) - 2, 3):
    case, path, above = sys.argv[i], sys.argv[i + 1], sys.argv[i + 2] == "1"
    try:
        w_all, w, p, pitch = load(path, t0)
    except (OSError, StopIteration, ValueError, KeyError) as e:
        print(f"FAIL: {case}: cannot read {path}: {e}")
        nbad += 1
        continue
    if not w:
        print(f"FAIL: {case}: no samples from {t0:g} s in {path}")
        nbad += 1
        continue
    wmax = max(w_all)
    print(f"{case}: {len(w_all)} samples; from {t0:g} s: rotor speed mean {mean(w):.4f} rad/s "
          f"({100 * (mean(w) / RATED_RADPS - 1):+.2f} % of rated), max {wmax:.4f} "
          f"({wmax / RATED_RADPS:.3f} x rated); power mean {mean(p) / 1e6:.3f} MW "
          f"({100 * (mean(p) / RATED_W - 1):+.2f} %), std {std(p) / 1e6:.3f} MW; "
          f"pitch mean {mean(pitch):.2f} deg, std {std(pitch):.2f} deg")
    bad = []
    if wmax >= 1.15 * RATED_RADPS:
        bad.append(f"runaway: rotor speed {wmax:.4f} >= 1.15 x rated")
    if above and abs(mean(w) / RATED_RADPS - 1) > 0.03:
        bad.append("mean rotor speed not within 3 % of rated")
    if above and abs(mean(p) / RATED_W - 1) > 0.05:
        bad.append("mean electrical power not within 5 % of 22 MW")
    for b in bad:
        print(f"FAIL: {case}: {b}")
    nbad += len(bad)
sys.exit(1 if nbad else 0)
