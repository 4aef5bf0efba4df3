#!/bin/bash
# test_reproduce_quick.sh OWT_HIL: tools/reproduce-paper --quick end to end, then checks that
# can fail: every case ran the full record (last time = 60 s to half a step), the fixed-base
# cases have q9..q12 identically 0 and the SPI cases do not, the case table has one finite
# row per case with DF inside (0, 0.5] Hz (the Nyquist-free band of the FAS plots), every
# figure is a PNG with curves (> 20 kB: an empty 1200x900 canvas is a few kB), every claim has
# one of the three verdicts, a second invocation re-uses the runs, and a forced re-run of one
# case is bit-identical (same seeds, docs/design.md: determinism).
set -euo pipefail
bin=$1
root=${OWT_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$root/tools/reproduce-paper" --quick --owt-hil "$bin" --out "$dir/a" 2> "$dir/log1" ||
  { cat "$dir/log1"; echo "reproduce-paper --quick failed"; exit 1; }
python3 - "$dir/a" "$root" <<'PY'
import csv, json, math, os, sys
out, root = sys.argv[1], sys.argv[2]
fail = []
res = json.load(open(os.path.join(out, "results.json")))
cases = [l for l in open(os.path.join(root, "config/paper/cases.csv"))
         if l.strip() and not l.startswith("#")][1:]
names = [l.split(",")[0].strip() for l in cases]
if sorted(res["cases"]) != sorted(names):
    fail.append("cases in results.json %s != table %s" % (sorted(res["cases"]), names))
dur = res["duration_s"]
for n in names:
    ts = os.path.join(out, "cases", n, "timeseries.csv")
    with open(ts) as f:
        head = f.readline().strip().split(",")
        last = prev = None
        for line in f:
            prev, last = last, line
    t_end, t_prev = float(last.split(",")[0]), float(prev.split(",")[0])
    if abs(t_end - dur) > 0.5 * (t_end - t_prev):
        fail.append("%s: record ends at %g s, not %g s" % (n, t_end, dur))
    r = res["cases"][n]
    pile = r.get("pile_max_abs")
    if not pile:
        fail.append("%s: no q9..q12 columns" % n)
    elif r["fixed_base"] and any(v != 0.0 for v in pile.values()):
        fail.append("%s: fixed base but pile moves: %s" % (n, pile))
    elif not r["fixed_base"] and not all(v > 0.0 for v in pile.values()):
        fail.append("%s: SPI but pile still: %s" % (n, pile))
rows = list(csv.DictReader(open(os.path.join(out, "cases.csv"))))
if [r["case"] for r in rows] != names:
    fail.append("cases.csv rows %s" % [r["case"] for r in rows])
for r in rows:
    for k, v in r.items():
        if k in ("case", "label", "base"):
            continue
        if not math.isfinite(float(v)):
            fail.append("%s: %s = %s" % (r["case"], k, v))
    for k in ("x_DF_Hz", "y_DF_Hz", "x_tower_DF_Hz"):
        if not 0.0 < float(r[k]) <= 0.5:
            fail.append("%s: %s = %s outside (0, 0.5]" % (r["case"], k, r[k]))
figs = [l.split(",")[0].strip() for l in open(os.path.join(root, "config/paper/figures.csv"))
        if l.strip() and not l.startswith("#")][1:]
if sorted(res["figures"]) != sorted(figs):
    fail.append("figures drawn %s, expected %s" % (res["figures"], figs))
for fg in figs:
    p = os.path.join(out, fg + ".png")
    b = open(p, "rb").read() if os.path.exists(p) else b""
    if b[:4] != b"\x89PNG" or len(b) < 20000:
        fail.append("%s: not a PNG with curves (%d bytes)" % (p, len(b)))
if len(res["claims"]) < 10:
    fail.append("only %d claims evaluated" % len(res["claims"]))
for c in res["claims"]:
    if c["verdict"] not in ("holds", "partly", "does not hold"):
        fail.append("claim %s: verdict %r" % (c["id"], c["verdict"]))
md = open(os.path.join(out, "claims.md")).read()
if md.count("\n| ") != len(res["claims"]) + 1:
    fail.append("claims.md rows do not match the claims")
for f in fail:
    print("FAIL:", f)
print("checked %d cases, %d figures, %d claims" % (len(names), len(figs), len(res["claims"])))
sys.exit(1 if fail else 0)
PY
# a second run re-uses every case (same commands; --reuse: another engineer may touch config/)
"$root/tools/reproduce-paper" --quick --reuse --owt-hil "$bin" --out "$dir/a" 2> "$dir/log2"
n=$(grep -c "(reused)" "$dir/log2" || true)
m=$(grep -c "^[^#]" "$root/config/paper/cases.csv")
[ "$n" -eq $((m - 1)) ] || { cat "$dir/log2"; echo "re-used $n of $((m - 1)) cases"; exit 1; }
# determinism: one case forced again elsewhere, byte-identical time series
"$root/tools/reproduce-paper" --quick --owt-hil "$bin" --out "$dir/b" --cases c25_spi --force 2> "$dir/log3" ||
  { cat "$dir/log3"; exit 1; }
cmp "$dir/a/cases/c25_spi/timeseries.csv" "$dir/b/cases/c25_spi/timeseries.csv" ||
  { echo "c25_spi not bit-identical between two runs"; exit 1; }
echo "reproduce-paper --quick ok"
