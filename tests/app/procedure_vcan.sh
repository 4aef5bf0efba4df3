#!/bin/bash
# procedure_vcan.sh BUILD_DIR (inside tools/vcan-run): `owt-hil test` over a real SocketCAN
# interface (--bus vcan0: the emulator and owt-ctl's law on two CAN_RAW endpoints, lock-step)
# against the same run in process (the loop backend), for the fastest procedures of the
# shipped suite config/tests/ (watchdog, heartbeat loss, corrupted frames, sensor freeze,
# which between them stop, corrupt and resume both command streams): the same exit status, the
# same verdict lines (each with its deciding time and value), the same JUnit XML and the same
# run logs (--out; the frames of every step) apart from the header line naming the transport.
# The frames are counted across the bus, never timed: nothing here depends on timing.
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
ip link show vcan0 >/dev/null 2>&1 || { echo "SKIP: no vcan0"; exit 77; }

# one FILE TAG WANT: run FILE both ways, compare
one() {
  local file=$1 tag=$2 want=$3 rc_in rc_bus
  "$B/owt-hil" test "$file" --in-process --junit "$T/$tag-in.xml" --out "$T/$tag-in" \
    >"$T/$tag-in.txt" 2>"$T/$tag-in.err"
  rc_in=$?
  local t0=$SECONDS
  "$B/owt-hil" test "$file" --bus vcan0 --junit "$T/$tag-bus.xml" --out "$T/$tag-bus" \
    >"$T/$tag-bus.txt" 2>"$T/$tag-bus.err"
  rc_bus=$?
  echo "$tag: over vcan0 in $((SECONDS - t0)) s"
  [[ $rc_in == "$want" ]] || { bad "$tag in process: exit $rc_in, want $want"; cat "$T/$tag-in.err"; }
  [[ $rc_bus == "$want" ]] || { bad "$tag over vcan0: exit $rc_bus, want $want"; cat "$T/$tag-bus.err"; }
  local n
  n=$(grep -c ': \(pass\|fail\): ' "$T/$tag-in.txt")
  [[ $n -gt 0 ]] || bad "$tag: no verdict lines"
  if cmp -s "$T/$tag-in.txt" "$T/$tag-bus.txt"; then
    echo "ok: $tag: $n verdict lines identical (deciding times and values)"
  else
    bad "$tag: verdicts differ"; diff "$T/$tag-in.txt" "$T/$tag-bus.txt" | head -20
  fi
  cmp -s "$T/$tag-in.xml" "$T/$tag-bus.xml" && echo "ok: $tag: JUnit identical" ||
    bad "$tag: JUnit differs"
  local logs=0 f
  for f in "$T/$tag-in"/*.log; do
    [[ -e $f ]] || continue
    logs=$((logs + 1))
    local g="$T/$tag-bus/$(basename "$f")"
    grep -q "^# procedure: .*(owt-hil test, over vcan0)" "$g" || bad "$g: not over vcan0"
    grep -v '^# procedure: ' "$f" >"$T/a.log"
    grep -v '^# procedure: ' "$g" >"$T/b.log"
    cmp -s "$T/a.log" "$T/b.log" || { bad "$tag: $(basename "$f") differs"; diff "$T/a.log" "$T/b.log" | head -6; }
  done
  [[ $logs -gt 0 ]] || bad "$tag: no logs"
  echo "ok: $tag: $logs run logs compared, frame for frame"
}
# the four fastest procedures of the suite (the others and tests/app/procs/fail.yaml give
# the same result but take minutes in the guest)
for p in watchdog_command_loss heartbeat_loss corrupted_frames sensor_freeze_recovery; do
  one "$SRC/config/tests/$p.yaml" "$p" 0
done
# the bus carried the runs
rx=$(cat /sys/class/net/vcan0/statistics/rx_packets 2>/dev/null || echo 0)
echo "vcan0: $rx frames"
[[ $rx -gt 1000 ]] || bad "vcan0 carried $rx frames"
# an interface that does not exist: exit 2, named
"$B/owt-hil" test "$SRC/tests/app/procs/pass.yaml" --bus nosuchcan0 >/dev/null 2>"$T/no.err"
rc=$?
[[ $rc == 2 ]] && grep -q . "$T/no.err" && echo "ok: a missing interface: exit 2" ||
  { bad "missing interface: exit $rc"; cat "$T/no.err"; }
[[ $fail == 0 ]] && echo "procedure_vcan: ok"
exit $((fail > 0))
