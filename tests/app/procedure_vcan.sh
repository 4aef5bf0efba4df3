#!/bin/bash
# procedure_vcan.sh BUILD_DIR (inside tools/vcan-run, one guest boot, vcan0): `owt-hil test`
# with a controller on a real SocketCAN interface against the same runs in process:
#  1. --controller external: this script starts owt-ctl --lockstep on vcan0 itself (--dt the
#     plant's step, --steps the procedure's, one run per procedure) for watchdog_command_loss
#     (both streams stopped) and corrupted_frames (both corrupted and intact again, answers
#     left incomplete by a frame fault: owt-ctl's retries): the same verdict lines and run
#     logs as the in-process law (owt-ctl's default --retry-ms 100: a retry the machine's
#     load alone caused would add copies to a log); owt-ctl without input supervision (a
#     broken firmware) fails sensor_freeze_recovery, and that log re-simulates bit for bit;
#  2. --controller discon:LIB,INFILE over vcan0 (the DISCON host on the second endpoint,
#     tests/ctl/discon_test_lib.c), its failure procedure: the same verdicts and logs as in
#     process, the failed procedure's log re-simulates bit for bit;
#  3. a missing interface: exit 2.
# The whole shipped suite over vcan0 is ctest app_procedure_vcan_suite
# (procedure_vcan_suite.sh). Nothing here depends on timing but as said in 1.
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
ip link show vcan0 >/dev/null 2>&1 || { echo "SKIP: no vcan0"; exit 77; }
LIB=$B/libdiscon_test.so
[[ -e $LIB ]] || { echo "FAIL: no $LIB"; exit 1; }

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

# 1. an external controller: owt-ctl started here, one run per procedure
ext() { # TAG NAME STEPS [owt-ctl --set ...]: stdout of the external run in $T/ext-TAG.txt
  local tag=$1 name=$2 steps=$3
  shift 3
  "$B/owt-ctl" --bus vcan0 --lockstep --dt 0.01 --steps "$steps" -q "$@" 2>"$T/ctl-$tag.err" &
  local pid=$!
  "$B/owt-hil" test "$SRC/config/tests/$name.yaml" --bus vcan0 --controller external \
    --out "$T/ext-$tag" >"$T/ext-$tag.txt" 2>"$T/ext-$tag.err"
  local rc=$?
  wait $pid || { bad "$name: owt-ctl exit $?"; cat "$T/ctl-$tag.err"; }
  return $rc
}
t0=$SECONDS
for p in watchdog_command_loss:300 corrupted_frames:300; do
  IFS=: read -r name steps o v <<<"$p"
  ext "$name" "$name" "$steps" ${o:+$o $v} || bad "$name external: exit $?"
  "$B/owt-hil" test "$SRC/config/tests/$name.yaml" --out "$T/in-$name" >"$T/want.txt" 2>&1
  cmp -s "$T/want.txt" "$T/ext-$name.txt" &&
    echo "ok: $name: external owt-ctl: $(grep -c ': pass: ' "$T/want.txt") verdict lines identical" ||
    { bad "$name: external verdicts differ"; diff "$T/want.txt" "$T/ext-$name.txt" | head; cat "$T/ext-$name.err"; }
  logs "$T/in-$name" "$T/ext-$name" "$name external"
done
# a broken firmware: owt-ctl without input supervision fails the sensor freeze procedure
ext broken sensor_freeze_recovery 400 --set ctl.input_freeze_s=0
rc=$?
[[ $rc == 1 ]] && grep -q "^sensor_freeze_recovery: fail: CtlHeartbeat_State == Fault within 0.3 s" \
  "$T/ext-broken.txt" && echo "ok: no input supervision: the procedure fails" ||
  { bad "unsupervised external: exit $rc"; cat "$T/ext-broken.txt" "$T/ext-broken.err"; }
"$B/owt-hil" resim "$T/ext-broken/sensor_freeze_recovery.log" >"$T/r.txt" 2>&1 &&
  grep -q "resim: match" "$T/r.txt" && echo "ok: the failed external run's log: $(cat "$T/r.txt")" ||
  { bad "external resim"; cat "$T/r.txt"; }
echo "external runs: $((SECONDS - t0)) s"

# 2. a DISCON library, in process and over vcan0
printf 'mode normal\nspeed_ref_radps 0.7394\n' >"$T/normal.in"
# the failure procedure alone (the grid loss runs in process in app_procedure)
sed -n '1,/^procedures:/p' "$SRC/tests/app/procs/discon.yaml" >"$T/discon.yaml"
sed -n '/^  - name: discon_failure/,$p' "$SRC/tests/app/procs/discon.yaml" >>"$T/discon.yaml"
dy=$T/discon.yaml
t0=$SECONDS
"$B/owt-hil" test "$dy" --controller "discon:$LIB,$T/normal.in" --out "$T/d-in" >"$T/d-in.txt" 2>&1
"$B/owt-hil" test "$dy" --bus vcan0 --controller "discon:$LIB,$T/normal.in" --out "$T/d-bus" \
  >"$T/d-bus.txt" 2>&1
rc=$?
echo "discon over vcan0: $((SECONDS - t0)) s"
[[ $rc == 1 ]] && grep -q "procedure discon_failure: fail" "$T/d-bus.txt" || { bad "discon over vcan0: exit $rc"; cat "$T/d-bus.txt"; }
cmp -s "$T/d-in.txt" "$T/d-bus.txt" && echo "ok: discon: verdict lines identical" ||
  { bad "discon: verdicts differ"; diff "$T/d-in.txt" "$T/d-bus.txt" | head; }
logs "$T/d-in" "$T/d-bus" discon
"$B/owt-hil" resim "$T/d-bus/discon_failure.log" >"$T/r.txt" 2>&1 && grep -q "resim: match" "$T/r.txt" &&
  echo "ok: the failed DISCON procedure's log (over vcan0): $(cat "$T/r.txt")" || { bad "discon resim"; cat "$T/r.txt"; }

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
