# SPDX-License-Identifier: Apache-2.0
# The joint-encoder calibration end to end: `fja_can calibrate` against
# fja_node on can0, the virtual drive on can1 running the plant with a bare
# output link (--human free) and a joint encoder with a periodic error of
# 3 counts at 1/rev (phase 30 deg) and 1.5 counts at 2/rev (100 deg).
# The bench has the plant's constant load torque d_0 at 0: with the
# reference -1.509 N m (above the motor's stiction) the unpowered motor
# turns by itself, the joint moves between ARM_IDENT and START_CAL, and the
# node refuses the start.
# First the refusals: the drive's bad error value (usage, exit 2), the
# tool's own (broadcast node, speed over 1 rad/s: exit 2), and the node's
# (ERROR frame to ARM_IDENT, exit 7) on a joint that is not a bench joint
# and (at the end) in TORQUE mode.  Then a run at 1 rad/s over one
# revolution (about 8 s of guest time): the outcome "done", cal_state 2,
# the fitted harmonics 1 and 2 within TOL counts of the simulated ones in
# amplitude and in each coefficient (so in phase too), harmonics 3..8 below
# TOL; the staged values read back with `params get`, saved, and loaded at
# the next start.  The file `calibrate --out` writes: loaded by `params load`
# into the running node and by fja_node --params at a start, bit for bit.
. "$1/tests/qemu/lib.sh"
# Tolerance, counts.  fja_sim --protocol CAL at the same speed and
# revolutions (with d_0) fits harmonics 1 and 2 to within 0.015 counts per
# coefficient and leaves up to 0.065 counts in 3..8.
TOL=0.1
ERR="--set plant_load_torque_nm=0 --set enc_err_h1_counts=3 --set enc_err_h1_phase_deg=30 --set enc_err_h2_counts=1.5 --set enc_err_h2_phase_deg=100"
rm -f params.bin

expect 2 $VDRIVE_BIN --iface can1 --human free --set enc_err_h1_counts=60
grep -q "key 'enc_err_h1_counts': value '60' is not finite or outside \[-50, 50\]" out.txt ||
    fail "no bad-value message for enc_err_h1_counts=60"
expect 2 $VDRIVE_BIN --iface can1 --human free --set enc_err_h2_phase_deg=nan
grep -q "key 'enc_err_h2_phase_deg': value 'nan' is not finite" out.txt ||
    fail "no bad-value message for enc_err_h2_phase_deg=nan"
expect 2 $FJA_CAN --iface can0 calibrate 0
grep -q 'calibrate NODE \[SPEED_RAD_S \[REVOLUTIONS\]\]: NODE 1..63' out.txt || fail "broadcast calibrate not refused"
expect 2 $FJA_CAN --iface can0 calibrate 1 1.5
grep -q "calibrate: speed '1.5' is not 0 (default) or 0.01..1 rad/s" out.txt || fail "1.5 rad/s not refused"
ok "bad error value, broadcast and too fast refused (exit 2)"

# shellcheck disable=SC2086
NODE_ARGS="--flash $PWD/params.bin" start_rig --human free $ERR
# A first start: defaults (joint_grounded 0) and the PARAMS fault.
expect 7 $FJA_CAN --iface can0 --timeout-ms 3000 calibrate 1 1 1
grep -q 'node 1 answered with an ERROR frame: .*(function 0x0D, application error' out.txt ||
    fail "calibrate on a joint that is not a bench joint: no ERROR frame to ARM_IDENT"
grep -q 'calibrating' out.txt && fail "calibrate went on after the refusal"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 set joint_grounded 1
expect 0 $FJA_CAN --iface can0 --timeout-ms 5000 params 1 save
wait_for node.log "parameters stored as record 1" 5 || fail "the node did not store record 1"
stop_node_drive
# shellcheck disable=SC2086
NODE_ARGS="--flash $PWD/params.bin" NODE_LOG=node2.log start_node_drive --human free $ERR
cat vd.log
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'mode DISABLED, faults none' out.txt || fail "the bench joint is not DISABLED without faults"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get cal_state
grep -Eq '^514 +cal_state +0$' out.txt || fail "cal_state is not 0 (idle) before any run"
ok "calibrate refused off the bench (ERROR frame to ARM_IDENT, exit 7)"
# The link is at rest (the drive started it so): the arming wants a still joint.
t0=$(date +%s)
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 calibrate 1 1 1 --out $PWD/cal.params
t1=$(date +%s)
echo "calibrate: $((t1 - t0)) s of guest time"
grep -q '^node 1: calibrating, about 8 s' out.txt || fail "no start message"
grep -q '^node 1: calibration done$' out.txt || fail "the calibration did not report done"
cp out.txt cal.txt
# The table: "  k cos_counts sin_counts".  The simulated error as the
# firmware's coefficients: c_k = A_k sin(phi_k), s_k = A_k cos(phi_k).
awk -v tol=$TOL '
    function abs(x) { return x < 0 ? -x : x }
    BEGIN { a[1] = 3; p[1] = 30; a[2] = 1.5; p[2] = 100; pi = atan2(0, -1) }
    $1 ~ /^[1-8]$/ && NF == 3 {
        k = $1; n++
        ec = a[k] * sin(p[k] * pi / 180); es = a[k] * cos(p[k] * pi / 180)
        amp = sqrt($2 * $2 + $3 * $3)
        printf "harmonic %d: fit amplitude %.4f counts (simulated %.4f), cos %.4f (%.4f), sin %.4f (%.4f)\n",
               k, amp, a[k], $2, ec, $3, es
        if (abs(amp - a[k]) > tol || abs($2 - ec) > tol || abs($3 - es) > tol) {
            printf "harmonic %d off by more than %s counts\n", k, tol; bad = 1
        }
    }
    END { if (n != 8) { print "not 8 harmonics in the table"; bad = 1 }; exit bad }' cal.txt ||
    fail "the fitted harmonics are not within $TOL counts of the simulated error"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get cal_state
