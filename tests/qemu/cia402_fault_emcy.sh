# SPDX-License-Identifier: Apache-2.0
# A drive EMCY: the joint held at 1 N m (TORQUE), the drive faults with the
# over-current code 0x2310 at 3 s (--fault 0x2310@3: its fault path, EMCY
# with the error register 0x81); the node latches the named fault on the
# EMCY's arrival and sends target torque 0 in the next RPDO1 (at most 1
# SYNC after the EMCY), and the joint's first FAULT is cause 20 DRIVE_EMCY,
# value 0x2310 << 8 | 0x81.  (The over-current
# of the current-limit timer itself is unit-tested, unit.vd402 and
# unit.hal_cia402: held at 0x6073 the application's own supervision acts
# first.)
. "$1/tests/qemu/lib.sh"
cia402_rig --fault 0x2310@3
grep -q "drive 5 configured" node.log || { cat node.log; fail "not started"; }
cia402_torque 1.0
cia402_faults
wait_for node.log "drive 5 fault" 10 || { cat node.log; fail "no drive fault reported"; }
sleep 0.5
$FJA_CAN --iface can1 --timeout-ms 3000 status 1 >st.txt || fail "status"
cat st.txt
cia402_stop
cat node.log
grep -q "drive 5 fault: drive emergency 0x2310 (.*), error register 0x81" node.log ||
    fail "the fault is not the named EMCY 0x2310"
r=$(ticks_to_zero " can3 085#1023")
echo "$r"
echo "$r" | grep -q "nonzero_before 1" || fail "no nonzero torque before the EMCY"
t=$(echo "$r" | sed -n 's/ticks //p')
[ "$t" != none ] && [ "$t" -le 1 ] || fail "zero command $t SYNCs after the EMCY (at most 1)"
grep -q "faults none" st.txt && fail "the joint reports no fault"
cat faults.txt
ff=$(first_fault)
echo "$ff" | grep -q "FAULT code 20 (drive_emcy) at tick [0-9]*, value 2.29798e+06 (EMCY 0x2310, error register 0x81)" ||
    fail "the first FAULT is not DRIVE_EMCY 0x2310, register 0x81: '$ff'"
ok "EMCY 0x2310: zero command $t SYNC(s) after the EMCY; $(grep 'drive 5 fault' node.log); $ff"
