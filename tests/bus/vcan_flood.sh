#!/bin/bash
# vcan_flood.sh BUILD_DIR: lock-step under a flood (issue 13, items 4 and 5), one guest boot.
#  1. a clean lock-step run: `owt-hil run --lockstep` + `owt-ctl --lockstep`, 3000 steps;
#  2. the same run while cangen floods vcan0 with 100 000 frames: every step completes
#     (retries counted on both sides), for the emulator's socket offered = read + dropped by
#     the kernel exactly, offered = the frames cangen and owt-ctl sent, every frame read is in
#     exactly one class of the summary, the closed loop (owt-ctl's per-step CSV, the applied
#     commands) is identical to the clean run, and `owt-hil resim` of the flooded log matches;
#  3. the emulator's end: announced (Stopped), owt-ctl stops at once; silent (SIGSTOP),
#     owt-ctl gives up after --retries re-sends with the safe state.
# The flood: 80 000 random extended-id frames (random length and data), 10 000 PitchCmd ids
# of a wrong length and 10 000 DamperCmd ids with a bad CRC. Random standard ids are left out
# on purpose: one random frame in 256 on a command or sensor id carries a valid CRC and would
# really be taken (E2E's residual error rate, not the lock-step protocol's), which would make
# the comparison with the clean run a matter of luck. Nothing here asserts timing.
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"
STEPS=3000
EMU=(--lockstep --lockstep-retries 1000000 --lockstep-timeout-s 600)
CTL=(--lockstep --steps $STEPS --dt 0.01 --retries 1000000 --retry-ms 50)

# one closed loop: TAG [flood]; the emulator runs until SIGTERM, sent once every sender is
# done, so that everything offered to its socket is in its figures
loop() {
  local tag=$1 flood=${2:-}
  "$b/owt-hil" run --bus vcan0 "${EMU[@]}" --log "$tmp/$tag.log" >"$tmp/$tag.sum" 2>"$tmp/$tag.err" &
  local emu=$!
  wait_listeners vcan0 1
  local pids=()
  if [[ -n $flood ]]; then
    cangen vcan0 -n 80000 -g 0 -e -I r -L r -D r & pids+=($!)
    cangen vcan0 -n 10000 -g 0 -I 100 -L 3 -D r & pids+=($!)
    cangen vcan0 -n 10000 -g 0 -I 101 -L 8 -D 0000000000000000 & pids+=($!)
  fi
  "$b/owt-ctl" --bus vcan0 "${CTL[@]}" --csv "$tmp/$tag.csv" 2>"$tmp/$tag.ctl"
  rc_ctl=$?
  rc_gen=0
  for p in "${pids[@]}"; do wait "$p" || rc_gen=$?; done
  kill -TERM $emu
  rc_emu=0; wait $emu || rc_emu=$?
}

# ---- 1. clean ----
loop clean
expect_eq "clean: owt-ctl exit" $rc_ctl 0
expect_eq "clean: owt-hil exit (SIGTERM)" $rc_emu 143
expect_eq "clean: steps" "$(sumval "$tmp/clean.sum" steps)" $STEPS
expect_eq "clean: kernel drops" "$(sumval "$tmp/clean.sum" rx_kernel_dropped)" 0

# ---- 2. flooded ----
loop flood 1
expect_eq "flood: owt-ctl exit" $rc_ctl 0
expect_eq "flood: cangen exit" $rc_gen 0
expect_eq "flood: owt-hil exit (SIGTERM)" $rc_emu 143
grep -q "^owt-ctl: $STEPS steps" "$tmp/flood.ctl" && ok || bad "owt-ctl: $(cat "$tmp/flood.ctl")"
S=$tmp/flood.sum
expect_eq "flood: steps" "$(sumval "$S" steps)" $STEPS
expect_eq "flood: rx_sync" "$(sumval "$S" rx_sync)" $STEPS
expect_eq "flood: status" "$(sumval "$S" status)" ok
ctl_tx=$(sed -n 's/.*, tx \([0-9]*\) frames,.*/\1/p' "$tmp/flood.ctl")
ctl_retries=$(sed -n 's/.*, \([0-9]*\) retries,.*/\1/p' "$tmp/flood.ctl")
read_n=$(sumval "$S" rx_frames) drop_n=$(sumval "$S" rx_kernel_dropped) off_n=$(sumval "$S" rx_offered)
expect_eq "offered = read + dropped by the kernel" "$off_n" $((read_n + drop_n))
expect_eq "offered = frames sent by cangen and owt-ctl" "$off_n" $((100000 + ctl_tx))
classes=0
for k in rx_commands rx_sync rx_heartbeat rx_duplicates rx_sync_dup rx_sync_deferred rx_sync_late \
         rx_bad_len rx_bad_crc rx_bad_counter rx_range_rejected rx_nonfinite rx_unknown rx_err_frames; do
  classes=$((classes + $(sumval "$S" $k)))
