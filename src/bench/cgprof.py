#!/usr/bin/env python3
"""cgprof.py: where a simulator step's instructions go, from a callgrind output file.

    cgprof.py CALLGRIND_OUT STEPS SRC_ROOT [BUILT_ROOT]

SRC_ROOT holds the src/ the binary was built from (tools/bench keeps a copy); BUILT_ROOT is
the root named in the debug information (default SRC_ROOT).

The run must have been made with --toggle-collect=bench_timed_step (owt-bench-step's timed
steps, after its warm-up), so that every counted instruction belongs to a timed step. Costs are read from the file itself (no callgrind_annotate):

* self cost per source line, with inlined code (fi=/fe=) kept on its own file and line, so
  a static function the compiler inlined (chol_solve into owt_model_rhs, ...) still gets its
  own cost: each line of src/ is attributed to the C function whose body contains it (a
  scan of the source for top-level definitions);
* SIMD intrinsics inlined from the compiler's headers (emmintrin.h, immintrin.h: their
  fi= is the header) go to the source line executed last before them in the same function
  (the line they were inlined into, as a rule), so to that line's file and function;
* inclusive cost per function name (self + calls), for the entry points of each part.

Prints the parts of a step (instructions per step and share), then the top functions by
self cost. Part names and the functions they sum are in PARTS below; a function that does
not exist (renamed, inlined away) shows as "-" rather than being guessed."""
import collections
import os
import re
import sys


INTRIN = re.compile(r"intrin\.h$")  # emmintrin.h, immintrin.h, avxintrin.h, ...
CLONE = re.compile(r"(\.(?:part|isra|constprop|cold|lto_priv)\.\d+)+$")


def clean(kind, text):
    """A function's name without GCC's clone suffixes (aero_loads_core.part.0)."""
    return CLONE.sub("", text) if kind == "fn" else text


def parse(path):
    self_line = collections.Counter()   # (file, line) -> Ir, self only
    self_fn = collections.Counter()     # function -> Ir, self only (by the fn= record)
    incl_fn = collections.Counter()     # function -> Ir, self + callees (non-recursive sum)
    edge = collections.Counter()        # (caller, callee) -> inclusive Ir of those calls
    cfn = None
    names = {"fl": {}, "fn": {}, "ob": {}}
    fl = fi = fn = None
    pending_call = False
    last_src = None
    last_line = 0
    total = 0

    def name(kind, text):
        m = re.match(r"\((\d+)\)(?: (.*))?$", text)
        if not m:
            return clean(kind, text)
        key = m.group(1)
        table = names["fn" if kind == "fn" else ("ob" if kind == "ob" else "fl")]
        if m.group(2) is not None:
            table[key] = clean(kind, m.group(2))
        return table.get(key, "?")

    with open(path) as f:
        for raw in f:
            line = raw.rstrip("\n")
            if not line:
                continue
            c = line[0]
            if c.isdigit() or c in "+-*":
                parts = line.split()
                pos = parts[0]
                if pos == "*":
                    ln = last_line
                elif pos[0] in "+-":
                    ln = last_line + int(pos)
                else:
                    ln = int(pos)
                last_line = ln
                cost = int(parts[1]) if len(parts) > 1 else 0
                if pending_call:
                    incl_fn[fn] += cost
                    edge[(fn, cfn)] += cost
                    pending_call = False
                elif fi and INTRIN.search(fi):
                    # an SIMD intrinsic inlined from the compiler's header: the source line
                    # last executed before it in this function (the line it was inlined
                    # into), or the function itself when there is none
                    self_line[last_src if last_src else (fl, "fn:" + fn)] += cost
                    self_fn[fn] += cost
                    incl_fn[fn] += cost
                    total += cost
                else:
                    self_line[(fi or fl, ln)] += cost
                    last_src = (fi or fl, ln)
                    self_fn[fn] += cost
                    incl_fn[fn] += cost
                    total += cost
                continue
            key, _, val = line.partition("=")
            if key == "fl":
                fl = name("fl", val)
                fi = None
            elif key in ("fi", "fe"):
                fi = name("fl", val)
            elif key == "fn":
                fn = name("fn", val)
                fi = None
                last_src = None
            elif key in ("cfi", "cfl"):
                name("fl", val)
            elif key == "cfn":
                cfn = name("fn", val)
            elif key in ("ob", "cob"):
                name("ob", val)
            elif key == "calls":
                pending_call = True
    return self_line, self_fn, incl_fn, edge, total


