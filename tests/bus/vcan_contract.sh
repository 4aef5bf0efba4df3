#!/bin/bash
# vcan_contract.sh BUILD_DIR: the bus contract's run-level promises (issue 20), one guest boot.
#  1. a lock-step run with frame and sensor faults, logged: `owt-hil resim LOG` with no other
#     argument rebuilds the run from the log's header (configuration, faults, seed) and
#     matches bit for bit;
#  2. the same for a CAN FD run (--fd --bus-config config/bus_fd.yaml): resim finds the FD
#     matrix, its mapping and bus configuration in the header;
#  3. a CAN FD frame on a classic run is read and counted (rx_bad_len), not filtered unseen;
#  4. the boot-up handshake: the first frame is EmuHeartbeat Ready with the matrix version,
#     owt-ctl refuses another version, a SYNC after the last step is answered Stopped and
#     owt-ctl stops on it; the inert-command notes.
# Nothing here asserts timing.
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"
STEPS=300
FAULTS=(--fault "bias:nacelle_accel_fa_mps2,value=0.05" --fault "noise:tower_base_moment_fa_Nm,sigma=1e6"
        --fault "drop:EmuRxStat,every=2" --fault "delay:EmuStep,ticks=3,every=2")

# ---- 1. classic, faults ----
"$b/owt-hil" run --bus vcan0 --lockstep --duration 3 "${FAULTS[@]}" --log "$tmp/c.log" \
  >"$tmp/c.sum" 2>"$tmp/c.err" &
emu=$!
wait_listeners vcan0 1
"$b/owt-ctl" --bus vcan0 --lockstep --steps $STEPS --dt 0.01 -q 2>"$tmp/c.ctl" || bad "owt-ctl: $(cat "$tmp/c.ctl")"
rc=0; wait $emu || rc=$?
expect_eq "classic: owt-hil exit" $rc 0
grep -q '^# fault: bias:nacelle_accel_fa_mps2,value=0.05$' "$tmp/c.log" && ok || bad "no fault line in the log header"
grep -q '^# dbc: /.*can/owt.dbc$' "$tmp/c.log" && ok || bad "no dbc line in the log header"
out=$("$b/owt-hil" resim "$tmp/c.log" 2>&1) && rc=0 || rc=$?
expect_eq "classic: resim of the faulted log (header only)" "$rc $(echo "$out" | grep -c "match: $STEPS steps")" "0 1"
[[ $rc == 0 ]] || echo "$out" >&2

# ---- 2. CAN FD ----
"$b/owt-hil" run --bus vcan0 --fd --bus-config config/bus_fd.yaml --lockstep --duration 3 \
  --fault "noise:nacelle_accel_ss_mps2,sigma=0.01" --log "$tmp/f.log" >"$tmp/f.sum" 2>"$tmp/f.err" &
emu=$!
wait_listeners vcan0 1
"$b/owt-ctl" --bus vcan0 --dbc can/owt_fd.dbc --map config/busmap_fd.yaml --lockstep --steps $STEPS \
  --dt 0.01 -q 2>"$tmp/f.ctl" || bad "owt-ctl FD: $(cat "$tmp/f.ctl")"
rc=0; wait $emu || rc=$?
expect_eq "FD: owt-hil exit" $rc 0
out=$("$b/owt-hil" resim "$tmp/f.log" 2>&1) && rc=0 || rc=$?
expect_eq "FD: resim from the header" "$rc $(echo "$out" | grep -c "match: $STEPS steps")" "0 1"
[[ $rc == 0 ]] || echo "$out" >&2

# ---- 3. an FD frame on a classic run ----
"$b/owt-hil" run --bus vcan0 --lockstep >"$tmp/x.sum" 2>"$tmp/x.err" &
emu=$!
wait_listeners vcan0 1
cansend vcan0 '100##0.0011223344556677' || bad "cansend FD"
cansend vcan0 '123##0.00112233445566778899AABB' || bad "cansend FD 12"
sleep 0.5
kill -TERM $emu
rc=0; wait $emu || rc=$?
expect_eq "FD frames on classic: exit (SIGTERM)" $rc 143
expect_eq "FD frames on classic: rx_bad_len" "$(sumval "$tmp/x.sum" rx_bad_len)" 1
expect_eq "FD frames on classic: rx_unknown" "$(sumval "$tmp/x.sum" rx_unknown)" 1

# ---- 4. boot-up handshake and matrix version ----
# the emulator's first frame is EmuHeartbeat Ready; owt-ctl refuses another matrix version
sed 's/^VAL_ 1794 EmuHeartbeat_Version 2 "owt-hil 2" ;/VAL_ 1794 EmuHeartbeat_Version 3 "owt-hil 3" ;/' \
  can/owt.dbc >"$tmp/v3.dbc"
grep -q 'EmuHeartbeat_Version 3' "$tmp/v3.dbc" && ok || bad "v3 DBC not made"
candump -L -n 1 -T 30000 vcan0 >"$tmp/first" &
dump=$!
wait_listeners vcan0 1
"$b/owt-hil" run --bus vcan0 --lockstep --duration 1 >"$tmp/v.sum" 2>"$tmp/v.err" &
emu=$!
wait $dump || bad "candump (boot-up) exit $?"
expect_eq "first frame: EmuHeartbeat Ready, version 2" "$(cut -d' ' -f3 "$tmp/first" | cut -c1-4,9-12)" "702#0102"
rc=0; "$b/owt-ctl" --bus vcan0 --dbc "$tmp/v3.dbc" --lockstep --steps 50 --dt 0.01 -q 2>"$tmp/v.ctl" || rc=$?
expect_eq "owt-ctl with another matrix version: exit" $rc 1
grep -q "CAN matrix is version 2 (EmuHeartbeat_Version), this controller's DBC is version 3" "$tmp/v.ctl" && ok ||
  bad "owt-ctl version message: $(cat "$tmp/v.ctl")"
kill -TERM $emu 2>/dev/null || true
wait $emu || true
grep -q "note: simulation.rotor_speed_dof is false" "$tmp/v.err" && ok || bad "no inert-torque note: $(cat "$tmp/v.err")"
"$b/owt-hil" run --bus vcan0 --lockstep --duration 0.01 --set turbine.damper.enabled=false \
  --lockstep-timeout-s 0.5 >/dev/null 2>"$tmp/d.err" &
emu=$!
wait_listeners vcan0 1 # the notes come before the socket is opened
kill -TERM $emu 2>/dev/null || true
wait $emu || true
grep -q "note: turbine.damper.enabled is false" "$tmp/d.err" && ok || bad "no inert-damper note: $(cat "$tmp/d.err")"
# a SYNC after the emulator's last step: EmuHeartbeat Stopped at once, owt-ctl stops on it
"$b/owt-hil" run --bus vcan0 --lockstep --duration 0.5 >"$tmp/s.sum" 2>"$tmp/s.err" &
emu=$!
wait_listeners vcan0 1
rc=0; "$b/owt-ctl" --bus vcan0 --lockstep --steps 80 --dt 0.01 -q 2>"$tmp/s.ctl" || rc=$?
erc=0; wait $emu || erc=$?
expect_eq "owt-ctl after the emulator's 50 steps: owt-ctl and owt-hil exit" "$rc $erc" "1 0"
grep -q "the emulator stopped (EmuHeartbeat_State Stopped) before answering step 50" "$tmp/s.ctl" && ok ||
  bad "owt-ctl Stopped message: $(cat "$tmp/s.ctl")"
finish
