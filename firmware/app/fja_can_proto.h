// SPDX-License-Identifier: Apache-2.0
/*
 * fja_can_proto.h - the CAN protocol of one joint (classical CAN, 29-bit ids).
 *
 * Identifiers are extended (29-bit).  Their low 11 bits are CANopen-like,
 * the function code above a 6-bit node id; above them sits a fixed prefix,
 *
 *     id = FJA_CAN_CMD_PREFIX | function << 6 | node   function 0..31, node 0..63
 *     FJA_CAN_CMD_PREFIX = 0x16000800: base identifier (bits 28..18) 0x580,
 *                          bits 17..11 = 0000001
 *
 * so a lower id (higher bus priority) means a more urgent function, and each
 * joint owns ids PREFIX + FUNCTION*64 + node.  fja_can_id() gives the low 11
 * bits, fja_can_cmd_id() the whole identifier.  The identifier plan
 * (docs/can-protocol.md): CANopen devices keep CiA 301's 11-bit predefined
 * connection set; a standard frame is never a command.  In arbitration a
 * 29-bit frame's base identifier is compared first (and a standard frame of
 * the same base wins), so every frame of this protocol loses to NMT, SYNC,
 * EMCY, TIME and the PDOs (base 0x000..0x57F) and wins over SDO (0x581..),
 * heartbeat (0x701..) and LSS; the drive link (fja_drive_link.h) shares the
 * base with bits 17..11 = 0, so its frames win over these.  Within the
 * protocol the order is the function code's: SET_MODE wins over STATUS.
 *
 * Node 0 is the broadcast address: every
 * joint accepts a command sent to node 0 (e.g. one SET_MODE DISABLED stops
 * the whole limb).  A joint's own node id is 1..63.
 *
 * All multi-byte fields are little-endian; floats are IEEE-754 binary32.
 *
 *  function  id (low 11)    dir    DLC  payload
 *  --------  ------------  -----  ---  ------------------------------------------
 *  0x01      0x040 + node  host>  1    SET_MODE      [0] mode, fja_mode_t 0..3
 *  0x02      0x080 + node  host>  4    SET_TORQUE    [0..3] tau_des float32, N m
 *  0x03      0x0C0 + node  host>  8    SET_IMPEDANCE [0..1] setpoint  int16, 1e-4 rad/LSB
 *                                                    [2..3] stiffness uint16, 0.01 N m/rad/LSB
 *                                                    [4..5] damping  uint16, 1e-3 N m s/rad/LSB
 *                                                    [6..7] tau offset int16, 0.01 N m/LSB
 *  0x04      0x100 + node  host>  0    CLEAR_FAULT   (no payload)
 *  0x05      0x140 + node  host>  1    SET_STRUCTURE [0] fja_structure_t 0..2
 *  0x08      0x200 + node  host>  0    STOP_IDENT    (no payload; accepted also when idle)
 *  0x09      0x240 + node  host>  8    START_IDENT   [0] fja_ident_kind_t: 0 PRBS, 1 chirp
 *                                                    [1..2] amplitude uint16, 1 mA/LSB
 *                                                    [3..4] duration uint16, 0.1 s/LSB
 *                                                    [5..6] bias int16, 1 mA/LSB
 *                                                    [7] PRBS: ticks per bit, 0 = 25;
 *                                                        chirp: f1 in Hz, 0 = 40 (f0 is
 *                                                        0.5 Hz either way)
 *  0x0C      0x300 + node  host>  0    HEARTBEAT     (no payload): restarts the command
 *                                                    watchdog, changes nothing else
 *  0x0D      0x340 + node  host>  2    ARM_IDENT     [0] 0xA5 (FJA_CAN_ARM_KEY)
 *                                                    [1] the node id again (never 0)
 *  0x0E      0x380 + node  >host  8    FAULT         [0] cause, fja_fault_t (fja_fault.h)
 *                                                    [1..3] tick counter, low 24 bits
 *                                                    [4..7] value float32 (per cause)
 *  0x10      0x400 + node  >host  4    ERROR         [0] reason: the fja_can_reason_t negated,
 *                                                        3 or 6..10 (e.g. 06 = wrong DLC)
 *                                                    [1] function code of the rejected
 *                                                        frame, 0xFF if it had none
 *                                                    [2] fja_err_t of the application
 *                                                        as int8 (REJECTED only, else 0)
 *                                                    [3] rejected-frame counter, mod 256
 *  0x11      0x440 + node  >host  8    STATUS        [0] mode (fja_mode_t)
 *                                                    [1] FJA_STATUS_* bits 0..5, bit 6 WARN,
 *                                                        bit 7 IDENT
 *                                                    [2] FJA_FAULT_BIT_* bits 0..7
 *                                                    [3] telemetry counter, mod 256
 *                                                    [4..5] tau_a  int16, 0.01 N m/LSB
 *                                                    [6..7] tau_des int16, 0.01 N m/LSB
 *  0x12      0x480 + node  >host  8    IDENT_LOG     [0..3] motor count int32: low 32 bits
 *                                                           of the unwrapped count
 *                                                    [4..5] joint count int16: low 16 bits
 *                                                    [6..7] current written int16, 1 mA/LSB
 *  0x18      0x600 + node  host>  5    START_CAL     [0..3] speed float32, rad/s, sign =
 *                                                           direction, 0 = 0.1 rad/s
 *                                                    [4] revolutions, 0 = 4 (at most 16)
 *  0x19      0x640 + node  >host  8    STATE         [0..1] joint angle int16, 1e-4 rad/LSB
 *                                                    [2..3] joint velocity int16,
 *                                                           1e-3 rad/s/LSB
 *                                                    [4..5] spring torque int16,
 *                                                           0.01 N m/LSB
 *                                                    bits 48..59 motor current int12,
 *                                                           0.01 A/LSB
 *                                                    bits 60..63 STATE counter, mod 16
 *
 * Function codes 0x06, 0x07 and 0x0A are the drive link's
 * (fja_drive_link.h), 0x0B and 0x13 the version query's
 * (fja_can_version.h); 0x00, 0x0F and 0x1A..0x1F are unassigned
 * (0x00 is left free for a CANopen NMT master).  The impedance fields range over
 * setpoint +-3.2767 rad, stiffness 0..655.35 N m/rad, damping
 * 0..65.535 N m s/rad, offset +-327.67 N m; the controller bounds stiffness
 * and damping further (fja_ctrl_set_setpoint, status IMP_CLIPPED).  In
 * STATUS, a torque outside +-327.67 N m saturates and a non-finite one
 * reads 0x8000 (FJA_CAN_TORQUE_NA).  STATUS byte 1 bit 7
 * (FJA_CAN_STATUS_IDENT) is set while an identification runs; bit 6
 * (FJA_CAN_STATUS_WARN) while a configuration warning stands (the command
 * watchdog or the deadline check configured off, parameters on their
 * defaults: fja_app.h FJA_APP_WARN_*); bits 0..5 are the controller's
 * FJA_STATUS_*.
 *
 * FAULT (fja_app.h, "Supervision") is raised once on the tick a cause
 * latches, for every cause that latches (a persistent cause sends no more
 * until CLEAR_FAULT), and retried on the following ticks until the port
 * takes it (FJA_APP_FAULT_QUEUE); its function code sits below the other
 * replies, so it wins arbitration over STATUS and ERROR.  STATUS byte 1
 * bits 0..3 are sticky: set when they happened on any tick since the
 * previous STATUS (FJA_APP_STICKY_STATUS).  STATUS byte 2 keeps the
 * controller's fault bits (the application's causes show as EXTERNAL or
 * SENSOR there).
 *
 * HEARTBEAT keeps the command watchdog (fja_app_cfg_t.command_timeout_ticks,
 * 100 ms by default) from expiring while a host holds a mode with no other
 * command to send.  ARM_IDENT, START_IDENT, START_CAL, PARAM_WRITE and
 * PARAM_CMD are refused from the broadcast node (FJA_ERR_CAN_BROADCAST);
 * PARAM_READ is answered, each node with its own VALUE frame.
 *
 * STATE carries the joint's state for a host that runs its own loop: the
 * joint angle and the joint velocity the controller uses (fja_app_cfg_t
 * joint_enc, the controller's filtered velocity of velocity_filter_hz), the
 * spring torque k (theta_m - theta_h) and the current written that tick (0
 * while faulted).  It is sent every fja_app_cfg_t.state_div ticks (0: never,
 * the default; 1: every tick) and, with state_reply, at the end of each tick
 * that took a SET_TORQUE or SET_IMPEDANCE (one frame when both fall on a
 * tick).  Its function code is the lowest in priority of every joint reply:
 * a stream of up to one frame per tick and joint never delays a FAULT,
 * ERROR, STATUS or PARAM_VALUE frame.  The fields saturate (angle
 * +-3.2767 rad, velocity +-32.767 rad/s, torque +-327.67 N m, current
 * +-20.47 A); a non-finite one reads INT16_MIN (the current -2048, decoded
 * as NaN).  The counter, incremented per STATE frame, lets a host count the
 * frames it lost.
 *
 * Joint-encoder calibration (fja_app.h, "Joint-encoder calibration"): a
 * bench joint with nothing attached, START_CAL after an ARM_IDENT addressed
 * to the node within the arming window; a refused one is answered with
 * REJECTED and the fja_err_t.  Its progress and outcome are read with
 * PARAM_READ of FJA_PARAMS_INDEX_CAL_STATE (fja_cal_state_t), its
 * coefficients with PARAM_READ of the staged joint_cal.* parameters.
 *
 * Identification (fja_app.h, grounded joint only; START_IDENT must follow an
 * ARM_IDENT addressed to the node within the arming window).  START_IDENT carries the
 * excitation of firmware/control/fja_ident.h; its order (11) and seed (1)
 * take their defaults, and the application validates the rest (amplitude
 * plus |bias| at most 50 % of the current limit, duration one tick to
 * 3600 s): a refused one is answered with REJECTED and the fja_err_t
 * (STATE: not DISABLED, faulted or already running; RANGE: a parameter).
 * While it runs the joint sends one IDENT_LOG frame per tick (1 kHz: about
 * 16 % of a 1 Mbit/s bus), low in priority.  The counts are those the
 * firmware read that tick, about zero_counts; the host unwraps them (the
 * motor moves far less than 2^31 counts, the joint less than 2^15, per
 * tick) and converts them to angles as fja_app.h does, at mid-count:
 * angle = direction (count + 1/2) 2 pi / counts_per_rev.  The current is
 * the command written that tick (held until the next), 0 on the tick a
 * fault aborted the run.  A frame the transmit queue drops is lost; there
 * is no sequence number in the frame, so a host that needs every tick
 * checks that consecutive motor counts move plausibly, or logs on the host
 * side of fja_app (fja_app_telemetry_t carries the same figures).
 *
 * Error handling: a command frame addressed to this joint that fails a
 * check below is rejected: it changes nothing, it is counted, and the joint
 * answers with an ERROR frame naming the reason.  A frame for another
 * device is not an error (it is ordinary bus traffic): any standard (11-bit)
 * frame (CANopen: NMT, SYNC 0x080, PDOs, SDO, heartbeat), a 29-bit frame
 * outside FJA_CAN_CMD_PREFIX, a frame for another node, and a frame whose
 * function is not a command (replies of other joints, the drive link of
 * fja_drive_link.h, unassigned codes) make fja_can_decode_cmd report
 * FJA_ERR_CAN_NODE, and the application drops them silently.  A command that
 * decodes but that the controller refuses (a mode change while a fault is
 * latched) is answered with reason FJA_CAN_REASON_REJECTED and the fja_err_t.
 *
 * Everything here is a pure function of its arguments: no state, no HAL
 * calls, bounded, safe in interrupt context and on the host (tools).
 */
