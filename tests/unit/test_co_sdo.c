// SPDX-License-Identifier: Apache-2.0
/*
 * test_co_sdo.c - the SDO client of fja_co_sdo.h against recorded byte
 * sequences: expedited and segmented, upload and download, the client's own
 * aborts (toggle, timeout, wrong multiplexer, wrong command, overflow), the
 * server's abort mid-transfer, and the name of every CiA 301 abort code.
 * Node 5: requests on 0x605, answers on 0x585.
 */
#include "co_test_util.h"

#include "fja_co_sdo.h"
#include "fja_err.h"

#define TX 0x605u
#define RX 0x585u

static fja_co_sdo_t client(uint32_t timeout_ms)
{
    fja_co_sdo_t s;
    const fja_co_sdo_cfg_t cfg = {.node_id = 5u, .timeout_ms = timeout_ms};
    assert_int_equal(fja_co_sdo_init(&s, &cfg), FJA_OK);
    return s;
}

/* Offer an answer; the client must send nothing back. */
static void answer_final(fja_co_sdo_t *s, fja_co_frame_t rx)
{
    fja_co_frame_t tx;
    memset(&tx, 0xAA, sizeof tx);
    assert_false(fja_co_sdo_on_frame(s, &rx, &tx));
}

static void fill(uint8_t *buf, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        buf[i] = (uint8_t)(0xA0u + i);
    }
}

/* ---- configuration ---------------------------------------------------------------------- */

static void test_sdo_init_rejects_bad_configuration(void **state)
{
    (void)state;
    fja_co_sdo_t s;
    fja_co_sdo_cfg_t cfg = {.node_id = 0u, .timeout_ms = 100u};
    assert_int_equal(fja_co_sdo_init(&s, &cfg), FJA_ERR_RANGE);
    cfg.node_id = 128u;
    assert_int_equal(fja_co_sdo_init(&s, &cfg), FJA_ERR_RANGE);
    cfg.node_id = 5u;
    cfg.timeout_ms = 0u;
    assert_int_equal(fja_co_sdo_init(&s, &cfg), FJA_ERR_RANGE);
    assert_int_equal(fja_co_sdo_init(NULL, &cfg), FJA_ERR_NULL);
    assert_int_equal(fja_co_sdo_init(&s, NULL), FJA_ERR_NULL);
    cfg.timeout_ms = 1u;
    assert_int_equal(fja_co_sdo_init(&s, &cfg), FJA_OK);
    assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_IDLE);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_STATE);
}

/* ---- expedited -------------------------------------------------------------------------- */

static void test_sdo_expedited_download_of_1_to_4_bytes(void **state)
{
    (void)state;
    const uint8_t data[4] = {0x11, 0x22, 0x33, 0x44};
    /* Recorded requests for 1, 2, 3, 4 bytes to 0x2001:03. */
    const uint8_t cmd[5] = {0, 0x2F, 0x2B, 0x27, 0x23};
    for (size_t n = 1; n <= 4; ++n) {
        fja_co_sdo_t s = client(100u);
        fja_co_frame_t tx;
        assert_int_equal(fja_co_sdo_download_start(&s, 0x2001u, 3u, data, n, FJA_CO_SDO_AUTO, &tx),
                         FJA_OK);
        uint8_t want[8] = {cmd[n], 0x01, 0x20, 0x03, 0, 0, 0, 0};
        memcpy(&want[4], data, n);
        assert_int_equal(tx.id, TX);
        assert_int_equal(tx.dlc, 8);
        assert_memory_equal(tx.data, want, 8);
        assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_BUSY);
        answer_final(&s, CO_FRAME(RX, 0x60, 0x01, 0x20, 0x03, 0, 0, 0, 0));
        assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_DONE);
        assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
        assert_int_equal(fja_co_sdo_size(&s), n);
    }
}

