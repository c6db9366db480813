// SPDX-License-Identifier: Apache-2.0
/*
 * vdrive_cia402.c - fja_vdrive --profile cia402 (vdrive_cia402.h).
 *
 * The CANopen side is the pure core of vd402.h; this file moves frames
 * between it and SocketCAN and couples it to host_sim's loop (sim_loop.h)
 * through the remote-firmware hook, so the plant, the encoder sampling and
 * the delay line are the simulator's own code.
 *
 * Clocks.  The plant ticks on SYNC (lock-step, the normal CST cycle): each
 * SYNC is one 1 ms tick of the simulated plant.  At a SYNC the drive latches
 * both encoders of the plant's present state into 0x6064 and 0x60E4:1,
 * actualises the RPDO received since the previous SYNC (so a target torque
 * acts one cycle after the TPDO it answers), sends the TPDOs, advances its
 * drive clock (quick-stop ramp, current-limit timer) by 1 ms, and the plant
 * integrates one tick with the torque applied.  Between SYNCs the plant
 * holds: simulated time does not advance, so a slow or paused master sees
 * the same run as a fast one.  The communication clock (heartbeat) runs on
 * wall time: a deadline every 1 ms of CLOCK_MONOTONIC, absolute; between
 * deadlines the socket is waited on (pselect, to the microsecond, never past
 * the next deadline), so a SYNC, an SDO or NMT request is answered as soon
 * as it arrives.  A deadline more than a period late restarts the phase (counted
 * as behind_ticks).
 *
 * Torque to current: 0x6071 per mille of the rated torque 0x6076 is the
 * same per mille of the rated current 0x6075; the plant gets
 * torque_permille / 1000 x 0x6075 and its own torque constant makes the
 * torque.  The power stage is enabled (the simulator's fault output off)
 * in operation enabled and quick stop active only.
 */
#define _POSIX_C_SOURCE 200809L

#include "vdrive_cia402.h"

#include <stdio.h>
#include <string.h>
#include <sys/select.h>
#include <time.h>

#include "can_util.h"
#include "fja_can_proto.h"
#include "fja_err.h"
#include "fja_hal_socketcan.h"
#include "sim_proto_util.h"
#include "vd402.h"
#include "vd402_od.h"
#include "fja_co_sdo.h"

typedef struct {
    const char *prog;
    fja_hal_sc_t sc;
    fja_hal_can_t port;
    vd402_t d;
    uint64_t next_us; /* the communication clock's next 1 ms deadline */
    uint64_t syncs, behind_ticks, send_errors, frames_rx;
    bool send_failing;
    vdrive_cia402_misbehave_t mis;
    bool fault_done;
    /* the protocols' host (vdrive_cia402_bus_remote) */
    bool host;
    fja_hal_sc_t cmd_sc;
    fja_hal_can_t cmd_port;
    uint8_t joint_node;
} co_drive_t;

static void send_out(co_drive_t *c, const vd402_out_t *o)
{
    const uint32_t n = c->d.cfg.node_id;
    const vdrive_cia402_misbehave_t *m = &c->mis;
    for (uint8_t i = 0; i < o->n; ++i) {
        fja_hal_can_frame_t f = {.id = o->frame[i].id,
                                 .extended = false,
                                 .rtr = o->frame[i].rtr,
                                 .dlc = o->frame[i].dlc};
        memcpy(f.data, o->frame[i].data, sizeof f.data);
        if (m->cut_tpdo1_dlc != 0u && f.id == 0x180u + n && c->syncs >= m->cut_tpdo1_at) {
            f.dlc = m->cut_tpdo1_dlc;
        }
        if ((m->fault_silent && c->fault_done && f.id == 0x080u + n) ||
            (m->mute_heartbeat_at != 0u && f.id == 0x700u + n &&
             c->syncs >= m->mute_heartbeat_at)) {
            continue;
        }
        const int rc = c->port.api->send(c->port.ctx, &f);
        if (rc != FJA_OK) {
            c->send_errors++;
            if (!c->send_failing) {
                fprintf(stderr, "%s: node %u: send failed: %s\n", c->prog,
                        (unsigned)c->d.cfg.node_id,
                        rc == FJA_ERR_HAL_FULL ? "transmit queue full" : c->sc.last_error);
            }
            c->send_failing = true;
        } else {
            c->send_failing = false;
        }
    }
}

