#!/usr/bin/env python3
"""vcan_lockstep.py BUILD_DIR: python-can (socketcan) as the outside controller of
`owt-hil run --lockstep` on vcan0, 1000 steps per run:
  - every step: PitchCmd + DamperCmd (E2E by tests/bus/owtbus.py), then SYNC; the answer
    (the step's sensor frames, plus status every 10th step) is read before the next SYNC;
  - run A twice: byte-identical frame streams (determinism whatever the host timing);
  - run B (no damper force) gives a different response: commands act;
  - in run A the commands pause for steps 400..499: the watchdog trips 50 steps (0.5 s)
    later (EmuStatus_Mode 4, DamperState_Mode 3, fault bit 0) and clears at step 500;
  - the emulator's command log holds every applied command with its step index."""
import atexit
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import can

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__))))
import owtbus  # noqa: E402

BUILD = sys.argv[1]
HIL = os.path.join(BUILD, "owt-hil")
STEPS = 1000
failures = []
passes = [0]


def check(cond, what):
    if cond:
        passes[0] += 1
    else:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)


def listeners(iface):
    try:
        return sum(1 for ln in open("/proc/net/can/rcvlist_all") if (" %s " % iface) in ln)
    except OSError:
        return 0


def run(tag, damper_on, pause, tmp):
    log = os.path.join(tmp, tag + ".log")
    before = listeners("vcan0")
    emu = subprocess.Popen([HIL, "run", "--bus", "vcan0", "--lockstep", "--duration", "10",
                            "--log", log, "--set", "turbine.damper.enabled=true"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    t0 = time.monotonic()
    while listeners("vcan0") <= before:
        if emu.poll() is not None or time.monotonic() - t0 > 120:
            raise SystemExit("emulator did not start: " + emu.stderr.read())
        time.sleep(0.01)
    bus = can.interface.Bus(channel="vcan0", interface="socketcan")
    tx = owtbus.Sender()
    stream, status = [], {}
    for k in range(STEPS):
        if not (pause and 400 <= k < 500):
            t = k * 0.01
            bus.send(can.Message(arbitration_id=0x100, is_extended_id=False,
                                 data=tx.pitch(2.0 + 0.5 * math.sin(2 * math.pi * 0.1 * t))))
            force = 20e3 * math.sin(2 * math.pi * 0.16 * t) if damper_on else 0.0
            bus.send(can.Message(arbitration_id=0x101, is_extended_id=False,
                                 data=tx.damper(force)))
            # (the damper is switched on with --set turbine.damper.enabled=true)
        bus.send(can.Message(arbitration_id=0x080, is_extended_id=False, data=tx.sync(k)))
        last = 0x304 if k % 10 == 0 else 0x20A  # the step's answer ends with this frame
        while True:
            m = bus.recv(timeout=30)
            if m is None:
                raise SystemExit("no answer at step %d" % k)
            d = bytes(m.data)
            if m.arbitration_id == 0x702:
                # EmuHeartbeat: its boot-up frame may come before this socket was opened
                continue
            stream.append("%03X#%s" % (m.arbitration_id, d.hex().upper()))
            if m.arbitration_id == 0x300:
                # mode, faults (bits 9, 10: configuration states, docs/bus.md top)
                status[k] = (d[1] >> 4, owtbus.u16(d, 6) & 0x1FF)
            if m.arbitration_id == 0x208:
                status.setdefault(("damper", k), d[1] >> 4)
            if m.arbitration_id == last:
                break
    bus.shutdown()
    out, err = emu.communicate(timeout=60)
    check(emu.returncode == 0, "%s: emulator exit %s: %s" % (tag, emu.returncode, err))
    summary = dict(ln.split(": ", 1) for ln in out.splitlines() if ": " in ln)
    return stream, status, summary, log


def disp_fa(stream):
    return [owtbus.s16(bytes.fromhex(f[4:]), 2) * 0.0002 for f in stream if f.startswith("203#")]


def main():
    # a fresh directory: guest pids repeat from boot to boot, and the logs are never replaced
    tmp = tempfile.mkdtemp(prefix="vcan_lockstep.")
    atexit.register(shutil.rmtree, tmp, True)
    a1, st, sum1, log1 = run("a1", True, True, tmp)
    a2, _, sum2, _ = run("a2", True, True, tmp)
    b, _, _, _ = run("b", False, False, tmp)
    check(sum1.get("steps") == str(STEPS), "steps %s" % sum1.get("steps"))
    check(sum1.get("rx_sync") == str(STEPS), "rx_sync %s" % sum1.get("rx_sync"))
    check(len(a1) == 11 * STEPS + 5 * STEPS // 10, "frames answered: %d" % len(a1))
    check(a1 == a2, "two identical runs gave different frame streams")
    check(all(owtbus.check(int(f[:3], 16), bytes.fromhex(f[4:])) for f in a1), "CRC of answers")
    # commands act: 20 kN on the 20-t damper mass at the tower frequency (0.16 Hz) for 10 s
    # moves the nacelle by more than 1 mm (static F/k alone is ~13 mm for k ~ 1.5 MN/m)
    da, db = disp_fa(a1), disp_fa(b)
    diff = max(abs(x - y) for x, y in zip(da, db))
    print("max |NacDisp_FA(A) - NacDisp_FA(B)| = %.4f m" % diff)
    check(diff > 1e-3, "damper commands did not change the response (%.6f m)" % diff)
    # watchdog: commands stop before step 400; 50 steps later the safe state
    check(st[390] == (2, 0), "step 390 status %s" % (st[390],))
    check(st[450][0] == 4 and st[450][1] & 1, "step 450 status %s (safe state expected)" % (st[450],))
    check(st[490][0] == 4, "step 490 status %s" % (st[490],))
    check(st[("damper", 460)] == 3, "DamperState_Mode at 460: %s" % st[("damper", 460)])
    check(st[500] == (2, 0), "step 500 status %s (cleared expected)" % (st[500],))
    check(sum1.get("watchdog_trips") == "1" and sum1.get("watchdog_clears") == "1",
          "watchdog counters %s/%s" % (sum1.get("watchdog_trips"), sum1.get("watchdog_clears")))
    trip = [k for k in range(STEPS) if ("damper", k) in st and st[("damper", k)] == 3]
    check(trip and trip[0] == 449, "first safe-state step %s (400 + 50 - 1 expected)" % trip[:1])
    # applied commands, with their step index, for re-simulation
    rows = open(log1 + ".cmd.csv").read().splitlines()[1:]
    steps = [int(r.split(",")[0]) for r in rows]
    check(steps == list(range(0, 400)) + list(range(500, STEPS)), "command log steps")
    print("%d passed, %d failed" % (passes[0], len(failures)))
    return 1 if failures else 0


sys.exit(main())
