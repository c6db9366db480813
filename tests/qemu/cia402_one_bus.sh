# SPDX-License-Identifier: Apache-2.0
# Three joints, their three CiA 402 drives and a host on ONE bus, under the
# identifier plan of docs/can-protocol.md: fja_node joints 1, 2, 3 (one
# process each) on can0, fja_vdrive --profile cia402 drives 0x11, 0x12,
# 0x13 and the host (fja_can) on can1, the other controller of the same bus:
# every frame between a joint and its drive crosses the emulated bus.
# Joint 1 is the SYNC producer (--drive-sync producer), joints 2 and 3
# consume its SYNC (--drive-sync consumer); each joint sends NMT only to its
# own drive.  Every drive must reach operation enabled, every joint run
# torque mode for RUN_S seconds with zero faults and its STATUS counter
# advancing, no identifier may have two transmitters (one_bus_plan.py on
# the candump capture and the programs' own counts), and a broadcast stop
# must disable all three.  Prints the bus load measured over the torque run.
. "$1/tests/qemu/lib.sh"
RUN_S=${RUN_S:-3}
can_up
for n in 1 2 3; do
    python3 "$SRC/tools/canopen/eds2cfg.py" "$SRC/docs/cia402.eds" --node $((16 + n)) \
        --motor-cpr 4096 --joint-cpr 16384 --gear-ratio 100 --torque-constant 0.0603 \
        --heartbeat-ms 10 --consumer-ms 30 -o drive$n.cfg || fail "eds2cfg.py node $((16 + n))"
done
# the whole bus as can0 sees it: its own sockets' frames and can1's (the
# joints' on can0, the drives' and the host's on can1)
chrt -f 60 candump -L -r 4194304 can0 >dump.log 2>&1 &
cdp=$!
# On a real bus each drive is a device of its own and answers a SYNC in tens
# of microseconds; in the guest's one CPU the three compete with the three
# nodes, so they run above them (85 > 80), each answering as a device of its
# own would.
for n in 1 2 3; do
    chrt -f 85 $VDRIVE_BIN --iface can1 --profile cia402 --node $((16 + n)) --human grounded \
        >vd_$n.log 2>&1 &
    eval vp$n=$!
done
for n in 1 2 3; do
    wait_for vd_$n.log "boot-up sent" 10 || fail "drive $((16 + n)) did not start"
done
# the consumers first: they wait for the producer's first SYNC
for n in 3 2 1; do
    role=consumer
    [ $n -eq 1 ] && role=producer
    $NODE --iface can0 --joint $n --drive cia402:can0:$((16 + n)) --drive-config drive$n.cfg \
        --drive-window-us 900 --drive-sync $role >node_$n.log 2>&1 &
    eval np$n=$!
done
for n in 1 2 3; do
    wait_for node_$n.log "drive $((16 + n)) configured" 20 ||
        { cat node_$n.log; fail "joint $n did not configure its drive"; }
done
ok "three drives configured on the one bus"
# The host: a heartbeat to each joint (their command watchdog), then each
# joint's start-up fault cleared (no reading before the cyclic exchange) and
# the joint in TORQUE at 0.5 N m.  A program started in the guest stalls its
# one CPU for up to a millisecond (exec over 9p): a TPDO past its window then
# faults a joint (zero command, as it must).  This set-up is not the test:
# it goes round until all three are in TORQUE without a fault at once, and
# says how many rounds it took; the torque run after it is the test.
hbps=
for n in 1 2 3; do
    $FJA_CAN --iface can1 heartbeat $n >hb_$n.log 2>&1 &
    hbps="$hbps $!"
done
rounds=0
while :; do
    rounds=$((rounds + 1))
    [ "$rounds" -le 10 ] || { cat st_*.txt; fail "the joints do not all reach TORQUE without a fault"; }
    for n in 1 2 3; do
        $FJA_CAN --iface can1 --timeout-ms 3000 status $n >st_$n.txt 2>&1
        grep -q "mode TORQUE, faults none" st_$n.txt && continue
        $FJA_CAN --iface can1 --timeout-ms 3000 clear $n >/dev/null 2>&1
        $FJA_CAN --iface can1 --timeout-ms 3000 torque $n 0.5 >/dev/null 2>&1
        $FJA_CAN --iface can1 --timeout-ms 3000 mode $n torque >/dev/null 2>&1
    done
    sleep 0.5 # the drives enable
    all=1
    for n in 1 2 3; do
        $FJA_CAN --iface can1 --timeout-ms 3000 status $n >st_$n.txt 2>&1
        grep -q "mode TORQUE, faults none" st_$n.txt || all=0
    done
    [ "$all" -eq 1 ] && break