#ifndef FJA_CAN_PROTO_H
#define FJA_CAN_PROTO_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_app.h"
#include "fja_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Function codes (bits 10..6 of the identifier). */
enum {
    FJA_CAN_FN_SET_MODE = 0x01,
    FJA_CAN_FN_SET_TORQUE = 0x02,
    FJA_CAN_FN_SET_IMPEDANCE = 0x03,
    FJA_CAN_FN_CLEAR_FAULT = 0x04,
    FJA_CAN_FN_SET_STRUCTURE = 0x05,
    FJA_CAN_FN_STOP_IDENT = 0x08,
    FJA_CAN_FN_START_IDENT = 0x09,
    FJA_CAN_FN_FAULT = 0x0E,
    FJA_CAN_FN_PARAM_READ = 0x14,
    FJA_CAN_FN_PARAM_WRITE = 0x15,
    FJA_CAN_FN_PARAM_CMD = 0x16,
    FJA_CAN_FN_PARAM_VALUE = 0x17,
    FJA_CAN_FN_HEARTBEAT = 0x0C,
    FJA_CAN_FN_ARM_IDENT = 0x0D,
    FJA_CAN_FN_ERROR = 0x10,
    FJA_CAN_FN_STATUS = 0x11,
    FJA_CAN_FN_IDENT_LOG = 0x12,
    FJA_CAN_FN_START_CAL = 0x18,
    FJA_CAN_FN_STATE = 0x19
};

