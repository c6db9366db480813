// SPDX-License-Identifier: Apache-2.0
/*
 * vd402.h - the drive (server) side of CANopen: a virtual CiA 402 drive in
 * cyclic synchronous torque mode (CST, 0x6060 = 10) with two encoders.
 *
 * Pure C: no OS include, no allocation, no floating point.  The caller owns
 * the instance, moves frames between its CAN port and the core, supplies the
 * encoder counts at each SYNC and reads back the torque to apply.
 *
 *   vd402_init(d, cfg)            object dictionary at its defaults, NMT initialising
 *   vd402_boot(d, out)            boot-up frame (0x700 + n, [0x00]), enter pre-operational
 *   vd402_on_frame(d, rx, out)    one received frame -> zero or more frames out;
 *                                 returns VD402_EV_SYNC for a SYNC the caller must
 *                                 answer with vd402_sync
 *   vd402_sync(d, motor, joint, out)
 *                                 the per-SYNC hook: actualises the last synchronous
 *                                 RPDO (controlword, target torque: one cycle of
 *                                 delay), runs the state machine, latches the two
 *                                 encoders into 0x6064 and 0x60E4:1, sends an
 *                                 event-driven TPDO whose data changed, then the
 *                                 synchronous TPDOs
 *   vd402_step(d, elapsed_ms, out) heartbeat, quick-stop ramp, current-limit timer,
 *                                 fault reaction (or the two halves apart:
 *                                 vd402_step_drive, vd402_step_comm)
 *   vd402_torque_permille(d)      the torque applied now, per mille of 0x6076
 *
 * CiA 301 behaviour: NMT slave (pre-operational 0x7F, operational 0x05,
 * stopped 0x04; reset node restores every object, reset communication the
 * 0x1000..0x1FFF ones; both send the boot-up frame).  SDO server on 0x600 + n
 * / 0x580 + n (expedited and segmented; no block transfer, no server
 * timeout) in pre-operational and operational.  PDOs in operational only.
 * TPDO transmission types 1..240 (every n-th SYNC) and 254, 255
 * (event-driven): such a TPDO is sent on entering operational, whenever the
 * data of its mapping differ from what it last sent (checked after every
 * call that can change them: a received frame, a SYNC, a drive step; at a
 * SYNC before the synchronous TPDOs, so that a master has the new data when
 * the synchronous TPDO arrives), and, with an event timer (sub 5, ms, 0 =
 * none), again when it has not been sent for that long (on the
 * communication clock, vd402_step_comm).  No inhibit time (sub 3).
 * Heartbeat producer (0x1017), EMCY producer (0x1014, 0x080 + n) with 0x1001
 * kept up to date.  SYNC consumer on 0x1005.
 *
 * CiA 402 behaviour: the device state machine of the controlword; statusword
 * bits 0..6 per state, bit 9 remote, bit 11 internal limit active (the torque
 * was clipped), bit 12 drive follows the command value (operation enabled in
 * CST).  The torque applied is 0x6071 clipped to +-0x6072 (max torque) and to
 * +-0x6073 (max current, per mille of the rated current 0x6075, which gives
 * the rated torque 0x6076).  Held at the current limit for more than
 * cfg.overcurrent_ms the drive faults with EMCY 0x2310.  Quick stop ramps the
 * torque to zero at 0x6087 (per mille per second), then per 0x605A goes to
 * switch on disabled (1, 2) or stays in quick stop active (5, 6); 0x605A = 0
 * cuts the torque at once.  NMT leaving operational while the drive is in
 * operation enabled or quick stop active is a fault (EMCY 0x8100).  Writing
 * a non-zero code to 0x2001 (write only) makes the drive fault with that
 * EMCY code, for tests of a master's fault handling.
 *
 * Costs: every call is bounded (a frame at most, table searches over the
 * fixed object table); an instance belongs to one caller.
 */
#ifndef VD402_H
#define VD402_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fja_co_frame.h"
#include "fja_co_hb.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VD402_MAX_OUT    4u   /**< most frames one call writes */
#define VD402_STRING_MAX 100u /**< longest visible string (0x1008, 0x2000) */
#define VD402_MAP_MAX    8u   /**< mapping entries per PDO */
#define VD402_N_TPDO     2u
#define VD402_MODE_CST   10 /**< 0x6060: cyclic synchronous torque */

