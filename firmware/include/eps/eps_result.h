/*
 * eps_result.h - the result codes of the firmware core's functions: one enum, 0 = success,
 * shared by every module (eps_loop_init, eps_params_init, eps_e2e_p01_crc_check). Each
 * function documents which codes it returns and when.
 *
 * Include graph of the core's headers (one way, no cycles):
 *   eps/eps_result.h  nothing
 *   eps/eps_e2e.h     eps_result.h
 *   eps/eps_params.h  the frame codec, sat/sat.h, eps_result.h
 *   eps/eps_loop.h    eps_result.h, eps_e2e.h, eps_params.h, eps_port.h, the frame codec,
 *                     sat/sat.h (and a forward declaration of the XCP slave's struct eps_xcp)
 *   eps/eps_xcp.h     eps_loop.h, eps_port.h, eps_xcp_layout.h (generated: sat/sat.h)
 * The outcome of the E2E receiver rule (eps_e2e_result_t) and the port's rx/tx results
 * (eps_port.h) are value sets of their own, not results of this kind.
 */
#ifndef EPS_RESULT_H
#define EPS_RESULT_H

#ifdef __cplusplus
extern "C" {
#endif

/** Result of a firmware core function; EPS_OK (0) is success, every other value a failure. */
typedef enum {
    EPS_OK = 0,
    EPS_ERR_NULL = 1,   /**< a required pointer (or one of the port's functions) is NULL */
    EPS_ERR_CONFIG = 2, /**< a configuration value outside its documented range, or a
                             measured table that sat_tire_init() refuses */
    EPS_ERR_CRC = 3,    /**< E2E: byte 0 of the frame is not the CRC of the rest */
    EPS_ERR_ABI = 4     /**< eps_loop_init: the caller was compiled with other ABI settings
                             (eps/eps_loop.h: EPS_MAX_PER_TICK_LIMIT, EPS_XCP_MAX_*) than the
                             library, so its eps_loop_t is not the library's */
} eps_result_t;

#ifdef __cplusplus
}
#endif

#endif /* EPS_RESULT_H */
