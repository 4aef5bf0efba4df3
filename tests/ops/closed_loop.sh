#!/bin/bash
# closed_loop.sh BUILD_DIR: vcan checks of the ctl area in one guest boot (2 interfaces):
#  1. a lock-step closed loop, `owt-hil run --lockstep` + `owt-ctl --lockstep` on vcan0;
#  2. `owt-hil resim` of its log matches bit for bit (exit 0), and of the CAN FD loop's (1b);
#  3. the same log with one DamperCmd changed (valid CRC) diverges at the step that command
#     took effect (exit 1, "step 50");
#  4. our log replayed by can-utils canplayer onto vcan0 and captured by candump: python-can's
#     candump-log reader reads the same frames as from our file;
#  5. `owt-hil replay` of the shared logs (candump and Vector ASC) onto vcan0 (and with --map
#     onto vcan1, with --ids filtered): candump captures, read by python-can, equal the
#     original logs' frames (error frames are not sendable and left out).
# Never asserts on timing.
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
DATA=${OWT_DATA_DIR:-$SRC/tests/data}
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
CF="$PY $SRC/tests/ops/canframes.py"
T=$(mktemp -d)
fail=0 pass=0
ok() { pass=$((pass + 1)); echo "ok: $*"; }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
cleanup() { for p in $(jobs -p); do kill "$p" 2>/dev/null; done; rm -rf "$T"; }
trap cleanup EXIT

# Start candump -L on IFACE into FILE and return once it provably receives (a marker frame
# 7FF#EE sent until it shows up; markers are filtered out when comparing).
capture() {
  local iface=$1 file=$2
  candump -r 8000000 -L "$iface" > "$file" &
  CAP_PID=$!
  for _ in $(seq 1 200); do
    cansend "$iface" 7FF#EE
    grep -q "7FF#EE" "$file" 2>/dev/null && return 0
    sleep 0.05
  done
  return 1
}
# candump may lag behind a fast replay: stop it once its file has stopped growing
stop_capture() {
  local file=${1:-} prev=-1 n
  while [ -n "$file" ]; do
    sleep 0.5
    n=$(wc -l < "$file")
    [ "$n" -eq "$prev" ] && break
    prev=$n
  done
  sleep 0.2
  kill -INT "$CAP_PID" 2>/dev/null
  wait "$CAP_PID" 2>/dev/null
}

EXP=$SRC/config/experiments
RUNARGS=(--config "$SRC/config/default.yaml" --bus-config "$EXP/bus_lockstep.yaml"
         --set simulation.dt_s=0.02 --set turbine.damper.enabled=true
         --set turbine.damper.mass_kg=50000 --set turbine.damper.stiffness_Npm=5000)
RESIM=(--config "$SRC/config/default.yaml" --bus-config "$EXP/bus_lockstep.yaml"
       --dbc "$SRC/can/owt.dbc" --map "$EXP/busmap_lockstep.yaml"
       --set simulation.dt_s=0.02 --set turbine.damper.enabled=true
       --set turbine.damper.mass_kg=50000 --set turbine.damper.stiffness_Npm=5000)

# A lock-step closed loop of 200 steps: `owt-hil run --lockstep` in the background, owt-ctl as
# the master. loop TAG EMULATOR-ARGS... -- CTL-ARGS...: log $T/TAG.log, emulator output
# $T/TAG-emu.out, owt-ctl's stderr $T/TAG-ctl.err; sets rc_ctl and rc_emu.
loop() {
  local tag=$1 emu_args=()
  shift
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do emu_args+=("$1"); shift; done
  shift
  "$B/owt-hil" run --bus vcan0 --lockstep --log "$T/$tag.log" "${emu_args[@]}" > "$T/$tag-emu.out" 2>&1 &
  local emu=$!
  "$B/owt-ctl" --bus vcan0 --lockstep --steps 200 --config "$SRC/config/ctl.yaml" "$@" 2> "$T/$tag-ctl.err"
  rc_ctl=$?
  wait $emu
  rc_emu=$?
}

