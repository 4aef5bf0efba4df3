#!/usr/bin/env python3
"""malformed.py: the table of hostile inputs of issue 13 (configurations, tables, DBCs, candump
and ASC logs, command lines, output paths), each run through the real owt-hil in a fresh
folder.

Every row asserts: the exit status (2 for bad input, never a signal), a phrase of the message
(stderr), that no temporary (*.part) is left, that every file present before the run is
unchanged afterwards (no clobbering, no write through a symbolic link), that a failed run
created no file at all (nothing half-written), that the message is short and never carries
the contents of a file outside the configuration (the planted TOPSECRET marker).

Usage: malformed.py OWT_HIL SOURCE_DIR [-v] [-k SUBSTRING] [--calibrate]
Rows named in XFAIL_UNTIL_FIXED are defects another change fixes (issue 13 item 10, in
src/can): they are reported as XFAIL while they fail and as XPASS (a reminder to remove them
from the list) once they pass; neither fails the test.
"""
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile

# Defects another change fixes: rows named here are reported as XFAIL while they fail and as
# XPASS (a reminder to remove them) once they pass. (Items 1, 8 and 10 of issue 13 for the
# DBC and log readers were listed here until fixed on main.)
XFAIL_UNTIL_FIXED = set()

# Issue 13 item 12 (the replay error path leaked its frame array under LeakSanitizer) was
# listed here until fixed on main; the list stays for the same use.
XFAIL_LEAK_UNTIL_FIXED = set()

SECRET = "TOPSECRET-3f9a"
MAX_STDERR = 2000  # bytes: a message, not a file

ROWS = []


def row(name, argv, rc, phrase, files=None, subs=None, links=None, dirs=None, new_ok=(),
        replaced=()):
    """argv: owt-hil arguments; {C} is the row's copy of config/ (beside a copy of can/),
    {SRC} the source tree. files: {relpath: text or bytes} written first; subs: [(relpath,
    old, new)] on the copies; links: {relpath: target}; dirs: folders to create; new_ok:
    files a successful run writes; replaced: entries --force may replace (a symbolic link
    replaced by a file: its target must stay as it was)."""
    ROWS.append(dict(name=name, argv=argv, rc=rc, phrase=phrase, files=files or {},
                     subs=subs or [], links=links or {}, dirs=dirs or [], new_ok=new_ok,
                     replaced=replaced))


SIM = ["sim", "--config", "{C}/default.yaml"]
SIMO = SIM + ["--out", "o"]
RUN = ["run", "--bus", "vcan0", "--config", "{C}/default.yaml"]
TOWER = "c/iea22/tower_elastodyn.csv"
MONO = "c/iea22/monopile_subdyn.csv"
PILE = "c/iea22/monopile.csv"
BLADE = "c/iea22/blade_struct.csv"
TURB = "c/turbine.yaml"
TOWER_ROW2 = "2,0.02832355193,4.231142128,19.23114213,15832.72957,4.977527625e+12,4.977527625e+12"
REPLAY = ["replay", "x.log", "--backend", "loop", "--bus", "x0", "--speed", "0"]
REPLAY_ASC = ["replay", "x.asc", "--backend", "loop", "--bus", "x0", "--speed", "0"]
ASC_HEAD = "date Thu Jan 01 12:00:01.000 am 1970\nbase hex timestamps absolute\n"
DBC_OK_SIG = 'BO_ 100 A: 8 X\n SG_ S : 0|8@1+ (1,0) [0|255] "" X\n'


def yaml_sim(body):
    """A top-level configuration: the project's parts included, then body."""
    return ("turbine: !include turbine.yaml\nsoil: !include soil_silty_clay.yaml\n"
            "waves: !include waves.yaml\naero: !include aero.yaml\nwind: !include wind.yaml\n"
            + body)


def simcfg(name, body, rc, phrase, **kw):
    files = dict(kw.pop("files", {}))
    files["c/x.yaml"] = yaml_sim(body)
    row(name, ["sim", "--config", "{C}/x.yaml", "--out", "o"], rc, phrase, files=files, **kw)


# ---- command lines: sim -----------------------------------------------------------------
row("sim_duration_1e300", SIMO + ["--duration", "1e300"], 2, "--duration 1e300 is outside")
row("sim_duration_inf", SIMO + ["--duration", "inf"], 2, "--duration: 'inf' is not a finite number")
row("sim_duration_minus_inf", SIMO + ["--duration", "-inf"], 2, "not a finite number")
row("sim_duration_nan", SIMO + ["--duration", "nan"], 2, "--duration: 'nan' is not a finite number")
row("sim_duration_negative", SIMO + ["--duration", "-1"], 2, "--duration -1 is outside")
row("sim_duration_zero", SIMO + ["--duration", "0"], 2, "--duration 0 is outside")
row("sim_duration_text", SIMO + ["--duration", "abc"], 2, "--duration: 'abc' is not a number")
row("sim_duration_trailing", SIMO + ["--duration", "10s"], 2, "is not a number")
row("sim_duration_empty", SIMO + ["--duration", ""], 2, "needs a value")
row("sim_duration_missing", SIMO + ["--duration"], 2, "--duration needs a value")
row("sim_duration_then_option", SIM + ["--duration", "--out", "o"], 2, "--duration needs a value")
row("sim_duration_underflow", SIMO + ["--duration", "1e-400"], 2, "--duration")
row("sim_duration_steps", SIMO + ["--duration", "1e7"], 2, "steps; at most")
row("sim_duration_short", SIMO + ["--duration", "0.01"], 2, "shorter than two steps")
row("sim_dt_1e-300", SIMO + ["--dt", "1e-300"], 2, "--dt 1e-300 is outside")
row("sim_dt_inf", SIMO + ["--dt", "inf"], 2, "--dt: 'inf' is not a finite number")
row("sim_dt_nan", SIMO + ["--dt", "nan"], 2, "--dt: 'nan' is not a finite number")
row("sim_dt_zero", SIMO + ["--dt", "0"], 2, "--dt 0 is outside")
row("sim_dt_negative", SIMO + ["--dt", "-0.01"], 2, "--dt -0.01 is outside")
row("sim_dt_hex_big", SIMO + ["--dt", "0x10"], 2, "--dt 0x10 is outside")
row("sim_dt_not_dividing", SIMO + ["--dt", "0.001"], 2, "does not divide the step dt")
row("sim_soil_damping_nan", SIMO + ["--soil-damping", "nan"], 2, "--soil-damping: 'nan' is not a finite")
row("sim_soil_damping_big", SIMO + ["--soil-damping", "2"], 2, "--soil-damping 2 is outside")
row("sim_soil_damping_negative", SIMO + ["--soil-damping", "-0.1"], 2, "--soil-damping -0.1 is outside")
row("sim_unknown_option", SIMO + ["--bogus"], 2, "unknown argument '--bogus'")
row("sim_no_out", SIM, 2, "--out DIR is required")
row("sim_out_missing_value", SIM + ["--out"], 2, "--out needs a value")
row("sim_integrator_unknown", SIMO + ["--integrator", "foo"], 2, "--integrator: unknown integrator 'foo'")
row("sim_set_no_key", SIMO + ["--set", "dt_s=nan"], 2, "no configuration key 'dt_s'")
row("sim_set_nan", SIMO + ["--set", "simulation.dt_s=nan"], 2,
    "--set simulation.dt_s=nan: 'dt_s': 'nan' is not a finite number")
