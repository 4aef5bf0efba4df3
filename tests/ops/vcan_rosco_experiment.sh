#!/bin/bash
# vcan_rosco_experiment.sh BUILD_DIR: `owt-hil experiment config/experiments/rosco_td.yaml
# --quick` on vcan0 (docs/experiments.md): ROSCO 2.10.1 baseline, ROSCO with TD_Mode = 1
# (discon_set) and owt-ctl's hybrid mass damper with its PI pitch law, SPI, 18 m/s class A
# turbulence (the same seed), 60 s each at a 50 ms lock-step step. ROSCO is built from
# OWT_ROSCO_DIR (tests/ctl/rosco_build.sh; skipped with the reason when unset) on the host,
# which also checks the results: only the experiment runs in the vcan guest (tools/vcan-run;
# building ROSCO in the guest took 260 s against 64 s on the host, docs/controllers.md 6).
#  1. the experiment exits 0; metrics.csv has the three rows with finite RMS and DEL of the
#     tower-base fore-aft moment and RMS of the nacelle fore-aft displacement;
#  2. report.md labels each case by its controller (the library's file name with its
#     discon_set overrides; owt-ctl with its mode and ctl_set), and links the plots when
#     gnuplot is there.
# Never asserts on timing.
set -u
B=$(cd "$1" && pwd)
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
lib=$(bash "$SRC/tests/ctl/rosco_build.sh" "$B")
rc=$?
[ $rc -eq 0 ] || exit $rc
IN=${OWT_ROSCO_DISCON_IN:-$OWT_ROSCO_DIR/iea22/IEA-22-280-RWT-Monopile/IEA-22-280-RWT_DISCON.IN}
[ -r "$IN" ] || { echo "SKIP: no DISCON.IN at $IN"; exit 77; }
export OWT_ROSCO_LIB=$lib OWT_ROSCO_DISCON_IN=$IN
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $*"; }
bad() { fail=1; echo "FAIL: $*"; }
col() { awk -F, -v k="$2" -v n="$3" 'NR==1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
                                      $c["case"] == k {print $c[n]}' "$1"; }
"$SRC/tools/vcan-run" -n 1 --timeout 900 -- \
  "$B/owt-hil" experiment "$SRC/config/experiments/rosco_td.yaml" --quick --bus vcan0 --out "$T/x"
rc=$?
[ $rc -eq 0 ] && ok "experiment --quick exit 0" || bad "experiment --quick exit $rc"
M=$T/x/metrics.csv R=$T/x/report.md
[ -r "$M" ] && cat "$M"
for c in rosco rosco_td owtctl_hmd; do
  for k in rms_fa_m rms_mb_fa_Nm del_fa_Nm; do
    v=$(col "$M" $c $k 2>/dev/null)
    if awk -v v="$v" 'BEGIN {exit !(v != "" && v + 0 == v && v > 0 && v < 1e300)}'; then
      ok "$c: $k = $v"
    else
      bad "$c: $k is '$v' (not a finite positive number)"
    fi
  done
done
[ -r "$R" ] && cat "$R"
for want in "| rosco | libdiscon.so (LoggingLevel=0) |" \
            "| rosco_td | libdiscon.so (LoggingLevel=0, TD_Mode=1, FA_KI=0.005" \
            "| owtctl_hmd | owt-ctl active (ctl.pitch.law=pi, ctl.damper.band_Hz=0.1378" "RMS Mb fa (MNm)"; do
  grep -qF -- "$want" "$R" 2>/dev/null && ok "report: '$want'" || bad "report lacks '$want'"
done
[ $fail -eq 0 ] && echo "vcan_rosco_experiment: all checks passed"
exit $fail
