#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_spdx.sh SOURCE_DIR: every source file of the project carries an SPDX
# line naming its license (Apache-2.0, LICENSE) within its first five lines.
# Source files: C, C++, Python, shell, CMake, linker scripts,
# as git lists them (a fresh clone); the fuzz corpora and figures are data.
set -euo pipefail
cd "$1"
missing=0 n=0
while IFS= read -r f; do
    n=$((n + 1))
    if ! head -n 5 -- "$f" | grep -q 'SPDX-License-Identifier: Apache-2.0'; then
        echo "$f: no 'SPDX-License-Identifier: Apache-2.0' in its first five lines"
        missing=$((missing + 1))
    fi
done < <(git ls-files -- '*.c' '*.h' '*.cpp' '*.hpp' '*.py' '*.sh' '*.cmake' \
             'CMakeLists.txt' '*.ld' '.ci/run')
echo "spdx: $n source files, $missing without the SPDX line"
[ "$n" -gt 0 ] || { echo "no source files found (not a git checkout?)"; exit 1; }
[ "$missing" -eq 0 ]