row("sim_set_inf", SIMO + ["--set", "simulation.dt_s=inf"], 2, "--set simulation.dt_s=inf")
row("sim_set_tiny", SIMO + ["--set", "simulation.dt_s=1e-300"], 2, "'dt_s' = 1e-300 is outside")
row("sim_set_duration_negative", SIMO + ["--set", "simulation.duration_s=-5"], 2, "is outside")
row("sim_set_not_assignment", SIMO + ["--set", "noequals"], 2, "'noequals' is not key=value")
row("sim_set_empty_key", SIMO + ["--set", "=5"], 2, "is not key=value")
row("sim_set_mapping", SIMO + ["--set", "simulation=3"], 2, "'simulation' is not a single value")
row("sim_set_bool", SIMO + ["--set", "simulation.fixed_base=maybe"], 2, "is not a boolean")
# owt-hil sim --discon (issue 16): refused before any output is written
row("sim_discon_no_infile", SIMO + ["--discon", "x.so"], 2,
    "--discon LIB and --discon-infile FILE go together")
row("sim_discon_dt_nan", SIMO + ["--discon", "x.so", "--discon-infile", "x.in", "--discon-dt", "nan"], 2,
    "--discon-dt: 'nan' is not")
row("sim_discon_dt_not_multiple", SIMO + ["--discon", "x.so", "--discon-infile", "x.in",
    "--discon-dt", "0.015"], 2, "is not a whole multiple of the plant step")
row("sim_discon_lib_missing", SIMO + ["--discon", "/nonexistent/libx.so", "--discon-infile", "x.in"], 2,
    "cannot load the controller library")
row("sim_set_integrator_dt", SIMO + ["--set", "simulation.integrator_dt_s=0.003"], 2,
    "--set simulation.integrator_dt_s=0.003: integrator_dt_s = 0.003 s does not divide")
row("sim_set_integrator", SIMO + ["--set", "simulation.integrator=foo"], 2,
    "--set simulation.integrator=foo: unknown integrator")
row("sim_set_bem_model", SIMO + ["--set", "simulation.use_aero=true", "--set", "aero.bem_model=foo"], 2,
    "'bem_model': 'foo' is not one of: legacy, polar")
row("sim_set_bem_spread_negative", SIMO + ["--set", "simulation.use_aero=true", "--set", "aero.bem_spread_hold_s=-0.01"], 2,
    "'bem_spread_hold_s' = -0.01 is outside [0, 1]")
row("sim_set_gauss_points", SIMO + ["--set", "simulation.use_aero=true", "--set", "aero.gauss_panels_count=2", "--set", "aero.gauss_points_count=17"], 2,
    "'gauss_points_count' = 17 is outside [1, 16]")
row("sim_set_gauss_width_ratio", SIMO + ["--set", "simulation.use_aero=true", "--set", "aero.gauss_panel_width_ratio=0.4"], 2,
    "'gauss_panel_width_ratio' = 0.4 is outside [0.5, 2]")
row("sim_set_prandtl_table", SIMO + ["--set", "simulation.use_aero=true", "--set", "aero.prandtl_table_count=-1"], 2,
    "'prandtl_table_count' = -1 is outside [0, 65536]")
row("sim_config_nonexistent", ["sim", "--config", "/nonexistent/x.yaml", "--out", "o"], 2,
    "/nonexistent/x.yaml: cannot read: No such file or directory")
row("sim_config_directory", ["sim", "--config", "{C}", "--out", "o"], 2, "Is a directory")
row("sim_config_empty_file", ["sim", "--config", "e.yaml", "--out", "o"], 2,
    "missing mapping 'simulation'", files={"e.yaml": ""})

# ---- outputs of sim ---------------------------------------------------------------------
row("sim_out_not_empty", SIMO + ["--duration", "0.05"], 2, "exists and is not empty",
    files={"o/old.txt": "keep\n"})
row("sim_out_symlink_dir", SIMO + ["--duration", "0.05"], 2, "is a symbolic link",
    dirs=["real"], links={"o": "real"})
row("sim_out_is_file", SIMO + ["--duration", "0.05"], 2, "is not a directory", files={"o": "x\n"})
row("sim_out_timeseries_symlink", SIMO + ["--duration", "0.05"], 2, "not empty",
    files={"victim.txt": "victim\n"}, links={"o/timeseries.csv": "../victim.txt"})
row("sim_force_planted_part", SIMO + ["--duration", "0.05", "--force"], 0, "",
    files={"victim.txt": "victim\n"}, links={"o/timeseries.csv.part": "../victim.txt"},
    new_ok=("o/timeseries.csv", "o/summary.json"), replaced=("o/timeseries.csv.part",))
row("sim_force_symlink_target", SIMO + ["--duration", "0.05", "--force"], 0, "",
    files={"victim.txt": "victim\n"}, links={"o/summary.json": "../victim.txt"},
    new_ok=("o/timeseries.csv", "o/summary.json"), replaced=("o/summary.json",))
row("sim_diverged", SIMO + ["--duration", "2", "--set", "turbine.damper.enabled=true", "--set",
                             "turbine.damper.mass_kg=1", "--set", "turbine.damper.stiffness_Npm=1e12"], 1,
    "model diverged at t = 0.28 s (in step 28 of 200, from t = 0.27 s", new_ok=("o/timeseries.csv",))
row("sim_ok", SIMO + ["--duration", "0.05"], 0, "", new_ok=("o/timeseries.csv", "o/summary.json"))

# ---- command lines: run (all rejected before a bus is opened) -----------------------------
row("run_config_nonexistent", ["run", "--bus", "vcan0", "--config", "/nonexistent/x.yaml"], 2,
    "/nonexistent/x.yaml: cannot read")
