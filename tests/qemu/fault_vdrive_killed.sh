# SPDX-License-Identifier: Apache-2.0
# The virtual drive killed mid-run: the node declares the missing encoder
# frame within its deadline of 2 drive ticks and faults (zero current).
. "$1/tests/qemu/lib.sh"
start_rig
$FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque || fail "fja_can mode"
$FJA_CAN --iface can0 --timeout-ms 3000 torque 1 1.0 || fail "fja_can torque"
sleep 1
grep -q "no encoder frame" node.log && fail "the node faulted before the drive was killed"
kill -9 $vp
wait $vp 2>/dev/null
wait_for node.log "no encoder frame" 5 || fail "the node did not notice the missing drive"
cat node.log
us=$(sed -n 's/.*no encoder frame for \([0-9]*\) us.*/\1/p' node.log | head -n 1)
echo "declared after $us us = $((us * 100 / TICK_US)) % of a tick (deadline 2 ticks of $TICK_US us)"
[ "$us" -lt $((3 * TICK_US)) ] || fail "declared after $us us: more than 3 ticks"
$FJA_CAN --iface can0 --timeout-ms 3000 status 1 >st.txt || fail "status after the fault"
cat st.txt
grep -q 'faults SENSOR' st.txt || fail "the joint does not report its sensor fault"
kill $np
wait $np
ok "drive killed: node faulted after $us us (2 ticks = $((2 * TICK_US)) us)"
