// SPDX-License-Identifier: Apache-2.0
/*
 * fja_params.h - the application's configuration in flash: two pages (A/B),
 * each holding at most one record, the newest valid one wins.
 *
 * Record (little-endian):
 *   [0..3]   magic 0x50414A46 ("FJAP")
 *   [4..5]   format version (FJA_PARAMS_VERSION)
 *   [6..7]   payload length in bytes (4 per parameter, FJA_PARAMS_COUNT of them)
 *   [8..11]  sequence number: each save writes the previous one + 1
 *   [12..15] CRC-32 (IEEE 802.3, reflected, init and final XOR 0xFFFFFFFF)
 *            of bytes 0..11 and the payload
 *   [16..]   payload: every parameter of the table in fja_params.c, in its
 *            order, as 4 bytes (float32 bits, or the integer zero-extended)
 * A record is valid when magic, version, length and CRC match and the
 * configuration it decodes to passes fja_app_init's checks.  Versions:
 *   7  86 parameters: version 6's, then the stuck-value bounds
 *      (motor_stuck_readings, joint_stuck_readings)
 *   6  84 parameters: version 5's, then the encoders' sample ages
 *      (ctrl.motor_age_us, ctrl.joint_age_us).  Still decoded (migrated):
 *      both stuck-value checks 0 (off); the next save writes 7
 *   5  82 parameters: version 4's, then the oscillation check's bounds
 *      (osc_mon.*) and the joint class.  Still decoded (migrated): both
 *      sample ages 0; the next save writes 7
 *   4  71 parameters: version 3's, then the STATE frame's rate and reply
 *      option (state_div, state_reply)
 *   3  69 parameters: version 2's, then the declared current-loop time
 *      constant (ctrl.design.current_tau_s).  Still decoded (migrated): STATE
 *      off; the next save writes 4
 *   2  68 parameters: version 1's, then the joint encoder's calibration
 *      (joint_cal.cos_counts[0..7], joint_cal.sin_counts[0..7], fja_cal.h),
 *      the declared delay (ctrl.design.delay_ticks) and the quiet joint
 *      path's corner (ctrl.joint_fuse_hz).  Still decoded (migrated): the
 *      current-loop time constant at its default; the next save writes 4
 *   1  the first 50 (length 200).  Still decoded (migrated): every field as
 *      stored, the calibration zero (none), the delay and the quiet path at
 *      their defaults, so a joint keeps its zero and its tuning across the
 *      update; the next save writes version 4.
 * Any other version or a length that is not its version's is refused
 * (FJA_ERR_PARAMS_FORMAT).
 *
 * Saving writes the page that does NOT hold the newest valid record: erase,
 * program the record, read it back.  The page with the old record is not
 * touched, so a power cut at any byte of a save leaves either the old
 * record (the new one is torn: its CRC fails) or the new one; loading takes
 * the valid record with the higher sequence number (compared modulo 2^32),
 * and defaults only when neither page holds a valid record.
 *
 * What is stored: the whole fja_app_cfg_t (actuator model and design,
 * gains' inputs, limits, encoder calibration, node id, supervision bounds).
 * Thread context only (flash erase); no globals, no allocation; the caller
 * owns fja_params_store_t.
 */
#ifndef FJA_PARAMS_H
#define FJA_PARAMS_H

#include <stddef.h>
#include <stdint.h>

#include "fja_app.h"
#include "fja_hal_flash.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_PARAMS_MAGIC   0x50414A46u
#define FJA_PARAMS_VERSION 7u
#define FJA_PARAMS_HEADER  16u
#define FJA_PARAMS_COUNT   86u
/** Version 6 records (before the stuck-value bounds, motor_stuck_readings
 * and joint_stuck_readings) held the first 84; they are still read, both
 * checks 0 (off). */
#define FJA_PARAMS_V6_COUNT 84u
/** Version 5 records (before the encoders' sample ages, ctrl.motor_age_us
 * and ctrl.joint_age_us) held the first 82; they are still read, both ages
 * 0 (the default). */
#define FJA_PARAMS_V5_COUNT 82u
/** Version 4 records (before the oscillation check's bounds, osc_mon.*,
 * and the joint class) held the first 78; they are still read, the bounds
 * at their defaults and the class the grounded bench (the default). */
#define FJA_PARAMS_V4_COUNT 78u
/** Version 3 records (before STATE's rate and reply option and the
 * sensor-consistency bounds, sensor_mon.*) held the first 69; they are
 * still read, STATE off and the bounds at their defaults. */