row("run_no_bus", ["run", "--config", "{C}/default.yaml"], 2, "--bus IFACE is required")
row("run_unknown_option", RUN + ["--bogus"], 2, "unknown argument '--bogus'")
row("run_period_nan", RUN + ["--period-ms", "nan"], 2, "--period-ms")
row("run_period_zero", RUN + ["--period-ms", "0"], 2, "--period-ms")
row("run_watchdog_inf", RUN + ["--watchdog-s", "inf"], 2, "--watchdog-s")
row("run_fifo_text", RUN + ["--fifo", "abc"], 2, "--fifo")
row("run_fifo_range", RUN + ["--fifo", "100"], 2, "--fifo")
row("run_cpu_text", RUN + ["--cpu", "abc"], 2, "--cpu")
row("run_cpu_fraction", RUN + ["--cpu", "1.5"], 2, "--cpu wants a CPU number")
row("run_cpu_range", RUN + ["--cpu", "4096"], 2, "--cpu")
row("run_log_missing_value", RUN + ["--log"], 2, "--log needs a value")
row("run_duration_nan", RUN + ["--duration", "nan"], 2, "--duration: 'nan' is not a finite number")
row("run_set_nan", RUN + ["--set", "simulation.dt_s=nan"], 2, "--set simulation.dt_s=nan")
row("run_log_exists", RUN + ["--log", "L"], 2, "L: exists (use --force", files={"L": "old\n"})
row("run_log_symlink", RUN + ["--log", "L"], 2, "exists as a symbolic link",
    files={"victim.txt": "victim\n"}, links={"L": "victim.txt"})
row("run_cmdcsv_symlink", RUN + ["--log", "L"], 2, "L.cmd.csv: exists as a symbolic link",
    files={"victim.txt": "victim\n"}, links={"L.cmd.csv": "victim.txt"})
row("run_log_no_directory", RUN + ["--log", "nodir/L"], 2, "nodir/L: cannot write: its directory")
row("run_log_ring_size", RUN, 2, "bus.yaml:13: log_ring_count 1000 is not a power of two",
    subs=[("c/bus.yaml", "log_ring_count: 8192", "log_ring_count: 1000")])
row("run_cycle_vs_tick", RUN + ["--period-ms", "3"], 2,
    "busmap.yaml:17: message 'NacAccel': cycle 10 ms is not a whole number of 3 ms ticks")
row("run_map_unknown_message", RUN, 2, "busmap.yaml:17: message 'NoSuchMsg' is not in the DBC",
    subs=[("c/busmap.yaml", "  - message: NacAccel", "  - message: NoSuchMsg")])
row("run_map_missing", RUN, 2, "nope.yaml: cannot read", subs=[("c/bus.yaml", "busmap: busmap.yaml", "busmap: nope.yaml")])
row("run_dbc_directory", RUN, 2, "DBC: {C}/../can: is a directory", subs=[("c/bus.yaml", "dbc: ../can/owt.dbc", "dbc: ../can")])
row("run_dbc_binary", RUN, 2, "DBC", files={"can/owt.dbc": b"BO_ " + bytes(range(1, 256)) * 4})
row("run_bus_yaml_unknown_key", RUN, 2, "unknown key 'bogus_key'",
    files={"c/bus.yaml.extra": ""}, subs=[("c/bus.yaml", "log_ring_count: 8192", "log_ring_count: 8192\nbogus_key: 1")])

# ---- other commands -----------------------------------------------------------------------
row("modal_dt_nan", ["modal", "--config", "{C}/default.yaml", "--dt", "nan"], 2, "--dt: 'nan'")
row("modal_mbc_small", ["modal", "--config", "{C}/default.yaml", "--mbc", "2"], 2, "--mbc '2'")
row("modal_unknown_option", ["modal", "--config", "{C}/default.yaml", "--bogus"], 2, "unknown argument")
WIND = ["wind", "--speed", "11", "--seed", "1", "--duration", "10", "--grid", "3", "--size", "50"]
row("wind_speed_nan", ["wind", "--speed", "nan", "--seed", "1", "--duration", "10", "--out", "w.bts"], 2, "--speed")
row("wind_duration_inf", ["wind", "--speed", "11", "--seed", "1", "--duration", "inf", "--out", "w.bts"], 2, "--duration")
row("wind_seed_negative", ["wind", "--speed", "11", "--seed", "-3", "--duration", "10", "--out", "w.bts"], 2, "--seed")
row("wind_class_bad", WIND + ["--class", "D", "--out", "w.bts"], 2, "--class: 'D'")
row("wind_out_exists", WIND + ["--out", "w.bts"], 2, "w.bts: exists (use --force", files={"w.bts": "old"})
row("wind_out_symlink", WIND + ["--out", "w.bts"], 2, "exists as a symbolic link",
    files={"victim.txt": "victim\n"}, links={"w.bts": "victim.txt"})
row("analyze_nonexistent", ["analyze", "nope.csv"], 2, "nope.csv")
row("analyze_directory", ["analyze", "d"], 2, "directory", dirs=["d"])
row("analyze_binary", ["analyze", "b.csv"], 2, "b.csv", files={"b.csv": bytes(range(256)) * 8})
row("analyze_t_start_nan", ["analyze", "t.csv", "--t-start", "nan"], 2, "usage",
    files={"t.csv": "t_s,x_m\n0,1\n0.1,2\n0.2,3\n0.3,4\n"})
TCSV = {"t.csv": "t_s,x_m\n0,1\n0.1,2\n0.2,3\n0.3,4\n"}
row("analyze_m_huge", ["analyze", "t.csv", "--m", "1e300"], 2, "bad value '1e300' for --m", files=TCSV)
row("analyze_m_negative", ["analyze", "t.csv", "--m", "-4"], 2, "bad value '-4' for --m", files=TCSV)
row("analyze_neq_inf", ["analyze", "t.csv", "--neq", "inf"], 2, "bad value 'inf' for --neq", files=TCSV)
row("analyze_t_window_empty", ["analyze", "t.csv", "--t-start", "100"], 2, "fewer than 2 samples", files=TCSV)
row("analyze_text_time", ["analyze", "t.csv"], 2, "row 1: time is not a number",
    files={"t.csv": "t_s,x_m\nzero,1\n0.1,2\n"})
row("analyze_unknown_option", ["analyze", "t.csv", "--bogus", "1"], 2, "unknown option '--bogus'", files=TCSV)
row("analyze_fas_out_exists", ["analyze", "t.csv", "--fas-out", "f.csv"], 2, "f.csv: exists",
    files={"t.csv": "t_s,x_m\n0,1\n0.1,2\n0.2,3\n0.3,4\n", "f.csv": "old\n"})
