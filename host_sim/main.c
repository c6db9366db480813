// SPDX-License-Identifier: Apache-2.0
/*
 * main.c - fja_sim: the paper's experiments (docs/protocols.md P1-P6) run
 * against the plant simulator with the real firmware application step.
 *
 *   fja_sim                      all protocols, readable summary tables
 *   fja_sim --protocol P3        one protocol (P1..P6 or all)
 *   fja_sim --protocol CAL       the joint-encoder calibration run, then P1/P4
 *                                with and without it (sim_cal.h; not in all)
 *   fja_sim --json               one JSON object per protocol per line
 *   fja_sim --reference hires    the 19-bit joint encoder (default: the
 *                                14-bit one); each JSON object names it
 *   fja_sim --csv DIR            CSV series for plotting, written into DIR
 *   fja_sim --params FILE        parameter file (key = value lines)
 *   fja_sim --KEY VALUE          any parameter key (see --help), e.g.
 *                                --delay-ticks 1 --noise-motor-rad 2e-5
 *   fja_sim --set KEY=VALUE      the same
 *   fja_sim --dump-params        print the effective parameters and exit
 *   fja_sim --protocol CAL --cal-out FILE
 *                                the fitted calibration written as a parameter
 *                                file (joint_cal.* names: fja_node --params,
 *                                fja_can params load, fja_sim --params)
 *
 * Files and settings apply in command-line order.  Exit status: 0 success,
 * 1 a run or an output file failed, 2 bad arguments or parameters.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sim_cal.h"
#include "sim_params.h"
#include "sim_protocols.h"
#include "sim_report.h"

#define N_PROTOCOLS 6

typedef struct {
    bool run[N_PROTOCOLS];
    bool run_cal; /* CAL: only when named */
    bool json;
    bool dump;
    const char *csv_dir;
    const char *cal_out; /* --cal-out: CAL's fitted calibration as a parameter file */
    sim_params_t prm;
} cli_t;

static const struct {
    const char *alias;
    const char *key;
} k_aliases[] = {
    {"delay", "delay_ticks"},
    {"noise_motor", "noise_motor_rad"},
    {"noise_joint", "noise_joint_rad"},
    {"seed", "noise_seed"},
};

static void usage(FILE *out)
{
    fputs("usage: fja_sim [--protocol P1|P2|P3|P4|P5|P6|all|CAL] [--json] [--csv DIR]\n"
          "               [--reference default|hires] [--params FILE] [--set KEY=VALUE]\n"
          "               [--KEY VALUE] [--dump-params]\n"
          "\n"
          "Runs the evaluation protocols of docs/protocols.md against the plant simulator\n"
          "with the real firmware: P1 impedance (Table I), P2 linearity (Fig. 8),\n"
          "P3 frequency response (Fig. 9), P4 transparency, P5 robustness,\n"
          "P6 declared transport delay.\n"
          "tau_A and tau_r are the plant's true spring torque k (th_m - th_h).\n"
          "\n"
          "  --protocol X    run one protocol (default: all; CAL: the joint-encoder\n"
          "                  calibration run and P1/P4 with and without it, not in all)\n"
          "  --json          print one JSON object per protocol per line instead of tables\n"
          "  --reference R   reference configuration: default (14-bit joint encoder,\n"
          "                  16384 counts/rev) or hires (19-bit, 524288 counts/rev); sets\n"
          "                  plant_joint_counts_per_rev (in command-line order with the\n"
          "                  other settings); JSON objects carry \"reference\"\n"
          "  --csv DIR       write p1.csv, p2.csv, p3_<case>.csv, p4.csv into DIR\n"
          "  --params FILE   read parameters ('key = value' lines, '#' comments)\n"
          "  --set KEY=VALUE set one parameter; --KEY VALUE and --KEY=VALUE also work\n"
          "  --delay N, --noise-motor RAD, --noise-joint RAD, --seed N: short forms\n"
          "  --dump-params   print the effective parameters (file format) and exit\n"
          "  --cal-out FILE  with CAL: write the fitted calibration as a parameter file\n"
          "                  (joint_cal.cos_counts[K], joint_cal.sin_counts[K])\n"
          "  -h, --help      this text\n"
          "\n"
          "Exit status: 0 done; 1 a protocol run failed or a CSV file could not be\n"
          "written; 2 usage error (unknown option, missing or bad value, bad or\n"
          "unreadable parameter file, a key given twice in one file).\n\n",
          out);
    sim_params_print_help(out);
}

