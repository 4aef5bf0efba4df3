#!/bin/sh
# test_plot_spectra.sh OWT_HIL: tools/plot-spectra renders two cases into a PNG (signature and
# a plausible size: an empty 1200x900 canvas compresses to a few kB, two panels with curves
# and text are tens of kB), and rejects a missing column.
set -eu
bin=$1
root=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$dir" <<'PY'
import math, sys
for name, f0 in (("a", 0.16), ("b", 0.2)):
    with open("%s/%s.csv" % (sys.argv[1], name), "w") as f:
        f.write("time_s,x_m\n")
        for j in range(2000):
            t = j * 0.1
            f.write("%.1f,%.9g\n" % (t, math.sin(2 * math.pi * f0 * t)))
PY
OWT_HIL=$bin "$root/tools/plot-spectra" -c x_m -o "$dir/p.png" --f-max 0.5 \
  "$dir/a.csv=case A" "$dir/b.csv" > /dev/null
sig=$(head -c 4 "$dir/p.png" | od -An -c | tr -d ' ')
[ "$sig" = "211PNG" ] || { echo "not a PNG: $sig"; exit 1; }
size=$(wc -c < "$dir/p.png")
[ "$size" -gt 20000 ] || { echo "PNG only $size bytes"; exit 1; }
if OWT_HIL=$bin "$root/tools/plot-spectra" -c nope -o "$dir/q.png" "$dir/a.csv" 2>/dev/null; then
  echo "missing column accepted"; exit 1
fi
echo "plot-spectra ok ($size bytes)"
