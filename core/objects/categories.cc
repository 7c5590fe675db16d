#include "dualpick/core/objects/categories.h"

#include <stdexcept>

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

const std::vector<Category>& categories() {
  static const std::vector<Category> list = {
      {"watering_can", "watering cans: cylindrical, tapered, oval or rounded bodies; spout with or without rose; "
                       "top and rear handles; hollow plastic",
       &generateWateringCan, 12, "symmetric_chamfer", {{{0.0, 0.0}, {0.0, 0.0}}}, {{{0.0, 0.016}, {0.0, 0.016}}}},
      {"drill", "drills: pistol drills and two-handed drills with a side handle", &generateDrill, 24, "coverage",
       {{{0.0, 0.0}, {0.0, 0.0}}}, {{{0.0, 0.034}, {0.015, 0.0}}}, {false, true}},
      {"spray_bottle", "spray bottles: elliptic bottles with a neck, a trigger head, a nozzle and a sprung trigger; "
                       "hollow plastic, partly filled",
       &generateSprayBottle, 12, "symmetric_chamfer", {{{0.0, 0.0}, {0.0, 0.0}}}, {{{0.0, 0.0}, {0.0, 0.0}}}},
  };
  return list;
}

const Category& category(const std::string& name) {
  std::string known;
  for (const auto& c : categories()) {
    if (name == c.name) return c;
    known += (known.empty() ? "" : ", ") + std::string(c.name);
  }
  throw std::invalid_argument("unknown category '" + name + "' (known: " + known + ")");
}

std::vector<ObjectInstance> generateSplit(const Category& c, const GenerateOptions& options, Split split) {
  const int count = split == Split::kTrain ? options.train_count : options.test_count;
  if (count < 0) throw std::invalid_argument("instance count must not be negative");
  std::vector<ObjectInstance> instances;
  for (int i = 0; i < count; ++i) instances.push_back(c.generate(options, split, i));
  return instances;
}

}  // namespace dualpick::objects
