// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_cia402.h - HAL backend: sensing and actuation over a CANopen
 * CiA 402 drive in cyclic synchronous torque mode (CST, 0x6060 = 10).
 *
 * The part is the CANopen master of one drive (the master core is
 * firmware/canopen/).  It sends through a bound CAN port and is fed the
 * frames the program receives; it includes no OS or hardware header and
 * allocates nothing.  Beside hal/drive (the project's own drive link), it is
 * the way to a commercial dual-encoder servo drive.
 *
 * Start-up (fja_hal_cia402_start, then fja_hal_cia402_step every tick and
 * fja_hal_cia402_on_frame for every frame, until fja_hal_cia402_phase says
 * RUNNING or FAILED), one SDO transfer at a time:
 *   1. NMT reset communication of the node; wait for its boot-up frame
 *      (boot_timeout_ms);
 *   2. upload 0x1018:1..3 and compare with the configured identity, and
 *      0x6076 with the configured rated torque (the unit of 0x6071);
 *   3. RPDO1 0x1400/0x1600 = controlword 0x6040, target torque 0x6071
 *      (4 bytes, transmission type 1: applied at the next SYNC);
 *      TPDO1 0x1800/0x1A00 = position 0x6064, additional position 0x60E4:1
 *      (8 bytes, transmission type 1: every SYNC);
 *      TPDO2 0x1801/0x1A01 = statusword 0x6041 (2 bytes, transmission type
 *      255: on change, and 0x1801:5 = status_event_ms as keep-alive);
 *      each: COB-ID with bit 31 (not valid), transmission type (and event
 *      timer), mapping sub 0 = 0, the entries, sub 0 = n, COB-ID without
 *      bit 31;
 *   4. 0x1006 = sync_period_us, 0x1017 = heartbeat_producer_ms,
 *      0x6060 = 10 and 0x6061 read back (must be 10), 0x6072 = max torque;
 *   5. NMT start.
 * Any failure ends the start-up FAILED with a named error
 * (fja_hal_cia402_error_t): no boot-up, an identity mismatch (which
 * subindex, the value expected and the one read), an SDO abort (the code,
 * fja_co_sdo_abort_name gives its name, and the object), a mode not taken,
 * or a send that failed.
 *
 * One control tick while RUNNING (this node is the SYNC producer, the time
 * master):
 *
 *   fja_hal_cia402_sync(&d, now_us);     SYNC out; the cycle's TPDOs expected
 *   ... fja_hal_cia402_on_frame(&d, &f)  for every frame received (the TPDOs)
 *   fja_app_step(&app, &hal);            read_encoders, set_current, fault output
 *   fja_hal_cia402_send_rpdo(&d);        power state machine step, RPDO1 out
 *   fja_hal_cia402_step(&d, tick_ms);    heartbeat supervision, timers
 *
 * SYNC consumer (cfg.sync_consumer: another node of the bus, one joint, is
 * the SYNC producer and this node is not): fja_hal_cia402_sync is refused
 * (FJA_ERR_STATE) and the tick is driven by the bus.  A SYNC (0x080, DLC 0;
 * another length is counted in sync_bad and still taken) received while
 * RUNNING opens the cycle as fja_hal_cia402_sync does and on_frame returns
 * FJA_HAL_CIA402_FRAME_SYNC; the program then waits for the drive's TPDO1 of
 * that SYNC (or its window), steps the application and sends RPDO1, and
 * calls fja_hal_cia402_step on its own clock (every 1 ms), SYNC or not.
 * latch_us is then the number of SYNCs received times sync_period_us (the
 * producer's time base).  A SYNC while the previous cycle is still open is
 * counted in sync_overruns and opens the new one.  SYNC lost: after the first
 * SYNC that follows NMT start, no SYNC for more than
 * FJA_HAL_CIA402_SYNC_LOST_PERIODS x sync_period_us (rounded up to whole ms)
 * latches FJA_HAL_CIA402_FAULT_SYNC_LOST at that step: with 1 ms steps and
 * a 1 ms period (the step of the last SYNC's tick is the 1st), at the 3rd
 * consecutive tick without a SYNC, whose RPDO1 carries zero torque.
 * From then set_current is refused and every RPDO1 carries 0; the program
 * keeps stepping the application and sending RPDO1 on its own clock, so
 * the RPDO the drive holds is a zero torque with the controlword of the
 * hold state, and the first SYNC that comes back applies it (a synchronous
 * RPDO acts only at a SYNC: while SYNC is absent the drive's own SYNC
 * supervision decides).  Before the first SYNC the drive applies no RPDO.
 * A consumer sends NMT commands only to its own drive (node-addressed,
 * never to node 0).  A producer counts a SYNC it receives in syncs_foreign
 * (a second SYNC producer on the bus).
 *
 * Readings.  read_encoders gives this cycle's 0x6064 (motor) and 0x60E4:1
 * (joint), each times its configured sign: the motor as raw =
 * (uint32_t)count (the application's modulus 2^32), the joint as a
 * single-turn absolute encoder, raw = count modulo joint_cpr in
 * [0, joint_cpr) (the application's modulus joint_cpr).  Both are valid only
 * when TPDO1 of this SYNC arrived with its mapped length (8 bytes), no TPDO
 * of a wrong length came in this cycle, a statusword is known (TPDO2 of 2
 * bytes, the last one received) and, once the drive has reached operation
 * enabled under the enable line, that statusword says operation enabled.
 * A drive sends an event-driven TPDO before the synchronous one of the same
 * SYNC, so TPDO1 closes the cycle's exchange.  A TPDO2 of the wrong length
 * leaves the statusword unknown until a good one (at the latest the
 * keep-alive after status_event_ms).  A read with no SYNC since the
 * last one, or of an invalid cycle, delivers both invalid with seq unchanged:
 * the application faults as for a missing ENC frame.  seq counts valid
 * cycles; latch_us is the time given to fja_hal_cia402_sync (the drive
 * latches at SYNC).  fja_hal_cia402_motor_rad / _joint_rad give the angles
 * at the output: theta_m = counts * 2 pi / (cpr_motor * N),
 * theta_j = counts * 2 pi / cpr_joint.
 *
 * Command.  set_current (A, motor side) becomes the target torque 0x6071 in
 * per mille of the rated torque 0x6076:
 *   x = current_a * torque_constant_nm_per_a * 1e6 / rated_torque_mnm,
 * quantised by error feedback (firmware/common/fja_quant.h, the quantiser that
 * the simulator's cia402 actuation runs too) so that the mean of the integers
 * sent equals the mean of x, and clipped to +-max_torque_permille.
 * The synchronous RPDO is applied by the drive at the next SYNC: the transport
 * delay is fja_hal_cia402_delay_ticks() = 1 tick, which the configuration
 * declares to the controller; the part's delay query (fja_hal_sense.h,
 * delay) reports it on every tick, so a configuration that declares another
 * latches DELAY_MISMATCH.  The torque sent is 0 unless the drive is in
 * operation enabled, the enable line is inactive and no fault is latched.
 * set_current refuses a current other than 0 (stores 0, returns
 * FJA_ERR_HAL_IO: the application latches CURRENT_WRITE) while a fault is
 * latched or the part is not RUNNING; 0 is always taken (a faulted part
 * sends 0 anyway); a non-finite value is refused with FJA_ERR_HAL_ARG and 0
 * stored (hal/common/fja_hal_link.h).
 *
 * Enable line.  set_fault_output(active) sets the power state machine's goal:
 * active -> DISABLE (the hold state ready to switch on, never operation
 * enabled), inactive -> ENABLE.  A latched fault forces DISABLE, and so does
 * fja_hal_cia402_allow_enable(d, false): a program that knows the
 * application's mode passes mode != DISABLED there, so that DISABLED means
 * the drive is not in operation enabled.
 *
 * Faults (latched, the first one named; only fja_hal_cia402_clear_fault
 * clears them, and a cause still present latches again at the next tick):
 *   EMCY from the drive (its error code and error register kept; an error
 *   reset EMCY 0x0000 is not a fault); the drive's heartbeat lost (none for
 *   heartbeat_consumer_ms, also when none comes at all after NMT start); a
 *   heartbeat reporting the drive not operational (NMT stop); a boot-up frame
 *   while running; a fault of the CiA 402 master (drive in fault, leaving
 *   operation enabled, a transition not made in time; fja_co_402_fault_t);
 *   no statusword (TPDO2) for more than 2 x status_event_ms, also when none
 *   comes at all after NMT start (its keep-alive lost).
 * Named faults (the sensing part's fault, fja_hal_sense.h): while a fault
 * is latched, its cause (fja_hal_cia402_fault_as_cause: DRIVE_EMCY,
 * DRIVE_HEARTBEAT, DRIVE_STATE or DRIVE_PDO of firmware/common/fja_fault.h,
 * with its value); else, when the tick's reading was invalid, what was wrong
 * with it: DRIVE_PDO, value DLC << 8 | TPDO << 4 | what (what 1: missing,
 * not in by the reading, lost or later than the program's window, or no
 * SYNC since the last reading; 2: of a wrong length, the DLC received), a
 * wrong length first, TPDO1 before TPDO2; or DRIVE_STATE, value the
 * statusword, when the drive left operation enabled.  The application
 * latches it on the tick of that reading, with zero current.  Not RUNNING
 * (start-up), none is named: the readings are invalid.
 * When each acts: a TPDO missing or short, or a statusword out of operation
 * enabled, invalidates that tick's reading and zeroes that tick's command;
 * the drive in fault (or leaving operation enabled) latches on the tick its
 * statusword shows it; a lost statusword latches 2 x status_event_ms after
 * the last one (at the next step); an EMCY latches on arrival and the current is refused
 * from the next set_current; a lost heartbeat latches heartbeat_consumer_ms
 * after the last one (at the next step); NMT stop stops the TPDOs at once
 * and latches at the drive's next heartbeat.
 *
 * Costs: every call is bounded (one frame conversion, a table step); no call
 * blocks; an instance belongs to one caller (the tick, or one thread).
 */
#ifndef FJA_HAL_CIA402_H
#define FJA_HAL_CIA402_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_co_402.h"
#include "fja_co_frame.h"
#include "fja_co_hb.h"
#include "fja_co_sdo.h"
#include "fja_co_sync.h"
#include "fja_hal.h"
#include "fja_quant.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_HAL_CIA402_MODE_CST    10   /**< 0x6060: cyclic synchronous torque */
#define FJA_HAL_CIA402_TPDO1_DLC   8u   /**< 0x6064 (32) + 0x60E4:1 (32), every SYNC */
#define FJA_HAL_CIA402_TPDO2_DLC   2u   /**< statusword 0x6041 (16), on change */
#define FJA_HAL_CIA402_TPDO2_TRANS 255u /**< TPDO2 transmission type: event-driven */
#define FJA_HAL_CIA402_RPDO1_DLC   4u   /**< controlword (16) + 0x6071 (16) */
#define FJA_HAL_CIA402_MAX_OPS     32u
/** SYNC consumer: SYNC_LOST latches when no SYNC came for more than this many
 *  SYNC periods (rounded up to whole ms) after the first one. */
#define FJA_HAL_CIA402_SYNC_LOST_PERIODS 3u

/** Configuration (may live in flash). */
typedef struct {
    uint8_t node_id;           /**< the drive's node id, 1..127 */
    uint32_t vendor_id;        /**< expected 0x1018:1 */
    uint32_t product_code;     /**< expected 0x1018:2 */
    uint32_t revision;         /**< expected 0x1018:3 */
    uint32_t motor_cpr;        /**< motor encoder increments per motor revolution, > 0 */
    int8_t motor_sign;         /**< +1 or -1: 0x6064 counts times this rise with the output angle */
    uint32_t joint_cpr;        /**< joint encoder increments per joint revolution, > 0 */
    int8_t joint_sign;         /**< +1 or -1, as motor_sign for 0x60E4:1 */
    float gear_ratio;          /**< N, motor revolutions per output revolution, > 0 */
    uint32_t rated_torque_mnm; /**< 0x6076, motor rated torque, mN m, > 0 (checked) */
    float torque_constant_nm_per_a; /**< motor side, N m per A, > 0 */
    uint16_t max_torque_permille;   /**< 0x6072, written at start-up and clipped to, 1..32767 */
    uint32_t sync_period_us;        /**< 0x1006, the control tick, > 0 */
    uint16_t heartbeat_producer_ms; /**< the drive's 0x1017, > 0 */
    uint16_t heartbeat_consumer_ms; /**< this node's time for it, > heartbeat_producer_ms */
    uint16_t status_event_ms;       /**< 0x1801:5, TPDO2's keep-alive, > 0 */
    uint32_t sdo_timeout_ms;        /**< each SDO answer, > 0 */
    uint32_t boot_timeout_ms;       /**< boot-up after reset communication, > 0 */
    uint32_t transition_timeout_ms; /**< CiA 402 state changes, > 0 */
    bool sync_consumer; /**< false: this node produces SYNC (the time master of the bus);
                             true: it consumes the SYNC another node produces */
} fja_hal_cia402_cfg_t;

typedef enum {
    FJA_HAL_CIA402_IDLE = 0, /**< initialised, start-up not begun */
    FJA_HAL_CIA402_STARTING, /**< the start-up sequence runs */
    FJA_HAL_CIA402_RUNNING,  /**< configured and started: the cyclic exchange */
    FJA_HAL_CIA402_FAILED    /**< the start-up failed (fja_hal_cia402_error) */
} fja_hal_cia402_phase_t;

/** Why the start-up failed. */
typedef enum {
    FJA_HAL_CIA402_ERR_NONE = 0,
    FJA_HAL_CIA402_ERR_BOOT_TIMEOUT, /**< no boot-up frame after reset communication */
    FJA_HAL_CIA402_ERR_IDENTITY,     /**< 0x1018:sub is not the configured value */
    FJA_HAL_CIA402_ERR_SDO,          /**< an SDO transfer failed (abort_code, result) */
    FJA_HAL_CIA402_ERR_MODE,         /**< 0x6061 does not read back 10 */
    FJA_HAL_CIA402_ERR_SEND,         /**< the CAN port refused a frame (result) */
    FJA_HAL_CIA402_ERR_RATED_TORQUE  /**< 0x6076 is not rated_torque_mnm (the per mille
                                          conversion would be wrong) */
} fja_hal_cia402_err_t;

/** The start-up error, with what it is about. */
typedef struct {
    fja_hal_cia402_err_t err;
    uint16_t index; /**< the object of the failed step (0 for NMT) */
    uint8_t subindex;
    uint32_t expected;   /**< IDENTITY, MODE: the value configured */
    uint32_t got;        /**< IDENTITY, MODE: the value read */
    uint32_t abort_code; /**< SDO: the abort code sent or received */
    int result;          /**< SDO, SEND: the fja_err_t */
} fja_hal_cia402_error_t;

/** Latched fault causes. */
typedef enum {
    FJA_HAL_CIA402_FAULT_NONE = 0,
    FJA_HAL_CIA402_FAULT_EMCY,           /**< the drive sent an EMCY (code, register) */
    FJA_HAL_CIA402_FAULT_HEARTBEAT_LOST, /**< no heartbeat in heartbeat_consumer_ms */
    FJA_HAL_CIA402_FAULT_NMT_STATE,      /**< the drive reports a state other than operational */
    FJA_HAL_CIA402_FAULT_REBOOT,         /**< the drive sent a boot-up frame while running */
    FJA_HAL_CIA402_FAULT_DRIVE_STATE,    /**< the CiA 402 master latched a fault (sm_fault) */
    FJA_HAL_CIA402_FAULT_STATUS_LOST,    /**< no statusword (TPDO2) within its keep-alive time */
    FJA_HAL_CIA402_FAULT_SYNC_LOST       /**< SYNC consumer: no SYNC for more than
                                              FJA_HAL_CIA402_SYNC_LOST_PERIODS periods */
} fja_hal_cia402_fault_cause_t;

typedef struct {
    fja_hal_cia402_fault_cause_t cause;
    uint16_t emcy_code;          /**< EMCY: emergency error code */
    uint8_t emcy_register;       /**< EMCY: error register 0x1001 */
    fja_co_nmt_state_t nmt;      /**< NMT_STATE: the state reported */
    fja_co_402_fault_t sm_fault; /**< DRIVE_STATE: the master's fault */
    uint16_t statusword;         /**< DRIVE_STATE: the statusword that showed it */
} fja_hal_cia402_fault_t;

/** One step of the start-up sequence (internal). */
typedef struct {
    uint8_t kind;
    uint8_t subindex;
    uint8_t len;
    uint16_t index;
    uint32_t value;
} fja_hal_cia402_op_t;

/** The part's state (caller-owned; never copied while in use). */
typedef struct {
    fja_hal_cia402_cfg_t cfg;
    fja_hal_can_t port;
    fja_hal_cia402_phase_t phase;
    fja_hal_cia402_error_t error;
    fja_co_sdo_t sdo;
    fja_co_hb_consumer_t hb;
    fja_co_402_master_t sm;
    fja_co_sync_consumer_t sync_rx; /**< SYNC consumer (cfg.sync_consumer) */
    fja_hal_cia402_op_t ops[FJA_HAL_CIA402_MAX_OPS];
    uint8_t n_ops;
    uint8_t op;          /**< the running step */
    bool op_started;     /**< its request has gone out */
    uint32_t op_ms;      /**< time in this step (boot-up wait) */
    uint8_t up_buf[4];   /**< upload data */
    uint8_t down_buf[4]; /**< download data */
    /* cyclic */
    bool cycle_open; /**< a SYNC went out, its reading not yet taken */
    bool got_tpdo1, bad_tpdo;
    uint8_t tpdo1_bad_dlc; /**< this cycle: a TPDO1 of a wrong length came, its DLC + 1 */
    uint8_t sw_bad_dlc;    /**< the last TPDO2 had a wrong length: its DLC + 1 (else 0) */
    fja_hal_sense_fault_t
        reading_fault; /**< what was wrong with the last reading (cause 0: none) */
    bool have_sw;      /**< a statusword of the right length received, none bad since */
    uint32_t sw_ms;    /**< time since the last statusword (or NMT start) */
    uint16_t statusword;
    int32_t motor_count; /**< signed by the configuration */
    int32_t joint_count;
    bool cycle_valid;     /**< the last read cycle was valid (statusword usable) */
    bool reached_enabled; /**< operation enabled reached under ENABLE */
    uint16_t seq;
    uint64_t sync_us;
    uint16_t controlword;
    bool fault_output;
    bool allow_enable; /**< fja_hal_cia402_allow_enable */
    float current_a;
    fja_quant_t quant;     /**< per mille, limit max_torque_permille */
    int16_t last_permille; /**< the target torque of the last RPDO */
    fja_hal_cia402_fault_t fault;
    uint32_t run_ms; /**< time since NMT start */
    bool nmt_ok;     /**< a heartbeat said operational since NMT start */
    /* counters */
    uint32_t syncs, rpdos, tpdo_bad, cycles_invalid, emcys, send_errors;
    uint32_t tpdo_late;     /**< TPDOs outside a cycle (after the reading was taken) */
    uint32_t sync_overruns; /**< consumer: a SYNC came while its previous cycle was open */
    uint32_t sync_bad;      /**< consumer: SYNCs of a wrong length (still a SYNC) */
    uint32_t syncs_foreign; /**< producer: SYNCs received (another SYNC producer on the bus) */
    int last_send_rc;
} fja_hal_cia402_t;

/** The values fja_hal_cia402_on_frame returns (>= 0). */
enum {
    FJA_HAL_CIA402_FRAME_OTHER = 0, /**< not this drive's: left to the caller */
    FJA_HAL_CIA402_FRAME_TAKEN = 1, /**< this drive's frame, taken */
    FJA_HAL_CIA402_FRAME_SYNC = 2   /**< consumer, RUNNING: a SYNC, this tick's cycle opened */
};

/** Whether every field of cfg is within its range (see the struct); false for NULL. */
bool fja_hal_cia402_cfg_valid(const fja_hal_cia402_cfg_t *cfg);

/**
 * @retval FJA_OK          ready, IDLE
 * @retval FJA_ERR_HAL_ARG d or cfg NULL, or a field out of its range (see the struct)
 */
int fja_hal_cia402_init(fja_hal_cia402_t *d, const fja_hal_cia402_cfg_t *cfg, fja_hal_can_t port);

/** Begin (or restart) the start-up: sends NMT reset communication.  FJA_OK, FJA_ERR_HAL_ARG,
 *  or the port's error (then FAILED with ERR_SEND).
 *  @retval FJA_OK started (STARTING)
 *  @retval FJA_ERR_HAL_ARG d is NULL
 *  @retval FJA_ERR_HAL_FULL the port's send failed: queue full (then FAILED with ERR_SEND)
 *  @retval FJA_ERR_HAL_NOT_READY the port's send failed: not open (then FAILED with ERR_SEND)
 *  @retval FJA_ERR_HAL_IO the port's send failed: a controller or bus error (then FAILED with
 * ERR_SEND)
 */
int fja_hal_cia402_start(fja_hal_cia402_t *d);

/** Take one received frame (extended frames are left to the caller).  Returns
 *  FJA_HAL_CIA402_FRAME_OTHER, _TAKEN, or _SYNC (a consumer's cycle opened). */
int fja_hal_cia402_on_frame(fja_hal_cia402_t *d, const fja_hal_can_frame_t *frame);

/** Advance by elapsed_ms: start-up timeouts, heartbeat supervision.  Returns the phase. */
fja_hal_cia402_phase_t fja_hal_cia402_step(fja_hal_cia402_t *d, uint32_t elapsed_ms);

/** Start of a tick's exchange while RUNNING: send SYNC.  FJA_OK, FJA_ERR_STATE when not
 *  RUNNING or a SYNC consumer (its cycle opens on the SYNC received), or the port's error.
 *  @retval FJA_OK SYNC sent, the cycle open
 *  @retval FJA_ERR_HAL_ARG d is NULL
 *  @retval FJA_ERR_STATE not RUNNING, or a SYNC consumer
 *  @retval FJA_ERR_HAL_FULL the port's send failed: queue full
 *  @retval FJA_ERR_HAL_NOT_READY the port's send failed: not open
 *  @retval FJA_ERR_HAL_IO the port's send failed: a controller or bus error
 */
int fja_hal_cia402_sync(fja_hal_cia402_t *d, uint64_t now_us);

/** End of a tick's exchange: the CiA 402 master's step on this cycle's statusword, then
 *  RPDO1 (controlword, quantised target torque).  FJA_OK, FJA_ERR_STATE, or the port's error.
 *  @retval FJA_OK RPDO1 sent
 *  @retval FJA_ERR_HAL_ARG d is NULL
 *  @retval FJA_ERR_STATE not RUNNING
 *  @retval FJA_ERR_HAL_FULL the port's send failed: queue full
 *  @retval FJA_ERR_HAL_NOT_READY the port's send failed: not open
 *  @retval FJA_ERR_HAL_IO the port's send failed: a controller or bus error
 */
int fja_hal_cia402_send_rpdo(fja_hal_cia402_t *d);

/** Whether the drive may be enabled besides the enable line (true after init). */
void fja_hal_cia402_allow_enable(fja_hal_cia402_t *d, bool allow);

/**
 * Clear the latched fault (and reset the drive if it is in fault).  FJA_OK or FJA_ERR_HAL_ARG.
 * @retval FJA_OK cleared
 * @retval FJA_ERR_HAL_ARG d is NULL
 */
int fja_hal_cia402_clear_fault(fja_hal_cia402_t *d);

fja_hal_cia402_phase_t fja_hal_cia402_phase(const fja_hal_cia402_t *d);
/** The start-up error (err NONE unless FAILED). */
fja_hal_cia402_error_t fja_hal_cia402_error(const fja_hal_cia402_t *d);
/** The latched fault (cause NONE when clear). */
fja_hal_cia402_fault_t fja_hal_cia402_fault(const fja_hal_cia402_t *d);

const char *fja_hal_cia402_error_name(fja_hal_cia402_err_t err);
const char *fja_hal_cia402_fault_name(fja_hal_cia402_fault_cause_t cause);

/** The transport delay of the command, in ticks: synchronous PDOs apply at the next SYNC. */
uint32_t fja_hal_cia402_delay_ticks(void);

/**
 * The encoders' sample ages before the tick, us (fja_hal_sense.h, "Sample
 * age"), which the configuration declares (ctrl.motor_age_us,
 * ctrl.joint_age_us): both positions travel in TPDO1 and the drive latches
 * them at the SYNC that opens the tick, so both are 0.
 */
void fja_hal_cia402_sample_ages(uint16_t *motor_us, uint16_t *joint_us);

/** Signed counts to the motor angle at the output, rad. */
float fja_hal_cia402_motor_rad(const fja_hal_cia402_cfg_t *cfg, int32_t counts);
/** Signed counts to the joint angle, rad. */
float fja_hal_cia402_joint_rad(const fja_hal_cia402_cfg_t *cfg, int32_t counts);
/** Motor current (A) to the unquantised target torque, per mille of 0x6076. */
float fja_hal_cia402_current_to_permille(const fja_hal_cia402_cfg_t *cfg, float current_a);

/**
 * A latched fault as the application's cause and FAULT value (what the
 * sensing part's fault reports while it is latched): EMCY -> DRIVE_EMCY,
 * code << 8 | register; HEARTBEAT_LOST -> DRIVE_HEARTBEAT, -1; NMT_STATE ->
 * DRIVE_HEARTBEAT, the state (4 stopped, 127 pre-operational); REBOOT ->
 * DRIVE_HEARTBEAT, 0 (boot-up); DRIVE_STATE -> DRIVE_STATE, the statusword;
 * STATUS_LOST -> DRIVE_PDO, TPDO2 missing (0x21).  Cause 0 for NONE or NULL.
 */
fja_hal_sense_fault_t fja_hal_cia402_fault_as_cause(const fja_hal_cia402_fault_t *f);

/** The sensing/actuation part bound to d (with its fault query). */
fja_hal_sense_t fja_hal_cia402_sense(fja_hal_cia402_t *d);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_CIA402_H */
