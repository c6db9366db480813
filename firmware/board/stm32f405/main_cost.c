/*
 * main_cost.c - the cost-report variant of the board image (QEMU
 * netduinoplus2 with -icount shift=0; tools/pil/cost_report.py runs it).
 *
 * Under -icount shift=0 QEMU advances its virtual clock by 1 ns per guest
 * instruction and clocks the STM32 timers from that clock at 1 GHz, so TIM5
 * at PSC = 0 counts guest instructions exactly (the calibration below
 * checks it on a loop of known length and prints the ratio).  QEMU has no
 * cycle model: these are instruction counts, not cycles.
 *
 * The image runs the same board tick (TIM4 interrupt handler, fja_board.c,
 * fja_app_step) as the board and PIL images, on the PIL parts
 * (hal/pil/fja_hal_pil.h) fed locally: each tick's encoder readings come
 * from a synthetic motion and its command frames from fja_can_encode_cmd.
 * Scenarios, each FJA_COST_TICKS ticks, STATUS sent every tick:
 *   zero_torque  zero-torque mode, joint swinging 0.5 rad at 1 Hz, one
 *                SET_TORQUE 0 frame received per tick
 *   torque       torque mode, grounded joint, 1 N m at 5 Hz, one SET_TORQUE
 *                frame per tick
 *   ident_prbs   identification, PRBS 1 A, one SET_TORQUE 0 frame per tick
 *   ident_chirp  identification, chirp 1 A 0.5-40 Hz, one frame per tick
 *   burst        zero-torque, four frames per tick (the most one tick takes):
 *                one command, one for another node, one malformed (answered
 *                by an ERROR frame), one STOP_IDENT
 * Measured per tick: the whole application step (fja_app_step, through
 * --wrap), the controller step alone (fja_ctrl_step, through --wrap; also
 * apart: its first call of the run, which starts every filter at the present
 * pose, and the calls after it), and
 * the interrupt from entry to the end of the board tick; each minus the
 * cost of reading the counter twice.  Also: fja_app_init, and the deepest
 * stack of the interrupt path (thread mode runs on the process stack, so
 * the main stack is used by handlers only and is painted before the run).
 * Output: text on USART1, then a semihosting exit.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "fja_app.h"
#include "fja_board.h"
#include "fja_board_clock.h"
#include "fja_board_hw.h"
#include "fja_board_params.h"
#include "fja_can_proto.h"
#include "fja_hal_pil.h"

#ifndef FJA_COST_TICKS
#define FJA_COST_TICKS 2000u
#endif
#define PAINT 0xC5C5C5C5u

extern uint32_t _sstack[], _estack[]; /* stm32f405.ld */

static fja_app_cfg_t app_cfg;
static fja_app_t app;
static fja_hal_pil_t pil;
static fja_board_t board;
static uint32_t overhead; /* two counter reads back to back */

/* Thread mode on its own stack, so that the main stack holds only what
 * the handlers push. */
#define THREAD_STACK_WORDS 2048u
static uint32_t thread_stack[THREAD_STACK_WORDS] __attribute__((aligned(8)));

typedef struct {
    uint32_t n, min, max;
    uint64_t sum;
} stat_t;

static stat_t st_app, st_ctrl, st_ctrl_run, st_tick;
static uint32_t ctrl_first; /* the first controller step of a run (start-up), also in st_ctrl */
static bool ctrl_started;

static void stat_reset(stat_t *s)
{
    *s = (stat_t){.min = UINT32_MAX};
}

static void stat_add(stat_t *s, uint32_t v)
{
    s->n++;
    s->sum += v;
    if (v < s->min) {
        s->min = v;
    }
    if (v > s->max) {
        s->max = v;
    }
}

static inline uint32_t now(void)
{
    return STM32_TIM5->CNT;
}

/* ---- the measured entries (linked with --wrap) -------------------------- */

/* Each scenario runs twice from the same initial state with the same
 * inputs (it is deterministic): pass 1 times the application step and the
 * interrupt, pass 2 the controller step, so no timing code runs inside
 * what is being timed (the pass-through wrapper costs one branch). */
static bool measure_ctrl;
static uint32_t app_last;

