/* test_frame.c: DLC tables, frame_check, and the candump frame text against every vector of
 * tests/data/can/logs/candump-line-vectors.json (results of can-utils HEAD itself). */
#include <stdint.h>

#include "can/json_min.h"
#include "check.h"
#include "owt/err.h"
#include "owt/frame.h"

static void hex(char *out, const uint8_t *d, size_t n)
{
    static const char h[] = "0123456789ABCDEF";
    for (size_t i = 0; i < n; i++) {
        out[2 * i] = h[d[i] >> 4];
        out[2 * i + 1] = h[d[i] & 15];
    }
    out[2 * n] = 0;
}

static void test_tables(void)
{
    static const uint8_t lens[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
    for (unsigned dlc = 0; dlc < 16; dlc++) {
        CHECK_EQ_I64(frame_dlc2len((uint8_t)dlc), lens[dlc]);
        CHECK_EQ_I64(frame_len2dlc(lens[dlc]), dlc);
    }
    /* every length snaps up onto the next legal FD length (cansend's dlc2len(len2dlc(len))) */
    for (unsigned len = 0; len <= 64; len++) {
        uint8_t fd = frame_fd_len((uint8_t)len);
        CHECK(fd >= len);
        unsigned dlc = frame_len2dlc(fd);
        CHECK(dlc == 0 || frame_dlc2len((uint8_t)(dlc - 1)) < len);
    }
    CHECK_EQ_I64(frame_fd_len(9), 12);
    CHECK_EQ_I64(frame_fd_len(33), 48);
}

static void test_check(void)
{
    struct frame f;
    memset(&f, 0, sizeof f);
    f.id = 0x7FF;
    f.len = 8;
    CHECK_OK(frame_check(&f));
    f.id = 0x800;
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME);
    f.id = FRAME_EFF | 0x1FFFFFFF;
    CHECK_OK(frame_check(&f));
    f.len = 9;
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME);
    f.flags = FRAME_FD;
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME); /* 9 is not an FD length */
    f.len = 12;
    CHECK_OK(frame_check(&f));
    f.id |= FRAME_RTR;
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME); /* no remote frames in CAN FD */
    f.flags = FRAME_BRS;
    f.id = 0x100;
    f.len = 1;
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME); /* BRS on a classic frame */
    f.flags = 0;
    f.len = 8;
    f.len8_dlc = 13;
    CHECK_OK(frame_check(&f));
    f.len = 7;
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME);
    /* fuzz finding: an 8-digit id with bits 31 and 29 set parses (as can-utils) as an error
     * frame that also has FRAME_EFF; the writer cannot keep bit 31, so frame_check rejects it */
    CHECK_EQ_I64(frame_parse("ACCCCCC1#", &f), FRAME_KIND_CLASSIC);
    CHECK_EQ_I64(f.id, 0xACCCCCC1u);
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME);
    CHECK_EQ_I64(frame_parse("20000080#0000000000000000", &f), FRAME_KIND_CLASSIC);
    CHECK_OK(frame_check(&f));
}

static void test_vectors(void)
{
    char path[1024];
    struct jdoc d;
    CHECK(jload(&d, check_data_path(path, sizeof path, "can/logs/candump-line-vectors.json")) == 0);
    if (!d.n) {
        jfree(&d);
        return;
    }
    int fs = jget(&d, 0, "frame_strings");
    CHECK(fs >= 0);
    int count = 0, valid = 0;
    for (int v = fs >= 0 ? d.v[fs].first : -1; v >= 0; v = d.v[v].next) {
        const char *text = jstr(&d, v, "frame_string");
        int h = jget(&d, v, "can_utils_head");
        int want_valid = jbool(&d, h, "valid", 0);
        const char *type = jstr(&d, h, "type");
        struct frame f;
        int kind = frame_parse(text, &f);
        count++;
        if (want_valid && type && !strcmp(type, "XL")) {
            /* CAN XL is out of scope: documented as rejected */
            CHECK_(kind == 0, "%s: XL must be rejected", text);
            continue;
        }
        CHECK_(!!kind == want_valid, "%s: valid %d, expected %d", text, !!kind, want_valid);
        if (!kind || !want_valid)
            continue;
        valid++;
        CHECK_(kind == (type && !strcmp(type, "FD") ? FRAME_KIND_FD : FRAME_KIND_CLASSIC),
               "%s: kind %d", text, kind);
        uint32_t raw = (uint32_t)strtoul(jstr(&d, h, "can_id_raw"), NULL, 16);
        CHECK_(f.id == raw, "%s: id 0x%08X, expected 0x%08X", text, f.id, raw);
        CHECK_EQ_I64(f.len, strtol(jstr(&d, h, "len"), NULL, 10));
        const char *data = jstr(&d, h, "data");
        if (data) {
            char got[2 * FRAME_MAX_LEN + 1];
            hex(got, f.data, f.len);
            CHECK_STR(got, data);
        }
        const char *dlc = jstr(&d, h, "len8_dlc");
        CHECK_EQ_I64(f.len8_dlc, dlc ? strtol(dlc, NULL, 10) : 0);
        const char *fdf = jstr(&d, h, "fd_flags");
        if (fdf) {
            unsigned nib = (unsigned)strtoul(fdf, NULL, 16);
            CHECK_EQ_I64(!!(f.flags & FRAME_BRS), !!(nib & 1));
            CHECK_EQ_I64(!!(f.flags & FRAME_ESI), !!(nib & 2));
        }
        char out[FRAME_TEXT_MAX];
        int n = frame_format(out, sizeof out, &f);
        CHECK_STR(out, jstr(&d, h, "reprinted"));
        CHECK_EQ_I64(n, strlen(jstr(&d, h, "reprinted")));
        /* bounded writer: one byte short gives the needed length and an empty string */
        char small[FRAME_TEXT_MAX];
        CHECK_EQ_I64(frame_format(small, (size_t)n, &f), n);
        CHECK_EQ_I64(small[0], 0);
    }
    CHECK_EQ_I64(count, 45); /* README: 45 frame strings */
    CHECK(valid >= 35);
    jfree(&d);
}

