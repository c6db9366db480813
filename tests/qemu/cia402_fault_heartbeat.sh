# SPDX-License-Identifier: Apache-2.0
# The drive's heartbeat lost (it stops sending 0x705 after 3 s, its PDOs go
# on): heartbeat 10 ms, consumer time 30 ms; the node latches "drive
# heartbeat lost" at the first step more than 30 ms after it took the last
# heartbeat, and the next RPDO1 carries target torque 0.  Counted from the
# heartbeat frame on the wire: up to 1 tick until the node reads the drive
# bus (once per tick, after its SYNC), 31 steps, 1 tick to the next RPDO1:
# at most 32 SYNCs.  The joint's first FAULT is cause 21 DRIVE_HEARTBEAT,
# value -1 (no heartbeat).
. "$1/tests/qemu/lib.sh"
cia402_rig --mute-heartbeat 3
grep -q "drive 5 configured" node.log || { cat node.log; fail "not started"; }
cia402_torque 1.0
cia402_faults
wait_for node.log "drive 5 fault" 10 || { cat node.log; fail "no drive fault reported"; }
sleep 0.3
cia402_stop
cat node.log
grep -q "drive 5 fault: drive heartbeat lost" node.log || fail "not the heartbeat fault"
last=$(grep " can3 705#05$" dump.log | tail -n 1)
[ -n "$last" ] || fail "no heartbeat seen at all"
r=$(ticks_to_zero "$(echo "$last" | sed 's/[()]/./g')")
echo "$r"
echo "$r" | grep -q "nonzero_before 1" || fail "no nonzero torque before the heartbeat stopped"
t=$(echo "$r" | sed -n 's/ticks //p')
[ "$t" != none ] && [ "$t" -le 32 ] || fail "zero command $t SYNCs after the last heartbeat (at most 32)"
cat faults.txt
ff=$(first_fault)
echo "$ff" | grep -q "FAULT code 21 (drive_heartbeat) at tick [0-9]*, value -1 (no heartbeat)" ||
    fail "the first FAULT is not DRIVE_HEARTBEAT -1: '$ff'"
ok "heartbeat lost: zero command $t SYNCs after the last heartbeat (consumer 30 ms); $ff"
