// SPDX-License-Identifier: Apache-2.0
/*
 * test_sim_can.c - the real application step on the simulated actuator,
 * driven over CAN through the simulator HAL's rings, and its reaction to
 * encoder faults injected in the HAL (fja_app.h: sensor faults latch, the
 * current drops to zero and the fault output comes on).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "fja_can_proto.h"
#include "sim_loop.h"
#include "sim_params.h"
#include "fja_math.h"

static int setup(void **state)
{
    sim_loop_t *l = calloc(1u, sizeof *l);
    sim_params_t prm;
    sim_params_default(&prm);
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED,
                                .theta0_rad = sim_params_ground_angle_rad(&prm)};
    if (l == NULL || sim_loop_init(l, &prm, &ground) != FJA_OK) {
        free(l);
        return -1;
    }
    l->keep_tx = true;
    *state = l;
    return 0;
}

static int teardown(void **state)
{
    free(*state);
    return 0;
}

static void send_cmd(sim_loop_t *l, const fja_cmd_t *cmd)
{
    fja_hal_can_frame_t f;
    assert_int_equal(fja_can_encode_cmd(l->app_cfg.can_node_id, cmd, &f), FJA_OK);
    assert_int_equal(fja_hal_sim_inject_rx(&l->backend, &f), FJA_OK);
}

/* Run n ticks; count the frames of one function code, keep the last one. */
static uint32_t run(sim_loop_t *l, uint32_t n, uint8_t function, fja_hal_can_frame_t *last)
{
    uint32_t count = 0u;
    for (uint32_t i = 0; i < n; ++i) {
        sim_loop_tick(l, NULL);
        fja_hal_can_frame_t f;
        while (fja_hal_sim_take_tx(&l->backend, &f) == FJA_OK) {
            if (fja_can_function_of(&f) == function) {
                ++count;
                if (last != NULL) {
                    *last = f;
                }
            }
        }
    }
    return count;
}

static void test_torque_commanded_over_can_appears_at_the_spring(void **state)
{
    sim_loop_t *l = *state;
    send_cmd(l, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    send_cmd(l, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 5.0f});
    fja_hal_can_frame_t st_frame;
    const uint32_t n_status = run(l, 500u, FJA_CAN_FN_STATUS, &st_frame);
    const double tau = sim_plant_spring_torque_nm(&l->plant);
    if (!(fabs(tau - 5.0) < 0.05)) {
        fail_msg("tau_A = %.4f N m after 0.5 s at 5 N m", tau);
    }
    assert_true(n_status >= 1u);
    fja_can_status_t st;
    assert_int_equal(fja_can_decode_status(&st_frame, NULL, &st), FJA_OK);
    assert_int_equal(st.mode, FJA_MODE_TORQUE);
    assert_int_equal(st.fault, 0u);
    if (!(fabsf(st.tau_a_nm - 5.0f) < 0.1f)) {
        fail_msg("STATUS tau_a = %.3f N m", (double)st.tau_a_nm);
    }
}

static void test_malformed_frame_is_answered_with_an_error_frame(void **state)
{
    sim_loop_t *l = *state;
    fja_hal_can_frame_t f;
    assert_int_equal(
        fja_can_encode_cmd(l->app_cfg.can_node_id,
                           &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0f}, &f),
        FJA_OK);
    f.dlc = (uint8_t)(f.dlc == 8u ? 7u : f.dlc + 1u); /* wrong length for the function */
    assert_int_equal(fja_hal_sim_inject_rx(&l->backend, &f), FJA_OK);
    fja_hal_can_frame_t err_frame;
    assert_int_equal(run(l, 5u, FJA_CAN_FN_ERROR, &err_frame), 1u);
    fja_can_error_info_t e;
    assert_int_equal(fja_can_decode_error(&err_frame, NULL, &e), FJA_OK);
    assert_int_equal(e.reason, FJA_CAN_REASON_DLC);
}