/** STATUS byte 1, bit 7: an identification runs. */
#define FJA_CAN_STATUS_IDENT 0x80u
/** STATUS byte 1, bit 6: a configuration warning stands (fja_app.h FJA_APP_WARN_*). */
#define FJA_CAN_STATUS_WARN 0x40u
/** ARM_IDENT byte 0. */
#define FJA_CAN_ARM_KEY 0xA5u

#define FJA_CAN_NODE_BROADCAST 0u
#define FJA_CAN_NODE_MAX       63u
#define FJA_CAN_NODE_MASK      0x03Fu /**< the node bits of an identifier */
#define FJA_CAN_ID_MAX         0x7FFu /**< the largest low part (fja_can_id) */
#define FJA_CAN_EXT_ID_MAX     0x1FFFFFFFu
/** The prefix of every command-protocol identifier (bits 28..11). */
#define FJA_CAN_CMD_PREFIX 0x16000800u
/** The bits of a 29-bit identifier that hold a prefix. */
#define FJA_CAN_PREFIX_MASK 0x1FFFF800u
/** The base identifier (bits 28..18) shared by the command protocol and the drive link. */
#define FJA_CAN_BASE_ID   0x580u
#define FJA_CAN_FN_NONE   0xFFu     /**< ERROR byte 1 when the frame had no function code */
#define FJA_CAN_TORQUE_NA INT16_MIN /**< STATUS torque field: value not finite */

