/* The units of the channels the vehicle builders name (trike/vehicle.h: trike_model_unit):
 * lib/vehicle/three_wheeler.c and quarter_car.c, docs/vehicles.md. Generic models name their
 * channels themselves and have none. */
#include <string.h>
#include "trike/model.h"
#include "trike/vehicle.h"

static int starts(const char *s, const char *p) { return !strncmp(s, p, strlen(p)); }

const char *trike_model_unit(const trike_model *model, const char *name)
{
    const trike_kind k = trike_model_kind(model);
    if ((k != TRIKE_KIND_THREE_WHEELER && k != TRIKE_KIND_QUARTER_CAR) || !name)
        return "";
    static const struct {
        const char *name, *unit;
    } exact[] = {{"lateral_velocity", "m/s"}, {"yaw_rate", "rad/s"}, {"roll", "rad"}, {"d_roll", "rad/s"},
                 {"lateral_acc", "m/s^2"}, {"sideslip", "rad"}, {"steer", "rad"}, {"d_steer", "rad/s"},
                 {"handlebar", "rad"}, {"d_handlebar", "rad/s"}, {"heave", "m"}, {"pitch", "rad"},
                 {"d_heave", "m/s"}, {"d_pitch", "rad/s"}, {"body_acc", "m/s^2"}, {"camber", "rad"},
                 {"camber_actuator", "rad"}, {"T_steer", "N m"}, {"Mz", "N m"}, {"body", "m"}, {"wheel", "m"},
                 {"d_body", "m/s"}, {"d_wheel", "m/s"}, {"travel", "m"}, {"tyre_deflection", "m"},
                 {"tyre_force", "N"}, {"road", "m"}};
    for (size_t i = 0; i < sizeof exact / sizeof exact[0]; i++)
        if (!strcmp(name, exact[i].name))
            return exact[i].unit;
    static const struct {
        const char *prefix, *unit;
    } pre[] = {{"tyre_force_y_", "N"}, {"tyre_force_", "N"}, {"travel_", "m"}, {"road_", "m"}, {"steer_", "rad"},
               {"camber_", "rad"}, {"d_wheel_", "m/s"}, {"wheel_", "m"}};
    for (size_t i = 0; i < sizeof pre / sizeof pre[0]; i++)
        if (starts(name, pre[i].prefix))
            return pre[i].unit;
    return "";
}
