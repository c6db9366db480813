// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_sdo.h - SDO client (CiA 301, section 7.2.4): expedited and segmented
 * upload and download to one SDO server (the drive), block transfer not
 * implemented.
 *
 * Frames (all DLC 8; the multiplexer is index [1..2] little-endian, subindex [3]):
 *   client > server id 0x600 + node, server > client id 0x580 + node.
 *   byte 0, the command:   bits 7..5 command specifier, then
 *   initiate download  ccs 1  [4..7] data (expedited) or size (segmented)
 *                             bit 3..2 n = 4 - data bytes (when e and s),
 *                             bit 1 e expedited, bit 0 s size indicated
 *     response         scs 3
 *   download segment   ccs 0  bit 4 t toggle, bits 3..1 n = 7 - data bytes,
 *                             bit 0 c last segment, [1..7] data
 *     response         scs 1  bit 4 t (the toggle of the segment it answers)
 *   initiate upload    ccs 2
 *     response         scs 2  as initiate download (e, s, n; data or size)
 *   upload segment     ccs 3  bit 4 t
 *     response         scs 0  as download segment (t, n, c, data)
 *   abort              cs 4   [4..7] abort code, uint32 little-endian
 * The toggle bit is 0 in the first segment and alternates.
 *
 * Use: start a transfer (it writes the first request into *tx for the
 * caller to send), offer every received frame to fja_co_sdo_on_frame (it
 * may write the next request), and call fja_co_sdo_step with the elapsed
 * time.  The transfer ends DONE or FAILED; fja_co_sdo_result gives its code.
 * The client aborts (sends an abort frame, ends FAILED) on:
 *   no answer for timeout_ms after a request      0x05040000, FJA_ERR_CO_TIMEOUT
 *   an answer of the wrong toggle bit             0x05030000, FJA_ERR_CO_PROTOCOL
 *   an unknown or unexpected command specifier    0x05040001, FJA_ERR_CO_PROTOCOL
 *   an answer for another index or subindex       0x08000000, FJA_ERR_CO_PROTOCOL
 *   an answer whose DLC is not 8                  0x08000000, FJA_ERR_CO_PROTOCOL
 *   upload data longer than the caller's buffer   0x05040005, FJA_ERR_CO_OVERFLOW
 *   upload data other than the size indicated     0x06070010, FJA_ERR_CO_PROTOCOL
 * An abort from the server ends FAILED with FJA_ERR_CO_ABORT and its code,
 * and is not answered.  Frames on other identifiers, RTR frames, and any
 * frame while no transfer runs are ignored.
 *
 * Costs: each call is constant time (at most 8 bytes copied); no call
 * blocks; an instance belongs to one caller (tick interrupt or thread).
 * The data buffers are the caller's and must stay valid until the transfer
 * has ended.
 */
#ifndef FJA_CO_SDO_H
#define FJA_CO_SDO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fja_co_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_CO_SDO_TX_BASE 0x600u /**< client > server: 0x600 + node */
#define FJA_CO_SDO_RX_BASE 0x580u /**< server > client: 0x580 + node */

/** The abort codes of CiA 301 (the ones this client sends itself among them). */
#define FJA_CO_SDO_ABORT_TOGGLE        0x05030000u
#define FJA_CO_SDO_ABORT_TIMEOUT       0x05040000u
#define FJA_CO_SDO_ABORT_COMMAND       0x05040001u
#define FJA_CO_SDO_ABORT_OUT_OF_MEMORY 0x05040005u
#define FJA_CO_SDO_ABORT_LENGTH        0x06070010u
#define FJA_CO_SDO_ABORT_GENERAL       0x08000000u
/* The codes an SDO server (a drive) answers with. */
#define FJA_CO_SDO_ABORT_UNSUPPORTED  0x06010000u /**< unsupported access to an object */
#define FJA_CO_SDO_ABORT_WRITE_ONLY   0x06010001u /**< read of a write-only object */
#define FJA_CO_SDO_ABORT_READ_ONLY    0x06010002u /**< write of a read-only object */
#define FJA_CO_SDO_ABORT_NO_OBJECT    0x06020000u /**< object not in the dictionary */
#define FJA_CO_SDO_ABORT_NOT_MAPPABLE 0x06040041u /**< object cannot be mapped to the PDO */
#define FJA_CO_SDO_ABORT_MAP_LENGTH   0x06040042u /**< mapping exceeds the PDO length */
#define FJA_CO_SDO_ABORT_LENGTH_HIGH  0x06070012u /**< data type length too high */
#define FJA_CO_SDO_ABORT_LENGTH_LOW   0x06070013u /**< data type length too low */
#define FJA_CO_SDO_ABORT_NO_SUBINDEX  0x06090011u /**< subindex does not exist */
#define FJA_CO_SDO_ABORT_VALUE_RANGE  0x06090030u /**< value range of parameter exceeded */
#define FJA_CO_SDO_ABORT_DEVICE_STATE 0x08000022u /**< not in the present device state */

/** Client configuration. */
typedef struct {
    uint8_t node_id;     /**< the server's node id, 1..127 */
    uint32_t timeout_ms; /**< longest wait for each answer, 1..UINT32_MAX */
} fja_co_sdo_cfg_t;

typedef enum {
    FJA_CO_SDO_IDLE = 0, /**< no transfer since init */
    FJA_CO_SDO_BUSY,     /**< waiting for the server */
    FJA_CO_SDO_DONE,     /**< the last transfer succeeded */
    FJA_CO_SDO_FAILED    /**< the last transfer ended with an error (fja_co_sdo_result) */
} fja_co_sdo_status_t;