grep -Eq '^514 +cal_state +2$' out.txt || fail "cal_state is not 2 (done)"
# The staged parameters are the table's (the tool prints 5 decimals).
near() { awk -v v="$1" -v w="$2" 'BEGIN { d = v - w; exit !(v != "" && w != "" && d < 1e-4 && d > -1e-4) }'; }
fit_of() { awk -v k="$1" -v c="$2" '$1 == k && NF == 3 {print $c}' cal.txt; }
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get 'joint_cal.cos_counts[0]'
near "$(awk '{print $3}' out.txt)" "$(fit_of 1 2)" || fail "staged joint_cal.cos_counts[0] is not the printed fit"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get 'joint_cal.sin_counts[1]'
near "$(awk '{print $3}' out.txt)" "$(fit_of 2 3)" || fail "staged joint_cal.sin_counts[1] is not the printed fit"
ok "fja_can calibrate: done, harmonics 1 and 2 within $TOL counts, 3..8 below it, staged"
expect 0 $FJA_CAN --iface can0 --timeout-ms 5000 params 1 save
wait_for node2.log "parameters stored as record 2" 5 || fail "the node did not store the calibration"
stop_node_drive
cat vd.log
# shellcheck disable=SC2086
NODE_ARGS="--flash $PWD/params.bin" NODE_LOG=node3.log start_node_drive --human free $ERR
grep -q 'parameters: stored record 2' node3.log || fail "the restarted node did not load record 2"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get 'joint_cal.cos_counts[0]'
near "$(awk '{print $3}' out.txt)" "$(fit_of 1 2)" || fail "joint_cal.cos_counts[0] after the restart is not the fit"
ok "the calibration saved and loaded at the next start"
# The calibration's parameter file (calibrate --out): the 16 coefficients by
# their names, the staged bits exactly; it loads into a running node
# (params load, after the defaults are staged) and into a starting one
# (fja_node --params, on a blank store).
cat cal.params
[ "$(grep -c '^joint_cal\.\(cos\|sin\)_counts\[[0-7]\] = ' cal.params)" = 16 ] ||
    fail "calibrate --out: not the 16 joint_cal coefficients"
file_of() { sed -n "s/^joint_cal\.$1_counts\[$2\] = //p" cal.params; }
same_f32() { /usr/bin/python3 -c 'import struct, sys
f = lambda v: struct.pack("<f", float(v))
sys.exit(0 if f(sys.argv[1]) == f(sys.argv[2]) else 1)' "$1" "$2"; }
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 restore
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get 'joint_cal.sin_counts[1]'
same_f32 "$(awk '{print $3}' out.txt)" 0 || fail "restore did not stage the default calibration"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 load $PWD/cal.params
grep -q 'old name' out.txt && fail "calibrate --out wrote an old name"
for c in "cos 0" "sin 1" "cos 7"; do
    set -- $c
    expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get "joint_cal.$1_counts[$2]"
    same_f32 "$(awk '{print $3}' out.txt)" "$(file_of $1 $2)" ||
        fail "params load: joint_cal.$1_counts[$2] is not the file's"
done
stop_node_drive
# At start, over the stored record (record 2, this calibration): the same
# names with every coefficient negated, so what is read is the file's.
awk -F' = ' '/^joint_cal/ { printf "%s = %.9g\n", $1, -$2 }' cal.params >neg.params
# shellcheck disable=SC2086
NODE_ARGS="--flash $PWD/params.bin --params $PWD/neg.params" NODE_LOG=node4.log start_node_drive --human free $ERR
grep -q 'joint 1: 16 parameter(s) applied from' node4.log || fail "fja_node --params did not apply the 16"
neg_s1=$(sed -n 's/^joint_cal\.sin_counts\[1\] = //p' neg.params)
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 params 1 get 'joint_cal.sin_counts[1]'
same_f32 "$(awk '{print $3}' out.txt)" "$neg_s1" ||
    fail "fja_node --params: joint_cal.sin_counts[1] is not the file's $neg_s1"
ok "calibrate --out: the file loads by params load and by fja_node --params, bit for bit"
# Not DISABLED: refused, and the last outcome stays.  (Last: a torque
# command sets the free link turning for seconds, and the arming needs it still.)
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 mode 1 torque
expect 7 $FJA_CAN --iface can0 --timeout-ms 3000 calibrate 1 1 1
grep -q 'node 1 answered with an ERROR frame: .*(function 0x0D, application error' out.txt ||
    fail "calibrate in TORQUE: no ERROR frame to ARM_IDENT"
grep -q 'calibrating' out.txt && fail "calibrate went on in TORQUE"
expect 0 $FJA_CAN --iface can0 --timeout-ms 3000 status 1
grep -q 'mode TORQUE' out.txt || fail "the refused calibrate changed the mode"
ok "calibrate refused in TORQUE (ERROR frame to ARM_IDENT, exit 7)"
hb_stop
stop_node_drive
