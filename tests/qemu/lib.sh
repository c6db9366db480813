# SPDX-License-Identifier: Apache-2.0
# tests/qemu/lib.sh - sourced by every qemu scenario, in the guest.
# $1 = source dir, $2 = build dir (both on the host root, read-only).
SRC=$1
BLD=$2
NODE=$BLD/tools/node/fja_node
VDRIVE_BIN=$BLD/tools/vdrive/fja_vdrive
# The drive at a real-time priority below the node's, as a drive would be.
VDRIVE="chrt -f 70 $VDRIVE_BIN"
FJA_CAN=$BLD/tools/can/fja_can
# The virtual drive's real-time clock, declared in its START: 1 ms.  The
# guest runs with QEMU's -icount (tools/qemu/run_in_qemu.sh), so its clock
# is the instruction count's and a busy host does not stall it.
TICK_US=${TICK_US:-1000}
fail() {
    echo "FAIL: $*"
    # What latched, for the log: node 1's non-zero fault counters, while
    # its node still answers (a scenario may have stopped it on purpose).
    if [ -n "${np:-}" ] && kill -0 "$np" 2>/dev/null; then
        $FJA_CAN --iface can0 --timeout-ms 500 params 1 dump 2>&1 |
            awk '$2 ~ /^fault_count\./ && $3 != "0"'
    fi
    exit 1
}
ok() { echo "ok: $*"; }
# shared_design_params FILE: append to the node's parameter file FILE the
# joint-angle path of the shared design (fja_ctrl_cfg_default), which the
# simulator's runs outside a joint class use, so that the node (booting on
# its defaults, the grounded class's design) runs what `fja_vdrive
# --in-process --protocol p1` runs.  Should fja_ctrl_cfg_default change,
# the bit-for-bit comparison fails, not passes.
shared_design_params() {
    cat >>"$1" <<'PARAMS'
ctrl.design.ph_order = 3
ctrl.design.ph_taps = 7
ctrl.design.ph_hz = 54
ctrl.design.ph_zeta = 1
ctrl.design.ph_extra_poles = 1
ctrl.design.ph_extra_hz = 150
PARAMS
}
# expect RC COMMAND...: run COMMAND, its output (stdout and stderr) in
# out.txt and printed; fail unless it exits RC.
expect() {
    want=$1
    shift
    "$@" >out.txt 2>&1
    rc=$?
    cat out.txt
    [ "$rc" -eq "$want" ] || fail "'$*' exited $rc, expected $want"
}
# can_up: can0, can1 (and can2, can3 where the guest has the second bus,
# FJA_QEMU_BUSES=2) at 1 Mbit/s and up.
can_up() {
    ifs="can0 can1"
    [ -e /sys/class/net/can2 ] && ifs="$ifs can2 can3"
    for i in $ifs; do
        ip link set "$i" type can bitrate 1000000 || fail "ip link set $i type can bitrate 1000000"
        # The default queue of 10 frames overflows when three joints answer at once.
        ip link set "$i" txqueuelen 100 || fail "ip link set $i txqueuelen 100"
        ip link set "$i" up || fail "ip link set $i up"
    done
    ip -details link show can0 | grep "bitrate 1000000" >/dev/null || fail "can0 has not the bit rate set"
}
# wait_for FILE PATTERN SECONDS
wait_for() {
    n=0
    while ! grep -q "$2" "$1" 2>/dev/null; do
        n=$((n + 1))
        [ "$n" -gt $(($3 * 10)) ] && return 1
        sleep 0.1
    done
    return 0
}
# hb_start [NODE]: the host's HEARTBEAT to NODE (default 1) every 20 ms in
# the background (pid $hbp, output hb.log): fja_node's command watchdog is on
# (100 ticks), so a mode set with fja_can holds only while this runs.
hb_start() {
    $FJA_CAN --iface can0 heartbeat "${1:-1}" >hb.log 2>&1 &
    hbp=$!
}
hb_stop() {
    kill "$hbp" 2>/dev/null
    wait "$hbp" 2>/dev/null
    hbp=
}
# start_rig [VDRIVE OPTIONS...]: both interfaces up, fja_node on can0 with
# $NODE_ARGS (its output in $NODE_LOG, default node.log; pid $np), the
# virtual drive in real time on can1 (vd.log; pid $vp), wait for the drive's
# START, and the host's heartbeat to node 1 (hb_start).
start_rig() {
    can_up
    start_node_drive "$@"
    hb_start 1
}
# start_node_drive [VDRIVE OPTIONS...]: start_rig without can_up and the
# heartbeat (a restart: stop_node_drive, then this, with another NODE_LOG).
start_node_drive() {
    log=${NODE_LOG:-node.log}
    # shellcheck disable=SC2086
    $NODE --iface can0 ${NODE_ARGS:-} >"$log" 2>&1 &
    np=$!
    # The drive's START goes out once: the node must be listening first.
    wait_for "$log" "joint(s):" 10 || fail "the node did not start"
    $VDRIVE --iface can1 --tick-us $TICK_US --watchdog-ticks ${WATCHDOG_TICKS:-3} "$@" >vd.log 2>&1 &
    vp=$!
    wait_for "$log" "drive started" 10 || fail "the node never saw the drive's START"
}
stop_node_drive() {
    kill $vp $np
    wait $vp
    wait $np
}
# three_joints_start STATE_DIV [LOG]: fja_node on can0 with joints 1, 2, 3
# and STATE every STATE_DIV ticks (its output in LOG, default node.log; pid
# $np), three virtual drives in real time on can1 with a wearer moving each
# joint (vd_N.log; pids $vp1 $vp2 $vp3); returns once the node has seen each
# drive's START.  three_joints_stop ends the four.
three_joints_start() {
    log=${2:-node.log}
    $NODE --iface can0 --joint 1 --joint 2 --joint 3 --state-div "$1" >"$log" 2>&1 &
    np=$!
    # The drives' START goes out once: the node must be listening first.
    wait_for "$log" "joint(s):" 10 || fail "the node did not start"
    for n in 1 2 3; do
        $VDRIVE --iface can1 --node $n --tick-us $TICK_US --watchdog-ticks 3 \
            --human position:0.3:0.$((n + 2)) >vd_$n.log 2>&1 &
        eval vp$n=$!
    done
    for n in 1 2 3; do
        wait_for "$log" "joint $n: drive started" 10 ||
            fail "joint $n: the node never saw its drive's START"
    done
}
three_joints_stop() {
    kill $vp1 $vp2 $vp3 $np
    wait $vp1 $vp2 $vp3 $np
}
# --- CiA 402 (FJA_QEMU_BUSES=2: the drive bus can2 - can3 beside can0 - can1) ---
# cia402_rig [VDRIVE OPTIONS...]: every interface up; drive5.cfg from
# docs/cia402.eds (eds2cfg.py); candump of can3 into dump.log ($cdp); the
# virtual CiA 402 drive, node 5, on can3 with the options (vd.log, $vp);
# fja_node, joint 1 on can0, its drive cia402:can2:5 configured from
# drive5.cfg, with $NODE_ARGS (node.log, $np), its TPDO1 window 900 us (in
# the guest the drive answers a SYNC in 400 to 650 us of emulated time, at
# the default 500 us); returns once the node has
# either started the drive or ended (the caller checks which).
cia402_rig() {
    ip link show can0 | grep -q "state UP\|,UP" || can_up
    [ -e /sys/class/net/can3 ] || fail "no second bus: run with FJA_QEMU_BUSES=2"
    python3 "$SRC/tools/canopen/eds2cfg.py" "$SRC/docs/cia402.eds" --node 5 --motor-cpr 4096 \
        --joint-cpr 16384 --gear-ratio 100 --torque-constant 0.0603 --heartbeat-ms 10 \
        --consumer-ms 30 -o drive5.cfg || fail "eds2cfg.py"
    # above the normal tasks, below the drive and the node: no frame lost to a full socket
    chrt -f 60 candump -L can3 >dump.log 2>&1 &
    cdp=$!
    $VDRIVE --iface can3 --profile cia402 --node 5 --human grounded "$@" >vd.log 2>&1 &
    vp=$!
    wait_for vd.log "boot-up sent" 10 || fail "the drive did not start"
    # shellcheck disable=SC2086
    $NODE --iface can0 --joint 1 --drive cia402:can2:5 --drive-config drive5.cfg \
        --drive-window-us 900 ${NODE_ARGS:-} \
        >node.log 2>&1 &
    np=$!
    n=0
    while ! grep -q "drive 5 configured\|start-up failed" node.log 2>/dev/null; do
        n=$((n + 1))
        [ "$n" -gt 200 ] && { cat node.log; fail "the node neither started the drive nor failed"; }
        kill -0 $np 2>/dev/null || break
        sleep 0.1
    done
}
# cia402_clear: the host on can1 clears joint 1's faults: the sensor fault
# its application latched while the drive was being configured (no valid
# reading before the cyclic exchange), and the heartbeat in the background
# ($hbp) that keeps a mode alive.
cia402_clear() {
    $FJA_CAN --iface can1 heartbeat 1 >hb.log 2>&1 &
    hbp=$!
    n=0
    while :; do
        sleep 0.3 # the first cycles after NMT start: the drive is still enabling
        $FJA_CAN --iface can1 --timeout-ms 3000 clear 1 >clear.txt 2>&1 || fail "fja_can clear 1"
        grep -q "faults none" clear.txt && break
        n=$((n + 1))
        [ "$n" -lt 5 ] || { cat clear.txt; fail "joint 1's fault does not clear"; }
    done
}
# cia402_torque NM: cia402_clear, then joint 1 in TORQUE at NM N m.
cia402_torque() {
    cia402_clear
    $FJA_CAN --iface can1 --timeout-ms 3000 mode 1 torque || fail "fja_can mode 1 torque"
    $FJA_CAN --iface can1 --timeout-ms 3000 torque 1 "$1" || fail "fja_can torque 1 $1"
}
# cia402_faults: the host on can1 records joint 1's FAULT frames from now on
# (fja_can capture, its lines in faults.txt; pid $fcp; cia402_stop ends it):
# after cia402_torque, so that the start-up's sensor faults are cleared.
cia402_faults() {
    $FJA_CAN --iface can1 capture --duration-s 60 --out faults.csv 1 >faults.txt 2>&1 &
    fcp=$!
    sleep 0.2 # its socket bound before the event
}
# first_fault: the first FAULT line of faults.txt ("node 1: FAULT code N (name)
# at tick T, value V (decoded)"), empty when there is none.
first_fault() { grep -m 1 "FAULT code" faults.txt; }
# cia402_stop: end the node, the drive, the heartbeat, the FAULT capture and candump.
cia402_stop() {
    [ -n "${fcp:-}" ] && { kill "$fcp" 2>/dev/null; wait "$fcp" 2>/dev/null; fcp=; }
    [ -n "${hbp:-}" ] && hb_stop
    kill $np 2>/dev/null
    wait $np 2>/dev/null
    kill $vp 2>/dev/null
    wait $vp 2>/dev/null
    kill $cdp 2>/dev/null
    wait $cdp 2>/dev/null
}
# ticks_to_zero REGEX: in dump.log, the SYNCs from the first frame matching
# REGEX (a candump -L line, e.g. " can3 085#1023") to the first RPDO1 after
# it with target torque 0; prints "ticks N" ("ticks none" when there is
# none), and "nonzero_before 1" when a nonzero torque was commanded before
# the event (so that the zero is the reaction, not the idle command).
ticks_to_zero() {
    awk -v re="$1" '
        !seen && $0 ~ re { seen = 1; syncs = 0; next }
        !seen && / can3 205#/ { t = substr($3, 9, 4); if (t != "0000") nonzero = 1 }
        seen && / can3 080#$/ { syncs++ }
        seen && / can3 205#/ { t = substr($3, 9, 4); if (t == "0000") { print "ticks " syncs; done = 1; exit } }
        END { if (!done) print "ticks none"; print "nonzero_before " (nonzero ? 1 : 0) }
    ' dump.log
}