/* One received frame to the core; true when it was a SYNC. */
static bool take(co_drive_t *c, const fja_hal_can_frame_t *hf)
{
    if (hf->extended) {
        return false; /* CANopen is 11-bit only */
    }
    fja_co_frame_t f = {.id = hf->id, .rtr = hf->rtr, .dlc = hf->dlc > 8u ? 8u : hf->dlc};
    memcpy(f.data, hf->data, sizeof f.data);
    vd402_out_t o;
    c->frames_rx++;
    /* an SDO download (expedited or initiate segmented) to the refused object */
    if (c->mis.refuse_index != 0u && f.id == FJA_CO_SDO_TX_BASE + c->d.cfg.node_id && f.dlc == 8u &&
        (f.data[0] & 0xE0u) == 0x20u && fja_co_get_u16(&f.data[1]) == c->mis.refuse_index) {
        o.n = 1u;
        o.dropped = 0u;
        fja_co_frame_clear(&o.frame[0], FJA_CO_SDO_RX_BASE + c->d.cfg.node_id, 8u);
        o.frame[0].data[0] = 0x80u;
        memcpy(&o.frame[0].data[1], &f.data[1], 3u);
        fja_co_put_u32(&o.frame[0].data[4], FJA_CO_SDO_ABORT_VALUE_RANGE);
        send_out(c, &o);
        return false;
    }
    const uint32_t ev = vd402_on_frame(&c->d, &f, &o);
    send_out(c, &o);
    return (ev & VD402_EV_SYNC) != 0u;
}

static void sleep_until_us(uint64_t t_us)
{
    const struct timespec ts = {.tv_sec = (time_t)(t_us / 1000000u),
                                .tv_nsec = (long)(t_us % 1000000u) * 1000L};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) != 0 && !cu_stopping()) {
    }
}

/* Serve the bus until a SYNC arrives (true) or a signal stops the run (false). */
static bool wait_sync(co_drive_t *c)
{
    fja_hal_can_frame_t f;
    while (!cu_stopping()) {
        uint64_t now = fja_hal_sc_now_us();
        if (now >= c->next_us) {
            vd402_out_t o;
            vd402_step_comm(&c->d, 1u, &o);
            send_out(c, &o);
            c->next_us += 1000u;
            if (now > c->next_us + 1000u) {
                c->behind_ticks++;
                c->next_us = now + 1000u;
            }
            continue;
        }
        /* Wait for a frame, to the microsecond, never past the comm clock's
         * absolute deadline: a SYNC is answered as soon as it arrives. */
        const uint64_t left_us = c->next_us - now;
        const int fd = fja_hal_sc_fd(&c->sc);
        fd_set rd;
        FD_ZERO(&rd);
        FD_SET(fd, &rd);
        const struct timespec ts = {.tv_sec = (time_t)(left_us / 1000000u),
                                    .tv_nsec = (long)(left_us % 1000000u) * 1000L};
        if (pselect(fd + 1, &rd, NULL, NULL, &ts, NULL) <= 0) {
            continue; /* the deadline (or a signal): the loop's head decides */
        }
        const int rc = cu_wait(&c->sc, &f, 0);
        if (rc == 1 && take(c, &f)) {
            return true;
        }
        if (rc < 0) {
            /* the interface went down: the master's heartbeat consumer will notice */
            sleep_until_us(fja_hal_sc_now_us() + 200u);
        }
    }
    return false;
}

static int co_send_cmd(co_drive_t *c, const fja_cmd_t *cmd)
{
    fja_hal_can_frame_t f;
    int rc = fja_can_encode_cmd(c->joint_node, cmd, &f);
    if (rc == FJA_OK) {
        rc = c->cmd_port.api->send(c->cmd_port.ctx, &f);
        for (int tries = 0; rc == FJA_ERR_HAL_FULL && tries < 1000; ++tries) {
            sleep_until_us(fja_hal_sc_now_us() + 100u); /* lock-step: wait the queue out */
            rc = c->cmd_port.api->send(c->cmd_port.ctx, &f);
        }
    }
    if (rc != FJA_OK) {
        c->send_errors++;
    }
    return rc;
}