/** Scalings of the fixed-point fields (value = raw * LSB). */
#define FJA_CAN_IMP_SETPOINT_LSB_RAD     1.0e-4f
#define FJA_CAN_IMP_STIFFNESS_LSB_NM_RAD 0.01f
#define FJA_CAN_IMP_DAMPING_LSB_NMS      1.0e-3f
#define FJA_CAN_TORQUE_LSB_NM            0.01f
#define FJA_CAN_IDENT_CURRENT_LSB_A      1.0e-3f
#define FJA_CAN_IDENT_COUNTS_PER_A       1000.0f /**< 1 / the LSB, exact: fields are divided by it */
#define FJA_CAN_IDENT_DURATION_LSB_S     0.1f
#define FJA_CAN_CURRENT_NA               INT16_MIN /**< IDENT_LOG current: not finite */
#define FJA_CAN_STATE_ANGLE_LSB_RAD      1.0e-4f
#define FJA_CAN_STATE_VELOCITY_LSB_RAD_S 1.0e-3f
#define FJA_CAN_STATE_CURRENT_LSB_A      0.01f
#define FJA_CAN_STATE_CURRENT_MAX        2047    /**< largest STATE current field (12 bits) */
#define FJA_CAN_STATE_CURRENT_NA         (-2048) /**< STATE current field: not finite */