done
echo "set-up: all three joints in TORQUE without a fault after $rounds round(s)"
t_from=$(date +%s.%N)
$FJA_CAN --iface can1 capture --duration-s "$RUN_S" --out status.csv || fail "fja_can capture"
t_to=$(date +%s.%N)
# the broadcast stop
$FJA_CAN --iface can1 --timeout-ms 3000 stop || fail "fja_can stop"
sleep 0.5
for n in 1 2 3; do
    $FJA_CAN --iface can1 --timeout-ms 3000 status $n >st_$n.txt || fail "status $n"
    cat st_$n.txt
    grep -q "mode DISABLED" st_$n.txt || fail "joint $n is not DISABLED after the stop"
done
for p in $hbps; do
    kill "$p"
    wait "$p" 2>/dev/null
done
# the consumers first: a SYNC producer gone first would latch their SYNC_LOST
for n in 3 2 1; do
    eval kill \$np$n
    eval wait \$np$n
done
for n in 1 2 3; do
    eval kill \$vp$n
    eval wait \$vp$n
done
kill $cdp
wait $cdp 2>/dev/null
for n in 1 2 3; do
    grep '^node' node_$n.log
    tail -n 1 vd_$n.log
done
# every joint: its drive without fault, every cycle with its TPDOs
for n in 1 2 3; do
    d=$((16 + n))
    grep -q "drive $d steps [0-9]* syncs [0-9]* rpdos [0-9]* tpdo_bad 0 .* drive_fault none" \
        node_$n.log || fail "joint $n: a drive fault or a bad TPDO"
done
grep -q "drive 17 sync producer sync_overruns 0 sync_bad 0 syncs_foreign 0" node_1.log ||
    fail "joint 1 is not the only SYNC producer"
for n in 2 3; do
    grep -q "drive $((16 + n)) sync consumer sync_overruns [0-9]* sync_bad 0 syncs_foreign 0" \
        node_$n.log || fail "joint $n is not a SYNC consumer or saw a bad SYNC"
done
# operation enabled in the run (statusword 0x1237 on TPDO2), left after the stop
stop_t=$(grep -m 1 " can1 16000840#00$\| can0 16000840#00$" dump.log | sed 's/^(\([0-9.]*\)).*/\1/')
[ -n "$stop_t" ] || fail "the broadcast stop is not in the capture"
for n in 1 2 3; do
    d=$(printf '%X' $((0x290 + n)))
    grep -q " can0 $d#3712$" dump.log || fail "drive $((16 + n)): no operation enabled seen"
    last=$(awk -v t="$stop_t" -v id="$d" '
        { ts = substr($1, 2, length($1) - 2) + 0 }
        ts > t && index($3, id "#") == 1 { sw = substr($3, length(id) + 2) }
        END { print sw }' dump.log)
    [ -n "$last" ] && [ "$last" != 3712 ] ||
        fail "drive $((16 + n)) still in operation enabled after the stop (statusword $last)"
    grep -q 'state "operation enabled"' vd_$n.log &&
        fail "drive $((16 + n)) ended in operation enabled"
    echo "drive $((16 + n)): operation enabled in the run, statusword 0x${last#??}${last%??} after the stop"
done
# zero faults and advancing STATUS counters over the torque run, per joint
for n in 1 2 3; do
    r=$(awk -F, -v n=$n '
        $2 == n && $3 == "STATUS" { rows++; if ($6 != 0) faults++; if ($4 != 2) other++
                                    if (rows > 1) { d = ($7 - last + 256) % 256
                                                    if (d == 0) still++; else lost += d - 1 }
                                    last = $7 }
        END { printf "%d %d %d %d %d", rows, faults, other, still, lost }' status.csv)
    set -- $r
    echo "joint $n: $1 STATUS frames in ${RUN_S} s, $2 with a fault, $3 not TORQUE; counter" \
        "unchanged $4 times, $5 frames missed by the host"
    [ "$1" -ge $((RUN_S * 50)) ] || fail "joint $n: too few STATUS frames ($1)"
    [ "$2" -eq 0 ] && [ "$3" -eq 0 ] || fail "joint $n: a fault or another mode in the run"
    [ "$4" -eq 0 ] || fail "joint $n: its STATUS counter stood still"
done
python3 "$SRC/tests/qemu/one_bus_plan.py" dump.log "$t_from" "$t_to" \
    node_1.log node_2.log node_3.log -- vd_1.log vd_2.log vd_3.log >plan.txt
prc=$?
cat plan.txt
[ "$prc" -eq 0 ] || fail "the transmitter plan"
ok "three joints, three CiA 402 drives and a host on one bus: $(grep '^bus load' plan.txt)"