static void test_sdo_expedited_download_writes_heartbeat_time(void **state)
{
    (void)state;
    /* 0x1017:00 = 100 ms, UNSIGNED16. */
    fja_co_sdo_t s = client(100u);
    const uint8_t v[2] = {100u, 0u};
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_download_start(&s, 0x1017u, 0u, v, 2u, FJA_CO_SDO_AUTO, &tx),
                     FJA_OK);
    assert_co_frame(tx, TX, 0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0x00, 0x00);
    answer_final(&s, CO_FRAME(RX, 0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
}

static void test_sdo_expedited_upload_of_1_to_4_bytes(void **state)
{
    (void)state;
    const uint8_t cmd[5] = {0, 0x4F, 0x4B, 0x47, 0x43};
    for (size_t n = 1; n <= 4; ++n) {
        fja_co_sdo_t s = client(100u);
        uint8_t buf[8];
        memset(buf, 0, sizeof buf);
        fja_co_frame_t tx;
        assert_int_equal(fja_co_sdo_upload_start(&s, 0x1018u, 1u, buf, sizeof buf, &tx), FJA_OK);
        assert_co_frame(tx, TX, 0x40, 0x18, 0x10, 0x01, 0, 0, 0, 0);
        answer_final(&s, CO_FRAME(RX, cmd[n], 0x18, 0x10, 0x01, 0xFB, 0x00, 0x00, 0x9A));
        assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
        assert_int_equal(fja_co_sdo_size(&s), n);
        const uint8_t all[4] = {0xFB, 0x00, 0x00, 0x9A};
        assert_memory_equal(buf, all, n);
        for (size_t i = n; i < sizeof buf; ++i) {
            assert_int_equal(buf[i], 0); /* nothing written past the data */
        }
    }
}

static void test_sdo_expedited_upload_without_size_reads_4_bytes(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[4];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6041u, 0u, buf, sizeof buf, &tx), FJA_OK);
    answer_final(&s, CO_FRAME(RX, 0x42, 0x41, 0x60, 0x00, 0x37, 0x02, 0x00, 0x00));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 4);
    assert_int_equal(buf[0], 0x37);
    assert_int_equal(buf[1], 0x02);
}

/* ---- segmented download ------------------------------------------------------------------ */

static void test_sdo_segmented_download_of_1_byte_when_forced(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    const uint8_t d[1] = {0x5A};
    fja_co_frame_t tx;
    assert_int_equal(
        fja_co_sdo_download_start(&s, 0x2100u, 0x02u, d, 1u, FJA_CO_SDO_SEGMENTED, &tx), FJA_OK);
    assert_co_frame(tx, TX, 0x21, 0x00, 0x21, 0x02, 0x01, 0x00, 0x00, 0x00);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x60, 0x00, 0x21, 0x02, 0, 0, 0, 0), &tx));
    /* t=0, n=6, c=1 */
    assert_co_frame(tx, TX, 0x0D, 0x5A, 0, 0, 0, 0, 0, 0);
    answer_final(&s, CO_FRAME(RX, 0x20, 0, 0, 0, 0, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 1);
}

static void test_sdo_segmented_download_of_7_bytes_when_forced(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t d[7];
    fill(d, sizeof d);
    fja_co_frame_t tx;
    assert_int_equal(
        fja_co_sdo_download_start(&s, 0x2100u, 0x02u, d, 7u, FJA_CO_SDO_SEGMENTED, &tx), FJA_OK);
    assert_co_frame(tx, TX, 0x21, 0x00, 0x21, 0x02, 0x07, 0x00, 0x00, 0x00);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x60, 0x00, 0x21, 0x02, 0, 0, 0, 0), &tx));
    /* t=0, n=0, c=1 */
    assert_co_frame(tx, TX, 0x01, 0xA0, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5, 0xA6);
    answer_final(&s, CO_FRAME(RX, 0x20, 0, 0, 0, 0, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 7);
}