/*
 * Return codes.  The functions of this module return FJA_OK or a code of
 * fja_err_t (fja_err.h): FJA_ERR_NULL (a NULL pointer argument, never on
 * the wire), FJA_ERR_CAN_EXTENDED (not an identifier of this protocol: a
 * standard frame, a 29-bit id outside FJA_CAN_CMD_PREFIX; reply decoders,
 * decode_cmd reports NODE), FJA_ERR_CAN_RTR
 * (a remote request; the protocol uses none), FJA_ERR_CAN_NODE (decode_cmd:
 * not this node's command, another node or device, see above, dropped
 * silently; encode: node id out of range), FJA_ERR_CAN_FUNCTION (not the
 * function decoded; reply decoders, decode_cmd reports NODE),
 * FJA_ERR_CAN_DLC (data length differs from the one the function defines),
 * FJA_ERR_NONFINITE (a float field is NaN or infinite), FJA_ERR_RANGE (a
 * field is out of range: mode, structure; on encode: not representable).
 * The application adds FJA_ERR_CAN_REJECTED (decoded, but refused: see its
 * fja_err_t) and FJA_ERR_CAN_BROADCAST (ARM_IDENT, START_IDENT, START_CAL,
 * PARAM_WRITE or PARAM_CMD sent to the broadcast node).
 */

/**
 * ERROR frame reasons: a wire enumeration, values stable.  Byte 0 of the
 * frame carries the value negated (3, 6..11); fja_can_error_info_t.reason
 * holds it as here.  Rows: (name, value, the fja_err_t it reports).
 */
#define FJA_CAN_REASON_LIST(X)               \
    X(RTR, -3, FJA_ERR_CAN_RTR)              \
    X(DLC, -6, FJA_ERR_CAN_DLC)              \
    X(NONFINITE, -7, FJA_ERR_NONFINITE)      \
    X(RANGE, -8, FJA_ERR_RANGE)              \
    X(REJECTED, -9, FJA_ERR_CAN_REJECTED)    \
    X(BROADCAST, -10, FJA_ERR_CAN_BROADCAST) \
    X(CAUSE_PERSISTS, -11, FJA_ERR_CAN_CAUSE_PERSISTS)

typedef enum {
    FJA_CAN_REASON_NONE = 0, /**< not a reason: a code no ERROR frame reports */
#define FJA_CAN_REASON_X_(name, value, err) FJA_CAN_REASON_##name = (value),
    FJA_CAN_REASON_LIST(FJA_CAN_REASON_X_)
#undef FJA_CAN_REASON_X_
} fja_can_reason_t;

/**
 * The ERROR reason that reports err (a code of decode_cmd or the
 * application's REJECTED / BROADCAST).
 * @retval FJA_CAN_REASON_* the reason of err's FJA_CAN_REASON_LIST row
 * @retval FJA_CAN_REASON_NONE err has no row (FJA_OK, NULL, NODE, ...)
 */
fja_can_reason_t fja_can_reason_of(int err);

/**
 * The fja_err_t an ERROR reason reports (for messages: fja_err_name).
 * @retval FJA_ERR_CAN_RTR reason RTR
 * @retval FJA_ERR_CAN_DLC reason DLC
 * @retval FJA_ERR_NONFINITE reason NONFINITE
 * @retval FJA_ERR_RANGE reason RANGE, or reason is not a reason of the list
 * @retval FJA_ERR_CAN_REJECTED reason REJECTED
 * @retval FJA_ERR_CAN_BROADCAST reason BROADCAST
 * @retval FJA_ERR_CAN_CAUSE_PERSISTS reason CAUSE_PERSISTS
 */
int fja_can_reason_err(int reason);

/** Telemetry carried by a STATUS frame. */
typedef struct {
    fja_mode_t mode;
    uint8_t status;   /**< FJA_STATUS_* bits 0..7 */
    uint8_t fault;    /**< FJA_FAULT_BIT_* bits 0..7 */
    uint8_t counter;  /**< telemetry frame counter, wraps */
    float tau_a_nm;   /**< measured spring torque, 0.01 N m resolution */
    float tau_des_nm; /**< desired torque used, 0.01 N m resolution */
} fja_can_status_t;