static void test_roundtrip_fd64(void)
{
    struct frame f, g;
    memset(&f, 0, sizeof f);
    f.id = FRAME_EFF | 0x1ABCDEF0;
    f.flags = FRAME_FD | FRAME_BRS | FRAME_ESI;
    f.len = 64;
    for (int i = 0; i < 64; i++)
        f.data[i] = (uint8_t)(i * 37 + 1);
    char out[FRAME_TEXT_MAX];
    int n = frame_format(out, sizeof out, &f);
    CHECK_EQ_I64(n, 8 + 3 + 128); /* the worst case FRAME_TEXT_MAX is sized for */
    CHECK_EQ_I64(frame_parse(out, &g), FRAME_KIND_FD);
    CHECK(memcmp(&f, &g, sizeof f) == 0);
    /* whitespace ends the frame text (direction flag after it) */
    CHECK_EQ_I64(frame_parse("123#11 T", &g), FRAME_KIND_CLASSIC);
    CHECK_EQ_I64(g.len, 1);
    CHECK_EQ_I64(frame_parse_n("123#1122", 6, &g), FRAME_KIND_CLASSIC);
    CHECK_EQ_I64(g.len, 1);
}

/* issue 19: the undefined FD flag bit 0x8 is kept bit for bit (cansend 1F334455##F... sends
 * canfd_frame.flags 0x0F and candump prints ##F); it belongs to FD frames only */
static void test_fd_xflags(void)
{
    struct frame f;
    char out[FRAME_TEXT_MAX];
    CHECK_EQ_I64(frame_parse("1F334455##F0011", &f), FRAME_KIND_FD);
    CHECK_EQ_I64(f.flags, FRAME_FD | FRAME_BRS | FRAME_ESI);
    CHECK_EQ_I64(f.fd_xflags, 0x08);
    CHECK_OK(frame_check(&f));
    frame_format(out, sizeof out, &f);
    CHECK_STR(out, "1F334455##F0011");
    CHECK_EQ_I64(frame_parse("123##8AA", &f), FRAME_KIND_FD);
    CHECK_EQ_I64(f.flags, FRAME_FD);
    CHECK_EQ_I64(f.fd_xflags, 0x08);
    frame_format(out, sizeof out, &f);
    CHECK_STR(out, "123##CAA"); /* FDF added as can-utils HEAD writes it, bit 3 kept */
    CHECK_EQ_I64(frame_parse("123##7AA", &f), FRAME_KIND_FD);
    CHECK_EQ_I64(f.fd_xflags, 0);
    /* bits from a socket (0x10..0x80) pass frame_check; on a classic frame, or a bit with a
     * FRAME_* meaning, they do not */
    f.fd_xflags = 0xF8;
    CHECK_OK(frame_check(&f));
    f.fd_xflags = 0x04;
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME);
    CHECK_EQ_I64(frame_parse("123#AA", &f), FRAME_KIND_CLASSIC);
    f.fd_xflags = 0x08;
    CHECK_EQ_I64(frame_check(&f), OWT_E_BADFRAME);
}

int main(void)
{
    test_tables();
    test_check();
    test_vectors();
    test_roundtrip_fd64();
    test_fd_xflags();
    return CHECK_DONE();
}
