#!/bin/bash
# vcan_emu.sh BUILD_DIR: `owt-hil run` with the real simulator on vcan0, against can-utils
# (one guest boot for all of it; nothing here asserts timing):
#  1. real time, 2 s: candump sees exactly the frames of the DBC cycle times (10 ms frames
#     200 times, 100 ms status 20 times), identical to the emulator's own candump -l log,
#     and the NacDisp/NacAccel fields decode to the model's values (offline `owt-hil sim`
#     of the same case, half an LSB);
#  2. cansend injects unknown, short, bad-CRC, repeated, out-of-range and bad-mode frames;
#     the emulator survives, counts each in its summary and in EmuRxStat frames;
#  3. SIGTERM: exit 143, summary printed, log flushed; a missing interface: exit 1;
#  1b. the same with the CAN FD matrix (owt_fd.dbc, --fd): FD frames of the DBC sizes;
#      --cpu 63 (a CPU the guest lacks): a warning and an rt_cpu summary line, not fatal;
#  4. real time at 1 kHz for 3 s: the lateness histogram is reported (no jitter assertion);
#     --fifo 10 --cpu 0: the summary says whether SCHED_FIFO and the CPU were set.
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"
py() { python3 "$src/tests/bus/owtbus.py" "$@"; }

# ---- 1. periodic frames at the DBC's cycle times ----
# 11 frames of 10 ms, 6 of 100 ms (EmuHeartbeat included), EmuHeartbeat at start and end
n_expect=$((200 * 11 + 20 * 6 + 2))
# -r: a large receive buffer, so that a descheduled candump loses nothing
candump -L -r 8000000 -n $n_expect -T 30000 vcan0 >"$tmp/dump" &
dump=$!
wait_listeners vcan0 1
"$hil" run --bus vcan0 --realtime --duration 2 --log "$tmp/run.log" >"$tmp/sum1" 2>"$tmp/err1" || bad "run 1 exit $?: $(cat "$tmp/err1")"
wait $dump || bad "candump exit $?"
expect_eq "steps" "$(sumval "$tmp/sum1" steps)" 200
expect_eq "tx_frames" "$(sumval "$tmp/sum1" tx_frames)" $n_expect
expect_eq "NacAccel frames" "$(grep -c ' 200#' "$tmp/dump")" 200
expect_eq "DamperForce frames" "$(grep -c ' 20A#' "$tmp/dump")" 200
expect_eq "EmuStatus frames" "$(grep -c ' 300#' "$tmp/dump")" 20
expect_eq "EmuRxStat2 frames" "$(grep -c ' 303#' "$tmp/dump")" 20
expect_eq "EmuRxStat3 frames" "$(grep -c ' 304#' "$tmp/dump")" 20
expect_eq "EmuHeartbeat frames (boot-up, 20 periodic, stopped)" "$(grep -c ' 702#' "$tmp/dump")" 22
cut -d' ' -f3 "$tmp/dump" >"$tmp/wire"
grep -v '^#' "$tmp/run.log" | cut -d' ' -f3 >"$tmp/logged"
expect_file_eq "on the wire == logged" "$tmp/wire" "$tmp/logged"
grep -q "lateness_hist_us:" "$tmp/sum1" && ok || bad "no lateness histogram in the summary"
# the offline model of the same turbine: the default run applies config/bus.yaml's turbine_set
tset=()
for kv in $(sed -n 's/^turbine_set: \[\(.*\)\]$/\1/p' config/bus.yaml | tr -d ' ' | tr ',' ' '); do
  tset+=(--set "$kv")
done
"$hil" sim --duration 2 "${tset[@]}" --out "$tmp/sim" >/dev/null 2>&1 || bad "owt-hil sim failed"
python3 - "$tmp/dump" "$tmp/sim/timeseries.csv" <<'PY' && ok || bad "decoded fields differ from the model"
import csv, sys
sys.path.insert(0, "tests/bus")
import owtbus
frames = {}
for line in open(sys.argv[1]):
    i, d = line.split()[2].split("#")
    frames.setdefault(int(i, 16), []).append(bytes.fromhex(d))