/* "--noise-motor-rad" -> "noise_motor_rad", aliases resolved. */
static void option_key(const char *opt, char *key, size_t len)
{
    size_t i = 0;
    for (; opt[i] != '\0' && i + 1u < len; ++i) {
        key[i] = opt[i] == '-' ? '_' : opt[i];
    }
    key[i] = '\0';
    for (size_t a = 0; a < sizeof k_aliases / sizeof k_aliases[0]; ++a) {
        if (strcmp(key, k_aliases[a].alias) == 0) {
            (void)snprintf(key, len, "%s", k_aliases[a].key);
            return;
        }
    }
}

static int set_protocols(cli_t *cli, const char *v)
{
    for (int i = 0; i < N_PROTOCOLS; ++i) {
        cli->run[i] = false;
    }
    cli->run_cal = false;
    if (strcmp(v, "CAL") == 0 || strcmp(v, "cal") == 0) {
        cli->run_cal = true;
        return 0;
    }
    if (strcmp(v, "all") == 0 || strcmp(v, "ALL") == 0) {
        for (int i = 0; i < N_PROTOCOLS; ++i) {
            cli->run[i] = true;
        }
        return 0;
    }
    if ((v[0] == 'P' || v[0] == 'p') && v[1] >= '1' && v[1] <= '6' && v[2] == '\0') {
        cli->run[v[1] - '1'] = true;
        return 0;
    }
    fprintf(stderr, "fja_sim: --protocol: '%s' is not one of P1, P2, P3, P4, P5, P6, all, CAL\n",
            v);
    return 2;
}

static int set_param(cli_t *cli, const char *key, const char *value, const char *where)
{
    char err[320];
    if (sim_params_set(&cli->prm, key, value, err, sizeof err) != FJA_OK) {
        fprintf(stderr, "fja_sim: %s: %s\n", where, err);
        return 2;
    }
    return 0;
}

/* --set KEY=VALUE or --KEY=VALUE */
static int set_assignment(cli_t *cli, const char *text, const char *where)
{
    const char *eq = strchr(text, '=');
    if (eq == NULL || eq == text) {
        fprintf(stderr, "fja_sim: %s: expected KEY=VALUE, got '%s'\n", where, text);
        return 2;
    }
    char key[96];
    char raw[96];
    const size_t n = (size_t)(eq - text);
    if (n >= sizeof raw) {
        fprintf(stderr, "fja_sim: %s: key too long\n", where);
        return 2;
    }
    memcpy(raw, text, n);
    raw[n] = '\0';
    option_key(raw, key, sizeof key);
    return set_param(cli, key, eq + 1, where);
}

static int need_value(int i, int argc, const char *opt)
{
    if (i + 1 >= argc) {
        fprintf(stderr, "fja_sim: option %s needs a value\n", opt);
        return 2;
    }
    return 0;
}

