#!/bin/bash
# vcan_rosco.sh BUILD_DIR: ROSCO 2.10.1 (unchanged, IEA 22-MW DISCON.IN; built from
# OWT_ROSCO_DIR by tests/ctl/rosco_build.sh, skipped with the reason when unset) as the
# controller ECU: owt-discon --lockstep on vcan0 against `owt-hil run --lockstep`, 25 m/s
# steady wind + the regular wave, SPI, BEM rotor with the rotor-speed DOF, ROSCO_BUS_S
# (default 20 s) of simulated time:
#  1. the frames ROSCO's host received and sent equal those of `owt-hil sim --discon` of
#     the same case (the in-process path of tests/ctl/rosco.sh): bit-identical plant;
#  2. `owt-hil resim` of the bus run's log matches bit for bit;
#  3. no runaway, rotor speed and power within the bounds of rosco.sh (from 5 s).
# Never asserts on timing.
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
lib=$(bash "$SRC/tests/ctl/rosco_build.sh" "$B")
rc=$?
[ $rc -eq 0 ] || exit $rc
IN=${OWT_ROSCO_DISCON_IN:-$OWT_ROSCO_DIR/iea22/IEA-22-280-RWT-Monopile/IEA-22-280-RWT_DISCON.IN}
[ -r "$IN" ] || { echo "SKIP: no DISCON.IN at $IN"; exit 77; }
DUR=${ROSCO_BUS_S:-20}
STEPS=$((DUR * 100))
T=$(mktemp -d)
fail=0
ok() { echo "ok: $*"; }
bad() { fail=1; echo "FAIL: $*"; }
cleanup() { for p in $(jobs -p); do kill "$p" 2>/dev/null; done; rm -rf "$T"; }
trap cleanup EXIT
PLANT=(--config "$SRC/config/default.yaml" --set simulation.use_aero=true
       --set simulation.rotor_speed_dof=true --set wind.kind=steady --set wind.hub_speed_mps=25
       --set simulation.schedule_wind_mps=25 --set simulation.dt_s=0.01)
CFG=$SRC/config/bus_discon.yaml DBC=$SRC/can/owt.dbc MAP=$SRC/config/busmap_discon.yaml
mkdir -p "$T/bus" "$T/in"
# ROSCO's debug files (LoggingLevel 2: ~130 MB per 100 s) into /dev/null by links
for d in bus in; do ln -s /dev/null "$T/$d/owt.RO.dbg"; ln -s /dev/null "$T/$d/owt.RO.dbg2"; done
"$B/owt-hil" run --bus vcan0 --lockstep --duration "$DUR" --lockstep-timeout-s 3 --bus-config "$CFG" \
  "${PLANT[@]}" --log "$T/bus.log" > "$T/emu.out" 2>&1 &
emu=$!
for _ in $(seq 1 600); do
  grep -q "lock-step on vcan0" "$T/emu.out" && break
  kill -0 $emu 2>/dev/null || break
  sleep 0.1
done
(cd "$T/bus" && "$B/owt-discon" --bus vcan0 --lockstep --steps $STEPS --lib "$lib" --infile "$IN" \
   --dbc "$DBC" --map "$MAP" --log "$T/bus.frames" > rosco.out 2> ctl.err)
rc_ctl=$?
wait $emu
rc_emu=$?
if [ $rc_ctl -eq 0 ] && [ $rc_emu -eq 0 ]; then
  ok "ROSCO over vcan0: owt-discon and owt-hil run exit 0, $STEPS lock-step steps"
else
  bad "owt-discon $rc_ctl, owt-hil run $rc_emu"; tail -n 3 "$T/bus/ctl.err" "$T/emu.out"
fi
(cd "$T/in" && "$B/owt-hil" sim --duration "$DUR" "${PLANT[@]}" --discon "$lib" --discon-infile "$IN" \
   --dbc "$DBC" --map "$MAP" --discon-log "$T/in.frames" --out "$T/in/out" > rosco.out 2> sim.err) ||
  { bad "sim --discon"; tail -n 3 "$T/in/sim.err"; }
# the boot-up frame (EmuHeartbeat 0x702, state 1 Ready, docs/bus.md 4.5) reaches the bus
# controller only when its socket opened before the emulator announced itself: left out
noboot() { awk '$2 ~ /^702#/ { d = substr($2, 5); if (d ~ /^#/) d = substr(d, 3)
  if (substr(d, 5, 2) == "01") next } { print }'; }
for d in R T; do
  grep "^$d " "$T/bus.frames" | noboot > "$T/bus.$d"
  grep "^$d " "$T/in.frames" | noboot > "$T/in.$d"
  if [ -s "$T/in.$d" ] && cmp -s "$T/bus.$d" "$T/in.$d"; then
    ok "$(wc -l < "$T/in.$d") $d frames identical on the bus and in process"
  else
    bad "$d frames differ"; diff "$T/bus.$d" "$T/in.$d" | head -4
  fi
done
out=$("$B/owt-hil" resim "$T/bus.log" "${PLANT[@]}" --bus-config "$CFG" --dbc "$DBC" --map "$MAP" 2>&1)
rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -q "match: $STEPS steps" && ok "resim of the ROSCO bus run matches bit for bit" ||
  { bad "resim (rc $rc)"; echo "$out" | tail -n 3; }
python3 "$SRC/tests/ctl/rosco_stats.py" "ROSCO bus run 25 m/s" "$T/in/out/timeseries.csv" 5 1 || fail=1
[ $fail -eq 0 ] && echo "vcan_rosco: all checks passed"
exit $fail
