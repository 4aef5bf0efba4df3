# vcan_common.sh: helpers for the vcan test scripts (sourced). Inside tools/vcan-run.
set -euo pipefail
fail=0
pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*" >&2; fail=$((fail + 1)); }
expect_eq() { # expect_eq WHAT GOT WANT
  if [[ "$2" == "$3" ]]; then ok; else bad "$1: got [$2] want [$3]"; fi
}
expect_file_eq() { # expect_file_eq WHAT GOT_FILE WANT_FILE
  if diff -u "$3" "$2" >&2; then ok; else bad "$1 differs"; fi
}
# Wait (no fixed sleep: guest timing is unpredictable) until N raw sockets listen on IFACE.
wait_listeners() { # wait_listeners IFACE N
  local i
  for ((i = 0; i < 6000; i++)); do
    [[ $(grep -c " $1 " /proc/net/can/rcvlist_all 2>/dev/null || true) -ge $2 ]] && return 0
    sleep 0.01
  done
  bad "no $2 listener(s) on $1"; return 1
}
finish() {
  echo "$pass passed, $fail failed"
  [[ $fail == 0 ]]
}
