# SPDX-License-Identifier: Apache-2.0
# The drive entering FAULT with no EMCY on the bus (--fault 0x5000@3:silent):
# the statusword TPDO2 shows fault reaction active, then fault; the node
# latches "drive state machine fault" on the tick it sees it and sends
# target torque 0 in the same tick's RPDO1 (0 SYNCs after that TPDO2); the
# joint's first FAULT is cause 22 DRIVE_STATE, value the statusword of its
# reading: one the drive sent, fault reaction active (0x021F) or, when the
# drive reached fault within the same cycle, fault (0x0208).
. "$1/tests/qemu/lib.sh"
cia402_rig --fault 0x5000@3:silent
grep -q "drive 5 configured" node.log || { cat node.log; fail "not started"; }
cia402_torque 1.0
cia402_faults
wait_for node.log "drive 5 fault" 10 || { cat node.log; fail "no drive fault reported"; }
sleep 0.3
cia402_stop
cat node.log
grep -q "drive 5 fault: drive state machine fault" node.log || fail "not the drive state fault"
! grep -q " can3 085#" dump.log || fail "an EMCY went out (the drive was to be silent)"
r=$(ticks_to_zero " can3 285#1F02$")
echo "$r"
echo "$r" | grep -q "nonzero_before 1" || fail "no nonzero torque before the fault"
t=$(echo "$r" | sed -n 's/ticks //p')
[ "$t" != none ] && [ "$t" -le 0 ] || fail "zero command $t SYNCs after the fault statusword (0)"
cat faults.txt
ff=$(first_fault)
sw=$(echo "$ff" | sed -n 's/.*FAULT code 22 (drive_state) at tick [0-9]*, value [0-9]* (statusword 0x\([0-9A-F]\{4\}\))$/\1/p')
[ -n "$sw" ] || fail "the first FAULT is not DRIVE_STATE with a statusword: '$ff'"
case $(((0x$sw) & 0x4F)) in
15 | 8) ;; # fault reaction active, fault
*) fail "statusword 0x$sw is neither fault reaction active nor fault" ;;
esac
lo=$(echo "$sw" | cut -c3-4)
hi=$(echo "$sw" | cut -c1-2)
grep -q " can3 285#$lo$hi$" dump.log || fail "the drive sent no statusword 0x$sw"
ok "drive FAULT: zero command $t SYNCs after the statusword of fault reaction; $ff"
