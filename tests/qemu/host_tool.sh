# fja_can against a running node: scan, status, torque, capture, and its
# error exits (no such interface 3, interface down 4, node silent 5,
# usage 2, ERROR frame answered 7).
. "$1/tests/qemu/lib.sh"
start_rig
expect() { # expect RC COMMAND...
    want=$1
    shift
    "$@" >out.txt 2>&1
    rc=$?
    cat out.txt
    [ "$rc" -eq "$want" ] || fail "'$*' exited $rc, expected $want"
}
expect 0 $FJA_CAN --iface can0 --timeout-ms 1000 scan
grep -q '^node 1: firmware 0.1.0, drive link 1' out.txt || fail "scan did not list node 1"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'mode DISABLED' out.txt || fail "status: not DISABLED at start"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 torque 1 2.5
grep -q 'mode TORQUE, faults none' out.txt || fail "torque not confirmed"
sleep 1 # past the 50 ms blend
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
# WARN: fja_node runs with its command watchdog explicitly off (STATUS says so)
grep -q 'mode TORQUE, faults none, status WARN, .*tau_des 2.50' out.txt || fail "tau_des not 2.5 N m"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1 --watch --count 3
[ "$(grep -c '^node 1:' out.txt)" -eq 3 ] || fail "status --watch --count 3"
expect 0 $FJA_CAN --iface can0 capture --duration-s 2 --out cap.csv 1
grep -q 'captured [1-9][0-9]* STATUS' out.txt || fail "capture saw no STATUS"
[ "$(grep -c ',STATUS,' cap.csv)" -ge 5 ] || fail "capture CSV has too few rows"
head -n 3 cap.csv
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 impedance 1 0.1 20 0.5
expect 2 $FJA_CAN --iface can0 torque 1 nan
expect 3 $FJA_CAN --iface can7 status 1
expect 5 $FJA_CAN --iface can0 --timeout-ms 300 status 9
# The drive gone: the node latches a sensor fault; a mode change is refused.
kill $vp
wait $vp
sleep 0.5
expect 7 $FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque
expect 0 $FJA_CAN --iface can0 stop
ip link set can0 down
expect 4 $FJA_CAN --iface can0 status 1
kill $np
wait $np
ok "fja_can scan/status/mode/torque/impedance/capture/stop and its error exits"
