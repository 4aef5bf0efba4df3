#!/bin/bash
# vcan_monitor.sh BUILD_DIR: `owt-hil monitor` in the guest (issue 19), watching `owt-hil run
# --realtime` (10 ms tick) on vcan0:
#  1. under tmux (a real terminal, ncurses): the screen (tmux capture-pane) lists every TX
#     message of config/busmap.yaml with a rate within 5 % of its cycle (GenMsgCycleTime) on
#     the emulator's clock: a loaded host makes the guest miss deadlines (the emulator then
#     runs fewer ticks per second, 6 % fewer at load 8 on 2 cores), so the expected rate is
#     the tick rate the screen's own EmuStep_Count shows (steps per second between its first
#     and last frame) x 10 ms / cycle; the rate against the nominal cycle is printed too.
#     No CRC error; counter errors only when the kernel dropped frames (the header's
#     `dropped`); signals with their units; keys: `/Nac` + Enter shows only the Nac*
#     messages, `p` shows [PAUSED], `r` resets the counts;
#  2. stdout not a terminal: plain text blocks, the same messages and rates.
# Waits poll the screen (no fixed sleep decides a result); rates are the monitor's, from the
# kernel's receive stamps.
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"
sock=$tmp/tmux.sock
cleanup() { tmux -S "$sock" kill-server 2>/dev/null || true; [[ -n ${emu:-} ]] && kill "$emu" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
command -v tmux >/dev/null || { echo "SKIP: tmux not installed (tools/ensure-deps)"; exit 77; }
export TERM=xterm

# the cycle of every mapped TX message, from the DBC
"$hil" dbc show --json can/owt.dbc >"$tmp/dbc.json"
"$PY" -c '
import json, sys, yaml
js = json.load(open(sys.argv[1]))
cyc = {m["name"]: m["cycle_time_ms"] for m in js["messages"]}
for m in yaml.safe_load(open("config/busmap.yaml"))["tx"]:
    print(m["message"], cyc[m["message"]])' "$tmp/dbc.json" >"$tmp/cycles"
expect_eq "mapped TX messages" "$(wc -l <"$tmp/cycles")" 17 # EmuHeartbeat included

# the turbine of the default run before issue 20 (no BEM rotor, no damper): this test measures
# the monitor's rates, and the lighter model keeps the emulator's ticks regular in the guest
"$hil" run --bus vcan0 --realtime --period-ms 10 --duration 900 -q --set simulation.use_aero=false \
  --set turbine.damper.enabled=false >"$tmp/emu.sum" 2>"$tmp/emu.err" &
emu=$!
wait_listeners vcan0 1

# ---- 1. ncurses under tmux ----
tmux -S "$sock" new-session -d -x 200 -y 150 "$hil monitor --map config/busmap.yaml vcan0 2>$tmp/mon.err"
screen() { tmux -S "$sock" capture-pane -p -t 0 >"$tmp/screen"; }
# until the slowest (100 ms) message has 40 frames (4 s of data)
for ((i = 0; i < 240; i++)); do
  screen
  n=$(awk '$1 == "EmuRxStat3" { print $3 }' "$tmp/screen")
  [[ -n $n && $n -ge 40 ]] && break
  sleep 0.5
done
cp "$tmp/screen" "$tmp/screen1"
check_rates() { # check_rates SCREEN_FILE WHAT
  local name cyc
  local st mn mx tick dropped
  st=$(awk '$1 == "EmuStep" { print $3, $4 }' "$1")
  read -r mn mx <<<"$(awk '$1 == "EmuStep_Count" { print $5, $7 }' "$1")"
  tick=$("$PY" -c "f, r = map(float, '$st'.split()); print((float('$mx') - float('$mn')) / ((f - 1) / r))")
  dropped=$(sed -n 's/.* dropped \([0-9]*\).*/\1/p' "$1" | head -n 1)
  echo "$2: emulator tick rate $tick Hz (nominal 100), kernel dropped $dropped"
  while read -r name cyc; do
    line=$(awk -v n="$name" '$1 == n' "$1")
    [[ -n $line ]] || { bad "$2: $name not on the screen"; continue; }
    read -r _ _ frames rate _ _ crc ctr <<<"$line"
    want=$("$PY" -c "print($tick * 10.0 / $cyc)")
    "$PY" -c "import sys; r, w = float('$rate'), float('$want'); sys.exit(0 if abs(r - w) <= 0.05 * w else 1)" \
      && ok || bad "$2: $name rate $rate Hz, want $want within 5 % (frames $frames)"
    echo "  $name: $rate Hz, $("$PY" -c "print('%+.1f %% vs the emulator clock, %+.1f %% vs nominal' % (100 * ($rate / $want - 1), 100 * ($rate * $cyc / 1000 - 1)))")"
    [[ $crc == 0 ]] && ok || bad "$2: $name CRC errors $crc"
    [[ $ctr == 0 || ${dropped:-0} -gt 0 ]] && ok || bad "$2: $name counter errors $ctr without a kernel drop"
  done <"$tmp/cycles"
}
check_rates "$tmp/screen1" "tmux screen"
grep -q "NacAccel_FA .*m/s^2 *lim 0" "$tmp/screen1" && ok || bad "signal line with unit: $(grep NacAccel_FA "$tmp/screen1")"
grep -q "^owt-hil monitor vcan0" "$tmp/screen1" && ok || bad "header: $(head -n 2 "$tmp/screen1")"
# filter: only the Nac* messages
tmux -S "$sock" send-keys -t 0 / N a c Enter
for ((i = 0; i < 100; i++)); do screen; grep -q "filter: Nac" "$tmp/screen" && ! grep -q "^EmuStatus " "$tmp/screen" && break; sleep 0.1; done
grep -q "^NacAccel " "$tmp/screen" && grep -q "^NacDisp " "$tmp/screen" && ! grep -q "^TwrBaseMom " "$tmp/screen" &&
  ok || bad "filter Nac: $(awk 'NR > 2 && $1 !~ /^ *$/ && substr($0, 1, 1) != " "' "$tmp/screen" | head)"
# pause
tmux -S "$sock" send-keys -t 0 p
for ((i = 0; i < 100; i++)); do screen; grep -q "\[PAUSED\]" "$tmp/screen" && break; sleep 0.1; done
grep -q "\[PAUSED\]" "$tmp/screen" && ok || bad "pause: $(head -n 1 "$tmp/screen")"
tmux -S "$sock" send-keys -t 0 p
# reset: the counts start again
before=$(awk '$1 == "NacAccel" { print $3 }' "$tmp/screen")
tmux -S "$sock" send-keys -t 0 r
for ((i = 0; i < 100; i++)); do
  screen; after=$(awk '$1 == "NacAccel" { print $3 }' "$tmp/screen")
  [[ -n $after && $after -lt $before ]] && break; sleep 0.1
done
[[ -n $after && $after -lt $before ]] && ok || bad "reset: frames $before -> $after"
tmux -S "$sock" send-keys -t 0 q
for ((i = 0; i < 100; i++)); do tmux -S "$sock" has-session 2>/dev/null || break; sleep 0.1; done
tmux -S "$sock" has-session 2>/dev/null && bad "q did not quit" || ok

# ---- 2. plain text when stdout is not a terminal ----
rc=0; "$hil" monitor --map config/busmap.yaml --duration 5 --interval 1 vcan0 >"$tmp/plain" 2>"$tmp/plain.err" || rc=$?
expect_eq "plain: exit" $rc 0
nb=$(grep -c "^monitor vcan0 t " "$tmp/plain")
[[ $nb -ge 4 ]] && ok || bad "plain: $nb blocks"
# the last block
awk '/^monitor vcan0 t /{ blk = "" } { blk = blk $0 "\n" } END { printf "%s", blk }' "$tmp/plain" >"$tmp/plain_last"
check_rates "$tmp/plain_last" "plain"
grep -q $'\e' "$tmp/plain" && bad "plain output has escape sequences" || ok
kill "$emu" 2>/dev/null; wait "$emu" 2>/dev/null || true; emu=
echo "screen after 4 s (rates):"; awk 'NR > 2 && substr($0, 1, 1) != " " && $1 != ""' "$tmp/screen1" | cut -c1-100
finish
