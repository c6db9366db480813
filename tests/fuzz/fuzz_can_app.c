// SPDX-License-Identifier: Apache-2.0
/*
 * fuzz_can_app.c - libFuzzer target: the CAN receive path through the
 * application step.  The input is a script of operations between ticks on
 * one joint (the real fja_app against the recording HAL fake):
 *   op & 7 == 0..3  a CAN frame: 2 bytes id (its low 11 bits; low bit of
 *                   the first byte set: addressed to this node or
 *                   broadcast), 1 byte flags (dlc in bits 0..3, bit 4 RTR,
 *                   bit 5 an 11-bit frame: CANopen's traffic; clear: a
 *                   29-bit frame under the command protocol's prefix, or
 *                   with bit 6 under the drive link's), then dlc data bytes
 *   op & 7 == 4     a tick, the encoders moved by the next two bytes
 *                   (signed counts)
 *   op & 7 == 5     an encoder reading made invalid or frozen for a tick
 *   op & 7 == 6     a tick with the clock off by the next byte (x 100 us)
 *   op & 7 == 7     a tick with the bus state set from the next byte (the
 *                   port refusing every send while it is bus-off)
 * The first byte chooses the configuration (grounded joint, watchdog on or
 * off).  The joint has a parameter store (a flash model), so PARAM_WRITE
 * frames stage values.  After every tick, whatever came before:
 *   - the current written is finite and within the configured limit;
 *   - it is zero, with the fault output on, while a fault is latched;
 *   - the set points taken are within the configured bounds (|tau_des| and
 *     |offset| <= tau_des_max_nm, stiffness and damping within theirs):
 *     a command beyond them is refused, never applied clipped;
 *   - a tick whose frames hold no command but refused set points (and no
 *     calibration running) leaves the set point as it was, bit for bit:
 *     the last good command stays;
 *   - every staged parameter passes its field's check (fja_params_set):
 *     a PARAM_WRITE of a NaN, an infinity or a value outside the field's
 *     range is refused, never staged;
 *   - a STATUS frame carries every clip or refusal bit of the ticks since
 *     the previous one (FJA_APP_STICKY_STATUS);
 *   - every latching is accounted for: FAULT frames sent, plus events
 *     still queued, plus events counted lost, equal the latchings.
 * A violation aborts (a finding).
 */
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fja_app.h"
#include "fja_can_proto.h"
#include "fja_flash_model.h"
#include "fja_hal_fake.h"
#include "fja_params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static fja_app_cfg_t cfg;
static fja_app_t app;
static fja_hal_fake_t fake;
static fja_hal_t hal;
static uint8_t flash_mem[2u * 1024u];
static fja_flash_model_t flash;
static fja_params_store_t store;
static fja_app_cfg_t staged;
static fja_app_cfg_t staged_checked; /* staged as last checked */
static uint32_t sticky_seen;         /* sticky bits since the last STATUS frame */
static uint32_t fault_frames;        /* FAULT frames sent since init */

static uint32_t latchings(const fja_app_telemetry_t *tel)
{
    uint32_t n = 0u;
    for (uint32_t c = 0u; c < (uint32_t)FJA_FAULT_COUNT_; ++c) {
        n += tel->fault_count[c];
    }
    return n;
}

/* What the tick sent: FAULT frames counted, STATUS frames checked for the
 * sticky bits; the log is cleared for the next tick. */
static void check_sent(void)
{
    for (uint32_t k = 0u; fja_hal_fake_tx(&fake, k) != NULL; ++k) {
        const fja_hal_can_frame_t *f = fja_hal_fake_tx(&fake, k);
        fja_can_status_t st;
        if (fja_can_function_of(f) == FJA_CAN_FN_FAULT) {
            fault_frames++;
        } else if (fja_can_decode_status(f, NULL, &st) == FJA_OK) {
            if ((sticky_seen & ~(uint32_t)st.status & 0x3Fu) != 0u) {
                abort();
            }
            sticky_seen = 0u;
        }
    }
    fja_hal_fake_clear_tx(&fake);
}