done
expect_eq "read = the sum of its classes" $classes "$read_n"
grep -q "^flood: offered $off_n = read $read_n + dropped by the kernel $drop_n; .*[0-9]$" "$S" && ok ||
  bad "flood figure: $(grep '^flood:' "$S")"
# each flood kind lands in its class (the rest of a class is the controller's)
unknown=$(sumval "$S" rx_unknown) badlen=$(sumval "$S" rx_bad_len) badcrc=$(sumval "$S" rx_bad_crc)
expect_eq "rejected: wrong length + bad CRC + unknown id + dropped >= the flood" \
  $((unknown + badlen + badcrc + drop_n >= 100000)) 1
expect_eq "no command rejected for its counter" "$(sumval "$S" rx_bad_counter)" 0
# the drops are on the bus too: the last EmuRxStat3 of the run (every 100 ms) carries them
st3=$(grep ' 304#' "$tmp/flood.log" | tail -n 1 | sed 's/.*#//')
kd=$((16#${st3:6:2}${st3:4:2}))
[[ -n $st3 ]] && ((kd > 0 && kd <= drop_n)) && ok || bad "EmuRxStat3_KernelDropped: '$st3' ($kd of $drop_n)"
# determinism: the closed loop saw the same plant and gave the same commands
expect_file_eq "owt-ctl per-step CSV, flooded vs clean" "$tmp/flood.csv" "$tmp/clean.csv"
expect_file_eq "applied commands, flooded vs clean" "$tmp/flood.log.cmd.csv" "$tmp/clean.log.cmd.csv"
out=$("$b/owt-hil" resim "$tmp/flood.log" 2>&1); rc=$?
expect_eq "resim of the flooded log" "$rc $(echo "$out" | grep -c "match: $STEPS steps")" "0 1"
echo "flood: $(grep '^flood:' "$S")"
echo "flood: owt-ctl: $(cat "$tmp/flood.ctl")"
echo "flood: emulator: SYNC again $(sumval "$S" rx_sync_dup), deferred $(sumval "$S" rx_sync_deferred), answer frames re-sent $(sumval "$S" tx_resent); owt-ctl retries $ctl_retries"

# ---- 3a. the emulator stops after 50 steps and says so (EmuHeartbeat Stopped, issue 20);
#          owt-ctl, wanting 60, stops at once with the reason instead of re-sending ----
"$b/owt-hil" run --bus vcan0 --lockstep --duration 0.5 >"$tmp/g.sum" 2>"$tmp/g.err" &
emu=$!
wait_listeners vcan0 1
rc=0; "$b/owt-ctl" --bus vcan0 --lockstep --steps 60 --dt 0.01 --retries 3 --retry-ms 200 2>"$tmp/g.ctl" || rc=$?
wait $emu || bad "stopped: emulator exit $?"
expect_eq "stopped: owt-ctl exit" $rc 1
grep -q "the emulator stopped (EmuHeartbeat_State Stopped) before answering step 50" "$tmp/g.ctl" && ok ||
  bad "stopped message: $(cat "$tmp/g.ctl")"
# ---- 3b. the master gives up: the emulator falls silent mid-run (SIGSTOP: no Stopped state
#          announced); owt-ctl re-sends --retries times, then sends the safe state ----
"$b/owt-hil" run --bus vcan0 --lockstep --duration 600 >"$tmp/s.sum" 2>"$tmp/s.err" &
emu=$!
wait_listeners vcan0 1
rc=0; "$b/owt-ctl" --bus vcan0 --lockstep --steps 60000 --dt 0.01 --retries 3 --retry-ms 200 \
  --csv "$tmp/s.csv" 2>"$tmp/g.ctl" &
ctl=$!
# stop the emulator once the loop runs (owt-ctl's per-step CSV has been written to), not
# after a guessed time
for _ in $(seq 600); do
  [ -s "$tmp/s.csv" ] && break
  sleep 0.1
done
kill -STOP $emu
wait $ctl || rc=$?
kill -KILL $emu; wait $emu 2>/dev/null || true  # 137: killed, as meant
expect_eq "give-up: owt-ctl exit" $rc 1
grep -qE "no complete answer to step [0-9]+ after 3 re-sends of 200 ms: giving up" "$tmp/g.ctl" && ok ||
  bad "give-up message: $(cat "$tmp/g.ctl")"
grep -q "safe state sent" "$tmp/g.ctl" && ok || bad "give-up: safe state: $(cat "$tmp/g.ctl")"
n=$(sed -n 's/.*, \([0-9]*\) retries,.*/\1/p' "$tmp/g.ctl")
[[ -n $n ]] && ((n >= 3)) && ok || bad "give-up: retries counted: $(cat "$tmp/g.ctl")"
finish