rows = list(csv.DictReader(open(sys.argv[2])))
by_t = {round(float(r["t_s"]), 6): r for r in rows}
worst = 0.0
for k, (disp, acc) in enumerate(zip(frames[0x203], frames[0x200])):
    assert owtbus.check(0x203, disp) and owtbus.check(0x200, acc), "CRC"
    assert (disp[1] & 15) == (k & 15), "alive counter"
    r = by_t[round((k + 1) * 0.01, 6)]   # frame k carries the output of step k (t = (k+1) dt)
    e1 = abs(owtbus.s16(disp, 2) * 0.0002 - float(r["nacelle_disp_fa_m"])) - 0.0001
    e2 = abs(owtbus.s16(acc, 2) * 0.0005 - float(r["nacelle_accel_fa_mps2"])) - 0.00025
    worst = max(worst, e1, e2)
# half an LSB of quantisation (+ 1e-9 for the CSV's 9 significant digits)
print("max excess over half an LSB:", worst)
sys.exit(0 if worst <= 1e-9 and len(frames[0x203]) == 200 else 1)
PY

# ---- 1b. the CAN FD matrix: 48/20-byte FD frames on an MTU-72 interface ----
# with faults from the command line: every 2nd EmuRotor dropped, EmuStatus repeated
candump -L -r 8000000 -n 92 -T 30000 vcan0 >"$tmp/dumpfd" &
dump=$!
wait_listeners vcan0 1
"$hil" run --bus vcan0 --fd --bus-config config/bus_fd.yaml --realtime --duration 0.5 \
  --fault drop:EmuRotor,every=2 --fault repeat:0x300 --cpu 63 >"$tmp/sumfd" 2>"$tmp/errfd" ||
  bad "FD run exit $?: $(cat "$tmp/errfd")"
# a CPU the guest does not have (one CPU): a warning and a summary line, the run goes on
grep -q "warning: CPU 63 not permitted" "$tmp/errfd" && ok || bad "no --cpu warning: $(cat "$tmp/errfd")"
grep -q "^rt_cpu: any (CPU 63 not permitted" "$tmp/sumfd" && ok || bad "rt_cpu: $(grep '^rt_' "$tmp/sumfd")"
wait $dump || bad "candump (FD) exit $?"
expect_eq "EmuStruct FD frames" "$(grep -Ec ' 200##[0-9A-F]{97}$' "$tmp/dumpfd")" 50
expect_eq "EmuRotor FD frames (half dropped)" "$(grep -Ec ' 201##[0-9A-F]{41}$' "$tmp/dumpfd")" 25
expect_eq "EmuStatus FD frames (repeated)" "$(grep -c ' 300##' "$tmp/dumpfd")" 10
expect_eq "EmuHeartbeat FD frames (boot-up, 5 periodic, stopped)" "$(grep -c ' 702##' "$tmp/dumpfd")" 7
expect_eq "fault_dropped" "$(sumval "$tmp/sumfd" fault_dropped)" 25
expect_eq "fault_repeated" "$(sumval "$tmp/sumfd" fault_repeated)" 5

# ---- 2. malformed and hostile frames ----
# frames built before the run (python is slow to start in the guest); the run lasts 5 s
# of real time, far longer than nine cansend calls
f_badcrc=$(py pitch 5 --ctr 0 --badcrc)
f_ok=$(py pitch 5 --ctr 0)
f_clamp=$(py damper_raw 32767 --ctr 0)
f_mode=$(py pitch 5 --ctr 1 --mode 3)
f_jump=$(py pitch 5 --ctr 9)
# the damper off, as before the default run had it: a clamped 3 MN force on the 20-t damper
# mass would drive it into its end stops and saturate DamperVel (this part counts frames)
"$hil" run --bus vcan0 --realtime --duration 5 --watchdog-s 100 --set turbine.damper.enabled=false \
  >"$tmp/sum2" 2>"$tmp/err2" &
