#!/bin/bash
# vcan_rosco.sh BUILD_DIR: the ROSCO check of issue 16 over the bus (docs/controllers.md 6).
# ROSCO 2.10.1, unchanged, with the IEA 22-MW DISCON.IN (built from OWT_ROSCO_DIR by
# tests/ctl/rosco_build.sh; skipped with the reason when unset) is the controller ECU:
# owt-discon --lockstep against `owt-hil run --lockstep` on the CAN FD matrix, BEM rotor with
# the rotor-speed DOF, a 50 ms step (tests/ctl/bus_rosco_fd.yaml; the plant integrates in
# 10 ms sub-steps), ROSCO_CASE_S simulated seconds per case (default 180, the ctest budget;
# 600 is issue 16's full check, docs/controllers.md 6):
#   25 m/s steady wind + the 4 m / 12 s regular wave (config/default.yaml), SPI and fixed base;
#   18 m/s and 11 m/s IEC class A turbulence (seed 1), SPI and fixed base.
# Only the bus runs go into vcan guests (tools/vcan-run: a guest has one CPU and every
# process start or system call there costs many times the host's, docs/controllers.md 6);
# ROSCO's build, the in-process run, the decoding, resim and the statistics run on the host,
# the in-process run meanwhile. ROSCO_GUESTS guests (default 2, one per host core) boot at
# once, guest g running cases g, g + ROSCO_GUESTS, ... all at once, each on its own
# interface vcan0, vcan1, ... The turbulent fields are ROSCO_CASE_S + 10 s long (periodic in
# that; generating the default 600 s field cost 15 s of the guest's CPU per case), 600 s
# for the full check.
#  1. every case: owt-discon and owt-hil run exit 0 after all steps; from the emulator's log
#     (decoded through the DBC) from t = 30 s: no runaway (< 1.15 x 0.7394 rad/s), above
#     rated mean rotor speed within 3 % of rated and mean electrical power within 5 % of
#     22 MW; pitch mean and standard deviation printed (tests/ctl/rosco_stats.py);
#  2. the 25 m/s SPI case: the frames ROSCO's host received and sent equal those of
#     `owt-hil sim --discon` of the same case (the in-process path: bit-identical plant);
#  3. the 25 m/s SPI case: `owt-hil resim` of the bus run's log matches bit for bit.
# Never asserts on timing (the wall time of each case is printed).
# (vcan_rosco.sh --bus BUILD_DIR LIB IN DIR CASE... is a guest's part: those bus cases.)
set -u
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
DUR=${ROSCO_CASE_S:-180}
GUESTS=${ROSCO_GUESTS:-2}
WIND=$((DUR < 590 ? DUR + 10 : 600)) # the turbulent field's length, s
DT=0.05
STEPS=$((DUR * 20))
CFG=$SRC/tests/ctl/bus_rosco_fd.yaml DBC=$SRC/can/owt_fd.dbc MAP=$SRC/tests/ctl/busmap_rosco_fd.yaml
BASE=(--config "$SRC/config/default.yaml" --set simulation.use_aero=true
      --set simulation.rotor_speed_dof=true --set simulation.dt_s=$DT
      --set simulation.integrator_dt_s=0.01)
steady() { echo --set wind.kind=steady --set wind.hub_speed_mps=$1 --set simulation.schedule_wind_mps=$1; }
turb() { echo --set wind.kind=turbulent --set wind.hub_speed_mps=$1 --set wind.turb_class=A \
              --set wind.turb_seed=1 --set wind.duration_s=$WIND --set simulation.schedule_wind_mps=$1; }
# name, above rated, plant arguments
NAMES=(spi_25_steady_wave fixed_25_steady_wave spi_18_turb_A fixed_18_turb_A spi_11_turb_A fixed_11_turb_A)
ABOVE=(1 1 1 1 0 0)
ARGS=("$(steady 25)" "$(steady 25) --fixed-base" "$(turb 18)" "$(turb 18) --fixed-base"
      "$(turb 11)" "$(turb 11) --fixed-base")
ID=spi_25_steady_wave # the case checked against the in-process path and resim

