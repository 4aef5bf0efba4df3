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
source "$(dirname "$0")/../bus/vcan_common.sh"
set +e +o pipefail # each exit status is checked where it matters
vcan_setup "$1"
vcan_need vcan0
LIB=$b/libdiscon_test.so
[[ -e $LIB ]] || { echo "FAIL: no $LIB"; exit 1; }

# 1. an external controller: owt-ctl started here, one run per procedure
ext() { # TAG NAME STEPS [owt-ctl --set ...]: stdout of the external run in $tmp/ext-TAG.txt
  local tag=$1 name=$2 steps=$3
  shift 3
  "$b/owt-ctl" --bus vcan0 --lockstep --dt 0.01 --steps "$steps" -q "$@" 2>"$tmp/ctl-$tag.err" &
  local pid=$!
  "$b/owt-hil" test "$src/config/tests/$name.yaml" --bus vcan0 --controller external \
    --out "$tmp/ext-$tag" >"$tmp/ext-$tag.txt" 2>"$tmp/ext-$tag.err"
  local rc=$?
  wait $pid || { bad "$name: owt-ctl exit $?"; cat "$tmp/ctl-$tag.err"; }
  return $rc
}
t0=$SECONDS
for p in watchdog_command_loss:300 corrupted_frames:300; do
  IFS=: read -r name steps o v <<<"$p"
  ext "$name" "$name" "$steps" ${o:+$o $v} || bad "$name external: exit $?"
  "$b/owt-hil" test "$src/config/tests/$name.yaml" --out "$tmp/in-$name" >"$tmp/want.txt" 2>&1
  cmp -s "$tmp/want.txt" "$tmp/ext-$name.txt" &&
    echo "ok: $name: external owt-ctl: $(grep -c ': pass: ' "$tmp/want.txt") verdict lines identical" ||
    { bad "$name: external verdicts differ"; diff "$tmp/want.txt" "$tmp/ext-$name.txt" | head; cat "$tmp/ext-$name.err"; }
  same_logs "$tmp/in-$name" "$tmp/ext-$name" "$name external"
done
# a broken firmware: owt-ctl without input supervision fails the sensor freeze procedure
ext broken sensor_freeze_recovery 400 --set ctl.input_freeze_s=0
rc=$?
[[ $rc == 1 ]] && grep -q "^sensor_freeze_recovery: fail: CtlHeartbeat_State == Fault within 0.3 s" \
  "$tmp/ext-broken.txt" && echo "ok: no input supervision: the procedure fails" ||
  { bad "unsupervised external: exit $rc"; cat "$tmp/ext-broken.txt" "$tmp/ext-broken.err"; }
"$b/owt-hil" resim "$tmp/ext-broken/sensor_freeze_recovery.log" >"$tmp/r.txt" 2>&1 &&
  grep -q "resim: match" "$tmp/r.txt" && echo "ok: the failed external run's log: $(cat "$tmp/r.txt")" ||
  { bad "external resim"; cat "$tmp/r.txt"; }
echo "external runs: $((SECONDS - t0)) s"

# 2. a DISCON library, in process and over vcan0
printf 'mode normal\nspeed_ref_radps 0.7394\n' >"$tmp/normal.in"
# the failure procedure alone (the grid loss runs in process in app_procedure)
sed -n '1,/^procedures:/p' "$src/tests/app/procs/discon.yaml" >"$tmp/discon.yaml"
sed -n '/^  - name: discon_failure/,$p' "$src/tests/app/procs/discon.yaml" >>"$tmp/discon.yaml"
dy=$tmp/discon.yaml
t0=$SECONDS
"$b/owt-hil" test "$dy" --controller "discon:$LIB,$tmp/normal.in" --out "$tmp/d-in" >"$tmp/d-in.txt" 2>&1
"$b/owt-hil" test "$dy" --bus vcan0 --controller "discon:$LIB,$tmp/normal.in" --out "$tmp/d-bus" \
  >"$tmp/d-bus.txt" 2>&1
rc=$?
echo "discon over vcan0: $((SECONDS - t0)) s"
[[ $rc == 1 ]] && grep -q "procedure discon_failure: fail" "$tmp/d-bus.txt" || { bad "discon over vcan0: exit $rc"; cat "$tmp/d-bus.txt"; }
cmp -s "$tmp/d-in.txt" "$tmp/d-bus.txt" && echo "ok: discon: verdict lines identical" ||
  { bad "discon: verdicts differ"; diff "$tmp/d-in.txt" "$tmp/d-bus.txt" | head; }
same_logs "$tmp/d-in" "$tmp/d-bus" discon
"$b/owt-hil" resim "$tmp/d-bus/discon_failure.log" >"$tmp/r.txt" 2>&1 && grep -q "resim: match" "$tmp/r.txt" &&
  echo "ok: the failed DISCON procedure's log (over vcan0): $(cat "$tmp/r.txt")" || { bad "discon resim"; cat "$tmp/r.txt"; }

rx=$(cat /sys/class/net/vcan0/statistics/rx_packets 2>/dev/null || echo 0)
echo "vcan0: $rx frames"
[[ $rx -gt 1000 ]] || bad "vcan0 carried $rx frames"
# an interface that does not exist: exit 2, named
"$b/owt-hil" test "$src/tests/app/procs/pass.yaml" --bus nosuchcan0 >/dev/null 2>"$tmp/no.err"
rc=$?
[[ $rc == 2 ]] && grep -q . "$tmp/no.err" && echo "ok: a missing interface: exit 2" ||
  { bad "missing interface: exit $rc"; cat "$tmp/no.err"; }
[[ $fail == 0 ]] && echo "procedure_vcan: ok"
exit $((fail > 0))
