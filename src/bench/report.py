#!/usr/bin/env python3
"""report.py RESULTS [PROFILE]: the table of tools/bench from its raw result lines.

RESULTS holds lines "bench KIND key=value ..." (from the owt-bench-* programs and the
callgrind step of tools/bench), "machine ..." and "guest ..."; anything else is ignored.
PROFILE (optional) is src/bench/cgprof.py's output, appended as is."""
import shlex
import sys

TARGET_RTF_100HZ = 1000.0   # >= 1000x real time at 100 Hz, full model
TARGET_P99_1KHZ_US = 50.0   # 1 kHz step < 50 us at p99
TARGET_LOCKSTEP_SHARE = 0.8  # lock-step >= 80 % of the bare ping-pong rate


def parse(path):
    rows, machine, guest = [], {}, {}
    with open(path, errors="replace") as f:
        for line in f:
            line = line.strip()
            try:
                words = shlex.split(line)
            except ValueError:
                continue
            if not words:
                continue
            kv = dict(w.split("=", 1) for w in words[1:] if "=" in w)
            if words[0] == "machine":
                machine = kv
            elif words[0] == "guest":
                guest = kv
            elif words[0] == "bench" and len(words) > 1:
                kv["kind"] = words[1]
                rows.append(kv)
    return rows, machine, guest


def num(r, k, default=None):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return default


def fmt(v, spec=".1f"):
    return "-" if v is None else format(v, spec)


def table(head, body):
    w = [max(len(str(x)) for x in col) for col in zip(head, *body)] if body else [len(h) for h in head]
    line = lambda cells: "  ".join(str(c).rjust(n) if i else str(c).ljust(n) for i, (c, n) in enumerate(zip(cells, w)))
    print(line(head))
    print("  ".join("-" * n for n in w))
    for b in body:
        print(line(b))
    print()


