# bus_discon.yaml: bus settings of a DISCON controller run (owt-hil run --bus-config with
# owt-discon --lockstep; docs/controllers.md): lock-step at the 10 ms plant step with
# busmap_discon.yaml.
dbc: ../can/owt.dbc
busmap: busmap_discon.yaml
mode: lockstep
period_s: 0.01                # must equal simulation.dt_s
watchdog_timeout_s: 0.5       # simulated seconds without a valid command -> safe state
rx_budget_ratio: 0.5
out_of_range: clamp
lock_memory: false
fifo_prio: 0
fault_seed: 1
log_ring_count: 65536         # lock-step runs as fast as the loop: a deep ring for the logger
faults: []
