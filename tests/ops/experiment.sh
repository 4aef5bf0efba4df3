#!/bin/bash
# experiment.sh BUILD_DIR: `owt-hil experiment config/experiments/demo.yaml --quick` on vcan0
# (two lock-step closed-loop cases through owt-ctl), then checks from metrics.csv that the
# active damper reduces the RMS fore-aft nacelle displacement against the undamped case under
# the same forcing, and that the report and plots exist. Never asserts on timing.
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0 pass=0
ok() { pass=$((pass + 1)); echo "ok: $*"; }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

"$B/owt-hil" experiment "$SRC/config/experiments/demo.yaml" --quick --bus vcan0 --out "$T/out"
rc=$?
[ $rc -eq 0 ] && ok "experiment exit 0" || bad "experiment exit $rc"
M=$T/out/metrics.csv
if [ -r "$M" ]; then
  cat "$M"
  # columns by name: case, rms_fa_m, rms_fa_reduction_pct
  red=$(awk -F, 'NR==1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
                 $c["case"] == "active" {print $c["rms_fa_reduction_pct"]}' "$M")
  rms_off=$(awk -F, 'NR==1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
                     $c["case"] == "off" {print $c["rms_fa_m"]}' "$M")
  echo "active: RMS fa reduction $red % (off: rms $rms_off m)"
  # Expected about 21 %: in the 20-40 s window of a resonance build-up the amplitude grows as
  # (1 - exp(-zeta w t)) / zeta, zeta 1 % undamped vs ~2.6 % with the 6e4 N s/m feedback on a
  # ~1.5e6 kg modal mass. A reduction above 10 % shows the loop damps; a sign error amplifies.
  awk -v r="$red" 'BEGIN {exit !(r > 10 && r < 80)}' && ok "active reduces RMS fa by $red %" || bad "RMS fa reduction $red %"
  awk -v x="$rms_off" 'BEGIN {exit !(x > 0.01)}' && ok "baseline is excited (rms $rms_off m)" || bad "baseline rms $rms_off"
else
  bad "no metrics.csv"
fi
grep -q "Reduction against the baseline" "$T/out/report.md" 2>/dev/null && ok "report.md written" || bad "report.md"
[ -s "$T/out/plots/active.png" ] && ok "plot written" || bad "no plots/active.png"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
