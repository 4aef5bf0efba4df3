/* wire.h: the coded values the bus carries (the VAL_ tables of can/owt.dbc and
 * can/owt_fd.dbc), defined once for the emulator and the controller. ctest wire checks each
 * list against the value tables of both matrices.
 *
 *   X(enum constant, value, label in the DBC's VAL_ table) */
#ifndef OWT_WIRE_H
#define OWT_WIRE_H

/* DamperCmd_Mode (commanded) and DamperState_Mode (reported; SafeState only reported) */
#define OWT_WIRE_DAMPER_MODE_LIST(X)                                                               \
    X(OWT_WIRE_DAMPER_OFF, 0, "Off")                                                               \
    X(OWT_WIRE_DAMPER_FORCE, 1, "Force")                                                           \
    X(OWT_WIRE_DAMPER_PASSIVE, 2, "Passive")                                                       \
    X(OWT_WIRE_DAMPER_SAFE, 3, "SafeState")

/* PitchCmd_Mode */
#define OWT_WIRE_PITCH_MODE_LIST(X)                                                                \
    X(OWT_WIRE_PITCH_COLLECTIVE, 0, "Collective")                                                  \
    X(OWT_WIRE_PITCH_INDIVIDUAL, 1, "Individual")

/* EmuStatus_Mode */
#define OWT_WIRE_EMU_MODE_LIST(X)                                                                  \
    X(OWT_WIRE_EMU_IDLE, 0, "Idle")                                                                \
    X(OWT_WIRE_EMU_REALTIME, 1, "RealTime")                                                        \
    X(OWT_WIRE_EMU_LOCKSTEP, 2, "LockStep")                                                        \
    X(OWT_WIRE_EMU_AFAP, 3, "AsFastAsPossible")                                                    \
    X(OWT_WIRE_EMU_SAFE, 4, "SafeState")

/* CtlHeartbeat_State */
#define OWT_WIRE_HEARTBEAT_LIST(X)                                                                 \
    X(OWT_WIRE_HB_INIT, 0, "Init")                                                                 \
    X(OWT_WIRE_HB_RUNNING, 1, "Running")                                                           \
    X(OWT_WIRE_HB_DEGRADED, 2, "Degraded")                                                         \
    X(OWT_WIRE_HB_FAULT, 3, "Fault")

/* EmuHeartbeat_State */
#define OWT_WIRE_EMU_STATE_LIST(X)                                                                 \
    X(OWT_WIRE_EMU_INIT, 0, "Init")                                                                \
    X(OWT_WIRE_EMU_READY, 1, "Ready")                                                              \
    X(OWT_WIRE_EMU_RUNNING, 2, "Running")                                                          \
    X(OWT_WIRE_EMU_SAFESTATE, 3, "Safe")                                                           \
    X(OWT_WIRE_EMU_STOPPED, 4, "Stopped")

/* EmuHeartbeat_Version: the version of the CAN matrix (the one entry of its VAL_ table, also
 * the DBC's VERSION "owt-hil N"); raised with every change of the matrix's contract */
#define OWT_WIRE_MATRIX_VERSION 2
#define OWT_WIRE_MATRIX_VERSION_LIST(X) X(OWT_WIRE_MATRIX_V, OWT_WIRE_MATRIX_VERSION, "owt-hil 2")

#define OWT_WIRE_ENUM_(name, value, label) name = (value),
enum owt_wire_damper_mode { OWT_WIRE_DAMPER_MODE_LIST(OWT_WIRE_ENUM_) };
enum owt_wire_pitch_mode { OWT_WIRE_PITCH_MODE_LIST(OWT_WIRE_ENUM_) };
enum owt_wire_emu_mode { OWT_WIRE_EMU_MODE_LIST(OWT_WIRE_ENUM_) };
enum owt_wire_heartbeat { OWT_WIRE_HEARTBEAT_LIST(OWT_WIRE_ENUM_) };
enum owt_wire_emu_state { OWT_WIRE_EMU_STATE_LIST(OWT_WIRE_ENUM_) };
#undef OWT_WIRE_ENUM_

#endif
