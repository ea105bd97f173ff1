/* Private: the constants more than one file needs, each written once. */
#ifndef TRIKE_LINALG_CONSTS_H
#define TRIKE_LINALG_CONSTS_H

/* 2 pi, to more digits than a double holds (rad/s per Hz) */
#define TRIKE_TWO_PI 6.283185307179586476925286766559
/* standard gravity, m/s^2 (exact by definition: 3rd CGPM, 1901) */
#define TRIKE_G_ACC 9.80665

#endif
