/* sat_grip_fixtures.h - the unit suites' grip fixtures: the test vehicle (sat_grip_car.h, which
 * the firmware suites include alone), the test tire and the ranges of the configuration. */
#ifndef SAT_GRIP_FIXTURES_H
#define SAT_GRIP_FIXTURES_H

#include <stddef.h>
#include <stdint.h>

#include "sat/sat_grip.h"

#include "sat_grip_car.h"

/* The test tire of the host reference's tests (tests/python/model/test_grip.py): a passenger
 * car's set at R_N = 4000 N, phi = 1.0, e_theta = 0.2, e_C = 1.3, sigma = 0.5 m. */
static const sat_params_t passenger_tire = {55000, 4000, 10000, 11000, 750,
                                            10000, 4000, 2000,  13000, 500};

static const sat_grip_config_t passenger_car = SAT_GRIP_PASSENGER_CAR;

/* Each field of sat_grip_config_t with the ends of its range (sat/sat_grip.h), the two
 * confidence settings' ends taken with the other at its default. */
typedef struct {
    size_t offset;
    int32_t lo;
    int32_t hi;
} sat_grip_config_range_t;

static const sat_grip_config_range_t sat_grip_config_ranges[] = {
    {offsetof(sat_grip_config_t, mass_kg), 100, 100000},
    {offsetof(sat_grip_config_t, cog_to_front_mm), 100, 10000},
    {offsetof(sat_grip_config_t, cog_to_rear_mm), 100, 10000},
    {offsetof(sat_grip_config_t, yaw_inertia_kg_m2), 10, 10000000},
    {offsetof(sat_grip_config_t, track_mm), 500, 5000},
    {offsetof(sat_grip_config_t, cog_height_mm), 0, 5000},
    {offsetof(sat_grip_config_t, rear_stiffness_N_per_rad), 1000, 10000000},
    {offsetof(sat_grip_config_t, warn_grip_used_e3), 100, 1000},
    {offsetof(sat_grip_config_t, conf_deficit_lo_e3), 0, SAT_GRIP_CONF_HI_DEFAULT_E3 - 1},
    {offsetof(sat_grip_config_t, conf_deficit_hi_e3), SAT_GRIP_CONF_LO_DEFAULT_E3 + 1, 1000},
};
#define SAT_GRIP_CONFIG_RANGES (sizeof sat_grip_config_ranges / sizeof sat_grip_config_ranges[0])

#endif
