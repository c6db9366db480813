// SPDX-License-Identifier: Apache-2.0
/*
 * test_err.c - the one error space (fja_err.h) and the one table of fault
 * causes (fja_fault.h): every code in its layer's range, no value with two
 * meanings, a distinct name for each; every cause with its own wire code,
 * counter and name, and a STATUS bit that exists.
 */
#include <setjmp.h>
#include <stdbool.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_err.h"
#include "fja_fault.h"

/* ---- the error codes, from the list itself ---------------------------------- */

typedef struct {
    const char *name;
    int value;
    const char *layer;
} err_row_t;

static const err_row_t k_errs[] = {
#define ROW(name, value, layer, text) {#name, (value), #layer},
    FJA_ERR_LIST(ROW)
#undef ROW
};
#define N_ERRS (sizeof k_errs / sizeof k_errs[0])

typedef struct {
    const char *layer;
    int high, low;
} layer_row_t;

static const layer_row_t k_layers[] = {
#define LAYER(layer, high, low) {#layer, (high), (low)},
    FJA_ERR_LAYER_LIST(LAYER)
#undef LAYER
};
#define N_LAYERS (sizeof k_layers / sizeof k_layers[0])

/* Which names belong to which layer: the prefix tells a reader the layer. */
static const struct {
    const char *layer;
    const char *prefix[2];
} k_prefixes[] = {
    {"OK", {"FJA_OK", NULL}},
    {"COMMON", {"FJA_ERR_", NULL}},
    {"PARAMS", {"FJA_ERR_PARAMS_", NULL}},
    {"HAL", {"FJA_ERR_HAL_", "FJA_ERR_BOARD_"}},
    {"CAN", {"FJA_ERR_CAN_", "FJA_ERR_DL_"}},
    {"CO", {"FJA_ERR_CO_", NULL}},
    {"SIM", {"FJA_ERR_SIM_", NULL}},
    {"TOOL", {"FJA_ERR_TOOL_", NULL}},
};

static const layer_row_t *layer_of(const char *name)
{
    for (size_t k = 0; k < N_LAYERS; ++k) {
        if (strcmp(k_layers[k].layer, name) == 0) {
            return &k_layers[k];
        }
    }
    return NULL;
}

static bool starts_with(const char *s, const char *prefix)
{
    return prefix != NULL && strncmp(s, prefix, strlen(prefix)) == 0;
}

/* A name that carries another layer's prefix (FJA_ERR_HAL_x in COMMON). */
static bool has_other_layers_prefix(const char *name, const char *layer)
{
    for (size_t k = 0; k < sizeof k_prefixes / sizeof k_prefixes[0]; ++k) {
        if (strcmp(k_prefixes[k].layer, layer) == 0 || strcmp(k_prefixes[k].layer, "COMMON") == 0) {
            continue;
        }
        for (size_t p = 0; p < 2; ++p) {
            if (starts_with(name, k_prefixes[k].prefix[p])) {
                return true;
            }
        }
    }
    return false;
}

static void test_err_layers_do_not_overlap(void **state)
{
    (void)state;
    for (size_t a = 0; a < N_LAYERS; ++a) {
        assert_true(k_layers[a].high >= k_layers[a].low);
        assert_true(k_layers[a].high <= 0);
        for (size_t b = a + 1; b < N_LAYERS; ++b) {
            const bool apart =
                k_layers[a].low > k_layers[b].high || k_layers[b].low > k_layers[a].high;
            if (!apart) {
                fail_msg("layers %s and %s overlap", k_layers[a].layer, k_layers[b].layer);
            }
        }
    }
}

static void test_err_every_code_is_in_its_layers_range(void **state)
{
    (void)state;
    for (size_t k = 0; k < N_ERRS; ++k) {
        const err_row_t *e = &k_errs[k];
        const layer_row_t *l = layer_of(e->layer);
        if (l == NULL) {
            fail_msg("%s: no layer %s", e->name, e->layer);
        }
        if (e->value > l->high || e->value < l->low) {
            fail_msg("%s = %d is outside layer %s (%d .. %d)", e->name, e->value, e->layer, l->high,
                     l->low);
        }
        bool prefix_ok = false;
        for (size_t p = 0; p < sizeof k_prefixes / sizeof k_prefixes[0]; ++p) {
            if (strcmp(k_prefixes[p].layer, e->layer) == 0) {
                prefix_ok = starts_with(e->name, k_prefixes[p].prefix[0]) ||
                            starts_with(e->name, k_prefixes[p].prefix[1]);
            }
        }
        if (!prefix_ok || has_other_layers_prefix(e->name, e->layer)) {
            fail_msg("%s is in layer %s, its name says otherwise", e->name, e->layer);
        }
    }
}

