// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_402.c - CiA 402 power state machine, master side (fja_co_402.h).
 */
#include "fja_co_402.h"

#include <stddef.h>

#include "fja_err.h"

fja_co_402_state_t fja_co_402_decode(uint16_t statusword)
{
    switch (statusword & 0x004Fu) {
    case 0x0000u:
        return FJA_CO_402_NOT_READY;
    case 0x0040u:
        return FJA_CO_402_SWITCH_ON_DISABLED;
    case 0x000Fu:
        return FJA_CO_402_FAULT_REACTION_ACTIVE;
    case 0x0008u:
        return FJA_CO_402_FAULT;
    default:
        break;
    }
    switch (statusword & 0x006Fu) {
    case 0x0021u:
        return FJA_CO_402_READY_TO_SWITCH_ON;
    case 0x0023u:
        return FJA_CO_402_SWITCHED_ON;
    case 0x0027u:
        return FJA_CO_402_OPERATION_ENABLED;
    case 0x0007u:
        return FJA_CO_402_QUICK_STOP_ACTIVE;
    default:
        return FJA_CO_402_INVALID;
    }
}

const char *fja_co_402_state_name(fja_co_402_state_t state)
{
    switch (state) {
    case FJA_CO_402_NOT_READY:
        return "not ready to switch on";
    case FJA_CO_402_SWITCH_ON_DISABLED:
        return "switch on disabled";
    case FJA_CO_402_READY_TO_SWITCH_ON:
        return "ready to switch on";
    case FJA_CO_402_SWITCHED_ON:
        return "switched on";
    case FJA_CO_402_OPERATION_ENABLED:
        return "operation enabled";
    case FJA_CO_402_QUICK_STOP_ACTIVE:
        return "quick stop active";
    case FJA_CO_402_FAULT_REACTION_ACTIVE:
        return "fault reaction active";
    case FJA_CO_402_FAULT:
        return "fault";
    case FJA_CO_402_INVALID:
    default:
        return "invalid statusword";
    }
}

const char *fja_co_402_fault_name(fja_co_402_fault_t fault)
{
    switch (fault) {
    case FJA_CO_402_FAULT_NONE:
        return "none";
    case FJA_CO_402_FAULT_DRIVE:
        return "drive in fault";
    case FJA_CO_402_FAULT_QUICK_STOP:
        return "drive left operation enabled: quick stop active";
    case FJA_CO_402_FAULT_LEFT_ENABLED:
        return "drive left operation enabled";
    case FJA_CO_402_FAULT_STATUSWORD:
        return "invalid statusword";
    case FJA_CO_402_FAULT_ENABLE_TIMEOUT:
        return "operation enabled not reached in time";
    case FJA_CO_402_FAULT_DISABLE_TIMEOUT:
        return "drive still operation enabled after disable";
    case FJA_CO_402_FAULT_RESET_FAILED:
        return "drive still in fault after fault reset";
    default:
        return "unknown fault";
    }
}

