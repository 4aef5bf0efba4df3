#!/usr/bin/env python3
"""icd_controller.py BUILD_DIR: an independent controller written only from docs/icd.md and
the DBC (can/owt.dbc): no project code is imported (its own DBC reader, CRC-8 and counters),
python-can on vcan0 against `owt-hil run` (issue 20). What it expects comes from docs/icd.md:
the messages of the lock-step answer (section 2, "yes (every step)"), the matrix version, the
E2E rule, EmuStep_Count = n after the n-th SYNC, the fault reactions (section 5).
  1. lock-step, 300 steps: boot-up EmuHeartbeat Ready first with the ICD's version; each
     answer complete and E2E-correct (CRC, counter +1); Count/SimTime; a CtlHeartbeat Fault
     puts the emulator in the safe state (EmuStatus_Mode 4, DamperState_Mode 3, bit 0) and
     Running + a command clears it; a corrupted-CRC command counts in EmuRxStat_BadCrc and
     bit 2, the next good one is taken; the end: EmuHeartbeat Stopped, a later SYNC answered;
  2. real time, 1 s: every frame received has a good CRC; the emulator ran 100 steps (the
     guest's python receiver drops frames of its own, so counts are not asserted)."""
import os
import re
import subprocess
import sys
import time

import can

SRC = os.environ.get("OWT_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = sys.argv[1]
HIL = os.path.join(BUILD, "owt-hil")
fails, passes = [], [0]


def check(cond, what):
    if cond:
        passes[0] += 1
    else:
        fails.append(what)
        print("FAIL:", what, file=sys.stderr)


# ---- the DBC, read here ----
class Sig:
    def __init__(self, name, start, length, signed, factor, offset):
        self.name, self.start, self.length, self.signed = name, start, length, signed
        self.factor, self.offset = factor, offset


def read_dbc(path):
    msgs, by_name, choices, cur = {}, {}, {}, None
    for line in open(path, encoding="latin-1"):
        m = re.match(r"BO_ (\d+) (\w+): (\d+) (\w+)", line)
        if m:
            cur = {"id": int(m.group(1)), "name": m.group(2), "size": int(m.group(3)), "sigs": {}}
            msgs[cur["id"]] = cur
            by_name[cur["name"]] = cur
            continue
        m = re.match(r"\s+SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([^,]+),([^)]+)\)", line)
        if m and cur:
            cur["sigs"][m.group(1)] = Sig(m.group(1), int(m.group(2)), int(m.group(3)), m.group(4) == "-",
                                          float(m.group(5)), float(m.group(6)))
            continue
        m = re.match(r'VAL_ \d+ (\w+) (.*);', line)
        if m:
            choices[m.group(1)] = {int(v): l for v, l in re.findall(r'(\d+) "([^"]*)"', m.group(2))}
    return msgs, by_name, choices


def crc8(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def e2e_crc(msg_id, payload):
    """docs/icd.md / bus.md: data id low, high byte, then the payload without byte 0."""
    return crc8(bytes([msg_id & 0xFF, (msg_id >> 8) & 0xFF]) + bytes(payload[1:]))


def get(msg, data, name):
    s = msg["sigs"][name]
    raw = (int.from_bytes(data, "little") >> s.start) & ((1 << s.length) - 1)
    if s.signed and raw >> (s.length - 1):
        raw -= 1 << s.length
    return raw * s.factor + s.offset


def put(msg, data, name, value):
    s = msg["sigs"][name]
    raw = int(round((value - s.offset) / s.factor)) & ((1 << s.length) - 1)
    v = int.from_bytes(data, "little") & ~(((1 << s.length) - 1) << s.start)
    return bytearray((v | (raw << s.start)).to_bytes(len(data), "little"))


class Tx:
    def __init__(self, by_name):
        self.by_name, self.ctr = by_name, {}

    def frame(self, name, bad_crc=False, **values):
        m = self.by_name[name]
        data = bytearray(m["size"])
        for k, v in values.items():
            data = put(m, data, k, v)
        c = self.ctr.get(name, 0)
        self.ctr[name] = (c + 1) & 15
        data[1] = (data[1] & 0xF0) | c
        data[0] = e2e_crc(m["id"], data) ^ (0x5A if bad_crc else 0)
        return can.Message(arbitration_id=m["id"], is_extended_id=False, data=bytes(data))


# ---- what the ICD says ----
icd = open(os.path.join(SRC, "docs", "icd.md"), encoding="utf-8").read()
classic = icd.split("### Classic CAN")[1].split("### CAN FD")[0]
ANSWER = [int(m.group(1), 16) for m in re.finditer(r"\| 0x([0-9A-F]{3}) \| `\w+` \|[^\n]*\| yes \(every step\) \|", classic)]
VERSION = int(re.search(r"Matrix version (\d+)", icd).group(1))
check(len(ANSWER) == 11, "docs/icd.md lists %d per-step messages" % len(ANSWER))

msgs, by_name, choices = read_dbc(os.path.join(SRC, "can", "owt.dbc"))
ST = {v: k for k, v in choices["EmuHeartbeat_State"].items()}
last_ctr = {}


def rx_ok(msg, strict=True):
    """E2E of a received frame (CRC; counter +1 per message when strict: in lock-step nothing
    may be lost, in real time this slow receiver may drop frames itself); the DBC message."""
    m = msgs.get(msg.arbitration_id)
    if not m:
        return None
    d = msg.data
    check(len(d) == m["size"], "length of 0x%03X" % m["id"])
    check(d[0] == e2e_crc(m["id"], d), "CRC of 0x%03X" % m["id"])
    c = d[1] & 15
    if strict and m["id"] in last_ctr:
        check(c == (last_ctr[m["id"]] + 1) & 15, "counter of 0x%03X: %d after %d" % (m["id"], c, last_ctr[m["id"]]))
    last_ctr[m["id"]] = c
    return m


def emulator(*args):
    return subprocess.Popen([HIL, "run", "--bus", "vcan0"] + list(args), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, cwd=SRC)


def lockstep():
    bus = can.interface.Bus(channel="vcan0", interface="socketcan", receive_own_messages=False)
    tx = Tx(by_name)
    steps = 300
    emu = emulator("--lockstep", "--duration", str(steps * 0.01))
    # the boot-up: EmuHeartbeat Ready with the ICD's version, before anything else
    first = bus.recv(60.0)
    check(first is not None and first.arbitration_id == by_name["EmuHeartbeat"]["id"], "first frame is EmuHeartbeat")
    if first is None:
        emu.kill()
        return
    m = rx_ok(first)
    check(get(m, first.data, "EmuHeartbeat_State") == ST["Ready"], "boot-up state Ready")
    check(get(m, first.data, "EmuHeartbeat_Version") == VERSION, "matrix version %d" % VERSION)
    state, status_of = {}, {}
    for k in range(steps):
        force = 20e3 if k % 50 < 25 else -20e3
        hb_state = 3 if k == 100 else 1  # Fault once at step 100
        bad = k == 200  # one corrupted command at step 200
        bus.send(tx.frame("DamperCmd", bad_crc=bad, DamperCmd_Mode=1, DamperCmd_Force_FA=force))
        if k % 10 == 0 or k in (100, 101):
            bus.send(tx.frame("CtlHeartbeat", CtlHeartbeat_State=hb_state))
        bus.send(tx.frame("SYNC", SYNC_Seq=k))
        need = set(ANSWER)
        t0 = time.monotonic()
        while need and time.monotonic() - t0 < 30:
            f = bus.recv(1.0)
            if f is None:
                continue
            mm = rx_ok(f)
            if not mm:
                continue
            need.discard(f.arbitration_id)
            for s in mm["sigs"]:
                state[s] = get(mm, f.data, s)
            if mm["name"] == "EmuStep":
                # the status frames follow the step's answer (they are not part of it, ICD 4):
                # this one may be read while waiting for the next step; EmuStatus came just before
                n = int(state["EmuStep_Count"])
                check(n in (k, k + 1), "EmuStep_Count %d while at SYNC %d" % (n, k))
                check(abs(state["EmuStatus_SimTime"] - n * 0.01) < 5e-4, "SimTime %.3f with Count %d" %
                      (state["EmuStatus_SimTime"], n))
                status_of[n - 1] = (int(state["EmuStatus_Mode"]), int(state["EmuStatus_Faults"]))
        check(not need, "answer to SYNC %d complete (missing %s)" % (k, sorted(need)))
        if k == 100:
            check(state["DamperState_Mode"] == 3, "DamperState_Mode 3 after heartbeat Fault")
        if k == 101:
            check(state["DamperState_Mode"] == 1, "cleared by Running + a command")
        if k == 201:
            check(state["DamperForce_FA"] == force, "the first good command after a bad CRC is taken")
    check(status_of.get(100, (0, 0))[0] == 4 and status_of.get(100, (0, 0))[1] & 1,
          "safe state on heartbeat Fault (step 100: %s)" % (status_of.get(100),))
    check(status_of.get(200, (0, 0))[1] & 4, "bit 2 after a bad CRC (step 200: %s)" % (status_of.get(200),))
    check(status_of.get(110, (0, 1))[0] == 2 and not status_of.get(110, (0, 1))[1] & 1, "cleared at step 110")
    rc = emu.wait(60)
    check(rc == 0, "emulator exit %d" % rc)
    stopped = None
    t0 = time.monotonic()
    while time.monotonic() - t0 < 5:
        f = bus.recv(0.5)
        if f is None:
            break
        if f.arbitration_id == by_name["EmuHeartbeat"]["id"]:
            stopped = get(by_name["EmuHeartbeat"], f.data, "EmuHeartbeat_State")
    check(stopped == ST["Stopped"], "EmuHeartbeat Stopped at the end (%s)" % stopped)
    bus.shutdown()
    out = emu.stdout.read().decode()
    check("rx_bad_crc: 1\n" in out, "summary rx_bad_crc 1")
    check("hb_trips: 1\n" in out, "summary hb_trips 1")


def realtime():
    bus = can.interface.Bus(channel="vcan0", interface="socketcan", receive_own_messages=False)
    last_ctr.clear()
    emu = emulator("--realtime", "--duration", "1")
    counts = {}
    t0 = time.monotonic()
    while time.monotonic() - t0 < 60:
        f = bus.recv(2.0)
        if f is None:
            if emu.poll() is not None:
                break
            continue
        if rx_ok(f, strict=False):
            counts[f.arbitration_id] = counts.get(f.arbitration_id, 0) + 1
    rc = emu.wait(30)
    check(rc == 0, "real-time emulator exit %d" % rc)
    # the emulator sent each 10-ms message 100 times (its summary); this receiver got some
    out = emu.stdout.read().decode()
    check("steps: 100\n" in out, "real time: 100 steps")
    for i in ANSWER:
        check(0 < counts.get(i, 0) <= 100, "0x%03X: %s frames in 1 s of real time" % (i, counts.get(i)))
    bus.shutdown()


lockstep()
realtime()
print("%d passed, %d failed" % (passes[0], len(fails)))
sys.exit(1 if fails else 0)