static void check_sensor_fault(sim_loop_t *l, fja_hal_sim_enc_t which, fja_hal_sim_enc_fault_t kind)
{
    send_cmd(l, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    send_cmd(l, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 3.0f});
    (void)run(l, 300u, FJA_CAN_FN_STATUS, NULL);
    assert_true(fabsf(fja_hal_sim_applied_current(&l->backend)) > 0.0f);
    fja_hal_sim_set_encoder_fault(&l->backend, which, kind);
    (void)run(l, (uint32_t)l->app_cfg.stale_ticks + 2u, FJA_CAN_FN_STATUS, NULL);
    const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
    assert_true((tel->ctrl.fault & FJA_FAULT_BIT_SENSOR) != 0u);
    assert_true(l->backend.fault_output);
    assert_true(fja_hal_sim_applied_current(&l->backend) == 0.0f);
}

static void test_frozen_motor_encoder_latches_a_sensor_fault(void **state)
{
    check_sensor_fault(*state, FJA_HAL_SIM_ENC_MOTOR, FJA_HAL_SIM_ENC_FROZEN);
}

static void test_invalid_joint_encoder_latches_a_sensor_fault(void **state)
{
    check_sensor_fault(*state, FJA_HAL_SIM_ENC_JOINT, FJA_HAL_SIM_ENC_INVALID);
}

/* The identification over CAN on the grounded simulated actuator: one
 * IDENT_LOG frame per tick, carrying the counts the firmware read and the
 * current it wrote; the angles reconstructed from the frames at mid-count
 * are the firmware's; the spring rings and the run ends by itself. */
static void test_identification_over_can_logs_every_tick(void **state)
{
    sim_loop_t *l = *state;
    const fja_cmd_t start = {.kind = FJA_CMD_START_IDENT,
                             .ident_kind = FJA_IDENT_PRBS,
                             .ident_amplitude_a = 1.0f,
                             .ident_duration_s = 2.0f,
                             .ident_prbs_hold_ticks = 25u};
    send_cmd(l, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}); /* addressed to the node, then START */
    send_cmd(l, &start);
    const double motor_rad_per_count = FJA_TWO_PI / (double)l->app_cfg.motor_enc.counts_per_rev;
    uint32_t logs = 0u;
    double max_defl = 0.0;
    int64_t motor = 0;
    int32_t motor_lo_prev = 0;
    for (uint32_t n = 0; n < 2100u; ++n) {
        sim_loop_tick(l, NULL);
        const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
        uint32_t here = 0u;
        fja_hal_can_frame_t f;
        while (fja_hal_sim_take_tx(&l->backend, &f) == FJA_OK) {
            if (fja_can_function_of(&f) != FJA_CAN_FN_IDENT_LOG) {
                continue;
            }
            fja_can_ident_log_t lg;
            assert_int_equal(fja_can_decode_ident_log(&f, NULL, &lg), FJA_OK);
            /* The host's unwrapping: modular differences of the low word. */
            motor = (logs == 0u)
                        ? lg.motor_count
                        : motor + (int32_t)((uint32_t)lg.motor_count - (uint32_t)motor_lo_prev);
            motor_lo_prev = lg.motor_count;
            assert_int_equal(motor, tel->motor_count);
            assert_int_equal(lg.joint_count, (int16_t)tel->joint_count);
            assert_float_equal(lg.current_a, tel->current_cmd_a, 0.5e-3f);
            const double th_m = ((double)motor + 0.5) * motor_rad_per_count;
            assert_float_equal(th_m, (double)tel->theta_m_rad, 1e-6);
            ++here;
            ++logs;
        }
        assert_int_equal(here, n < 2000u ? 1u : 0u);
        const double defl = fabs(l->plant.theta_m_rad - l->plant.theta_h_rad);
        max_defl = defl > max_defl ? defl : max_defl;
    }
    const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
    assert_int_equal(logs, 2000u);
    assert_int_equal(tel->ident_state, FJA_APP_IDENT_COMPLETED);
    assert_int_equal(tel->ctrl.fault, 0u);
    assert_true(tel->current_cmd_a == 0.0f);
    assert_true(max_defl > 0.05); /* it was excited */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_identification_over_can_logs_every_tick, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_torque_commanded_over_can_appears_at_the_spring, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_malformed_frame_is_answered_with_an_error_frame, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_frozen_motor_encoder_latches_a_sensor_fault, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_invalid_joint_encoder_latches_a_sensor_fault, setup,
                                        teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
