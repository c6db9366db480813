// SPDX-License-Identifier: Apache-2.0
/*
 * fja_can_busload.c - print the worst-case bus-load table of
 * docs/can-protocol.md (can_bus_load.h).
 */
#include <stdio.h>

#include "can_bus_load.h"

int main(void)
{
    cbl_print_table(stdout);
    return 0;
}