static void test_err_no_two_codes_share_a_value(void **state)
{
    (void)state;
    for (size_t a = 0; a < N_ERRS; ++a) {
        for (size_t b = a + 1; b < N_ERRS; ++b) {
            if (k_errs[a].value == k_errs[b].value) {
                fail_msg("%s and %s are both %d", k_errs[a].name, k_errs[b].name, k_errs[a].value);
            }
        }
    }
}

static void test_err_name_is_distinct_and_not_empty_for_every_code(void **state)
{
    (void)state;
    for (size_t a = 0; a < N_ERRS; ++a) {
        const char *na = fja_err_name(k_errs[a].value);
        assert_non_null(na);
        if (na[0] == '\0' || strcmp(na, "unknown error") == 0) {
            fail_msg("%s has no name", k_errs[a].name);
        }
        for (size_t b = a + 1; b < N_ERRS; ++b) {
            if (strcmp(na, fja_err_name(k_errs[b].value)) == 0) {
                fail_msg("%s and %s are both named \"%s\"", k_errs[a].name, k_errs[b].name, na);
            }
        }
    }
    assert_string_equal(fja_err_name(1), "unknown error");
    assert_string_equal(fja_err_name(-141), "unknown error");
    assert_string_equal(fja_err_name(FJA_ERR_HAL_IO),
                        "HAL: the peripheral or the bus reported an error");
}

/* The values that reach the wire (ERROR app_err, PARAM_VALUE result) stay. */
static void test_err_wire_visible_codes_keep_their_values(void **state)
{
    (void)state;
    assert_int_equal(FJA_OK, 0);
    assert_int_equal(FJA_ERR_NULL, -1);
    assert_int_equal(FJA_ERR_RANGE, -2);
    assert_int_equal(FJA_ERR_NONFINITE, -3);
    assert_int_equal(FJA_ERR_DESIGN, -4);
    assert_int_equal(FJA_ERR_STATE, -5);
    assert_int_equal(FJA_ERR_PARAMS_FLASH, -20);
    assert_int_equal(FJA_ERR_PARAMS_FORMAT, -21);
}

/* ---- the fault causes ---------------------------------------------------------- */

typedef struct {
    const char *name;
    int code;
    uint32_t bit;
} fault_row_t;

static const fault_row_t k_faults[] = {
#define ROW(name, code, bit, str, value) {#name, (code), (uint32_t)(bit)},
    FJA_FAULT_LIST(ROW)
#undef ROW
};
#define N_FAULTS (sizeof k_faults / sizeof k_faults[0])

static const uint32_t k_bits[] = {
#define BIT(name, n) FJA_FAULT_BIT_##name,
    FJA_FAULT_BIT_LIST(BIT)
#undef BIT
};
#define N_BITS (sizeof k_bits / sizeof k_bits[0])

static void test_fault_codes_are_distinct_and_fit_the_counters(void **state)
{
    (void)state;
    for (size_t a = 0; a < N_FAULTS; ++a) {
        if (k_faults[a].code <= FJA_FAULT_NONE || k_faults[a].code >= FJA_FAULT_COUNT_ ||
            k_faults[a].code > 31) {
            fail_msg("%s: code %d outside 1 .. FJA_FAULT_COUNT_ - 1 or beyond a 32-bit mask",
                     k_faults[a].name, k_faults[a].code);
        }
        for (size_t b = a + 1; b < N_FAULTS; ++b) {
            if (k_faults[a].code == k_faults[b].code) {
                fail_msg("%s and %s are both cause %d", k_faults[a].name, k_faults[b].name,
                         k_faults[a].code);
            }
        }
    }
    /* every counter slot but NONE belongs to one cause */
    assert_int_equal(N_FAULTS, FJA_FAULT_COUNT_ - 1);
}