static void check(void)
{
    const fja_app_telemetry_t *tel = fja_app_telemetry(&app);
    const float i = fake.last_current_a;
    if (!isfinite(i) || fabsf(i) > cfg.ctrl.current_max_a) {
        abort();
    }
    if ((tel->ctrl.fault != 0u || tel->fault_causes != 0u) &&
        (i != 0.0f || !fake.last_fault_output)) {
        abort();
    }
    const fja_ctrl_setpoint_t *sp = fja_app_setpoint(&app);
    const fja_ctrl_cfg_t *cc = &cfg.ctrl;
    if (!(fabsf(sp->tau_des_nm) <= cc->tau_des_max_nm) ||
        !(fabsf(sp->imp_tau_offset_nm) <= cc->tau_des_max_nm) ||
        !(sp->imp_stiffness_nm_rad >= 0.0f &&
          sp->imp_stiffness_nm_rad <= cc->imp_stiffness_max_nm_rad) ||
        !(sp->imp_damping_nms >= 0.0f && sp->imp_damping_nms <= cc->imp_damping_max_nms) ||
        !isfinite(sp->imp_setpoint_rad)) {
        abort();
    }
    /* The staged configuration, each time a write changed it. */
    if (memcmp(&staged, &staged_checked, sizeof staged) != 0) {
        for (uint16_t k = 0u; k < FJA_PARAMS_COUNT; ++k) {
            uint32_t v = 0u;
            fja_app_cfg_t probe = staged;
            if (fja_params_get(&staged, k, &v) != FJA_OK ||
                fja_params_set(&probe, k, v) != FJA_OK) {
                abort();
            }
        }
        staged_checked = staged;
    }
    check_sent();
    if (latchings(tel) != fault_frames + fja_app_faults_queued(&app) + tel->fault_lost) {
        abort();
    }
}

/* A set point command the application must refuse: non-finite, or beyond
 * the configured bounds (refused, never clipped). */
static bool refused_set_point(const fja_cmd_t *c)
{
    const fja_ctrl_cfg_t *cc = &cfg.ctrl;
    if (c->kind == FJA_CMD_SET_TORQUE) {
        return !(fabsf(c->tau_des_nm) <= cc->tau_des_max_nm);
    }
    if (c->kind == FJA_CMD_SET_IMPEDANCE) {
        return !isfinite(c->imp_setpoint_rad) ||
               !(c->imp_stiffness_nm_rad >= 0.0f &&
                 c->imp_stiffness_nm_rad <= cc->imp_stiffness_max_nm_rad) ||
               !(c->imp_damping_nms >= 0.0f && c->imp_damping_nms <= cc->imp_damping_max_nms) ||
               !(fabsf(c->imp_tau_offset_nm) <= cc->tau_des_max_nm);
    }
    return false;
}

/* A START_CAL run is in progress: it moves the impedance set point itself
 * on every tick.  (Not fja_app_joint_cal_active: that says a stored
 * joint-encoder correction is applied, run or no run.) */
static bool cal_running(void)
{
    return fja_app_telemetry(&app)->cal_state == FJA_CAL_RUNNING;
}

/* Whether this tick may change the set point: one of the frames it will
 * take is a command that decodes and is not a refused set point, or a
 * calibration runs. */
static bool set_point_may_change(void)
{
    if (cal_running()) {
        return true;
    }
    const uint32_t n =
        fake.rx_count < FJA_APP_MAX_RX_PER_TICK ? fake.rx_count : FJA_APP_MAX_RX_PER_TICK;
    for (uint32_t k = 0u; k < n; ++k) {
        const fja_hal_can_frame_t *f = &fake.rx[(fake.rx_head + k) % FJA_HAL_FAKE_RX_MAX];
        fja_cmd_t c;
        if (fja_can_decode_cmd(f, cfg.can_node_id, &c) == FJA_OK && !refused_set_point(&c)) {
            return true;
        }
    }
    return false;
}

