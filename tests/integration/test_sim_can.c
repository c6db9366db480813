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

static int setup(void **state)
{
    sim_loop_t *l = calloc(1u, sizeof *l);
    sim_params_t prm;
    sim_params_default(&prm);
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED,
                                .theta0_rad = sim_params_ground_angle_rad(&prm)};
    if (l == NULL || sim_loop_init(l, &prm, &ground) != SIM_OK) {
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
    assert_int_equal(fja_can_encode_cmd(l->app_cfg.can_node_id, cmd, &f), FJA_CAN_OK);
    assert_int_equal(fja_hal_sim_inject_rx(&l->hal, &f), FJA_HAL_OK);
}

/* Run n ticks; count the frames of one function code, keep the last one. */
static uint32_t run(sim_loop_t *l, uint32_t n, uint8_t function, fja_hal_can_frame_t *last)
{
    uint32_t count = 0u;
    for (uint32_t i = 0; i < n; ++i) {
        sim_loop_tick(l, NULL);
        fja_hal_can_frame_t f;
        while (fja_hal_sim_take_tx(&l->hal, &f) == FJA_HAL_OK) {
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
    assert_int_equal(fja_can_decode_status(&st_frame, NULL, &st), FJA_CAN_OK);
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
        FJA_CAN_OK);
    f.dlc = (uint8_t)(f.dlc == 8u ? 7u : f.dlc + 1u); /* wrong length for the function */
    assert_int_equal(fja_hal_sim_inject_rx(&l->hal, &f), FJA_HAL_OK);
    fja_hal_can_frame_t err_frame;
    assert_int_equal(run(l, 5u, FJA_CAN_FN_ERROR, &err_frame), 1u);
    fja_can_error_info_t e;
    assert_int_equal(fja_can_decode_error(&err_frame, NULL, &e), FJA_CAN_OK);
    assert_int_equal(e.reason, FJA_CAN_ERR_DLC);
}

static void check_sensor_fault(sim_loop_t *l, fja_hal_sim_enc_t which, fja_hal_sim_enc_fault_t kind)
{
    send_cmd(l, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    send_cmd(l, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 3.0f});
    (void)run(l, 300u, FJA_CAN_FN_STATUS, NULL);
    assert_true(fabsf(fja_hal_sim_applied_current(&l->hal)) > 0.0f);
    fja_hal_sim_set_encoder_fault(&l->hal, which, kind);
    (void)run(l, (uint32_t)l->app_cfg.stale_ticks + 2u, FJA_CAN_FN_STATUS, NULL);
    const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
    assert_true((tel->ctrl.fault & FJA_FAULT_SENSOR) != 0u);
    assert_true(l->hal.fault_output);
    assert_true(fja_hal_sim_applied_current(&l->hal) == 0.0f);
}

static void test_frozen_motor_encoder_latches_a_sensor_fault(void **state)
{
    check_sensor_fault(*state, FJA_HAL_SIM_ENC_MOTOR, FJA_HAL_SIM_ENC_FROZEN);
}

static void test_invalid_joint_encoder_latches_a_sensor_fault(void **state)
{
    check_sensor_fault(*state, FJA_HAL_SIM_ENC_JOINT, FJA_HAL_SIM_ENC_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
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
