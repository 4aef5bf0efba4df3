# bus.yaml: run-time settings of `owt-hil run` (docs/bus.md, "Run modes and policies").
# Command-line options override these.
dbc: ../can/owt.dbc           # CAN matrix, loaded at run time
busmap: busmap.yaml           # DBC signal <-> model quantity mapping
mode: realtime                # realtime | lockstep | afap
period_s: 0.01                # one model step per tick; must equal the simulator's dt_s
watchdog_timeout_s: 0.5       # no valid command (or heartbeat, once seen) this long -> safe state
rx_budget_ratio: 0.5          # reads of a tick stop when the queue is empty or after this part of the tick
out_of_range: clamp           # clamp | reject (non-finite values and bad modes: always reject)
lock_memory: true             # real time: mlockall(MCL_CURRENT | MCL_FUTURE)
fifo_prio: 0                  # real time: SCHED_FIFO priority 1..99, 0 = SCHED_OTHER
fault_seed: 1                 # PRNG seed of probabilistic faults
log_ring_count: 8192          # log ring records (power of two)
faults: []                    # e.g. ["drop:NacAccel,p=0.05", "bias:nacelle_accel_fa_mps2,value=0.01"]
# The turbine `owt-hil run` emulates (docs/bus.md, top): these overrides are applied to the
# turbine configuration before the command line's --set (which wins): an operating turbine,
# the BEM rotor in the steady 11 m/s of wind.yaml with pitch and speed from its schedule, the
# tower-top damper present and commandable. [] runs the turbine configuration as it is.
turbine_set: [simulation.use_aero=true, simulation.schedule_wind_mps=11, turbine.damper.enabled=true]
