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

/* The unit of a --set / --vary key of a vehicle model (docs/file-format.md's tables): the
 * key's last name, read in its section (a damping is N s/m in a suspension, N m s/rad in the
 * steering); "" for generic models, matrix entries and keys not known. */
const char *trike_param_unit(const trike_model *model, const char *key)
{
    const trike_kind k = trike_model_kind(model);
    if ((k != TRIKE_KIND_THREE_WHEELER && k != TRIKE_KIND_QUARTER_CAR) || !key)
        return "";
    const char *last = strrchr(key, '.');
    last = last ? last + 1 : key;
    static const struct {
        const char *section, *name, *unit; /* section: a part of the key before the name, "" any */
    } tab[] = {{"bending", "stiffness", "N m/rad"},     {"bending", "damping", "N m s/rad"},
               {"bending", "axis_height", "m"},         {"bending", "mass", "kg"},
               {"bending", "diametral_inertia", "kg m^2"},
               {"suspension", "stiffness", "N/m"},      {"suspension", "damping", "N s/m"},
               {"suspension", "unsprung_mass", "kg"},   {"suspension", "tyre_stiffness", "N/m"},
               {"steering", "inertia", "kg m^2"},       {"steering", "damping", "N m s/rad"},
               {"steering", "caster", "rad"},           {"steering", "trail", "m"},
               {"steering", "pneumatic_trail", "m"},    {"steering", "relaxation_length", "m"},
               {"steering", "column_stiffness", "N m/rad"}, {"steering", "handlebar_inertia", "kg m^2"},
               {"steering", "rider_stiffness", "N m/rad"}, {"steering", "rider_damping", "N m s/rad"},
               {"steering", "wheel_spin_inertia", "kg m^2"}, {"steering", "wheel_radius", "m"},
               {"camber_control", "gain_lateral_acc", "rad/(m/s^2)"}, {"camber_control", "gain_roll", "rad/rad"},
               {"camber_control", "gain_yaw_rate", "rad/(rad/s)"}, {"camber_control", "time_constant", "s"},
               {"wheels", "x", "m"},                    {"wheels", "y", "m"},
               {"wheels", "radius", "m"},               {"wheels", "cornering_stiffness", "N/rad"},
               {"wheels", "camber_stiffness", "N/rad"}, {"wheels", "roll_camber", "rad/rad"},
               {"", "speed", "m/s"},                    {"", "mass", "kg"},
               {"", "sprung_mass", "kg"},               {"", "unsprung_mass", "kg"},
               {"", "yaw_inertia", "kg m^2"},           {"", "roll_inertia", "kg m^2"},
               {"", "pitch_inertia", "kg m^2"},         {"", "cg_height", "m"},
               {"", "roll_arm", "m"},                   {"", "roll_stiffness", "N m/rad"},
               {"", "roll_damping", "N m s/rad"},       {"", "spring_stiffness", "N/m"},
               {"", "damping", "N s/m"},                {"", "tyre_stiffness", "N/m"},
               {"", "tyre_damping", "N s/m"}};
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
        if (strcmp(last, tab[i].name))
            continue;
        const size_t ls = strlen(tab[i].section);
        const int in_section = ls == 0 ? strchr(key, '.') == NULL : (!strncmp(key, tab[i].section, ls) && key[ls] == '.') || strstr(key, tab[i].section) != NULL;
        if (in_section && (ls != 0 || k == TRIKE_KIND_QUARTER_CAR || strcmp(last, "damping")))
            return tab[i].unit;
    }
    return "";
}
