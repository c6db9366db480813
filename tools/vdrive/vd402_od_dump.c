// SPDX-License-Identifier: Apache-2.0
/*
 * vd402_od_dump.c - print the object dictionary of the virtual CiA 402 drive
 * (vd402_od.h), one entry per line, for tests/canopen/check_vd402_eds.py:
 *
 *   index sub object_type data_type access pdo live default
 *
 * index, sub, types and the default in hex (0x...), access as the EDS
 * spells it (ro, const, rw, rww, wo), pdo and live 0 or 1; a string's
 * default is the rest of the line after "s:".  The defaults are those of
 * vd402_cfg_default for the node id given (argument, default 1).
 *
 * usage: vd402_od_dump [NODE]   (exit 0, or 2 on a bad node id)
 */
#include <stdio.h>
#include <stdlib.h>

#include "vd402_od.h"

int main(int argc, char **argv)
{
    long node = 1;
    if (argc > 1) {
        char *end = NULL;
        node = strtol(argv[1], &end, 0);
        if (end == argv[1] || *end != '\0' || node < 1 || node > 127) {
            fprintf(stderr, "vd402_od_dump: bad node id '%s'\n", argv[1]);
            return 2;
        }
    }
    vd402_cfg_t cfg;
    vd402_cfg_default(&cfg, (uint8_t)node);
    static vd402_t d;
    if (vd402_init(&d, &cfg) != 0) {
        fprintf(stderr, "vd402_od_dump: vd402_init refused the defaults\n");
        return 1;
    }
    static const char *const k_access[] = {"ro", "const", "rw", "rww", "wo"};
    for (size_t i = 0; i < vd402_od_len; ++i) {
        const vd402_entry_t *e = &vd402_od[i];
        printf("0x%04X 0x%02X 0x%X 0x%04X %s %d %d ", (unsigned)e->index, (unsigned)e->sub,
               (unsigned)e->object_type, (unsigned)e->type, k_access[e->access],
               (e->flags & VD402_F_PDO) != 0u ? 1 : 0, (e->flags & VD402_F_LIVE) != 0u ? 1 : 0);
        if (e->type == VD402_T_STRING) {
            uint8_t buf[VD402_STRING_MAX];
            uint32_t len = 0u;
            (void)vd402_od_read(&d, e, buf, &len);
            printf("s:%.*s\n", (int)len, (const char *)buf);
        } else {
            printf("0x%X\n", (unsigned)vd402_od_get(&d, e));
        }
    }
    return 0;
}
