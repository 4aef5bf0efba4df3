#!/usr/bin/env python3
"""rosco_stats.py CASE TIMESERIES T0 ABOVE_RATED: statistics of a ROSCO run from t >= T0 s
(rotor speed, electrical power, pitch), printed as one line, and the checks of issue 16:
always no runaway (rotor speed < 1.15 x rated 0.7394 rad/s at every sample); above rated
(ABOVE_RATED = 1) mean rotor speed within 3 % of rated and mean electrical power within 5 %
of 22 MW. Exit 1 when a check fails."""
import csv
import math
import sys

case, path, t0, above = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4] == "1"
RATED_RADPS, RATED_W = 0.7394, 22.0e6
w_all, w, p, pitch = [], [], [], []
with open(path, newline="") as f:
    for r in csv.DictReader(f):
        ws = float(r["rotor_speed_radps"])
        w_all.append(ws)
        if float(r["t_s"]) >= t0:
            w.append(ws)
            p.append(float(r["gen_power_elec_W"]))
            pitch.append(math.degrees((float(r["pitch1_rad"]) + float(r["pitch2_rad"]) +
                                       float(r["pitch3_rad"])) / 3))


def mean(x):
    return sum(x) / len(x)


def std(x):
    m = mean(x)
    return math.sqrt(sum((v - m) ** 2 for v in x) / len(x))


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
sys.exit(1 if bad else 0)
