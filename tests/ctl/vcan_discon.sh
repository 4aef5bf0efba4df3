#!/bin/bash
# vcan_discon.sh BUILD_DIR: owt-discon, the DISCON host as a controller ECU, on vcan0 in
# lock-step against `owt-hil run --lockstep`, with the test library (libdiscon_test.so) on
# the BEM rotor with the rotor-speed DOF at 15 m/s (docs/controllers.md):
#  1. the bus run and `owt-hil sim --discon` of the same case: the frames the controller
#     received and sent are identical (so the plant took the same command bytes at the same
#     steps: bit-identical plant outputs), classic and CAN FD matrices;
#  2. `owt-hil resim` of the bus run's log matches bit for bit;
#  3. the rotor speed of the (identical) 30 s in-process run stays within 2 % of 0.7394 rad/s
#     after 20 s;
#  4. the failure mode (aviFAIL < 0 at 2 s): owt-discon prints the message, the emulator
#     reports its watchdog safe state, exit 1;
#  5. the boot-up handshake (docs/bus.md 4.5) as owt-ctl follows it: an emulator with another
#     CAN matrix version (EmuHeartbeat_Version) stops owt-discon, exit 1; a SYNC after the
#     emulator's last step is answered by EmuHeartbeat Stopped and owt-discon stops, exit 1.
# Never asserts on timing.
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
LIB=$B/libdiscon_test.so
T=$(mktemp -d)
fail=0
ok() { echo "ok: $*"; }
bad() { fail=1; echo "FAIL: $*"; }
cleanup() { for p in $(jobs -p); do kill "$p" 2>/dev/null; done; rm -rf "$T"; }
trap cleanup EXIT
[ -r "$LIB" ] || { echo "SKIP: $LIB not built"; exit 77; }

PLANT=(--config "$SRC/config/default.yaml" --set simulation.use_aero=true
       --set simulation.rotor_speed_dof=true --set wind.kind=steady --set wind.hub_speed_mps=15
       --set simulation.schedule_wind_mps=15 --set simulation.dt_s=0.01)
printf 'mode normal\nspeed_ref_radps 0.7394\n' > "$T/normal.in"
printf 'mode fail\nfail_at_s 2\n' > "$T/fail.in"

# bus TAG BUSCFG DBC MAP [--fd] INFILE: owt-hil run in the background, owt-discon the master
# once the emulator is listening (its start-up line; the model takes a while to build)
bus() {
  local tag=$1 cfg=$2 dbc=$3 map=$4 fd=$5 inf=$6
  "$B/owt-hil" run --bus vcan0 $fd --lockstep --duration $DUR --lockstep-timeout-s 3 \
    --bus-config "$cfg" "${PLANT[@]}" --log "$T/$tag.log" > "$T/$tag-emu.out" 2>&1 &
  local emu=$!
  for _ in $(seq 1 600); do
    grep -q "lock-step on vcan0" "$T/$tag-emu.out" && break
    kill -0 $emu 2>/dev/null || break
    sleep 0.1
  done
  (cd "$T" && "$B/owt-discon" --bus vcan0 --lockstep --steps $STEPS --lib "$LIB" --infile "$inf" \
     --dbc "$dbc" --map "$map" --log "$T/$tag-ctl.frames" 2> "$T/$tag-ctl.err")
  rc_ctl=$?
  wait $emu
  rc_emu=$?
}

# the boot-up frame (EmuHeartbeat 0x702, state 1 Ready, docs/bus.md 4.5) reaches the bus
# controller only when its socket opened before the emulator announced itself: left out
noboot() { awk '$2 ~ /^702#/ { d = substr($2, 5); if (d ~ /^#/) d = substr(d, 3)
  if (substr(d, 5, 2) == "01") next } { print }'; }
compare() { # TAG: the controller's frames, bus vs in process, R and T streams apart
  local tag=$1
  for d in R T; do
    grep "^$d " "$T/$tag-ctl.frames" | noboot > "$T/$tag-bus.$d"
    grep "^$d " "$T/$tag-in.frames" | noboot > "$T/$tag-in.$d"
    if cmp -s "$T/$tag-bus.$d" "$T/$tag-in.$d" && [ -s "$T/$tag-in.$d" ]; then
      ok "$tag: $(wc -l < "$T/$tag-in.$d") $d frames identical on the bus and in process"
    else
      bad "$tag: $d frames differ"; diff "$T/$tag-bus.$d" "$T/$tag-in.$d" | head -5
    fi
  done
}

