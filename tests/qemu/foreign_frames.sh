# SPDX-License-Identifier: Apache-2.0
# Another device's single frames on the joint's own identifiers are not a
# node id conflict; a second node with its id is.  Joint 1 in TORQUE at
# 0.5 N m; python-can (foreign_frames.py) puts a remote request and a data
# frame the joint never sent on each identifier the joint sends on (FAULT,
# ERROR, STATUS, IDENT_LOG, VERSION, PARAM_VALUE, STATE, its drive's CUR):
# the joint stays in TORQUE, sends no FAULT and no ERROR frame, counts no
# conflict and says none.  Then a second fja_node with joint id 1 starts:
# both report the conflict and the joint latches NODE_CONFLICT.
. "$1/tests/qemu/lib.sh"
PY=/usr/bin/python3
NODE_LOG=node_a.log start_rig
na=$np
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 torque 1 0.5
sleep 0.3
# Every frame on the bus while the foreign ones go out, for the record.
chrt -f 60 candump -L can1 >dump.log 2>&1 &
cdp=$!
$PY "$SRC/tests/qemu/foreign_frames.py" can0 1 >py.txt 2>&1
rc=$?
kill $cdp
wait $cdp 2>/dev/null
cat py.txt
grep -c . dump.log
[ "$rc" -eq 0 ] || fail "foreign_frames.py (exit $rc)"
grep -q "conflict" node_a.log && { cat node_a.log; fail "the node took single frames for a conflict"; }
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'mode TORQUE,' out.txt || fail "the joint left TORQUE"
grep -q 'faults none' out.txt || fail "the joint has a fault"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get fault_count.node_conflict
grep -Eq '^270 +fault_count\.node_conflict +0$' out.txt || fail "a conflict was counted"
ok "remote requests and single foreign frames on every own identifier: the joint ran on"
# A second node with the same id is still detected.
$NODE --iface can0 --joint 1 >node_b.log 2>&1 &
nb=$!
wait_for node_a.log "node id conflict" 5 || fail "the first node did not notice the second"
wait_for node_b.log "node id conflict" 5 || fail "the second node did not notice the first"
sleep 0.3
kill $nb
wait $nb
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'EXTERNAL' out.txt || fail "the joint does not report the conflict as a fault"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get fault_count.node_conflict
grep -Eq '^270 +fault_count\.node_conflict +[1-9][0-9]*$' out.txt ||
    fail "the conflict is not counted as NODE_CONFLICT"
grep conflict node_a.log node_b.log
hb_stop
kill $vp $na
wait $vp
wait $na
ok "a second node with joint id 1: both nodes reported it, the joint latched NODE_CONFLICT"