static void test_sdo_segmented_download_of_8_bytes(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t d[8];
    fill(d, sizeof d);
    fja_co_frame_t tx;
    /* AUTO: more than 4 bytes go segmented. */
    assert_int_equal(fja_co_sdo_download_start(&s, 0x1008u, 0x00u, d, 8u, FJA_CO_SDO_AUTO, &tx),
                     FJA_OK);
    assert_co_frame(tx, TX, 0x21, 0x08, 0x10, 0x00, 0x08, 0x00, 0x00, 0x00);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x60, 0x08, 0x10, 0x00, 0, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x00, 0xA0, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5, 0xA6);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x20, 0, 0, 0, 0, 0, 0, 0), &tx));
    /* t=1, n=6, c=1 */
    assert_co_frame(tx, TX, 0x1D, 0xA7, 0, 0, 0, 0, 0, 0);
    answer_final(&s, CO_FRAME(RX, 0x30, 0, 0, 0, 0, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 8);
}

static void test_sdo_segmented_download_of_100_bytes(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t d[100];
    for (size_t i = 0; i < sizeof d; ++i) {
        d[i] = (uint8_t)(i * 7u + 1u);
    }
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_download_start(&s, 0x1F50u, 0x01u, d, 100u, FJA_CO_SDO_AUTO, &tx),
                     FJA_OK);
    assert_co_frame(tx, TX, 0x21, 0x50, 0x1F, 0x01, 0x64, 0x00, 0x00, 0x00);
    fja_co_frame_t rx = CO_FRAME(RX, 0x60, 0x50, 0x1F, 0x01, 0, 0, 0, 0);
    /* 14 segments of 7 bytes, then one of 2: 15 in all, toggles 0,1,0,...,0. */
    uint8_t got[100];
    size_t pos = 0;
    for (unsigned seg = 0; seg < 15u; ++seg) {
        assert_true(fja_co_sdo_on_frame(&s, &rx, &tx));
        assert_int_equal(tx.id, TX);
        assert_int_equal(tx.dlc, 8);
        const uint8_t t = (seg % 2u) ? 0x10 : 0x00;
        if (seg < 14u) {
            assert_int_equal(tx.data[0], t); /* n = 0, c = 0 */
            memcpy(&got[pos], &tx.data[1], 7);
            pos += 7;
        } else {
            assert_int_equal(tx.data[0], 0x0B); /* t = 0, n = 5, c = 1 */
            memcpy(&got[pos], &tx.data[1], 2);
            pos += 2;
            for (unsigned i = 3; i < 8u; ++i) {
                assert_int_equal(tx.data[i], 0);
            }
        }
        assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_BUSY);
        rx = CO_FRAME(RX, (uint8_t)(0x20 | t), 0, 0, 0, 0, 0, 0, 0);
    }
    answer_final(&s, rx);
    assert_int_equal(pos, 100);
    assert_memory_equal(got, d, 100);
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 100);
}

/* ---- segmented upload -------------------------------------------------------------------- */

static void test_sdo_segmented_upload_of_1_byte(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[16];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x08, 0x10, 0x00, 0x01, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x60, 0, 0, 0, 0, 0, 0, 0);
    answer_final(&s, CO_FRAME(RX, 0x0D, 'X', 0, 0, 0, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 1);
    assert_int_equal(buf[0], 'X');
}

static void test_sdo_segmented_upload_of_7_bytes(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[16];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x08, 0x10, 0x00, 0x07, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x60, 0, 0, 0, 0, 0, 0, 0);
    answer_final(&s, CO_FRAME(RX, 0x01, 'E', 'P', 'O', 'S', '4', ' ', 'X'));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 7);
    assert_memory_equal(buf, "EPOS4 X", 7);
}

static void test_sdo_segmented_upload_of_8_bytes(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[8];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x08, 0x10, 0x00, 0x08, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x60, 0, 0, 0, 0, 0, 0, 0);
    assert_true(
        fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x00, 'f', 'j', 'a', '-', 'd', 'r', 'v'), &tx));
    assert_co_frame(tx, TX, 0x70, 0, 0, 0, 0, 0, 0, 0);
    answer_final(&s, CO_FRAME(RX, 0x1D, '1', 0, 0, 0, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 8);
    assert_memory_equal(buf, "fja-drv1", 8);
}

