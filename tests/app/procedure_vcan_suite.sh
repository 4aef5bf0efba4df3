#!/bin/bash
# procedure_vcan_suite.sh BUILD_DIR (inside tools/vcan-run, one guest boot, vcan0): the whole
# shipped suite config/tests/ (8 procedures, owt-ctl's law on a second CAN_RAW endpoint of
# vcan0) against the same run in process (the loop backend): the same exit status, verdict
# lines (each with its deciding time and value), JUnit XML and run logs (--out; every frame
# of every step) apart from the header line naming the transport. The frames are counted
# across the bus, never timed: nothing here depends on timing. About 15 800 steps: 2.5 to
# 3 min in the UML guest on the loaded 2-core machine (ctest label "long").
source "$(dirname "$0")/../bus/vcan_common.sh"
set +e +o pipefail # each exit status is checked where it matters
vcan_setup "$1"
vcan_need vcan0

# 1. the whole suite, in process and over vcan0
suite=$src/config/tests/tower_damper_qualification.yaml
"$b/owt-hil" test "$suite" --in-process --junit "$tmp/in.xml" --out "$tmp/in" >"$tmp/in.txt" 2>"$tmp/in.err"
rc_in=$?
t0=$SECONDS
"$b/owt-hil" test "$suite" --bus vcan0 --junit "$tmp/bus.xml" --out "$tmp/bus" >"$tmp/bus.txt" 2>"$tmp/bus.err"
rc_bus=$?
echo "suite over vcan0: $((SECONDS - t0)) s"
[[ $rc_in == 0 && $rc_bus == 0 ]] || { bad "suite: exit $rc_in in process, $rc_bus over vcan0"; cat "$tmp/in.err" "$tmp/bus.err"; }
grep -q "suite tower_damper_qualification: 8 of 8 procedures passed" "$tmp/bus.txt" || bad "suite line"
n=$(grep -c ': \(pass\|fail\): ' "$tmp/in.txt")
cmp -s "$tmp/in.txt" "$tmp/bus.txt" && echo "ok: suite: $n verdict lines identical (deciding times and values)" ||
  { bad "suite: verdicts differ"; diff "$tmp/in.txt" "$tmp/bus.txt" | head -20; }
cmp -s "$tmp/in.xml" "$tmp/bus.xml" && echo "ok: suite: JUnit identical" || bad "suite: JUnit differs"
grep -q "^# procedure: .*(owt-hil test, over vcan0)" "$tmp/bus/heartbeat_loss.log" || bad "not over vcan0"
same_logs "$tmp/in" "$tmp/bus" suite

[[ $fail == 0 ]] && echo "procedure_vcan_suite: ok"
exit $((fail > 0))