static void test_fault_names_are_distinct_and_not_empty(void **state)
{
    (void)state;
    for (size_t a = 0; a < N_FAULTS; ++a) {
        const char *na = fja_fault_name(k_faults[a].code);
        if (na[0] == '\0' || strcmp(na, "unknown") == 0) {
            fail_msg("%s has no name", k_faults[a].name);
        }
        for (size_t b = a + 1; b < N_FAULTS; ++b) {
            if (strcmp(na, fja_fault_name(k_faults[b].code)) == 0) {
                fail_msg("%s and %s are both named \"%s\"", k_faults[a].name, k_faults[b].name, na);
            }
        }
    }
    assert_string_equal(fja_fault_name(FJA_FAULT_NONE), "unknown");
    assert_string_equal(fja_fault_name(FJA_FAULT_COUNT_), "unknown");
}

static void test_fault_bits_are_distinct_and_each_cause_maps_to_one(void **state)
{
    (void)state;
    uint32_t all = 0u;
    for (size_t a = 0; a < N_BITS; ++a) {
        assert_int_equal(k_bits[a] & (k_bits[a] - 1u), 0u); /* one bit */
        assert_int_not_equal(k_bits[a], 0u);
        assert_int_equal(all & k_bits[a], 0u); /* not another's */
        all |= k_bits[a];
    }
    assert_true(all <= 0xFFu); /* STATUS byte 2 */
    uint32_t used = 0u;
    for (size_t k = 0; k < N_FAULTS; ++k) {
        const uint32_t bit = fja_fault_bit((fja_fault_t)k_faults[k].code);
        assert_int_equal(bit, k_faults[k].bit);
        bool known = false;
        for (size_t a = 0; a < N_BITS; ++a) {
            known = known || bit == k_bits[a];
        }
        if (!known) {
            fail_msg("%s maps to 0x%x, not a STATUS fault bit", k_faults[k].name, (unsigned)bit);
        }
        used |= bit;
    }
    assert_int_equal(used, all); /* no bit without a cause */
    assert_int_equal(fja_fault_bit(FJA_FAULT_NONE), 0u);
    /* the controller's own causes keep their own bits */
    assert_int_equal(fja_fault_bit(FJA_FAULT_DEFLECTION), FJA_FAULT_BIT_DEFLECTION);
    assert_int_equal(fja_fault_bit(FJA_FAULT_VELOCITY), FJA_FAULT_BIT_VELOCITY);
    assert_int_equal(fja_fault_bit(FJA_FAULT_SENSOR), FJA_FAULT_BIT_SENSOR);
}

/* FAULT byte 0 and STATUS byte 2 are wire values. */
static void test_fault_wire_values_are_kept(void **state)
{
    (void)state;
    const int want[] = {FJA_FAULT_DEFLECTION, FJA_FAULT_VELOCITY,        FJA_FAULT_SENSOR,
                        FJA_FAULT_ENC_MOTOR,  FJA_FAULT_ENC_JOINT,       FJA_FAULT_WATCHDOG,
                        FJA_FAULT_JOINT_JUMP, FJA_FAULT_DEFLECTION_RATE, FJA_FAULT_DOB,
                        FJA_FAULT_DEADLINE,   FJA_FAULT_CURRENT_WRITE,   FJA_FAULT_BUS_OFF,
                        FJA_FAULT_PARAMS};
    for (int k = 0; k < (int)(sizeof want / sizeof want[0]); ++k) {
        assert_int_equal(want[k], k + 1);
    }
    assert_int_equal(FJA_FAULT_BIT_DEFLECTION, 0x01u);
    assert_int_equal(FJA_FAULT_BIT_VELOCITY, 0x02u);
    assert_int_equal(FJA_FAULT_BIT_SENSOR, 0x04u);
    assert_int_equal(FJA_FAULT_BIT_EXTERNAL, 0x08u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_err_layers_do_not_overlap),
        cmocka_unit_test(test_err_every_code_is_in_its_layers_range),
        cmocka_unit_test(test_err_no_two_codes_share_a_value),
        cmocka_unit_test(test_err_name_is_distinct_and_not_empty_for_every_code),
        cmocka_unit_test(test_err_wire_visible_codes_keep_their_values),
        cmocka_unit_test(test_fault_codes_are_distinct_and_fit_the_counters),
        cmocka_unit_test(test_fault_names_are_distinct_and_not_empty),
        cmocka_unit_test(test_fault_bits_are_distinct_and_each_cause_maps_to_one),
        cmocka_unit_test(test_fault_wire_values_are_kept),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
