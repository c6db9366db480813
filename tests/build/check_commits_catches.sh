#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_commits_catches.sh: check_commits.sh --stdin on subjects that keep
# the rule and subjects that break it, one way each: it must pass the
# first, name every one of the second, and fail.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
good=("control: seven numerator taps on the joint path" "hal/socketcan: name the call"
      "app, docs: refuse PARAM_CMD from the broadcast node" "merge Merge branch 'persist'")
long="app: $(printf 'x%.0s' $(seq 68))"
badl=("no area prefix at all" "$long" "Drive link: an area with a space and a capital"
      "docs:no space after the colon" "merge Merge branch 'a-branch-name-long-enough-to-go-over-the-seventy-two-limit'")
printf '%s\n' "${good[@]}" | bash "$here/check_commits.sh" --stdin ||
    { echo "FAIL: subjects that keep the rule were refused"; exit 1; }
out=$(printf '%s\n' "${badl[@]}" | bash "$here/check_commits.sh" --stdin)
rc=$?
echo "$out"
[ "$rc" -ne 0 ] || { echo "FAIL: subjects against the rule passed"; exit 1; }
for k in $(seq 1 ${#badl[@]}); do
    grep -q "^line $k: " <<<"$out" || { echo "FAIL: line $k not named"; exit 1; }
done
echo "PASS: ${#badl[@]} subjects against the rule named, the ${#good[@]} others passed"
