// Whole-file writes of the result files. Free functions; thread-safe for distinct paths.
#pragma once

#include <string>

namespace dualpick::eval {

// Writes `text` to `path` through a temporary file and a rename, so a reader never sees half a
// file and a failed write leaves the old one; throws std::runtime_error naming the path.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace dualpick::eval
