// SPDX-License-Identifier: Apache-2.0
/*
 * test_vd402_sdo.c - the SDO server of the virtual CiA 402 drive
 * (tools/vdrive/vd402_sdo.c, vd402_od.c) on recorded byte sequences:
 * expedited and segmented transfers, and every refusal with its abort code.
 */
#include "vd402_test_util.h"

static char g_name[VD402_STRING_MAX + 1u];

/* A drive whose 0x1008 is len characters 'a', 'b', ... */
static void boot_with_name(uint32_t len)
{
    for (uint32_t i = 0; i < len; ++i) {
        g_name[i] = (char)('a' + (char)(i % 26u));
    }
    g_name[len] = '\0';
    vd402_cfg_t cfg;
    vd402_cfg_default(&cfg, NODE);
    cfg.device_name = g_name;
    drive_boot_cfg(&cfg);
}

/* A segmented upload of index:sub: checks every segment, returns the bytes. */
static uint32_t upload_segmented(uint16_t index, uint8_t sub, uint8_t *buf)
{
    SDO(0x40, (uint8_t)index, (uint8_t)(index >> 8), sub, 0, 0, 0, 0);
    assert_int_equal(g_out.frame[0].data[0], 0x41); /* segmented, size indicated */
    const uint32_t size = fja_co_get_u32(&g_out.frame[0].data[4]);
    uint32_t pos = 0u;
    uint8_t t = 0u;
    for (;;) {
        SDO((uint8_t)(0x60u | (t << 4)), 0, 0, 0, 0, 0, 0, 0);
        const uint8_t c = g_out.frame[0].data[0];
        assert_int_equal(c >> 5, 0);        /* upload segment response */
        assert_int_equal((c >> 4) & 1u, t); /* its toggle answers ours */
        const uint32_t n = 7u - ((c >> 1) & 7u);
        memcpy(buf + pos, &g_out.frame[0].data[1], n);
        for (uint32_t i = 1u + n; i < 8u; ++i) {
            assert_int_equal(g_out.frame[0].data[i], 0);
        }
        pos += n;
        t ^= 1u;
        if ((c & 1u) != 0u) {
            break;
        }
        assert_int_equal(n, 7);
        assert_true(pos < size);
    }
    assert_int_equal(pos, size);
    return size;
}

/* A segmented download of len bytes to index:sub; 0 or the abort code. */
static uint32_t download_segmented(uint16_t index, uint8_t sub, const uint8_t *data, uint32_t len)
{
    SDO(0x21, (uint8_t)index, (uint8_t)(index >> 8), sub, (uint8_t)len, (uint8_t)(len >> 8), 0, 0);
    if (g_out.frame[0].data[0] != 0x60u) {
        return answer_abort();
    }
    uint32_t pos = 0u;
    uint8_t t = 0u;
    while (pos < len || len == 0u) {
        const uint32_t n = len - pos > 7u ? 7u : len - pos;
        const bool last = pos + n == len;
        fja_co_frame_t f;
        fja_co_frame_clear(&f, SDO_REQ, 8u);
        f.data[0] = (uint8_t)((t << 4) | ((7u - n) << 1) | (last ? 1u : 0u));
        memcpy(&f.data[1], data + pos, n);
        offer(&f);
        assert_int_equal(g_out.n, 1);
        if (g_out.frame[0].data[0] == 0x80u) {
            return answer_abort();
        }
        assert_co_frame(g_out.frame[0], SDO_RSP, (uint8_t)(0x20u | (t << 4)), 0, 0, 0, 0, 0, 0, 0);
        pos += n;
        t ^= 1u;
        if (last) {
            break;
        }
    }
    return 0u;
}

static void test_vd402_sdo_expedited_upload_of_each_size(void **state)
{
    (void)state;
    drive_boot();
    SDO(0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0);
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00);
    SDO(0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0);
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x4B, 0x41, 0x60, 0x00, 0x40, 0x02, 0x00, 0x00);
    SDO(0x40, 0x18, 0x10, 0x00, 0, 0, 0, 0);
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x4F, 0x18, 0x10, 0x00, 0x04, 0x00, 0x00, 0x00);
    assert_int_equal(read_exp(0x1014, 0), 0x80u + NODE);
    assert_int_equal(read_exp(0x1018, 2), 0x402u);
}

