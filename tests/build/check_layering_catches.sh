#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_layering_catches.sh SOURCE_DIR WORK_DIR: the layering check must
# fail on an upward include.  It copies the sources, adds to the socketcan
# backend an include of the application's header (a HAL backend that knows
# the application), and expects check_layering.py to exit 1 naming that arrow.
set -euo pipefail
src=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
for d in firmware hal host_sim tools tests; do
    cp -r "$src/$d" "$work/$d"
done
victim=hal/socketcan/fja_hal_socketcan.c
printf '#include "fja_app.h"\n' >>"$work/$victim"
set +e
out=$(python3 "$src/tests/build/check_layering.py" "$work" 2>&1)
rc=$?
set -e
printf '%s\n' "$out"
if [ "$rc" -ne 1 ]; then
    echo "FAIL: the check exited $rc on a tree with an upward include (want 1)"
    exit 1
fi
if ! grep -q "^$victim:[0-9]*: hal/backend includes firmware/app/fja_app.h (firmware/app): an arrow up the layers" <<<"$out"; then
    echo "FAIL: the check did not name the upward include of $victim"
    exit 1
fi
echo "ok: the upward include of $victim is caught"