ATTR = re.compile(r"__attribute__\(\(.*?\)\)")
DEF = re.compile(r"^(?:__attribute__\(\(.*?\)\)\s+)?(?:static\s+)?(?:inline\s+)?(?:const\s+)?[A-Za-z_][\w\s\*]*?\b([A-Za-z_]\w*)\s*\(")


def function_ranges(src_root):
    """{path: [(first_line, last_line, name)]} for every .c file under src/."""
    ranges = {}
    for dirpath, _, files in os.walk(os.path.join(src_root, "src")):
        for fname in files:
            if not fname.endswith(".c"):
                continue
            path = os.path.join(dirpath, fname)
            out = []
            cur = None
            head = ""  # a definition's head split over lines (attributes, return type)
            with open(path, errors="replace") as f:
                for i, text in enumerate(f, 1):
                    if cur is None:
                        line = (head + " " + text.strip()) if head else text
                        m = DEF.match(line)
                        if m and not text.rstrip().endswith(";") and m.group(1) not in ("if", "for", "while", "switch", "return"):
                            cur = (i, m.group(1))
                            head = ""
                        elif re.match(r"[A-Za-z_]", text) and "(" not in ATTR.sub("", text) and not text.rstrip().endswith(";"):
                            head = line.strip()  # attributes and a return type, the name next
                        else:
                            head = ""
                    elif text.startswith("}"):
                        out.append((cur[0], i, cur[1]))
                        cur = None
            ranges[os.path.realpath(path)] = out
    return ranges


def by_source_file(self_line, built_root):
    """Self cost per source file of src/ ("src/aero/bem.c"), inlined copies included."""
    cost = collections.Counter()
    built_src = os.path.join(os.path.realpath(built_root), "src") + os.sep
    for (path, _), ir in self_line.items():
        rp = os.path.realpath(path) if path and path.startswith("/") else path or ""
        if rp.startswith(built_src):
            cost["src/" + rp[len(built_src):]] += ir
        elif "src/" in rp:
            cost[rp[rp.rindex("src/"):]] += ir
    return cost


def by_source_function(self_line, src_root, built_root):
    ranges = function_ranges(src_root)
    cost = collections.Counter()
    built_src = os.path.join(os.path.realpath(built_root), "src") + os.sep
    copy_src = os.path.join(os.path.realpath(src_root), "src") + os.sep
    for (path, ln), ir in self_line.items():
        rp = os.path.realpath(path) if path and path.startswith("/") else None
        if rp and rp.startswith(built_src):
            rp = copy_src + rp[len(built_src):]
        if isinstance(ln, str):  # an intrinsic's cost, filed under its function's name
            cost[ln[3:]] += ir
        elif rp in ranges:
            for a, b, nm in ranges[rp]:
                if a <= ln <= b:
                    cost[nm] += ir
                    break
            else:
                cost[os.path.basename(path) + ":?"] += ir
    return cost


