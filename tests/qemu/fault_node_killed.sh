# SPDX-License-Identifier: Apache-2.0
# The node killed mid-run: the drive's watchdog zeroes the current and
# latches its fault after watchdog_ticks ticks without a command.
. "$1/tests/qemu/lib.sh"
start_rig
$FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque || fail "fja_can mode"
$FJA_CAN --iface can0 --timeout-ms 3000 torque 1 2.0 || fail "fja_can torque"
sleep 1
grep -q "watchdog:" vd.log && fail "the drive's watchdog tripped while the node ran"
kill -9 $np
wait $np 2>/dev/null
wait_for vd.log "watchdog: no valid command" 5 || fail "the drive's watchdog did not trip"
sleep 0.3
kill $vp
wait $vp
cat vd.log
grep -q "watchdog 1 .*applied_current_a 0 " vd.log || fail "the drive's current is not zero"
ok "node killed: the drive's watchdog zeroed the current and latched"
