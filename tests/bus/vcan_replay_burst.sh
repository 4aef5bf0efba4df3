#!/bin/bash
# vcan_replay_burst.sh BUILD_DIR: replay of a bursty log on vcan0 (issue 19: ~1500 frames per
# time stamp fell 0.2-4.2 s behind over 8 s in the guest, one clock_nanosleep per frame even
# when late). 8 stamps 1 s apart x 1500 frames: every frame arrives (candump counts them, in
# order), the lateness line is reported (its figures are printed, not asserted: they are
# the host's), -v gives one line per pass.
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"
"$PY" -c '
for t in range(8):
    for k in range(1500):
        print("(%d.000000) vcan0 123#%04X" % (t + 1, k))' >"$tmp/burst.log"
candump -L -r 8000000 -n 12000 -T 60000 vcan0 >"$tmp/dump" &
cd_pid=$!
wait_listeners vcan0 1
rc=0; "$hil" replay "$tmp/burst.log" --bus vcan0 -v 2>"$tmp/err" || rc=$?
wait $cd_pid || true
expect_eq "replay exit" $rc 0
expect_eq "frames received" "$(wc -l <"$tmp/dump")" 12000
expect_eq "in order" "$(awk '{ print $3 }' "$tmp/dump" | md5sum)" "$(awk '{ print $3 }' "$tmp/burst.log" | md5sum)"
grep -q "^replay: 12000 frames sent" "$tmp/err" && ok || bad "summary: $(cat "$tmp/err")"
grep -q "^replay: lateness max [0-9.]* ms, mean [0-9.]* ms, [0-9]* frames more than 1 ms late" "$tmp/err" && ok ||
  bad "no lateness line: $(cat "$tmp/err")"
grep -q "^replay: pass 1: 12000 frames" "$tmp/err" && ok || bad "-v: $(cat "$tmp/err")"
grep lateness "$tmp/err"
finish
