#!/bin/bash
# vcan_canutils.sh BUILD_DIR: the project's SocketCAN backend against can-utils on real vcan
# (inside tools/vcan-run -n 2): frames we send are what candump sees (classic, extended, FD
# with BRS, remote), frames cansend writes are what we receive, and the error paths
# (missing interface, interface down, FD on a classic-MTU interface) give clear messages.
source "$(dirname "$0")/vcan_common.sh"
vcan_setup "$1"
probe=$b/tests/bus/owt_bus_probe
[[ -x $probe ]] || probe=$b/owt_bus_probe
# The FD flags digit after "##" carries CANFD_FDF (4) where the kernel (>= 6.x) and
# can-utils set it, and not on older ones: compare with that bit cleared.
fdf() { sed -E 's/##4/##0/; s/##5/##1/; s/##6/##2/; s/##7/##3/'; }

# 1. we send, candump receives
sent=(123#DEADBEEF 1ABCDEF0#0102030405060708 7FF#R 321##1112233445566778899AABBCC 0F0##0 555#)
candump -L -n ${#sent[@]} -T 20000 vcan0 >"$tmp/dump" &
dump=$!
wait_listeners vcan0 1
"$probe" send vcan0 --fd "${sent[@]}"
wait $dump || bad "candump exit $?"
cut -d' ' -f2- "$tmp/dump" | fdf >"$tmp/got"
printf 'vcan0 %s\n' "${sent[@]}" | fdf >"$tmp/want"
expect_file_eq "candump of our frames" "$tmp/got" "$tmp/want"

# 2. cansend sends, we receive (FD socket receives classic and FD frames)
"$probe" recv vcan0 4 --fd --ready "$tmp/ready" >"$tmp/rx" &
rx=$!
wait_listeners vcan0 1
cansend vcan0 100#11
cansend vcan0 12345678#AABBCCDD
cansend vcan0 200##3000102030405060708090A0B0C0D0E0F
cansend vcan0 7FF#R
wait $rx || bad "probe recv exit $?"
# "##3": flags BRS|ESI, then the data
printf '%s\n' 100#11 12345678#AABBCCDD 200##3000102030405060708090A0B0C0D0E0F 7FF#R | fdf >"$tmp/want2"
fdf <"$tmp/rx" >"$tmp/rx.n"
expect_file_eq "frames from cansend" "$tmp/rx.n" "$tmp/want2"

# 3. a classic socket reads FD frames too (so that the emulator counts a foreign FD frame
#    instead of the kernel hiding it, docs/bus.md 4.3), and refuses to send one
"$probe" recv vcan1 2 --ready "$tmp/ready1" >"$tmp/rx1" &
rx=$!
wait_listeners vcan1 1
cansend vcan1 300##1AA
cansend vcan1 301#BB
wait $rx || bad "probe recv vcan1 exit $?"
expect_eq "classic socket" "$(cat "$tmp/rx1" | tr '\n' ' ')" "300##5AA 301#BB "
if "$probe" send vcan1 300##1AA 2>"$tmp/err"; then bad "FD send on classic socket succeeded"; else ok; fi

# 4. issue 19: the undefined CAN FD flag bit 0x8 is kept bit for bit, as cansend keeps it:
#    owt-hil replay sends 1F334455##F as flags 0x0F (candump -L prints ##F), and a frame
#    cansend writes with ##F is received with the bit
printf '(1.000000) vcan0 1F334455##F0011\n(1.000100) vcan0 123##8AA\n' >"$tmp/fdf.log"
candump -L -n 3 -T 20000 vcan0 >"$tmp/fdfdump" &
dump=$!
wait_listeners vcan0 1
"$hil" replay "$tmp/fdf.log" --bus vcan0 --speed 0 2>"$tmp/fdf.err" || bad "replay: $(cat "$tmp/fdf.err")"
cansend vcan0 321##F11
wait $dump || bad "candump exit $?"
expect_eq "candump of replayed FD flags" "$(cut -d' ' -f3 "$tmp/fdfdump" | tr '\n' ' ')" \
  "1F334455##F0011 123##CAA 321##F11 "
"$probe" recv vcan0 1 --fd --ready "$tmp/ready3" >"$tmp/rx3" &
rx=$!
wait_listeners vcan0 1
cansend vcan0 322##F22
wait $rx || bad "probe recv exit $?"
expect_eq "FD flag 0x8 received" "$(cat "$tmp/rx3")" "322##F22"

# 5. issue 19: dbc encode -> cansend -> candump -L -> dbc decode gives the values back
#    (a classic message of can/owt.dbc and a CAN FD one of can/owt_fd.dbc)
enc1=$("$hil" dbc encode "$src/can/owt.dbc" PitchCmd PitchCmd_Mode=Individual PitchCmd_B1=21.92 \
  PitchCmd_B2=10 PitchCmd_B3=-1 PitchCmd_Counter=3) || bad "encode PitchCmd"
enc2=$("$hil" dbc encode "$src/can/owt_fd.dbc" CtlCmd PitchCmd_B1=12.5 DamperCmd_Force_FA=-15000 \
  GenTorqueCmd_Torque=21000000 CtlCmd_Counter=9) || bad "encode CtlCmd"
candump -L -n 2 -T 20000 vcan0 >"$tmp/encdump" &
dump=$!
wait_listeners vcan0 1
cansend vcan0 "$enc1"
cansend vcan0 "$enc2"
wait $dump || bad "candump exit $?"
# (both are id 0x100: each matrix decodes its own frame, the first and the second line)
head -n 1 "$tmp/encdump" | "$hil" dbc decode "$src/can/owt.dbc" - --csv >"$tmp/dec1.csv" 2>"$tmp/dec.err" || bad "decode: $(cat "$tmp/dec.err")"
tail -n 1 "$tmp/encdump" | "$hil" dbc decode "$src/can/owt_fd.dbc" - --csv >"$tmp/dec2.csv" 2>"$tmp/dec.err" || bad "decode FD: $(cat "$tmp/dec.err")"
val() { awk -F, -v s="$2" '$5 == s {print $6}' "$1"; }
expect_eq "round trip PitchCmd" "$(val "$tmp/dec1.csv" PitchCmd_Mode) $(val "$tmp/dec1.csv" PitchCmd_B1) $(val "$tmp/dec1.csv" PitchCmd_B2) $(val "$tmp/dec1.csv" PitchCmd_B3) $(val "$tmp/dec1.csv" PitchCmd_Counter)" \
  "1 21.92 10 -1 3"
expect_eq "round trip CtlCmd (FD)" "$(val "$tmp/dec2.csv" PitchCmd_B1) $(val "$tmp/dec2.csv" DamperCmd_Force_FA) $(val "$tmp/dec2.csv" GenTorqueCmd_Torque) $(val "$tmp/dec2.csv" CtlCmd_Counter)" \
  "12.5 -15000 21000000 9"

# 6. error paths name the cause
if "$probe" open vcan9 2>"$tmp/err"; then bad "open of a missing interface succeeded"; else ok; fi
grep -q "no CAN interface 'vcan9'" "$tmp/err" && ok || bad "missing iface message: $(cat "$tmp/err")"
ip link set vcan1 down
if "$probe" open vcan1 2>"$tmp/err"; then bad "open of a down interface succeeded"; else ok; fi
grep -q "is down" "$tmp/err" && ok || bad "down message: $(cat "$tmp/err")"
ip link set vcan1 mtu 16
ip link set vcan1 up
ip -d link show vcan1 | grep -q "mtu 16" && ok || bad "vcan1 MTU not 16"
if "$probe" open vcan1 --fd 2>"$tmp/err"; then bad "FD open on MTU 16 succeeded"; else ok; fi
grep -q "not CAN FD capable" "$tmp/err" && ok || bad "FD message: $(cat "$tmp/err")"
"$probe" open vcan1 2>/dev/null && ok || bad "classic open on MTU 16 failed"
ip link set vcan1 down
ip link set vcan1 mtu 72
ip link set vcan1 up

# 7. the SocketCAN paths under valgrind (ASan cannot run in the guest; valgrind can)
if command -v valgrind >/dev/null; then
  vg=(valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite)
  "${vg[@]}" "$probe" recv vcan0 2 --fd --timeout-ms 120000 >"$tmp/vgrx" 2>"$tmp/vgrx.err" &
  rx=$!
  wait_listeners vcan0 1
  "${vg[@]}" "$probe" send vcan0 --fd 123#11 456##1AABBCCDDEEFF001122334455 2>"$tmp/vgtx.err" && ok ||
    bad "valgrind send: $(cat "$tmp/vgtx.err")"
  wait $rx && ok || bad "valgrind recv: $(cat "$tmp/vgrx.err")"
  expect_eq "frames under valgrind" "$(fdf <"$tmp/vgrx" | tr '\n' ' ')" "123#11 456##1AABBCCDDEEFF001122334455 "
else
  bad "valgrind missing (apt-get install valgrind)"
fi
finish
