// A float or double stored in `size` (4 or 8) bytes of host order: the PCD and PLY readers'
// binary values.
#pragma once

#include <cstring>

namespace dualpick::objects {

inline double floatFromBytes(const void* p, int size) {
  if (size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double v;
  std::memcpy(&v, p, 8);
  return v;
}

}  // namespace dualpick::objects
