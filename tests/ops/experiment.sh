#!/bin/bash
# experiment.sh BUILD_DIR: the closed-loop damper experiments on vcan0 in one guest boot.
#  1. `owt-hil experiment config/experiments/damper_matrix.yaml --quick`: damper off / passive /
#     active (hybrid mass damper, owt-ctl) on the SPI tower (soil damping 0.8 %), parked rotor in
#     30 m/s IEC class A turbulence and the paper's 4 m / 12 s wave, the same seeds in every
#     case, lock-step at 50 ms; from metrics.csv: the active damper reduces the RMS fore-aft
#     nacelle displacement against the undamped case (and against the passive one), inside the
#     stroke.
#  2. `config/experiments/free_decay.yaml`: ring-down after a 100 kN hub force step, the sign
#     convention end to end: log decrement off = the modal damping, passive and active add
#     damping, the active law with its gains negated removes it.
# Never asserts on timing (section 0's 120 s bound only turns a hang into a failure).
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0 pass=0
ok() { pass=$((pass + 1)); echo "ok: $*"; }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
# value of column $3 in the row whose case is $2 of metrics.csv $1
col() { awk -F, -v k="$2" -v n="$3" 'NR==1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
                                      $c["case"] == k {print $c[n]}' "$1"; }
# awk condition on the values a, b
cond() { awk -v a="$1" -v b="${2:-0}" "BEGIN {exit !($3)}"; }

# 0. an emulator that cannot start (its mapping does not fit the 50 ms step: the FD matrix's
#    10 ms cycles) ends the case at once, with both exit statuses; before, owt-ctl waited its
#    600 s for the start-up answer and the experiment with it
mkdir -p "$T/bad"
sed 's#^dbc:.*#dbc: '"$SRC"'/can/owt_fd.dbc#; s#^busmap:.*#busmap: '"$SRC"'/config/busmap_fd.yaml#' \
  "$SRC/config/experiments/bus_lockstep50.yaml" > "$T/bad/bus.yaml"
sed 's#^\( *emulator_config:\).*#\1 '"$SRC"'/config/default.yaml#;
     s#^\( *controller_config:\).*#\1 '"$SRC"'/config/experiments/ctl_hmd.yaml#;
     s#^\( *bus_config:\).*#\1 bus.yaml#' "$SRC/config/experiments/free_decay.yaml" > "$T/bad/exp.yaml"
timeout 120 "$B/owt-hil" experiment "$T/bad/exp.yaml" --bus vcan0 --out "$T/bad/out" > "$T/bad/out.txt" 2>&1
rc=$?
cat "$T/bad/out.txt" | tr '\r' '\n' | grep -v '^.\[K$' | tail -n 3
if [ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -q "case off failed: owt-ctl exit .*owt-hil run exit [1-9]" "$T/bad/out.txt" &&
   grep -q "not a whole number" "$T/bad/out/cases/off/emu.out"; then
  ok "a failing emulator ends its case at once (exit $rc)"
else
  bad "failing emulator: exit $rc (124: the experiment waited for the controller)"
fi

# 1. the quick matrix
"$B/owt-hil" experiment "$SRC/config/experiments/damper_matrix.yaml" --quick --bus vcan0 --out "$T/m"
rc=$?
[ $rc -eq 0 ] && ok "matrix --quick exit 0" || bad "matrix --quick exit $rc"
M=$T/m/metrics.csv
if [ -r "$M" ]; then
  cat "$M"
  off=$(col "$M" off-spi0.8-parked30 rms_fa_m)
  pas=$(col "$M" passive-spi0.8-parked30 rms_fa_m)
  act=$(col "$M" active-spi0.8-parked30 rms_fa_m)
  red=$(col "$M" active-spi0.8-parked30 rms_fa_reduction_pct)
  red_p=$(col "$M" passive-spi0.8-parked30 rms_fa_reduction_pct)
  stroke=$(col "$M" active-spi0.8-parked30 stroke_fa_max_m)
  echo "rms fa: off $off, passive $pas (-$red_p %), active $act (-$red %), active stroke max $stroke m"
  # Measured 17.5 % on vcan (passive 16.7 %; 17.3 / 16.5 % before the 24 Gauss elements; blades at 90 deg, issue 15's plant started static;
  # point-mass plant 48.2 %: C_M 2.0 doubles the wave's load): the tower mode of the parked
  # rotor carries most of the response and has 0.45 % damping, the tuned 20 t adds ~3 %. A sign error in the active path removes the damping instead (free decay below) and
  # raises the RMS.
  cond "$red" "" 'a > 15 && a < 80' && ok "active reduces RMS fa vs off by $red %" || bad "active RMS fa reduction $red %"
  cond "$red_p" "" 'a > 10' && ok "passive reduces RMS fa vs off by $red_p %" || bad "passive RMS fa reduction $red_p %"
  # measured 0.1582 vs 0.1597 m on vcan: the active force adds to the tuned absorber (little: the
  # wave's quasi-static response at 0.083 Hz, 0.15 m of the RMS, is out of any damper's reach)
  cond "$act" "$pas" 'a < b' && ok "active RMS fa $act < passive $pas" || bad "active $act >= passive $pas"
  # well inside the stroke protection (1.4 m soft, end-stops at 2 m): the law stays linear
  # (measured 1.143 m on vcan with the gains 0.5e4 and the 24 Gauss elements, 1.137 m before; the fourth session's 1e4 reached 1.382 m, the
  # third session's 1.86e4 1.50 m)
  cond "$stroke" "" 'a > 0.1 && a < 1.3' && ok "active stroke max $stroke m" || bad "active stroke max $stroke m"
else
  bad "no metrics.csv"
fi
grep -q "Reduction against the baseline" "$T/m/report.md" 2>/dev/null && ok "report.md written" || bad "report.md"
[ -s "$T/m/plots/active-spi0.8-parked30.png" ] && ok "plot written" || bad "no plot of the active case"

# 2. free decay
"$B/owt-hil" experiment "$SRC/config/experiments/free_decay.yaml" --bus vcan0 --out "$T/d"
rc=$?
[ $rc -eq 0 ] && ok "free decay exit 0" || bad "free decay exit $rc"
D=$T/d
if [ -r "$D/metrics.csv" ]; then
  w1=0.83427  # 2 pi 0.132777 Hz, owt-hil modal (issue 15's plant, parked)
  # (no process substitution: the guest has no /dev/fd)
  decay() { python3 "$SRC/tests/ops/decay.py" "$D/cases/$1/timeseries.csv" 5 $w1; }
  set -- $(decay off); z_off=${1:-nan} f_off=${2:-nan}
  set -- $(decay passive); ze_pas=${4:-nan}
  set -- $(decay active); ze_act=${4:-nan}
  r_pas=$(col "$D/metrics.csv" passive rms_fa_m)
  r_flip=$(col "$D/metrics.csv" flipped rms_fa_m)
  echo "free decay: off zeta $z_off at $f_off Hz; zeta_eq passive $ze_pas, active $ze_act; rms passive $r_pas, flipped $r_flip"
  # owt-hil modal (SPI, soil 0.8 %): 0.1328 Hz, zeta 0.2965 %; measured 0.295 %. 10 %: the
  # regression over ~15 peaks of a signal resolved to 1e-4 m, and the soil dashpot's
  # stiffness-proportional damping is exact only for the first mode.
  cond "$z_off" "" 'a > 0.9 * 0.002965 && a < 1.1 * 0.002965' && ok "off: log decrement zeta $z_off = modal 0.2965 %" || bad "off zeta $z_off"
  cond "$f_off" "" 'a > 0.1308 && a < 0.1348' && ok "off: ring-down at $f_off Hz" || bad "off frequency $f_off"
  # Den Hartog for mu 0.0103: ~3 % (the 2-DOF model of tests/ctl gives 2.72 %);
  # measured 2.92 %, active 3.29 % on vcan with 0.5e4 (1e4: 3.41 %) (issue 15's plant; ZETA_EQ
  # from the step's own deflection)
  cond "$ze_pas" "" 'a > 0.02' && ok "passive: zeta_eq $ze_pas" || bad "passive zeta_eq $ze_pas"
  cond "$ze_act" "$ze_pas" 'a > b' && ok "active adds damping: $ze_act > $ze_pas" || bad "active zeta_eq $ze_act <= passive $ze_pas"
  cond "$r_flip" "$r_pas" 'a > b' && ok "negated gains remove damping: rms $r_flip > $r_pas" || bad "flipped rms $r_flip <= passive $r_pas"
else
  bad "no free-decay metrics.csv"
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