static void test_vd402_sdo_expedited_download_and_read_back(void **state)
{
    (void)state;
    drive_boot();
    offer(CO_PFRAME(SDO_REQ, 0x2B, 0x17, 0x10, 0x00, 0xE8, 0x03, 0x00, 0x00));
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0);
    assert_int_equal(read_exp(0x1017, 0), 1000u);
    /* size not indicated: the object's size */
    offer(CO_PFRAME(SDO_REQ, 0x22, 0x06, 0x10, 0x00, 0x10, 0x27, 0x00, 0x00));
    assert_int_equal(g_out.frame[0].data[0], 0x60);
    assert_int_equal(read_exp(0x1006, 0), 10000u);
    assert_int_equal(write_exp(0x6071, 0, (uint16_t)-250, 2), 0u);
    assert_int_equal(read_exp(0x6071, 0), 0xFF06u);
}

static void test_vd402_sdo_segmented_upload_of_7_8_100_bytes(void **state)
{
    (void)state;
    static const uint32_t k_len[] = {7u, 8u, 100u};
    for (size_t k = 0; k < 3u; ++k) {
        boot_with_name(k_len[k]);
        uint8_t buf[VD402_STRING_MAX];
        assert_int_equal(upload_segmented(0x1008, 0, buf), k_len[k]);
        assert_memory_equal(buf, g_name, k_len[k]);
    }
}

static void test_vd402_sdo_one_byte_string_is_uploaded_expedited(void **state)
{
    (void)state;
    boot_with_name(1u);
    SDO(0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0);
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x4F, 0x08, 0x10, 0x00, 'a', 0, 0, 0);
}

static void test_vd402_sdo_segmented_download_of_1_7_8_100_bytes(void **state)
{
    (void)state;
    static const uint32_t k_len[] = {1u, 7u, 8u, 100u};
    for (size_t k = 0; k < 4u; ++k) {
        drive_boot();
        uint8_t data[VD402_STRING_MAX];
        for (uint32_t i = 0; i < k_len[k]; ++i) {
            data[i] = (uint8_t)('A' + (i * 7u) % 26u);
        }
        assert_int_equal(download_segmented(0x2000, 0, data, k_len[k]), 0u);
        assert_int_equal(strlen(g_d.label), k_len[k]);
        uint8_t back[VD402_STRING_MAX];
        if (k_len[k] <= 4u) {
            SDO(0x40, 0x00, 0x20, 0x00, 0, 0, 0, 0);
            assert_int_equal(g_out.frame[0].data[0], 0x43 | ((4u - k_len[k]) << 2));
            memcpy(back, &g_out.frame[0].data[4], k_len[k]);
        } else {
            assert_int_equal(upload_segmented(0x2000, 0, back), k_len[k]);
        }
        assert_memory_equal(back, data, k_len[k]);
    }
}

static void test_vd402_sdo_segmented_download_to_a_number(void **state)
{
    (void)state;
    drive_boot();
    const uint8_t v[4] = {0x20, 0x4E, 0x00, 0x00};
    assert_int_equal(download_segmented(0x6087, 0, v, 4u), 0u);
    assert_int_equal(read_exp(0x6087, 0), 20000u);
}

static void test_vd402_sdo_refuses_unknown_object_and_subindex(void **state)
{
    (void)state;
    drive_boot();
    SDO(0x40, 0x02, 0x70, 0x00, 0, 0, 0, 0);
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x80, 0x02, 0x70, 0x00, 0x00, 0x00, 0x02, 0x06);
    assert_int_equal(write_exp(0x7002, 0, 1, 1), FJA_CO_SDO_ABORT_NO_OBJECT);
    assert_int_equal(read_abort(0x1018, 5), FJA_CO_SDO_ABORT_NO_SUBINDEX);
    assert_int_equal(read_abort(0x6040, 1), FJA_CO_SDO_ABORT_NO_SUBINDEX);
    assert_int_equal(write_exp(0x1018, 9, 1, 4), FJA_CO_SDO_ABORT_NO_SUBINDEX);
}

