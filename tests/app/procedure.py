#!/usr/bin/env python3
"""owt-hil test (issue 21): every expectation kind passes on a procedure built to pass and
fails on one built to fail (a broken controller configuration, a safe state demanded too
fast), with the deciding time and value; JUnit XML parsed with xml.etree with the right
counts; the markdown report; a parse error names file:line:column and exits 2; the shipped
procedure config/tests/watchdog_command_loss.yaml and the suite
config/tests/tower_damper_qualification.yaml pass against owt-ctl in process; every action
of tests/app/procs/actions.yaml passes and each case of actions_fail.yaml (broken
controllers, a wave or wind case and a grid loss built to fail) fails with its deciding
time and value, and its log (--out) re-simulates bit for bit (owt-hil resim), the plant-side
actions (override, case change, grid loss) included.
With the test DISCON library (tests/ctl/discon_test_lib.c), --controller discon:LIB,INFILE:
tests/app/procs/discon.yaml's grid loss and restore with a torque-commanding controller pass,
its failure procedure fails with the normal parameter file and passes with the failing one,
and the failed procedure's log re-simulates bit for bit.
usage: procedure.py OWT_HIL SOURCE_DIR [LIBDISCON_TEST]"""
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

hil, src = sys.argv[1], sys.argv[2]
discon_lib = sys.argv[3] if len(sys.argv) > 3 else None
procs = os.path.join(src, "tests", "app", "procs")
bad = []


def check(cond, what):
    if not cond:
        bad.append(what)
        print("FAIL:", what)


