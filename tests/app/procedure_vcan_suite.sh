#!/bin/bash
# procedure_vcan_suite.sh BUILD_DIR (inside tools/vcan-run, one guest boot, vcan0): the whole
# shipped suite config/tests/ (8 procedures, owt-ctl's law on a second CAN_RAW endpoint of
# vcan0) against the same run in process (the loop backend): the same exit status, verdict
# lines (each with its deciding time and value), JUnit XML and run logs (--out; every frame
# of every step) apart from the header line naming the transport. The frames are counted
# across the bus, never timed: nothing here depends on timing. About 15 800 steps: 2.5 to
# 3 min in the UML guest on the loaded 2-core machine (ctest label "long").
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
ip link show vcan0 >/dev/null 2>&1 || { echo "SKIP: no vcan0"; exit 77; }

# logs DIR_A DIR_B TAG: every run log of A equals B's but for the header line naming the run
logs() {
  local n=0 f g
  for f in "$1"/*.log; do
    [[ -e $f ]] || continue
    n=$((n + 1))
    g="$2/$(basename "$f")"
    grep -v '^# procedure: ' "$f" >"$T/a.log"
    grep -v '^# procedure: ' "$g" >"$T/b.log" 2>/dev/null
    cmp -s "$T/a.log" "$T/b.log" || { bad "$3: $(basename "$f") differs"; diff "$T/a.log" "$T/b.log" | head -6; }
  done
  [[ $n -gt 0 ]] && echo "ok: $3: $n run logs identical, frame for frame" || bad "$3: no logs"
}

# 1. the whole suite, in process and over vcan0
suite=$SRC/config/tests/tower_damper_qualification.yaml
"$B/owt-hil" test "$suite" --in-process --junit "$T/in.xml" --out "$T/in" >"$T/in.txt" 2>"$T/in.err"
rc_in=$?
t0=$SECONDS
"$B/owt-hil" test "$suite" --bus vcan0 --junit "$T/bus.xml" --out "$T/bus" >"$T/bus.txt" 2>"$T/bus.err"
rc_bus=$?
echo "suite over vcan0: $((SECONDS - t0)) s"
[[ $rc_in == 0 && $rc_bus == 0 ]] || { bad "suite: exit $rc_in in process, $rc_bus over vcan0"; cat "$T/in.err" "$T/bus.err"; }
grep -q "suite tower_damper_qualification: 8 of 8 procedures passed" "$T/bus.txt" || bad "suite line"
n=$(grep -c ': \(pass\|fail\): ' "$T/in.txt")
cmp -s "$T/in.txt" "$T/bus.txt" && echo "ok: suite: $n verdict lines identical (deciding times and values)" ||
  { bad "suite: verdicts differ"; diff "$T/in.txt" "$T/bus.txt" | head -20; }
cmp -s "$T/in.xml" "$T/bus.xml" && echo "ok: suite: JUnit identical" || bad "suite: JUnit differs"
grep -q "^# procedure: .*(owt-hil test, over vcan0)" "$T/bus/heartbeat_loss.log" || bad "not over vcan0"
logs "$T/in" "$T/bus" suite

[[ $fail == 0 ]] && echo "procedure_vcan_suite: ok"
exit $((fail > 0))
