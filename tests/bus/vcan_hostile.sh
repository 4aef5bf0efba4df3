#!/bin/bash
# vcan_hostile.sh BUILD_DIR: `owt-hil run` against hostile command lines and signals (issue 13,
# items 3, 9 and 12), one guest boot:
#  1. --afap --duration 0.004 (under half a 10 ms tick) runs one step and ends; --afap with
#     simulation.duration_s 0 is refused (exit 2) instead of running for ever; lock-step with
#     --duration 0.004 ends after the one SYNC it is given;
#  2. a SIGTERM that is pending when the process starts (delivered during start-up): exit 143,
#     the summary, the log created and FILE.cmd.csv with its header;
#  3. a diverging model (a 1 kg damper on a 1e12 N/m spring): exit 1, "model diverged at
#     t = ... s", no sensor frame of that step on the bus, the status frame flags it.
# A `timeout` guards the runs that never ended before the fix (it is a failure, not a measure).
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"

# ---- 1. durations ----
rc=0; timeout 120 "$hil" run --bus vcan0 --afap --duration 0.004 >"$tmp/d1" 2>"$tmp/d1e" || rc=$?
expect_eq "afap 0.004 s: exit" $rc 0
expect_eq "afap 0.004 s: steps" "$(sumval "$tmp/d1" steps)" 1
rc=0; timeout 120 "$hil" run --bus vcan0 --afap --set simulation.duration_s=0 >/dev/null 2>"$tmp/d2e" || rc=$?
expect_eq "afap, duration_s 0: exit" $rc 2
grep -q "needs a duration > 0" "$tmp/d2e" && ok || bad "afap duration 0 message: $(cat "$tmp/d2e")"
sync0=$($PY -c "import sys; sys.path.insert(0, 'tests/bus'); import owtbus; print('080#' + owtbus.Sender().sync(0).hex().upper())")
timeout 120 "$hil" run --bus vcan0 --lockstep --duration 0.004 >"$tmp/d3" 2>"$tmp/d3e" &
run=$!
wait_listeners vcan0 1
cansend vcan0 "$sync0"
rc=0; wait $run || rc=$?
expect_eq "lock-step 0.004 s: exit" $rc 0
expect_eq "lock-step 0.004 s: steps" "$(sumval "$tmp/d3" steps)" 1

# ---- 2. a signal during start-up ----
# blocked and pending across exec: owt-hil gets it as soon as it unblocks its stop signals,
# before the model is built
rc=0
$PY -c '
import os, signal, sys
signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGTERM])
os.kill(os.getpid(), signal.SIGTERM)
os.execv(sys.argv[1], sys.argv[1:])' "$hil" run --bus vcan0 --realtime --log "$tmp/s.log" \
  >"$tmp/s.sum" 2>"$tmp/s.err" || rc=$?
expect_eq "signal at start-up: exit" $rc 143
expect_eq "signal at start-up: summary steps" "$(sumval "$tmp/s.sum" steps)" 0
[[ -f $tmp/s.log ]] && ok || bad "signal at start-up: no log file"
expect_eq "signal at start-up: cmd.csv header" "$(head -n 1 "$tmp/s.log.cmd.csv" 2>/dev/null)" \
  "step,flags,pitch_cmd_rad_0,pitch_cmd_rad_1,pitch_cmd_rad_2,damper_force_N_0,damper_force_N_1,gen_torque_Nm"
grep -q "stopped by signal 15 before the first step" "$tmp/s.err" && ok || bad "signal message: $(cat "$tmp/s.err")"

# ---- 3. a diverging model ----
rc=0
timeout 300 "$hil" run --bus vcan0 --afap --duration 2 --log "$tmp/m.log" --set turbine.damper.enabled=true \
  --set turbine.damper.mass_kg=1 --set turbine.damper.stiffness_Npm=1e12 >"$tmp/m.sum" 2>"$tmp/m.err" || rc=$?
expect_eq "diverging model: exit" $rc 1
expect_eq "diverging model: summary status" "$(sumval "$tmp/m.sum" status)" "model diverged"
t=$(sed -n 's/.*model diverged at t = \([0-9.]*\) s (step \([0-9]*\)).*/\1 \2/p' "$tmp/m.err")
[[ -n $t ]] && ok || bad "divergence message: $(cat "$tmp/m.err")"
k=${t#* }
if [[ -n $k ]]; then
  # frames of step k carry the time stamp k * 10 ms (afap): only status frames (0x300..0x304,
  # and EmuHeartbeat 0x702 with the status and at the end) there
  stamp=$(printf "(%010d.%06d)" $((k / 100)) $(((k % 100) * 10000)))
  expect_eq "no sensor frame of the diverged step" "$(grep -F "$stamp" "$tmp/m.log" | grep -vcE ' (30[0-4]|702)#')" 0
  st=$(grep -F "$stamp" "$tmp/m.log" | grep ' 300#' | tail -n 1 | sed 's/.*#//')
  # EmuStatus_Faults (bits 48..55 in the shipped DBC): bit 7 = model error
  [[ -n $st ]] && (( (16#${st:12:2} & 0x80) != 0 )) && ok || bad "EmuStatus of step $k: '$st' (model flag)"
  expect_eq "steps before the divergence" "$(sumval "$tmp/m.sum" steps)" "$k"
fi
finish