# classic: 30 s (the rotor speed settles, asserted below), FD: 8 s
for v in classic fd; do
  if [ $v = classic ]; then STEPS=3000 DUR=30; else STEPS=800 DUR=8; fi
  if [ $v = classic ]; then
    cfg=$SRC/config/bus_discon.yaml dbc=$SRC/can/owt.dbc map=$SRC/config/busmap_discon.yaml fd=
  else
    cfg=$SRC/config/bus_discon_fd.yaml dbc=$SRC/can/owt_fd.dbc map=$SRC/config/busmap_discon_fd.yaml fd=--fd
  fi
  bus $v "$cfg" "$dbc" "$map" "$fd" "$T/normal.in"
  if [ $rc_ctl -eq 0 ] && [ $rc_emu -eq 0 ] && grep -q "$STEPS plant steps (lock-step), $((STEPS + 1)) controller calls" "$T/$v-ctl.err"; then
    ok "$v: owt-discon and owt-hil run exit 0, $STEPS steps"
  else
    bad "$v: owt-discon $rc_ctl, owt-hil run $rc_emu"; cat "$T/$v-ctl.err" "$T/$v-emu.out"
  fi
  (cd "$T" && "$B/owt-hil" sim --duration $DUR "${PLANT[@]}" --discon "$LIB" --discon-infile "$T/normal.in" \
     --dbc "$dbc" --map "$map" --discon-log "$T/$v-in.frames" --out "$T/$v-in" 2> "$T/$v-in.err") ||
    { bad "$v: sim --discon"; cat "$T/$v-in.err"; }
  compare $v
  out=$("$B/owt-hil" resim "$T/$v.log" "${PLANT[@]}" --bus-config "$cfg" --dbc "$dbc" --map "$map" 2>&1); rc=$?
  [ $rc -eq 0 ] && echo "$out" | grep -q "match: $STEPS steps" && ok "$v: resim of the bus log matches bit for bit" ||
    { bad "$v: resim (rc $rc)"; echo "$out" | tail -3; }
done

awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "rotor_speed_radps") c = i; next }
  $1 >= 20 { e = ($c - 0.7394) / 0.7394; if (e < 0) e = -e; if (e > m) m = e }
  END { printf "rotor speed 20..30 s: max deviation %.3f %% of 0.7394 rad/s\n", 100 * m; exit !(m < 0.02) }' \
  "$T/classic-in/timeseries.csv" && ok "rotor speed within 2 % (bus run = in-process run)" || bad "rotor speed not within 2 %"

# 4. failure over the bus
STEPS=800 DUR=8
bus failrun "$SRC/config/bus_discon.yaml" "$SRC/can/owt.dbc" "$SRC/config/busmap_discon.yaml" "" "$T/fail.in"
[ $rc_ctl -eq 1 ] && ok "failure: owt-discon exit 1" || { bad "failure: owt-discon exit $rc_ctl"; cat "$T/failrun-ctl.err"; }
grep -q "controller failed at t = 2 s: discon_test: deliberate failure at t = 2.000 s" "$T/failrun-ctl.err" &&
  ok "failure: the controller's message" || { bad "failure message"; cat "$T/failrun-ctl.err"; }
grep -q "the emulator reports its safe state (watchdog)" "$T/failrun-ctl.err" &&
  ok "failure: the emulator's safe state" || { bad "failure: no safe state"; cat "$T/failrun-ctl.err"; }

# 5. the handshake
sed 's/^VAL_ 1794 EmuHeartbeat_Version 2 "owt-hil 2" ;/VAL_ 1794 EmuHeartbeat_Version 3 "owt-hil 3" ;/' \
  "$SRC/can/owt.dbc" > "$T/v3.dbc"
grep -q 'EmuHeartbeat_Version 3' "$T/v3.dbc" || bad "v3 DBC not made"
STEPS=200 DUR=2
bus v3 "$SRC/config/bus_discon.yaml" "$T/v3.dbc" "$SRC/config/busmap_discon.yaml" "" "$T/normal.in"
[ $rc_ctl -eq 1 ] && grep -q "the emulator's CAN matrix is version 2 (EmuHeartbeat_Version), this host's DBC is version 3: stopping" "$T/v3-ctl.err" &&
  ok "handshake: owt-discon stops on another matrix version" || { bad "version check: exit $rc_ctl"; cat "$T/v3-ctl.err"; }
STEPS=300 DUR=1
bus stopped "$SRC/config/bus_discon.yaml" "$SRC/can/owt.dbc" "$SRC/config/busmap_discon.yaml" "" "$T/normal.in"
[ $rc_ctl -eq 1 ] && [ $rc_emu -eq 0 ] &&
  grep -q "the emulator stopped (EmuHeartbeat_State Stopped) before answering step 100" "$T/stopped-ctl.err" &&
  ok "handshake: owt-discon stops on EmuHeartbeat Stopped after the emulator's 100 steps" ||
  { bad "Stopped: owt-discon $rc_ctl, owt-hil run $rc_emu"; cat "$T/stopped-ctl.err"; }

[ $fail -eq 0 ] && echo "vcan_discon: all checks passed"
exit $fail
