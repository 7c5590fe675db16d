#include "dualpick/core/objects/categories.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "dualpick/core/model_paths.h"

namespace dualpick::objects {

ObjectInstance generateWateringCan(const GenerateOptions& options, Split split, int index);
ObjectInstance generateDrill(const GenerateOptions& options, Split split, int index);
ObjectInstance generateSprayBottle(const GenerateOptions& options, Split split, int index);

const char* toString(Split split) { return split == Split::kTrain ? "train" : "test"; }

Split splitFromString(const std::string& name) {
  if (name == "train") return Split::kTrain;
  if (name == "test") return Split::kTest;
  throw std::invalid_argument("split '" + name + "' is not 'train' or 'test'");
}

namespace {

std::vector<Category> builtIn() {
  Category can;
  can.name = "watering_can";
  can.description = "watering cans: cylindrical, tapered, oval or rounded bodies; spout with or without rose; "
                    "top and rear handles; hollow plastic";
  can.generate = &generateWateringCan;
  can.bar_radius = {{{0.0, 0.016}, {0.0, 0.016}}};
  can.pose_prior = {0.04, 0.065, 0.03, 1.0};

  Category drill;
  drill.name = "drill";
  drill.description = "drills: pistol drills and two-handed drills with a side handle";
  drill.generate = &generateDrill;
  drill.shape_space_instances = 24;
  drill.shape_space_canonical = "coverage";
  drill.bar_radius = {{{0.0, 0.034}, {0.015, 0.0}}};
  drill.bar_end_anchor = {false, true};
  drill.pose_prior = {0.04, 0.043, 0.0, 0.35};

  Category bottle;
  bottle.name = "spray_bottle";
  bottle.description = "spray bottles: elliptic bottles with a neck, a trigger head, a nozzle and a sprung trigger; "
                       "hollow plastic, partly filled";
  bottle.generate = &generateSprayBottle;
  return {can, drill, bottle};
}

}  // namespace

std::vector<Category> categoriesFromFiles(const std::vector<std::string>& directories) {
  namespace fs = std::filesystem;
  std::vector<Category> found;
  const std::vector<Category> families = builtIn();
  auto known = [&](const std::string& name) {
    auto same = [&](const Category& c) { return c.name == name; };
    return std::any_of(families.begin(), families.end(), same) || std::any_of(found.begin(), found.end(), same);
  };
  for (const std::string& dir : directories) {
    std::error_code ec;
    const fs::path spaces = fs::path(dir) / "shape_spaces";
    if (!fs::is_directory(spaces, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(spaces, ec))
      if (e.is_regular_file(ec) && e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());  // directory order is the file system's
    for (const fs::path& f : files) {
      const std::string name = f.stem().string();
      if (known(name)) continue;
      Category c;
      c.name = name;
      c.description = "trained from files (" + f.string() + ")";
      c.models_directory = dir;
      found.push_back(c);
    }
  }
  return found;
}

const std::vector<Category>& categories() {
  static const std::vector<Category> list = [] {
    std::vector<Category> all = builtIn();
    for (Category& c : categoriesFromFiles(categoryDirectories())) all.push_back(std::move(c));
    return all;
  }();
  return list;
}

std::string Category::shapeSpaceFile() const {
  return (models_directory.empty() ? modelsDirectory() : models_directory) + "/shape_spaces/" + name + ".json";
}

std::string Category::graspFile() const {
  return (models_directory.empty() ? modelsDirectory() : models_directory) + "/grasps/" + name + ".yaml";
}

const Category& category(const std::string& name) {
  std::string known;
  for (const auto& c : categories()) {
    if (name == c.name) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  std::string folders;  // where a category trained from files would have been found
  for (const std::string& dir : categoryDirectories()) folders += (folders.empty() ? "" : ", ") + dir + "/shape_spaces";
  throw std::invalid_argument("unknown category '" + name + "' (known: " + known + "; categories from files are found in " +
                              folders + ")");
}

ObjectInstance generateInstance(const Category& c, const GenerateOptions& options, Split split, int index) {
  if (!c.generated())
    throw std::invalid_argument("category '" + c.name + "' is " + c.description +
                                " and has no generator: give its instances as meshes");
  return c.generate(options, split, index);
}

std::vector<ObjectInstance> generateSplit(const Category& c, const GenerateOptions& options, Split split) {
  const int count = split == Split::kTrain ? options.train_count : options.test_count;
  if (count < 0) throw std::invalid_argument("instance count must not be negative");
  std::vector<ObjectInstance> instances;
  for (int i = 0; i < count; ++i) instances.push_back(generateInstance(c, options, split, i));
  return instances;
}

}  // namespace dualpick::objects