static int co_start(void *ctx)
{
    co_drive_t *c = ctx;
    if (!c->host) {
        return 0; /* the boot-up frame is the drive's own, sent once at start */
    }
    /* A fresh drive for each run of a protocol: its boot-up frame makes the
     * lock-step master start its joint afresh and configure the drive; the
     * run begins once the master has started it (NMT operational). */
    const vd402_cfg_t cfg = c->d.cfg;
    if (vd402_init(&c->d, &cfg) != 0) {
        return FJA_ERR_HAL_ARG;
    }
    vd402_out_t o;
    vd402_boot(&c->d, &o);
    send_out(c, &o);
    const uint64_t end = fja_hal_sc_now_us() + 20000000u;
    fja_hal_can_frame_t f;
    while (c->d.nmt != VD402_NMT_OPERATIONAL) {
        if (cu_stopping() || fja_hal_sc_now_us() >= end) {
            fprintf(stderr, "%s: node %u: no master started the drive within 20 s\n", c->prog,
                    (unsigned)c->d.cfg.node_id);
            return FJA_ERR_STATE;
        }
        if (cu_wait(&c->sc, &f, 10) == 1) {
            (void)take(c, &f); /* a SYNC of the master's last run: not this run's */
        }
    }
    return 0;
}

static int co_command(void *ctx, const fja_cmd_t *cmd)
{
    co_drive_t *c = ctx;
    if (!c->host) {
        return 0; /* no firmware in this process: the master commands over CANopen */
    }
    return co_send_cmd(c, cmd);
}

static int co_tick(void *ctx, const fja_hal_encoder_t *motor, const fja_hal_encoder_t *joint,
                   sim_remote_answer_t *ans)
{
    co_drive_t *c = ctx;
    *ans = (sim_remote_answer_t){.current_a = 0.0f, .enable = false};
    if (c->host) {
        /* the host's HEARTBEAT of every tick, sent before this tick's TPDOs */
        (void)co_send_cmd(c, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT});
    }
    if (!wait_sync(c)) {
        return 0;
    }
    c->syncs++;
    if (c->mis.fault_code != 0u && !c->fault_done && c->syncs >= c->mis.fault_at) {
        /* as a write of 0x2001 would: the drive faults with that EMCY code */
        const vd402_entry_t *e = vd402_od_find(0x2001u, 0u, NULL);
        uint8_t b[2];
        fja_co_put_u16(b, c->mis.fault_code);
        vd402_out_t o;
        o.n = 0u;
        o.dropped = 0u;
        c->fault_done = true;
        if (e != NULL) {
            (void)vd402_od_write(&c->d, e, b, 2u, false, &o);
        }
        send_out(c, &o);
    }
    vd402_out_t tpdo, other;
    vdrive_cia402_on_sync(&c->d, motor, joint, &tpdo, &other, ans);
    send_out(c, &tpdo);
    send_out(c, &other);
    return 0;
}

/* The acceptance filter of a drive on a shared bus: the 11-bit identifiers
 * of node id 0 (NMT 0x000, SYNC 0x080 and any SYNC COB-ID 0x1005 may give
 * with node bits 0) and of this node (its RPDO, SDO requests). */
static int accept_own(fja_hal_sc_t *sc, uint8_t node_id, const char *prog)
{
    const fja_hal_sc_filter_t f[] = {{.id = 0x000u, .mask = 0x07Fu},
                                     {.id = node_id, .mask = 0x07Fu}};
    if (fja_hal_sc_set_filters(sc, f, 2u) != FJA_OK) {
        fprintf(stderr, "%s: acceptance filter: %s\n", prog, sc->last_error);
        fja_hal_sc_close(sc);
        return -1;
    }
    return 0;
}

void vdrive_cia402_on_sync(vd402_t *d, const fja_hal_encoder_t *motor,
                           const fja_hal_encoder_t *joint, vd402_out_t *tpdo, vd402_out_t *other,
                           sim_remote_answer_t *ans)
{
    vd402_sync(d, (int32_t)motor->raw, (int32_t)joint->raw, tpdo);
    vd402_step_drive(d, 1u, other);
    const int32_t permille = vd402_torque_permille(d);
    *ans = (sim_remote_answer_t){
        .current_a = (float)permille * (float)d->rated_current_ma * 1.0e-6f,
        .enable = d->state == VD402_OPERATION_ENABLED || d->state == VD402_QUICK_STOP_ACTIVE};
}

