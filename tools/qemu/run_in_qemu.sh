#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# tools/qemu/run_in_qemu.sh CACHE_DIR JOB_DIR SCRIPT [ARGS...]
#
# Boot Debian's kernel (build_image.sh) under qemu-system-x86_64 with TCG:
# two emulated Kvaser PCI cards (SJA1000 controllers, the kernel's real
# sja1000/kvaser_pci drivers) on one virtual CAN bus, so the guest has can0
# and can1 on one bus; the host's root read-only over 9p; JOB_DIR read-write
# at /tmp/job.  SCRIPT runs in the guest (as run.sh, with ARGS) in a tmpfs
# of its own, /tmp/work, whose files are copied to JOB_DIR when it ends.
# The guest's console goes to JOB_DIR/console.log and to stdout; the exit
# status is the script's.  FJA_QEMU_BUSES=2 adds a second
# virtual bus with two more controllers, can2 and can3 (a drive bus of its
# own beside the command bus).  FJA_QEMU_APPEND adds to the kernel's command
# line (preempt=full: a real-time task preempts the kernel work of a program
# being started, as on a PREEMPT kernel).  FJA_QEMU_SMP sets the guest's
# CPUs (default 1).  Under -icount QEMU runs every vCPU in one host thread,
# so a second one adds no speed: qemu.python_view with two did not reach its
# 9p mount in 99 s of host CPU, where with one the scenario is running its
# programs after 28 s.
set -euo pipefail
cache=${1:?}; job=${2:?}; script=${3:?}; shift 3
die() { printf 'qemu: error: %s\n' "$*" >&2; exit 1; }
[ -f "$cache/vmlinuz" ] && [ -f "$cache/initramfs.img" ] ||
    die "no kernel image in $cache: the qemu.image step (tools/qemu/build_image.sh) failed or did not run"
command -v qemu-system-x86_64 >/dev/null || die "qemu-system-x86_64 not found (package qemu-system-x86)"
mkdir -p "$job"
job=$(cd "$job" && pwd)
rm -f "$job/console.log" "$job/result"
{
    printf '#!/bin/sh\n'
    [ -n "${TICK_US:-}" ] && printf 'TICK_US=%s\n' "$TICK_US"
    printf 'set -- '; printf '%q ' "$@"; printf '\n'
    cat "$script"
} >"$job/run.sh"
# A wall-clock bound for the whole guest run: under TCG on a loaded two-core
# machine (a sanitizer build beside it) a lock-step scenario took over 240 s.
timeout_s=${FJA_QEMU_TIMEOUT_S:-600}
# Guest time from the instruction count (1 ns each), idle time skipped: the
# guest sees its own clock advance only as it executes, so a busy host does
# not stall its 1 kHz loops; its timing is that of a 1 GIPS machine.
icount=${FJA_QEMU_ICOUNT-shift=0,sleep=off}
bus1=()
if [ "${FJA_QEMU_BUSES:-1}" = 2 ]; then
    bus1=(-object can-bus,id=bus1 -device kvaser_pci,canbus=bus1 -device kvaser_pci,canbus=bus1)
fi
set +e
timeout --foreground "$timeout_s" qemu-system-x86_64 \
    -machine pc -accel tcg -m 768 -smp "${FJA_QEMU_SMP:-1}" -nographic -no-reboot \
    ${icount:+-icount "$icount"} \
    -kernel "$cache/vmlinuz" -initrd "$cache/initramfs.img" \
    -append "console=ttyS0 quiet loglevel=3 panic=-1${FJA_QEMU_APPEND:+ $FJA_QEMU_APPEND}" \
    -object can-bus,id=bus0 \
    -device kvaser_pci,canbus=bus0 -device kvaser_pci,canbus=bus0 \
    "${bus1[@]}" \
    -fsdev local,id=hostroot,path=/,security_model=none,readonly=on \
    -device virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot \
    -fsdev local,id=job,path="$job",security_model=none \
    -device virtio-9p-pci,fsdev=job,mount_tag=job \
    </dev/null 2>&1 | tee "$job/console.log"
qrc=${PIPESTATUS[0]}
set -e
[ "$qrc" -eq 124 ] && die "the guest did not finish within ${timeout_s} s (FJA_QEMU_TIMEOUT_S)"
rc=$(sed -n 's/.*FJA_QEMU_EXIT=\([0-9]*\).*/\1/p' "$job/console.log" | tail -n 1)
[ -n "$rc" ] || die "the guest ended without reporting an exit status (qemu exit $qrc)"
exit "$rc"