# 1. closed loop, 200 steps
loop run --duration 4 "${RUNARGS[@]}" -- --dt 0.02 --dbc "$SRC/can/owt.dbc" \
  --map "$EXP/busmap_lockstep.yaml" --csv "$T/ctl.csv"
if [ $rc_ctl -eq 0 ] && [ $rc_emu -eq 0 ] && [ -s "$T/run.log" ]; then
  ok "closed loop: owt-ctl and owt-hil run exit 0 ($(grep -c . "$T/run.log") log lines)"
else
  bad "closed loop: owt-ctl $rc_ctl, owt-hil run $rc_emu"; cat "$T/run-ctl.err" "$T/run-emu.out"
fi
grep -q "200 steps" "$T/run-ctl.err" && ok "owt-ctl ran 200 lock-step steps" || { bad "owt-ctl steps"; cat "$T/run-ctl.err"; }
[ "$(wc -l < "$T/ctl.csv")" -eq 201 ] && ok "owt-ctl csv has 200 rows" || bad "owt-ctl csv rows"

# 1b. the same closed loop on the CAN FD matrix (can/owt_fd.dbc, config/busmap_fd.yaml: 2 +
#     2 frames per step at 10 ms): owt-ctl opens the bus FD because the matrix has FD messages
loop fd --fd --duration 2 --config "$SRC/config/default.yaml" --bus-config "$SRC/config/bus_fd.yaml" \
  --set simulation.dt_s=0.01 --set turbine.damper.enabled=true -- --dt 0.01 \
  --dbc "$SRC/can/owt_fd.dbc" --map "$SRC/config/busmap_fd.yaml"
if [ $rc_ctl -eq 0 ] && [ $rc_emu -eq 0 ] && grep -q "200 steps" "$T/fd-ctl.err"; then
  ok "CAN FD closed loop: 200 lock-step steps, both exit 0"
else
  bad "CAN FD closed loop: owt-ctl $rc_ctl, owt-hil run $rc_emu"; cat "$T/fd-ctl.err" "$T/fd-emu.out"
fi
# every step: SYNC and the 20-byte CtlCmd from the controller, EmuStruct (48 B) and EmuRotor
# (20 B) from the emulator, all FD (## in the log)
nfd=$(awk '$3 ~ /^(080|100|200|201)##/ {n++} END {print n + 0}' "$T/fd.log")
[ "$nfd" -ge 795 ] && ok "CAN FD log: $nfd FD frames of the 4 per-step messages" || bad "CAN FD log: $nfd FD frames"

# 2. resim matches
out=$("$B/owt-hil" resim "$T/run.log" "${RESIM[@]}"); rc=$?
echo "$out"
[ $rc -eq 0 ] && echo "$out" | grep -q "match: 200 steps" && ok "resim matches bit for bit" || bad "resim (rc $rc)"

# 3. one altered command: DamperCmd (0x101) number 49 is sent after step 49's answer and
#    applied at the start of step 50; force FA byte 3 (high byte, 25.6 kN per unit) + 2
#    (the step that applies it is read from the log: 50 unless a loaded machine made owt-ctl
#    resend commands)
alt=$($CF alter "$T/run.log" "$T/altered.log" 101 49 3 2); echo "$alt"
at=$(echo "$alt" | sed -n 's/^applied at step //p')
out=$("$B/owt-hil" resim "$T/altered.log" "${RESIM[@]}"); rc=$?
echo "$out"
[ -n "$at" ] && [ $rc -eq 1 ] && echo "$out" | grep -q "diverged at step $at " &&
  ok "resim reports the divergence at step $at" || bad "altered resim (rc $rc, applied at step $at)"
# the CAN FD closed loop of 1b re-simulates bit for bit too
out=$("$B/owt-hil" resim "$T/fd.log" --config "$SRC/config/default.yaml" --bus-config "$SRC/config/bus_fd.yaml" \
  --dbc "$SRC/can/owt_fd.dbc" --map "$SRC/config/busmap_fd.yaml" --set simulation.dt_s=0.01 \
  --set turbine.damper.enabled=true); rc=$?
