/*
 * dbc_frames.c - every frame of the two protocols, encoded by the
 * project's own C encoders with known field values, for check_dbc.py:
 *
 *     NAME ID DLC HEXDATA field=value ...
 *
 * The values are what a DBC decoder must read back from the bytes.
 */
#include <stdio.h>
#include <string.h>

#include "fja_can_proto.h"
#include "fja_can_version.h"
#include "fja_drive_link.h"

static void put(const char *name, const fja_hal_can_frame_t *f, const char *fields)
{
    printf("%s %03X %u ", name, (unsigned)f->id, (unsigned)f->dlc);
    for (unsigned i = 0; i < f->dlc; ++i) {
        printf("%02X", f->data[i]);
    }
    printf("%s %s\n", f->dlc == 0u ? "-" : "", fields);
}

int main(void)
{
    fja_hal_can_frame_t f;
    int bad = 0;
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE},
                              &f);
    put("SET_MODE", &f, "mode=2");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = -3.75f},
                              &f);
    put("SET_TORQUE", &f, "tau_des=-3.75");
    bad |= fja_can_encode_cmd(1,
                              &(fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                                           .imp_setpoint_rad = -0.5f,
                                           .imp_stiffness_nm_rad = 120.25f,
                                           .imp_damping_nms = 1.5f,
                                           .imp_tau_offset_nm = -2.5f},
                              &f);
    put("SET_IMPEDANCE", &f, "setpoint=-0.5 stiffness=120.25 damping=1.5 tau_offset=-2.5");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT}, &f);
    put("CLEAR_FAULT", &f, "");
    bad |= fja_can_encode_cmd(1,
                              &(fja_cmd_t){.kind = FJA_CMD_SET_STRUCTURE,
                                           .structure = FJA_STRUCT_NO_DOB},
                              &f);
    put("SET_STRUCTURE", &f, "structure=2");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_STOP_IDENT}, &f);
    put("STOP_IDENT", &f, "");
    bad |= fja_can_encode_cmd(1,
                              &(fja_cmd_t){.kind = FJA_CMD_START_IDENT,
                                           .ident_kind = FJA_IDENT_PRBS,
                                           .ident_amplitude_a = 1.5f,
                                           .ident_duration_s = 20.0f,
                                           .ident_bias_a = -0.25f,
                                           .ident_prbs_hold_ticks = 30u},
                              &f);
    put("START_IDENT", &f, "kind=0 amplitude=1.5 duration=20 bias=-0.25 hold_or_f1=30");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT}, &f);
    put("HEARTBEAT", &f, "");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}, &f);
    put("ARM_IDENT", &f, "key=165 node=1");
    bad |= fja_can_encode_cmd(1,
                              &(fja_cmd_t){.kind = FJA_CMD_START_CAL,
                                           .cal_speed_rad_s = -0.125f,
                                           .cal_revolutions = 3u},
                              &f);
    put("START_CAL", &f, "speed=-0.125 revolutions=3");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_PARAM_READ, .param_index = 0x201u},
                              &f);
    put("PARAM_READ", &f, "index=513");
    bad |= fja_can_encode_cmd(1,
                              &(fja_cmd_t){.kind = FJA_CMD_PARAM_WRITE, .param_index = 42u,
                                           .param_value = 0xC0DE0007u},
                              &f);
    put("PARAM_WRITE", &f, "index=42 value=3235774471");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_PARAM_RESTORE}, &f);
    put("PARAM_CMD", &f, "op=2");
    bad |= fja_can_encode_get_version(1, &f);
    put("GET_VERSION", &f, "");
    bad |= fja_can_encode_error(1,
                                &(fja_can_error_info_t){.reason = FJA_CAN_REASON_REJECTED,
                                                        .function = FJA_CAN_FN_SET_MODE,
                                                        .app_err = FJA_ERR_STATE, .reject_count = 17},
                                &f);
    put("ERROR", &f, "reason=9 function=1 app_err=-5 reject_count=17");
    bad |= fja_can_encode_status(1,
                                 &(fja_can_status_t){.mode = FJA_MODE_IMPEDANCE, .status = 0x21,
                                                     .fault = 0x0C, .counter = 200,
                                                     .tau_a_nm = -12.34f, .tau_des_nm = 5.67f},
                                 &f);
    put("STATUS", &f, "mode=3 status=33 fault=12 counter=200 tau_a=-12.34 tau_des=5.67");
    bad |= fja_can_encode_ident_log(1,
                                    &(fja_can_ident_log_t){.motor_count = -123456,
                                                           .joint_count = -321,
                                                           .current_a = 2.345f},
                                    &f);
    put("IDENT_LOG", &f, "motor_count=-123456 joint_count=-321 current=2.345");
    bad |= fja_can_encode_fault(1,
                                &(fja_can_fault_t){.code = FJA_FAULT_JOINT_JUMP,
                                                   .tick = 0x00ABCDEFu, .value = -41.5f},
                                &f);
    put("FAULT", &f, "code=7 tick=11259375 value=-41.5");
    bad |= fja_can_encode_param_value(1,
                                      &(fja_can_param_value_t){.index = 0x106u,
                                                               .op = FJA_CAN_PARAM_OP_READ,
                                                               .result = FJA_ERR_PARAMS_FLASH,
                                                               .value = 0x87654321u},
                                      &f);
    put("PARAM_VALUE", &f, "index=262 op=1 result=-20 value=2271560481");
    bad |= fja_can_encode_version(1, &(fja_can_version_t){0, 1, 0, 1}, &f);
    put("VERSION", &f, "major=0 minor=1 patch=0 link_version=1");
    bad |= fja_dl_encode_enc(1,
                             &(fja_dl_enc_t){.motor_raw = 4000000000u, .joint_raw = 16383u,
                                             .seq = 77u, .motor_valid = true,
                                             .joint_valid = false, .watchdog_fault = true},
                             &f);
    put("DRIVE_ENC", &f,
        "motor_raw=4000000000 joint_raw=16383 seq=77 motor_valid=1 joint_valid=0 watchdog=1");
    bad |= fja_dl_encode_cur(1, &(fja_dl_cur_t){.current_a = -7.125f, .seq = 99u, .enable = true},
                             &f);
    put("DRIVE_CUR", &f, "current=-7.125 seq=99 enable=1");
    bad |= fja_dl_encode_start(1,
                               &(fja_dl_start_t){.watchdog_ticks = 3u, .delay_ticks = 1u,
                                                 .lockstep = true, .tick_us = 40000u},
                               &f);
    put("DRIVE_START", &f, "version=1 watchdog_ticks=3 delay_ticks=1 lockstep=1 tick_us=40000");
    return bad != 0 ? 1 : 0;
}
