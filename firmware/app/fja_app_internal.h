/*
 * fja_app_internal.h - what the application's own files share (fja_app.c,
 * fja_app_cmd.c); not part of the API.  Every function here runs in the
 * control interrupt's context, on an initialised instance.
 */
#ifndef FJA_APP_INTERNAL_H
#define FJA_APP_INTERNAL_H

#include <stdbool.h>

#include "fja_app.h"

/** An identification is running (the generator drives the current). */
bool fja_app_ident_running(const fja_app_t *app);

/** End a running identification, recording how; no-op when none runs. */
void fja_app_end_ident(fja_app_t *app, fja_app_ident_state_t how);

/** Send one frame; a refused frame is counted (can_tx_dropped, hal_errors). */
void fja_app_send_frame(fja_app_t *app, fja_hal_t *hal, const fja_hal_can_frame_t *f);

/** Take at most FJA_APP_MAX_RX_PER_TICK waiting frames and apply them. */
void fja_app_receive_frames(fja_app_t *app, fja_hal_t *hal);

#endif /* FJA_APP_INTERNAL_H */
