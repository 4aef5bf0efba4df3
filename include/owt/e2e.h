/* e2e.h: end-to-end protection of CAN payloads: CRC-8 SAE J1850 and a 4-bit alive counter.
 *
 * Every sensor and command frame of the CAN matrix carries two signals, `<Msg>_Counter`
 * (4 bits, 0..15, +1 per transmission, wrapping) and `<Msg>_CRC` (8 bits, one whole byte).
 *
 * CRC coverage (AUTOSAR E2E Profile 1 "both bytes" style, kept simple): the CRC-8 SAE J1850
 * (polynomial 0x1D, initial value 0xFF, final XOR 0xFF, no reflection; check value of the
 * ASCII string "123456789" = 0x4B) is computed over
 *     data_id low byte, data_id high byte, then payload bytes 0..len-1 in order, skipping
 *     the CRC byte itself,
 * where len is the frame's payload length (the message size of the DBC) and data_id is
 * owt_e2e_data_id(frame id): the 11-bit id itself, or for 29-bit ids the low 16 bits XOR
 * the high 13 bits. The counter is inside the covered bytes, so a corrupted counter is
 * caught by the CRC too. Including the id means a frame copied onto another id fails.
 *
 * All functions are RT-safe (no allocation, bounded work). */
#ifndef OWT_E2E_H
#define OWT_E2E_H

#include <stddef.h>
#include <stdint.h>

#include "owt/dbc.h"

/* CRC-8 SAE J1850 of p[0..n) (init 0xFF, xor-out 0xFF). */
uint8_t owt_e2e_crc8(const uint8_t *p, size_t n);
/* Running form: crc = owt_e2e_crc8_update(0xFF, ...) ... final ^ 0xFF. */
uint8_t owt_e2e_crc8_update(uint8_t crc, const uint8_t *p, size_t n);

/* 16-bit data id of a frame id (FRAME_EFF and other flag bits ignored). */
uint16_t owt_e2e_data_id(uint32_t frame_id);
/* CRC of a payload as described above; crc_byte is the index of the CRC byte (< len). */
uint8_t owt_e2e_payload_crc(uint16_t data_id, const uint8_t *data, size_t len, size_t crc_byte);

/* Where a message keeps its counter and CRC (found by name in the DBC). */
struct owt_e2e_layout {
    const struct owt_dbc_signal *counter; /* <Msg>_Counter, 4 bits */
    const struct owt_dbc_signal *crc;     /* <Msg>_CRC, 8 bits, byte aligned */
    uint8_t crc_byte;                     /* payload index of the CRC byte */
    uint8_t len;                          /* covered payload length = message size */
    uint16_t data_id;
};
/* Fill lo for m. OWT_E_NOTFOUND when m has no <short_name>_Counter or _CRC signal;
 * OWT_E_PARSE when the counter is not 4 bits or the CRC not one whole byte. Borrowed
 * pointers: the database must outlive lo. */
int owt_e2e_layout(const struct owt_dbc_message *m, struct owt_e2e_layout *lo);
/* Write counter (low 4 bits) and then the CRC into data (len >= lo->len). */
void owt_e2e_protect(const struct owt_e2e_layout *lo, uint8_t *data, uint8_t counter);
/* 0 when the CRC matches (then *counter, may be NULL, is the frame's counter), OWT_E_CRC
 * when it does not, OWT_E_RANGE when len < lo->len. */
int owt_e2e_verify(const struct owt_e2e_layout *lo, const uint8_t *data, size_t len,
                   uint8_t *counter);

/* Alive-counter supervision on the receiving side. */
enum owt_e2e_status {
    OWT_E2E_INITIAL = 0, /* first frame seen: nothing to compare with */
    OWT_E2E_OK,          /* counter advanced by 1 */
    OWT_E2E_REPEATED,    /* same counter as the last accepted frame */
    OWT_E2E_LOST,        /* advanced by 2..max_delta: *lost = delta - 1 frames missing */
    OWT_E2E_WRONG,       /* advanced by more than max_delta (or went back) */
};
struct owt_e2e_rx {
    uint8_t last;      /* last accepted counter */
    uint8_t have;      /* 0 until the first frame */
    uint8_t max_delta; /* largest accepted jump, 1..15 (0 is treated as 1) */
};
/* Initialise st with the given max_delta (e.g. 3: up to two frames may be lost). */
void owt_e2e_rx_init(struct owt_e2e_rx *st, uint8_t max_delta);
/* Classify counter (low 4 bits used) against st and update st: OK/LOST/WRONG/INITIAL take the
 * new counter as reference (WRONG resynchronises, so the next in-sequence frame is OK again);
 * REPEATED leaves st unchanged. *lost (may be NULL) = frames missing for LOST, else 0. */
enum owt_e2e_status owt_e2e_rx_check(struct owt_e2e_rx *st, uint8_t counter, unsigned *lost);
/* The same after gap frames of this message were received and rejected (their CRC failed)
 * since the last accepted one: each of them carried a counter, so the accepted jump grows to
 * max_delta + gap (resynchronisation: after 15 - max_delta or more bad frames any new counter
 * is accepted, as AUTOSAR E2E receivers accept the first good frame after an error run). A
 * repeated counter stays REPEATED. gap 0 is owt_e2e_rx_check(). */
enum owt_e2e_status owt_e2e_rx_check_gap(struct owt_e2e_rx *st, uint8_t counter, unsigned gap,
                                         unsigned *lost);
const char *owt_e2e_status_name(enum owt_e2e_status s);

#endif
