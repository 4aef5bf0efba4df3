#!/usr/bin/env python3
"""icd_controller.py BUILD_DIR: an independent controller written only from docs/icd.md and
the DBC (can/owt.dbc): no project code is imported (its own DBC reader, CRC-8 and counters),
python-can on vcan0 against `owt-hil run` (issue 20). The document is first regenerated with
tools/gen-icd (into a temporary file) and diffed against docs/icd.md: a stale ICD fails, and
every expectation below is read from the regenerated text: the messages of the lock-step
answer (section 2, "yes (every step)"), the matrix version, the step, the command latency in
steps, the watchdog time, the accepted E2E counter jump, the master's re-send time and count
(section 4), the status bit of each fault (section 5) and the safe state's values.
  1. lock-step, 400 steps, the master of ICD section 4 (re-send byte for byte after the
     ICD's time, at most its count): boot-up EmuHeartbeat Ready first with the ICD's version;
     each answer complete and E2E-correct (CRC, counter +1); Count/SimTime; a damper force
     change sent with SYNC k is in the answer to SYNC k + latency - 1 and not before; a
     CtlHeartbeat Fault gives the safe state (EmuStatus_Mode, DamperState_Mode and bit from
     the ICD) and Running + a command clears it; a corrupted-CRC command counts once in
     EmuRxStat_BadCrc with its bit, the next good one is taken; a counter jump of the ICD's
     limit is taken, one more is rejected (EmuRxStat_BadCounter, its bit) and the next frame
     taken; no command for the ICD's watchdog time: the safe state in exactly that many steps
     (not one earlier), cleared by the next command; the end: EmuHeartbeat Stopped;
  2. real time, 1 s: every frame received has a good CRC; the emulator ran 100 steps (the
     guest's python receiver drops frames of its own, so counts are not asserted).
Exit 77 (skip) when tools/gen-icd cannot run (no PyYAML)."""
import os
import re
import subprocess
import sys
import tempfile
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

    def frame(self, name, bad_crc=False, jump=1, **values):
        """the next frame of message name; jump: its alive counter's step from the last one"""
        m = self.by_name[name]
        data = bytearray(m["size"])
        for k, v in values.items():
            data = put(m, data, k, v)
        if name in self.ctr:
            c = (self.ctr[name] + jump) & 15
        else:
            c = 0
        self.ctr[name] = c
        data[1] = (data[1] & 0xF0) | c
        data[0] = e2e_crc(m["id"], data) ^ (0x5A if bad_crc else 0)
        return can.Message(arbitration_id=m["id"], is_extended_id=False, data=bytes(data))


# ---- what the ICD says: regenerated, diffed, then read ----
def regenerate_icd():
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "icd.md")
    r = subprocess.run([sys.executable, os.path.join(SRC, "tools", "gen-icd"), HIL, "--out", path],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=SRC)
    if r.returncode == 77:
        print("SKIP: tools/gen-icd cannot run: %s" % r.stdout.decode().strip())
        sys.exit(77)
    check(r.returncode == 0, "tools/gen-icd exit %d: %s" % (r.returncode, r.stdout.decode()))
    text = open(path, encoding="utf-8").read()
    os.unlink(path)
    os.rmdir(tmp)
    shipped = open(os.path.join(SRC, "docs", "icd.md"), encoding="utf-8").read()
    check(text == shipped, "docs/icd.md is what tools/gen-icd writes (stale: run tools/gen-icd)")
    return text


def icd_num(pattern, text=None, conv=int):
    m = re.search(pattern, icd if text is None else text, re.M)
    check(m is not None, "docs/icd.md states /%s/" % pattern)
    if m is None:
        print("%d passed, %d failed" % (passes[0], len(fails)))
        sys.exit(1)
    return conv(m.group(1))


def fault_bit(event):
    """section 5: the EmuStatus_Faults bit of the row whose event starts with `event`"""
    return icd_num(r"^\| %s[^|]*\| [^|]* \| (\d+) \|" % re.escape(event))


