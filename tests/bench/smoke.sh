#!/bin/bash
# smoke.sh BUILD_DIR host|vcan: run every benchmark program for a tiny count and check that
# it printed its result line with finite numbers (no timing is asserted: the figures come
# from tools/bench). "vcan" runs the SocketCAN programs (inside tools/vcan-run).
set -euo pipefail
build=$1 side=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
# the bench programs live in build/bench/: the project data (configuration includes) is
# found through OWT_DATA_ROOT (include/owt/paths.h)
export OWT_DATA_ROOT=${OWT_DATA_ROOT:-$src}
bin=$build/bench
case_cfg=$src/src/bench/full_25mps.yaml
dbc=$src/can/owt.dbc
map=$src/config/busmap.yaml
fail=0
# expect NAME KEY... < output: the "bench NAME" line exists and each KEY=value is a number.
expect() {
  local name=$1 out=$2; shift 2
  local line
  line=$(grep -m1 "^bench $name " <<<"$out") || { echo "FAIL: no 'bench $name' line"; echo "$out"; fail=1; return; }
  for k in "$@"; do
    if ! grep -Eq "(^| )$k=-?[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?( |$)" <<<"$line"; then
      echo "FAIL: '$k' missing or not a number in: $line"; fail=1
    fi
  done
  echo "ok: $line"
}
have() { [[ -x $bin/$1 ]]; }
if [[ $side == host ]]; then
  if have owt-bench-step; then
    out=$("$bin/owt-bench-step" -c "$case_cfg" --set turbine.damper.enabled=true -n 3 -w 1 --label smoke)
    expect step "$out" steps rtf step_median_us step_p99_us step_max_us maxrss_kB
    out=$("$bin/owt-bench-step" -c "$case_cfg" -n 0 --label smoke-init)
    expect step "$out" steps init_s
    out=$("$bin/owt-bench-step" -c "$case_cfg" --integrator arkode-dopri --fixed-base 1 -n 2 -w 0)
    expect step "$out" rtf step_max_us
  fi
  if have owt-bench-rt; then
    out=$("$bin/owt-bench-rt" --timer-only --no-mlock -n 20)
    expect rt "$out" late_median_us late_p99_us late_max_us overruns
    if [[ -f $map && -f $dbc ]]; then
      out=$("$bin/owt-bench-rt" -c "$case_cfg" --dbc "$dbc" --busmap "$map" --bus loop \
            --no-mlock --period-us 10000 -n 5 --label smoke)
      expect rt "$out" late_median_us late_max_us overruns tx_frames
    else
      echo "note: $map or $dbc missing: emulator loop not smoke-tested"
    fi
  fi
else
  out=$("$bin/owt-bench-pingpong" -i vcan0 -n 50 -w 5)
  expect pingpong "$out" rounds rt_per_s rtt_median_us rtt_max_us
  if have owt-bench-rt && [[ -f $map && -f $dbc ]]; then
    out=$("$bin/owt-bench-rt" -c "$case_cfg" --dbc "$dbc" --busmap "$map" --bus socketcan \
          --iface vcan0 --no-mlock --period-us 10000 -n 5 --label smoke)
    expect rt "$out" late_median_us late_max_us overruns tx_frames
  fi
fi
exit $fail