static void test_sdo_segmented_upload_of_100_bytes(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[128];
    uint8_t want[100];
    for (size_t i = 0; i < sizeof want; ++i) {
        want[i] = (uint8_t)(255u - 3u * i);
    }
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x2200u, 0x05u, buf, sizeof buf, &tx), FJA_OK);
    assert_co_frame(tx, TX, 0x40, 0x00, 0x22, 0x05, 0, 0, 0, 0);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x00, 0x22, 0x05, 0x64, 0, 0, 0), &tx));
    size_t pos = 0;
    for (unsigned seg = 0; seg < 15u; ++seg) {
        const uint8_t t = (seg % 2u) ? 0x10 : 0x00;
        assert_co_frame(tx, TX, (uint8_t)(0x60 | t), 0, 0, 0, 0, 0, 0, 0);
        fja_co_frame_t rx;
        memset(&rx, 0, sizeof rx);
        rx.id = RX;
        rx.dlc = 8;
        if (seg < 14u) {
            rx.data[0] = t;
            memcpy(&rx.data[1], &want[pos], 7);
            pos += 7;
            assert_true(fja_co_sdo_on_frame(&s, &rx, &tx));
        } else {
            rx.data[0] = 0x0B; /* t = 0, n = 5, c = 1 */
            memcpy(&rx.data[1], &want[pos], 2);
            pos += 2;
            answer_final(&s, rx);
        }
    }
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 100);
    assert_memory_equal(buf, want, 100);
}

static void test_sdo_segmented_upload_without_size_indication(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[16];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1009u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x40, 0x09, 0x10, 0x00, 0, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x60, 0, 0, 0, 0, 0, 0, 0);
    answer_final(&s, CO_FRAME(RX, 0x07, '1', '.', '2', 0, 0, 0, 0)); /* n = 3, c = 1 */
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(fja_co_sdo_size(&s), 4);
    assert_memory_equal(buf, "1.2", 4);
}

/* ---- the client's aborts ------------------------------------------------------------------ */

static void test_sdo_upload_toggle_error_aborts(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[16];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x08, 0x10, 0x00, 0x0E, 0, 0, 0), &tx));
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x00, 1, 2, 3, 4, 5, 6, 7), &tx));
    assert_co_frame(tx, TX, 0x70, 0, 0, 0, 0, 0, 0, 0);
    /* The server repeats toggle 0 where 1 is due. */
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x01, 8, 9, 10, 11, 12, 13, 14), &tx));
    assert_co_frame(tx, TX, 0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x03, 0x05);
    assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_FAILED);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_PROTOCOL);
    assert_int_equal(fja_co_sdo_abort_code(&s), 0x05030000u);
}

static void test_sdo_download_toggle_error_aborts(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t d[20];
    fill(d, sizeof d);
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_download_start(&s, 0x2000u, 1u, d, 20u, FJA_CO_SDO_AUTO, &tx),
                     FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x60, 0x00, 0x20, 0x01, 0, 0, 0, 0), &tx));
    assert_int_equal(tx.data[0], 0x00);
    /* The answer to segment t=0 comes with t=1. */
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x30, 0, 0, 0, 0, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x80, 0x00, 0x20, 0x01, 0x00, 0x00, 0x03, 0x05);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_PROTOCOL);
}

static void test_sdo_timeout_aborts_after_timeout_ms(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(50u);
    uint8_t buf[4];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6061u, 0u, buf, sizeof buf, &tx), FJA_OK);
    for (int i = 0; i < 49; ++i) {
        assert_false(fja_co_sdo_step(&s, 1u, &tx));
    }
    assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_BUSY);
    assert_true(fja_co_sdo_step(&s, 1u, &tx));
    assert_co_frame(tx, TX, 0x80, 0x61, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05);
    assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_FAILED);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_TIMEOUT);
    assert_int_equal(fja_co_sdo_abort_code(&s), 0x05040000u);
    /* Once ended, nothing more is sent and a late answer is ignored. */
    assert_false(fja_co_sdo_step(&s, 100u, &tx));
    answer_final(&s, CO_FRAME(RX, 0x4F, 0x61, 0x60, 0x00, 10, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_TIMEOUT);
}

