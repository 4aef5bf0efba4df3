#!/bin/bash
# signal_part.sh HIL: SIGINT/SIGTERM of `owt-hil sim` and `owt-hil wind` leave no .part file
# (issue 17). sim: the rows so far are committed as timeseries.csv (no summary.json), exit
# 128 + signo; wind: the partial field is removed, --out is not created, exit 128 + signo.
# The signal is sent once the temporary exists (polled, no fixed delay).
set -uo pipefail
hil=$1
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
fail=0
bad() { echo "FAIL: $*" >&2; fail=1; }
wait_for() { # wait_for FILE PID: until FILE exists (or the process ended)
  for _ in $(seq 3000); do [[ -e $1 ]] && return 0; kill -0 "$2" 2>/dev/null || return 1; sleep 0.01; done
  return 1
}
for sig in INT TERM; do
  want=$((128 + $(kill -l $sig)))
  "$hil" sim --duration 90000 --out "$t/sim$sig" 2>"$t/sim$sig.err" >/dev/null &
  pid=$!
  if wait_for "$t/sim$sig/timeseries.csv.part" $pid; then
    sleep 0.2 # some rows written (not needed for the assertion)
    kill -$sig $pid
  else
    bad "sim: no timeseries.csv.part appeared"
  fi
  wait $pid
  rc=$?
  [[ $rc == "$want" ]] || bad "sim SIG$sig: exit $rc, want $want"
  ls "$t/sim$sig" | grep -q '\.part' && bad "sim SIG$sig: a .part file is left: $(ls "$t/sim$sig")"
  rows=$(($(wc -l <"$t/sim$sig/timeseries.csv" 2>/dev/null || echo 0) - 1))
  [[ $rows -ge 1 ]] || bad "sim SIG$sig: timeseries.csv has $rows rows"
  [[ -e $t/sim$sig/summary.json ]] && bad "sim SIG$sig: summary.json written"
  grep -q "stopped by signal" "$t/sim$sig.err" || bad "sim SIG$sig: no message"
  echo "sim SIG$sig: exit $rc, $rows rows kept, no .part"

  "$hil" wind --speed 12 --seed 1 --duration 3600 --grid 31 --out "$t/w$sig.bts" 2>"$t/w$sig.err" >/dev/null &
  pid=$!
  if wait_for "$t/w$sig.bts.part" $pid; then
    kill -$sig $pid
  else
    bad "wind: no .part appeared (or it finished first)"
  fi
  wait $pid
  rc=$?
  [[ $rc == "$want" ]] || bad "wind SIG$sig: exit $rc, want $want"
  ls "$t" | grep -q "w$sig.bts" && bad "wind SIG$sig: left $(ls "$t" | grep "w$sig")"
  echo "wind SIG$sig: exit $rc, nothing left"
done
exit $fail
