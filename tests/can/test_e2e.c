/* test_e2e.c: CRC-8 SAE J1850 against its published check value and a bitwise reference,
 * payload coverage (every single-bit error and a wrong data id are caught), and the
 * alive-counter classification. */
#include "check.h"
#include "owt/dbc.h"
#include "owt/e2e.h"
#include "owt/err.h"
#include "owt/frame.h"

/* Bit-at-a-time reference of the same CRC (poly 0x1D, init 0xFF, xor-out 0xFF). */
static uint8_t crc_ref(const uint8_t *p, size_t n)
{
    uint8_t c = 0xFF;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int b = 0; b < 8; b++)
            c = (uint8_t)((c & 0x80) ? (c << 1) ^ 0x1D : c << 1);
    }
    return (uint8_t)(c ^ 0xFF);
}

static void test_crc(void)
{
    /* SAE J1850 check value (AUTOSAR CRC library spec, "123456789" -> 0x4B) */
    CHECK_EQ_I64(owt_e2e_crc8((const uint8_t *)"123456789", 9), 0x4B);
    /* AUTOSAR SWS_CRCLibrary table of CRC8 results: 00 00 00 00 -> 0x59, F2 01 83 -> 0x37,
     * 0F AA 00 55 -> 0x79, 00 FF 55 11 -> 0xB8, 33 22 55 AA BB CC DD EE FF -> 0xCB,
     * 92 6B 55 -> 0x8C, FF FF FF FF -> 0x74 */
    static const uint8_t v1[] = {0, 0, 0, 0}, v2[] = {0xF2, 0x01, 0x83},
                         v3[] = {0x0F, 0xAA, 0x00, 0x55};
    static const uint8_t v4[] = {0x00, 0xFF, 0x55, 0x11},
                         v5[] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
    static const uint8_t v6[] = {0x92, 0x6B, 0x55}, v7[] = {0xFF, 0xFF, 0xFF, 0xFF};
    CHECK_EQ_I64(owt_e2e_crc8(v1, 4), 0x59);
    CHECK_EQ_I64(owt_e2e_crc8(v2, 3), 0x37);
    CHECK_EQ_I64(owt_e2e_crc8(v3, 4), 0x79);
    CHECK_EQ_I64(owt_e2e_crc8(v4, 4), 0xB8);
    CHECK_EQ_I64(owt_e2e_crc8(v5, 9), 0xCB);
    CHECK_EQ_I64(owt_e2e_crc8(v6, 3), 0x8C);
    CHECK_EQ_I64(owt_e2e_crc8(v7, 4), 0x74);
    uint8_t buf[64];
    for (int i = 0; i < 64; i++)
        buf[i] = (uint8_t)(i * 73 + 5);
    for (size_t n = 0; n <= 64; n++)
        CHECK_EQ_I64(owt_e2e_crc8(buf, n), crc_ref(buf, n));
    /* coverage: data id low, high, then the payload without the CRC byte */
    uint8_t p[8] = {1, 2, 3, 0xEE, 5, 6, 7, 8};
    uint8_t ref[9] = {0x34, 0x12, 1, 2, 3, 5, 6, 7, 8};
    CHECK_EQ_I64(owt_e2e_payload_crc(0x1234, p, 8, 3), crc_ref(ref, 9));
}

static const char dbc_text[] = "BO_ 291 Cmd: 8 CTL\n"
                               " SG_ Cmd_CRC : 0|8@1+ (1,0) [0|255] \"\" EMU\n"
                               " SG_ Cmd_Counter : 8|4@1+ (1,0) [0|15] \"\" EMU\n"
                               " SG_ Cmd_Value : 16|16@1- (0.01,0) [-300|300] \"deg\" EMU\n"
                               "BO_ 2147484160 Ext: 8 CTL\n"
                               " SG_ Ext_CRC : 63|8@0+ (1,0) [0|255] \"\" EMU\n"
                               " SG_ Ext_Counter : 0|4@1+ (1,0) [0|15] \"\" EMU\n"
                               "BO_ 292 Bad: 8 CTL\n"
                               " SG_ Bad_CRC : 3|8@1+ (1,0) [0|255] \"\" EMU\n"
                               " SG_ Bad_Counter : 8|4@1+ (1,0) [0|15] \"\" EMU\n";

