# bus_rosco_fd.yaml: the ROSCO bus cases of tests/ctl/vcan_rosco.sh (docs/controllers.md):
# config/bus_discon_fd.yaml at a 50 ms lock-step step with busmap_rosco_fd.yaml (the plant
# integrates in 10 ms sub-steps inside each step; ROSCO is called every step).
dbc: ../../can/owt_fd.dbc
busmap: busmap_rosco_fd.yaml
mode: lockstep
period_s: 0.05                # must equal simulation.dt_s
watchdog_timeout_s: 0.5       # simulated seconds without a valid command -> safe state
rx_budget_ratio: 0.5
out_of_range: clamp
lock_memory: false
fifo_prio: 0
fault_seed: 1
log_ring_count: 65536
faults: []
