#!/bin/bash
# sweep.sh HIL SRC: `owt-hil sweep` (issue 17). The 12-case table (3 speeds x 2 seeds x 2
# foundations, 60 s, tests/app/sweep12.yaml) gives byte-identical metric and lifetime tables
# with --jobs 1 and --jobs 2; every case re-run alone from its folder's case.yaml with
# `owt-hil sim` reproduces its time series bit for bit; cases run one by one with
# --case-index give the same metrics; --aggregate again gives the same tables. The closed
# loop (owt-ctl's law in process, tests/app/sweep_ctl.yaml) is the same with 1 and 2 jobs.
set -euo pipefail
hil=$1 src=$2
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$hil" sweep "$src/tests/app/sweep12.yaml" --jobs 1 --out "$t/j1" >"$t/j1.out" 2>"$t/j1.err" ||
  { cat "$t/j1.err"; fail "--jobs 1"; }
"$hil" sweep "$src/tests/app/sweep12.yaml" --jobs 2 --out "$t/j2" >"$t/j2.out" 2>"$t/j2.err" ||
  { cat "$t/j2.err"; fail "--jobs 2"; }
cmp "$t/j1/metrics.csv" "$t/j2/metrics.csv" || fail "metrics.csv differs between --jobs 1 and 2"
cmp "$t/j1/lifetime.csv" "$t/j2/lifetime.csv" || fail "lifetime.csv differs between --jobs 1 and 2"
rows=$(($(wc -l <"$t/j2/metrics.csv") - 1))
[[ $rows == 12 ]] || fail "metrics.csv has $rows cases, want 12"
# 2 groups (the soils cu70, cu60) x 12 channels (6 support, 6 blade root) x 3 exponents
life=$(($(wc -l <"$t/j2/lifetime.csv") - 1))
[[ $life == 72 ]] || fail "lifetime.csv has $life rows, want 72"
for b in 1 2 3; do for k in moop mip; do
  grep -q "^cu70,blade${b}_root_${k}_Nm,10," "$t/j2/lifetime.csv" || fail "no blade $b root $k DEL"
done; done
# the numbers: every DEL positive and finite; the softer clay (c_u 60 kPa) gives a larger
# tower-base fa lifetime DEL (m = 4) than the c_u 70 kPa clay
awk -F, 'NR > 1 && !($5 > 0 && $5 < 1e12) { print "bad DEL: " $0; bad = 1 } END { exit bad }' \
  "$t/j2/lifetime.csv" || fail "lifetime DEL not positive"
c70=$(awk -F, '$1 == "cu70" && $2 == "tower_base_moment_fa_Nm" && $3 == 4 { print $5 }' "$t/j2/lifetime.csv")
c60=$(awk -F, '$1 == "cu60" && $2 == "tower_base_moment_fa_Nm" && $3 == 4 { print $5 }' "$t/j2/lifetime.csv")
echo "lifetime DEL tower base fa (m 4, 1 Hz): c_u 70 kPa $c70 N m, c_u 60 kPa $c60 N m"
awk -v a="$c70" -v b="$c60" 'BEGIN { exit !(a > 0 && b > a) }' || fail "lifetime DELs of the two soils"
grep -q "cu_Pa: 60000" "$t/j2/cases/v12-seed1-cu60/case.yaml" || fail "cu60 case.yaml: not the weak clay"

# every case alone from its case.yaml: the same time series, bit for bit
n=0
mkdir -p "$t/one"
for c in "$t/j2"/cases/*/; do
  name=$(basename "$c")
  "$hil" sim --config "$c/case.yaml" --out "$t/one/$name" >/dev/null 2>"$t/one.err" ||
    { cat "$t/one.err"; fail "sim --config $name/case.yaml"; }
  cmp "$c/timeseries.csv" "$t/one/$name/timeseries.csv" || fail "$name: sim from case.yaml differs"
  cmp "$c/timeseries.csv" "$t/j1/cases/$name/timeseries.csv" || fail "$name: --jobs 1 differs"
  n=$((n + 1))
done
[[ $n == 12 ]] || fail "$n case folders, want 12"
# three cases one by one with --case-index, into a fresh folder
for i in 0 5 11; do
  "$hil" sweep "$src/tests/app/sweep12.yaml" --case-index $i --out "$t/ci" >/dev/null 2>"$t/ci.err" ||
    { cat "$t/ci.err"; fail "--case-index $i"; }
  name=$(awk -F, -v i=$i '$1 == i { print $2 }' "$t/j2/metrics.csv")
  cmp "$t/ci/cases/$name/metrics.csv" "$t/j2/cases/$name/metrics.csv" || fail "--case-index $i"
done
# the aggregation alone reproduces the tables
cp "$t/j2/metrics.csv" "$t/j2/lifetime.csv" "$t/"
"$hil" sweep --aggregate "$t/j2" >/dev/null || fail "--aggregate"
cmp "$t/metrics.csv" "$t/j2/metrics.csv" && cmp "$t/lifetime.csv" "$t/j2/lifetime.csv" ||
  fail "--aggregate gives other tables"
grep -q "Lifetime damage-equivalent loads" "$t/j2/report.md" || fail "report.md"

# the closed loop in process: owt-ctl's law through the loop backend
"$hil" sweep "$src/tests/app/sweep_ctl.yaml" --jobs 1 --out "$t/c1" >/dev/null 2>"$t/c1.err" ||
  { cat "$t/c1.err"; fail "closed loop --jobs 1"; }
"$hil" sweep "$src/tests/app/sweep_ctl.yaml" --jobs 2 --out "$t/c2" >/dev/null 2>"$t/c2.err" ||
  { cat "$t/c2.err"; fail "closed loop --jobs 2"; }
cmp "$t/c1/metrics.csv" "$t/c2/metrics.csv" || fail "closed loop: metrics differ with --jobs"
for c in "$t/c2"/cases/*/; do
  name=$(basename "$c")
  for f in timeseries.csv bus.csv emu.log; do
    cmp "$c/$f" "$t/c1/cases/$name/$f" || fail "closed loop $name/$f differs with --jobs"
  done
done
# the active damper acted: its damper force column is not all zero, the off case's is
off=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "damper_force_fa_N") c = i; next }
               $c != 0 { n++ } END { print n + 0 }' "$t/c2/cases/ctloff/timeseries.csv")
act=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "damper_force_fa_N") c = i; next }
               $c != 0 { n++ } END { print n + 0 }' "$t/c2/cases/ctlactive/timeseries.csv")
echo "steps with a damper force: off $off, active $act (of 600)"
[[ $off == 0 && $act -gt 300 ]] || fail "damper force: off $off, active $act"
echo "sweep: ok"
