# SPDX-License-Identifier: Apache-2.0
# P3, grounded joint, four frequencies (2, 4, 8, 16 Hz), through fja_node +
# fja_vdrive in lock-step, against the same run in process.
. "$1/tests/qemu/lib.sh"
can_up
$NODE --iface can0 --telemetry-div 1 >node.log 2>&1 &
np=$!
sleep 0.3
P="--set p3_f_min_hz=2 --set p3_f_max_hz=16 --set p3_points_per_octave=1 --set p3_settle_s=0.05"
P="$P --set p3_min_periods=1 --set p3_min_window_s=0.1"
$VDRIVE --iface can1 --clock lockstep --protocol p3 $P >bus.txt || fail "vdrive over CAN (exit $?)"
$VDRIVE --in-process --protocol p3 $P >inproc.txt || fail "vdrive in process"
grep '^p3' bus.txt >a.txt
grep '^p3' inproc.txt >b.txt
cat a.txt
[ "$(grep -c ' gain_db ' a.txt)" -ge 3 ] || fail "fewer than three P3 frequencies"
diff a.txt b.txt || fail "P3 over CAN differs from in process"
ok "P3 grounded: bit-identical over CAN ($(grep -c ' gain_db ' a.txt) frequencies)"
kill $np
wait $np