/** What an ERROR frame reports. */
typedef struct {
    int8_t reason;        /**< fja_can_reason_t (negative, FJA_CAN_REASON_RTR..BROADCAST) */
    uint8_t function;     /**< function code of the rejected frame, FJA_CAN_FN_NONE if none */
    int8_t app_err;       /**< fja_err_t when reason is REJECTED; the fja_fault_t of the
                               cause when CAUSE_PERSISTS; else 0 */
    uint8_t reject_count; /**< rejected frames so far, mod 256 */
} fja_can_error_info_t;

/** What an IDENT_LOG frame carries (one identification tick). */
typedef struct {
    int32_t motor_count; /**< low 32 bits of the unwrapped motor count */
    int16_t joint_count; /**< low 16 bits of the unwrapped joint count */
    float current_a;     /**< current written that tick, 1 mA resolution, saturates at +-32.767 A */
} fja_can_ident_log_t;

/** What a STATE frame carries (one tick of the joint). */
typedef struct {
    float angle_rad;      /**< joint angle, 1e-4 rad resolution */
    float velocity_rad_s; /**< joint velocity (the controller's filtered one), 1e-3 rad/s */
    float tau_a_nm;       /**< spring torque, 0.01 N m resolution */
    float current_a;      /**< current written that tick, 0.01 A resolution */
    uint8_t counter;      /**< STATE frame counter, 4 bits on the wire (encode takes the low 4) */
} fja_can_state_t;

/** What a PARAM_VALUE frame carries (the answer to a PARAM_* command). */
typedef struct {
    uint16_t index; /**< parameter index, FJA_CAN_PARAM_NO_INDEX for PARAM_CMD */
    uint8_t op;     /**< FJA_CAN_PARAM_OP_* */
    int8_t result;  /**< 0 or a negative error code */
    uint32_t value; /**< the parameter's record bits (0 when result != 0) */
} fja_can_param_value_t;

enum {
    FJA_CAN_PARAM_OP_READ = 1,
    FJA_CAN_PARAM_OP_WRITE = 2,
    FJA_CAN_PARAM_OP_SAVE = 3,
    FJA_CAN_PARAM_OP_RESTORE = 4,
    FJA_CAN_PARAM_OP_REVERT = 5
};
#define FJA_CAN_PARAM_NO_INDEX 0xFFFFu

/**
 * Encode a PARAM_VALUE frame (node 1..63); codes as the other replies.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL pv or frame is NULL
 * @retval FJA_ERR_CAN_NODE node 0 or above 63
 */
int fja_can_encode_param_value(uint8_t node, const fja_can_param_value_t *pv,
                               fja_hal_can_frame_t *frame);
/**
 * Decode a PARAM_VALUE frame (any node); codes as the other replies.
 * @retval FJA_OK decoded
 * @retval FJA_ERR_NULL frame or pv is NULL
 * @retval FJA_ERR_CAN_EXTENDED not an identifier of this protocol
 * @retval FJA_ERR_CAN_RTR a remote request
 * @retval FJA_ERR_CAN_FUNCTION not a PARAM_VALUE
 * @retval FJA_ERR_CAN_DLC the wrong data length
 */
int fja_can_decode_param_value(const fja_hal_can_frame_t *frame, uint8_t *node,
                               fja_can_param_value_t *pv);

/** What a FAULT frame carries (one latching cause). */
typedef struct {
    uint8_t code;  /**< fja_fault_t */
    uint32_t tick; /**< the application's tick counter when it latched (24 bits on the wire) */
    float value;   /**< the figure that tripped it (fja_fault_t says which) */
} fja_can_fault_t;

/** The low 11 bits of the identifier of (function, node); no range check. */
static inline uint32_t fja_can_id(uint32_t function, uint32_t node)
{
    return ((function & 0x1Fu) << 6) | (node & 0x3Fu);
}