# Parts of a step: (label, [(kind, name)]) with kind "incl" (inclusive cost of a function)
# or "src" (self cost of the source lines of a C function, inlined copies included), "file"
# (self cost of every line of a source file: robust to functions renamed or split), "neg"
# (subtract an inclusive cost), "max" (the largest inclusive cost among alternatives: names
# that changed between versions, or a caller and its callee).
PARTS = [
    ("whole step (bench_timed_step: owt_sim_step)", [("max", "bench_timed_step"), ("max", "owt_sim_step")]),
    ("BEM rotor, the step's call (owt_model_update_aero)", [("incl", "owt_model_update_aero")]),
    ("  of which element solves (aero_solve_element: root find, loads, hold)", [("incl", "aero_solve_element")]),
    ("    of which airfoil polar lookup (polar_*: own lines)", [("src", "polar_eval3"), ("src", "polar_segment"), ("src", "aero_polar_eval"), ("src", "polar_eval"), ("src", "polar_lookup")]),
    ("  of which wind field sampling (owt_wind_sample, _n)", [("incl", "owt_wind_sample"), ("incl", "owt_wind_sample_n")]),
    ("  of which inflow, held elements, torsion (src/aero/bem.c: own lines)", [("file", "src/aero/bem.c")]),
    ("structure RHS, every call (owt_model_rhs)", [("incl", "owt_model_rhs")]),
    ("  of which blade/rotor tables and kinematics (model_tab.c, model_kin.c)", [("file", "src/struct/model_tab.c"), ("file", "src/struct/model_kin.c")]),
    ("  of which Morison waves (src/struct/wave.c)", [("file", "src/struct/wave.c")]),
    ("  of which soil p-y springs (src/struct/soil.c)", [("file", "src/struct/soil.c")]),
    ("  of which linear solve (rhs_solve, chol_*, schur_*: own lines)", [("src", "rhs_solve"), ("src", "chol_factor"), ("src", "chol_solve"), ("src", "schur_factor"), ("src", "schur_solve")]),
    ("outputs at the step's end (owt_model_output)", [("incl", "owt_model_output")]),
    ("  of which an RHS evaluation (owt_model_rhs from owt_model_output)", [("incl", "output->rhs")]),
    ("integrator overhead (owt_integ_advance - the RHS callback rhs_cb)", [("incl", "owt_integ_advance"), ("neg", "rhs_cb")]),
    ("pitch actuators (owt_pitch_step)", [("incl", "owt_pitch_step")]),
]


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    path, steps, src_root = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    built_root = sys.argv[4] if len(sys.argv) == 5 else src_root
    self_line, self_fn, incl_fn, edge, total = parse(path)
    # the outputs' own right-hand side: what owt_model_output spends in calls to the RHS
    for callee in ("owt_model_rhs", "assemble"):
        if ("owt_model_output", callee) in edge:
            incl_fn["output->rhs"] += edge[("owt_model_output", callee)]
    src = by_source_function(self_line, src_root, built_root)
    files = by_source_file(self_line, built_root)
    whole = incl_fn.get("bench_timed_step", incl_fn.get("owt_sim_step", total)) or 1
    print(f"instructions per step: {whole / steps:,.0f} (callgrind, {steps} steps after the warm-up, collection on inside bench_timed_step only)")
    print(f"{'part':66s} {'Ir/step':>12s} {'share':>7s}")
    for label, items in PARTS:
        v, found, vmax = 0, False, None
        for kind, nm in items:
            table = src if kind == "src" else files if kind == "file" else incl_fn
            if nm in table:
                found = found or kind != "neg"
                if kind == "max":
                    vmax = table[nm] if vmax is None else max(vmax, table[nm])
                else:
                    v += -table[nm] if kind == "neg" else table[nm]
        if vmax is not None:
            v += vmax
        if found:
            print(f"{label:66s} {v / steps:12,.0f} {100.0 * v / whole:6.1f}%")
        else:
            print(f"{label:66s} {'-':>12s} {'-':>7s}")
    print()
    print("top functions by self cost (source functions with their inlined copies; libraries by symbol)")
    merged = collections.Counter()
    for nm, ir in self_fn.items():
        merged[nm] += ir
    # replace the project's functions by their line-attributed costs
    proj = set(src)
    for nm in list(merged):
        if nm in proj:
            del merged[nm]
    for nm, ir in src.items():
        merged[nm] += ir
    shown = 0
    for nm, ir in merged.most_common():
        if ir <= 0:
            continue
        print(f"  {nm:58s} {ir / steps:12,.0f} {100.0 * ir / whole:6.1f}%")
        shown += 1
        if shown == 20:
            break


if __name__ == "__main__":
    main()
