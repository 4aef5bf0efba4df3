/* e2e.c: CRC-8 SAE J1850 by table lookup and the alive-counter supervision of e2e.h.
 * The table is the polynomial 0x1D shifted through 8 rounds per index (MSB first); the
 * test recomputes it bit by bit and checks the "123456789" check value 0x4B. */
#include "owt/e2e.h"

#include <string.h>

#include "owt/err.h"
#include "owt/frame.h"

/* CRC-8 table for polynomial 0x1D (MSB first): t[i] = i shifted through 8 rounds. */
static const uint8_t crc8_tab[256] = {
    0x00, 0x1D, 0x3A, 0x27, 0x74, 0x69, 0x4E, 0x53, 0xE8, 0xF5, 0xD2, 0xCF, 0x9C, 0x81, 0xA6, 0xBB,
    0xCD, 0xD0, 0xF7, 0xEA, 0xB9, 0xA4, 0x83, 0x9E, 0x25, 0x38, 0x1F, 0x02, 0x51, 0x4C, 0x6B, 0x76,
    0x87, 0x9A, 0xBD, 0xA0, 0xF3, 0xEE, 0xC9, 0xD4, 0x6F, 0x72, 0x55, 0x48, 0x1B, 0x06, 0x21, 0x3C,
    0x4A, 0x57, 0x70, 0x6D, 0x3E, 0x23, 0x04, 0x19, 0xA2, 0xBF, 0x98, 0x85, 0xD6, 0xCB, 0xEC, 0xF1,
    0x13, 0x0E, 0x29, 0x34, 0x67, 0x7A, 0x5D, 0x40, 0xFB, 0xE6, 0xC1, 0xDC, 0x8F, 0x92, 0xB5, 0xA8,
    0xDE, 0xC3, 0xE4, 0xF9, 0xAA, 0xB7, 0x90, 0x8D, 0x36, 0x2B, 0x0C, 0x11, 0x42, 0x5F, 0x78, 0x65,
    0x94, 0x89, 0xAE, 0xB3, 0xE0, 0xFD, 0xDA, 0xC7, 0x7C, 0x61, 0x46, 0x5B, 0x08, 0x15, 0x32, 0x2F,
    0x59, 0x44, 0x63, 0x7E, 0x2D, 0x30, 0x17, 0x0A, 0xB1, 0xAC, 0x8B, 0x96, 0xC5, 0xD8, 0xFF, 0xE2,
    0x26, 0x3B, 0x1C, 0x01, 0x52, 0x4F, 0x68, 0x75, 0xCE, 0xD3, 0xF4, 0xE9, 0xBA, 0xA7, 0x80, 0x9D,
    0xEB, 0xF6, 0xD1, 0xCC, 0x9F, 0x82, 0xA5, 0xB8, 0x03, 0x1E, 0x39, 0x24, 0x77, 0x6A, 0x4D, 0x50,
    0xA1, 0xBC, 0x9B, 0x86, 0xD5, 0xC8, 0xEF, 0xF2, 0x49, 0x54, 0x73, 0x6E, 0x3D, 0x20, 0x07, 0x1A,
    0x6C, 0x71, 0x56, 0x4B, 0x18, 0x05, 0x22, 0x3F, 0x84, 0x99, 0xBE, 0xA3, 0xF0, 0xED, 0xCA, 0xD7,
    0x35, 0x28, 0x0F, 0x12, 0x41, 0x5C, 0x7B, 0x66, 0xDD, 0xC0, 0xE7, 0xFA, 0xA9, 0xB4, 0x93, 0x8E,
    0xF8, 0xE5, 0xC2, 0xDF, 0x8C, 0x91, 0xB6, 0xAB, 0x10, 0x0D, 0x2A, 0x37, 0x64, 0x79, 0x5E, 0x43,
    0xB2, 0xAF, 0x88, 0x95, 0xC6, 0xDB, 0xFC, 0xE1, 0x5A, 0x47, 0x60, 0x7D, 0x2E, 0x33, 0x14, 0x09,
    0x7F, 0x62, 0x45, 0x58, 0x0B, 0x16, 0x31, 0x2C, 0x97, 0x8A, 0xAD, 0xB0, 0xE3, 0xFE, 0xD9, 0xC4,
};

uint8_t owt_e2e_crc8_update(uint8_t crc, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        crc = crc8_tab[crc ^ p[i]];
    return crc;
}

uint8_t owt_e2e_crc8(const uint8_t *p, size_t n)
{
    return (uint8_t)(owt_e2e_crc8_update(0xFF, p, n) ^ 0xFF);
}

uint16_t owt_e2e_data_id(uint32_t frame_id)
{
    if (frame_id & FRAME_EFF)
        return (uint16_t)((frame_id & 0xFFFFu) ^ ((frame_id >> 16) & 0x1FFFu));
    return (uint16_t)(frame_id & FRAME_SFF_MASK);
}

uint8_t owt_e2e_payload_crc(uint16_t data_id, const uint8_t *data, size_t len, size_t crc_byte)
{
    uint8_t id[2] = {(uint8_t)(data_id & 0xFF), (uint8_t)(data_id >> 8)};
    uint8_t c = owt_e2e_crc8_update(0xFF, id, 2);
    if (crc_byte < len) {
        c = owt_e2e_crc8_update(c, data, crc_byte);
        c = owt_e2e_crc8_update(c, data + crc_byte + 1, len - crc_byte - 1);
    } else {
        c = owt_e2e_crc8_update(c, data, len);
    }
    return (uint8_t)(c ^ 0xFF);
}

