// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_402.h - the CiA 402 power drive system state machine, master side:
 * the statusword (0x6041) decoded, the controlword (0x6040) commands, and a
 * master that drives a drive to the state the firmware asks for.
 *
 * Statusword bits: 0 ready to switch on, 1 switched on, 2 operation enabled,
 * 3 fault, 4 voltage enabled, 5 quick stop (0 = quick stop active),
 * 6 switch on disabled, 7 warning.  The state is read through two masks:
 *   sw & 0x004F == 0x0000  not ready to switch on
 *   sw & 0x004F == 0x0040  switch on disabled
 *   sw & 0x006F == 0x0021  ready to switch on
 *   sw & 0x006F == 0x0023  switched on
 *   sw & 0x006F == 0x0027  operation enabled
 *   sw & 0x006F == 0x0007  quick stop active
 *   sw & 0x004F == 0x000F  fault reaction active
 *   sw & 0x004F == 0x0008  fault
 * Any other pattern is FJA_CO_402_INVALID.
 * Controlword bits: 0 switch on, 1 enable voltage, 2 quick stop (0 = quick
 * stop), 3 enable operation, 7 fault reset (acts on its rising edge).
 *
 * The master, one step per received statusword (each control tick):
 *   goal ENABLE:     switch on disabled -shutdown-> ready to switch on
 *                    -switch on-> switched on -enable operation-> operation
 *                    enabled; from quick stop active, disable voltage first.
 *   goal DISABLE:    down to (or up to) the configured hold state, one of
 *                    switch on disabled (disable voltage), ready to switch
 *                    on (shutdown, the default) or switched on (disable
 *                    operation): never operation enabled.
 *   goal QUICK_STOP: quick stop (0x02) in every state but the fault states.
 * In fault reaction active and fault it sends disable voltage (0x00); it
 * sends fault reset (0x80, after a step without bit 7 so that the edge
 * exists) only after fja_co_402_clear_fault, and only while the drive is
 * in fault.
 *
 * Faults are latched and named (fja_co_402_fault_name): the drive in fault
 * or fault reaction active, leaving operation enabled while the goal is
 * ENABLE (by quick stop, by dropping to a lower state, or by an invalid
 * statusword), not reaching the goal within transition_timeout_ms, a fault
 * reset that does not take.  While a fault is latched the goal is DISABLE
 * (or QUICK_STOP when asked); ENABLE is refused.  fja_co_402_clear_fault
 * resets the drive if it is in fault, then clears the latch, and leaves the
 * goal DISABLE: the drive is never re-enabled without a new ENABLE.
 *
 * Constant time, no blocking, callable from the tick interrupt; an instance
 * belongs to one caller.
 */
#ifndef FJA_CO_402_H
#define FJA_CO_402_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_CO_402_CONTROLWORD 0x6040u /**< object index of the controlword */
#define FJA_CO_402_STATUSWORD  0x6041u /**< object index of the statusword */

/** Controlword commands (bits 0..3 and 7). */
#define FJA_CO_402_CW_SHUTDOWN          0x0006u
#define FJA_CO_402_CW_SWITCH_ON         0x0007u
#define FJA_CO_402_CW_ENABLE_OPERATION  0x000Fu
#define FJA_CO_402_CW_DISABLE_VOLTAGE   0x0000u
#define FJA_CO_402_CW_QUICK_STOP        0x0002u
#define FJA_CO_402_CW_DISABLE_OPERATION 0x0007u
#define FJA_CO_402_CW_FAULT_RESET       0x0080u

/** Power drive system states. */
typedef enum {
    FJA_CO_402_NOT_READY = 0,
    FJA_CO_402_SWITCH_ON_DISABLED,
    FJA_CO_402_READY_TO_SWITCH_ON,
    FJA_CO_402_SWITCHED_ON,
    FJA_CO_402_OPERATION_ENABLED,
    FJA_CO_402_QUICK_STOP_ACTIVE,
    FJA_CO_402_FAULT_REACTION_ACTIVE,
    FJA_CO_402_FAULT,
    FJA_CO_402_INVALID /**< a statusword that matches no state */
} fja_co_402_state_t;

