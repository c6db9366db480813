# SPDX-License-Identifier: Apache-2.0
# fja_can against a running node: scan, status, torque, capture, and its
# error exits (no such interface 3, interface down 4, node silent 5,
# usage 2, ERROR frame answered 7); the parameter store (fja_node --flash):
# a first start on a blank file boots on defaults with the PARAMS fault,
# params set / save, node and drive restarted, the value loaded; the command
# watchdog on by default (no WARN; a torque command, then silence: WATCHDOG
# fault code 6 and its FAULT frame at the host over the bus).
. "$1/tests/qemu/lib.sh"
rm -f params.bin
NODE_ARGS="--flash $PWD/params.bin" start_rig
grep -q 'command watchdog 100 ticks' node.log || fail "the command watchdog is not on by default"
grep -q 'parameters: no valid record in .* (blank)' node.log || fail "no blank-store message"
expect 0 $FJA_CAN --iface can0 --timeout-ms 1000 scan
grep -q '^node 1: firmware 0.1.0, drive link 2' out.txt || fail "scan did not list node 1"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'mode DISABLED' out.txt || fail "status: not DISABLED at start"
grep -q 'FAULTED' out.txt || fail "a boot on defaults did not latch the PARAMS fault"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get boot
grep -Eq '^512 +boot +1$' out.txt || fail "the boot status is not 1 (blank)"
# Parameters: stage a lower current limit, save it, restart node and drive: it is there.
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 set ctrl.current_max_a 5.5
expect 0 $FJA_CAN --iface can0 --timeout-ms 5000 params 1 save
grep -q 'saved to flash' out.txt || fail "params save"
wait_for node.log "parameters stored as record 1" 5 || fail "the node did not store record 1"
od -A x -t x1 -j 2048 -N 16 params.bin | head -n 1 # joint 1, page A: the record's header
stop_node_drive
NODE_ARGS="--flash $PWD/params.bin" NODE_LOG=node2.log start_node_drive
cat node2.log
grep -q 'parameters: stored record 1' node2.log || fail "the restarted node did not load record 1"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get ctrl.current_max_a
grep -Eq ' 5.5$' out.txt || fail "ctrl.current_max_a is not 5.5 after the restart"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get boot
grep -Eq '^512 +boot +0$' out.txt || fail "the restarted node did not boot on the stored record"
ok "params set/save over the bus, node restarted: the stored value is loaded"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'mode DISABLED, faults none' out.txt || fail "status after the restart"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 torque 1 2.5
grep -q 'mode TORQUE, faults none' out.txt || fail "torque not confirmed"
sleep 1 # past the 50 ms blend; the heartbeat (lib.sh) holds the mode
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'mode TORQUE, faults none, .*tau_des 2.50' out.txt || fail "tau_des not 2.5 N m"
grep -q 'WARN' out.txt && fail "STATUS says WARN: the command watchdog must be on by default"
# A save only with the drive off: refused in TORQUE with an ERROR frame.
expect 7 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 save
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1 --watch --count 3
[ "$(grep -c '^node 1:' out.txt)" -eq 3 ] || fail "status --watch --count 3"
expect 0 $FJA_CAN --iface can0 capture --duration-s 2 --out cap.csv 1
grep -q 'captured [1-9][0-9]* STATUS' out.txt || fail "capture saw no STATUS"
[ "$(grep -c ',STATUS,' cap.csv)" -ge 5 ] || fail "capture CSV has too few rows"
head -n 3 cap.csv
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 impedance 1 0.1 20 0.5
expect 2 $FJA_CAN --iface can0 torque 1 nan
# Silence: a torque command, then the host stops sending.  Within the
# command timeout (100 ticks) the node latches WATCHDOG (code 6), zeroes the
# current and sends its FAULT frame.  It is captured on can1, the other
# controller: the frame crossed the (emulated SJA1000) bus, not only the
# node's local loopback on can0.
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque
$FJA_CAN --iface can1 capture --duration-s 2 --out fault.csv 1 >cap2.txt 2>&1 &
cpp=$!
sleep 0.3
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 torque 1 1.0
hb_stop
wait $cpp || fail "capture of the FAULT frame"
cat cap2.txt
grep -q 'FAULT code 6 (watchdog)' cap2.txt || fail "no FAULT frame with code 6 reached the host"
grep -q ',FAULT,,,6,' fault.csv || fail "the FAULT frame is not in the capture"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'status [A-Z_,]*FAULTED' out.txt || fail "the command timeout did not latch"
ok "command watchdog on by default: torque then silence latched fault 6, its FAULT frame at the host"
expect 3 $FJA_CAN --iface can7 status 1
expect 5 $FJA_CAN --iface can0 --timeout-ms 300 status 9
# The drive gone: the node latches a sensor fault; a mode change is refused.
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 clear 1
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
