# Bus settings of the closed-loop experiments (owt-hil run --bus-config): lock-step at a
# 20 ms step with the reduced mapping busmap_lockstep.yaml (docs/experiments.md).
dbc: ../../can/owt.dbc
busmap: busmap_lockstep.yaml
mode: lockstep
period_s: 0.02                # must equal simulation.dt_s of the cases
watchdog_timeout_s: 1.0       # simulated seconds without a valid command -> safe state
rx_budget_ratio: 0.5          # reads of a tick stop when the queue is empty or after this part of the tick
out_of_range: clamp
lock_memory: false
fifo_prio: 0
fault_seed: 1
log_ring_count: 65536         # lock-step runs as fast as the loop: a deep ring for the logger
faults: []
