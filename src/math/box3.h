// Axis-aligned box as plain data, shared between ISAs (kd-tree bounds, instance
// bounds, triangle boxes); the helpers over it are in math/box.h.
#pragma once

namespace coray {

struct Box3 {
  float lo[3];
  float hi[3];
};

}  // namespace coray
