/* Private: what the road specification reader (lib/io/road_spec.c) needs of the road
 * (lib/vehicle/road.c). */
#ifndef TRIKE_VEHICLE_ROAD_GEN_H
#define TRIKE_VEHICLE_ROAD_GEN_H

#include "trike/road.h"

/* The random profiles of an iso8608 road whose class, seed, paths and nsamp are set (prof
 * allocated here). TRIKE_ENOMEM. */
int trike_road_generate(trike_road *r);

#endif
