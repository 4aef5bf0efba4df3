#!/bin/sh
# test_cmd_analyze.sh OWT_HIL: `owt-hil analyze` on a generated CSV against closed forms.
#   moment_Nm = 1e6 + 3e6 cos(2 pi 0.25 t), 200 s at 20 Hz (50 whole periods, on-bin):
#     mean 1e6, rms_ac 3e6/sqrt 2, peak 4e6, p2p 6e6, DF 0.25 Hz, FAS peak 3e6;
#     rainflow: 99 half cycles of 6e6 and one of 3e6 (1 + cos(2 pi / 80)) (the last sample
#     stops short of the 51st crest), DEL = (sum n S^4 / N_eq)^(1/4), N_eq = 1 Hz x 199.95 s.
# Also: a missing column and a non-uniform time step are usage errors (exit 2).
set -eu
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$dir/ts.csv" <<'PY'
import math, sys
with open(sys.argv[1], "w") as f:
    f.write("time_s,moment_Nm,flat\n")
    for j in range(4000):
        t = j * 0.05
        f.write("%.2f,%.17g,2.5\n" % (t, 1e6 + 3e6 * math.cos(2 * math.pi * j / 80)))
PY
"$bin" analyze "$dir/ts.csv" --column moment_Nm --json --fas-out "$dir/fas.csv" > "$dir/out.json"
python3 - "$dir/out.json" "$dir/fas.csv" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
c = d["columns"]["moment_Nm"]
fail = 0
def near(name, got, want, rel):
    global fail
    ok = abs(got - want) <= rel * abs(want)
    print("%-10s %.12g vs %.12g %s" % (name, got, want, "ok" if ok else "FAIL"))
    fail += not ok
# values are printed with 12 significant digits: 1e-10 relative covers that rounding
near("n", d["n"], 4000, 0)
near("dt_s", d["dt_s"], 0.05, 1e-10)
near("mean", c["mean"], 1e6, 1e-10)
near("rms_ac", c["rms_ac"], 3e6 / math.sqrt(2), 1e-10)
near("peak", c["peak"], 4e6, 1e-10)
near("p2p", c["p2p"], 6e6, 1e-10)
near("df_Hz", c["df_Hz"], 0.25, 1e-10)
near("fas_peak", c["fas_peak"], 3e6, 1e-10)
r_end = 3e6 * (1 + math.cos(2 * math.pi / 80))
s = 99 * 0.5 * 6e6 ** 4 + 0.5 * r_end ** 4
near("del", c["del"], (s / 199.95) ** 0.25, 1e-10)
near("del_neq", d["del_neq"], 199.95, 1e-10)
rows = [l.split(",") for l in open(sys.argv[2]).read().split("\n")[1:] if l]
near("fas_bins", len(rows), 2001, 0)
near("fas[50]", float(rows[50][1]), 3e6, 1e-8)
near("fas_f50", float(rows[50][0]), 0.25, 1e-9)
sys.exit(1 if fail else 0)
PY
if "$bin" analyze "$dir/ts.csv" --column nope 2>/dev/null; then echo "missing column accepted"; exit 1; fi
rc=0; "$bin" analyze "$dir/ts.csv" --column nope 2>/dev/null || rc=$?
[ "$rc" -eq 2 ] || { echo "missing column: exit $rc, want 2"; exit 1; }
sed '100d' "$dir/ts.csv" > "$dir/gap.csv"
rc=0; "$bin" analyze "$dir/gap.csv" 2>/dev/null || rc=$?
[ "$rc" -eq 2 ] || { echo "gap in time: exit $rc, want 2"; exit 1; }
# all columns by default: text output is a header, a line per column, the DEL footnote and
# the dominant-frequency rule
n=$("$bin" analyze "$dir/ts.csv" | wc -l)
[ "$n" -eq 5 ] || { echo "text output: $n lines, want 5"; exit 1; }
"$bin" analyze "$dir/ts.csv" --m 3 --neq 1e7 | grep -q "m = 3, N_eq = 1e+07$" ||
  { echo "footnote does not give m and N_eq"; exit 1; }
echo "cmd_analyze ok"
