// Files of an object instance: NAME.json (parameters, mass properties, collision parts,
// grasps, functional regions, and the surface's file) and NAME.obj (the surface). Writing the
// same instance twice gives byte-identical files; reading gives the instance back.
#pragma once

#include <string>

#include "dualpick/core/objects/object_instance.h"

namespace dualpick::objects {

// Writes DIR/NAME.json and DIR/NAME.obj (atomically, each via a temporary file); throws
// std::runtime_error naming the path on failure.
void writeInstance(const std::string& dir, const ObjectInstance& instance);
// Throws std::runtime_error naming the file and the field when it is missing or malformed.
ObjectInstance readInstance(const std::string& json_path);

}  // namespace dualpick::objects