def run(yaml, *extra):
    p = subprocess.run([hil, "test", yaml, "--in-process", *extra], cwd=src,
                       capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


ROW_PASS = re.compile(r"^\| \d+ \| .* \| pass \|", re.M)
ROW_FAIL = re.compile(r"^\| \d+ \| .* \| fail \|", re.M)
LINE = re.compile(r"^(\S+): (pass|fail): (.*) \((.*) at t=(\S+) s, value (\S+)\)$")


def verdicts(out):
    v = {}
    for line in out.splitlines():
        m = LINE.match(line)
        if m:
            v[m.group(3)] = (m.group(2), float(m.group(5)), float(m.group(6)), m.group(4))
    return v


def expect(v, text, verdict, t_s, value):
    got = v.get(text)
    check(got is not None, "no verdict line for %r" % text)
    if got is None:
        return
    check(got[0] == verdict, "%r: verdict %s, want %s" % (text, got[0], verdict))
    check(abs(got[1] - t_s) < 1e-9, "%r: deciding time %.9g, want %g" % (text, got[1], t_s))
    if value != value:  # NaN
        check(got[2] != got[2], "%r: value %g, want nan" % (text, got[2]))
    else:
        check(abs(got[2] - value) < 1e-9, "%r: value %.9g, want %.9g" % (text, got[2], value))


with tempfile.TemporaryDirectory() as tmp:
    # built to pass
    junit = os.path.join(tmp, "pass.xml")
    rc, out, err = run(os.path.join(procs, "pass.yaml"), "--junit", junit,
                       "--out", os.path.join(tmp, "pass"))
    check(rc == 0, "pass.yaml: exit %d, want 0 (%s)" % (rc, err.strip()))
    check("procedure built_to_pass: pass" in out, "pass.yaml: procedure verdict")
    v = verdicts(out)
    check(len(v) == 7, "pass.yaml: %d verdict lines, want 7" % len(v))
    expect(v, "watchdog == 0 over 0.1..0.8", "pass", 0.8, 0)
    expect(v, "DamperState_Mode == 1 within 0.2 s", "pass", 0.02, 1)
    expect(v, "std(NacAccel_FA, 0.1 s) == 0 over 0.15..0.5", "pass", 0.8, 0)
    expect(v, "watchdog == 1 within 0.52 s", "pass", 1.42, 1)   # last heartbeat + 0.5 s
    expect(v, "DamperState_Mode == 3 within 0.05 s", "pass", 1.43, 3)
    expect(v, "damper_force_fa_N == 0 over 0.1..0.5", "pass", 1.92, 0)
    check(v.get("max(abs(NacAccel_FA)) < 1 m/s^2 always", ("",))[0] == "pass", "always passes")
    s = ET.parse(junit).getroot().find("testsuite")
    check(s is not None and s.get("tests") == "7" and s.get("failures") == "0"
          and s.get("errors") == "0", "pass.xml: counts %s" % (s.attrib if s is not None else None))
    check(len(s.findall("testcase")) == 7 and not s.findall("testcase/failure"),
          "pass.xml: 7 testcases, no failure")
    rep = open(os.path.join(tmp, "pass", "report.md")).read()
    check("built_to_pass`: pass" in rep and len(ROW_PASS.findall(rep)) == 7, "pass report.md")

    # built to fail
    junit = os.path.join(tmp, "fail.xml")
    rc, out, err = run(os.path.join(procs, "fail.yaml"), "--junit", junit,
                       "--out", os.path.join(tmp, "fail"))
    check(rc == 1, "fail.yaml: exit %d, want 1" % rc)
    check("procedure built_to_fail: fail" in out, "fail.yaml: procedure verdict")
    v = verdicts(out)
    expect(v, "DamperState_Mode == 1 within 0.2 s", "fail", 0.2, 0)
    expect(v, "DamperState_Mode == 1 over 0.1..0.5", "fail", 0.3, 0)
    expect(v, "watchdog == 1 within 0.3 s", "fail", 1.3, 0)
    expect(v, "watchdog == 0 always", "fail", 1.42, 1)
    expect(v, "watchdog == 1 within 0.1 s", "fail", 2.0, float("nan"))  # never triggered
    check(v.get("max(abs(NacAccel_FA)) < 1 m/s^2 always", ("",))[0] == "pass", "fail.yaml: always")
    s = ET.parse(junit).getroot().find("testsuite")
    check(s.get("tests") == "6" and s.get("failures") == "5" and s.get("errors") == "0",
          "fail.xml: counts %s" % s.attrib)
    fails = s.findall("testcase/failure")
    check(len(fails) == 5, "fail.xml: 5 failures")
    check(any("at t=1.42 s, value 1" in f.get("message") for f in fails),
          "fail.xml: deciding time and value in the message")
    rep = open(os.path.join(tmp, "fail", "report.md")).read()
    check(len(ROW_FAIL.findall(rep)) == 5 and "| 1.42 | 1 |" in rep, "fail report.md")

    # a parse error: file:line:column, exit 2, no JUnit written
    junit = os.path.join(tmp, "bad.xml")
    rc, out, err = run(os.path.join(procs, "bad_expr.yaml"), "--junit", junit)
    check(rc == 2, "bad_expr.yaml: exit %d, want 2" % rc)
    check("bad_expr.yaml:8:33: unknown unit" in err, "bad_expr.yaml: message %r" % err)
    check(not os.path.exists(junit), "bad_expr.yaml: no JUnit file")

    # every action, in a list of procedures, built to pass and built to fail (broken
    # controllers: no input supervision, a slow one, the damper's sign flipped)
    junit = os.path.join(tmp, "actions.xml")
    rc, out, err = run(os.path.join(procs, "actions.yaml"), "--junit", junit)
    check(rc == 0, "actions.yaml: exit %d, want 0 (%s)" % (rc, err.strip()))
    check("suite actions: 8 of 8 procedures passed" in out, "actions.yaml: suite line")
    v = verdicts(out)
    expect(v, "DamperState_Mode == Force within 0.2 s", "pass", 0.02, 1)  # a label
    expect(v, "DamperState_Mode == safe within 0.52 s", "pass", 1.01, 3)  # corrupted commands
    expect(v, "EmuRxStat_BadCrc > 0 within 0.2 s", "pass", 0.61, 20)
    expect(v, "DamperState_Mode == Force within 0.05 s", "pass", 1.52, 1)
    expect(v, "watchdog == 1 within 0.52 s", "pass", 0.92, 1)  # corrupted heartbeat
    expect(v, "NacAccel_FA == 0.3 within 0.02 s", "pass", 0.51, 0.3)  # override
    expect(v, "Rotor_GenTorque == 0 within 0.02 s", "pass", 0.51, 0)  # grid loss
    expect(v, "CtlHeartbeat_State == Fault within 0.25 s", "pass", 0.72, 3)  # when-step fault
    expect(v, "DamperState_Mode == Force within 0.1 s", "pass", 1.52, 1)  # cleared
    expect(v, "NacDisp_SS > 0.4 within 0.02 s", "pass", 0.21, 0.4994)  # bias
    expect(v, "watchdog == 0 always", "pass", 1.5, 0)  # drop/delay/repeat/corrupt: no trip
    expect(v, "abs(wave_elev_m) > 3.9 m within 6 s", "pass", 2.79, 3.90366705)  # wave case
    expect(v, "max(abs(wave_elev_m)) <= 4.001 m always", "pass", 6, 4)
    expect(v, "abs(hub_wind_mps - 18) < 0.01 within 0.02 s", "pass", 1.01, 0)  # wind case
    expect(v, "Env_HubWind > 17.9 within 0.05 s", "pass", 1.01, 18)
    s = ET.parse(junit).getroot()
    check(s.get("tests") == "24" and s.get("failures") == "0" and len(s.findall("testsuite")) == 8,
          "actions.xml: counts %s, %d suites" % (s.attrib, len(s.findall("testsuite"))))
    junit = os.path.join(tmp, "actions_fail.xml")
    logs = os.path.join(tmp, "actions_fail")
    rc, out, err = run(os.path.join(procs, "actions_fail.yaml"), "--junit", junit, "--out", logs)
    check(rc == 1, "actions_fail.yaml: exit %d, want 1" % rc)
    check("suite actions_fail: 0 of 11 procedures passed" in out, "actions_fail.yaml: suite line")
    v = verdicts(out)
    expect(v, "DamperState_Mode == safe within 0.3 s", "fail", 0.8, 1)
    expect(v, "CtlHeartbeat_State == Fault within 0.25 s", "fail", 0.75, 1)  # no supervision
    expect(v, "watchdog == 0 always", "fail", 2.02, 1)  # slow supervision: 1.5 s
    expect(v, "NacAccel_FA != 0.3 within 0.1 s", "fail", 0.6, 0.3)
    expect(v, "mean(damper_force_fa_N * nacelle_vel_fa_mps) > 0 over 1..3", "fail", 1.0,
           -48.1536849)  # sign flipped
    expect(v, "abs(rate(PitchCmd_B1, 1 s)) <= 2.01 deg/s always", "fail", 1.06, 0.0698131701)
    expect(v, "max(abs(damper_stroke_fa_m)) < 2 m always", "fail", 11.12, 2.00150202)
    expect(v, "rms(nacelle_accel_fa_mps2) > 1 m/s^2 at end of 0.2..0.8", "fail", 0.8,
           0.257625912)
    expect(v, "abs(wave_elev_m) > 4.5 m within 4 s", "fail", 5, 2)  # wave case: 4 m crest
    expect(v, "Env_HubWind > 20 within 0.1 s", "fail", 1.1, 18)  # wind case: 18 m/s
    expect(v, "Rotor_GenTorque > 1 MN*m over 0..0.2", "fail", 0.51, 0)  # grid loss
    expect(v, "Rotor_GenTorque == 0 within 0.1 s", "fail", 0.9, 31219000)  # restored
    s = ET.parse(junit).getroot()
    check(s.get("tests") == "13" and s.get("failures") == "13", "actions_fail.xml: %s" % s.attrib)
    for ts in s.findall("testsuite"):
        check(ts.get("failures") == ts.get("tests"), "actions_fail.xml: %s" % ts.attrib)
    # a plot around each failed expectation: its data (CSV) and, with gnuplot, a PNG that
    # the report shows (tools/plot-procedure)
    import shutil
    rep = open(os.path.join(logs, "report.md")).read()
    for stem in ("sign_flipped.fail1", "stroke_unprotected.fail1", "freeze_slow_supervision.fail2"):
        csv = os.path.join(logs, stem + ".csv")
        check(os.path.exists(csv) and open(csv).readline().startswith("t_s,value_si,threshold_si"),
              "no plot data %s" % csv)
        if shutil.which("gnuplot"):
            png = os.path.join(logs, stem + ".png")
            check(os.path.exists(png) and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n",
                  "no PNG %s" % png)
            check("](%s.png)" % stem in rep, "report.md does not show %s.png" % stem)
        else:
            print("note: gnuplot absent: the PNGs are not checked (the CSVs are)")
            check("](%s.csv)" % stem in rep, "report.md does not link %s.csv" % stem)
    rows = [l for l in open(os.path.join(logs, "stroke_unprotected.fail1.csv"))][1:]
    t = [float(l.split(",")[0]) for l in rows]
    check(abs(t[0] - (11.12 - 5.0)) < 0.015 and abs(t[-1] - (11.12 + 1.0)) < 0.015,
          "plot window %g..%g, want 6.12..12.12" % (t[0], t[-1]))
    # each failed procedure's log re-simulates bit for bit (owt-hil resim), those whose plant
    # was acted on too (override, case change, grid loss: the header's `# plant:` lines)
    for name in ("corrupt_commands_fast", "freeze_no_supervision", "freeze_slow_supervision",
                 "sign_flipped", "pitch_rate_too_fast", "stroke_unprotected", "at_end_fails",
                 "override_held", "wave_case_too_small", "wind_case_too_slow",
                 "grid_loss_torque_kept"):
        log = os.path.join(logs, name + ".log")
        check(os.path.exists(log), "no log %s" % log)
        if not os.path.exists(log):
            continue
        p = subprocess.run([hil, "resim", log], cwd=src, capture_output=True, text=True,
                           timeout=300)
        check(p.returncode == 0 and "resim: match" in p.stdout,
              "%s.log: resim exit %d: %s%s" % (name, p.returncode, p.stdout[-300:],
                                              p.stderr[-300:]))
    hdr = open(os.path.join(logs, "wave_case_too_small.log")).read()
    check("# plant: 100 case waves.height_m=8 waves.period_s=6" in hdr, "case line in the header")

    # the shipped procedure, and the shipped suite (a suite file naming procedure files)
    rc, out, err = run(os.path.join(src, "config", "tests", "watchdog_command_loss.yaml"))
    check(rc == 0 and "procedure watchdog_command_loss: pass" in out,
          "config/tests/watchdog_command_loss.yaml: exit %d\n%s%s" % (rc, out, err))
    junit = os.path.join(tmp, "suite.xml")
    rc, out, err = run(os.path.join(src, "config", "tests", "tower_damper_qualification.yaml"),
                       "--junit", junit, "--out", os.path.join(tmp, "suite"))
    check(rc == 0 and "suite tower_damper_qualification: 8 of 8 procedures passed" in out,
          "tower_damper_qualification.yaml: exit %d\n%s%s" % (rc, out, err))
    v = verdicts(out)
    expect(v, "max(abs(damper_stroke_fa_m)) < 2 m always", "pass", 20, 1.41788843)
    expect(v, "rms(nacelle_accel_fa_mps2) < (1 - 0.25) * 0.0817 at end of 10..60", "pass", 60,
           0.0577161913)
    expect(v, "CtlHeartbeat_State == Fault within 0.3 s", "pass", 1.22, 3)
    s = ET.parse(junit).getroot()
    check(s.get("name") == "tower_damper_qualification" and len(s.findall("testsuite")) == 8
          and s.get("failures") == "0" and s.get("errors") == "0",
          "suite.xml: %s, %d suites" % (s.attrib, len(s.findall("testsuite"))))
    rep = open(os.path.join(tmp, "suite", "report.md")).read()
    check("`tower_damper_qualification`: 8 of 8 passed" in rep, "suite report.md")

    # a DISCON library as the controller (in process)
    if discon_lib is None or not os.path.exists(discon_lib):
        check(False, "no DISCON test library %r" % discon_lib)
    else:
        normal = os.path.join(tmp, "normal.in")
        failing = os.path.join(tmp, "fail.in")
        open(normal, "w").write("mode normal\nspeed_ref_radps 0.7394\n")
        open(failing, "w").write("mode fail\nfail_at_s 1\n")
        dy = os.path.join(procs, "discon.yaml")
        dout = os.path.join(tmp, "discon")
        rc, out, err = run(dy, "--controller", "discon:%s,%s" % (discon_lib, normal), "--out", dout)
        check(rc == 1 and "procedure discon_grid_loss: pass" in out
              and "procedure discon_failure: fail" in out, "discon.yaml: exit %d\n%s%s" % (rc, out, err))
        v = verdicts(out)
        expect(v, "Rotor_GenTorque == 0 within 0.02 s", "pass", 1.51, 0)  # grid loss
        expect(v, "Rotor_Speed > 0.75 within 1 s", "pass", 2.31, 0.7503)  # the rotor speeds up
        expect(v, "Rotor_GenTorque > 20 MN*m within 0.02 s", "pass", 3.01, 31187000)  # restored
        expect(v, "CtlHeartbeat_State == Fault within 0.6 s", "fail", 1.1, 1)
        for name in ("discon_failure", "discon_grid_loss"):
            p = subprocess.run([hil, "resim", os.path.join(dout, name + ".log")], cwd=src,
                               capture_output=True, text=True, timeout=300)
            check(p.returncode == 0 and "resim: match" in p.stdout,
                  "%s.log: resim exit %d: %s" % (name, p.returncode, p.stdout[-300:]))
        rc, out, err = run(dy, "--controller", "discon:%s,%s" % (discon_lib, failing))
        v = verdicts(out)
        expect(v, "CtlHeartbeat_State == Fault within 0.6 s", "pass", 1.02, 3)
        expect(v, "watchdog == 1 within 1.2 s", "pass", 1.02, 1)
        rc, out, err = run(dy, "--controller", "discon:nolib")
        check(rc == 2 and "--controller" in err, "discon:nolib: exit %d, %r" % (rc, err))
        rc, out, err = run(dy, "--controller", "external")
        check(rc == 2 and "--bus" in err, "external without --bus: exit %d, %r" % (rc, err))

print("procedure: %d failed checks" % len(bad))
sys.exit(1 if bad else 0)