row("experiment_out_not_empty", ["experiment", "{SRC}/config/experiments/demo.yaml", "--out", "ex"], 2,
    "exists and is not empty", files={"ex/x": "x"})
row("experiment_out_missing_value", ["experiment", "{SRC}/config/experiments/demo.yaml", "--out"], 2,
    "--out needs a value")
row("experiment_unknown_option", ["experiment", "{SRC}/config/experiments/demo.yaml", "--bogus"], 2,
    "bad argument '--bogus'")
row("wind_out_missing_value", WIND + ["--out"], 2, "'--out' requires an argument")
row("wind_unknown_option", WIND + ["--bogus", "--out", "w.bts"], 2, "unrecognized option")
row("analyze_fas_out_missing_value", ["analyze", "t.csv", "--fas-out"], 2, "--fas-out needs a value", files=TCSV)
row("replay_speed_missing_value", ["replay", "x.log", "--speed"], 2, "--speed needs a value",
    files={"x.log": "(1.000000) vcan0 123#00\n"})
row("experiment_nonexistent", ["experiment", "nope.yaml"], 2, "nope.yaml")
# owt-hil sweep (issue 17)
SWEEP = "{SRC}/config/sweeps/dlc12.yaml"
row("sweep_nonexistent", ["sweep", "nope.yaml"], 2, "nope.yaml")
row("sweep_out_not_empty", ["sweep", SWEEP, "--out", "sw"], 2, "exists and is not empty",
    files={"sw/x": "x"})
row("sweep_jobs_zero", ["sweep", SWEEP, "--jobs", "0"], 2, "--jobs wants an integer in [1, 1024]")
row("sweep_case_index_range", ["sweep", SWEEP, "--case-index", "12", "--out", "sw"], 2,
    "--case-index 12: the sweep has 12 cases (0-11)")
row("sweep_no_mapping", ["sweep", "s.yaml"], 2, "no 'sweep' mapping", files={"s.yaml": "x: 1\n"})
row("sweep_bad_controller", ["sweep", "s.yaml"], 2, "controller: want none, owt-ctl or discon",
    files={"s.yaml": "sweep:\n  controller: bogus\n  factors: []\n"})
row("sweep_factor_both", ["sweep", "s.yaml"], 2, "either key and values, or options",
    files={"s.yaml": "sweep:\n  factors:\n    - {name: a, key: wind.turb_seed}\n"})
row("sweep_table_bad_name", ["sweep", "t.csv"], 2, "name: want letters",
    files={"t.csv": "name,wind.turb_seed\na b,1\n"})
row("sweep_table_duplicate", ["sweep", "t.csv"], 2, "have the same name",
    files={"t.csv": "name,wind.turb_seed\na,1\na,2\n"})
row("sweep_aggregate_missing", ["sweep", "--aggregate", "nodir"], 2, "sweep.yaml")

# owt-hil test (issue 21): procedures (docs/testing-firmware.md)
PROC = "procedure:\n  name: p\n  duration_s: 0.1\n  steps:\n"
row("test_nonexistent", ["test", "nope.yaml"], 2, "nope.yaml")
row("test_no_mapping", ["test", "p.yaml"], 2, "want one of 'procedure:', 'procedures:' or 'suite:'",
    files={"p.yaml": "x: 1\n"})
row("test_two_kinds", ["test", "p.yaml"], 2, "want one of 'procedure:', 'procedures:'",
    files={"p.yaml": PROC + "    - at_s: 0\nsuite: {procedures: [a.yaml]}\n"})
row("test_procedures_empty", ["test", "p.yaml"], 2, "procedures: want a list of procedures",
    files={"p.yaml": "procedures: []\n"})
row("test_duplicate_name", ["test", "p.yaml"], 2, "p.yaml:5: a second procedure named so",
    files={"p.yaml": "procedures:\n  - {name: a, duration_s: 0.1, steps: [{at_s: 0}]}\n"
           "  -\n    duration_s: 0.1\n    name: a\n    steps: [{at_s: 0}]\n"})
row("test_suite_missing_file", ["test", "s.yaml"], 2, "nope.yaml",
    files={"s.yaml": "suite:\n  procedures: [nope.yaml]\n"})
row("test_suite_of_suites", ["test", "s.yaml"], 2, "a suite names procedure files, not other suites",
    files={"s.yaml": "suite:\n  procedures: [s.yaml]\n"})
row("test_expect_form", ["test", "p.yaml"], 2, "an expectation ends in 'within T'",
    files={"p.yaml": PROC + '    - expect: ["watchdog == 0"]\n'})
row("test_expect_within_zero", ["test", "p.yaml"], 2, "within: want a positive time",
    files={"p.yaml": PROC + '    - expect: ["watchdog == 0 within 0 s"]\n'})
row("test_expect_over_reversed", ["test", "p.yaml"], 2, "at end of: want T1..T2 with T2 > T1",
    files={"p.yaml": PROC + '    - expect: ["watchdog == 0 over 2..1"]\n'})
row("test_expr_unit", ["test", "p.yaml"], 2, "p.yaml:5:30: unknown unit",
    files={"p.yaml": PROC + '    - expect: ["watchdog < 1 furlong always"]\n'})
row("test_expr_name", ["test", "p.yaml"], 2, "p.yaml:5:17: unknown signal or quantity name",
    files={"p.yaml": PROC + '    - expect: ["nosuch < 1 always"]\n'})
row("test_step_key", ["test", "p.yaml"], 2, "unknown key 'bogus' in a step",
    files={"p.yaml": PROC + "    - at_s: 0\n      bogus: 1\n"})
row("test_action_unknown", ["test", "p.yaml"], 2, "unknown action",
    files={"p.yaml": PROC + "    - actions: [explode]\n"})
row("test_fault_when_until", ["test", "p.yaml"], 2, "a fault of a 'when' step ends with clear_fault",
    files={"p.yaml": PROC + '    - when: "t_s > 0"\n      actions: [{fault: "drop:NacAccel,until=5"}]\n'})
row("test_clear_fault_unknown", ["test", "p.yaml"], 2, "clear_fault: no earlier step has this fault",
    files={"p.yaml": PROC + '    - actions: [{clear_fault: "drop:NacAccel"}]\n'})
row("test_override_quantity", ["test", "p.yaml"], 2, "not a plant output",
    files={"p.yaml": PROC + '    - actions: [{override: "nacelle_warp=1"}]\n'})