/* Options that are not parameter keys; *used = arguments consumed, 0 = not one of them. */
static int parse_fixed(cli_t *cli, int argc, char **argv, int i, int *used)
{
    const char *a = argv[i];
    *used = 1;
    if (strcmp(a, "--json") == 0) {
        cli->json = true;
        return 0;
    }
    if (strcmp(a, "--dump-params") == 0) {
        cli->dump = true;
        return 0;
    }
    const bool takes = strcmp(a, "--protocol") == 0 || strcmp(a, "--csv") == 0 ||
                       strcmp(a, "--params") == 0 || strcmp(a, "--set") == 0 ||
                       strcmp(a, "--reference") == 0 || strcmp(a, "--cal-out") == 0;
    if (!takes) {
        *used = 0;
        return 0;
    }
    if (need_value(i, argc, a) != 0) {
        return 2;
    }
    *used = 2;
    const char *v = argv[i + 1];
    if (strcmp(a, "--protocol") == 0) {
        return set_protocols(cli, v);
    }
    if (strcmp(a, "--csv") == 0) {
        cli->csv_dir = v;
        return 0;
    }
    if (strcmp(a, "--cal-out") == 0) {
        cli->cal_out = v;
        return 0;
    }
    if (strcmp(a, "--set") == 0) {
        return set_assignment(cli, v, "--set");
    }
    if (strcmp(a, "--reference") == 0) {
        char err[160];
        if (sim_params_set_reference(&cli->prm, v, err, sizeof err) != FJA_OK) {
            fprintf(stderr, "fja_sim: --reference: %s\n", err);
            return 2;
        }
        return 0;
    }
    char err[400];
    if (sim_params_load_file(&cli->prm, v, err, sizeof err) != FJA_OK) {
        fprintf(stderr, "fja_sim: %s\n", err);
        return 2;
    }
    return 0;
}

/* --KEY VALUE or --KEY=VALUE for a parameter key. */
static int parse_key_option(cli_t *cli, int argc, char **argv, int i, int *used)
{
    const char *a = argv[i] + 2;
    if (strchr(a, '=') != NULL) {
        *used = 1;
        return set_assignment(cli, a, argv[i]);
    }
    char key[96];
    option_key(a, key, sizeof key);
    if (!sim_params_has_key(key)) {
        fprintf(stderr, "fja_sim: unknown option '%s' (try --help)\n", argv[i]);
        return 2;
    }
    if (need_value(i, argc, argv[i]) != 0) {
        return 2;
    }
    *used = 2;
    return set_param(cli, key, argv[i + 1], argv[i]);
}

/* Returns 0 to run, 1 when --help was printed, 2 on a bad argument. */
static int parse_args(int argc, char **argv, cli_t *cli)
{
    *cli = (cli_t){.csv_dir = NULL};
    sim_params_default(&cli->prm);
    (void)set_protocols(cli, "all");
    for (int i = 1; i < argc;) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 1;
        }
        int used = 0;
        int rc = parse_fixed(cli, argc, argv, i, &used);
        if (rc == 0 && used == 0) {
            if (strncmp(a, "--", 2) != 0 || a[2] == '\0') {
                fprintf(stderr, "fja_sim: unexpected argument '%s' (try --help)\n", a);
                return 2;
            }
            rc = parse_key_option(cli, argc, argv, i, &used);
        }
        if (rc != 0) {
            return 2;
        }
        i += used;
    }
    char err[320];
    if (sim_params_validate(&cli->prm, err, sizeof err) != FJA_OK) {
        fprintf(stderr, "fja_sim: %s\n", err);
        return 2;
    }
    return 0;
}

static FILE *open_csv(const cli_t *cli, const char *name)
{
    if (cli->csv_dir == NULL) {
        return NULL;
    }
    char path[1024];
    (void)snprintf(path, sizeof path, "%s/%s", cli->csv_dir, name);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "fja_sim: cannot write %s: %s\n", path, strerror(errno));
    }
    return f;
}

static int close_csv(FILE *f, const char *name)
{
    if (f != NULL && fclose(f) != 0) {
        fprintf(stderr, "fja_sim: error writing %s\n", name);
        return 1;
    }
    return 0;
}

