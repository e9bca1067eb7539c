/* Compiles coray.h alone, as strict C99 (and as C++11): no C++ types, no extensions. */
#include <coray/coray.h>

int coray_header_probe(void);
int coray_header_probe(void) {
  CorayRay4 packet;
  CorayGeometryInfo info = CORAY_GEOMETRY_INFO_INIT;
  (void)packet;
  return (int)info.struct_size + CORAY_VERSION_NUMBER + (int)sizeof(CorayHit16);
}