row("test_override_value", ["test", "p.yaml"], 2, "override: the value is not a finite number",
    files={"p.yaml": PROC + '    - actions: [{override: "nacelle_accel_fa_mps2=nan"}]\n'})
row("test_release_value", ["test", "p.yaml"], 2, "release: want a plant output's name",
    files={"p.yaml": PROC + '    - actions: [{release: "nacelle_accel_fa_mps2=1"}]\n'})
row("test_label_unknown", ["test", "p.yaml"], 2, "p.yaml:5:37: unknown name",
    files={"p.yaml": PROC + '    - expect: ["DamperState_Mode == Sleepy always"]\n'})
row("test_case_key", ["test", "p.yaml"], 2, "case: want 'waves.key=value' or 'wind.key=value'",
    files={"p.yaml": PROC + '    - actions: [{case: [turbine.damper.enabled=true]}]\n'})
row("test_case_wind_no_rotor", ["test", "p.yaml"], 2, "a wind case change needs the rotor",
    files={"p.yaml": PROC + '    - actions: [{case: [wind.hub_speed_mps=18]}]\n'})
row("test_case_value", ["test", "p.yaml"], 2, "p.yaml:5: case: 'height_m'",
    files={"p.yaml": PROC + '    - actions: [{case: [waves.height_m=abc]}]\n'})
row("test_controller_kind", ["test", "p.yaml", "--controller", "discon:lib.so"], 2,
    "--controller: want owt-ctl, discon:LIB,INFILE or external", files={"p.yaml": PROC})
row("test_controller_external_no_bus", ["test", "p.yaml", "--controller", "external"], 2,
    "--controller external needs --bus IFACE", files={"p.yaml": PROC})
row("test_controller_discon_nolib", ["test", "p.yaml", "--controller", "discon:./nolib.so,x.in"],
    2, "nolib.so", files={"p.yaml": PROC + "    - at_s: 0\n", "x.in": "mode normal\n"})

# ---- configurations -------------------------------------------------------------------------
simcfg("cfg_dt_text", "simulation:\n  dt_s: abc\n", 2, "x.yaml:7: 'dt_s': 'abc' is not a finite number")
simcfg("cfg_dt_list", "simulation:\n  dt_s: [1, 2]\n", 2, "x.yaml:7: 'dt_s' must be a single value")
simcfg("cfg_dt_map", "simulation:\n  dt_s: {a: 1}\n", 2, "must be a single value")
simcfg("cfg_simulation_scalar", "simulation: 5\n", 2, "missing mapping 'simulation'")
simcfg("cfg_dt_yaml_nan", "simulation:\n  dt_s: .nan\n", 2, "not a finite number")
simcfg("cfg_dt_nan", "simulation:\n  dt_s: nan\n", 2, "'dt_s': 'nan' is not a finite number")
simcfg("cfg_dt_inf", "simulation:\n  dt_s: inf\n", 2, "not a finite number")
simcfg("cfg_dt_overflow", "simulation:\n  dt_s: 1e999\n", 2, "not a finite number")
simcfg("cfg_dt_negative", "simulation:\n  dt_s: -0.01\n", 2, "'dt_s' = -0.01 is outside")
simcfg("cfg_dt_zero", "simulation:\n  dt_s: 0\n", 2, "'dt_s' = 0 is outside")
simcfg("cfg_duration_negative", "simulation:\n  duration_s: -1\n", 2, "'duration_s' = -1 is outside")
simcfg("cfg_bool_bad", "simulation:\n  fixed_base: maybe\n", 2, "is not a boolean")
simcfg("cfg_enum_bad", "simulation:\n  aero_coupling: sometimes\n", 2, "is not one of")
simcfg("cfg_int_bad", "simulation:\n  dt_s: 0.01\nturbine_x: 1\n", 2, "unknown key 'turbine_x'")
simcfg("cfg_unknown_key", "simulation:\n  dt_s: 0.01\n  foo_s: 1\n", 2, "x.yaml:8: unknown key 'foo_s'")
simcfg("cfg_duplicate_key", "simulation:\n  dt_s: 0.01\n  dt_s: 0.02\n", 2, "duplicate key 'dt_s'")
simcfg("cfg_integrator_dt", "simulation:\n  dt_s: 0.01\n  integrator_dt_s: 0.003\n", 2,
       "x.yaml:8: integrator_dt_s = 0.003 s does not divide")
simcfg("cfg_include_passwd", "simulation:\n  integrator: !include /etc/passwd\n", 2,
       "x.yaml:7: !include '/etc/passwd' is outside")
simcfg("cfg_include_escape", "simulation:\n  dt_s: 0.01\nextra: !include ../../secret/s.yaml\n", 2,
       "x.yaml:8: !include '../../secret/s.yaml' is outside")
simcfg("cfg_include_symlink_out", "simulation:\n  dt_s: 0.01\nextra: !include leak.yaml\n", 2,
       "!include 'leak.yaml' is outside", links={"c/leak.yaml": "../../secret/s.yaml"})
simcfg("cfg_include_loop", "simulation:\n  dt_s: 0.01\nextra: !include a.yaml\n", 2, "include loop",
       files={"c/a.yaml": "k: !include b.yaml\n", "c/b.yaml": "k: !include a.yaml\n"})
simcfg("cfg_include_self", "simulation:\n  dt_s: 0.01\nextra: !include x.yaml\n", 2, "include loop")
simcfg("cfg_include_missing", "simulation:\n  dt_s: 0.01\nextra: !include nope.yaml\n", 2,
       "!include 'nope.yaml': No such file")
simcfg("cfg_include_directory", "simulation:\n  dt_s: 0.01\nextra: !include iea22\n", 2, "directory")
simcfg("cfg_include_empty", "simulation:\n  dt_s: 0.01\nextra: !include ''\n", 2, "empty !include path")
simcfg("cfg_include_unknown_inside", "simulation:\n  dt_s: 0.01\nextra: !include in.yaml\n", 2,
       "unknown key 'extra'", files={"c/in.yaml": "a: 1\n"})
simcfg("cfg_yaml_syntax", "simulation: [\n", 2, "YAML syntax")
simcfg("cfg_truncated_flow", "simulation:\n  hub_force: {kind: con", 2, "YAML syntax")
simcfg("cfg_truncated_quote", "simulation:\n  integrator: \"arkode", 2, "YAML syntax")
simcfg("cfg_nul_byte", "simulation:\n  dt_s: 0.01\x00\n", 2, "YAML syntax")
simcfg("cfg_overlong_value", "simulation:\n  dt_s: " + "1" * 100000 + "\n", 2, "not a finite number")
simcfg("cfg_overlong_key", "simulation:\n  " + "k" * 100000 + "_s: 1\n", 2, "x.yaml:")
simcfg("cfg_deep_nesting", "simulation:\n  dt_s: 0.01\nd: " + "[" * 100 + "]" * 100 + "\n", 2,
       "nesting deeper than 64")