static void test_sdo_timeout_restarts_with_each_answer(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(50u);
    uint8_t buf[32];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_false(fja_co_sdo_step(&s, 40u, &tx));
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x08, 0x10, 0x00, 0x0E, 0, 0, 0), &tx));
    assert_false(fja_co_sdo_step(&s, 40u, &tx)); /* 80 ms in all, 40 since the answer */
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x00, 1, 2, 3, 4, 5, 6, 7), &tx));
    assert_false(fja_co_sdo_step(&s, 49u, &tx));
    assert_true(fja_co_sdo_step(&s, 1u, &tx));
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_TIMEOUT);
}

static void test_sdo_wrong_index_or_subindex_aborts(void **state)
{
    (void)state;
    /* Upload of 0x1018:01 answered for 0x1018:02, then for 0x1019:01. */
    const uint8_t wrong[2][3] = {{0x18, 0x10, 0x02}, {0x19, 0x10, 0x01}};
    for (int k = 0; k < 2; ++k) {
        fja_co_sdo_t s = client(100u);
        uint8_t buf[4];
        fja_co_frame_t tx;
        assert_int_equal(fja_co_sdo_upload_start(&s, 0x1018u, 1u, buf, sizeof buf, &tx), FJA_OK);
        assert_true(fja_co_sdo_on_frame(
            &s, CO_PFRAME(RX, 0x43, wrong[k][0], wrong[k][1], wrong[k][2], 1, 0, 0, 0), &tx));
        assert_co_frame(tx, TX, 0x80, 0x18, 0x10, 0x01, 0x00, 0x00, 0x00, 0x08);
        assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_PROTOCOL);
        assert_int_equal(fja_co_sdo_abort_code(&s), 0x08000000u);
    }
    /* Download of 0x6060:00 confirmed for 0x6061:00. */
    fja_co_sdo_t s = client(100u);
    const uint8_t mode = 10u;
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_download_start(&s, 0x6060u, 0u, &mode, 1u, FJA_CO_SDO_AUTO, &tx),
                     FJA_OK);
    assert_co_frame(tx, TX, 0x2F, 0x60, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x60, 0x61, 0x60, 0x00, 0, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x00, 0x08);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_PROTOCOL);
}

static void test_sdo_unexpected_command_specifier_aborts(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[4];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6061u, 0u, buf, sizeof buf, &tx), FJA_OK);
    /* A download confirmation where an upload answer is due. */
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x60, 0x61, 0x60, 0x00, 0, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x80, 0x61, 0x60, 0x00, 0x01, 0x00, 0x04, 0x05);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_PROTOCOL);
    assert_int_equal(fja_co_sdo_abort_code(&s), 0x05040001u);
}

static void test_sdo_short_answer_aborts(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[4];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6061u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x4F, 0x61, 0x60, 0x00, 10), &tx));
    assert_co_frame(tx, TX, 0x80, 0x61, 0x60, 0x00, 0x00, 0x00, 0x00, 0x08);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_PROTOCOL);
}

static void test_sdo_upload_larger_than_buffer_aborts(void **state)
{
    (void)state;
    /* Announced size too large. */
    fja_co_sdo_t s = client(100u);
    uint8_t buf[8];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x08, 0x10, 0x00, 0x09, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x80, 0x08, 0x10, 0x00, 0x05, 0x00, 0x04, 0x05);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_OVERFLOW);
    /* Expedited answer larger than a 2-byte buffer. */
    s = client(100u);
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6041u, 0u, buf, 2u, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x43, 0x41, 0x60, 0x00, 1, 2, 3, 4), &tx));
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_OVERFLOW);
    /* Unannounced segmented data running past the buffer. */
    s = client(100u);
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, 8u, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0), &tx));
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x00, 1, 2, 3, 4, 5, 6, 7), &tx));
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x13, 1, 2, 3, 4, 5, 6, 0), &tx));
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_OVERFLOW);
    assert_int_equal(fja_co_sdo_abort_code(&s), 0x05040005u);
}

