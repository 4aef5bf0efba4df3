#!/bin/sh
# test_cmd.sh: `owt-hil modal` and `owt-hil sim` end to end. $1 = owt-hil, run in the source
# tree (default config path config/default.yaml relative to the cwd).
set -eu
BIN=$1
cd "$OWT_SOURCE_DIR"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# modal: first fore-aft mode fixed base (mudline) and with SPI, JSON parsed by python3
"$BIN" modal --fixed-base --set simulation.rotor_speed_rpm=0 --json > "$T/fixed.json"
"$BIN" modal --set simulation.rotor_speed_rpm=0 --json > "$T/spi.json"
python3 - "$T/fixed.json" "$T/spi.json" <<'PY'
import json, sys
f = {m["name"]: m for m in json.load(open(sys.argv[1]))["modes"]}
s = {m["name"]: m for m in json.load(open(sys.argv[2]))["modes"]}
ff, fs = f["tower_fa_1"]["freq_Hz"], s["tower_fa_1"]["freq_Hz"]
print("modal tower_fa_1: fixed %.4f Hz, SPI %.4f Hz" % (ff, fs))
# the rigid RNA on the tower top: OpenFAST 0.1555 Hz within 2 % (was the point-mass
# Rayleigh estimate 0.1642, asserted above the FE 0.1565 Hz); SPI softer
assert abs(ff / 0.1555 - 1) < 0.02, ff
assert 0.10 < fs < ff, fs
PY
# sim: 60 s, files written, summary consistent with the time series
"$BIN" sim --duration 60 --out "$T/run" --set simulation.hub_force.kind=step \
    --set simulation.hub_force.t_step_s=1 --set simulation.use_waves=false --fixed-base
test -s "$T/run/timeseries.csv"
test -s "$T/run/summary.json"
python3 - "$T/run" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/timeseries.csv")))
s = json.load(open(d + "/summary.json"))
x = [float(r["nacelle_disp_fa_m"]) for r in rows]
assert len(rows) == 6001, len(rows)
assert abs(max(abs(v) for v in x) - s["nacelle_disp_fa_m"]["peak_abs"]) < 1e-6
# a step load rings at the first fore-aft frequency (fixed base ~0.156 Hz; 60 s record:
# bin width 1/60 Hz, interpolated peak within half a bin)
df = s["nacelle_disp_fa_dominant_freq_Hz"]
print("sim step response: peak %.3f m, DF %.4f Hz" % (s["nacelle_disp_fa_m"]["peak_abs"], df))
assert abs(df - 0.156) < 0.5 / 60, df
PY
# bad configuration: file:line: reason, exit status 2, no output directory content
printf 'turbine: !include %s/config/turbine.yaml\nsimulation:\n  dt_s: -1\n' "$OWT_SOURCE_DIR" > "$T/bad.yaml"
set +e
"$BIN" sim --config "$T/bad.yaml" --out "$T/bad" 2> "$T/err"
rc=$?
set -e
cat "$T/err"
test "$rc" -eq 2
grep -q 'bad\.yaml:3' "$T/err"
test ! -e "$T/bad/timeseries.csv"
echo "test_cmd: ok"