simcfg("cfg_alias", "simulation:\n  dt_s: &a 0.01\n  duration_s: *a\n", 2, "aliases are not supported")
simcfg("cfg_two_documents", "simulation:\n  dt_s: 0.01\n---\nb: 2\n", 2, "more than one YAML document")
simcfg("cfg_tag", "simulation:\n  dt_s: !!float 0.01\n", 2, "unsupported tag")
simcfg("cfg_complex_key", "simulation:\n  ? [a, b]\n  : 1\n", 2, "complex mapping keys")
row("cfg_binary", ["sim", "--config", "bin.yaml", "--out", "o"], 2, "bin.yaml:",
    files={"bin.yaml": bytes(range(256)) * 16})
row("cfg_utf16", ["sim", "--config", "u.yaml", "--out", "o"], 2, "u.yaml",
    files={"u.yaml": "simulation:\n  dt_s: 0.01\n".encode("utf-16")})

# ---- turbine data: physically impossible tables and values ---------------------------------
row("tower_mass_negative", SIMO, 2, "tower_elastodyn.csv:3: column 'mass_per_length_kg_per_m' = -1: must be > 0",
    subs=[(TOWER, ",15832.72957,", ",-1,")])
row("tower_mass_zero", SIMO, 2, "tower_elastodyn.csv:3: column 'mass_per_length_kg_per_m' = 0",
    subs=[(TOWER, ",15832.72957,", ",0,")])
row("tower_fa_ei_zero", SIMO, 2, "tower_elastodyn.csv:3: column 'fa_EI_Nm2' = 0: must be > 0",
    subs=[(TOWER, TOWER_ROW2, "2,0.02832355193,4.231142128,19.23114213,15832.72957,0,4.977527625e+12")])
row("tower_ss_ei_negative", SIMO, 2, "column 'ss_EI_Nm2' = -5: must be > 0",
    subs=[(TOWER, TOWER_ROW2, "2,0.02832355193,4.231142128,19.23114213,15832.72957,4.977527625e+12,-5")])
row("tower_station_repeated", SIMO, 2, "tower_elastodyn.csv:3: column 'z_above_msl_m' = 15: stations must increase",
    subs=[(TOWER, ",19.23114213,", ",15,")])
row("tower_station_decreasing", SIMO, 2, "stations must increase",
    subs=[(TOWER, ",19.23114213,", ",10,")])
row("tower_cell_nan", SIMO, 2, "tower_elastodyn.csv:3: column 'mass_per_length_kg_per_m'",
    subs=[(TOWER, ",15832.72957,", ",nan,")])
row("tower_cell_text", SIMO, 2, "'abc' is not a number", subs=[(TOWER, ",15832.72957,", ",abc,")])
row("tower_column_missing", SIMO, 2, "no column 'fa_EI_Nm2'", subs=[(TOWER, "fa_EI_Nm2", "fa_EI")])
row("tower_ragged_row", SIMO, 2, "tower_elastodyn.csv:3:", subs=[(TOWER, TOWER_ROW2, "2,0.028")])
row("tower_header_only", SIMO, 2, "needs 2..",
    files={TOWER: "station,h_frac,h_above_tower_base_m,z_above_msl_m,mass_per_length_kg_per_m,fa_EI_Nm2,ss_EI_Nm2\n"})
row("tower_binary", SIMO, 2, "tower_elastodyn.csv", files={TOWER: bytes(range(1, 256)) * 64})
row("tower_overlong_line", SIMO, 2, "longer than", files={TOWER: "z" * 70000 + "\n"})
row("tower_empty", SIMO, 2, "empty file", files={TOWER: ""})
row("monopile_member_inverted", SIMO, 2, "monopile_subdyn.csv:2: member from -34 m to -40 m",
    subs=[(MONO, "1,-34,-28.76923077,", "1,-34,-40,")])
row("monopile_diameter_negative", SIMO, 2, "column 'outer_diameter_m' = -10: must be > 0",
    subs=[(MONO, "5.230769231,10,0.0898787398,", "5.230769231,-10,0.0898787398,")])
row("monopile_wall_too_thick", SIMO, 2, "wall_thickness_m 6 is more than the radius",
    subs=[(MONO, "5.230769231,10,0.0898787398,", "5.230769231,10,6,")])
row("pile_ei_zero", SIMO, 2, "monopile.csv:2: column 'EI_Nm2' = 0",
    subs=[(PILE, "22371.36719,6.995378721e+12,", "22371.36719,0,")])
row("blade_mass_zero", SIMO, 2, "blade_struct.csv:2: column 'mass_per_length_kg_per_m' = 0",
    subs=[(BLADE, ",3685.585373,", ",0,")])
row("blade_flap_ei_negative", SIMO, 2, "column 'flap_EI_Nm2' = -1",
    subs=[(BLADE, ",2.167296573e+11,", ",-1,")])
row("blade_span_not_increasing", SIMO, 2, "column 'span_from_root_m' = 0: stations must increase",
    subs=[(BLADE, "0.01724137931,2.375862069,", "0.01724137931,0,")])
row("turbine_hub_height_negative", SIMO, 2, "'hub_height_m' = -5 is outside",
    subs=[(TURB, "hub_height_m: 170.0", "hub_height_m: -5")])
row("turbine_mudline_below_tip", SIMO, 2, "turbine.yaml:10: mudline_m = -90 m must be above pile_tip_m",
    subs=[(TURB, "mudline_m: -34.0", "mudline_m: -90")])
row("turbine_tower_top_below_base", SIMO, 2, "tower_top_m = 10 m must be above tower_base_m = 15 m",
    subs=[(TURB, "tower_top_m: 164.386", "tower_top_m: 10")])
row("turbine_table_directory", SIMO, 2, "directory", subs=[(TURB, "tower_table: iea22/tower_elastodyn.csv", "tower_table: iea22")])
row("turbine_table_missing", SIMO, 2, "nope.csv", subs=[(TURB, "tower_table: iea22/tower_elastodyn.csv", "tower_table: nope.csv")])
row("turbine_damper_mass_zero", SIMO + ["--set", "turbine.damper.enabled=true", "--set",
                                        "turbine.damper.mass_kg=0"], 2, "damper mass_kg must be > 0")

# ---- DBC files (owt-hil dbc show) -------------------------------------------------------------
def dbc(name, text, rc, phrase):
    row(name, ["dbc", "show", "f.dbc"], rc, phrase, files={"f.dbc": text})


