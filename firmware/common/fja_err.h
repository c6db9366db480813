/*
 * fja_err.h - the result codes of the firmware, below every layer.
 *
 * Every firmware call that can fail returns 0 (FJA_OK) or one of these
 * negative codes; the control core (control/), the application (app/) and
 * the HAL backends use the same set.  It sits in common/ so that the lower
 * layers of control/ (fja_filter, fja_design) need not include the
 * controller's header to name an error; fja_ctrl.h includes this header, so
 * code that includes fja_ctrl.h sees the codes as before.
 */
#ifndef FJA_ERR_H
#define FJA_ERR_H

#ifdef __cplusplus
extern "C" {
#endif

/** Every error code the firmware returns (0 is success). */
typedef enum {
    FJA_OK = 0,
    FJA_ERR_NULL = -1,      /**< a NULL pointer */
    FJA_ERR_RANGE = -2,     /**< a parameter outside its documented range */
    FJA_ERR_NONFINITE = -3, /**< a parameter or input that is NaN or infinite */
    FJA_ERR_DESIGN = -4,    /**< the design has no stable solution for these parameters */
    FJA_ERR_STATE = -5,     /**< not allowed in the present state (e.g. latched fault) */
    /* -80..-99: the CANopen master (firmware/canopen/). */
    FJA_ERR_CO_TIMEOUT = -80,  /**< CANopen: no answer within the configured time */
    FJA_ERR_CO_ABORT = -81,    /**< CANopen: the SDO server aborted (its abort code is kept) */
    FJA_ERR_CO_PROTOCOL = -82, /**< CANopen: a malformed or unexpected answer (wrong command,
                                    length, toggle bit, index or subindex) */
    FJA_ERR_CO_BUSY = -83,     /**< CANopen: an SDO transfer is already in progress */
    FJA_ERR_CO_OVERFLOW = -84  /**< CANopen: the data do not fit the caller's buffer */
} fja_err_t;

#ifdef __cplusplus
}
#endif

#endif /* FJA_ERR_H */
