#!/usr/bin/env python3
"""test_plot.py OWT_HIL SRC: issue 19's plots. `owt-hil analyze --plot DIR` writes a time-series,
a Welch PSD and a FAS PNG per chosen column (valid PNGs, listed in plots.json with their
labels); every label is plain text: plot.gp (and tools/plot-spectra's script) rendered on
gnuplot's dumb terminal in *enhanced* mode still shows the underscores of the column names,
which it would eat as subscripts without the scripts' `set termoption noenhanced`; the
Campbell plot's 1P/3P/6P lines differ in colour, dash pattern and label. Exit 77 (skip)
without gnuplot."""
import importlib.machinery
import importlib.util
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

OWT, SRC = sys.argv[1], sys.argv[2]
if shutil.which("gnuplot") is None:
    print("SKIP: gnuplot not installed (apt-get install gnuplot-nox)")
    sys.exit(77)
tmp = tempfile.mkdtemp()
bad = []


def check(ok, what):
    print("%-4s %s" % ("ok" if ok else "FAIL", what))
    if not ok:
        bad.append(what)


def png_size(path):
    """(width, height) of a well-formed PNG (signature, IHDR first, IEND last), else None."""
    with open(path, "rb") as f:
        b = f.read()
    if b[:8] != b"\x89PNG\r\n\x1a\n" or b[12:16] != b"IHDR" or b[-8:-4] != b"IEND":
        return None
    return struct.unpack(">II", b[16:24])


def dumb_render(gp_text, outdir):
    """gp_text with its terminal swapped for gnuplot's dumb terminal in enhanced mode (where
    'a_b' prints 'ab' unless the script turns enhanced text off), every output a .txt file.
    Returns the text of all outputs."""
    lines = []
    for line in gp_text.splitlines():
        if line.startswith("set terminal"):
            line = "set terminal dumb enhanced size 240,60"
        m = re.match(r"set output ['\"](.*)['\"]$", line)
        if m:
            line = "set output '%s'" % os.path.join(outdir, os.path.basename(m.group(1)) + ".txt")
        lines.append(line)
    p = subprocess.run(["gnuplot"], input="\n".join(lines) + "\n", capture_output=True, text=True,
                       cwd=outdir)
    if p.returncode:
        return "gnuplot failed: " + p.stderr
    return "".join(open(os.path.join(outdir, f)).read() for f in sorted(os.listdir(outdir))
                   if f.endswith(".txt"))


# 1. analyze --plot on a CSV whose column names have underscores
csvp = os.path.join(tmp, "ts.csv")
with open(csvp, "w") as f:
    f.write("t_s,nacelle_disp_fa_m,tower_base_moment_fa_Nm\n")
    for j in range(4000):
        t = j * 0.05
        f.write("%.2f,%.9g,%.9g\n" % (t, 0.3 * math.sin(2 * math.pi * 0.15 * t) + 0.01 * t,
                                      6e7 * math.sin(2 * math.pi * 0.15 * t + 0.3)))
pd = os.path.join(tmp, "plots")
p = subprocess.run([OWT, "analyze", csvp, "--column", "nacelle_disp_fa_m", "--column",
                    "tower_base_moment_fa_Nm", "--plot", pd], capture_output=True, text=True)
check(p.returncode == 0, "analyze --plot exit 0 (%s)" % p.stderr.strip()[-200:])
side = json.load(open(os.path.join(pd, "plots.json"))) if p.returncode == 0 else {"plots": []}
plots = side["plots"]
check(len(plots) == 6 and sorted({q["kind"] for q in plots}) == ["fas", "psd", "time"],
      "plots.json: time, psd and fas for 2 columns")
for q in plots:
    fp = os.path.join(pd, q["file"])
    size = png_size(fp) if os.path.exists(fp) else None
    check(size == (1000, 600) and os.path.getsize(fp) > 10000, "%s: a 1000x600 PNG with content" % q["file"])
    labels = [q["title"], q["xlabel"], q["ylabel"], q["legend"]]
    check(q["column"] in q["title"] and q["column"] in q["legend"] and
          not any(re.search(r"\$|\\|_\{|\^\{|@", s) for s in labels),
          "%s: labels name %s verbatim, no markup" % (q["file"], q["column"]))