static const struct owt_dbc_signal *find_suffix(const struct owt_dbc_message *m, const char *suffix)
{
    size_t a = strlen(m->short_name), b = strlen(suffix);
    for (size_t i = 0; i < m->n_signals; i++) {
        const char *n = m->signals[i].short_name;
        if (strlen(n) == a + b && !memcmp(n, m->short_name, a) && !strcmp(n + a, suffix))
            return &m->signals[i];
    }
    return NULL;
}

int owt_e2e_layout(const struct owt_dbc_message *m, struct owt_e2e_layout *lo)
{
    memset(lo, 0, sizeof *lo);
    const struct owt_dbc_signal *cnt = find_suffix(m, "_Counter"), *crc = find_suffix(m, "_CRC");
    if (!cnt || !crc)
        return OWT_E_NOTFOUND;
    if (cnt->length_bit != 4 || cnt->is_muxed || cnt->valtype != OWT_DBC_INTEGER)
        return OWT_E_PARSE;
    /* a whole byte: Intel starts at bit 0 of the byte, Motorola at bit 7 (its MSB) */
    unsigned want = crc->order == OWT_DBC_INTEL ? 0u : 7u;
    if (crc->length_bit != 8 || crc->start_bit % 8u != want || crc->is_muxed ||
        crc->last_byte >= m->size_B || cnt->last_byte >= m->size_B)
        return OWT_E_PARSE;
    lo->counter = cnt;
    lo->crc = crc;
    lo->crc_byte = (uint8_t)(crc->start_bit / 8u);
    lo->len = m->size_B;
    lo->data_id = owt_e2e_data_id(m->id);
    return 0;
}

void owt_e2e_protect(const struct owt_e2e_layout *lo, uint8_t *data, uint8_t counter)
{
    owt_dbc_put_raw(lo->counter, data, lo->len, counter & 0x0Fu);
    data[lo->crc_byte] = owt_e2e_payload_crc(lo->data_id, data, lo->len, lo->crc_byte);
}

int owt_e2e_verify(const struct owt_e2e_layout *lo, const uint8_t *data, size_t len,
                   uint8_t *counter)
{
    if (len < lo->len)
        return OWT_E_RANGE;
    if (data[lo->crc_byte] != owt_e2e_payload_crc(lo->data_id, data, lo->len, lo->crc_byte))
        return OWT_E_CRC;
    if (counter) {
        uint64_t raw = 0;
        owt_dbc_get_raw(lo->counter, data, len, &raw);
        *counter = (uint8_t)raw;
    }
    return 0;
}

void owt_e2e_rx_init(struct owt_e2e_rx *st, uint8_t max_delta)
{
    st->last = 0;
    st->have = 0;
    st->max_delta = max_delta < 1 ? 1 : max_delta > 15 ? 15 : max_delta;
}

enum owt_e2e_status owt_e2e_rx_check(struct owt_e2e_rx *st, uint8_t counter, unsigned *lost)
{
    counter &= 0x0Fu;
    if (lost)
        *lost = 0;
    if (!st->have) {
        st->have = 1;
        st->last = counter;
        return OWT_E2E_INITIAL;
    }
    unsigned delta = (unsigned)(counter - st->last) & 0x0Fu;
    unsigned maxd = st->max_delta ? st->max_delta : 1u;
    if (delta == 0)
        return OWT_E2E_REPEATED;
    st->last = counter;
    if (delta == 1)
        return OWT_E2E_OK;
    if (delta <= maxd) {
        if (lost)
            *lost = delta - 1;
        return OWT_E2E_LOST;
    }
    return OWT_E2E_WRONG;
}

enum owt_e2e_status owt_e2e_rx_check_gap(struct owt_e2e_rx *st, uint8_t counter, unsigned gap,
                                         unsigned *lost)
{
    if (!gap || !st->have)
        return owt_e2e_rx_check(st, counter, lost);
    counter &= 0x0Fu;
    if (lost)
        *lost = 0;
    unsigned delta = (unsigned)(counter - st->last) & 0x0Fu;
    unsigned maxd = st->max_delta ? st->max_delta : 1u;
    if (delta == 0)
        return OWT_E2E_REPEATED; /* most likely the frame again (a re-send) */
    st->last = counter;
    if (delta == 1)
        return OWT_E2E_OK;
    if (delta <= maxd + gap) { /* the gap frames carried counters too */
        if (lost)
            *lost = delta - 1;
        return OWT_E2E_LOST;
    }
    return OWT_E2E_WRONG;
}

const char *owt_e2e_status_name(enum owt_e2e_status s)
{
    switch (s) {
    case OWT_E2E_INITIAL:
        return "initial";
    case OWT_E2E_OK:
        return "ok";
    case OWT_E2E_REPEATED:
        return "repeated";
    case OWT_E2E_LOST:
        return "lost";
    case OWT_E2E_WRONG:
        return "wrong";
    }
    return "?";
}
