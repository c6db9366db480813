// SPDX-License-Identifier: Apache-2.0
/*
 * vd402_test_util.h - a booted virtual CiA 402 drive (tools/vdrive/vd402.h),
 * the requests the tests of test_vd402*.c send it, and the frame pump that
 * carries a master's frames (a CAN port into a queue) to it and its answers
 * back (test_hal_cia402.c, test_node_joint_cia402.c).
 */
#ifndef VD402_TEST_UTIL_H
#define VD402_TEST_UTIL_H

#include <string.h>

#include "co_test_util.h"
#include "fja_co_402.h"
#include "fja_co_nmt.h"
#include "fja_co_sdo.h"
#include "fja_err.h"
#include "fja_hal.h"
#include "vd402.h"

#define NODE    5u
#define SDO_REQ (0x600u + NODE)
#define SDO_RSP (0x580u + NODE)

static vd402_t g_d;
static vd402_out_t g_out;

/* A drive of node NODE with the defaults, booted (pre-operational). */
static inline void drive_boot_cfg(const vd402_cfg_t *cfg)
{
    assert_int_equal(vd402_init(&g_d, cfg), 0);
    vd402_boot(&g_d, &g_out);
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x700u + NODE, 0x00);
}

static inline void drive_boot(void)
{
    vd402_cfg_t cfg;
    vd402_cfg_default(&cfg, NODE);
    drive_boot_cfg(&cfg);
}

/* Offer a frame; returns the VD402_EV_* bits (the answer in g_out). */
static inline uint32_t offer(const fja_co_frame_t *f)
{
    return vd402_on_frame(&g_d, f, &g_out);
}

static inline void nmt(uint8_t cmd, uint8_t node)
{
    offer(CO_PFRAME(0x000, cmd, node));
}

/* The SDO answer in g_out: an EMCY the request caused comes before it, an
 * event-driven TPDO (a statusword it changed) after it. */
static inline const fja_co_frame_t *rsp_frame(void)
{
    for (uint8_t i = 0; i < g_out.n; ++i) {
        if (g_out.frame[i].id == SDO_RSP) {
            return &g_out.frame[i];
        }
    }
    fail_msg("no SDO answer among %u frames", (unsigned)g_out.n);
    return &g_out.frame[0];
}
#define RSP (*rsp_frame())

/* An SDO request of 8 bytes; the answer must be one frame, besides an EMCY
 * and a TPDO2. */
#define SDO(...)                                                                         \
    do {                                                                                 \
        offer(CO_PFRAME(SDO_REQ, __VA_ARGS__));                                          \
        unsigned n_rsp_ = 0u;                                                            \
        for (uint8_t i_ = 0; i_ < g_out.n; ++i_) {                                       \
            const uint32_t id_ = g_out.frame[i_].id;                                     \
            n_rsp_ += id_ == SDO_RSP ? 1u : 0u;                                          \
            assert_true(id_ == SDO_RSP || id_ == 0x080u + NODE || id_ == 0x280u + NODE); \
        }                                                                                \
        assert_int_equal(n_rsp_, 1);                                                     \
        assert_int_equal(RSP.dlc, 8);                                                    \
    } while (0)

/* The abort code of the answer in g_out (0 when it is not an abort). */
static inline uint32_t answer_abort(void)
{
    if (g_out.n == 0u || RSP.data[0] != 0x80u) {
        return 0u;
    }
    return fja_co_get_u32(&RSP.data[4]);
}

/* Expedited download of len (1..4) bytes of v, size indicated; 0 or the abort code. */
static inline uint32_t write_exp(uint16_t index, uint8_t sub, uint32_t v, uint8_t len)
{
    const uint8_t cmd = (uint8_t)(0x23u | ((4u - len) << 2));
    SDO(cmd, (uint8_t)index, (uint8_t)(index >> 8), sub, (uint8_t)v, (uint8_t)(v >> 8),
        (uint8_t)(v >> 16), (uint8_t)(v >> 24));
    if (RSP.data[0] == 0x60u) {
        assert_int_equal(fja_co_get_u16(&RSP.data[1]), index);
        assert_int_equal(RSP.data[3], sub);
        return 0u;
    }
    const uint32_t a = answer_abort();
    assert_int_not_equal(a, 0u);
    return a;
}