#define FJA_PARAMS_V3_COUNT 69u
/** Version 2 records (before the declared current-loop time constant) held
 * the first 68; they are still read, that one at its default. */
#define FJA_PARAMS_V2_COUNT 68u
/** Version 1 records (before the joint-encoder calibration, the declared
 * delay and the quiet joint path) held the first 50 parameters; they are
 * still read, the calibration taken as none and the other two at their
 * defaults. */
#define FJA_PARAMS_V1_COUNT 50u
#define FJA_PARAMS_RECORD   (FJA_PARAMS_HEADER + 4u * FJA_PARAMS_COUNT)

/** What the boot found (fja_params_load; FAULT value of FJA_FAULT_PARAMS).  Only STORED is
 * the record as the last save wrote it; FALLBACK and MIGRATED load a record but are not
 * "stored": the application latches PARAMS for them too (fja_app_params_status). */
typedef enum {
    FJA_PARAMS_BOOT_STORED = 0,           /**< the valid record of the current version, the
                                               other page blank or older and valid */
    FJA_PARAMS_BOOT_DEFAULTS_BLANK = 1,   /**< both pages erased: defaults */
    FJA_PARAMS_BOOT_DEFAULTS_CORRUPT = 2, /**< no valid record, something written: defaults */
    FJA_PARAMS_BOOT_FALLBACK = 3,         /**< one page corrupt (e.g. a torn save): the other
                                               page's record was loaded, which may be older */
    FJA_PARAMS_BOOT_MIGRATED = 4          /**< the loaded record is of an older version (its
                                               new parameters at their defaults) */
} fja_params_boot_t;

/** The boot loaded a record (STORED, FALLBACK, MIGRATED) rather than defaults. */
static inline int fja_params_boot_loaded(int boot)
{
    return boot == (int)FJA_PARAMS_BOOT_STORED || boot == (int)FJA_PARAMS_BOOT_FALLBACK ||
           boot == (int)FJA_PARAMS_BOOT_MIGRATED;
}

/* Error codes of this module besides the common ones (fja_err.h):
 * FJA_ERR_PARAMS_FLASH (the flash part failed, or a save did not verify),
 * FJA_ERR_PARAMS_FORMAT (not a valid record: magic, version, length, CRC). */

typedef struct fja_params_store {
    fja_hal_flash_t flash;
    uint32_t page_a; /**< page numbers of the two copies */
    uint32_t page_b;
    uint32_t seq;        /**< sequence number of the newest valid record (0: none) */
    int32_t newest_page; /**< page holding it, -1: none */
} fja_params_store_t;

/** CRC-32 (IEEE) of len bytes, continuing from crc (start with 0). */
uint32_t fja_params_crc32(uint32_t crc, const uint8_t *data, size_t len);

/**
 * Encode cfg as a record with sequence seq into buf (cap >= FJA_PARAMS_RECORD).
 * @retval >0 the length of the record
 * @retval FJA_ERR_NULL cfg or buf is NULL
 * @retval FJA_ERR_RANGE cap too small
 */
int fja_params_encode(const fja_app_cfg_t *cfg, uint32_t seq, uint8_t *buf, size_t cap);

/**
 * Decode a record of len bytes: 0 with *cfg and *seq set, or
 * FJA_ERR_PARAMS_FORMAT, or the fja_err_t of fja_app_init's checks of the
 * decoded values (*cfg untouched on any error).  Any bytes are safe input.
 * @retval FJA_OK decoded
 * @retval FJA_ERR_NULL buf, cfg or seq is NULL
 * @retval FJA_ERR_PARAMS_FORMAT not a valid record (magic, version, length, CRC)
 * @retval FJA_ERR_RANGE a decoded value outside the range fja_app_init accepts
 * @retval FJA_ERR_NONFINITE a decoded value is NaN or infinite
 * @retval FJA_ERR_DESIGN the decoded controller configuration has no stable design
 */
int fja_params_decode(const uint8_t *buf, size_t len, fja_app_cfg_t *cfg, uint32_t *seq);

