# shellcheck shell=bash
# vcan_common.sh: what the vcan test scripts share (sourced; inside tools/vcan-run, which
# passes the build folder as $1). Sourcing it sets -euo pipefail (a script that checks each
# exit status itself turns -e and pipefail off again) and defines:
#   vcan_setup BUILD_DIR  the guest preamble: b (the build folder), hil ($b/owt-hil), src (the
#                         source tree: $OWT_SOURCE_DIR, else two folders above the script),
#                         tmp (a temporary folder, removed at exit by the EXIT trap set here;
#                         a script with its own trap removes it there), PY (the system
#                         python3, whose Debian packages python-can and yaml the scripts use,
#                         else the first python3 in PATH); the working folder is then src
#   vcan_need IFACE       exit 77 (skipped) when the interface is missing
#   python_can            the first of /usr/bin/python3, python3 that imports python-can
#                         (printed; exit status 1 when none does)
#   sumval FILE KEY       the value of "KEY: value" in an owt-hil summary
#   same_logs A B TAG     every run log of folder A equals B's but for the header line naming
#                         the run (# procedure: ...), frame for frame
#   ok, bad MSG, expect_eq, expect_file_eq, wait_listeners, finish: the checks and the tally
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

vcan_setup() { # vcan_setup BUILD_DIR
  b=$1
  hil=$b/owt-hil
  src=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  PY=/usr/bin/python3
  [[ -x $PY ]] || PY=python3
  cd "$src"
}
vcan_need() { # vcan_need IFACE
  ip link show "$1" >/dev/null 2>&1 || { echo "SKIP: no $1"; exit 77; }
}
python_can() {
  local py
  for py in /usr/bin/python3 python3; do
    if "$py" -c "import can.interface" 2>/dev/null; then
      echo "$py"
      return 0
    fi
  done
  return 1
}
sumval() { sed -n "s/^$2: //p" "$1"; }
same_logs() { # same_logs DIR_A DIR_B TAG
  local n=0 f g
  for f in "$1"/*.log; do
    [[ -e $f ]] || continue
    n=$((n + 1))
    g="$2/$(basename "$f")"
    grep -v '^# procedure: ' "$f" >"$tmp/a.log"
    grep -v '^# procedure: ' "$g" >"$tmp/b.log" 2>/dev/null
    cmp -s "$tmp/a.log" "$tmp/b.log" || { bad "$3: $(basename "$f") differs"; diff "$tmp/a.log" "$tmp/b.log" | head -6; }
  done
  [[ $n -gt 0 ]] && echo "ok: $3: $n run logs identical, frame for frame" || bad "$3: no logs"
}
