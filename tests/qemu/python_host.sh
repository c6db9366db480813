# SPDX-License-Identifier: Apache-2.0
# The Python library (python/fja) against fja_node and fja_vdrive: the
# background heartbeat holds TORQUE for 2 s with no other command (the
# command watchdog is 100 ms); an exception inside `with joint:` leaves the
# joint DISABLED; Params.dump to a file, two parameters changed, Params.load
# of the file: every parameter's bits as dumped, and a second dump the same;
# the same with fja_can params dump FILE / load FILE; an identification's
# parameter file (fja_ident_run's simulated log, fja_ident_fit) loaded into
# the node with fja_can params load (its older names warned).
. "$1/tests/qemu/lib.sh"
PY=/usr/bin/python3
rm -f params.bin
can_up
NODE_ARGS="--flash $PWD/params.bin" start_node_drive --human position:0.3:0.5
# the boot on a blank store latches PARAMS: clear it first
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 clear 1
for what in "heartbeat 1 2" "context 1" "params 1 $PWD"; do
    # shellcheck disable=SC2086
    $PY "$SRC/tests/qemu/python_host.py" can0 $what >py.txt 2>&1
    rc=$?
    cat py.txt
    [ "$rc" -eq 0 ] || fail "python_host.py $what (exit $rc)"
    ok "python_host.py $what"
done
# fja_can: dump to a file, change one, load the file, dump again: the same file
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 dump a.params
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 set ctrl.current_max_a 4.5
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 load a.params
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 dump b.params
grep -v '^#' a.params >a.txt
grep -v '^#' b.params >b.txt
diff a.txt b.txt || fail "fja_can params dump / load / dump: not the same"
grep -q '^ctrl.current_max_a = 6$' b.params || fail "the loaded current limit is not the dumped 6 A"
ok "fja_can params dump FILE, load FILE: the same record, parameter for parameter"
# an identification's output loads into the node
$BLD/tools/ident/fja_ident_run --out ident.csv --duration 4 >/dev/null || fail "fja_ident_run"
$BLD/tools/ident/fja_ident_fit ident.csv --out ident.params >fit.txt || fail "fja_ident_fit"
cat ident.params
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 load ident.params
! grep -q 'old name' out.txt || fail "fja_ident_fit wrote an old name"
# the same file in the old names loads too, each line warned
sed 's/^ctrl\.design\./ctrl_/' ident.params >ident_old.params
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 load ident_old.params
grep -q 'ctrl_inertia_kgm2 is the old name of ctrl.design.inertia_kgm2' out.txt ||
    fail "no warning for the old name"
k=$(sed -n 's/^ctrl\.design\.stiffness_nm_rad = \([^ ]*\).*/\1/p' ident.params)
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get ctrl.design.stiffness_nm_rad
got=$(awk '{print $3}' out.txt)
# the same float32, however each program prints it
/usr/bin/python3 -c 'import struct, sys
f = lambda v: struct.pack("<f", float(v))
sys.exit(0 if f(sys.argv[1]) == f(sys.argv[2]) else 1)' "$k" "$got" ||
    fail "the identified stiffness $k is not staged ($got)"
ok "fja_ident_fit's parameter file loaded into the node"
stop_node_drive
