# SPDX-License-Identifier: Apache-2.0
# NMT stop of the drive by another master on the drive bus (cansend 000#0205):
# the drive leaves operational while enabled, which is its fault (EMCY
# 0x8100), and stops its PDOs; the node latches the fault and sends target
# torque 0 in the next RPDO1 (at most 1 SYNC after the NMT stop).  The
# joint's first FAULT is a drive cause: its TPDO1 missing (23 DRIVE_PDO,
# 0x11) when the next reading comes before the EMCY, else the EMCY
# (20 DRIVE_EMCY, 0x81xx); the EMCY is among its FAULTs either way.
. "$1/tests/qemu/lib.sh"
cia402_rig
grep -q "drive 5 configured" node.log || { cat node.log; fail "not started"; }
cia402_torque 1.0
cia402_faults
sleep 2
cansend can2 000#0205 || fail "cansend"
wait_for node.log "drive 5 fault" 10 || { cat node.log; fail "no drive fault reported"; }
sleep 0.3
cia402_stop
cat node.log
grep -q "drive 5 fault: " node.log || fail "no drive fault"
r=$(ticks_to_zero " can3 000#0205$")
echo "$r"
echo "$r" | grep -q "nonzero_before 1" || fail "no nonzero torque before the NMT stop"
t=$(echo "$r" | sed -n 's/ticks //p')
[ "$t" != none ] && [ "$t" -le 1 ] || fail "zero command $t SYNCs after the NMT stop (at most 1)"
cat faults.txt
ff=$(first_fault)
echo "$ff" | grep -q "FAULT code 23 (drive_pdo) at tick [0-9]*, value 17 (TPDO1 missing)\|FAULT code 20 (drive_emcy) at tick [0-9]*, value .* (EMCY 0x81[0-9A-F][0-9A-F], " ||
    fail "the first FAULT is not the drive's missing TPDO1 or its EMCY 0x81xx: '$ff'"
grep -q "FAULT code 20 (drive_emcy) at tick [0-9]*, value .* (EMCY 0x81[0-9A-F][0-9A-F], " faults.txt ||
    fail "no DRIVE_EMCY 0x81xx among the FAULTs"
ok "NMT stop: zero command $t SYNC(s) after it; $(grep 'drive 5 fault' node.log); $ff"
