#include "coray/coray.h"
#include "coray_version_config.h"

static_assert(CORAY_VERSION_MAJOR == CORAY_BUILD_VERSION_MAJOR &&
                  CORAY_VERSION_MINOR == CORAY_BUILD_VERSION_MINOR &&
                  CORAY_VERSION_PATCH == CORAY_BUILD_VERSION_PATCH,
              "coray.h version macros disagree with project(VERSION) in CMakeLists.txt");

extern "C" CORAY_API const char* coray_version(void) { return CORAY_BUILD_VERSION_STRING; }
extern "C" CORAY_API uint32_t coray_version_number(void) { return CORAY_VERSION_NUMBER; }