/** vd402_on_frame results. */
#define VD402_EV_SYNC 0x01u /**< a SYNC arrived: call vd402_sync with the encoders */

/** Configuration (the defaults of the object dictionary that depend on the device). */
typedef struct {
    uint8_t node_id;               /**< 1..127 */
    uint32_t vendor_id;            /**< 0x1018:1 */
    uint32_t product_code;         /**< 0x1018:2 */
    uint32_t revision;             /**< 0x1018:3 */
    uint32_t serial;               /**< 0x1018:4 */
    const char *device_name;       /**< 0x1008, 1..VD402_STRING_MAX characters */
    uint32_t rated_torque_mnm;     /**< 0x6076 default, > 0 */
    uint32_t rated_current_ma;     /**< 0x6075 default, > 0 */
    uint16_t max_torque_permille;  /**< 0x6072 default */
    uint16_t max_current_permille; /**< 0x6073 default: the drive-side current limit */
    uint32_t overcurrent_ms;       /**< time at the current limit before the fault, >= 1 */
} vd402_cfg_t;

/** The frames one call wrote. */
typedef struct {
    fja_co_frame_t frame[VD402_MAX_OUT];
    uint8_t n;
    uint8_t dropped; /**< frames that did not fit (never expected; counted) */
} vd402_out_t;

/** NMT states of the slave (the heartbeat byte; INIT before vd402_boot). */
typedef enum {
    VD402_NMT_INIT = 0x00,
    VD402_NMT_STOPPED = 0x04,
    VD402_NMT_OPERATIONAL = 0x05,
    VD402_NMT_PREOPERATIONAL = 0x7F
} vd402_nmt_t;

/** CiA 402 device states. */
typedef enum {
    VD402_NOT_READY = 0,
    VD402_SWITCH_ON_DISABLED,
    VD402_READY_TO_SWITCH_ON,
    VD402_SWITCHED_ON,
    VD402_OPERATION_ENABLED,
    VD402_QUICK_STOP_ACTIVE,
    VD402_FAULT_REACTION_ACTIVE,
    VD402_FAULT
} vd402_state_t;

/** One PDO's communication and mapping parameters. */
typedef struct {
    uint32_t cob_id;   /**< sub 1; bit 31 set: PDO not valid */
    uint8_t trans;     /**< sub 2, transmission type */
    uint16_t event_ms; /**< sub 5 (TPDOs), event timer, ms; 0: none */
    uint8_t n_map;     /**< mapping sub 0 */
    uint32_t map[VD402_MAP_MAX];
    /* event-driven TPDO (transmission type 254, 255): what was sent last */
    bool sent; /**< sent since entering operational */
    uint8_t last_dlc;
    uint8_t last[8];
    uint32_t timer_ms; /**< time since it was sent */
} vd402_pdo_t;

/** SDO server state. */
typedef struct {
    uint8_t phase; /**< internal: idle, download segments, upload segments */
    uint16_t index;
    uint8_t sub;
    uint8_t toggle;
    bool size_known;
    uint32_t size;
    uint32_t pos;
    uint32_t len;
    uint8_t buf[VD402_STRING_MAX];
} vd402_sdo_t;

