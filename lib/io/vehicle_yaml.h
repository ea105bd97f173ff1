/* Private: the file readers of the vehicle kinds (lib/io/vehicle_yaml.c), for the model
 * reader (lib/io/model.c). */
#ifndef TRIKE_IO_VEHICLE_YAML_H
#define TRIKE_IO_VEHICLE_YAML_H

#include "io/yaml.h"
#include "trike/vehicle.h"

/* The keys of y->root into the typed parameters, then the builder into md (made by
 * trike_model_new); errors and warnings located at the key's node. */
int trike_vehicle_read_quarter_car(trike_yaml *y, trike_model *md);
int trike_vehicle_read_three_wheeler(trike_yaml *y, trike_model *md);

/* The three_wheeler parameters of a document, read but not built (TRIKE_EMODEL etc. as the
 * reader). */
int trike_vehicle_read_three_wheeler_params(trike_yaml *y, trike_three_wheeler *p);

#endif