/** The whole 29-bit identifier of (function, node), sent with `extended` set. */
static inline uint32_t fja_can_cmd_id(uint32_t function, uint32_t node)
{
    return FJA_CAN_CMD_PREFIX | fja_can_id(function, node);
}

/**
 * True when frame carries an identifier of this protocol: extended, not
 * above 29 bits, prefix FJA_CAN_CMD_PREFIX (any function, any node).
 */
bool fja_can_is_proto_id(const fja_hal_can_frame_t *frame);

/** Function code of a frame: bits 10..6 of a command-protocol id
 * (fja_can_is_proto_id), FJA_CAN_FN_NONE otherwise. */
uint8_t fja_can_function_of(const fja_hal_can_frame_t *frame);

/**
 * Decode a command frame for node my_node (1..63).  Checks, in this order:
 * NULL (FJA_ERR_NULL); other devices' traffic (NODE): a standard frame, a
 * 29-bit id outside FJA_CAN_CMD_PREFIX, a node that is neither my_node nor broadcast, a function
 * that is not a command; then not RTR (RTR), DLC (DLC), floats finite
 * (NONFINITE), enums in range (RANGE).  Returns 0 and
 * fills *cmd, or a negative fja_err_t with *cmd untouched.  Fields of
 * *cmd that the command does not use are zero.  A my_node outside 1..63
 * returns FJA_ERR_CAN_NODE.
 * @retval FJA_OK decoded, *cmd filled
 * @retval FJA_ERR_NULL frame or cmd is NULL
 * @retval FJA_ERR_CAN_NODE not this node's command (dropped silently), or my_node outside 1..63
 * @retval FJA_ERR_CAN_RTR a remote request
 * @retval FJA_ERR_CAN_DLC the wrong data length
 * @retval FJA_ERR_NONFINITE a float field is NaN or infinite
 * @retval FJA_ERR_RANGE an enum or key out of range
 */
int fja_can_decode_cmd(const fja_hal_can_frame_t *frame, uint8_t my_node, fja_cmd_t *cmd);

/**
 * Whether a frame is a stop for node my_node (1..63): SET_MODE DISABLED
 * addressed to it or to the broadcast node, one that fja_can_decode_cmd
 * accepts.  For receive paths that let a stop overtake the frames queued
 * before it (fja_bxcan.h, tools/node): a pure function of the frame, a
 * function-code test for most frames and one decode for a SET_MODE;
 * interrupt-safe.
 */
bool fja_can_is_stop(const fja_hal_can_frame_t *frame, uint8_t my_node);

/**
 * Encode a command for node (0..63; 0 broadcasts), for the host and the
 * tests.  Returns 0, FJA_ERR_NULL, FJA_ERR_CAN_NODE, FJA_ERR_NONFINITE,
 * or FJA_ERR_RANGE (unknown kind, mode or structure; an impedance field
 * outside its representable range - rounded to the nearest LSB otherwise;
 * for START_IDENT, a field the frame cannot carry with a value other than
 * its default: PRBS order and seed, chirp f0, hold ticks or f1 above 255).
 * *frame is untouched on error.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL cmd or frame is NULL
 * @retval FJA_ERR_CAN_NODE node above 63
 * @retval FJA_ERR_NONFINITE a float field is NaN or infinite
 * @retval FJA_ERR_RANGE a field the frame cannot carry (see above)
 */
int fja_can_encode_cmd(uint8_t node, const fja_cmd_t *cmd, fja_hal_can_frame_t *frame);

/**
 * Encode a STATUS frame from node (1..63).  Returns 0, FJA_ERR_NULL or FJA_ERR_CAN_NODE.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_NODE node 0 or above 63
 */
int fja_can_encode_status(uint8_t node, const fja_can_status_t *st, fja_hal_can_frame_t *frame);