/** Parameter indices beyond the record's 0 .. FJA_PARAMS_COUNT - 1 (read only). */
#define FJA_PARAMS_INDEX_JOINT_ZERO    40u    /**< joint_enc.zero_counts (the calibration) */
#define FJA_PARAMS_INDEX_NODE_ID       42u    /**< can_node_id */
#define FJA_PARAMS_INDEX_FAULT_COUNT   0x100u /**< + fja_fault_t: latchings since boot */
#define FJA_PARAMS_INDEX_BOOT          0x200u /**< fja_params_boot_t of this boot */
#define FJA_PARAMS_INDEX_WARNINGS      0x201u /**< FJA_APP_WARN_* */
#define FJA_PARAMS_INDEX_CAL_STATE     0x202u /**< fja_cal_state_t of the last START_CAL */
#define FJA_PARAMS_INDEX_RX_DROPPED    0x203u /**< frames the receive queue dropped when full */
#define FJA_PARAMS_INDEX_FAULT_LOST    0x204u /**< FAULT events lost (their queue was full) */
#define FJA_PARAMS_INDEX_CLIP_TORQUE   0x205u /**< ticks the current hit its limit */
#define FJA_PARAMS_INDEX_CLIP_TAU      0x206u /**< ticks the desired torque hit its limit */
#define FJA_PARAMS_INDEX_CLIP_IMP      0x207u /**< ticks the impedance gains were bounded */
#define FJA_PARAMS_INDEX_MOTOR_REPEATS 0x208u /**< longest run of unchanged motor readings */
#define FJA_PARAMS_INDEX_JOINT_REPEATS 0x209u /**< longest run of unchanged joint readings */

/**
 * A parameter's record bits.
 * @retval FJA_OK *value set
 * @retval FJA_ERR_NULL cfg or value is NULL
 * @retval FJA_ERR_RANGE index past the record
 */
int fja_params_get(const fja_app_cfg_t *cfg, uint16_t index, uint32_t *value);

/**
 * Set a parameter from its record bits (PARAM_WRITE), after the checks of
 * that field alone, made when it is written: its type (an integer that
 * does not fit, a boolean other than 0 or 1), a float that is not finite,
 * and the field's own range, the bound fja_app_check_cfg puts on it whatever
 * the other fields hold (e.g. current_max_a > 0, can_node_id 1..63,
 * direction +-1).  A few comparisons: safe in the control interrupt.  The
 * checks that couple fields (a filter corner against the period, the
 * impedance bound against the spring) need the whole configuration and are
 * made on save (fja_params_save), so that coupled fields may be changed
 * one at a time.  *cfg is unchanged on error.
 * @retval FJA_OK set
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_RANGE index past the record, a value the field's type cannot hold, or outside
 *         the field's range
 * @retval FJA_ERR_NONFINITE a float field given NaN or an infinity
 */
int fja_params_set(fja_app_cfg_t *cfg, uint16_t index, uint32_t value);

/**
 * Bind a store to two pages of a flash part.
 * @retval FJA_OK bound
 * @retval FJA_ERR_NULL st or the flash part's api is NULL
 * @retval FJA_ERR_RANGE a page past the part, the two pages the same, or too small
 */
int fja_params_store_init(fja_params_store_t *st, fja_hal_flash_t flash, uint32_t page_a,
                          uint32_t page_b);

/**
 * Boot: *cfg = the newest valid record, else fja_app_cfg_default(); returns
 * the fja_params_boot_t.  A page that cannot be read counts as corrupt.  A
 * valid record beside a corrupt page is FALLBACK (the corrupt one may have
 * been the newer), whatever its version; a record of an older version
 * beside a blank or valid page is MIGRATED.
 */
fja_params_boot_t fja_params_load(fja_params_store_t *st, fja_app_cfg_t *cfg);

/**
 * Save cfg as the next record (see the header comment): 0, or the fja_err_t
 * of its checks (nothing written), or FJA_ERR_PARAMS_FLASH (the old record
 * stands).
 * @retval FJA_OK saved and verified
 * @retval FJA_ERR_NULL st or cfg is NULL
 * @retval FJA_ERR_RANGE a value of cfg outside the range fja_app_init accepts
 * @retval FJA_ERR_NONFINITE a value of cfg is NaN or infinite
 * @retval FJA_ERR_DESIGN cfg's controller configuration has no stable design
 * @retval FJA_ERR_PARAMS_FLASH the flash failed or the save did not verify
 */
int fja_params_save(fja_params_store_t *st, const fja_app_cfg_t *cfg);

#ifdef __cplusplus
}
#endif

#endif /* FJA_PARAMS_H */