void __real_fja_app_step(fja_app_t *a, fja_hal_t *hal);
void __wrap_fja_app_step(fja_app_t *a, fja_hal_t *hal);
void __wrap_fja_app_step(fja_app_t *a, fja_hal_t *hal)
{
    const uint32_t t0 = now();
    __real_fja_app_step(a, hal);
    app_last = now() - t0 - overhead;
}

void __real_fja_ctrl_step(fja_ctrl_t *c, const fja_ctrl_in_t *in, fja_ctrl_out_t *out);
void __wrap_fja_ctrl_step(fja_ctrl_t *c, const fja_ctrl_in_t *in, fja_ctrl_out_t *out);
void __wrap_fja_ctrl_step(fja_ctrl_t *c, const fja_ctrl_in_t *in, fja_ctrl_out_t *out)
{
    if (!measure_ctrl) {
        __real_fja_ctrl_step(c, in, out);
        return;
    }
    const uint32_t t0 = now();
    __real_fja_ctrl_step(c, in, out);
    const uint32_t n = now() - t0 - overhead;
    stat_add(&st_ctrl, n);
    if (ctrl_started) {
        stat_add(&st_ctrl_run, n);
    } else {
        ctrl_first = n;
        ctrl_started = true;
    }
}

/* ---- output ------------------------------------------------------------ */

