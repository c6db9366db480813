# SPDX-License-Identifier: Apache-2.0
# P1 (full row, ten velocities) through fja_node on can0 + fja_vdrive on
# can1 in lock-step, against the same run in process; delays 0 and 1, each
# declared by the design (the node's parameter file, the in-process
# firmware's ctrl.design.delay_ticks) and applied by the drive.  P1 runs
# outside a joint class, on the shared design: the node's file gives it.
. "$1/tests/qemu/lib.sh"
can_up
P="--set p1_discard_s=0.05 --set p1_average_s=0.05"
for d in 0 1; do
    echo "ctrl.design.delay_ticks = $d" >params_d$d.txt
    shared_design_params params_d$d.txt
    $NODE --iface can0 --telemetry-div 1 --params params_d$d.txt >node_d$d.log 2>&1 &
    np=$!
    sleep 0.3
    $VDRIVE --iface can1 --clock lockstep --protocol p1 --set ctrl.design.delay_ticks=$d $P \
        >bus_d$d.txt || fail "vdrive over CAN, delay $d (exit $?)"
    $VDRIVE --in-process --protocol p1 --set ctrl.design.delay_ticks=$d $P >inproc_d$d.txt ||
        fail "vdrive in process, delay $d"
    grep '^p1' bus_d$d.txt >a.txt
    grep '^p1' inproc_d$d.txt >b.txt
    [ "$(grep -c 'tau_r' a.txt)" -ge 4 ] || fail "fewer than four P1 velocities"
    cat a.txt
    diff a.txt b.txt || fail "P1 over CAN differs from in process (delay $d)"
    ok "P1 full row, delay $d ticks: bit-identical over CAN ($(grep -c tau_r a.txt) velocities)"
    grep '^vdrive' bus_d$d.txt
    kill $np
    wait $np
    tail -n 2 node_d$d.log
    grep -q "overruns 0" node_d$d.log || fail "node overran in lock-step (delay $d)"
    grep -q " fault_code 0 delay_measured $d " node_d$d.log ||
        fail "delay $d: the node did not measure $d without a fault"
done
