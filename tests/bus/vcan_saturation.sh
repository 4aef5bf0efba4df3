#!/bin/bash
# vcan_saturation.sh BUILD_DIR: saturation is data (issue 19), `owt-hil run` on vcan0:
#  1. a model output pushed past its signal's DBC range (a +2e9 N.m bias on the tower base
#     fore-aft moment from step 100 to 149, TwrBaseMom every tick at 10 ms): exit 3, summary
#     `status: saturated ...`, `tx_saturated: 50`, one `saturated:` line naming
#     TwrBaseMom.TwrBaseMom_FA with 50 frames, first at t = 1.01 s, one warning on stderr
#     (not one per frame); candump sees the clamped raw value and EmuStatus_Faults bit 8;
#  2. the issue's case (config/paper/paper.yaml, 11 m/s, soil damping 0.8 %; its first 60 s) on
#     the default matrix: exit 0, status ok, nothing saturated (the rotor azimuth passes
#     359.99 deg every turn and wraps, it does not count), no warning, no status line in a file;
#  3. on a pseudo-terminal the status line is drawn (time, speed, rx/tx/rejected, saturated,
#     watchdog: SAFE STATE without a controller); -q draws none;
#  4. run --log FILE.asc: python-can's ASCReader reads the frames of a candump log of the same
#     (deterministic, --afap) run: same times, ids and data.
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"

# ---- 1. a saturating output ----
rc=0
timeout 300 "$hil" run --bus vcan0 --afap --duration 2 --period-ms 10 --log "$tmp/s.log" \
  --fault "bias:tower_base_moment_fa_Nm,value=2e9,from=100,until=149" >"$tmp/s.sum" 2>"$tmp/s.err" || rc=$?
expect_eq "saturating run: exit" $rc 3
grep -q "^status: saturated" "$tmp/s.sum" && ok || bad "status: $(grep ^status "$tmp/s.sum")"
expect_eq "tx_saturated" "$(sumval "$tmp/s.sum" tx_saturated)" 50
expect_eq "saturated_signals" "$(sumval "$tmp/s.sum" saturated_signals)" 1
line=$(grep "^saturated: " "$tmp/s.sum" || true)
[[ $line == "saturated: TwrBaseMom.TwrBaseMom_FA tower_base_moment_fa_Nm frames 50 first_t_s 1.010000 "* ]] \
  && ok || bad "saturated line: [$line]"
[[ $line == *"range [-"*"] unit N.m" ]] && ok || bad "saturated line range/unit: [$line]"
expect_eq "warnings" "$(grep -c "warning: TwrBaseMom.TwrBaseMom_FA (tower_base_moment_fa_Nm) saturated at t = 1.010 s" "$tmp/s.err")" 1
expect_eq "warning lines in all" "$(grep -c "saturated at" "$tmp/s.err")" 1
# on the bus: the 50 clamped frames hold the range's end (the DBC's max, below the raw field's
# 0x7FFF); EmuStatus (0x300) has bit 8 set after step 100
n=$(awk '$3 ~ /^201#/' "$tmp/s.log" | "$hil" dbc decode --csv can/owt.dbc 2>/dev/null |
    awk -F, -v max="$(sed -n 's/.*range \[[^|]*|\([^]]*\)\].*/\1/p' <<<"$line")" \
      '$5 == "TwrBaseMom_FA" && $6 + 0 == max + 0 { n++ } END { print n + 0 }')
expect_eq "frames at the range's end" "$n" 50
bit=$(awk '$3 ~ /^300#/' "$tmp/s.log" | "$hil" dbc decode --csv can/owt.dbc 2>/dev/null |
      awk -F, '$5 == "EmuStatus_Faults" && int($6 / 256) % 2 == 1 { n++ } END { print n + 0 }')
[[ $bit -ge 1 ]] && ok || bad "no EmuStatus_Faults frame with bit 8 ($bit)"

# ---- 2. the issue's case: nothing saturates ----
rc=0
timeout 600 "$hil" run --bus vcan0 --afap --config config/paper/paper.yaml --bus-config config/bus.yaml \
  --period-ms 10 --set wind.hub_speed_mps=11 --set simulation.schedule_wind_mps=11 \
  --set soil.damping_ratio=0.008 --duration 60 >"$tmp/p.sum" 2>"$tmp/p.err" || rc=$?
expect_eq "paper 11 m/s: exit" $rc 0
expect_eq "paper 11 m/s: status" "$(sumval "$tmp/p.sum" status)" ok
expect_eq "paper 11 m/s: tx_saturated" "$(sumval "$tmp/p.sum" tx_saturated)" 0
grep -q "saturated at" "$tmp/p.err" && bad "paper 11 m/s warned: $(cat "$tmp/p.err")" || ok
grep -q $'\r' "$tmp/p.err" && bad "status line written to a file" || ok

# ---- 3. the status line: on a terminal (a pty) once a second, not with -q ----
onpty() { # onpty OUT ARGS...: owt-hil with stdout and stderr on a pseudo-terminal
  "$PY" -c '
import os, pty, sys
pid, fd = pty.fork()
if pid == 0:
    os.execv(sys.argv[2], sys.argv[2:])
out = b""
while True:
    try:
        b = os.read(fd, 65536)
    except OSError:
        break
    if not b:
        break
    out += b
open(sys.argv[1], "wb").write(out)
sys.exit(os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1]))' "$@"
}
args=(run --bus vcan0 --afap --config config/paper/paper.yaml --bus-config config/bus.yaml --period-ms 10
      --set wind.hub_speed_mps=11 --set simulation.schedule_wind_mps=11 --duration 40)
rc=0; onpty "$tmp/tty" "$hil" "${args[@]}" || rc=$?
expect_eq "pty run: exit" $rc 0
n=$(grep -ao $'\r\e\[Kt [0-9.]* s | x[0-9.]* real time | rx [0-9]* tx [0-9]* rejected [0-9]* | saturated 0 | watchdog' "$tmp/tty" | wc -l)
[[ $n -ge 1 ]] && ok || bad "no status line on the pty: $(tr '\r' '\n' <"$tmp/tty" | tail -n 5)"
grep -aq "SAFE STATE" "$tmp/tty" && ok || bad "status line: no SAFE STATE without a controller"
rc=0; onpty "$tmp/ttyq" "$hil" "${args[@]}" -q || rc=$?
expect_eq "pty run -q: exit" $rc 0
grep -aq $'\r\e\[K' "$tmp/ttyq" && bad "-q: a status line was drawn" || ok
echo "status lines seen on the pty: $n"

# ---- 4. run --log FILE.asc: python-can reads the same frames as the candump log of a twin run ----
for ext in log asc; do
  "$hil" run --bus vcan0 --afap --duration 0.5 -q --log "$tmp/twin.$ext" >/dev/null 2>&1 || bad "twin run ($ext)"
done
"$PY" -c '
import sys, can
a = [(round(m.timestamp, 6), m.arbitration_id, bytes(m.data)) for m in can.ASCReader(sys.argv[1], relative_timestamp=False)]
b = []
for line in open(sys.argv[2]):
    if line.startswith("("):
        t, _, fr = line.split()[:3]
        fid, data = fr.split("#")
        b.append((round(float(t.strip("()")), 6), int(fid, 16), bytes.fromhex(data)))
sys.exit(0 if a == b and len(a) > 100 else 1)' "$tmp/twin.asc" "$tmp/twin.log" && ok ||
  bad "run --log .asc: python-can differs from the candump log ($(wc -l <"$tmp/twin.log") lines)"
finish
