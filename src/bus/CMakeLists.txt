# bus: CAN transports (socketcan, loop) behind the backend table of owt/bus.h.
owt_library(bus SOURCES bus.c bus_loop.c bus_socketcan.c LIBS owt_can owt_core Threads::Threads)
