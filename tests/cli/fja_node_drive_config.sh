#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# fja_node --drive-config: the file eds2cfg.py writes from docs/cia402.eds is
# accepted (the program then goes on to open the interface, which does not
# exist here: exit 3), and a corrupted, cut, foreign or mismatched one is
# refused with its reason (exit 1) before any interface is opened.
#
# usage: fja_node_drive_config.sh FJA_NODE PYTHON EDS2CFG EDS
set -u
node=$1 py=$2 eds2cfg=$3 eds=$4
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail=0
"$py" "$eds2cfg" "$eds" --node 5 --motor-cpr 4096 --joint-cpr 16384 --gear-ratio 100 \
    --torque-constant 0.0603 --heartbeat-ms 10 --consumer-ms 30 -o "$tmp/good.cfg" >/dev/null ||
    { echo "FAIL: eds2cfg.py"; exit 1; }
"$py" "$eds2cfg" "$eds" --node 5 --motor-cpr 4096 --joint-cpr 16384 --gear-ratio 100 \
    --torque-constant 0.0603 --sync-us 2000 -o "$tmp/sync2ms.cfg" >/dev/null || exit 1

# expect EXIT MESSAGE CONFIG [NODE]
expect() {
    want_rc=$1 want_msg=$2 cfg=$3 dnode=${4:-5}
    out=$("$node" --iface fja_no_such_if0 --joint 1 --drive "cia402:fja_no_such_if1:$dnode" \
        --drive-config "$cfg" --duration-s 0.01 2>&1)
    rc=$?
    if [ "$rc" -ne "$want_rc" ] || ! printf '%s' "$out" | grep -q -- "$want_msg"; then
        echo "FAIL: $cfg (node $dnode): exit $rc, want $want_rc with '$want_msg'; output:"
        printf '%s\n' "$out"
        fail=1
    else
        echo "ok: $cfg (node $dnode): exit $rc: $(printf '%s' "$out" | grep -- "$want_msg")"
    fi
}

expect 3 "configuration from $tmp/good.cfg: identity 0x00000000/0x00000402/0x00010000" \
    "$tmp/good.cfg"
cp "$tmp/good.cfg" "$tmp/flip.cfg"
printf '\377' | dd of="$tmp/flip.cfg" bs=1 seek=100 conv=notrunc 2>/dev/null
expect 1 "refused: CRC-32 mismatch" "$tmp/flip.cfg"
head -c 150 "$tmp/good.cfg" >"$tmp/cut.cfg"
expect 1 "refused: not 196 bytes long" "$tmp/cut.cfg"
printf 'XXXX' | cat - "$tmp/good.cfg" | head -c 196 >"$tmp/magic.cfg"
expect 1 "refused: no FJCO magic" "$tmp/magic.cfg"
expect 1 "refused: it configures drive node 5, --drive gives 6" "$tmp/good.cfg" 6
expect 1 "refused: SYNC period 2000 us" "$tmp/sync2ms.cfg"
expect 1 "No such file" "$tmp/missing.cfg"
out=$("$node" --iface x --drive cia402:y:5 --drive cia402:z:6 --joint 1 --joint 2 \
    --drive-config "$tmp/good.cfg" 2>&1)
rc=$?
if [ "$rc" -ne 2 ] || ! printf '%s' "$out" | grep -q "1 --drive-config for 2 --drive"; then
    echo "FAIL: one --drive-config for two drives: exit $rc: $out"
    fail=1
else
    echo "ok: one --drive-config for two drives: usage error"
fi

# --drive-sync: the bus's SYNC role; usage errors (exit 2), named, before any interface opens.
# usage_error MESSAGE ARGS...
usage_error() {
    want_msg=$1
    shift
    out=$("$node" "$@" 2>&1)
    rc=$?
    if [ "$rc" -ne 2 ] || ! printf '%s' "$out" | grep -q -- "$want_msg"; then
        echo "FAIL: $*: exit $rc, want 2 and '$want_msg': $out"
        fail=1
    else
        echo "ok: $*: usage error"
    fi
}
usage_error "bad or incomplete option '--drive-sync both'" --iface x --drive cia402:x:5 \
    --drive-sync both
usage_error "not with --drive-sync consumer" --iface x --drive cia402:x:5 --drive-sync consumer \
    --drive-lockstep
usage_error "each drive needs an interface of its own" --iface x --joint 1 --joint 2 \
    --drive cia402:y:5 --drive cia402:y:6
usage_error "two drives of one bus on one node id" --iface x --joint 1 --joint 2 \
    --drive cia402:y:5 --drive cia402:y:5 --drive-sync consumer
# one bus for both protocols: accepted, then the interface does not exist (exit 3)
out=$("$node" --iface fja_no_such_if0 --joint 2 --drive cia402:fja_no_such_if0:18 \
    --drive-sync consumer 2>&1)
rc=$?
if [ "$rc" -ne 3 ]; then
    echo "FAIL: a consumer drive on --iface's bus: exit $rc, want 3: $out"
    fail=1
else
    echo "ok: a consumer drive on --iface's bus: accepted"
fi
exit $fail