static void test_layout(void)
{
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    CHECK_OK(owt_dbc_parse(dbc_text, sizeof dbc_text - 1, "e2e.dbc", &db, &d));
    if (!db)
        return;
    struct owt_e2e_layout lo;
    const struct owt_dbc_message *m = owt_dbc_find_message(db, "Cmd");
    CHECK_OK(owt_e2e_layout(m, &lo));
    CHECK_EQ_I64(lo.crc_byte, 0);
    CHECK_EQ_I64(lo.data_id, 291);
    uint8_t data[8] = {0};
    CHECK_OK(owt_dbc_encode(owt_dbc_find_signal(m, "Cmd_Value"), data, 8, 12.34, NULL));
    owt_e2e_protect(&lo, data, 9);
    uint8_t c = 0;
    CHECK_OK(owt_e2e_verify(&lo, data, 8, &c));
    CHECK_EQ_I64(c, 9);
    CHECK_EQ_I64(data[1] & 0x0F, 9);
    /* every single-bit error anywhere in the 8 bytes is detected (CRC-8 has Hamming
     * distance >= 2 for any length) */
    int caught = 0;
    for (int bit = 0; bit < 64; bit++) {
        data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        caught += owt_e2e_verify(&lo, data, 8, NULL) == OWT_E_CRC;
        data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    }
    CHECK_EQ_I64(caught, 64);
    /* the same payload on another id fails: the data id is covered */
    struct owt_e2e_layout other = lo;
    other.data_id = 292;
    CHECK_EQ_I64(owt_e2e_verify(&other, data, 8, NULL), OWT_E_CRC);
    CHECK_EQ_I64(owt_e2e_verify(&lo, data, 7, NULL), OWT_E_RANGE);

    m = owt_dbc_find_message(db, "Ext");
    CHECK_OK(owt_e2e_layout(m, &lo));
    CHECK_EQ_I64(lo.crc_byte, 7); /* Motorola start 63 = MSB of byte 7 */
    CHECK_EQ_I64(lo.data_id, (0x200 & 0xFFFF) ^ 0);
    CHECK_EQ_I64(owt_e2e_data_id(FRAME_EFF | 0x18FF0001u), 0x0001 ^ 0x18FF);
    CHECK_EQ_I64(owt_e2e_layout(owt_dbc_find_message(db, "Bad"), &lo), OWT_E_PARSE);
    owt_dbc_free(&db);
}

static void test_counter(void)
{
    struct owt_e2e_rx st;
    unsigned lost = 99;
    owt_e2e_rx_init(&st, 3);
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 14, &lost), OWT_E2E_INITIAL);
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 15, &lost), OWT_E2E_OK);
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 0, &lost), OWT_E2E_OK); /* wraps 15 -> 0 */
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 0, &lost), OWT_E2E_REPEATED);
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 2, &lost), OWT_E2E_LOST);
    CHECK_EQ_I64(lost, 1);
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 5, &lost), OWT_E2E_LOST);
    CHECK_EQ_I64(lost, 2);
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 9, &lost), OWT_E2E_WRONG); /* jump of 4 > 3 */
    CHECK_EQ_I64(lost, 0);
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 10, &lost), OWT_E2E_OK);   /* resynchronised */
    CHECK_EQ_I64(owt_e2e_rx_check(&st, 9, &lost), OWT_E2E_WRONG); /* going back is 15 ahead */
    /* exhaustive: from every last value, every received value classifies by delta */
    for (unsigned last = 0; last < 16; last++)
        for (unsigned c = 0; c < 16; c++) {
            owt_e2e_rx_init(&st, 3);
            owt_e2e_rx_check(&st, (uint8_t)last, NULL);
            unsigned delta = (c - last) & 15u;
            enum owt_e2e_status want = delta == 0   ? OWT_E2E_REPEATED
                                       : delta == 1 ? OWT_E2E_OK
                                       : delta <= 3 ? OWT_E2E_LOST
                                                    : OWT_E2E_WRONG;
            CHECK_EQ_I64(owt_e2e_rx_check(&st, (uint8_t)c, &lost), want);
        }
    CHECK_STR(owt_e2e_status_name(OWT_E2E_LOST), "lost");
}

int main(void)
{
    test_crc();
    test_layout();
    test_counter();
    return CHECK_DONE();
}
