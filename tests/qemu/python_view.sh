# SPDX-License-Identifier: Apache-2.0
# fja.view --png on the guest's SocketCAN stack: three joints in one
# fja_node streaming STATE (every 10th tick: matplotlib in the emulated
# guest is slow enough without the full rate), three virtual drives with a
# moving wearer; the view listens 3 s and writes a PNG of the three joints.
# Then the same with STATE every tick, and the view's live frame rate.
. "$1/tests/qemu/lib.sh"
PY=/usr/bin/python3
can_up
$NODE --iface can0 --joint 1 --joint 2 --joint 3 --state-div 10 >node.log 2>&1 &
np=$!
wait_for node.log "joint(s):" 10 || fail "the node did not start"
for n in 1 2 3; do
    $VDRIVE --iface can1 --node $n --tick-us $TICK_US --watchdog-ticks 3 \
        --human position:0.3:0.$((n + 2)) >vd_$n.log 2>&1 &
    eval vp$n=$!
done
for n in 1 2 3; do
    wait_for node.log "joint $n: drive started" 10 || fail "joint $n: the node never saw its drive's START"
done
MPLBACKEND=Agg PYTHONPATH=$SRC/python $PY -m fja.view --iface can0 1 2 3 --png view.png \
    --duration-s 3 >view.txt 2>&1
rc=$?
cat view.txt
kill $vp1 $vp2 $vp3 $np
wait $vp1 $vp2 $vp3 $np
[ "$rc" -eq 0 ] || fail "fja.view --png (exit $rc)"
[ -s view.png ] || fail "fja.view wrote no png"
head -c 8 view.png | od -A n -t x1 | grep -q '89 50 4e 47' || fail "view.png is not a PNG"
ok "fja.view --png drew the three joints from the live bus ($(wc -c <view.png) bytes)"
# The frame rate with the three joints streaming STATE every tick (1 kHz each):
# fja.view --bench draws frames back to back for 10 s while it receives, and
# prints the rate (the emulated guest's, far below a real machine's; reported,
# not bounded).
$NODE --iface can0 --joint 1 --joint 2 --joint 3 --state-div 1 >node2.log 2>&1 &
np=$!
wait_for node2.log "joint(s):" 10 || fail "the node did not start"
for n in 1 2 3; do
    $VDRIVE --iface can1 --node $n --tick-us $TICK_US --watchdog-ticks 3 \
        --human position:0.3:0.$((n + 2)) >vd_$n.log 2>&1 &
    eval vp$n=$!
done
for n in 1 2 3; do
    wait_for node2.log "joint $n: drive started" 10 || fail "joint $n: the node never saw its drive's START"
done
MPLBACKEND=Agg PYTHONPATH=$SRC/python $PY -m fja.view --iface can0 1 2 3 --bench 200 \
    --duration-s 10 >bench.txt 2>&1
rc=$?
cat bench.txt
kill $vp1 $vp2 $vp3 $np
wait $vp1 $vp2 $vp3 $np
[ "$rc" -eq 0 ] || fail "fja.view --bench live (exit $rc)"
grep -q 'frames per second' bench.txt || fail "fja.view --bench printed no rate"
ok "fja.view live at 1 kHz x 3: $(grep -o '[0-9.]* frames per second.*' bench.txt)"
