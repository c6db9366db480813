#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_commits.sh SOURCE_DIR: the commit subjects since the rule began
# (tests/build/commit_subjects_since: a commit id) follow CONTRIBUTING.md:
#   - 72 characters or fewer, every commit;
#   - `area: what changed` for every commit but a merge: the area is a
#     folder or module, lower case, no space (`control`, `hal/socketcan`,
#     `tools/pil`), several joined by ", " (`app, docs`), then ": " and text.
# The commits checked are those of SINCE..HEAD (SINCE itself passed by
# its own review); a clone without SINCE in its history (shallow) fails,
# naming it: fetch the history, the check is not skipped.
# check_commits.sh --stdin: check the subjects on standard input instead,
# one per line ("merge " in front marks a merge), as the catch test does.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
area='[a-z0-9][a-z0-9_./-]*'
bad=0 n=0
check() { # check IS_MERGE SUBJECT ID
    local merge=$1 s=$2 id=$3
    n=$((n + 1))
    if [ "${#s}" -gt 72 ]; then
        echo "$id: subject of ${#s} characters (at most 72): $s"
        bad=$((bad + 1))
    elif [ "$merge" = 0 ] && ! [[ $s =~ ^$area(,\ $area)*:\ [^\ ] ]]; then
        echo "$id: subject without an area prefix ('area: what changed'): $s"
        bad=$((bad + 1))
    fi
}
if [ "${1:-}" = --stdin ]; then
    k=0
    while IFS= read -r line; do
        k=$((k + 1))
        if [[ $line == "merge "* ]]; then
            check 1 "${line#merge }" "line $k"
        else
            check 0 "$line" "line $k"
        fi
    done
else
    cd "${1:?usage: check_commits.sh SOURCE_DIR | --stdin}"
    since=$(tr -d ' \n' <"$here/commit_subjects_since")
    git rev-parse -q --verify "$since^{commit}" >/dev/null ||
        { echo "commit $since (commit_subjects_since) is not in this clone's history"; exit 1; }
    while IFS=' ' read -r id parents; do
        s=$(git log -1 --format=%s "$id")
        merge=0
        [ "$(wc -w <<<"$parents")" -gt 1 ] && merge=1
        check "$merge" "$s" "$(git rev-parse --short "$id")"
    done < <(git log --format='%H %P' "$since..HEAD")
fi
echo "commit subjects: $n checked, $bad against the rule"
[ "$bad" -eq 0 ]