/** What the firmware asks of the drive. */
typedef enum {
    FJA_CO_402_GOAL_DISABLE = 0, /**< not operation enabled: the hold state */
    FJA_CO_402_GOAL_ENABLE,      /**< operation enabled */
    FJA_CO_402_GOAL_QUICK_STOP   /**< quick stop */
} fja_co_402_goal_t;

/** Named faults of the master (latched). */
typedef enum {
    FJA_CO_402_FAULT_NONE = 0,
    FJA_CO_402_FAULT_DRIVE,           /**< the drive is in fault (or fault reaction active) */
    FJA_CO_402_FAULT_QUICK_STOP,      /**< left operation enabled into quick stop active */
    FJA_CO_402_FAULT_LEFT_ENABLED,    /**< left operation enabled to a lower state */
    FJA_CO_402_FAULT_STATUSWORD,      /**< a statusword matching no state */
    FJA_CO_402_FAULT_ENABLE_TIMEOUT,  /**< operation enabled not reached in time */
    FJA_CO_402_FAULT_DISABLE_TIMEOUT, /**< still operation enabled after DISABLE, in time */
    FJA_CO_402_FAULT_RESET_FAILED     /**< still in fault after the fault reset, in time */
} fja_co_402_fault_t;

/** Master configuration. */
typedef struct {
    /** The state DISABLE holds: SWITCH_ON_DISABLED, READY_TO_SWITCH_ON or SWITCHED_ON. */
    fja_co_402_state_t hold;
    /** Longest time to reach the goal (or leave fault after a reset), 1..UINT32_MAX. */
    uint32_t transition_timeout_ms;
} fja_co_402_cfg_t;

/** Master state (caller-owned). */
typedef struct {
    fja_co_402_cfg_t cfg;
    fja_co_402_goal_t goal;
    fja_co_402_fault_t fault; /**< latched fault, NONE when clear */
    bool clear_pending;       /**< fja_co_402_clear_fault asked, not done yet */
    bool was_enabled;         /**< last step: operation enabled with goal ENABLE */
    uint16_t last_cw;         /**< the controlword of the last step */
    uint32_t timer_ms;        /**< time since the goal (or the reset) was set */
} fja_co_402_master_t;

/** What one step decided. */
typedef struct {
    uint16_t controlword;     /**< to send (RPDO or SDO) */
    fja_co_402_state_t state; /**< the drive's state read from the statusword */
    fja_co_402_fault_t fault; /**< the latched fault, NONE when clear */
    bool fault_event;         /**< the fault was latched on this step */
    bool enabled;             /**< operation enabled, goal ENABLE, no fault: torque may
                                   be commanded */
} fja_co_402_out_t;

/** Decode a statusword (pure). */
fja_co_402_state_t fja_co_402_decode(uint16_t statusword);

/** Name of a state ("switch on disabled", ...); static string. */
const char *fja_co_402_state_name(fja_co_402_state_t state);

/** Name of a master fault ("drive in fault", ...); static string. */
const char *fja_co_402_fault_name(fja_co_402_fault_t fault);

/**
 * @retval FJA_OK        ready: goal DISABLE, no fault
 * @retval FJA_ERR_NULL  m or cfg is NULL
 * @retval FJA_ERR_RANGE hold is not one of the three hold states, or the timeout is 0
 */
int fja_co_402_init(fja_co_402_master_t *m, const fja_co_402_cfg_t *cfg);

/**
 * Set the goal.
 * @retval FJA_OK        set (the timeout restarts when the goal changes)
 * @retval FJA_ERR_NULL  m is NULL
 * @retval FJA_ERR_RANGE not a goal
 * @retval FJA_ERR_STATE ENABLE while a fault is latched (goal kept)
 */
int fja_co_402_set_goal(fja_co_402_master_t *m, fja_co_402_goal_t goal);

/**
 * CLEAR_FAULT: reset the drive if it is in fault and clear the latched
 * fault (at the next step that sees the drive out of the fault states).
 * The goal becomes DISABLE.
 * @retval FJA_OK       asked
 * @retval FJA_ERR_NULL m is NULL
 */
int fja_co_402_clear_fault(fja_co_402_master_t *m);

/**
 * One step on the statusword just received; elapsed_ms since the last step.
 * m and out must not be NULL (with NULL it does nothing).
 */
void fja_co_402_step(fja_co_402_master_t *m, uint16_t statusword, uint32_t elapsed_ms,
                     fja_co_402_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CO_402_H */