static void tick(void)
{
    fake.motor.seq++;
    fake.joint.seq++;
    const bool may_change = set_point_may_change();
    const fja_ctrl_setpoint_t before = *fja_app_setpoint(&app);
    fja_app_step(&app, &hal);
    /* A refused set point leaves the last good one as it was: a clipped
     * and stored command would pass the bounds below, not this. */
    if (!may_change && !cal_running() &&
        memcmp(&before, fja_app_setpoint(&app), sizeof before) != 0) {
        abort();
    }
    /* The bits this tick's STATUS must carry, if it sent one, or the next. */
    const uint32_t sent_before = sticky_seen;
    sticky_seen = sent_before | (fja_app_telemetry(&app)->ctrl.status & FJA_APP_STICKY_STATUS);
    check();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1u) {
        return 0;
    }
    fja_app_cfg_default(&cfg);
    cfg.joint_grounded = (data[0] & 1u) != 0u;
    cfg.command_timeout_ticks = (data[0] & 2u) != 0u ? 0u : 100u;
    cfg.telemetry_div = (data[0] & 4u) != 0u ? 1u : 10u;
    fja_hal_fake_init(&fake);
    fja_hal_fake_bind(&fake, &hal);
    if (fja_app_init(&app, &cfg) != FJA_OK) {
        abort();
    }
    memset(flash_mem, 0xFF, sizeof flash_mem);
    if (fja_flash_model_init(&flash, flash_mem, 1024u, 2u, 4u) != FJA_OK ||
        fja_params_store_init(&store, fja_flash_model_part(&flash), 0u, 1u) != FJA_OK ||
        fja_app_attach_params(&app, &store, &staged) != FJA_OK) {
        abort();
    }
    staged_checked = staged;
    sticky_seen = 0u;
    fault_frames = 0u;
    size_t p = 1u;
    uint32_t ticks = 0u;
    while (p < size && ticks < 2000u) {
        const uint8_t op = data[p++];
        switch (op & 7u) {
        case 4: {
            if (p + 2u > size) {
                return 0;
            }
            fake.motor.raw += (uint32_t)(int32_t)(int8_t)data[p] * 64u;
            fake.joint.raw = (fake.joint.raw + 16384u + (uint32_t)(int8_t)data[p + 1u]) % 16384u;
            p += 2u;
            tick();
            ticks++;
            break;
        }
        case 5:
            if ((op & 8u) != 0u) {
                fake.joint.valid = false;
            } else {
                fake.motor.valid = false;
            }
            tick();
            fake.motor.valid = true;
            fake.joint.valid = true;
            ticks++;
            break;
        case 6:
            if (p >= size) {
                return 0;
            }
            fake.time_us += (uint64_t)data[p++] * 100u;
            tick();
            ticks++;
            break;
        case 7:
            if (p >= size) {
                return 0;
            }
            fake.can_status.state = (fja_hal_can_state_t)(data[p++] % 5u);
            fake.send_rc = fake.can_status.state == FJA_HAL_CAN_BUS_OFF ? FJA_ERR_HAL_IO : 0;
            tick();
            fake.can_status.state = FJA_HAL_CAN_ERROR_ACTIVE;
            fake.send_rc = 0;
            ticks++;
            break;
        default: {
            if (p + 3u > size) {
                return 0;
            }
            fja_hal_can_frame_t f;
            memset(&f, 0, sizeof f);
            f.id = (uint32_t)data[p] | ((uint32_t)data[p + 1u] << 8);
            if ((data[p] & 1u) != 0u) {
                f.id = (f.id & 0x7C0u) | ((data[p] & 2u) != 0u ? 0u : 1u);
            }
            f.id &= FJA_CAN_ID_MAX;
            f.dlc = (uint8_t)(data[p + 2u] & 0x0Fu);
            f.rtr = (data[p + 2u] & 0x10u) != 0u;
            f.extended = (data[p + 2u] & 0x20u) == 0u;
            if (f.extended) { /* bit 6: the drive link's prefix (FJA_DL_PREFIX) */
                f.id |= (data[p + 2u] & 0x40u) != 0u ? (FJA_CAN_CMD_PREFIX & ~0x800u)
                                                     : FJA_CAN_CMD_PREFIX;
            }
            p += 3u;
            const size_t n = f.dlc > 8u ? 8u : f.dlc;
            if (p + n > size) {
                return 0;
            }
            memcpy(f.data, &data[p], n);
            p += n;
            (void)fja_hal_fake_queue_rx(&fake, &f);
            break;
        }
        }
    }
    return 0;
}