/* Expedited upload: the value (the answer must be expedited). */
static inline uint32_t read_exp(uint16_t index, uint8_t sub)
{
    SDO(0x40, (uint8_t)index, (uint8_t)(index >> 8), sub, 0, 0, 0, 0);
    assert_int_equal(RSP.data[0] & 0xE3u, 0x43u);
    assert_int_equal(fja_co_get_u16(&RSP.data[1]), index);
    return fja_co_get_u32(&RSP.data[4]);
}

/* An upload's abort code (0 when it succeeded). */
static inline uint32_t read_abort(uint16_t index, uint8_t sub)
{
    SDO(0x40, (uint8_t)index, (uint8_t)(index >> 8), sub, 0, 0, 0, 0);
    return answer_abort();
}

static inline void controlword(uint16_t cw)
{
    assert_int_equal(write_exp(0x6040, 0, cw, 2), 0u);
}

static inline vd402_state_t drive_state(void)
{
    return g_d.state;
}

/* The drive to operation enabled in CST (pre-operational, by SDO). */
static inline void to_operation_enabled(void)
{
    assert_int_equal(write_exp(0x6060, 0, VD402_MODE_CST, 1), 0u);
    controlword(FJA_CO_402_CW_SHUTDOWN);
    controlword(FJA_CO_402_CW_SWITCH_ON);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION);
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
}

/* One step of ms; the frames in g_out. */
static inline void step(uint32_t ms)
{
    vd402_step(&g_d, ms, &g_out);
}

/* The frames a master sent through its CAN port, not yet carried. */
#define VD402_TEST_QMAX 256u
typedef struct {
    fja_hal_can_frame_t f[VD402_TEST_QMAX];
    unsigned n;
} vd402_test_queue_t;

/* A CAN port's send into a queue (ctx: the vd402_test_queue_t). */
static inline int vd402_test_q_send(void *ctx, const fja_hal_can_frame_t *f)
{
    vd402_test_queue_t *q = ctx;
    if (q->n >= VD402_TEST_QMAX) {
        return FJA_ERR_HAL_FULL;
    }
    q->f[q->n++] = *f;
    return FJA_OK;
}

/* How the pump reaches the test: see_tx (may be NULL) sees, and may change,
 * each frame of the master on its way to the drive; deliver takes the
 * drive's frames to the master; at a SYNC the drive latches motor, joint. */
typedef struct {
    void (*see_tx)(fja_co_frame_t *f);
    void (*deliver)(const vd402_out_t *o);
    const int32_t *motor, *joint;
} vd402_test_pump_t;

/* Carry the queued frames to the drive once, and its answers back. */
static inline void vd402_test_pump_once(vd402_test_queue_t *queue, const vd402_test_pump_t *p)
{
    const vd402_test_queue_t q = *queue;
    queue->n = 0u;
    for (unsigned i = 0; i < q.n; ++i) {
        fja_co_frame_t f = {.id = q.f[i].id, .dlc = q.f[i].dlc};
        memcpy(f.data, q.f[i].data, 8u);
        if (p->see_tx != NULL) {
            p->see_tx(&f);
        }
        const uint32_t ev = vd402_on_frame(&g_d, &f, &g_out);
        p->deliver(&g_out);
        if ((ev & VD402_EV_SYNC) != 0u) {
            vd402_sync(&g_d, *p->motor, *p->joint, &g_out);
            p->deliver(&g_out);
        }
    }
}

/* Carry frames both ways until the master has nothing more to send. */
static inline void vd402_test_pump(vd402_test_queue_t *queue, const vd402_test_pump_t *p)
{
    for (int guard = 0; guard < 200 && queue->n > 0u; ++guard) {
        vd402_test_pump_once(queue, p);
    }
    assert_int_equal(queue->n, 0);
}

#endif /* VD402_TEST_UTIL_H */