dbc("dbc_duplicate_id", "BO_ 100 A: 8 X\nBO_ 100 B: 8 X\n", 2, "f.dbc:2: message B: frame id 100 already used")
dbc("dbc_name_percent_s", "BO_ 100 A%s%s: 8 X\nBO_ 100 B: 8 X\n", 2, "f.dbc:2:")
dbc("dbc_name_percent_n", "BO_ 100 A%n%n: 8 X\nBO_ 100 B: 8 X\n", 2, "f.dbc:2:")
dbc("dbc_name_percent_x", "BO_ 100 A%x%x: 8 X\nBO_ 100 B: 8 X\n", 2, "A%x%x")
dbc("dbc_factor_zero", 'BO_ 100 A: 8 X\n SG_ S : 0|8@1+ (0,0) [0|1] "" X\n', 2, "f.dbc:2:")
dbc("dbc_factor_nan", 'BO_ 100 A: 8 X\n SG_ S : 0|8@1+ (nan,0) [0|1] "" X\n', 2, "f.dbc:2:")
dbc("dbc_factor_inf", 'BO_ 100 A: 8 X\n SG_ S : 0|8@1+ (inf,0) [0|1] "" X\n', 2, "f.dbc:2:")
dbc("dbc_signal_outside", 'BO_ 100 A: 8 X\n SG_ S : 60|8@1+ (1,0) [0|1] "" X\n', 2, "f.dbc:2:")
dbc("dbc_signal_outside_be", 'BO_ 100 A: 2 X\n SG_ S : 23|8@0+ (1,0) [0|1] "" X\n', 2, "f.dbc:2:")
dbc("dbc_syntax_paren", 'BO_ 100 A: 8 X\n SG_ S : 0|8@1+ (1,0 [0|1] "" X\n', 2, "f.dbc:2: SG_: expected ')'")
dbc("dbc_binary", b"BO_ " + bytes(range(1, 256)) * 8, 2, "f.dbc:1:")
dbc("dbc_truncated", "BO_ 100 A: ", 2, "f.dbc:1:")
dbc("dbc_truncated_signal", 'BO_ 100 A: 8 X\n SG_ S : 0|8@1+ (1,', 2, "f.dbc:2:")
dbc("dbc_overlong_name", "BO_ 100 " + "A" * 100000 + ": 8 X\n", 0, "")  # no crash, no sanitizer report
dbc("dbc_signal_outside_message", ' SG_ S : 0|8@1+ (1,0) [0|1] "" X\n', 2, "f.dbc:1:")
row("dbc_nonexistent", ["dbc", "show", "nope.dbc"], 2, "nope.dbc")
row("dbc_directory", ["dbc", "show", "d"], 2, "d: is a directory", dirs=["d"])

# ---- candump and ASC logs (owt-hil replay --backend loop) ------------------------------------
def log(name, text, rc, phrase, asc=False):
    row(name, REPLAY_ASC if asc else REPLAY, rc, phrase, files={"x.asc" if asc else "x.log": text})


log("candump_ok", "(1.000000) vcan0 123#0102\n", 0, "")
log("candump_comment_line", "(1.000000) vcan0 123#0102\nnot a frame: a comment\n", 0, "")
log("candump_bad_line", "(1.000000) vcan0 123#0102\n(2.000000) vcan0 bogus\n", 2, "x.log:2:")
log("candump_binary", b"(" + bytes(range(1, 256)) * 8, 2, "x.log:1:")
log("candump_truncated", "(1.000000) vcan0 123#0102\n(2.000000) vcan0 12", 2, "x.log:2:")
log("candump_id_too_long", "(1.000000) vcan0 1234567890#00\n", 2, "x.log:1:")
log("candump_odd_hex", "(1.000000) vcan0 123#012\n", 2, "x.log:1:")
log("candump_empty_id", "(1.000000) vcan0 #00\n", 2, "x.log:1: bad frame")
log("candump_bad_hex", "(1.000000) vcan0 123#GG\n", 2, "x.log:1: bad frame")
log("candump_time_only", "(1.000000)\n", 2, "x.log:1: expected '(time) interface frame'")
log("candump_time_negative", "(-1.000000) vcan0 123#00\n", 2, "x.log:1: bad timestamp")
log("candump_time_huge", "(99999999999999999999.000000) vcan0 123#00\n", 2, "x.log:1: bad timestamp")
log("candump_timestamp_nan", "(nan) vcan0 123#00\n", 2, "x.log:1:")
log("candump_overlong_line", "(1.000000) vcan0 123#" + "00" * 50000 + "\n", 2, "x.log:1:")
log("candump_nul", "(1.000000) vcan0 123#00\x00\n", 2, "x.log:1:")
log("asc_bad_header", "date Mon\nbase hex timestamps absolute\n 0.1 1 123 Tx d 2 01 02\n", 2, "x.asc:1:", asc=True)
log("asc_bad_line", ASC_HEAD + " 0.100000 1 123 Tx d 2 01 02\n 0.200000 1 zz Tx d 9\n", 2, "x.asc:4:", asc=True)
log("asc_binary", b"date " + bytes(range(1, 256)) * 8, 2, "x.asc:1:", asc=True)
log("asc_overlong_line", ASC_HEAD + " 0.100000 1 123 Tx d 2 " + "01 " * 40000 + "\n", 2,
    "x.asc:3: line longer than", asc=True)
log("asc_dlc_mismatch", ASC_HEAD + " 0.100000 1 123 Tx d 8 01 02\n", 2, "x.asc:3:", asc=True)
row("replay_directory", ["replay", "d", "--backend", "loop", "--bus", "x0"], 2, "d: is a directory",
    dirs=["d"])
row("replay_speed_nan", REPLAY[:-1] + ["nan"], 2, "--speed", files={"x.log": "(1.000000) vcan0 123#00\n"})
row("replay_loop_text", REPLAY + ["--loop", "x"], 2, "--loop wants a count", files={"x.log": "(1.000000) vcan0 123#00\n"})
row("replay_unknown_option", REPLAY + ["--bogus"], 2, "--bogus", files={"x.log": "(1.000000) vcan0 123#00\n"})
row("unknown_command", ["bogus"], 2, "bogus")


