# SPDX-License-Identifier: Apache-2.0
# A TPDO of the wrong length (TPDO1 of 6 bytes from 3 s on): the reading of
# that tick is invalid and its command zero (0 SYNCs after the first short
# TPDO1); the joint's first FAULT is cause 23 DRIVE_PDO, value 0x612 (DLC 6,
# TPDO1, wrong length), and its readings' sensor faults follow.
. "$1/tests/qemu/lib.sh"
cia402_rig --cut-tpdo1 6@3
grep -q "drive 5 configured" node.log || { cat node.log; fail "not started"; }
cia402_torque 1.0
cia402_faults
sleep 3
$FJA_CAN --iface can1 --timeout-ms 3000 status 1 >st.txt || fail "status"
cat st.txt
cia402_stop
cat node.log
h="[0-9A-F]"
r=$(ticks_to_zero " can3 185#$h$h$h$h$h$h$h$h$h$h$h$h$")
echo "$r"
echo "$r" | grep -q "nonzero_before 1" || fail "no nonzero torque before the short TPDO1"
t=$(echo "$r" | sed -n 's/ticks //p')
[ "$t" != none ] && [ "$t" -le 0 ] || fail "zero command $t SYNCs after the short TPDO1 (0)"
grep -q "faults .*SENSOR" st.txt || fail "the joint reports no sensor fault"
grep -q "tpdo_bad [1-9]" node.log || fail "the node did not count the short TPDOs"
cat faults.txt
ff=$(first_fault)
echo "$ff" | grep -q "FAULT code 23 (drive_pdo) at tick [0-9]*, value 1554 (TPDO1 length 6)" ||
    fail "the first FAULT is not DRIVE_PDO, TPDO1 of 6 bytes: '$ff'"
ok "TPDO1 of 6 bytes: zero command $t SYNCs after it; $(grep -o 'faults [A-Z_ |]*' st.txt); $ff"
