# bus_discon_fd.yaml: config/bus_discon.yaml on the CAN FD matrix (owt-hil run --fd with
# owt-discon --lockstep --dbc can/owt_fd.dbc --map config/busmap_discon_fd.yaml;
# docs/controllers.md): lock-step at the 10 ms plant step.
dbc: ../can/owt_fd.dbc
busmap: busmap_discon_fd.yaml
mode: lockstep
period_s: 0.01                # must equal simulation.dt_s
watchdog_timeout_s: 0.5       # simulated seconds without a valid command -> safe state
rx_budget_ratio: 0.5
out_of_range: clamp
lock_memory: false
fifo_prio: 0
fault_seed: 1
log_ring_count: 65536
faults: []
