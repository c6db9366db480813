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
    exit 1
}
ok() { echo "ok: $*"; }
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
can_up() {
    for i in can0 can1; do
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
