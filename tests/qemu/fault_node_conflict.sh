# SPDX-License-Identifier: Apache-2.0
# A second node starts with joint id 1, already served: both see the other's
# STATUS frames (different content on their own identifier), report the
# conflict and latch NODE_CONFLICT on the joint.
. "$1/tests/qemu/lib.sh"
NODE_LOG=node_a.log start_rig
na=$np
sleep 0.5
grep -q "conflict" node_a.log && fail "a conflict before the second node started"
$NODE --iface can0 --joint 1 >node_b.log 2>&1 &
nb=$!
wait_for node_a.log "node id conflict" 5 || fail "the first node did not notice the conflict"
wait_for node_b.log "node id conflict" 5 || fail "the second node did not notice the conflict"
sleep 0.3
kill $nb
wait $nb
$FJA_CAN --iface can0 --timeout-ms 3000 status 1 >st.txt || fail "status"
cat st.txt
grep -q 'EXTERNAL' st.txt || fail "the joint does not report the conflict as a fault"
# Its own cause (NODE_CONFLICT, 14: index 0x100 + 14), not a failed current write.
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get fault_count.node_conflict
grep -Eq '^270 +fault_count\.node_conflict +[1-9][0-9]*$' out.txt ||
    fail "the conflict is not counted as NODE_CONFLICT"
kill $vp $na
wait $vp
wait $na
grep conflict node_a.log node_b.log vd.log
ok "node id conflict: both nodes reported it, the joint faulted"
