# SPDX-License-Identifier: Apache-2.0
# fja.view on the guest's SocketCAN stack: three joints in one fja_node
# streaming STATE every tick (1 kHz each), three virtual drives with a
# moving wearer.  The view listens 3 s and writes a PNG of the three joints;
# then --bench draws back to back for 10 s and prints its frame rate
# (reported, not bounded: the emulated guest's) and its receiving process's
# counts, which must show every frame decoded: no counter gap, no frame
# dropped by the socket.
. "$1/tests/qemu/lib.sh"
PY=/usr/bin/python3
can_up
three_joints_start 1
MPLBACKEND=Agg PYTHONPATH=$SRC/python $PY -m fja.view --iface can0 1 2 3 --png view.png \
    --duration-s 3 >view.txt 2>&1
rc=$?
cat view.txt
[ "$rc" -eq 0 ] || fail "fja.view --png (exit $rc)"
[ -s view.png ] || fail "fja.view wrote no png"
head -c 8 view.png | od -A n -t x1 | grep -q '89 50 4e 47' || fail "view.png is not a PNG"
ok "fja.view --png drew the three joints from the live bus ($(wc -c <view.png) bytes)"
MPLBACKEND=Agg PYTHONPATH=$SRC/python $PY -m fja.view --iface can0 1 2 3 --bench 100000 \
    --duration-s 10 >bench.txt 2>&1
rc=$?
cat bench.txt
three_joints_stop
grep '^node' node.log
[ "$rc" -eq 0 ] || fail "fja.view --bench live (exit $rc)"
grep -q 'frames per second' bench.txt || fail "fja.view --bench printed no rate"
grep -q '^receiver: .* lost 0 (counter gaps), socket drops 0;' bench.txt ||
    fail "the receiver lost frames: $(grep '^receiver:' bench.txt)"
ok "fja.view live at 1 kHz x 3: $(grep -o '[0-9.]* frames per second.*' bench.txt)"
ok "$(grep '^receiver:' bench.txt)"
