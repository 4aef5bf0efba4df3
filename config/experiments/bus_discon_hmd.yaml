# Bus settings of the ROSCO / tower damper comparison (rosco_td.yaml): lock-step at a 50 ms
# step with busmap_discon_hmd.yaml (what ROSCO and owt-ctl read, and the metrics).
dbc: ../../can/owt.dbc
busmap: busmap_discon_hmd.yaml
mode: lockstep
period_s: 0.05                # must equal simulation.dt_s of the cases
watchdog_timeout_s: 1.0
rx_budget_ratio: 0.5
out_of_range: clamp
lock_memory: false
fifo_prio: 0
fault_seed: 1
log_ring_count: 65536
faults: []
