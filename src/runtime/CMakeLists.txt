# runtime: the emulator runtime (owt/emu.h: mapping, faults, lock-step, log) and the
# real-time loop (owt/rt.h), on top of the transports of src/bus.
owt_library(runtime SOURCES emu.c emu_rx.c emu_tx.c emu_map.c emu_log.c rt.c
  LIBS owt_bus owt_can owt_core Threads::Threads)
