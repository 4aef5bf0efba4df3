# can: frames, DBC reader, signal codec, logs (candump, ASC), E2E protection.
owt_library(can SOURCES frame.c dbc.c dbc_resolve.c dbc_lex.c dbc_db.c sigcodec.c e2e.c canlog.c candump_console.c busmap.c
  LIBS owt_core)