static void test_sdo_upload_shorter_than_announced_aborts(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[16];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x08, 0x10, 0x00, 0x0A, 0, 0, 0), &tx));
    /* 7 bytes then a last segment of 2: 9, not the 10 announced. */
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x00, 1, 2, 3, 4, 5, 6, 7), &tx));
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x1B, 8, 9, 0, 0, 0, 0, 0), &tx));
    assert_co_frame(tx, TX, 0x80, 0x08, 0x10, 0x00, 0x10, 0x00, 0x07, 0x06);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_PROTOCOL);
    assert_int_equal(fja_co_sdo_abort_code(&s), 0x06070010u);
}

/* ---- the server's abort --------------------------------------------------------------------- */

static void test_sdo_server_abort_mid_download_ends_the_transfer(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t d[100];
    fill(d, sizeof d);
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_download_start(&s, 0x1F50u, 0x01u, d, 100u, FJA_CO_SDO_AUTO, &tx),
                     FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x60, 0x50, 0x1F, 0x01, 0, 0, 0, 0), &tx));
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x20, 0, 0, 0, 0, 0, 0, 0), &tx));
    /* "data cannot be stored because of the present device state" */
    answer_final(&s, CO_FRAME(RX, 0x80, 0x50, 0x1F, 0x01, 0x22, 0x00, 0x00, 0x08));
    assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_FAILED);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_ABORT);
    assert_int_equal(fja_co_sdo_abort_code(&s), 0x08000022u);
    assert_string_equal(fja_co_sdo_abort_name(fja_co_sdo_abort_code(&s)),
                        "data cannot be transferred or stored to the application because of the "
                        "present device state");
    /* No timeout after the end. */
    assert_false(fja_co_sdo_step(&s, 1000u, &tx));
}

static void test_sdo_server_abort_mid_upload_ends_the_transfer(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[64];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x1008u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x41, 0x08, 0x10, 0x00, 0x20, 0, 0, 0), &tx));
    assert_true(fja_co_sdo_on_frame(&s, CO_PFRAME(RX, 0x00, 1, 2, 3, 4, 5, 6, 7), &tx));
    answer_final(&s, CO_FRAME(RX, 0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x06, 0x06));
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_ABORT);
    assert_int_equal(fja_co_sdo_abort_code(&s), 0x06060000u);
}

static void test_sdo_server_abort_of_unknown_object(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[4];
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x60E4u, 2u, buf, sizeof buf, &tx), FJA_OK);
    answer_final(&s, CO_FRAME(RX, 0x80, 0xE4, 0x60, 0x02, 0x11, 0x00, 0x09, 0x06));
    assert_int_equal(fja_co_sdo_abort_code(&s), 0x06090011u);
    assert_string_equal(fja_co_sdo_abort_name(0x06090011u), "sub-index does not exist");
}

/* ---- framing, busy, caller abort ---------------------------------------------------------- */