static void test_vd402_sdo_refuses_read_only_write_and_write_only_read(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x1000, 0, 0, 4), FJA_CO_SDO_ABORT_READ_ONLY);
    assert_int_equal(write_exp(0x1018, 0, 2, 1), FJA_CO_SDO_ABORT_READ_ONLY); /* const */
    assert_int_equal(write_exp(0x6041, 0, 0x27, 2), FJA_CO_SDO_ABORT_READ_ONLY);
    assert_int_equal(write_exp(0x6064, 0, 0, 4), FJA_CO_SDO_ABORT_READ_ONLY);
    assert_int_equal(download_segmented(0x1008, 0, (const uint8_t *)"renamed", 7u),
                     FJA_CO_SDO_ABORT_READ_ONLY);
    assert_int_equal(g_d.statusword, 0x0240u); /* unchanged */
    assert_int_equal(read_abort(0x2001, 0), FJA_CO_SDO_ABORT_WRITE_ONLY);
}

static void test_vd402_sdo_refuses_a_mode_it_lacks(void **state)
{
    (void)state;
    drive_boot();
    static const int8_t k_modes[] = {0, 1, 3, 4, 6, 8, 9, 11, -1};
    for (size_t i = 0; i < sizeof k_modes; ++i) {
        assert_int_equal(write_exp(0x6060, 0, (uint8_t)k_modes[i], 1),
                         FJA_CO_SDO_ABORT_VALUE_RANGE);
    }
    assert_int_equal(read_exp(0x6061, 0), 0u);
    assert_int_equal(write_exp(0x6060, 0, 10, 1), 0u);
    assert_int_equal(read_exp(0x6061, 0), 10u);
    assert_int_equal(write_exp(0x605A, 0, 3, 2), FJA_CO_SDO_ABORT_VALUE_RANGE);
    assert_int_equal(write_exp(0x6076, 0, 0, 4), FJA_CO_SDO_ABORT_VALUE_RANGE);
    assert_int_equal(write_exp(0x1005, 0, 0x40000080u, 4), FJA_CO_SDO_ABORT_VALUE_RANGE);
    assert_int_equal(read_exp(0x1005, 0), 0x80u);
}

static void test_vd402_sdo_refuses_length_mismatches(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x1006, 0, 5, 2), FJA_CO_SDO_ABORT_LENGTH_LOW);
    assert_int_equal(write_exp(0x1017, 0, 5, 4), FJA_CO_SDO_ABORT_LENGTH_HIGH);
    assert_int_equal(write_exp(0x6060, 0, 10, 2), FJA_CO_SDO_ABORT_LENGTH_HIGH);
    assert_int_equal(read_exp(0x1017, 0), 0u);
    /* segmented: size announced above the object's */
    uint8_t big[VD402_STRING_MAX + 1u];
    memset(big, 'x', sizeof big);
    assert_int_equal(download_segmented(0x2000, 0, big, 101u), FJA_CO_SDO_ABORT_LENGTH_HIGH);
    assert_int_equal(download_segmented(0x1006, 0, big, 2u), FJA_CO_SDO_ABORT_LENGTH_LOW);
    /* the last segment ends short of the size announced */
    SDO(0x21, 0x00, 0x20, 0x00, 10, 0, 0, 0);
    assert_int_equal(g_out.frame[0].data[0], 0x60);
    SDO(0x01, 'a', 'b', 'c', 'd', 'e', 'f', 'g'); /* 7 bytes, last */
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x80, 0x00, 0x20, 0x00, 0x10, 0x00, 0x07, 0x06);
    /* more segments than announced */
    SDO(0x21, 0x00, 0x20, 0x00, 3, 0, 0, 0);
    SDO(0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g');
    assert_int_equal(answer_abort(), FJA_CO_SDO_ABORT_LENGTH_HIGH);
    assert_int_equal(strlen(g_d.label), 0u); /* nothing written */
}