icd = regenerate_icd()
classic = icd.split("### Classic CAN")[1].split("### CAN FD")[0]
ANSWER = [int(m.group(1), 16) for m in re.finditer(r"\| 0x([0-9A-F]{3}) \| `\w+` \|[^\n]*\| yes \(every step\) \|", classic)]
VERSION = icd_num(r"Matrix version (\d+)")
STEP_S = icd_num(r"Step \(tick\) ([\d.]+) ms", conv=float) * 1e-3
WATCHDOG_S = icd_num(r"Watchdog (\d+) ms") * 1e-3
JUMP_MAX = icd_num(r"E2E counter jump accepted up to (\d+)")
LATENCY = icd_num(r"^\| 0x101 \| `DamperCmd` \|[^\n]*applied at the start of the next step \((\d+) step\) \|")
RETRY_S = icd_num(r"after (\d+) ms without a complete answer \(`--retry-ms`\)") * 1e-3
RETRIES = icd_num(r"without a complete answer \(`--retry-ms`\), at most (\d+) times")
BIT_CRC = fault_bit("CRC mismatch")
BIT_CTR = fault_bit("counter repeated or jump")
BIT_WD = fault_bit("no valid command for")
BIT_HB = fault_bit("`CtlHeartbeat_State` Init (0) or Fault (3)")
SAFE = icd_num(r"^Safe state: (.*)$", conv=str)
SAFE_MODE = icd_num(r"`EmuStatus_Mode` (\d+)", SAFE)
SAFE_DAMPER = icd_num(r"`DamperState_Mode` (\d+)", SAFE)
SAFE_FORCE = icd_num(r"damper force (\d+) N", SAFE, float)
WD_STEPS = int(round(WATCHDOG_S / STEP_S))
check(len(ANSWER) == 11, "docs/icd.md lists %d per-step messages" % len(ANSWER))
print("from docs/icd.md: step %g s, latency %d step, watchdog %g s (%d steps), counter jump <= %d, "
      "re-send after %g s at most %d times, bits: CRC %d, counter %d, watchdog %d, heartbeat %d; "
      "safe state: EmuStatus_Mode %d, DamperState_Mode %d, force %g N"
      % (STEP_S, LATENCY, WATCHDOG_S, WD_STEPS, JUMP_MAX, RETRY_S, RETRIES, BIT_CRC, BIT_CTR, BIT_WD,
         BIT_HB, SAFE_MODE, SAFE_DAMPER, SAFE_FORCE))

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


def force_at(k):
    """the damper force the controller commands with SYNC k (a square wave, and the E2E cases)"""
    return {230: 15e3, 240: 15e3, 241: 10e3}.get(k, 20e3 if k % 50 < 25 else -20e3)


# lock-step scenario steps
HB_FAULT = 100          # CtlHeartbeat Fault once
BAD_CRC = 200           # one DamperCmd with a corrupted CRC
JUMP_OK, JUMP_BAD = 230, 240   # counter jump of JUMP_MAX (taken) and JUMP_MAX + 1 (rejected)
WD_FROM = 300           # no DamperCmd from here ...
WD_TO = WD_FROM + WD_STEPS + 10  # ... to here (the next one clears the safe state)
STEPS = WD_TO + 40


