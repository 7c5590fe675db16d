#include "dualpick/core/model_paths.h"

#include <cstdlib>

namespace dualpick {

std::string modelsDirectory() {
  if (const char* env = std::getenv("DUALPICK_MODELS")) return env;
  return DUALPICK_MODELS_DIR;
}

std::string resolveModelPath(const std::string& path) {
  if (!path.empty() && path.front() == '/') return path;
  return modelsDirectory() + "/" + path;
}

std::vector<std::string> categoryDirectories() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("DUALPICK_CATEGORIES")) {
    const std::string list = env;
    std::size_t begin = 0;
    while (begin <= list.size()) {
      const std::size_t end = std::min(list.find(':', begin), list.size());
      if (end > begin) dirs.push_back(list.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  dirs.push_back(modelsDirectory());
  return dirs;
}

}  // namespace dualpick