static int report_error(const char *what, int rc)
{
    fprintf(stderr, "fja_sim: %s failed (error %d, %s%s)\n", what, rc, fja_err_name(rc),
            rc == FJA_ERR_SIM_FIRMWARE ? ": the firmware refused its configuration or a command"
                                       : "");
    return 1;
}

static int run_p1(const cli_t *cli)
{
    sim_p1_result_t r;
    const int rc = sim_p1_run(&cli->prm, &r);
    if (rc != FJA_OK) {
        return report_error("P1", rc);
    }
    if (cli->json) {
        sim_report_p1_json(stdout, &r, &cli->prm);
    } else {
        sim_report_p1_text(stdout, &r);
    }
    FILE *f = open_csv(cli, "p1.csv");
    if (f != NULL) {
        sim_report_p1_csv(f, &r);
    }
    return (cli->csv_dir != NULL && f == NULL) ? 1 : close_csv(f, "p1.csv");
}

static int run_p2(const cli_t *cli)
{
    sim_p2_result_t r;
    const int rc = sim_p2_run(&cli->prm, &r);
    if (rc != FJA_OK) {
        return report_error("P2", rc);
    }
    if (cli->json) {
        sim_report_p2_json(stdout, &r, &cli->prm);
    } else {
        sim_report_p2_text(stdout, &r);
    }
    FILE *f = open_csv(cli, "p2.csv");
    if (f != NULL) {
        sim_report_p2_csv(f, &r);
    }
    return (cli->csv_dir != NULL && f == NULL) ? 1 : close_csv(f, "p2.csv");
}

static int run_p3(const cli_t *cli)
{
    sim_p3_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL) {
        return report_error("P3 (out of memory)", FJA_ERR_SIM_IO);
    }
    int rc = sim_p3_run(&cli->prm, r);
    if (rc != FJA_OK) {
        free(r);
        return report_error("P3", rc);
    }
    if (cli->json) {
        sim_report_p3_json(stdout, r, &cli->prm);
    } else {
        sim_report_p3_text(stdout, r);
    }
    int status = 0;
    for (size_t i = 0; i < r->n_cases && cli->csv_dir != NULL; ++i) {
        char name[64];
        (void)snprintf(name, sizeof name, "p3_%s.csv", r->cases[i].name);
        FILE *f = open_csv(cli, name);
        if (f == NULL) {
            status = 1;
            break;
        }
        sim_report_p3_csv(f, &r->cases[i]);
        status |= close_csv(f, name);
    }
    free(r);
    return status;
}

static int run_p4(const cli_t *cli)
{
    FILE *f = open_csv(cli, "p4.csv");
    if (cli->csv_dir != NULL && f == NULL) {
        return 1;
    }
    sim_p4_result_t r;
    const int rc = sim_p4_run(&cli->prm, &r, f);
    const int csv_status = close_csv(f, "p4.csv");
    if (rc != FJA_OK) {
        return report_error("P4", rc);
    }
    if (cli->json) {
        sim_report_p4_json(stdout, &r, &cli->prm);
    } else {
        sim_report_p4_text(stdout, &r);
    }
    return csv_status;
}

static int run_p5(const cli_t *cli)
{
    sim_p5_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL) {
        return report_error("P5 (out of memory)", FJA_ERR_SIM_IO);
    }
    const int rc = sim_p5_run(&cli->prm, r);
    if (rc == FJA_OK && cli->json) {
        sim_report_p5_json(stdout, r, &cli->prm);
    } else if (rc == FJA_OK) {
        sim_report_p5_text(stdout, r, &cli->prm);
    }
    free(r);
    return rc == FJA_OK ? 0 : report_error("P5", rc);
}

static int run_p6(const cli_t *cli)
{
    sim_p6_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL) {
        return report_error("P6 (out of memory)", FJA_ERR_SIM_IO);
    }
    const int rc = sim_p6_run(&cli->prm, r);
    if (rc == FJA_OK && cli->json) {
        sim_report_p6_json(stdout, r, &cli->prm);
    } else if (rc == FJA_OK) {
        sim_report_p6_text(stdout, r);
    }
    free(r);
    return rc == FJA_OK ? 0 : report_error("P6", rc);
}

