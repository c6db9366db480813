/*
 * fja_hal_err.h - the return codes of every HAL part (fja_hal.h).
 */
#ifndef FJA_HAL_ERR_H
#define FJA_HAL_ERR_H

#ifdef __cplusplus
extern "C" {
#endif

/** Every code a HAL function may return. */
typedef enum {
    FJA_HAL_OK = 0,
    FJA_HAL_ERR_ARG = -1,      /**< a NULL pointer or a value out of range */
    FJA_HAL_ERR_EMPTY = -2,    /**< can receive: no frame waiting */
    FJA_HAL_ERR_FULL = -3,     /**< can send: transmit queue full, frame dropped */
    FJA_HAL_ERR_IO = -4,       /**< the peripheral or the bus reported an error */
    FJA_HAL_ERR_NOT_READY = -5 /**< the part is missing (NULL api) or was not initialised */
} fja_hal_err_t;

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_ERR_H */