static void put_u(uint64_t v)
{
    char b[24];
    int i = 0;
    do {
        b[i++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u);
    while (i > 0) {
        fja_board_usart_put((uint8_t)b[--i]);
    }
}

static void put_kv(const char *k, uint64_t v)
{
    fja_board_usart_write(" ");
    fja_board_usart_write(k);
    fja_board_usart_write("=");
    put_u(v);
}

static void put_stat(const char *name, const stat_t *s)
{
    fja_board_usart_write(" ");
    fja_board_usart_write(name);
    fja_board_usart_write("=");
    put_u(s->min);
    fja_board_usart_write("/");
    put_u(s->n ? (s->sum + s->n / 2u) / s->n : 0u);
    fja_board_usart_write("/");
    put_u(s->max);
}

static void semihost_exit(uint32_t ok) __attribute__((noreturn));
static void semihost_exit(uint32_t ok)
{
    /* SYS_EXIT (0x18) with ADP_Stopped_ApplicationExit (0x20026) */
    uint32_t reason = 0x20024u; /* ADP_Stopped_InternalError */
    if (ok != 0u) {
        reason = 0x20026u;
    }
    register uint32_t r0 __asm__("r0") = 0x18u;
    register uint32_t r1 __asm__("r1") = reason;
    __asm__ volatile("bkpt #0xAB" : : "r"(r0), "r"(r1) : "memory");
    for (;;) {
    }
}

/* ---- scenarios ----------------------------------------------------------- */

typedef enum { SC_ZERO, SC_TORQUE, SC_PRBS, SC_CHIRP, SC_BURST, SC_COUNT } scenario_t;
static const char *const sc_name[SC_COUNT] = {"zero_torque", "torque", "ident_prbs",
                                              "ident_chirp", "burst"};

static void command(fja_pil_down_t *d, const fja_cmd_t *c)
{
    if (d->n_can < FJA_PIL_MAX_CAN &&
        fja_can_encode_cmd(app_cfg.can_node_id, c, &d->can[d->n_can]) == 0) {
        d->n_can++;
    }
}

static void restart(void)
{
    (void)fja_app_init(&app, &app_cfg);
    fja_hal_pil_init(&pil, 1000u);
    fja_hal_t hw;
    fja_hal_pil_bind(&pil, &hw);
    fja_board_bind_tick(&board, &app, &hw, false);
}

/* A sine from a table-free recurrence (no libm in the generator). */
typedef struct {
    float c, s, k;
} osc_t;

static void osc_init(osc_t *o, float w_rad_per_tick)
{
    o->c = 1.0f;
    o->s = 0.0f;
    o->k = w_rad_per_tick;
}

static float osc_next(osc_t *o)
{
    o->c -= o->k * o->s;
    o->s += o->k * o->c;
    return o->s;
}

static void run(scenario_t sc, bool ctrl_pass)
{
    restart();
    measure_ctrl = ctrl_pass;
    ctrl_started = false;
    const float two_pi = 6.2831853f;
    osc_t osc;
    osc_init(&osc, two_pi * (sc == SC_TORQUE ? 5.0f : 1.0f) / 1000.0f);
    uint16_t seq = 0u;
    for (uint32_t t = 0u; t < FJA_COST_TICKS + 1u; t++) {
        fja_pil_down_t d = {.flags = FJA_PIL_DOWN_MOTOR_VALID | FJA_PIL_DOWN_JOINT_VALID};
        const float x = osc_next(&osc);
        float joint_rad = 0.0f, motor_rad = 0.0f;
        if (t == 0u) {
            command(&d, &(fja_cmd_t){.kind = FJA_CMD_SET_STRUCTURE, .structure = FJA_STRUCT_FULL});
            if (sc == SC_PRBS || sc == SC_CHIRP) {
                command(&d, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT});
                command(&d, &(fja_cmd_t){.kind = FJA_CMD_START_IDENT,
                                         .ident_kind = sc == SC_PRBS ? FJA_IDENT_PRBS
                                                                     : FJA_IDENT_CHIRP,
                                         .ident_amplitude_a = 1.0f,
                                         .ident_duration_s = 10.0f});
            } else {
                command(&d, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE,
                                         .mode = sc == SC_TORQUE ? FJA_MODE_TORQUE
                                                                 : FJA_MODE_ZERO_TORQUE});
            }
        } else if (sc == SC_TORQUE) {
            command(&d, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = x});
            motor_rad = x / app_cfg.ctrl.design.stiffness_nm_rad;
        } else {
            command(&d, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 0.0f});
        }
        if (sc == SC_ZERO || sc == SC_BURST) {
            joint_rad = 0.5f * x;
            motor_rad = joint_rad;
        }
        if (sc == SC_BURST && t > 0u) {
            command(&d, &(fja_cmd_t){.kind = FJA_CMD_STOP_IDENT});
            fja_hal_can_frame_t other = d.can[0];
            other.id = (other.id & ~0x3Fu) | ((app_cfg.can_node_id + 1u) & 0x3Fu);
            d.can[d.n_can++] = other;
            fja_hal_can_frame_t bad = d.can[0];
            bad.dlc = 3u; /* SET_TORQUE has 4: rejected, ERROR frame */
            d.can[d.n_can++] = bad;
        }
        const float mc = motor_rad * (app_cfg.motor_enc.counts_per_rev / two_pi);
        const float jc = joint_rad * (app_cfg.joint_enc.counts_per_rev / two_pi);
        d.motor_raw = (uint32_t)(int32_t)mc;
        d.joint_raw = (uint32_t)((int32_t)jc & 0x3FFF);
        d.motor_seq = seq;
        d.joint_seq = seq;
        seq++;
        fja_hal_pil_load(&pil, &d);
        fja_board_irq_pend(STM32_IRQ_TIM4);
        if (t > 0u && !ctrl_pass) { /* tick 0 carries the set-up commands */
            stat_add(&st_app, app_last);
            stat_add(&st_tick, board.last_cycles - overhead);
        }
    }
    (void)sc_name;
}

static uint32_t calibrate_loop(void)
{
    /* 1000 iterations of "subs; bne": 2000 instructions (plus the set-up). */
    const uint32_t t0 = now();
    uint32_t n = 1000u;
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    return now() - t0;
}

