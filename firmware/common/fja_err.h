// SPDX-License-Identifier: Apache-2.0
/*
 * fja_err.h - the one set of result codes, below every layer.
 *
 * Every function of the firmware, the HAL and its backends, the host
 * simulator and the host tools that can fail returns 0 (FJA_OK) or one of
 * these negative codes, so a value has one meaning wherever it is seen.
 * Each layer owns a range of values:
 *
 *      0          FJA_OK
 *     -1 ..  -19  common: argument and state errors, any layer (FJA_ERR_*)
 *    -20 ..  -39  parameter store, firmware/app/fja_params.h (FJA_ERR_PARAMS_*)
 *    -40 ..  -59  HAL and its backends, board bring-up (FJA_ERR_HAL_*, FJA_ERR_BOARD_*)
 *    -60 ..  -79  CAN protocol, drive link, application (FJA_ERR_CAN_*, FJA_ERR_DL_*)
 *    -80 ..  -99  reserved for the CANopen layer (FJA_ERR_CO_*)
 *   -100 .. -119  host simulator, host_sim/ (FJA_ERR_SIM_*)
 *   -120 .. -139  host tools, tools/ (FJA_ERR_TOOL_*)
 *
 * A layer uses a common code where the meaning is the common one (a NULL
 * pointer is FJA_ERR_NULL everywhere) and adds codes only for what is its
 * own.  The common codes and the parameter-store codes keep the values
 * they have on the wire (ERROR app_err, PARAM_VALUE result); the values
 * the protocol itself puts in a frame (the ERROR reason, the FAULT cause,
 * the STATUS fault bits, the exit codes of the tools) are separate wire
 * enumerations, mapped from these where they meet (fja_can_proto.h,
 * fja_fault.h, tools/can/can_util.h).
 *
 * FJA_ERR_LIST is the table all of this is generated from: one row per
 * code, (name, value, layer, text).  tests/unit/test_err.c checks every
 * row against its layer's range and that no value or text repeats.
 *
 * Each function that returns a code lists, in its header's doc comment,
 * FJA_OK and every code it can return, one "@retval CODE meaning" line per
 * code; build.retval (tests/build/check_retval.py) fails on a function
 * without them or on a name this table does not define.
 */
#ifndef FJA_ERR_H
#define FJA_ERR_H