echo "$out"
[ $rc -eq 0 ] && echo "$out" | grep -q "match: 200 steps" && ok "resim of the CAN FD log matches bit for bit" || bad "FD resim (rc $rc)"
# a log that is not a log: exit 2
echo "(garbage" > "$T/bad.log"
"$B/owt-hil" resim "$T/bad.log" "${RESIM[@]}" > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && ok "resim of a malformed log exits 2" || bad "resim malformed (rc $rc)"

# 4. our log through canplayer (python-can compares all captures at the end, in one run:
#    starting python inside the guest is slow)
: > "$T/manifest"
if capture vcan0 "$T/cp.log"; then
  canplayer -I "$T/run.log" vcan0=vcan0
  stop_capture "$T/cp.log"
  echo "$T/run.log $T/cp.log exact canplayer replay of our log" >> "$T/manifest"
else
  bad "candump capture did not start"
fi

# 5. owt-hil replay of the shared logs. single_frame.asc is a classic-format ASC line with
#    64 data bytes (DLC 0x40): python-can keeps 8 of them, our reader makes it a 64-byte
#    CAN FD frame, so only the id and the common prefix are compared there.
i=0
for log in "$DATA"/can/logs/icsim/sample-can.log "$DATA"/can/logs/asc2log/test_*.log \
           "$DATA"/can/logs/python-can/*.asc; do
  name=$(basename "$log"); i=$((i + 1))
  capture vcan0 "$T/rp$i.log" || { bad "capture for $name"; continue; }
  "$B/owt-hil" replay "$log" --bus vcan0 --speed 4 2> "$T/rp.err"; rc=$?
  stop_capture "$T/rp$i.log"
  [ $rc -eq 0 ] || bad "replay $name exit $rc: $(cat "$T/rp.err")"
  mode=exact
  [ "$name" = single_frame.asc ] && mode=prefix
  case $name in *ErrorFrames*) mode=none ;; esac
  echo "$log $T/rp$i.log $mode owt-hil replay $name ($(cat "$T/rp.err"))" >> "$T/manifest"
done
# --map: can1 of a multi-channel log to vcan1, the rest to vcan0; --ids filter
LOG=$DATA/can/logs/asc2log/test_CanFdMessage.log
capture vcan1 "$T/v1.log"; P1=$CAP_PID
capture vcan0 "$T/v0.log"; P0=$CAP_PID
"$B/owt-hil" replay "$LOG" --bus vcan0 --map can1=vcan1 --speed 100 2> /dev/null
sleep 0.2; kill -INT $P0 $P1; wait $P0 $P1 2>/dev/null
grep -v "7FF#EE" "$T/v1.log" | grep -q "1C4D80A7##5" && [ "$(grep -vc "7FF#EE" "$T/v1.log")" -eq 1 ] &&
  [ "$(grep -vc "7FF#EE" "$T/v0.log")" -eq 2 ] && ok "replay --map can1=vcan1 splits the channels" || bad "replay --map"
capture vcan0 "$T/ids.log"
"$B/owt-hil" replay "$DATA/can/logs/icsim/sample-can.log" --bus vcan0 --speed 8 --ids 166,158 2> /dev/null
stop_capture "$T/ids.log"
want=$(grep -cE " (166|158)#" "$DATA/can/logs/icsim/sample-can.log")
got=$(grep -cE " (166|158)#" "$T/ids.log"); other=$(grep -vE " (166|158|7FF)#" "$T/ids.log" | grep -c .)
[ "$got" -eq "$want" ] && [ "$other" -eq 0 ] && ok "replay --ids 166,158: $got frames, no others" || bad "replay --ids ($got of $want, $other others)"
"$B/owt-hil" replay "$LOG" --bus nosuchcan0 2> /dev/null; rc=$?
[ $rc -eq 1 ] && ok "replay onto a missing interface exits 1" || bad "replay missing iface (rc $rc)"

out=$($CF batch "$T/manifest"); echo "$out"
pass=$((pass + $(echo "$out" | grep -c "^ok:"))); fail=$((fail + $(echo "$out" | grep -c "^FAIL:")))

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