static void test_sdo_ignores_other_nodes_rtr_and_idle_frames(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[4];
    fja_co_frame_t tx;
    /* Idle: nothing is taken. */
    answer_final(&s, CO_FRAME(RX, 0x4F, 0x61, 0x60, 0x00, 10, 0, 0, 0));
    assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_IDLE);
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6061u, 0u, buf, sizeof buf, &tx), FJA_OK);
    answer_final(&s, CO_FRAME(0x586u, 0x4F, 0x61, 0x60, 0x00, 10, 0, 0, 0));
    fja_co_frame_t rtr = CO_FRAME(RX, 0x4F, 0x61, 0x60, 0x00, 10, 0, 0, 0);
    rtr.rtr = true;
    answer_final(&s, rtr);
    assert_int_equal(fja_co_sdo_status(&s), FJA_CO_SDO_BUSY);
    answer_final(&s, CO_FRAME(RX, 0x4F, 0x61, 0x60, 0x00, 10, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    assert_int_equal(buf[0], 10);
}

static void test_sdo_second_start_while_busy_is_refused(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[4];
    const uint8_t d[1] = {1};
    fja_co_frame_t tx;
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6061u, 0u, buf, sizeof buf, &tx), FJA_OK);
    fja_co_frame_t tx2;
    memset(&tx2, 0, sizeof tx2);
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6041u, 0u, buf, sizeof buf, &tx2),
                     FJA_ERR_CO_BUSY);
    assert_int_equal(fja_co_sdo_download_start(&s, 0x6060u, 0u, d, 1u, FJA_CO_SDO_AUTO, &tx2),
                     FJA_ERR_CO_BUSY);
    assert_int_equal(tx2.id, 0u); /* nothing written */
    /* The first transfer goes on. */
    answer_final(&s, CO_FRAME(RX, 0x4F, 0x61, 0x60, 0x00, 10, 0, 0, 0));
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK);
    /* Bad arguments. */
    assert_int_equal(fja_co_sdo_download_start(&s, 0x6060u, 0u, d, 0u, FJA_CO_SDO_AUTO, &tx2),
                     FJA_ERR_RANGE);
    assert_int_equal(fja_co_sdo_download_start(&s, 0x6060u, 0u, NULL, 1u, FJA_CO_SDO_AUTO, &tx2),
                     FJA_ERR_NULL);
    assert_int_equal(fja_co_sdo_download_start(&s, 0x6060u, 0u, d, 1u, (fja_co_sdo_mode_t)7, &tx2),
                     FJA_ERR_RANGE);
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6061u, 0u, buf, 0u, &tx2), FJA_ERR_RANGE);
    assert_int_equal(fja_co_sdo_result(&s), FJA_OK); /* last good result kept */
}

static void test_sdo_caller_abort_sends_the_code(void **state)
{
    (void)state;
    fja_co_sdo_t s = client(100u);
    uint8_t buf[4];
    fja_co_frame_t tx;
    assert_false(fja_co_sdo_abort(&s, 0x08000000u, &tx)); /* nothing runs */
    assert_int_equal(fja_co_sdo_upload_start(&s, 0x6061u, 0u, buf, sizeof buf, &tx), FJA_OK);
    assert_true(fja_co_sdo_abort(&s, 0x08000000u, &tx));
    assert_co_frame(tx, TX, 0x80, 0x61, 0x60, 0x00, 0x00, 0x00, 0x00, 0x08);
    assert_int_equal(fja_co_sdo_result(&s), FJA_ERR_CO_ABORT);
}

/* ---- abort code names ------------------------------------------------------------------------ */

