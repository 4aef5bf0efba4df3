#!/bin/bash
# sweep_discon.sh HIL LIBDISCON_TEST: `owt-hil sweep` with `controller: discon` (the
# Bladed-interface host of issue 16, tests/ctl/discon_test_lib.c): 2 wind speeds on the BEM
# rotor with the rotor-speed DOF, --jobs 1 and --jobs 2 give the same metrics, and each case
# re-run alone with the `owt-hil sim --config case.yaml --discon ...` of its command.txt gives
# the same time series bit for bit; the controller holds the rotor near its set point.
set -uo pipefail
hil=$1 lib=$(realpath "$2")
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
printf 'mode normal\nspeed_ref_radps 0.7394\n' >"$t/ctl.in"
src=$(cd "$(dirname "$0")/../.." && pwd)
cat >"$t/sweep.yaml" <<YAML
sweep:
  title: "DISCON test controller, 2 speeds"
  emulator_config: $src/config/default.yaml
  controller: discon
  discon_library: $lib
  discon_infile: $t/ctl.in
  duration_s: 30
  settle_s: 20
  set: [simulation.use_aero=true, simulation.rotor_speed_dof=true, wind.kind=steady]
  factors:
    - name: wind
      options:
        - {name: v14, set: [wind.hub_speed_mps=14, simulation.schedule_wind_mps=14]}
        - {name: v16, set: [wind.hub_speed_mps=16, simulation.schedule_wind_mps=16]}
YAML
"$hil" sweep "$t/sweep.yaml" --jobs 1 --out "$t/j1" >/dev/null 2>"$t/err" || { cat "$t/err" "$t"/j1/logs/*; fail "--jobs 1"; }
"$hil" sweep "$t/sweep.yaml" --jobs 2 --out "$t/j2" >/dev/null 2>"$t/err" || { cat "$t/err"; fail "--jobs 2"; }
cmp "$t/j1/metrics.csv" "$t/j2/metrics.csv" || fail "metrics differ with --jobs"
for c in v14 v16; do
  cmd=$(grep -A1 'from this folder alone' "$t/j2/cases/$c/command.txt" | tail -1 | sed "s#--out DIR#--out $t/one$c#")
  $cmd >/dev/null 2>&1 || fail "$c: $cmd"
  cmp "$t/one$c/timeseries.csv" "$t/j2/cases/$c/timeseries.csv" || fail "$c: re-run differs"
  awk -F, -v c=$c 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "rotor_speed_radps") k = i; next }
      $1 >= 20 { e = ($k - 0.7394) / 0.7394; if (e < 0) e = -e; if (e > m) m = e }
      END { printf "%s: rotor speed within %.2f %% of 0.7394 rad/s after 20 s\n", c, 100 * m; exit !(m < 0.02) }' \
      "$t/j2/cases/$c/timeseries.csv" || fail "$c: rotor speed not held"
done
echo "sweep_discon: ok"
