# SPDX-License-Identifier: Apache-2.0
# Three joints in one fja_node (nodes 1, 2, 3), three virtual drives, one
# bus: each drive runs P1 in lock-step at the same time, each equal to the
# in-process run.
. "$1/tests/qemu/lib.sh"
can_up
: >shared.params
shared_design_params shared.params # P1 outside a class: the shared design
$NODE --iface can0 --joint 1 --joint 2 --joint 3 --telemetry-div 1 --params shared.params \
    >node.log 2>&1 &
np=$!
sleep 0.3
P="--set p1_discard_s=0.02 --set p1_average_s=0.03"
for n in 1 2 3; do
    $VDRIVE --iface can1 --node $n --clock lockstep --protocol p1 $P >bus_$n.txt &
    eval vp$n=$!
done
for n in 1 2 3; do
    eval wait \$vp$n || fail "vdrive node $n (exit $?)"
done
$VDRIVE --in-process --protocol p1 $P | grep '^p1' >b.txt
for n in 1 2 3; do
    grep '^p1' bus_$n.txt >a.txt
    diff a.txt b.txt || fail "joint $n differs from in process"
    ok "joint $n: P1 over the shared bus bit-identical to in process"
done
kill $np
wait $np
cat node.log | grep '^node'
for n in 1 2 3; do
    grep -q "node joint $n steps [1-9]" node.log || fail "joint $n was not stepped"
done