/** The whole drive (caller-owned; never copy it while in use). */
typedef struct {
    vd402_cfg_t cfg;
    vd402_nmt_t nmt;
    fja_co_hb_producer_t hb;
    vd402_sdo_t sdo;
    /* communication objects */
    uint32_t device_type;                    /* 0x1000 */
    uint8_t error_register;                  /* 0x1001 */
    uint32_t sync_cob_id;                    /* 0x1005 */
    uint32_t cycle_period_us;                /* 0x1006 */
    char device_name[VD402_STRING_MAX + 1u]; /* 0x1008 */
    uint32_t emcy_cob_id;                    /* 0x1014 */
    uint16_t heartbeat_ms;                   /* 0x1017 */
    uint8_t identity_n;                      /* 0x1018:0 */
    uint32_t identity[4];                    /* 0x1018:1..4 */
    uint8_t rpdo_comm_n, tpdo_comm_n;        /* 0x1400:0, 0x1800:0 and 0x1801:0 */
    vd402_pdo_t rpdo;                        /* 0x1400, 0x1600 */
    vd402_pdo_t tpdo[VD402_N_TPDO];          /* 0x1800/0x1A00, 0x1801/0x1A01 */
    char label[VD402_STRING_MAX + 1u];       /* 0x2000 */
    uint16_t inject_fault;                   /* 0x2001, write only: a fault of this EMCY code */
    /* device profile objects */
    uint16_t error_code;       /* 0x603F */
    uint16_t controlword;      /* 0x6040 */
    uint16_t statusword;       /* 0x6041 */
    int16_t quick_stop_option; /* 0x605A */
    int8_t mode;               /* 0x6060 */
    int8_t mode_display;       /* 0x6061 */
    int32_t position;          /* 0x6064, motor encoder */
    int16_t target_torque;     /* 0x6071 */
    uint16_t max_torque;       /* 0x6072 */
    uint16_t max_current;      /* 0x6073 */
    int16_t torque_actual;     /* 0x6077, the torque applied */
    uint32_t rated_current_ma; /* 0x6075 */
    uint32_t rated_torque_mnm; /* 0x6076 */
    uint32_t torque_slope;     /* 0x6087, per mille per second */
    uint8_t add_pos_n;         /* 0x60E4:0 */
    int32_t add_pos;           /* 0x60E4:1, joint encoder */
    uint32_t supported_modes;  /* 0x6502 */
    /* run state */
    vd402_state_t state;
    uint8_t rpdo_buf[8];
    bool rpdo_pending;
    uint32_t sync_count;
    bool cw_edge_armed;    /* bit 7 was 0 at the last controlword */
    int32_t applied_x1000; /* applied torque, per mille x 1000 (ramp resolution) */
    bool limit_active;
    uint32_t at_limit_ms;
    /* counters */
    uint32_t rpdo_rx, rpdo_bad, tpdo_tx, sync_rx;
} vd402_t;

/** The defaults of the virtual drive (the values docs/cia402.eds gives) for node node_id. */
void vd402_cfg_default(vd402_cfg_t *cfg, uint8_t node_id);

/**
 * @retval FJA_OK ready (NMT INIT: call vd402_boot)
 * @retval FJA_ERR_NULL d or cfg NULL
 * @retval FJA_ERR_RANGE a field out of range (node id, empty or long name,
 *         zero rated values or overcurrent_ms)
 */
int vd402_init(vd402_t *d, const vd402_cfg_t *cfg);

/** Send the boot-up frame and enter pre-operational (also what a reset does). */
void vd402_boot(vd402_t *d, vd402_out_t *out);

/** Offer a received frame; returns VD402_EV_* bits.  out is cleared first. */
uint32_t vd402_on_frame(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out);

/** The per-SYNC hook (see the header comment); out is cleared first. */
void vd402_sync(vd402_t *d, int32_t motor_counts, int32_t joint_counts, vd402_out_t *out);

/** Advance by elapsed_ms: vd402_step_drive then vd402_step_comm; out is cleared first. */
void vd402_step(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out);

/** The drive's clock only: fault reaction, quick-stop ramp, current-limit timer (a caller
 *  in lock-step advances it by the SYNC period at each SYNC). */
void vd402_step_drive(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out);

/** The communication clock only: the heartbeat (a caller advances it on wall time). */
void vd402_step_comm(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out);

/** The torque applied now, per mille of 0x6076 (0 unless operation enabled or ramping). */
int16_t vd402_torque_permille(const vd402_t *d);

/** Name of a device state ("operation enabled", ...). */
const char *vd402_state_name(vd402_state_t s);

/** The statusword of a state with the flags (pure). */
uint16_t vd402_statusword(vd402_state_t s, bool limit_active, bool follows);

#ifdef __cplusplus
}
#endif

#endif /* VD402_H */
