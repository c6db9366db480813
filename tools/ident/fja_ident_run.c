// SPDX-License-Identifier: Apache-2.0
/*
 * fja_ident_run.c - run the identification experiment on the simulated
 * actuator (host_sim/sim_ident.h) and write its log as CSV.
 *
 *   fja_ident_run --out LOG.csv [excitation options] [--params FILE] [--KEY VALUE]...
 *
 * Excitation (firmware/control/fja_ident.h; defaults: sim_ident_cfg_default,
 * PRBS order 11, 25 ticks per bit, 1.0 A, 20 s):
 *   --kind prbs|chirp  --amplitude A  --bias A  --duration S  --tail S
 *   --order N  --hold TICKS  --prbs-seed N  --f0 HZ  --f1 HZ
 * Any simulator key (fja_sim --help) as --KEY VALUE, e.g.
 *   --noise_motor_rad 1e-5 --noise_joint_rad 1e-4, or a file with --params.
 *
 * Exit status: 0 done (no fault), 1 the run failed or a controller limit
 * tripped, 2 bad arguments.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_ident.h"
#include "sim_params.h"

static void usage(FILE *out)
{
    fputs("usage: fja_ident_run --out LOG.csv [--kind prbs|chirp] [--amplitude A] [--bias A]\n"
          "                     [--duration S] [--tail S] [--order N] [--hold TICKS]\n"
          "                     [--prbs-seed N] [--f0 HZ] [--f1 HZ]\n"
          "                     [--params FILE] [--KEY VALUE]...\n"
          "Grounded-joint identification run on the simulated actuator; writes the\n"
          "log for fja_ident_fit.  Simulator keys: fja_sim --help.\n"
          "Exit status: 0 done; 1 the run failed, a controller limit tripped or the\n"
          "log could not be written; 2 usage error (unknown option, missing or bad\n"
          "value, bad parameter file).\n",
          out);
}

static const char *const ident_keys[] = {"amplitude", "bias",      "duration", "tail", "order",
                                         "hold",      "prbs-seed", "f0",       "f1"};

/* An option of this tool (without its "--"), or a simulator key. */
static bool known_option(const char *o)
{
    if (strcmp(o, "out") == 0 || strcmp(o, "params") == 0 || strcmp(o, "kind") == 0) {
        return true;
    }
    for (size_t k = 0; k < sizeof ident_keys / sizeof ident_keys[0]; k++) {
        if (strcmp(o, ident_keys[k]) == 0) {
            return true;
        }
    }
    return sim_params_has_key(o);
}

static int num(const char *s, double *v)
{
    char *end = NULL;
    errno = 0;
    *v = strtod(s, &end);
    return (end == s || *end != '\0' || errno != 0) ? -1 : 0;
}

int main(int argc, char **argv)
{
    sim_params_t prm;
    sim_params_default(&prm);
    fja_ident_cfg_t icfg;
    sim_ident_cfg_default(&icfg);
    const char *out_path = NULL;
    double tail_s = 1.0;
    char err[256];

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strncmp(a, "--", 2) != 0) {
            fprintf(stderr, "fja_ident_run: unexpected argument '%s' (try --help)\n", a);
            return 2;
        }
        const char *o = a + 2;
        if (!known_option(o)) {
            fprintf(stderr, "fja_ident_run: unknown option '%s' (try --help)\n", a);
            return 2;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "fja_ident_run: option %s needs a value\n", a);
            return 2;
        }
        const char *v = argv[++i];
        double x = 0.0;
        if (strcmp(o, "out") == 0) {
            out_path = v;
            continue;
        }
        if (strcmp(o, "params") == 0) {
            if (sim_params_load_file(&prm, v, err, sizeof err) != FJA_OK) {
                fprintf(stderr, "fja_ident_run: %s\n", err);
                return 2;
            }
            continue;
        }
        if (strcmp(o, "kind") == 0) {
            if (strcmp(v, "prbs") == 0) {
                icfg.kind = FJA_IDENT_PRBS;
            } else if (strcmp(v, "chirp") == 0) {
                icfg.kind = FJA_IDENT_CHIRP;
            } else {
                fprintf(stderr, "fja_ident_run: --kind must be prbs or chirp\n");
                return 2;
            }
            continue;
        }
        int which = -1;
        for (int k = 0; k < (int)(sizeof ident_keys / sizeof ident_keys[0]); k++) {
            if (strcmp(o, ident_keys[k]) == 0) {
                which = k;
            }
        }
        if (which >= 0) {
            if (num(v, &x) != 0) {
                fprintf(stderr, "fja_ident_run: %s: '%s' is not a number\n", a, v);
                return 2;
            }
            switch (which) {
            case 0:
                icfg.amplitude_a = (float)x;
                break;
            case 1:
                icfg.bias_a = (float)x;
                break;
            case 2:
                icfg.duration_s = (float)x;
                break;
            case 3:
                tail_s = x;
                break;
            case 4:
                icfg.prbs_order = (uint8_t)(x >= 0.0 && x <= 255.0 ? x : 0.0);
                break;
            case 5:
                icfg.prbs_hold_ticks = (uint16_t)(x >= 0.0 && x <= 65535.0 ? x : 0.0);
                break;
            case 6:
                icfg.prbs_seed = (uint32_t)(x >= 0.0 && x <= 4294967295.0 ? x : 0.0);
                break;
            case 7:
                icfg.chirp_f0_hz = (float)x;
                break;
            default:
                icfg.chirp_f1_hz = (float)x;
                break;
            }
            continue;
        }
        if (sim_params_set(&prm, o, v, err, sizeof err) != FJA_OK) {
            fprintf(stderr, "fja_ident_run: %s\n", err);
            return 2;
        }
    }
    if (out_path == NULL) {
        usage(stderr);
        return 2;
    }
    if (sim_params_validate(&prm, err, sizeof err) != FJA_OK) {
        fprintf(stderr, "fja_ident_run: %s\n", err);
        return 2;
    }
    fja_ident_t probe;
    const int irc = fja_ident_init(&probe, &icfg);
    if (irc != FJA_OK) {
        fprintf(stderr,
                "fja_ident_run: excitation rejected by fja_ident_init (%d, %s): check amplitude "
                "(|bias| + amplitude <= %.3g A), duration, order, hold, f0 < f1 <= Nyquist\n",
                irc, fja_err_name(irc), (double)(FJA_IDENT_MAX_FRACTION * icfg.current_limit_a));
        return 2;
    }
    FILE *out = fopen(out_path, "w");
    if (out == NULL) {
        fprintf(stderr, "fja_ident_run: %s: %s\n", out_path, strerror(errno));
        return 1;
    }
    sim_ident_result_t res;
    const int rc = sim_ident_write_csv(&prm, &icfg, tail_s, out, &res);
    if (fclose(out) != 0 || rc != FJA_OK) {
        fprintf(stderr, "fja_ident_run: run or write failed (%d: %s)\n", rc, fja_err_name(rc));
        return 1;
    }
    printf("fja_ident_run: %u ticks to %s; max |i| %.3f A, max deflection %.4f rad%s\n",
           (unsigned)res.ticks, out_path, res.max_abs_current_a, res.max_abs_deflection_rad,
           res.fault != 0u ? "; A CONTROLLER LIMIT TRIPPED (fault bits set)" : "");
    return res.fault != 0u ? 1 : 0;
}