def lockstep():
    bus = can.interface.Bus(channel="vcan0", interface="socketcan", receive_own_messages=False)
    tx = Tx(by_name)
    emu = emulator("--lockstep", "--duration", str(STEPS * STEP_S))
    # the boot-up: EmuHeartbeat Ready with the ICD's version, before anything else
    first = bus.recv(60.0)
    check(first is not None and first.arbitration_id == by_name["EmuHeartbeat"]["id"], "first frame is EmuHeartbeat")
    if first is None:
        emu.kill()
        return
    m = rx_ok(first)
    check(get(m, first.data, "EmuHeartbeat_State") == ST["Ready"], "boot-up state Ready")
    check(get(m, first.data, "EmuHeartbeat_Version") == VERSION, "matrix version %d" % VERSION)
    state, status_of, answer = {}, {}, {}
    resends, count = 0, None
    for k in range(STEPS):
        frames = []
        if not WD_FROM <= k < WD_TO:
            jump = JUMP_MAX if k == JUMP_OK else JUMP_MAX + 1 if k == JUMP_BAD else 1
            frames.append(tx.frame("DamperCmd", bad_crc=k == BAD_CRC, jump=jump, DamperCmd_Mode=1,
                                   DamperCmd_Force_FA=force_at(k)))
        if k % 10 == 0 or k in (HB_FAULT, HB_FAULT + 1):
            frames.append(tx.frame("CtlHeartbeat", CtlHeartbeat_State=3 if k == HB_FAULT else 1))
        frames.append(tx.frame("SYNC", SYNC_Seq=k))
        for f in frames:
            bus.send(f)
        need = set(ANSWER)
        attempt, tries = time.monotonic(), 0
        while need:
            f = bus.recv(RETRY_S / 4)
            if f is None:
                if time.monotonic() - attempt < RETRY_S:
                    continue
                if tries >= RETRIES and k > 0:
                    break
                if k == 0 and tries >= 30 / RETRY_S:  # step 0: the ICD's start-up allowance
                    break
                for g in frames:  # the master's re-send: the same bytes
                    bus.send(g)
                tries += 1
                attempt = time.monotonic()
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
                check(abs(state["EmuStatus_SimTime"] - n * STEP_S) < 5e-4, "SimTime %.3f with Count %d" %
                      (state["EmuStatus_SimTime"], n))
                count = n
            if mm["name"] == "EmuRxStat" and count is not None:
                # EmuStatus, EmuStep, EmuRxStat: one status period, in this order (ids)
                status_of[count - 1] = (int(state["EmuStatus_Mode"]), int(state["EmuStatus_Faults"]),
                                        int(state["EmuRxStat_BadCrc"]), int(state["EmuRxStat_BadCounter"]))
                count = None
        resends += tries
        check(not need, "answer to SYNC %d complete within %d re-sends (missing %s)" % (k, RETRIES, sorted(need)))
        answer[k] = (state.get("DamperForce_FA"), state.get("DamperState_Mode"))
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
    print("lock-step: %d steps, %d re-sends by this master" % (STEPS, resends))

    def status_after(k):
        """the first status (Mode, Faults, BadCrc, BadCounter) sent after step k's answer"""
        keys = sorted(n for n in status_of if n >= k)
        return status_of[keys[0]] if keys else (None, 0, None, None)

    def force_seen(k, want, what):
        check(answer[k][0] == want, "%s: DamperForce_FA in the answer to SYNC %d is %s, want %g" %
              (what, k, answer[k][0], want))

    # latency: a force change sent with SYNC k is in the answer to SYNC k + LATENCY - 1, not before
    for k in range(25, WD_FROM, 25):
        if k in (HB_FAULT, BAD_CRC):  # the safe state and the rejected frame: below
            continue
        force_seen(k + LATENCY - 1, force_at(k), "latency")
        force_seen(k + LATENCY - 2, force_at(k - 1), "not before its latency")
    # heartbeat Fault: the safe state of the ICD, cleared by Running + a command
    check(answer[HB_FAULT][1] == SAFE_DAMPER, "DamperState_Mode %d after heartbeat Fault" % SAFE_DAMPER)
    check(answer[HB_FAULT][0] == SAFE_FORCE, "damper force %g N in the safe state" % SAFE_FORCE)
    check(answer[HB_FAULT + 1][1] == 1, "cleared by Running + a command")
    st = status_after(HB_FAULT)
    check(st[0] == SAFE_MODE and st[1] >> BIT_HB & 1, "safe state on heartbeat Fault (status %s)" % (st,))
    st = status_after(HB_FAULT + 10)
    lockstep_mode = {v: k for k, v in choices["EmuStatus_Mode"].items()}["LockStep"]
    check(st[0] == lockstep_mode and not st[1] >> BIT_HB & 1, "cleared ten steps later (status %s)" % (st,))
    # a corrupted CRC: rejected, counted once, its bit; the next good command is taken
    force_seen(BAD_CRC, force_at(BAD_CRC - 1), "bad CRC rejected")
    force_seen(BAD_CRC + 1, force_at(BAD_CRC + 1), "the first good command after a bad CRC")
    before, st = status_after(BAD_CRC - 10), status_after(BAD_CRC)
    check(st[1] >> BIT_CRC & 1 and st[2] - before[2] == 1, "bad CRC: bit %d, BadCrc +1 (%s -> %s)" %
          (BIT_CRC, before, st))
    # counter jumps: JUMP_MAX taken, JUMP_MAX + 1 rejected (counted, its bit), the next taken
    force_seen(JUMP_OK, force_at(JUMP_OK), "counter jump of %d taken" % JUMP_MAX)
    force_seen(JUMP_BAD, force_at(JUMP_BAD - 1), "counter jump of %d rejected" % (JUMP_MAX + 1))
    force_seen(JUMP_BAD + 1, force_at(JUMP_BAD + 1), "the frame after the rejected jump")
    before, st = status_after(JUMP_OK), status_after(JUMP_BAD)
    check(st[1] >> BIT_CTR & 1 and st[3] - before[3] == 1, "counter jump: bit %d, BadCounter +1 (%s -> %s)" %
          (BIT_CTR, before, st))
    # the watchdog: the last command went with SYNC WD_FROM - 1; safe in exactly WD_STEPS steps
    trip = WD_FROM - 1 + WD_STEPS
    check(answer[trip - 1][1] == 1, "no safe state before %g s (answer %d: mode %s)" %
          (WATCHDOG_S, trip - 1, answer[trip - 1][1]))
    check(answer[trip][1] == SAFE_DAMPER and answer[trip][0] == SAFE_FORCE,
          "safe state after %g s without a command (answer %d: %s)" % (WATCHDOG_S, trip, answer[trip]))
    st = status_after(trip)
    check(st[0] == SAFE_MODE and st[1] >> BIT_WD & 1, "watchdog: EmuStatus_Mode %d, bit %d (%s)" %
          (SAFE_MODE, BIT_WD, st))
    check(answer[WD_TO][1] == 1 and answer[WD_TO][0] == force_at(WD_TO), "the next command clears it (%s)" %
          (answer[WD_TO],))
    for key, want in (("rx_bad_crc", 1), ("rx_bad_counter", 1), ("hb_trips", 1), ("watchdog_trips", 1)):
        check("%s: %d\n" % (key, want) in out, "summary %s %d" % (key, want))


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
