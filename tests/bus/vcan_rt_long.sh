#!/bin/bash
# vcan_rt_long.sh BUILD_DIR: real-time mode, 60 s at 1 kHz (60000 ticks) on vcan0 with the
# shipped matrix and mapping; reports the lateness histogram and overruns. Asserts only
# bookkeeping (every tick ran and was sampled, histogram bins + overflow = samples), never
# jitter: the guest's timing says nothing about a real target.
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"
out=$tmp/run.out
"$hil" run --bus vcan0 --realtime --period-ms 1 --set simulation.integrator_dt_s=0.001 \
  --duration 60 --watchdog-s 1000 >"$out" || bad "run exit $?"
grep -E "^(steps|overruns|skipped_deadlines|lateness_[a-z0-9_]+):" "$out" | cut -c1-2000
expect_eq "steps" "$(sed -n 's/^steps: //p' "$out")" 60000
expect_eq "samples" "$(sed -n 's/^lateness_samples: //p' "$out")" 60000
sum=$(sed -n 's/^lateness_hist_us://p' "$out" | tr ' ' '\n' | awk -F: 'NF == 2 {s += $2} END {print s + 0}')
ovf=$(sed -n 's/^lateness_overflow_ge_[0-9]*us: //p' "$out")
expect_eq "bins + overflow" $((sum + ovf)) 60000
finish
