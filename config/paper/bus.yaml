# bus.yaml of the paper's configuration (owt-hil run --config config/paper/paper.yaml): the
# settings of config/bus.yaml at the paper's 50 ms step, with a mapping whose 10 ms frames go
# every step (busmap.yaml beside this file).
dbc: ../../can/owt.dbc        # CAN matrix, loaded at run time
busmap: busmap.yaml           # config/busmap.yaml at 50 ms
mode: realtime                # realtime | lockstep | afap (--lockstep / --afap override)
period_s: 0.05                # one model step per tick: the paper's simulation.dt_s
watchdog_timeout_s: 0.5       # no valid command (or heartbeat, once seen) this long -> safe state
rx_budget_ratio: 0.5          # reads of a tick stop when the queue is empty or after this part of the tick
out_of_range: clamp           # clamp | reject (non-finite values and bad modes: always reject)
lock_memory: true             # real time: mlockall(MCL_CURRENT | MCL_FUTURE)
fifo_prio: 0                  # real time: SCHED_FIFO priority 1..99, 0 = SCHED_OTHER
fault_seed: 1                 # PRNG seed of probabilistic faults
log_ring_count: 8192          # log ring records (power of two)
faults: []
