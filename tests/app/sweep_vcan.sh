#!/bin/bash
# sweep_vcan.sh BUILD_DIR (inside tools/vcan-run): one closed-loop case of `owt-hil sweep`
# (tests/app/sweep_vcan.yaml: parked rotor in 30 m/s turbulence, hybrid mass damper, owt-ctl's
# law, 20 s at 50 ms) run in process through the loop backend and over vcan0 as the two
# processes `owt-hil run --lockstep` + `owt-ctl --lockstep`: the emulator's frames decoded
# from both logs (bus.csv: every quantity the mapping sends, every step) are the same bit for
# bit, and so are the per-case metrics computed from them. Never asserts on timing.
source "$(dirname "$0")/../bus/vcan_common.sh"
set +e +o pipefail # each exit status is checked where it matters
vcan_setup "$1"
"$b/owt-hil" sweep "$src/tests/app/sweep_vcan.yaml" --out "$tmp/in" || bad "in process: exit $?"
"$b/owt-hil" sweep "$src/tests/app/sweep_vcan.yaml" --bus vcan0 --out "$tmp/bus" || {
  bad "over vcan0: exit $?"; cat "$tmp"/bus/cases/*/emu.out "$tmp"/bus/cases/*/ctl.out "$tmp"/bus/logs/* 2>/dev/null; }
c=ctlactive
rows=$(($(wc -l <"$tmp/in/cases/$c/bus.csv") - 1))
echo "in process: $rows steps decoded from the emulator's frames"
[[ $rows == 400 ]] || bad "in process: $rows rows, want 400"
if cmp "$tmp/in/cases/$c/bus.csv" "$tmp/bus/cases/$c/bus.csv"; then
  echo "ok: bus.csv in process = over vcan0 (bit for bit, $rows steps)"
else
  bad "bus.csv differs"; diff "$tmp/in/cases/$c/bus.csv" "$tmp/bus/cases/$c/bus.csv" | head -5
fi
# the command frames the emulator applied: the same damper force sequence
grep -c . "$tmp/bus/cases/$c/emu.log" >/dev/null || bad "no vcan log"
n_in=$(wc -l <"$tmp/in/cases/$c/emu.log") n_bus=$(wc -l <"$tmp/bus/cases/$c/emu.log")
echo "frames logged: in process $n_in, vcan0 $n_bus"
# same frames step for step, the interface name aside. Two differences are the protocol's,
# not the loop's: owt-ctl re-sends a step's frames when the answer is late (the first SYNC
# every 0.5 s until the slowly starting emulator answers, any later one after --retry-ms on
# a loaded machine), and the emulator answers each copy again without stepping (docs/bus.md
# 4.5), so a frame with the bytes of the last frame of its id (a copy: E2E counters make
# consecutive frames of one id differ) is left out; the last step's commands may reach the
# bus emulator after it stopped, so the comparison ends with the last SYNC's answer.
last=$(awk '{print $1}' "$tmp/in/cases/$c/emu.log" | tail -1)
# (owt-hil run's log starts with its configuration as comment lines, docs/bus.md 4.7: not frames)
norm() { sed "s/ $1 / IF /" "$2" | grep -v '^#' | awk -v l="$last" '$1 == l { next }
  { split($3, f, "#"); if (prev[f[1]] == $3) next; prev[f[1]] = $3; print }'; }
norm loop "$tmp/in/cases/$c/emu.log" >"$tmp/a.log"
norm vcan0 "$tmp/bus/cases/$c/emu.log" >"$tmp/b.log"
if cmp -s "$tmp/a.log" "$tmp/b.log"; then
  echo "ok: every frame of steps 0..398 equal"
else
  bad "emu.log frames differ"; diff "$tmp/a.log" "$tmp/b.log" | head -20
fi
[[ $fail == 0 ]] && echo "sweep_vcan: ok"
exit $((fail > 0))
