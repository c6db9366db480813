# SPDX-License-Identifier: Apache-2.0
# The transport delay measured over the drive link.  fja_node on can0 with
# its design declaring D (a parameter file) and fja_vdrive on can1 in
# lock-step applying each CUR D ticks after its ENC, D = 0..3: no fault,
# and the delay the node measured from the ENC frames (APPLIED) is D.  Then
# the drive at 2 ticks in real time against a declared 1: DELAY_MISMATCH
# (26) with the measured 2, an active mode and CLEAR_FAULT refused, no
# current applied.
. "$1/tests/qemu/lib.sh"
can_up
# node_line: the node's last line for joint 1 (printed when it ends)
node_line() { grep '^node joint 1 ' "${NODE_LOG:-node.log}" | tail -n 1; }
for d in 0 1 2 3; do
    echo "ctrl.design.delay_ticks = $d" >params_d$d.txt
    NODE_LOG=node_d$d.log NODE_ARGS="--params params_d$d.txt" \
        start_node_drive --clock lockstep --delay-ticks $d --duration-s 0.3
    wait $vp || fail "vdrive, delay $d (exit $?)"
    kill $np
    wait $np
    line=$(NODE_LOG=node_d$d.log node_line)
    echo "$line"
    grep "drive started" node_d$d.log
    grep -q "delay $d, watchdog" node_d$d.log || fail "START did not declare $d"
    echo "$line" | grep -q " fault_code 0 " || fail "delay $d declared $d: a fault latched"
    echo "$line" | grep -q " delay_measured $d " || fail "delay $d: measured otherwise"
    echo "$line" | grep -q " steps 30[0-9] " || fail "delay $d: not 300 steps"
    ok "declared $d, drive $d: measured $d, no fault"
done
# The mismatch, in real time, the host on can0.
echo "ctrl.design.delay_ticks = 1" >params_1.txt
NODE_LOG=node_mis.log NODE_ARGS="--params params_1.txt" start_node_drive --delay-ticks 2
hb_start 1
sleep 1
expect 7 $FJA_CAN --iface can0 --timeout-ms 3000 clear 1
grep -q "cause 26: delay_mismatch" out.txt || fail "CLEAR_FAULT not refused for DELAY_MISMATCH"
expect 7 $FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque
hb_stop
kill $np
wait $np
kill $vp
wait $vp
line=$(NODE_LOG=node_mis.log node_line)
echo "$line"
tail -n 1 vd.log
echo "$line" | grep -q " fault_code 26 delay_measured 2 " ||
    fail "declared 1, drive 2: DELAY_MISMATCH with the measured 2 not latched first"
grep -q "applied_current_a 0 " vd.log || fail "the drive applied a current"
ok "declared 1, drive 2: DELAY_MISMATCH (26), measured 2, clear and mode refused"
