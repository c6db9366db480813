# SPDX-License-Identifier: Apache-2.0
# Strict warnings, as errors, for every target of the project.
# fja_warnings(<target>) applies them.
function(fja_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wconversion
    -Wno-sign-conversion -Wstrict-prototypes -Wmissing-prototypes
    -Wundef -Wcast-align -Wpointer-arith)
endfunction()