#ifdef __cplusplus
extern "C" {
#endif

/** The layers and their ranges: (layer, highest value, lowest value). */
#define FJA_ERR_LAYER_LIST(X) \
    X(OK, 0, 0)               \
    X(COMMON, -1, -19)        \
    X(PARAMS, -20, -39)       \
    X(HAL, -40, -59)          \
    X(CAN, -60, -79)          \
    X(CO, -80, -99)           \
    X(SIM, -100, -119)        \
    X(TOOL, -120, -139)

/** Every result code: (name, value, layer, what it means). */
#define FJA_ERR_LIST(X)                                                                       \
    X(FJA_OK, 0, OK, "ok")                                                                    \
    /* common */                                                                              \
    X(FJA_ERR_NULL, -1, COMMON, "NULL argument")                                              \
    X(FJA_ERR_RANGE, -2, COMMON, "value out of its documented range")                         \
    X(FJA_ERR_NONFINITE, -3, COMMON, "value is NaN or infinite")                              \
    X(FJA_ERR_DESIGN, -4, COMMON, "no stable design for these parameters")                    \
    X(FJA_ERR_STATE, -5, COMMON, "not allowed in the present state")                          \
    /* parameter store */                                                                     \
    X(FJA_ERR_PARAMS_FLASH, -20, PARAMS, "flash failed or a save did not verify")             \
    X(FJA_ERR_PARAMS_FORMAT, -21, PARAMS, "not a valid parameter record")                     \
    /* HAL */                                                                                 \
    X(FJA_ERR_HAL_ARG, -40, HAL, "HAL: NULL pointer or value out of range")                   \
    X(FJA_ERR_HAL_EMPTY, -41, HAL, "HAL: no frame waiting")                                   \
    X(FJA_ERR_HAL_FULL, -42, HAL, "HAL: transmit queue full, frame dropped")                  \
    X(FJA_ERR_HAL_IO, -43, HAL, "HAL: the peripheral or the bus reported an error")           \
    X(FJA_ERR_HAL_NOT_READY, -44, HAL, "HAL: part missing or not initialised")                \
    X(FJA_ERR_HAL_SC_NAME, -45, HAL, "SocketCAN: empty or too long an interface name")        \
    X(FJA_ERR_HAL_SC_NO_IFACE, -46, HAL, "SocketCAN: no such interface")                      \
    X(FJA_ERR_HAL_SC_NOT_CAN, -47, HAL, "SocketCAN: not a CAN interface")                     \
    X(FJA_ERR_HAL_SC_DOWN, -48, HAL, "SocketCAN: the interface is down")                      \
    X(FJA_ERR_HAL_SC_SOCKET, -49, HAL, "SocketCAN: socket, setsockopt or bind failed")        \
    X(FJA_ERR_HAL_SC_PERM, -50, HAL, "SocketCAN: not permitted")                              \
    X(FJA_ERR_HAL_SC_NETLINK, -51, HAL, "SocketCAN: libsocketcan could not read or set it")   \
    X(FJA_ERR_BOARD_CLK_HSE, -52, HAL, "board: the crystal did not start")                    \
    X(FJA_ERR_BOARD_CLK_PLL, -53, HAL, "board: the PLL did not lock")                         \
    X(FJA_ERR_BOARD_CLK_SWITCH, -54, HAL, "board: SYSCLK did not switch to the PLL")          \
    /* CAN protocol, drive link, application */                                               \
    X(FJA_ERR_CAN_EXTENDED, -60, CAN, "not an identifier of this protocol")                   \
    X(FJA_ERR_CAN_RTR, -61, CAN, "remote request")                                            \
    X(FJA_ERR_CAN_NODE, -62, CAN, "wrong node")                                               \
    X(FJA_ERR_CAN_FUNCTION, -63, CAN, "unknown function")                                     \
    X(FJA_ERR_CAN_DLC, -64, CAN, "wrong DLC")                                                 \
    X(FJA_ERR_CAN_REJECTED, -65, CAN, "refused by the application")                           \
    X(FJA_ERR_CAN_BROADCAST, -66, CAN, "not allowed by broadcast")                            \
    X(FJA_ERR_DL_NOT_LINK, -67, CAN, "not a drive-link frame of this kind")                   \
    X(FJA_ERR_DL_FORMAT, -68, CAN, "drive link: RTR, wrong DLC or a reserved bit set")        \
    X(FJA_ERR_CAN_CAUSE_PERSISTS, -69, CAN, "a fault's cause is still present")               \
    /* CANopen master (firmware/canopen/) */                                                  \
    X(FJA_ERR_CO_TIMEOUT, -80, CO, "CANopen: no answer within the configured time")           \
    X(FJA_ERR_CO_ABORT, -81, CO, "CANopen: the SDO server aborted the transfer")              \
    X(FJA_ERR_CO_PROTOCOL, -82, CO, "CANopen: a malformed or unexpected answer")              \
    X(FJA_ERR_CO_BUSY, -83, CO, "CANopen: an SDO transfer is already in progress")            \
    X(FJA_ERR_CO_OVERFLOW, -84, CO, "CANopen: the data do not fit the caller's buffer")       \
    /* host simulator */                                                                      \
    X(FJA_ERR_SIM_FIRMWARE, -100, SIM, "simulator: the firmware rejected its configuration")  \
    X(FJA_ERR_SIM_IO, -101, SIM, "simulator: a file could not be read or written")            \
    X(FJA_ERR_SIM_SYNTAX, -102, SIM, "simulator: a parameter file or argument did not parse") \
    /* host tools */                                                                          \
    X(FJA_ERR_TOOL_SYSTEM, -120, TOOL, "tool: a system call failed (errno says why)")         \
    X(FJA_ERR_TOOL_SYNTAX, -121, TOOL, "tool: a file's line did not parse or held a bad value")

/** Every result code (0 is success); see FJA_ERR_LIST. */
typedef enum {
#define FJA_ERR_X_(name, value, layer, text) name = (value),
    FJA_ERR_LIST(FJA_ERR_X_)
#undef FJA_ERR_X_
} fja_err_t;

/**
 * What code means, for messages: the text of its FJA_ERR_LIST row, or
 * "unknown error" for a value that is not a code.  Never NULL.
 */
const char *fja_err_name(int code);

#ifdef __cplusplus
}
#endif

#endif /* FJA_ERR_H */
