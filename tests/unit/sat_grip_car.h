/* sat_grip_car.h - the grip estimator's test vehicle as an initialiser of sat_grip_config_t,
 * for the unit suites (through sat_grip_fixtures.h) and the firmware suites alike. */
#ifndef SAT_GRIP_CAR_H
#define SAT_GRIP_CAR_H

#include "sat/sat_grip.h"

/* The catalogue's passenger car (host_tools/sat_tools/catalogue/vehicles/passenger.toml in the
 * units of sat_grip_config_t): 1500 kg, l_f 1.2 m, l_r 1.5 m, I_z 2500 kg m^2, t_w 1.55 m,
 * h 0.55 m, C_r 160 kN/rad; the estimator's default settings. */
#define SAT_GRIP_PASSENGER_CAR                                                                     \
    {                                                                                              \
        1500, 1200, 1500, 2500, 1550, 550, 160000, SAT_GRIP_WARN_DEFAULT_E3,                       \
            SAT_GRIP_CONF_LO_DEFAULT_E3, SAT_GRIP_CONF_HI_DEFAULT_E3                               \
    }

#endif