static void cost_main(void) __attribute__((noreturn));
static void cost_main(void)
{
    fja_board_usart_write("fja_cost: begin\n");
    put_kv("overhead", overhead);
    put_kv("loop_2000_instr", calibrate_loop() - overhead);
    fja_board_usart_write("\n");

    fja_board_params_pil(&app_cfg, true); /* a test bench: identification may run */
    /* No plant answers the current here, so the DOB estimate drifts: its
     * plausibility bound is raised out of reach (the check still runs every
     * tick, at the same cost). */
    app_cfg.dob_max_nm = 1.0e6f;
    app_cfg.telemetry_div = 1u; /* a STATUS frame every tick */
    uint32_t t0 = now();
    const int rc = fja_app_init(&app, &app_cfg);
    const uint32_t init = now() - t0 - overhead;
    fja_board_usart_write("init:");
    put_kv("fja_app_init_instr", init);
    put_kv("rc", (uint32_t)(rc < 0 ? -rc : rc));
    fja_board_usart_write("\n");

    uint32_t all_max = 0u;
    for (int sc = 0; sc < SC_COUNT; sc++) {
        stat_reset(&st_app);
        stat_reset(&st_ctrl);
        stat_reset(&st_ctrl_run);
        stat_reset(&st_tick);
        run((scenario_t)sc, false);
        const uint32_t faults = fja_app_telemetry(&app)->ctrl.fault;
        const uint32_t cause = (uint32_t)fja_app_telemetry(&app)->fault_code;
        const uint32_t rx_ok = fja_app_telemetry(&app)->can_rx_ok;
        const uint32_t rx_rej = fja_app_telemetry(&app)->can_rx_rejected;
        const uint32_t tx = pil.tx_frames;
        run((scenario_t)sc, true);
        fja_board_usart_write("scenario ");
        fja_board_usart_write(sc_name[sc]);
        put_kv("ticks", st_app.n);
        put_stat("app_step", &st_app);
        put_stat("ctrl_step", &st_ctrl);
        put_stat("ctrl_after_first", &st_ctrl_run);
        put_kv("ctrl_first", ctrl_first);
        put_stat("tick_isr", &st_tick);
        put_kv("rx_ok", rx_ok);
        put_kv("rx_rejected", rx_rej);
        put_kv("tx_frames", tx);
        put_kv("fault", faults);
        put_kv("fault_code", cause);
        fja_board_usart_write("\n");
        if (st_tick.max > all_max) {
            all_max = st_tick.max;
        }
    }

    /* Deepest use of the main (handler) stack. */
    const uint32_t *base = _sstack;
    const uintptr_t words = ((uintptr_t)_estack - (uintptr_t)_sstack) / 4u;
    uintptr_t k = 0u;
    while (k < words && base[k] == PAINT) {
        k++;
    }
    register uint32_t msp;
    __asm__ volatile("mrs %0, msp" : "=r"(msp));
    fja_board_usart_write("stack:");
    put_kv("handler_msp_bytes", msp - (uint32_t)((uintptr_t)_sstack + 4u * k));
    put_kv("exception_frame_bytes", 26u * 4u);
    put_kv("stack_reserved_bytes", (uint32_t)((uintptr_t)_estack - (uintptr_t)_sstack));
    /* Deepest use of the thread stack: boot, fja_app_init (the design solve)
     * and this report. */
    uint32_t i = 0u;
    while (i < THREAD_STACK_WORDS && thread_stack[i] == PAINT) {
        i++;
    }
    put_kv("thread_max_bytes", 4u * (THREAD_STACK_WORDS - i));
    fja_board_usart_write("\nfja_cost: end\n");
    semihost_exit(1u);
}


int main(void)
{
    fja_board_pins_init();
    fja_board_cycles_init();
    fja_board_usart_init(FJA_BOARD_APB2_HZ, 115200u);
    fja_board_tick_timer_init(FJA_BOARD_TIM_APB1_HZ, 1000u);
    fja_board_irq_enable(STM32_IRQ_TIM4, 2u);
    const uint32_t a = now();
    const uint32_t b = now();
    overhead = b - a;

    /* Paint the main stack below the present frame, then leave it to the
     * handlers: the thread continues on thread_stack (CONTROL.SPSEL = 1). */
    register uint32_t msp;
    __asm__ volatile("mrs %0, msp" : "=r"(msp));
    uint32_t *q = _sstack;
    const uintptr_t paint_words = (msp - 64u - (uintptr_t)_sstack) / 4u;
    for (uintptr_t k = 0u; k < paint_words; k++) {
        q[k] = PAINT;
    }
    for (uint32_t i = 0u; i < THREAD_STACK_WORDS; i++) {
        thread_stack[i] = PAINT;
    }
    const uint32_t psp = (uint32_t)(uintptr_t)&thread_stack[THREAD_STACK_WORDS];
    __asm__ volatile("msr psp, %0\n\t"
                     "mov r0, #2\n\t"
                     "msr control, r0\n\t"
                     "isb\n\t"
                     "bl %1"
                     :
                     : "r"(psp), "i"(cost_main)
                     : "r0", "lr", "memory");
    for (;;) {
    }
}