/**
 * Decode a STATUS frame (any node; *node receives it, may be NULL).  Returns
 * 0, FJA_ERR_NULL, EXTENDED, RTR, FUNCTION or DLC.  A torque field of
 * FJA_CAN_TORQUE_NA decodes as NaN.
 * @retval FJA_OK decoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_EXTENDED not an identifier of this protocol
 * @retval FJA_ERR_CAN_RTR a remote request
 * @retval FJA_ERR_CAN_FUNCTION not this function
 * @retval FJA_ERR_CAN_DLC the wrong data length
 */
int fja_can_decode_status(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_status_t *st);

/**
 * Encode an ERROR frame from node (1..63).  Returns 0, FJA_ERR_NULL or FJA_ERR_CAN_NODE.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_NODE node 0 or above 63
 */
int fja_can_encode_error(uint8_t node, const fja_can_error_info_t *e, fja_hal_can_frame_t *frame);

/** Decode an ERROR frame (any node).  Returns 0, FJA_ERR_NULL, EXTENDED, RTR, FUNCTION or DLC.
 * @retval FJA_OK decoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_EXTENDED not an identifier of this protocol
 * @retval FJA_ERR_CAN_RTR a remote request
 * @retval FJA_ERR_CAN_FUNCTION not this function
 * @retval FJA_ERR_CAN_DLC the wrong data length
 */
int fja_can_decode_error(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_error_info_t *e);

/** Encode an IDENT_LOG frame from node (1..63).  Returns 0, FJA_ERR_NULL or FJA_ERR_CAN_NODE.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_NODE node 0 or above 63
 */
int fja_can_encode_ident_log(uint8_t node, const fja_can_ident_log_t *lg,
                             fja_hal_can_frame_t *frame);

/**
 * Decode an IDENT_LOG frame (any node).  Returns 0, FJA_ERR_NULL,
 * EXTENDED, RTR, FUNCTION or DLC; *lg untouched on error.  A current field
 * of FJA_CAN_CURRENT_NA decodes as NaN.
 * @retval FJA_OK decoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_EXTENDED not an identifier of this protocol
 * @retval FJA_ERR_CAN_RTR a remote request
 * @retval FJA_ERR_CAN_FUNCTION not this function
 * @retval FJA_ERR_CAN_DLC the wrong data length
 */
int fja_can_decode_ident_log(const fja_hal_can_frame_t *frame, uint8_t *node,
                             fja_can_ident_log_t *lg);

/**
 * Encode a STATE frame from node (1..63): each field saturates, a
 * non-finite one is sent as "not available".  Cost: four multiplications
 * and compares, no division.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_NODE node 0 or above 63
 */
int fja_can_encode_state(uint8_t node, const fja_can_state_t *st, fja_hal_can_frame_t *frame);

/**
 * Decode a STATE frame (any node).  A "not available" field decodes as
 * NaN; *st untouched on error.
 * @retval FJA_OK decoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_EXTENDED not an 11-bit identifier
 * @retval FJA_ERR_CAN_RTR a remote request
 * @retval FJA_ERR_CAN_FUNCTION not this function
 * @retval FJA_ERR_CAN_DLC the wrong data length
 */
int fja_can_decode_state(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_state_t *st);

/**
 * Encode a FAULT frame from node (1..63).  Returns 0, FJA_ERR_NULL or FJA_ERR_CAN_NODE.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_NODE node 0 or above 63
 */
int fja_can_encode_fault(uint8_t node, const fja_can_fault_t *ev, fja_hal_can_frame_t *frame);

/**
 * Decode a FAULT frame (any node).  Returns 0, FJA_ERR_NULL, EXTENDED,
 * RTR, FUNCTION or DLC; *ev untouched on error.  tick has its low 24 bits.
 * @retval FJA_OK decoded
 * @retval FJA_ERR_NULL a NULL pointer argument
 * @retval FJA_ERR_CAN_EXTENDED not an identifier of this protocol
 * @retval FJA_ERR_CAN_RTR a remote request
 * @retval FJA_ERR_CAN_FUNCTION not this function
 * @retval FJA_ERR_CAN_DLC the wrong data length
 */
int fja_can_decode_fault(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_fault_t *ev);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CAN_PROTO_H */
