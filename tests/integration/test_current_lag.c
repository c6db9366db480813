// SPDX-License-Identifier: Apache-2.0
/*
 * test_current_lag.c - the declared current-loop time constant
 * (fja_design_cfg_t.current_tau_s) on the simulated actuator: the stability
 * verdict of P5 (the grounded zero-torque hold, P4 and the friction-free
 * ring-down, sim_stability_run) with the plant's current loop slowed to
 * 2 ms and 2.5 ms.
 *
 * A 2 ms loop left undeclared is not stable (the design tool: the
 * undeclared design tolerates up to 1.6 ms); P5 runs it declared ("i_lag
 * 2ms declared", what identification finds).  Declared, the DOB
 * compares the motor angle with the torque that acted through the lag, and
 * the same plant passes P5's stability test.  Both verdicts are checked, so
 * the entry fails if the declaration stops mattering as well as if it stops
 * helping.
 *
 * The ring-down (docs/protocols.md P5): with an undeclared 2.5 ms loop the
 * friction-full zero-torque hold on the grounded joint reads stable (the
 * motor sticks in stiction: measured 0.024 N m AC RMS, no tick at the
 * limit, no fault), while the same plant without F_c and d_0 rings after a
 * 1 N m step and never settles within the 1.5 s window.  The ring-down
 * exists for this case; declared, the same 2.5 ms loop passes it.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "sim_protocols.h"
#include "sim_test_util.h"

/* The verdict for a plant current loop of plant_s, declared_s declared. */
static sim_stability_t verdict(double plant_s, double declared_s)
{
    sim_params_t prm;
    sim_params_default(&prm);
    prm.plant_current_tau_s = plant_s;
    prm.ctrl_current_tau_s = declared_s;
    sim_stability_t st;
    assert_int_equal(sim_stability_run(&prm, &st), FJA_OK);
    sim_stability_judge(&prm, &st);
    printf("  plant %.1f ms, declared %.1f ms: stable %d  hold %.4f N m (%llu ticks clipped, "
           "fault 0x%x)  P4 %.3f %% (clip %.4f)  ring-down %.3f s (tail %.4f N m, fault 0x%x)  "
           "fault 0x%x\n",
           1e3 * plant_s, 1e3 * declared_s, st.stable, st.hold_ac_rms_nm,
           (unsigned long long)st.hold_clip_ticks, (unsigned)st.hold_fault, 100.0 * st.p4_ratio,
           st.p4_clip_frac, st.ring_down_s, st.ring_down_tail_nm, (unsigned)st.ring_down_fault,
           (unsigned)st.health.fault);
    return st;
}

static void test_current_lag_declared_2ms_loop_is_stable(void **state)
{
    (void)state;
    const sim_stability_t decl = verdict(2.0e-3, 2.0e-3);
    EXPECT_NO_FAULT("declared 2 ms", decl.health.fault);
    expect_true_(EXPECT_TARGET_, decl.stable, "declared 2 ms: stable (hold %.4g N m, P4 %.4g %%)",
                 decl.hold_ac_rms_nm, 100.0 * decl.p4_ratio);
    /* P4 of the declared loop: P5's noise-free target */
    EXPECT_LE("declared 2 ms: P4 rms_full / rms_none", decl.p4_ratio, 0.015);
    expect_done();
}

static void test_current_lag_undeclared_2ms_loop_is_not_stable(void **state)
{
    (void)state;
    const sim_stability_t undecl = verdict(2.0e-3, 0.0);
    expect_true_(EXPECT_TARGET_, !undecl.stable,
                 "undeclared 2 ms: not stable (hold %.4g N m, P4 clip %.4g): the reason to "
                 "declare it",
                 undecl.hold_ac_rms_nm, undecl.p4_clip_frac);
    expect_done();
}

/* The limits of docs/protocols.md's stability test, written out. */
#define HOLD_RING_RMS_NM   0.05
#define RING_DOWN_WITHIN_S 0.5

static void test_current_lag_undeclared_2_5ms_loop_fails_the_ring_down(void **state)
{
    (void)state;
    const sim_stability_t st = verdict(2.5e-3, 0.0);
    /* the friction-full hold alone is fooled */
    EXPECT_LE("undeclared 2.5 ms: hold AC RMS [N m]", st.hold_ac_rms_nm, HOLD_RING_RMS_NM);
    expect_true_(EXPECT_TARGET_, st.hold_clip_ticks == 0u,
                 "undeclared 2.5 ms: hold ticks at the current limit = %llu, must be 0",
                 (unsigned long long)st.hold_clip_ticks);
    EXPECT_NO_FAULT("undeclared 2.5 ms: hold", st.hold_fault);
    /* the ring-down is not */
    expect_true_(EXPECT_TARGET_, !(st.ring_down_s <= RING_DOWN_WITHIN_S),
                 "undeclared 2.5 ms: ring-down settles in %.4g s (nan: never), must not within "
                 "%.3g s",
                 st.ring_down_s, RING_DOWN_WITHIN_S);
    expect_true_(EXPECT_TARGET_, !st.stable, "undeclared 2.5 ms: the verdict is not stable");
    expect_done();
}

static void test_current_lag_declared_2_5ms_loop_passes_the_ring_down(void **state)
{
    (void)state;
    const sim_stability_t st = verdict(2.5e-3, 2.5e-3);
    EXPECT_LE("declared 2.5 ms: ring-down settling time [s]", st.ring_down_s, RING_DOWN_WITHIN_S);
    EXPECT_NO_FAULT("declared 2.5 ms", st.health.fault);
    expect_true_(EXPECT_TARGET_, st.stable, "declared 2.5 ms: stable");
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_current_lag_declared_2ms_loop_is_stable),
        cmocka_unit_test(test_current_lag_undeclared_2ms_loop_is_not_stable),
        cmocka_unit_test(test_current_lag_undeclared_2_5ms_loop_fails_the_ring_down),
        cmocka_unit_test(test_current_lag_declared_2_5ms_loop_passes_the_ring_down),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, NULL, NULL);
}