static void test_vd402_sdo_refuses_toggle_errors(void **state)
{
    (void)state;
    drive_boot();
    SDO(0x21, 0x00, 0x20, 0x00, 14, 0, 0, 0);
    SDO(0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g');
    assert_int_equal(g_out.frame[0].data[0], 0x20);
    SDO(0x00, 'h', 'i', 'j', 'k', 'l', 'm', 'n'); /* toggle 0 again */
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x03, 0x05);
    /* upload: the first segment request with toggle 1 */
    SDO(0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0);
    assert_int_equal(g_out.frame[0].data[0], 0x41);
    SDO(0x70, 0, 0, 0, 0, 0, 0, 0);
    assert_int_equal(answer_abort(), FJA_CO_SDO_ABORT_TOGGLE);
}

static void test_vd402_sdo_refuses_unknown_command_specifiers(void **state)
{
    (void)state;
    drive_boot();
    static const uint8_t k_cmd[] = {0xA0, 0xC0, 0xC4, 0xE0};
    for (size_t i = 0; i < sizeof k_cmd; ++i) {
        SDO(k_cmd[i], 0x00, 0x10, 0x00, 0, 0, 0, 0);
        assert_co_frame(g_out.frame[0], SDO_RSP, 0x80, 0x00, 0x10, 0x00, 0x01, 0x00, 0x04, 0x05);
    }
    SDO(0x00, 1, 2, 3, 4, 5, 6, 7); /* a download segment while no transfer runs */
    assert_co_frame(g_out.frame[0], SDO_RSP, 0x80, 0x00, 0x00, 0x00, 0x01, 0x00, 0x04, 0x05);
    SDO(0x60, 0, 0, 0, 0, 0, 0, 0); /* an upload segment likewise */
    assert_int_equal(answer_abort(), FJA_CO_SDO_ABORT_COMMAND);
}

static void test_vd402_sdo_client_abort_ends_the_transfer_silently(void **state)
{
    (void)state;
    drive_boot();
    SDO(0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0);
    offer(CO_PFRAME(SDO_REQ, 0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05));
    assert_int_equal(g_out.n, 0);
    SDO(0x60, 0, 0, 0, 0, 0, 0, 0);
    assert_int_equal(answer_abort(), FJA_CO_SDO_ABORT_COMMAND);
}

static void test_vd402_sdo_ignores_short_frames_other_nodes_and_stopped(void **state)
{
    (void)state;
    drive_boot();
    offer(CO_PFRAME(SDO_REQ, 0x40, 0x00, 0x10, 0x00));
    assert_int_equal(g_out.n, 0);
    offer(CO_PFRAME(0x606, 0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0));
    assert_int_equal(g_out.n, 0);
    nmt(FJA_CO_NMT_STOP, NODE);
    offer(CO_PFRAME(SDO_REQ, 0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0));
    assert_int_equal(g_out.n, 0);
    nmt(FJA_CO_NMT_PRE_OPERATIONAL, NODE);
    assert_int_equal(read_exp(0x1000, 0), 0x00020192u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vd402_sdo_expedited_upload_of_each_size),
        cmocka_unit_test(test_vd402_sdo_expedited_download_and_read_back),
        cmocka_unit_test(test_vd402_sdo_segmented_upload_of_7_8_100_bytes),
        cmocka_unit_test(test_vd402_sdo_one_byte_string_is_uploaded_expedited),
        cmocka_unit_test(test_vd402_sdo_segmented_download_of_1_7_8_100_bytes),
        cmocka_unit_test(test_vd402_sdo_segmented_download_to_a_number),
        cmocka_unit_test(test_vd402_sdo_refuses_unknown_object_and_subindex),
        cmocka_unit_test(test_vd402_sdo_refuses_read_only_write_and_write_only_read),
        cmocka_unit_test(test_vd402_sdo_refuses_a_mode_it_lacks),
        cmocka_unit_test(test_vd402_sdo_refuses_length_mismatches),
        cmocka_unit_test(test_vd402_sdo_refuses_toggle_errors),
        cmocka_unit_test(test_vd402_sdo_refuses_unknown_command_specifiers),
        cmocka_unit_test(test_vd402_sdo_client_abort_ends_the_transfer_silently),
        cmocka_unit_test(test_vd402_sdo_ignores_short_frames_other_nodes_and_stopped),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