# ---- in the guest: the bus cases only (bash builtins between the programs: every process
# started in the guest costs about 0.4 s there) ----
if [ "${1:-}" = --bus ]; then
  B=$2 lib=$3 IN=$4 T=$5
  shift 5
  for ((i = 0; i < $#; i++)); do
    ip link show dev "vcan$i" > /dev/null 2>&1 || { echo "SKIP: vcan$i missing"; exit 77; }
  done
  # a 0.1 s sleep without a process: a read with a timeout from a FIFO nobody writes to (in
  # the guest's tmpfs: no /dev/fd there for a process substitution)
  fifo=$(mktemp -u /dev/shm/vcan_rosco.XXXXXX)
  mkfifo "$fifo" && exec {never}<> "$fifo" && rm -f "$fifo" || exit 1
  # buscase IFACE I: case I on IFACE in $T/NAME (ROSCO writes its files into the working
  # directory: its LoggingLevel-2 debug files, ~130 MB per 100 s, linked to /dev/null). The
  # controller starts once the emulator says it listens (model built): started earlier, its
  # first-SYNC copies queue up in the emulator's socket while the model is built, and one
  # run in five of resim then diverged (not investigated further).
  buscase() {
    local ifc=$1 i=$2 name=${NAMES[$2]}
    local d=$T/$name t0=$EPOCHREALTIME extra=()
    [ "$name" = $ID ] && extra=(--log "$d/ctl.frames")
    : > "$d/emu.out"
    # shellcheck disable=SC2086
    "$B/owt-hil" run --bus "$ifc" --fd --lockstep --duration "$DUR" --lockstep-timeout-s 30 -q \
      --bus-config "$CFG" "${BASE[@]}" ${ARGS[$i]} --log "$d/bus.log" > "$d/emu.out" 2>&1 &
    local emu=$! line w
    for ((w = 0; w < 3000; w++)); do
      while IFS= read -r line; do [[ $line == *"lock-step on $ifc"* ]] && break 2; done < "$d/emu.out"
      kill -0 $emu 2> /dev/null || break
      read -r -t 0.1 -u $never
    done
    (cd "$d" && "$B/owt-discon" --bus "$ifc" --lockstep --steps $STEPS --dt $DT --lib "$lib" \
       --infile "$IN" --dbc "$DBC" --map "$MAP" --timeout 600 "${extra[@]}" > rosco.out 2> ctl.err)
    local rc_ctl=$?
    [ $rc_ctl -eq 0 ] || kill $emu 2>/dev/null # no SYNC will come: do not leave it waiting
    wait $emu
    local rc_emu=$?
    echo "$rc_ctl $rc_emu $t0 $EPOCHREALTIME" > "$d/result"
  }
  n=0 pids=()
  for i in "$@"; do
    buscase "vcan$n" "$i" &
    pids+=($!)
    n=$((n + 1))
  done
  wait "${pids[@]}"
  exit 0
fi

# ---- on the host ----
B=$(cd "$1" && pwd)
lib=$(bash "$SRC/tests/ctl/rosco_build.sh" "$B")
rc=$?
[ $rc -eq 0 ] || exit $rc
IN=${OWT_ROSCO_DISCON_IN:-$OWT_ROSCO_DIR/iea22/IEA-22-280-RWT-Monopile/IEA-22-280-RWT_DISCON.IN}
[ -r "$IN" ] || { echo "SKIP: no DISCON.IN at $IN"; exit 77; }
T=$(mktemp -d)
fail=0
ok() { echo "ok: $*"; }
bad() { fail=1; echo "FAIL: $*"; }
cleanup() { for p in $(jobs -p); do kill "$p" 2>/dev/null; done; [ -n "${ROSCO_KEEP:-}" ] || rm -rf "$T"; }
trap cleanup EXIT
for name in "${NAMES[@]}"; do
  mkdir -p "$T/$name"
  ln -s /dev/null "$T/$name/owt.RO.dbg"; ln -s /dev/null "$T/$name/owt.RO.dbg2"
done
# the in-process path of the identity case, meanwhile, on the host (compute only)
mkdir -p "$T/in"
ln -s /dev/null "$T/in/owt.RO.dbg"; ln -s /dev/null "$T/in/owt.RO.dbg2"
# shellcheck disable=SC2086
(cd "$T/in" && "$B/owt-hil" sim --duration "$DUR" "${BASE[@]}" ${ARGS[0]} --discon "$lib" \
   --discon-infile "$IN" --dbc "$DBC" --map "$MAP" --discon-log "$T/in.frames" \
   --out "$T/in/out" > rosco.out 2> sim.err; echo $? > "$T/in/rc") &
sim=$!
t_all=$EPOCHREALTIME
# the guests' time limit: 28 min for the ctest cases (their ctest TIMEOUT is 30 min), more
# for longer ones
guests=()
for ((g = 0; g < GUESTS; g++)); do
  cases=()
  for ((i = g; i < ${#NAMES[@]}; i += GUESTS)); do cases+=("$i"); done
  "$SRC/tools/vcan-run" -n "${#cases[@]}" --timeout $((600 + 2 * DUR * ${#cases[@]})) -- \
    bash "$SRC/tests/ctl/vcan_rosco.sh" --bus "$B" "$lib" "$IN" "$T" "${cases[@]}" > "$T/guest$g.out" 2>&1 &
  guests+=($!)
done
skip=0
for ((g = 0; g < GUESTS; g++)); do
  wait "${guests[$g]}"
  rc=$?
  cat "$T/guest$g.out"
  [ $rc -eq 77 ] && skip=1
  [ $rc -eq 0 ] || [ $rc -eq 77 ] || bad "tools/vcan-run (guest $g) exit $rc"
done
[ $skip -eq 1 ] && exit 77
t_bus=$EPOCHREALTIME
wait $sim
[ "$(cat "$T/in/rc" 2> /dev/null)" = 0 ] || { bad "sim --discon"; tail -n 3 "$T/in/sim.err"; }
awk -v a="$t_all" -v b="$t_bus" -v n="$DUR" -v p="$GUESTS" \
  'BEGIN {printf "six bus cases of %d s in %d guests: %.1f s wall (guest boot included)\n", n, p, b - a}'
STATS=()
for ((i = 0; i < ${#NAMES[@]}; i++)); do
  name=${NAMES[$i]} d=$T/${NAMES[$i]}
  read -r rc_ctl rc_emu w0 w1 < "$d/result" 2> /dev/null || { bad "$name: no result"; continue; }
  wall=$(awk -v a="$w0" -v b="$w1" 'BEGIN {printf "%.1f", b - a}')
  if [ "$rc_ctl" = 0 ] && [ "$rc_emu" = 0 ]; then
    ok "$name: owt-discon and owt-hil run exit 0 after $STEPS lock-step steps ($wall s wall)"
  else
    bad "$name: owt-discon $rc_ctl, owt-hil run $rc_emu"; tail -n 3 "$d/ctl.err" "$d/emu.out"
  fi
  "$B/owt-hil" dbc decode "$DBC" "$d/bus.log" --wide > "$d/wide.csv" 2> "$d/decode.err" ||
    { bad "$name: decoding the bus log"; head -n 3 "$d/decode.err"; }
  STATS+=("$name ($DUR s, $wall s wall)" "$d/wide.csv" "${ABOVE[$i]}")
done
# the boot-up frame (EmuHeartbeat 0x702, state 1 Ready, docs/bus.md 4.5) reaches the bus
# controller only when its socket opened before the emulator announced itself: left out
noboot() { awk '$2 ~ /^702#/ { d = substr($2, 5); if (d ~ /^#/) d = substr(d, 3)
  if (substr(d, 5, 2) == "01") next } { print }'; }
for dir in R T; do
  grep "^$dir " "$T/$ID/ctl.frames" | noboot > "$T/bus.$dir"
  grep "^$dir " "$T/in.frames" | noboot > "$T/in.$dir"
  if [ -s "$T/in.$dir" ] && cmp -s "$T/bus.$dir" "$T/in.$dir"; then
    ok "$ID: $(wc -l < "$T/in.$dir") $dir frames identical on the bus and in process"
  else
    bad "$ID: $dir frames differ"; diff "$T/bus.$dir" "$T/in.$dir" | head -4
  fi
done
# shellcheck disable=SC2086
out=$("$B/owt-hil" resim "$T/$ID/bus.log" "${BASE[@]}" ${ARGS[0]} --bus-config "$CFG" --dbc "$DBC" \
      --map "$MAP" 2>&1)
rc=$?
if [ $rc -eq 0 ] && echo "$out" | grep -q "match: $STEPS steps"; then
  ok "$ID: resim of the ROSCO bus run matches bit for bit"
else
  bad "$ID: resim (rc $rc)"; echo "$out" | tail -n 3
fi
python3 "$SRC/tests/ctl/rosco_stats.py" 30 "${STATS[@]}" || fail=1
[ $fail -eq 0 ] && echo "vcan_rosco: all checks passed"
exit $fail
