# SPDX-License-Identifier: Apache-2.0
# The Python library (python/fja) on the guest's SocketCAN stack: three
# joints in one fja_node (nodes 1, 2, 3) with STATE every tick, three
# virtual drives in real time, the wearer moving each joint.  For 10 s the
# library decodes every STATE frame of the three (each joint's count of
# steps, one STATE each, against the frames decoded; no counter gap), and
# prints the decoded frames per second and the host's receive latency
# (median, p99).
. "$1/tests/qemu/lib.sh"
PY=/usr/bin/python3
can_up
# The library listens first, so that it sees the node's first STATE frame.
rm -f stopped
$PY "$SRC/tests/qemu/python_host.py" can0 stream 1,2,3 120 stopped >stream.txt 2>&1 &
pyp=$!
wait_for stream.txt "listening" 60 || fail "python_host.py did not start"
three_joints_start 1
sleep 10
three_joints_stop
touch stopped
wait $pyp
rc=$?
cat stream.txt
grep '^node' node.log
ip -s link show can0 | sed -n '1,6p'
[ "$rc" -eq 0 ] || fail "python_host.py stream (exit $rc)"
# One STATE per step (--state-div 1): the library decoded every frame each joint sent.
for n in 1 2 3; do
    steps=$(sed -n "s/^node joint $n steps \([0-9]*\) .*can_tx_dropped \([0-9]*\)$/\1 \2/p" node.log)
    set -- $steps
    [ -n "$1" ] || fail "no step count of joint $n"
    [ "$2" -eq 0 ] || fail "joint $n: the node's transmit queue dropped $2 frames"
    grep -q "^node $n: decoded $1 lost 0$" stream.txt ||
        fail "joint $n: $1 STATE frames sent, not all decoded"
    ok "joint $n: $1 STATE frames sent, $1 decoded"
done
grep -q '^latency median' stream.txt || fail "no latency figures"
ok "three joints, STATE every tick for 10 s: every frame decoded, none lost"