/* --cal-out: the fit as the firmware holds it (float32, 9 digits: the same
 * bits when read back), in the firmware's parameter names.  1 when the run
 * was refused (nothing to write) or the file cannot be written. */
static int write_cal(const char *path, const sim_cal_result_t *r)
{
    if (r->state != FJA_CAL_DONE) {
        fprintf(stderr, "fja_sim: --cal-out %s: the calibration was %s: nothing written\n", path,
                sim_cal_state_name(r->state));
        return 1;
    }
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "fja_sim: --cal-out %s: %s\n", path, strerror(errno));
        return 1;
    }
    fprintf(f, "# fja_sim --protocol CAL: the firmware's joint-encoder calibration, fitted\n");
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        fprintf(f, "joint_cal.cos_counts[%zu] = %.9g\n", k, (double)(float)r->fit_cos[k]);
    }
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        fprintf(f, "joint_cal.sin_counts[%zu] = %.9g\n", k, (double)(float)r->fit_sin[k]);
    }
    const bool bad = ferror(f) != 0;
    if (fclose(f) != 0 || bad) {
        fprintf(stderr, "fja_sim: --cal-out %s: write failed\n", path);
        return 1;
    }
    return 0;
}

static int run_cal(const cli_t *cli)
{
    sim_cal_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL) {
        return report_error("CAL (out of memory)", FJA_ERR_SIM_IO);
    }
    const int rc = sim_cal_run(&cli->prm, r);
    if (rc == FJA_OK && cli->json) {
        sim_report_cal_json(stdout, r, &cli->prm);
    } else if (rc == FJA_OK) {
        sim_report_cal_text(stdout, r);
    }
    int out_rc = 0;
    if (rc == FJA_OK && cli->cal_out != NULL) {
        out_rc = write_cal(cli->cal_out, r);
    }
    free(r);
    return rc == FJA_OK ? out_rc : report_error("CAL", rc);
}

typedef int (*runner_fn)(const cli_t *cli);

static int make_dir(const char *dir)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "fja_sim: cannot create %s: %s\n", dir, strerror(errno));
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    cli_t cli;
    const int prc = parse_args(argc, argv, &cli);
    if (prc == 1) {
        return 0;
    }
    if (prc != 0) {
        return 2;
    }
    if (cli.dump) {
        sim_params_dump(&cli.prm, stdout);
        return 0;
    }
    if (cli.cal_out != NULL && !cli.run_cal) {
        fprintf(stderr, "fja_sim: --cal-out needs --protocol CAL\n");
        return 2;
    }
    if (cli.csv_dir != NULL && make_dir(cli.csv_dir) != 0) {
        return 1;
    }
    const runner_fn runners[N_PROTOCOLS] = {run_p1, run_p2, run_p3, run_p4, run_p5, run_p6};
    int status = 0;
    if (!cli.json) {
        printf("reference configuration: %s (joint encoder %u counts per revolution)\n\n",
               sim_params_reference_name(&cli.prm), (unsigned)cli.prm.plant_joint_counts_per_rev);
        if (cli.prm.actuation == SIM_ACTUATION_CIA402) {
            printf("actuation: cia402 (per mille of %g mN m by error feedback, clipped to %u, "
                   "one tick later, declared)\n\n",
                   cli.prm.cia402_rated_torque_mnm, (unsigned)cli.prm.cia402_max_torque_permille);
        }
    }
    for (int i = 0; i < N_PROTOCOLS; ++i) {
        if (cli.run[i]) {
            status |= runners[i](&cli);
            if (!cli.json) {
                fputc('\n', stdout);
            }
            (void)fflush(stdout);
        }
    }
    if (cli.run_cal) {
        status |= run_cal(&cli);
    }
    return status;
}
