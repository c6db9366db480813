// SPDX-License-Identifier: Apache-2.0
/*
 * fja_can_cli.h - the parts of fja_can that need no CAN interface, so the
 * unit tests can reach them: the parameter table by name (fja_params.h's
 * indices, in the order of fja_params.c's record), the text of a value and
 * its parsing, the `params` subcommand's arguments, and the frames of
 * `arm` / `ident`.
 */
#ifndef FJA_CAN_CLI_H
#define FJA_CAN_CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "fja_app.h"
#include "fja_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How a parameter's 4 record bits read (fja_params.c's types). */
typedef enum {
    FJC_T_F32 = 'f',  /**< float32 bits */
    FJC_T_UINT = 'u', /**< unsigned integer of `size` bytes, zero-extended */
    FJC_T_INT = 'i',  /**< signed integer of `size` bytes, sign-extended */
    FJC_T_MOD = 'm',  /**< encoder modulus 2..2^32, stored as modulus - 1 */
    FJC_T_BOOL = 'b', /**< 0 or 1 */
    FJC_T_RO = 'r'    /**< read only (a counter or a status word): unsigned */
} fjc_type_t;

typedef struct {
    uint16_t index;
    const char *name; /**< the fja_app_cfg_t member ("ctrl.current_max_a") */
    fjc_type_t type;
    uint16_t offset; /**< offsetof(fja_app_cfg_t, member); 0 for read-only entries */
    uint8_t size;    /**< sizeof the member; 0 for read-only entries */
} fjc_param_t;

/** Every parameter fja_can knows: the record's 0..FJA_PARAMS_COUNT-1, then the read-only ones. */
const fjc_param_t *fjc_params(size_t *count);

/** The entry of an index, or NULL. */
const fjc_param_t *fjc_param_by_index(uint32_t index);

/** An index given as a number (decimal or 0x...) or a name; NULL if neither. */
const fjc_param_t *fjc_param_lookup(const char *text);

/** The value of record bits as text ("7.5", "-1", "4096"); an unknown index prints hex. */
void fjc_param_format(const fjc_param_t *p, uint32_t bits, char *buf, size_t len);

/** Parse a value for p into record bits; false when it is not a value p can hold. */
bool fjc_param_parse(const fjc_param_t *p, const char *text, uint32_t *bits);

/** What `fja_can params ...` asks for. */
typedef enum {
    FJC_PARAMS_GET,
    FJC_PARAMS_SET,
    FJC_PARAMS_SAVE,
    FJC_PARAMS_DUMP,
    FJC_PARAMS_RESTORE,
    FJC_PARAMS_LOAD
} fjc_params_op_t;

typedef struct {
    fjc_params_op_t op;
    uint8_t node;
    const fjc_param_t *param; /**< GET, SET */
    const char *path;         /**< DUMP: the parameter file to write too (NULL: none); LOAD */
    fja_cmd_t cmd; /**< the command to send (DUMP: a PARAM_READ, index filled per read) */
} fjc_params_req_t;

/**
 * Parse `NODE get INDEX | NODE set INDEX VALUE | NODE save | NODE dump [FILE] |
 * NODE restore | NODE load FILE` (argv after "params").  True with *req
 * filled; false with a one-line reason in err.
 */
bool fjc_params_args(int argc, char **argv, fjc_params_req_t *req, char *err, size_t errlen);

/**
 * The record parameter a parameter file's name stands for: its own (the
 * CAN name, as dump prints it), or an older file name of it, the host
 * simulator's and fja_ident_fit's spelling: the CAN name with
 * "ctrl.design." and "ctrl." written "ctrl_" and every other "." written
 * "_" (ctrl_ph_taps for ctrl.design.ph_taps).  *old (may be NULL) says
 * which.  NULL when the name is neither, or names a read-only entry.
 */
const fjc_param_t *fjc_param_of_file_name(const char *name, bool *old);

/** One line of a parameter file, read: the parameter and its record bits. */
typedef struct {
    const fjc_param_t *param;
    uint32_t bits;
} fjc_file_value_t;

