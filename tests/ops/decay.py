#!/usr/bin/env python3
"""decay.py TIMESERIES.csv [T0_S [W1_RADPS]]: damping ratio of a free decay from the nacelle fore-aft
displacement of an experiment case: the static deflection (mean over the record from T0_S on)
removed, the largest value of each cycle (between upward zero crossings) taken, and the log of the peaks regressed on time while they are
above 5 % of the first (below that the 1e-4 m resolution of the CAN signal and the beating of
the two damper modes dominate). zeta = -slope / w with w = 2 pi / (mean peak spacing), i.e.
the log decrement delta per cycle and zeta = delta / sqrt(4 pi^2 + delta^2). Prints
"zeta F_HZ NPEAKS ZETA_EQ" (ZETA_EQ: from the integral of the squared ring-down, below)."""
import csv
import math
import sys

path = sys.argv[1]
t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0  # the step time
t, x, pre = [], [], []
with open(path) as f:
    for row in csv.DictReader(f):
        ti = float(row["t_s"])
        if ti >= t0:
            t.append(ti)
            x.append(float(row["nacelle_disp_fa_m"]))
        else:
            pre.append(float(row["nacelle_disp_fa_m"]))
mean = sum(x) / len(x)
y = [v - mean for v in x]
# one peak per cycle: the largest value between successive upward zero crossings (small
# high-frequency content, blade modes and signal steps, would add false local maxima)
peaks, seg = [], None
for i in range(1, len(y)):
    if y[i - 1] < 0 <= y[i]:
        if seg:
            peaks.append(seg)
        seg = (t[i], y[i])
    elif seg and y[i] > seg[1]:
        seg = (t[i], y[i])
first = peaks[0][1]
use = []
for tp, yp in peaks:
    if yp < 0.05 * first:
        break
    use.append((tp, math.log(yp)))
n = len(use)
if n < 3:
    print("nan nan %d" % n)
    sys.exit(0)
mt = sum(p[0] for p in use) / n
ml = sum(p[1] for p in use) / n
slope = sum((p[0] - mt) * (p[1] - ml) for p in use) / sum((p[0] - mt) ** 2 for p in use)
period = (use[-1][0] - use[0][0]) / (n - 1)
delta = -slope * period
zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
# equivalent damping ratio of the whole ring-down: for a single DOF released at rest from
# x0, the integral of x^2 is x0^2 (1 + 4 zeta^2) / (4 zeta w) (tests/ctl/test_ctl.c); x0 is the
# static deflection (the record starts undeflected), w the first fore-aft mode w1_radps
w1 = float(sys.argv[3]) if len(sys.argv) > 3 else 2 * math.pi / period
dt = t[1] - t[0]
x2 = sum(v * v for v in y) * dt
x0 = mean - (sum(pre) / len(pre) if pre else 0.0)
r = x0 * x0 / (4 * w1 * x2)
zeta_eq = (1 - math.sqrt(max(0.0, 1 - 16 * r * r))) / (8 * r)
print("%.5f %.4f %d %.5f" % (zeta, 1.0 / period, n, zeta_eq))