int vdrive_cia402_run(const char *prog, const char *iface, uint8_t node_id, sim_params_t *prm,
                      const sim_human_t *human, uint64_t n_syncs,
                      const vdrive_cia402_misbehave_t *mis)
{
    static co_drive_t c;
    c.prog = prog;
    if (mis != NULL) {
        c.mis = *mis;
    }
    vd402_cfg_t cfg;
    vd402_cfg_default(&cfg, node_id);
    if (c.mis.product_code != 0u) {
        cfg.product_code = c.mis.product_code;
    }
    if (c.mis.max_current_permille != 0u) {
        cfg.max_current_permille = c.mis.max_current_permille;
    }
    if (vd402_init(&c.d, &cfg) != 0) {
        fprintf(stderr, "%s: the drive refused its configuration (node %u)\n", prog,
                (unsigned)node_id);
        return CU_EXIT_USAGE;
    }
    const int rc = cu_open(&c.sc, iface, prog);
    if (rc != 0) {
        return rc;
    }
    if (accept_own(&c.sc, node_id, prog) != 0) {
        return CU_EXIT_FAIL;
    }
    c.port = fja_hal_sc_port(&c.sc);
    sim_remote_t remote = {.start = co_start, .command = co_command, .tick = co_tick, .ctx = &c};
    prm->remote = &remote;
    static sim_loop_t loop;
    if (sim_loop_init(&loop, prm, human) != FJA_OK) {
        fprintf(stderr, "%s: cannot start the plant simulator\n", prog);
        fja_hal_sc_close(&c.sc);
        return CU_EXIT_FAIL;
    }
    sim_start_steady_motion(&loop, SIM_CONTROL_FULL, sim_plant_source_theta_rad(human, 0.0),
                            sim_plant_source_omega_rad_s(human, 0.0));
    vd402_out_t o;
    vd402_boot(&c.d, &o);
    send_out(&c, &o);
    printf("%s: CiA 402 drive, node %u on %s: boot-up sent; the plant ticks on SYNC (0x%03X)\n",
           prog, (unsigned)node_id, iface, (unsigned)(c.d.sync_cob_id & 0x7FFu));
    fflush(stdout);
    c.next_us = fja_hal_sc_now_us() + 1000u;
    sim_sample_t s = {0};
    while (!cu_stopping() && (n_syncs == 0u || c.syncs < n_syncs)) {
        sim_loop_tick(&loop, &s);
    }
    printf("vdrive cia402 node %u syncs %llu rpdo %u rpdo_bad %u tpdo %u behind_ticks %llu "
           "send_errors %llu nmt 0x%02X state \"%s\" statusword 0x%04X torque_permille %d "
           "tau_a_nm %.6g\n",
           (unsigned)node_id, (unsigned long long)c.syncs, (unsigned)c.d.rpdo_rx,
           (unsigned)c.d.rpdo_bad, (unsigned)c.d.tpdo_tx, (unsigned long long)c.behind_ticks,
           (unsigned long long)c.send_errors, (unsigned)c.d.nmt, vd402_state_name(c.d.state),
           (unsigned)c.d.statusword, (int)vd402_torque_permille(&c.d), s.tau_a_nm);
    fja_hal_sc_close(&c.sc);
    return CU_EXIT_OK;
}

int vdrive_cia402_bus_remote(const char *prog, const char *iface, const char *cmd_iface,
                             uint8_t node_id, uint8_t joint_node, sim_remote_t *remote)
{
    static co_drive_t c;
    c.prog = prog;
    vd402_cfg_t cfg;
    vd402_cfg_default(&cfg, node_id);
    if (vd402_init(&c.d, &cfg) != 0) {
        fprintf(stderr, "%s: the drive refused its configuration (node %u)\n", prog,
                (unsigned)node_id);
        return CU_EXIT_USAGE;
    }
    int rc = cu_open(&c.sc, iface, prog);
    if (rc != 0) {
        return rc;
    }
    c.port = fja_hal_sc_port(&c.sc);
    rc = cu_open(&c.cmd_sc, cmd_iface, prog);
    if (rc != 0) {
        return rc;
    }
    c.cmd_port = fja_hal_sc_port(&c.cmd_sc);
    c.host = true;
    c.joint_node = joint_node;
    c.next_us = fja_hal_sc_now_us() + 1000u;
    *remote = (sim_remote_t){.start = co_start, .command = co_command, .tick = co_tick, .ctx = &c};
    return 0;
}