check("0.02 Hz" in side.get("dominant_freq_rule", ""), "plots.json states the dominant-frequency rule")
fas = [q for q in plots if q["kind"] == "fas"]
check(all(abs(q["dominant_freq_Hz"] - 0.15) < 0.002 for q in fas), "FAS plots: DF 0.15 Hz")
gp = open(os.path.join(pd, "plot.gp")).read() if os.path.exists(os.path.join(pd, "plot.gp")) else ""
d1 = os.path.join(tmp, "dumb1")
os.mkdir(d1)
shutil.copy(os.path.join(pd, "time.csv"), d1)
shutil.copy(os.path.join(pd, "psd.csv"), d1)
shutil.copy(os.path.join(pd, "fas.csv"), d1)
text = dumb_render(gp, d1)
check("nacelle_disp_fa_m" in text and "tower_base_moment_fa_Nm" in text,
      "plot.gp renders the underscores as text: %r" % text[:0])
# the output directory rule: an existing non-empty DIR only with --force
p2 = subprocess.run([OWT, "analyze", csvp, "--plot", pd], capture_output=True, text=True)
check(p2.returncode == 2, "a non-empty --plot DIR without --force: exit 2")

# 2. tools/plot-spectra (its own gnuplot script, kept with --gp)
sp = os.path.join(tmp, "spec.png")
keep = os.path.join(tmp, "spec")
env = dict(os.environ, OWT_HIL=OWT)
p = subprocess.run([os.path.join(SRC, "tools", "plot-spectra"), "-c", "nacelle_disp_fa_m", "-o", sp,
                    "--keep", keep, csvp + "=case_one"], capture_output=True, text=True, env=env)
check(p.returncode == 0 and png_size(sp) is not None, "plot-spectra: a PNG (%s)" % p.stderr.strip()[-200:])
d2 = os.path.join(tmp, "dumb2")
os.mkdir(d2)
gpf = os.path.join(keep, "plot.gp")
text = dumb_render(open(gpf).read() if os.path.exists(gpf) else "", d2)
check("nacelle_disp_fa_m" in text and "case_one" in text,
      "plot-spectra renders underscores as text, not subscripts")

# 3. tools/campbell: 1P, 3P and 6P told apart
loader = importlib.machinery.SourceFileLoader("campbell", os.path.join(SRC, "tools", "campbell"))
spec = importlib.util.spec_from_loader("campbell", loader)
camp = importlib.util.module_from_spec(spec)
loader.exec_module(camp)
dat = os.path.join(tmp, "c.dat")
with open(dat, "w") as f:
    f.write("# tower_fa_1\n5 0.08 0.21 0.05\n10 0.11 0.22 0.06\n15 0.12 0.22 0.07\n\n\n")
script = camp.gnuplot_script(dat, os.path.join(tmp, "c.png"), ["tower_fa_1"], False)
harm = re.findall(r"using 1:\(\$2\*(\d)\) with lines (.*?) title '([^']*)'", script)
check(len(harm) == 3 and [h[0] for h in harm] == ["1", "3", "6"], "campbell: 1P, 3P, 6P lines")
styles = [re.search(r"dt (\d+)", h[1]) for h in harm]
colours = [re.search(r"lc rgb '([^']+)'", h[1]) for h in harm]
check(all(styles) and all(colours) and len({s.group(1) for s in styles}) == 3 and
      len({c.group(1) for c in colours}) == 3 and len({h[2] for h in harm}) == 3 and
      all(h[2].startswith(k + "P") for k, h in zip("136", harm)),
      "campbell: each harmonic its own dash pattern, colour and label")
p = subprocess.run(["gnuplot"], input=script, capture_output=True, text=True)
check(p.returncode == 0 and png_size(os.path.join(tmp, "c.png")) is not None, "campbell script renders")

shutil.rmtree(tmp, ignore_errors=True)
print("test_plot: %d failed" % len(bad))
sys.exit(1 if bad else 0)
