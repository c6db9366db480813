// SPDX-License-Identifier: Apache-2.0
/*
 * fja_err.c - see fja_err.h.
 */
#include "fja_err.h"

const char *fja_err_name(int code)
{
    switch (code) {
#define FJA_ERR_X_(name, value, layer, text) \
    case (value):                            \
        return (text);
        FJA_ERR_LIST(FJA_ERR_X_)
#undef FJA_ERR_X_
    default:
        return "unknown error";
    }
}