typedef enum {
    FJA_CO_SDO_AUTO = 0, /**< download expedited when 1..4 bytes, else segmented */
    FJA_CO_SDO_SEGMENTED /**< download segmented whatever the size */
} fja_co_sdo_mode_t;

/** Client state (caller-owned). */
typedef struct {
    fja_co_sdo_cfg_t cfg;
    fja_co_sdo_status_t status;
    uint8_t phase; /**< internal: what answer is awaited */
    bool upload;   /**< the transfer reads from the server */
    uint16_t index;
    uint8_t subindex;
    const uint8_t *tx_data;  /**< download data (caller's) */
    uint8_t *rx_data;        /**< upload buffer (caller's) */
    size_t len;              /**< download length, or upload buffer capacity */
    size_t pos;              /**< bytes transferred so far */
    uint32_t size_indicated; /**< upload: the size the server announced */
    bool size_known;         /**< upload: the server announced a size */
    uint8_t toggle;          /**< toggle bit of the next (or awaited) segment, 0 or 1 */
    uint32_t since_ms;       /**< time since the last request */
    int result;              /**< FJA_OK or FJA_ERR_CO_* of the last transfer */
    uint32_t abort_code;     /**< abort code sent or received; 0 when none */
} fja_co_sdo_t;

/**
 * @retval FJA_OK        ready, IDLE
 * @retval FJA_ERR_NULL  s or cfg is NULL
 * @retval FJA_ERR_RANGE node_id 0 or above 127, or timeout_ms 0
 */
int fja_co_sdo_init(fja_co_sdo_t *s, const fja_co_sdo_cfg_t *cfg);

/**
 * Start writing len bytes of data to index:subindex of the server.
 * @param tx receives the initiate request, to be sent
 * @retval FJA_OK        started, BUSY
 * @retval FJA_ERR_NULL  s, tx, or data (with len > 0) is NULL
 * @retval FJA_ERR_RANGE len is 0 or above UINT32_MAX, or mode is not a mode
 * @retval FJA_ERR_CO_BUSY a transfer is in progress (it goes on untouched)
 */
int fja_co_sdo_download_start(fja_co_sdo_t *s, uint16_t index, uint8_t subindex,
                              const uint8_t *data, size_t len, fja_co_sdo_mode_t mode,
                              fja_co_frame_t *tx);

/**
 * Start reading index:subindex of the server into buf (capacity cap bytes);
 * the server chooses expedited or segmented.
 * @retval FJA_OK        started, BUSY
 * @retval FJA_ERR_NULL  s, buf or tx is NULL
 * @retval FJA_ERR_RANGE cap is 0
 * @retval FJA_ERR_CO_BUSY a transfer is in progress (it goes on untouched)
 */
int fja_co_sdo_upload_start(fja_co_sdo_t *s, uint16_t index, uint8_t subindex, uint8_t *buf,
                            size_t cap, fja_co_frame_t *tx);

/**
 * Offer a received frame.  Returns true when *tx holds a frame to send (the
 * next request, or the client's abort).
 */
bool fja_co_sdo_on_frame(fja_co_sdo_t *s, const fja_co_frame_t *rx, fja_co_frame_t *tx);

/**
 * Advance by elapsed_ms; on a timeout returns true with the abort frame in *tx
 * and ends the transfer FAILED (FJA_ERR_CO_TIMEOUT).
 */
bool fja_co_sdo_step(fja_co_sdo_t *s, uint32_t elapsed_ms, fja_co_frame_t *tx);

/**
 * Abort the running transfer with code (e.g. the caller gives up); *tx gets
 * the abort frame.  Returns false (nothing to send) when no transfer runs.
 * The transfer ends FAILED with FJA_ERR_CO_ABORT.
 */
bool fja_co_sdo_abort(fja_co_sdo_t *s, uint32_t code, fja_co_frame_t *tx);

/** Status of the client (IDLE for NULL). */
fja_co_sdo_status_t fja_co_sdo_status(const fja_co_sdo_t *s);

/** FJA_OK after a DONE transfer, the FJA_ERR_CO_* code after a FAILED one, FJA_ERR_STATE
 *  while IDLE or BUSY, FJA_ERR_NULL for NULL.
 *  @retval FJA_OK the last transfer is DONE
 *  @retval FJA_ERR_NULL s is NULL
 *  @retval FJA_ERR_STATE IDLE or BUSY: no result yet
 *  @retval FJA_ERR_CO_TIMEOUT FAILED: the server did not answer in time
 *  @retval FJA_ERR_CO_ABORT FAILED: aborted, by the server or by fja_co_sdo_abort
 *  @retval FJA_ERR_CO_PROTOCOL FAILED: a malformed or unexpected answer
 *  @retval FJA_ERR_CO_OVERFLOW FAILED: the upload did not fit the buffer
 */
int fja_co_sdo_result(const fja_co_sdo_t *s);

/** The abort code sent or received by the last transfer, 0 when none. */
uint32_t fja_co_sdo_abort_code(const fja_co_sdo_t *s);

/** Bytes transferred by the last transfer (upload: bytes written into the buffer). */
size_t fja_co_sdo_size(const fja_co_sdo_t *s);

/**
 * The name of a CiA 301 SDO abort code ("toggle bit not alternated", ...), or
 * "unknown abort code" for a value the table does not hold.  Static strings.
 */
const char *fja_co_sdo_abort_name(uint32_t code);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CO_SDO_H */
