/* trike/trike.h - umbrella header: the whole public API of libtrike. */
#ifndef TRIKE_TRIKE_H
#define TRIKE_TRIKE_H

#include "trike/status.h"
#include "trike/mat.h"
#include "trike/ss.h"
#include "trike/sos.h"
#include "trike/modal.h"
#include "trike/freq.h"
#include "trike/tf.h"
#include "trike/margin.h"
#include "trike/loop.h"
#include "trike/sweep.h"
#include "trike/expm.h"
#include "trike/sim.h"
#include "trike/road.h"
#include "trike/ride.h"
#include "trike/model.h"
#include "trike/vehicle.h"
#include "trike/io.h"
#include "trike/dtoa.h"
#include "trike/plot.h"
#include "trike/limits.h"
#include "trike/check.h"
#include "trike/vary.h"
#include "trike/study.h"
#include "trike/design.h"
#include "trike/version.h"

#endif
