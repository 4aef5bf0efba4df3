#!/bin/bash
# rosco.sh BUILD_DIR: ROSCO 2.10.1, unchanged, with the IEA 22-MW DISCON.IN, closing the loop
# on the plant through `owt-hil sim --discon` (the in-process path, frame for frame the
# lock-step bus path: ctest ctl_vcan_discon, and ctl_vcan_rosco for ROSCO itself). ROSCO
# is built from OWT_ROSCO_DIR (tests/ctl/rosco_build.sh; skipped with the reason when unset).
# BEM rotor with the rotor-speed DOF, cases (docs/controllers.md):
#   25 m/s steady + the 4 m / 12 s regular wave (config/default.yaml), SPI and fixed base;
#   18 m/s IEC class A turbulence, SPI (600 s) and fixed base; 11 m/s class A turbulence, SPI.
# The 600 s of issue 16 for the 18 m/s SPI case, ROSCO_SHORT_S (default 120 s) for the
# others, to keep the set near 4 minutes on 2 cores. Statistics from t >= 30 s
# (tests/ctl/rosco_stats.py): no runaway (< 1.15 x 0.7394 rad/s) in every case; above
# rated mean rotor speed within 3 % of rated and mean electrical power within 5 % of 22 MW;
# pitch mean and std reported.
set -u
B=$1
SRC=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
lib=$(bash "$SRC/tests/ctl/rosco_build.sh" "$B")
rc=$?
[ $rc -eq 0 ] || exit $rc
IN=${OWT_ROSCO_DISCON_IN:-$OWT_ROSCO_DIR/iea22/IEA-22-280-RWT-Monopile/IEA-22-280-RWT_DISCON.IN}
[ -r "$IN" ] || { echo "SKIP: no DISCON.IN at $IN"; exit 77; }
SHORT=${ROSCO_SHORT_S:-120}
T=$(mktemp -d /tmp/owt_rosco.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
PLANT=(--config "$SRC/config/default.yaml" --set simulation.use_aero=true
       --set simulation.rotor_speed_dof=true)

# run NAME DURATION ABOVE_RATED SIM-ARGS...: in its own folder (ROSCO writes its .dbg files
# into the working directory)
run() {
  local name=$1 dur=$2 above=$3
  shift 3
  mkdir -p "$T/$name"
  # LoggingLevel 2 of the DISCON.IN writes ~130 MB of debug files per 100 s: into /dev/null
  # (ROSCO opens <root>.RO.dbg* with the default STATUS, following the links)
  ln -s /dev/null "$T/$name/owt.RO.dbg"
  ln -s /dev/null "$T/$name/owt.RO.dbg2"
  local t0=$SECONDS
  if (cd "$T/$name" && "$B/owt-hil" sim --duration "$dur" "${PLANT[@]}" "$@" --discon "$lib" \
        --discon-infile "$IN" --out "$T/$name/out" > rosco.out 2> sim.err); then
    python3 "$SRC/tests/ctl/rosco_stats.py" "$name (${dur} s, $((SECONDS - t0)) s wall)" \
      "$T/$name/out/timeseries.csv" 30 "$above" || fail=1
  else
    echo "FAIL: $name: owt-hil sim --discon ROSCO"; tail -n 5 "$T/$name/sim.err"; fail=1
  fi
}
steady() { echo --set wind.kind=steady --set wind.hub_speed_mps=$1 --set simulation.schedule_wind_mps=$1; }
turb() { echo --set wind.kind=turbulent --set wind.hub_speed_mps=$1 --set wind.turb_class=A \
              --set simulation.schedule_wind_mps=$1; }

run spi_25_steady_wave "$SHORT" 1 $(steady 25)
run fixed_25_steady_wave "$SHORT" 1 $(steady 25) --fixed-base
run spi_18_turb_A 600 1 $(turb 18)
run fixed_18_turb_A "$SHORT" 1 $(turb 18) --fixed-base
run spi_11_turb_A "$SHORT" 0 $(turb 11)
[ $fail -eq 0 ] && echo "rosco: all checks passed"
exit $fail
