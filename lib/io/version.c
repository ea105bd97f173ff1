/* The version of the linked library (trike/version.h; set in CMakeLists.txt project()). */
#include "trike/version.h"

const char *trike_version(void) { return TRIKE_VERSION_STRING; }