run=$!
wait_listeners vcan0 1
cansend vcan0 555#1122      # unknown id
cansend vcan0 100#R         # remote frame: unknown
cansend vcan0 100#0102      # wrong length
cansend vcan0 "$f_badcrc"   # bad CRC
cansend vcan0 "$f_ok"       # valid (first: initial)
cansend vcan0 "$f_ok"       # repeated counter
cansend vcan0 "$f_clamp"    # 3.2767 MN > 3 MN: clamped
cansend vcan0 "$f_mode"     # pitch mode 3: not in the table
cansend vcan0 "$f_jump"     # counter jump of 8: wrong
wait $run || bad "run 2 exit $?: $(cat "$tmp/err2")"
expect_eq "status" "$(sumval "$tmp/sum2" status)" ok
expect_eq "rx_frames" "$(sumval "$tmp/sum2" rx_frames)" 9
expect_eq "rx_unknown" "$(sumval "$tmp/sum2" rx_unknown)" 2
expect_eq "rx_bad_len" "$(sumval "$tmp/sum2" rx_bad_len)" 1
expect_eq "rx_bad_crc" "$(sumval "$tmp/sum2" rx_bad_crc)" 1
expect_eq "rx_bad_counter" "$(sumval "$tmp/sum2" rx_bad_counter)" 2
expect_eq "rx_range_clamped" "$(sumval "$tmp/sum2" rx_range_clamped)" 1
expect_eq "rx_range_rejected" "$(sumval "$tmp/sum2" rx_range_rejected)" 0
expect_eq "rx_bad_mode (a mode outside its table)" "$(sumval "$tmp/sum2" rx_bad_mode)" 1
expect_eq "rx_commands" "$(sumval "$tmp/sum2" rx_commands)" 2

# ---- 3. SIGTERM and a missing interface ----
"$hil" run --bus vcan0 --realtime --log "$tmp/term.log" >"$tmp/sum3" 2>"$tmp/err3" &
run=$!
wait_listeners vcan0 1
while [[ ! -s $tmp/term.log ]]; do sleep 0.05; done
kill -TERM $run
rc=0; wait $run || rc=$?
expect_eq "exit after SIGTERM" $rc 143
grep -q "^steps: " "$tmp/sum3" && ok || bad "no summary after SIGTERM"
tail -n 1 "$tmp/term.log" | grep -Eq '^\([0-9]{10}\.[0-9]{6}\) vcan0 [0-9A-F]{3}#[0-9A-F]*$' && ok || bad "log not flushed whole"
rc=0; "$hil" run --bus vcan7 --afap --duration 1 >/dev/null 2>"$tmp/err4" || rc=$?
expect_eq "exit for a missing interface" $rc 1
grep -q "no CAN interface 'vcan7'" "$tmp/err4" && ok || bad "message: $(cat "$tmp/err4")"

# ---- 4. real time at 1 kHz (report only) ----
"$hil" run --bus vcan0 --realtime --period-ms 1 --set simulation.integrator_dt_s=0.001 \
  --duration 3 --fifo 10 --cpu 0 >"$tmp/sum5" 2>"$tmp/err5" ||
  bad "1 kHz run exit $?: $(cat "$tmp/err5")"
expect_eq "1 kHz steps" "$(sumval "$tmp/sum5" steps)" 3000
# SCHED_FIFO and the CPU when permitted (root in the guest), named either way
grep -Eq "^rt_scheduler: (SCHED_FIFO 10|SCHED_OTHER \(SCHED_FIFO 10 not permitted)" "$tmp/sum5" && ok ||
  bad "rt_scheduler: $(grep '^rt_' "$tmp/sum5")"
grep -Eq "^rt_cpu: (0|any \(CPU 0 not permitted)" "$tmp/sum5" && ok || bad "rt_cpu: $(grep '^rt_' "$tmp/sum5")"
grep -E "^rt_" "$tmp/sum5" | sed 's/^/  1 kHz: /'
grep -E "^(overruns|skipped_deadlines|lateness_[a-z0-9_]+):" "$tmp/sum5" | sed 's/^/  1 kHz: /' | cut -c1-300
finish
