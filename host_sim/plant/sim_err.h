/*
 * sim_err.h - the return codes of the host simulator (host_sim/).
 *
 * Every host_sim function that can fail returns 0 or one of these negative
 * codes.  Errors of the firmware itself (fja_err_t) are reported separately
 * by the functions that call it, with the firmware's code kept alongside.
 */
#ifndef SIM_ERR_H
#define SIM_ERR_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    SIM_OK = 0,
    SIM_ERR_NULL = -1,     /**< a NULL pointer */
    SIM_ERR_RANGE = -2,    /**< a parameter outside its documented range or not finite */
    SIM_ERR_FIRMWARE = -3, /**< the firmware rejected its configuration (fja_app_init) */
    SIM_ERR_IO = -4,       /**< a file could not be read or written */
    SIM_ERR_SYNTAX = -5    /**< a parameter file or argument could not be parsed */
} sim_err_t;

#ifdef __cplusplus
}
#endif

#endif /* SIM_ERR_H */
