// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_emcy.c - EMCY decoding and error-code names (fja_co_emcy.h).
 */
#include "fja_co_emcy.h"

#include <stddef.h>

#include "fja_err.h"

typedef struct {
    uint16_t code;
    const char *name;
} code_name_t;

/* Codes with a name of their own. */
static const code_name_t exact[] = {
    {0x0000u, "error reset or no error"},
    {0x1000u, "generic error"},
    {0x2310u, "continuous over current"},
    {0x2320u, "short circuit or earth leakage"},
    {0x3210u, "DC link over-voltage"},
    {0x3220u, "DC link under-voltage"},
    {0x4310u, "excess temperature drive"},
    {0x5530u, "data storage (EEPROM)"},
    {0x6010u, "software reset (watchdog)"},
    {0x7300u, "sensor"},
    {0x7305u, "incremental sensor 1 fault"},
    {0x7306u, "incremental sensor 2 fault"},
    {0x8110u, "CAN overrun (objects lost)"},
    {0x8120u, "CAN in error passive mode"},
    {0x8130u, "life guard error or heartbeat error"},
    {0x8140u, "recovered from bus off"},
    {0x8150u, "CAN-ID collision"},
    {0x8210u, "PDO not processed due to length error"},
    {0x8220u, "PDO length exceeded"},
    {0x8240u, "unexpected SYNC data length"},
    {0x8250u, "RPDO timeout"},
    {0x8611u, "following error"},
    {0xFF00u, "device specific"},
};

/* Classes by the top 8 bits, where CiA 301 names a subclass. */
static const code_name_t subclass[] = {
    {0x21u, "current, device input side"},
    {0x22u, "current inside the device"},
    {0x23u, "current, device output side"},
    {0x31u, "mains voltage"},
    {0x32u, "voltage inside the device"},
    {0x33u, "output voltage"},
    {0x41u, "ambient temperature"},
    {0x42u, "device temperature"},
    {0x61u, "internal software"},
    {0x62u, "user software"},
    {0x63u, "data set"},
    {0x81u, "communication"},
    {0x82u, "protocol error"},
    {0x86u, "positioning controller"},
};

/* Classes by the top 4 bits. */
static const char *const class_name[16] = {
    "error reset or no error", /* 0x0xxx */
    "generic error",           /* 0x1xxx */
    "current",                 /* 0x2xxx */
    "voltage",                 /* 0x3xxx */
    "temperature",             /* 0x4xxx */
    "device hardware",         /* 0x5xxx */
    "device software",         /* 0x6xxx */
    "additional modules",      /* 0x7xxx */
    "monitoring",              /* 0x8xxx */
    "external error",          /* 0x9xxx */
    "unassigned",              /* 0xAxxx */
    "unassigned",              /* 0xBxxx */
    "unassigned",              /* 0xCxxx */
    "unassigned",              /* 0xDxxx */
    "unassigned",              /* 0xExxx */
    "additional functions",    /* 0xFxxx, 0xFFxx below */
};

int fja_co_emcy_decode(const fja_co_frame_t *rx, uint8_t node_id, fja_co_emcy_t *out)
{
    if (rx == NULL || out == NULL) {
        return FJA_ERR_NULL;
    }
    if (node_id == 0u || node_id > FJA_CO_NODE_ID_MAX || rx->rtr ||
        rx->id != FJA_CO_EMCY_BASE + node_id) {
        return FJA_ERR_RANGE;
    }
    if (rx->dlc != 8u) {
        return FJA_ERR_CO_PROTOCOL;
    }
    out->node_id = node_id;
    out->code = fja_co_get_u16(&rx->data[0]);
    out->error_register = rx->data[2];
    for (unsigned i = 0; i < 5u; ++i) {
        out->manufacturer[i] = rx->data[3u + i];
    }
    return FJA_OK;
}

bool fja_co_emcy_is_reset(const fja_co_emcy_t *e)
{
    return e != NULL && e->code == FJA_CO_EMCY_RESET;
}

uint32_t fja_co_emcy_fault_value(const fja_co_emcy_t *e)
{
    if (e == NULL) {
        return 0u;
    }
    return (uint32_t)e->code | ((uint32_t)e->error_register << 16) | ((uint32_t)e->node_id << 24);
}

const char *fja_co_emcy_name(uint16_t code)
{
    for (size_t i = 0; i < sizeof exact / sizeof exact[0]; ++i) {
        if (exact[i].code == code) {
            return exact[i].name;
        }
    }
    if ((code & 0xFF00u) == 0xFF00u) {
        return "device specific";
    }
    uint16_t hi = (uint16_t)(code >> 8);
    for (size_t i = 0; i < sizeof subclass / sizeof subclass[0]; ++i) {
        if (subclass[i].code == hi) {
            return subclass[i].name;
        }
    }
    return class_name[code >> 12];
}