# ---- the runner --------------------------------------------------------------------------------
def snapshot(top):
    """{relpath: ('file', sha) | ('link', target) | ('dir', None)} of everything under top."""
    out = {}
    for d, dirs, files in os.walk(top):
        for n in dirs + files:
            p = os.path.join(d, n)
            rel = os.path.relpath(p, top)
            if os.path.islink(p):
                out[rel] = ("link", os.readlink(p))
            elif os.path.isdir(p):
                out[rel] = ("dir", None)
            else:
                with open(p, "rb") as f:
                    out[rel] = ("file", hashlib.sha256(f.read()).hexdigest())
    return out


def run_row(r, hil, src, cfg_master, base, calibrate):
    top = os.path.join(base, r["name"])
    work = os.path.join(top, "w")
    os.makedirs(work)
    os.makedirs(os.path.join(top, "secret"))
    with open(os.path.join(top, "secret", "s.yaml"), "w") as f:
        f.write("root: %s\n%s: 1\n" % (SECRET, SECRET))
    uses_c = any("{C}" in a for a in r["argv"]) or any(
        k.startswith("c/") for k in list(r["files"]) + list(r["links"])) or r["subs"]
    if uses_c:
        shutil.copytree(cfg_master, os.path.join(work, "c"), symlinks=True)
        shutil.copytree(os.path.join(src, "can"), os.path.join(work, "can"))
    for d in r["dirs"]:
        os.makedirs(os.path.join(work, d), exist_ok=True)
    for rel, text in r["files"].items():
        p = os.path.join(work, rel)
        os.makedirs(os.path.dirname(p) or ".", exist_ok=True)
        with open(p, "wb") as f:
            f.write(text if isinstance(text, bytes) else text.encode())
    for rel, old, new in r["subs"]:
        p = os.path.join(work, rel)
        with open(p) as f:
            t = f.read()
        if old not in t:
            return ["test data: '%s' not in %s" % (old, rel)], None
        with open(p, "w") as f:
            f.write(t.replace(old, new, 1))
    for rel, target in r["links"].items():
        p = os.path.join(work, rel)
        os.makedirs(os.path.dirname(p) or ".", exist_ok=True)
        os.symlink(target, p)
    argv = [a.replace("{C}", os.path.join(work, "c")).replace("{SRC}", src) for a in r["argv"]]
    before = snapshot(top)
    env = dict(os.environ)
    env.pop("OWT_CONFIG_ROOT", None)
    env.pop("OWT_CONFIG", None)
    try:
        p = subprocess.run([hil] + argv, cwd=work, env=env, stdin=subprocess.DEVNULL,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=300)
        rc, err = p.returncode, p.stderr.decode("utf-8", "replace")
        out = p.stdout.decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        return ["timed out"], None
    if calibrate:
        return [], (rc, err.strip().splitlines()[:2])
    bad = []
    if r["name"] in XFAIL_LEAK_UNTIL_FIXED and "LeakSanitizer" in err and rc == 1:
        err = err[:err.index("=================")] if "=================" in err else ""
        rc = r["rc"]
        r["leaked"] = True
    if rc != r["rc"]:
        bad.append("exit %d, expected %d" % (rc, r["rc"]))
    phrase = r["phrase"].replace("{C}", os.path.join(work, "c"))
    if phrase and phrase not in err:
        bad.append("message lacks '%s'" % phrase)
    if SECRET in err or SECRET in out:
        bad.append("a file's contents reached the output")
    if len(err) > MAX_STDERR:
        bad.append("message of %d bytes" % len(err))
    after = snapshot(top)
    for rel, v in before.items():
        if after.get(rel) != v and not (rel in ["w/" + n for n in r["replaced"]]
                                        and after.get(rel, ("gone",))[0] in ("file", "gone")):
            bad.append("%s changed (%s -> %s)" % (rel, v[0], after.get(rel, ("gone",))[0]))
    for rel, v in after.items():
        if rel.endswith(".part"):
            bad.append("temporary %s left" % rel)
        elif rel not in before and v[0] != "dir" and rel not in ["w/" + n for n in r["new_ok"]]:
            bad.append("new file %s%s" % (rel, " after a failure" if rc else ""))
    for n in r["new_ok"] if rc == 0 else ():
        if ("w/" + n) not in after:
            bad.append("%s not written" % n)
    if bad:
        bad.append("stderr: " + err.strip()[:300].replace("\n", " | "))
    return bad, None


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("-")]
    verbose = "-v" in sys.argv
    calibrate = "--calibrate" in sys.argv
    only = None
    if "-k" in sys.argv:
        only = sys.argv[sys.argv.index("-k") + 1]
        args.remove(only)
    if len(args) != 2:
        print(__doc__)
        return 2
    hil, src = os.path.abspath(args[0]), os.path.abspath(args[1])
    names = [r["name"] for r in ROWS]
    assert len(names) == len(set(names)), "duplicate row names"
    assert XFAIL_UNTIL_FIXED <= set(names), XFAIL_UNTIL_FIXED - set(names)
    assert XFAIL_LEAK_UNTIL_FIXED <= set(names), XFAIL_LEAK_UNTIL_FIXED - set(names)
    base = tempfile.mkdtemp(prefix="owt_malformed.")
    cfg_master = os.path.join(base, "config")
    shutil.copytree(os.path.join(src, "config"), cfg_master)
    failed, xfail, xpass, n = [], [], [], 0
    try:
        for r in ROWS:
            if only and only not in r["name"]:
                continue
            n += 1
            bad, cal = run_row(r, hil, src, cfg_master, base, calibrate)
            if calibrate:
                print("%-32s rc=%s %s" % (r["name"], cal[0] if cal else "?", cal[1] if cal else bad))
                continue
            if r.get("leaked") and not bad:
                xfail.append(r["name"])
                if verbose:
                    print("XFAIL %s: LeakSanitizer (issue 13 item 12)" % r["name"])
                continue
            if r["name"] in XFAIL_UNTIL_FIXED:
                (xfail if bad else xpass).append(r["name"])
                if bad and verbose:
                    print("XFAIL %s: %s" % (r["name"], "; ".join(bad)))
                continue
            if bad:
                failed.append(r["name"])
                print("FAIL %s: %s" % (r["name"], "; ".join(bad)))
            elif verbose:
                print("ok   %s" % r["name"])
    finally:
        shutil.rmtree(base, ignore_errors=True)
    if calibrate:
        return 0
    print("malformed inputs: %d rows, %d passed, %d failed, %d expected failures (XFAIL_UNTIL_FIXED: "
          "src/can, issue 13 item 10; XFAIL_LEAK_UNTIL_FIXED: replay, item 12)%s" % (
              n, n - len(failed) - len(xfail), len(failed), len(xfail),
              "" if not xpass else "; XPASS (remove from XFAIL_UNTIL_FIXED): " + ", ".join(xpass)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
