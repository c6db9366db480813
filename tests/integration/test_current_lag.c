/*
 * test_current_lag.c - the declared current-loop time constant (issue 9,
 * fja_design_cfg_t.current_tau_s) on the simulated actuator: the stability
 * verdict of P5 (the grounded zero-torque hold and P4, sim_stability_run)
 * with the plant's current loop slowed to P5's 2 ms.
 *
 * P5's "i_lag 2ms" run, the lag undeclared, is not stable (the design
 * tool: the undeclared design tolerates up to 1.6 ms).  Declared, the DOB
 * compares the motor angle with the torque that acted through the lag, and
 * the same plant passes P5's stability test.  Both verdicts are checked, so
 * the entry fails if the declaration stops mattering as well as if it stops
 * helping.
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
    printf("  plant %.1f ms, declared %.1f ms: stable %d  hold %.4f N m (%llu ticks clipped)  "
           "P4 %.3f %% (clip %.4f)  fault 0x%x\n",
           1e3 * plant_s, 1e3 * declared_s, st.stable, st.hold_ac_rms_nm,
           (unsigned long long)st.hold_clip_ticks, 100.0 * st.p4_ratio, st.p4_clip_frac,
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

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_current_lag_declared_2ms_loop_is_stable),
        cmocka_unit_test(test_current_lag_undeclared_2ms_loop_is_not_stable),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, NULL, NULL);
}