int fja_co_402_init(fja_co_402_master_t *m, const fja_co_402_cfg_t *cfg)
{
    if (m == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if ((cfg->hold != FJA_CO_402_SWITCH_ON_DISABLED && cfg->hold != FJA_CO_402_READY_TO_SWITCH_ON &&
         cfg->hold != FJA_CO_402_SWITCHED_ON) ||
        cfg->transition_timeout_ms == 0u) {
        return FJA_ERR_RANGE;
    }
    m->cfg = *cfg;
    m->goal = FJA_CO_402_GOAL_DISABLE;
    m->fault = FJA_CO_402_FAULT_NONE;
    m->clear_pending = false;
    m->was_enabled = false;
    m->last_cw = FJA_CO_402_CW_DISABLE_VOLTAGE;
    m->timer_ms = 0u;
    return FJA_OK;
}

int fja_co_402_set_goal(fja_co_402_master_t *m, fja_co_402_goal_t goal)
{
    if (m == NULL) {
        return FJA_ERR_NULL;
    }
    if (goal != FJA_CO_402_GOAL_DISABLE && goal != FJA_CO_402_GOAL_ENABLE &&
        goal != FJA_CO_402_GOAL_QUICK_STOP) {
        return FJA_ERR_RANGE;
    }
    if (goal == FJA_CO_402_GOAL_ENABLE && m->fault != FJA_CO_402_FAULT_NONE) {
        return FJA_ERR_STATE;
    }
    if (goal != m->goal) {
        m->goal = goal;
        m->timer_ms = 0u;
    }
    return FJA_OK;
}

int fja_co_402_clear_fault(fja_co_402_master_t *m)
{
    if (m == NULL) {
        return FJA_ERR_NULL;
    }
    m->clear_pending = true;
    m->goal = FJA_CO_402_GOAL_DISABLE;
    m->timer_ms = 0u;
    return FJA_OK;
}

/* The controlword that moves the drive from st toward the goal, outside a reset. */
static uint16_t command_for(const fja_co_402_master_t *m, fja_co_402_state_t st)
{
    switch (st) {
    case FJA_CO_402_NOT_READY:
    case FJA_CO_402_FAULT_REACTION_ACTIVE:
    case FJA_CO_402_FAULT:
    case FJA_CO_402_INVALID:
        return FJA_CO_402_CW_DISABLE_VOLTAGE;
    case FJA_CO_402_QUICK_STOP_ACTIVE:
        /* Back to enabled goes through switch on disabled (transition 12). */
        return (m->goal == FJA_CO_402_GOAL_QUICK_STOP) ? FJA_CO_402_CW_QUICK_STOP
                                                       : FJA_CO_402_CW_DISABLE_VOLTAGE;
    default:
        break;
    }
    if (m->goal == FJA_CO_402_GOAL_QUICK_STOP) {
        return FJA_CO_402_CW_QUICK_STOP;
    }
    if (m->goal == FJA_CO_402_GOAL_ENABLE) {
        switch (st) {
        case FJA_CO_402_SWITCH_ON_DISABLED:
            return FJA_CO_402_CW_SHUTDOWN; /* transition 2 */
        case FJA_CO_402_READY_TO_SWITCH_ON:
            return FJA_CO_402_CW_SWITCH_ON; /* transition 3 */
        default:
            return FJA_CO_402_CW_ENABLE_OPERATION; /* transition 4, then hold */
        }
    }
    switch (m->cfg.hold) {
    case FJA_CO_402_SWITCH_ON_DISABLED:
        return FJA_CO_402_CW_DISABLE_VOLTAGE; /* transitions 7, 9, 10 */
    case FJA_CO_402_SWITCHED_ON:
        /* Up from switch on disabled (2, 3), down from operation enabled (5). */
        return (st == FJA_CO_402_SWITCH_ON_DISABLED) ? FJA_CO_402_CW_SHUTDOWN
                                                     : FJA_CO_402_CW_DISABLE_OPERATION;
    case FJA_CO_402_READY_TO_SWITCH_ON:
    default:
        return FJA_CO_402_CW_SHUTDOWN; /* transitions 2, 6, 8 */
    }
}

/* The fault the drive's state shows, when none is latched yet. */
static fja_co_402_fault_t detect(const fja_co_402_master_t *m, fja_co_402_state_t st)
{
    if (st == FJA_CO_402_FAULT || st == FJA_CO_402_FAULT_REACTION_ACTIVE) {
        return FJA_CO_402_FAULT_DRIVE;
    }
    if (m->was_enabled && m->goal == FJA_CO_402_GOAL_ENABLE && st != FJA_CO_402_OPERATION_ENABLED) {
        if (st == FJA_CO_402_QUICK_STOP_ACTIVE) {
            return FJA_CO_402_FAULT_QUICK_STOP;
        }
        return (st == FJA_CO_402_INVALID) ? FJA_CO_402_FAULT_STATUSWORD
                                          : FJA_CO_402_FAULT_LEFT_ENABLED;
    }
    if (st == FJA_CO_402_INVALID) {
        return FJA_CO_402_FAULT_STATUSWORD;
    }
    if (m->clear_pending) {
        return FJA_CO_402_FAULT_NONE;
    }
    if (m->timer_ms >= m->cfg.transition_timeout_ms) {
        if (m->goal == FJA_CO_402_GOAL_ENABLE && st != FJA_CO_402_OPERATION_ENABLED) {
            return FJA_CO_402_FAULT_ENABLE_TIMEOUT;
        }
        if (m->goal != FJA_CO_402_GOAL_ENABLE && st == FJA_CO_402_OPERATION_ENABLED) {
            return FJA_CO_402_FAULT_DISABLE_TIMEOUT;
        }
    }
    return FJA_CO_402_FAULT_NONE;
}

static bool goal_reached(const fja_co_402_master_t *m, fja_co_402_state_t st)
{
    return (m->goal == FJA_CO_402_GOAL_ENABLE) == (st == FJA_CO_402_OPERATION_ENABLED);
}

void fja_co_402_step(fja_co_402_master_t *m, uint16_t statusword, uint32_t elapsed_ms,
                     fja_co_402_out_t *out)
{
    if (m == NULL || out == NULL) {
        return;
    }
    fja_co_402_state_t st = fja_co_402_decode(statusword);
    m->timer_ms = (m->timer_ms > UINT32_MAX - elapsed_ms) ? UINT32_MAX : m->timer_ms + elapsed_ms;
    bool event = false;

    if (m->fault == FJA_CO_402_FAULT_NONE) {
        fja_co_402_fault_t f = detect(m, st);
        if (f != FJA_CO_402_FAULT_NONE) {
            m->fault = f;
            event = true;
            if (m->goal == FJA_CO_402_GOAL_ENABLE) {
                m->goal = FJA_CO_402_GOAL_DISABLE;
                m->timer_ms = 0u;
            }
        }
    }

    uint16_t cw;
    if (m->clear_pending && st == FJA_CO_402_FAULT) {
        if (m->timer_ms >= m->cfg.transition_timeout_ms) {
            m->clear_pending = false;
            m->fault = FJA_CO_402_FAULT_RESET_FAILED;
            event = true;
            cw = FJA_CO_402_CW_DISABLE_VOLTAGE;
        } else {
            /* Bit 7 is clear in every controlword but the reset's, so the first
             * step of a reset is a rising edge; it is held until the drive
             * leaves fault. */
            cw = FJA_CO_402_CW_FAULT_RESET;
        }
    } else {
        if (m->clear_pending && st == FJA_CO_402_FAULT_REACTION_ACTIVE) {
            m->timer_ms = 0u; /* the reset's time starts once the drive is in fault */
        } else if (m->clear_pending && st != FJA_CO_402_INVALID) {
            m->clear_pending = false;
            m->fault = FJA_CO_402_FAULT_NONE;
            m->timer_ms = 0u;
        }
        cw = command_for(m, st);
    }
    if (!m->clear_pending && goal_reached(m, st)) {
        m->timer_ms = 0u;
    }

    bool enabled = (st == FJA_CO_402_OPERATION_ENABLED && m->goal == FJA_CO_402_GOAL_ENABLE &&
                    m->fault == FJA_CO_402_FAULT_NONE);
    m->was_enabled = enabled;
    m->last_cw = cw;
    out->controlword = cw;
    out->state = st;
    out->fault = m->fault;
    out->fault_event = event;
    out->enabled = enabled;
}