/**
 * Read a parameter file: `name = value` lines (fjc_param_of_file_name's
 * names; `#` starts a comment) or the `INDEX NAME VALUE` lines of `dump`
 * (a read-only entry, or a "(refused)" line, is skipped).  The whole file
 * is checked before anything is returned; on error, err holds a one-line
 * reason naming FILE:LINE.  Each old name is reported on warn (may be
 * NULL) as "FILE:LINE: OLD is the old name of NEW".
 * @retval FJA_OK out[0..*n-1] in file order
 * @retval FJA_ERR_TOOL_SYNTAX a line is not a parameter, holds a value it
 *         cannot hold, gives a parameter twice, or is one more than cap
 * @retval FJA_ERR_TOOL_SYSTEM the file cannot be opened or read
 */
int fjc_params_read_file(const char *path, fjc_file_value_t *out, size_t cap, size_t *n, FILE *warn,
                         char *err, size_t errlen);

/**
 * Write the record parameters of bits[0..FJA_PARAMS_COUNT-1] as `name = value` lines,
 * a `#` header line first.
 * @retval FJA_OK written
 * @retval FJA_ERR_TOOL_SYSTEM the file cannot be written (errno says why)
 */
int fjc_params_write_file(const char *path, const uint32_t *bits, const char *header);

/**
 * Write a joint-encoder calibration (the record bits of
 * joint_cal.cos_counts[0..7] and joint_cal.sin_counts[0..7], what
 * `fja_can calibrate` reads back) as a parameter file: a `#` header line
 * (header may be NULL), then `joint_cal.cos_counts[K] = value` lines, the
 * sine's after the cosine's.  fja_node --params and `params load` read it.
 * @retval FJA_OK written
 * @retval FJA_ERR_TOOL_SYSTEM the file cannot be written (errno says why)
 */
int fjc_cal_write_file(const char *path, const uint32_t cos_bits[FJA_CAL_HARMONICS],
                       const uint32_t sin_bits[FJA_CAL_HARMONICS], const char *header);

/**
 * The frames `fja_can ident` sends, in order: ARM_IDENT then START_IDENT
 * (the node refuses START_IDENT without an arming).  0, or the
 * fja_err_t of the encoder (node 0 is refused: FJA_ERR_CAN_NODE).
 * @retval FJA_OK frames[0..1] filled
 * @retval FJA_ERR_NULL start or frames is NULL, or start is not a START_IDENT or START_CAL
 * @retval FJA_ERR_CAN_NODE node 0 (broadcast) or above 63
 * @retval FJA_ERR_NONFINITE a float field of start is NaN or infinite
 * @retval FJA_ERR_RANGE a field of start the frame cannot carry
 */
int fjc_ident_frames(uint8_t node, const fja_cmd_t *start, fja_hal_can_frame_t frames[2]);

/**
 * `calibrate NODE [SPEED_RAD_S [REVOLUTIONS]]`: the node and the START_CAL
 * command (0 = the firmware's default for either); false with a message in
 * err when an argument is out of its range.
 */
bool fjc_cal_args(int argc, char **argv, uint8_t *node, fja_cmd_t *start, char *err, size_t errlen);

/** How long the run of START_CAL start takes, s (the firmware's plan, fja_app.h). */
double fjc_cal_duration_s(const fja_cmd_t *start);

/** A fja_cal_state_t as the tool prints it. */
const char *fjc_cal_state_name(uint32_t state);

/**
 * A FAULT frame's value, decoded for the causes that pack fields into it
 * (fja_fault.h): DRIVE_EMCY "EMCY 0x2310, error register 0x81",
 * DRIVE_HEARTBEAT "NMT state 4" or "no heartbeat", DRIVE_STATE
 * "statusword 0x0218", DRIVE_PDO "TPDO1 missing" or "TPDO1 length 6".
 * Writes "" for every other cause, and for a value that is not such a
 * packing (negative, fractional, too large).  Always terminates buf (len > 0).
 */
void fjc_fault_value_format(int cause, float value, char *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CAN_CLI_H */