static void test_sdo_every_abort_code_has_its_name(void **state)
{
    (void)state;
    /* CiA 301, table of SDO abort codes. */
    static const struct {
        uint32_t code;
        const char *name;
    } table[] = {
        {0x05030000u, "toggle bit not alternated"},
        {0x05040000u, "SDO protocol timed out"},
        {0x05040001u, "client/server command specifier not valid or unknown"},
        {0x05040002u, "invalid block size (block mode only)"},
        {0x05040003u, "invalid sequence number (block mode only)"},
        {0x05040004u, "CRC error (block mode only)"},
        {0x05040005u, "out of memory"},
        {0x06010000u, "unsupported access to an object"},
        {0x06010001u, "attempt to read a write only object"},
        {0x06010002u, "attempt to write a read only object"},
        {0x06020000u, "object does not exist in the object dictionary"},
        {0x06040041u, "object cannot be mapped to the PDO"},
        {0x06040042u, "the number and length of the objects to be mapped would exceed PDO length"},
        {0x06040043u, "general parameter incompatibility reason"},
        {0x06040047u, "general internal incompatibility in the device"},
        {0x06060000u, "access failed due to a hardware error"},
        {0x06070010u, "data type does not match, length of service parameter does not match"},
        {0x06070012u, "data type does not match, length of service parameter too high"},
        {0x06070013u, "data type does not match, length of service parameter too low"},
        {0x06090011u, "sub-index does not exist"},
        {0x06090030u, "invalid value for parameter (download only)"},
        {0x06090031u, "value of parameter written too high (download only)"},
        {0x06090032u, "value of parameter written too low (download only)"},
        {0x06090036u, "maximum value is less than minimum value"},
        {0x060A0023u, "resource not available: SDO connection"},
        {0x08000000u, "general error"},
        {0x08000020u, "data cannot be transferred or stored to the application"},
        {0x08000021u, "data cannot be transferred or stored to the application because of "
                      "local control"},
        {0x08000022u, "data cannot be transferred or stored to the application because of the "
                      "present device state"},
        {0x08000023u, "object dictionary dynamic generation fails or no object dictionary is "
                      "present"},
        {0x08000024u, "no data available"},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i) {
        assert_string_equal(fja_co_sdo_abort_name(table[i].code), table[i].name);
    }
    /* Neighbours of real codes are not codes. */
    const uint32_t not_codes[] = {0u,          0x05030001u, 0x05040006u, 0x06040044u,
                                  0x06090033u, 0x08000025u, 0xFFFFFFFFu};
    for (size_t i = 0; i < sizeof not_codes / sizeof not_codes[0]; ++i) {
        assert_string_equal(fja_co_sdo_abort_name(not_codes[i]), "unknown abort code");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sdo_init_rejects_bad_configuration),
        cmocka_unit_test(test_sdo_expedited_download_of_1_to_4_bytes),
        cmocka_unit_test(test_sdo_expedited_download_writes_heartbeat_time),
        cmocka_unit_test(test_sdo_expedited_upload_of_1_to_4_bytes),
        cmocka_unit_test(test_sdo_expedited_upload_without_size_reads_4_bytes),
        cmocka_unit_test(test_sdo_segmented_download_of_1_byte_when_forced),
        cmocka_unit_test(test_sdo_segmented_download_of_7_bytes_when_forced),
        cmocka_unit_test(test_sdo_segmented_download_of_8_bytes),
        cmocka_unit_test(test_sdo_segmented_download_of_100_bytes),
        cmocka_unit_test(test_sdo_segmented_upload_of_1_byte),
        cmocka_unit_test(test_sdo_segmented_upload_of_7_bytes),
        cmocka_unit_test(test_sdo_segmented_upload_of_8_bytes),
        cmocka_unit_test(test_sdo_segmented_upload_of_100_bytes),
        cmocka_unit_test(test_sdo_segmented_upload_without_size_indication),
        cmocka_unit_test(test_sdo_upload_toggle_error_aborts),
        cmocka_unit_test(test_sdo_download_toggle_error_aborts),
        cmocka_unit_test(test_sdo_timeout_aborts_after_timeout_ms),
        cmocka_unit_test(test_sdo_timeout_restarts_with_each_answer),
        cmocka_unit_test(test_sdo_wrong_index_or_subindex_aborts),
        cmocka_unit_test(test_sdo_unexpected_command_specifier_aborts),
        cmocka_unit_test(test_sdo_short_answer_aborts),
        cmocka_unit_test(test_sdo_upload_larger_than_buffer_aborts),
        cmocka_unit_test(test_sdo_upload_shorter_than_announced_aborts),
        cmocka_unit_test(test_sdo_server_abort_mid_download_ends_the_transfer),
        cmocka_unit_test(test_sdo_server_abort_mid_upload_ends_the_transfer),
        cmocka_unit_test(test_sdo_server_abort_of_unknown_object),
        cmocka_unit_test(test_sdo_ignores_other_nodes_rtr_and_idle_frames),
        cmocka_unit_test(test_sdo_second_start_while_busy_is_refused),
        cmocka_unit_test(test_sdo_caller_abort_sends_the_code),
        cmocka_unit_test(test_sdo_every_abort_code_has_its_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
