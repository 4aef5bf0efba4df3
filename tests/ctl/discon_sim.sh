#!/bin/bash
# discon_sim.sh OWT_HIL LIBDISCON_TEST: `owt-hil sim --discon` with the test controller
# library (tests/ctl/discon_test_lib.c) on the BEM rotor with the rotor-speed DOF:
#  - 15 m/s steady wind: the rotor speed settles within 2 % of the set point 0.7394 rad/s
#    (every sample after 20 s) and the mean over 20..60 s is within 0.5 %;
#  - a controller period of 5 plant steps settles too; 0.015 s (not a multiple) is refused;
#  - warning mode (aviFAIL > 0): the message is printed, the run completes (exit 0);
#  - failure mode (aviFAIL < 0 at 10 s): the message, the emulator's safe state, exit 1,
#    the rows up to the safe state kept, no summary.
set -u
hil=$1 lib=$2
tmp=$(mktemp -d /tmp/owt_discon_sim.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }
plant=(--set simulation.use_aero=true --set simulation.rotor_speed_dof=true
       --set wind.kind=steady --set wind.hub_speed_mps=15 --set simulation.schedule_wind_mps=15)
printf '# the test controller, default gains\nmode normal\nspeed_ref_radps 0.7394\n' > "$tmp/normal.in"
printf 'mode warn\n' > "$tmp/warn.in"
printf 'mode fail\nfail_at_s 10\n' > "$tmp/fail.in"

# settle: column rotor_speed_radps after 20 s
settle() { # DIR LABEL
    awk -F, -v lab="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "rotor_speed_radps") c = i; next }
        $1 >= 20 { w = $c; e = (w - 0.7394) / 0.7394; if (e < 0) e = -e; if (e > m) m = e; s += w; n++ }
        END { mean = s / n; printf "%s: rotor speed after 20 s: mean %.6f rad/s (%.3f %%), max deviation %.3f %%\n",
                  lab, mean, 100 * (mean - 0.7394) / 0.7394, 100 * m;
              if (!(n > 0) || m > 0.02) { print "FAIL: " lab ": not within 2 %"; exit 1 }
              d = (mean - 0.7394) / 0.7394; if (d < 0) d = -d; if (d > 0.005) { print "FAIL: " lab ": mean off by more than 0.5 %"; exit 1 } }' \
        "$1/timeseries.csv"
}

if "$hil" sim --duration 60 "${plant[@]}" --discon "$lib" --discon-infile "$tmp/normal.in" \
       --out "$tmp/o1" 2> "$tmp/e1"; then
    settle "$tmp/o1" "every plant step" || fail=1
    grep -q "6001 controller calls every 1 plant steps, 0 warnings" "$tmp/e1" || { cat "$tmp/e1"; bad "calls line"; }
else
    cat "$tmp/e1"; bad "normal run exit status"
fi

if "$hil" sim --duration 60 "${plant[@]}" --discon "$lib" --discon-infile "$tmp/normal.in" \
       --discon-dt 0.05 --out "$tmp/o5" 2> "$tmp/e5"; then
    settle "$tmp/o5" "every 5 plant steps" || fail=1
    grep -q "1201 controller calls every 5 plant steps" "$tmp/e5" || { cat "$tmp/e5"; bad "calls line (5)"; }
else
    cat "$tmp/e5"; bad "--discon-dt 0.05 exit status"
fi

"$hil" sim --duration 1 "${plant[@]}" --discon "$lib" --discon-infile "$tmp/normal.in" \
    --discon-dt 0.015 --out "$tmp/o15" 2> "$tmp/e15"
rc=$?
[ $rc -eq 2 ] || bad "--discon-dt 0.015: exit $rc, want 2"
grep -q "not a whole multiple of the plant step" "$tmp/e15" || { cat "$tmp/e15"; bad "multiple message"; }
"$hil" sim --duration 1 --discon "$lib" --out "$tmp/oo" 2> "$tmp/eo"
[ $? -eq 2 ] || bad "--discon without --discon-infile: want exit 2"

if "$hil" sim --duration 2 "${plant[@]}" --discon "$lib" --discon-infile "$tmp/warn.in" \
       --out "$tmp/ow" 2> "$tmp/ew"; then
    grep -q "controller warning at t = 0 s: discon_test: warning mode selected" "$tmp/ew" ||
        { cat "$tmp/ew"; bad "warning message"; }
else
    cat "$tmp/ew"; bad "warning run exit status"
fi

"$hil" sim --duration 60 "${plant[@]}" --discon "$lib" --discon-infile "$tmp/fail.in" \
    --out "$tmp/of" 2> "$tmp/ef"
rc=$?
[ $rc -eq 1 ] || bad "failure mode: exit $rc, want 1"
grep -q "controller failed at t = 10 s: discon_test: deliberate failure at t = 10.000 s" "$tmp/ef" ||
    { cat "$tmp/ef"; bad "failure message"; }
grep -q "safe state (emulator watchdog" "$tmp/ef" || { cat "$tmp/ef"; bad "safe state message"; }
[ ! -e "$tmp/of/summary.json" ] || bad "failure mode wrote summary.json"
last=$(tail -n 1 "$tmp/of/timeseries.csv" | cut -d, -f1)
awk -v t="$last" 'BEGIN { exit !(t > 10 && t < 12) }' || bad "failure mode: last row at $last s, want (10, 12)"
echo "failure mode: last row at t = $last s"

[ $fail -eq 0 ] && echo "discon_sim: all checks passed"
exit $fail