def main():
    rows, machine, guest = parse(sys.argv[1])
    print("owt-hil benchmarks")
    if machine:
        print(f"host: {machine.get('nproc', '?')} cores, {machine.get('cpu', '?')}, kernel {machine.get('kernel', '?')}, "
              f"load average at start {machine.get('loadavg', '?')}, {machine.get('date', '')}")
    if guest:
        print(f"vcan: User-Mode Linux guest, {guest.get('nproc', '?')} CPU, kernel {guest.get('kernel', '?')}")
    print()

    steps = [r for r in rows if r["kind"] == "step"]
    cg = {r["label"]: r for r in rows if r["kind"] == "callgrind"}
    if steps:
        print("1. Simulator step, one core (owt-bench-step; wall clock, CLOCK_MONOTONIC per step)")
        body = []
        for r in steps:
            c = cg.get(r["label"])
            ir = num(c, "ir_per_step") if c else None
            med = num(r, "step_median_us")
            rtf_med = num(r, "dt_s") / (med * 1e-6) if med else None
            body.append([r["label"], r.get("integrator", "?"), r.get("dt_s", "?"), fmt(num(r, "rtf")), fmt(rtf_med),
                         fmt(num(r, "step_median_us")), fmt(num(r, "step_p99_us")), fmt(num(r, "step_max_us")),
                         fmt(ir / 1e6 if ir else None, ".3f"), fmt(num(r, "maxrss_kB", 0) / 1024, ".1f"),
                         r.get("steps", "?"), r.get("sched", "?")])
        print("(RTF = simulated s / wall s over all timed steps; RTF@med = dt / median step, the figure"
              " a quiet core gives; Minstr/step from callgrind, independent of the load)")
        table(["case", "integrator", "dt_s", "RTF", "RTF@med", "median_us", "p99_us", "max_us", "Minstr/step", "maxRSS_MB", "steps", "sched"], body)
        # the model against the stand-in structure (no BEM: a constant hub force), same run
        for rate in ("100Hz", "1kHz"):
            fm = next((r for r in steps if r["label"] == f"full-{rate}"), None)
            sm = next((r for r in steps if r["label"] == f"standin-{rate}"), None)
            if fm and sm and num(fm, "step_median_us") and num(sm, "step_median_us"):
                a, b = cg.get(f"full-{rate}"), cg.get(f"standin-{rate}")
                ia, ib = (num(a, "ir_per_step") if a else None), (num(b, "ir_per_step") if b else None)
                ir_ratio = f", {ia / ib:.2f}x its instructions" if ia and ib else ""
                print(f"full model / stand-in structure at {rate}: {num(fm, 'step_median_us') / num(sm, 'step_median_us'):.2f}x "
                      f"the median step{ir_ratio}")
        full = next((r for r in steps if r["label"] == "full-100Hz"), None)
        k1 = next((r for r in steps if r["label"] == "full-1kHz"), None)
        if full:
            v = num(full, "rtf")
            m = num(full, "step_median_us")
            vm = 0.01 / (m * 1e-6) if m else None
            print(f"target: >= {TARGET_RTF_100HZ:.0f}x real time at 100 Hz (full model): {fmt(v)}x "
                  f"({fmt(vm)}x at the median step) -> {'met' if vm and vm >= TARGET_RTF_100HZ else 'MISSED'}")
        if k1:
            v = num(k1, "step_p99_us")
            print(f"target: 1 kHz step p99 < {TARGET_P99_1KHZ_US:.0f} us (full model): {fmt(v)} us -> "
                  f"{'met' if v is not None and v < TARGET_P99_1KHZ_US else 'MISSED'}")
        print()

    rts = [r for r in rows if r["kind"] == "rt"]
    if rts:
        print("2. Real-time loop lateness (the owt/emu.h REALTIME loop; wake-up minus deadline, every tick kept)")
        body = [[r["label"], r.get("bus", "?"), r.get("period_us", "?"), r.get("steps", "?"),
                 fmt(num(r, "late_median_us")), fmt(num(r, "late_p99_us")), fmt(num(r, "late_max_us")),
                 r.get("overruns", "?"), r.get("skipped", "?"), fmt(num(r, "plant_median_us")),
                 fmt(num(r, "plant_p99_us"))] for r in rts]
        table(["run", "bus", "period_us", "ticks", "late_med_us", "late_p99_us", "late_max_us", "overruns",
               "skipped", "plant_med_us", "plant_p99_us"], body)

    pps = [r for r in rows if r["kind"] == "pingpong"]
    lss = [r for r in rows if r["kind"] == "lockstep"]
    if pps or lss:
        print("3. Lock-step over vcan0 (emulator in owt-bench-rt --mode lockstep, owt-ctl --lockstep as the peer)")
        body = []
        for r in pps:
            frames = f"{r.get('sync_frames', '1')} tx + {r.get('answer_frames', '1')} rx"
            body.append([f"bare ping-pong ({r.get('label', '')})", frames, fmt(num(r, "rt_per_s")),
                         fmt(num(r, "rtt_median_us")), fmt(num(r, "rtt_p99_us")), fmt(num(r, "rtt_max_us")), "-", "-", "-"])
        rates = [num(r, "rt_per_s") for r in pps if num(r, "rt_per_s") and r.get("label") not in ("matched", "fd-matched")]
        ref = sum(rates) / len(rates) if rates else None
        pp_rate = {r.get("label"): num(r, "rt_per_s") for r in pps}

        def same_frames(r):  # the ping-pong with the lock-step's frames per step, same boot
            return pp_rate.get("fd-matched" if r["label"].startswith("lockstep-fd") else "matched")
        for r in lss:
            sps = num(r, "steps_per_s")
            share = f"{100 * sps / ref:.0f}%" if ref and sps else "-"
            sf = same_frames(r)
            share_sf = f"{100 * sps / sf:.0f}%" if sf and sps else "-"
            body.append([r["label"], f"{fmt(num(r, 'rx_per_step'), '.1f')} tx + {fmt(num(r, 'tx_per_step'), '.1f')} rx",
                         fmt(sps), fmt(num(r, "rtt_median_us")), fmt(num(r, "rtt_p99_us")), fmt(num(r, "rtt_max_us")),
                         fmt(num(r, "plant_median_us")), share, share_sf])
        print("(frames per step as the peer sees them: SYNC + commands out, the emulator's frames back;"
              " 'of ping-pong' = steps/s over the mean 1+1-frame ping-pong rate of the same boot;"
              " 'of same-frames' = over the ping-pong with the lock-step's frame counts, 'matched' for the"
              " classic matrix, 'fd-matched' for the CAN FD one)")
        table(["run", "frames per step", "steps_per_s", "rtt_med_us", "rtt_p99_us", "rtt_max_us", "plant_med_us",
               "of ping-pong", "of same-frames"], body)
        for lab, what in (("lockstep-fd-full", "CAN FD matrix, full model"),
                          ("lockstep-fd-null", "CAN FD matrix, null plant")):
            ln = next((r for r in lss if r["label"] == lab), None)
            sf = same_frames(ln) if ln else None
            if ln and sf and num(ln, "steps_per_s"):
                s = num(ln, "steps_per_s") / sf
                print(f"target: lock-step with owt-ctl >= {100 * TARGET_LOCKSTEP_SHARE:.0f}% of the same-frames ping-pong "
                      f"({what}): {100 * s:.0f}% -> {'met' if s >= TARGET_LOCKSTEP_SHARE else 'MISSED'}")
        for lab, what in (("lockstep-null", "classic matrix"), ("lockstep-fd-null", "CAN FD matrix")):
            ln = next((r for r in lss if r["label"] == lab), None)
            if ln and ref and num(ln, "steps_per_s"):
                s = num(ln, "steps_per_s") / ref
                print(f"target: lock-step >= {100 * TARGET_LOCKSTEP_SHARE:.0f}% of the bare ping-pong rate (null plant, {what}): "
                      f"{100 * s:.0f}% -> {'met' if s >= TARGET_LOCKSTEP_SHARE else 'MISSED'}")
        print()

    rss = [(num(r, "maxrss_kB"), r.get("kind"), r.get("label")) for r in rows if num(r, "maxrss_kB")]
    if rss:
        top = max(rss)
        print(f"peak resident memory: {top[0] / 1024:.1f} MB ({top[1]} {top[2]}; getrusage ru_maxrss)")
        print()
    paper = [r for r in rows if r["kind"] == "paper"]
    acc = {r.get("label"): r for r in rows if r["kind"] == "accuracy"}
    if paper:
        print("5. A 600 s case through owt-hil sim, and the speed choices' accuracy")
        print("(wall and CPU s of the whole run incl. start-up and CSV; RTF = simulated / CPU s; accuracy: RMS difference")
        print(" against 'exact' (58 midpoints, every element every step, Prandtl evaluated) in % of the exact run's std:")
        print(" tower-base moment M and nacelle acceleration a, fore-aft and side-side)")
        body = []
        keys = ("moment_pct", "accel_pct", "moment_ss_pct", "accel_ss_pct")
        for r in paper:
            a = acc.get(r.get("label"), {})
            cpu = num(r, "cpu_s")
            rtf = num(r, "sim_s") / cpu if cpu else None
            v = [num(a, k) for k in keys]
            have = [x for x in v if x is not None]
            ok = "-" if not have else ("yes" if max(have) <= 1.0 else "NO")
            body.append([r.get("label", "?"), fmt(num(r, "sim_s"), ".0f"), fmt(num(r, "wall_s")),
                         fmt(cpu), fmt(rtf)] + [fmt(x, ".3f") for x in v] + [ok])
        table(["run", "sim_s", "wall_s", "cpu_s", "RTF(cpu)", "M_fa_%", "a_fa_%", "M_ss_%", "a_ss_%", "<=1%"], body)
    if len(sys.argv) > 2:
        try:
            with open(sys.argv[2]) as f:
                print("4. Profile of one step (callgrind)")
                print(f.read())
        except OSError:
            pass


if __name__ == "__main__":
    main()
