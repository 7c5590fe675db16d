// dualpick objects generate|import|list: the object categories' generated families and real
// meshes as instance files (NAME.json, NAME.obj) plus a standalone MJCF (NAME.xml) each.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>

#include "commands/auto_frame.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/convex_decomposition.h"
#include "dualpick/core/objects/mesh_import.h"
#include "dualpick/core/objects/object_io.h"
#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/sim/mujoco_handles.h"
#include "dualpick/sim/object_mjcf.h"
#include "dualpick/sim/partial_cloud.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {
namespace {

// Writes the instance files and its MJCF, after checking that MuJoCo compiles the MJCF.
void writeAll(const std::string& dir, const objects::ObjectInstance& o) {
  const std::string xml = sim::standaloneMjcf(o);
  sim::loadModelFromXmlString(xml, o.name + ".xml");
  objects::writeInstance(dir, o);
  const std::string path = dir + "/" + o.name + ".xml";
  std::ofstream out(path + ".tmp", std::ios::binary);
  if (!out || !(out << xml)) throw std::runtime_error("cannot write '" + path + "'");
  out.close();
  std::filesystem::rename(path + ".tmp", path);
}

nlohmann::json summary(const objects::ObjectInstance& o) {
  const Eigen::Vector3d size = o.surface.bounds().sizes();
  return {{"name", o.name},
          {"mass_kg", o.mass},
          {"size_m", {size.x(), size.y(), size.z()}},
          {"triangles", o.surface.triangles.size()},
          {"collision_parts", o.collision.size()},
          {"left_grasp", o.left.region},
          {"right_grasp", o.right.region}};
}

}  // namespace

Runner setupObjects(CLI::App& app) {
  app.require_subcommand(1);
  auto* list = app.add_subcommand("list", "List the object categories");
  auto* gen = app.add_subcommand("generate", "Generate a category's train or test instances");
  auto* imp = app.add_subcommand("import", "Import a real mesh (OBJ, STL, PLY, DAE) as an instance");
  auto* clouds = app.add_subcommand("clouds", "Training clouds of instance files: full (ray cast from a tessellated "
                                              "sphere, voxel grid) and single Kinect views on the table (PCD)");

  struct Args {
    std::string category, split = "train", out, file, name, up = "z", forward = "x", shape_space;
    bool auto_frame = false, no_frame_check = false;
    std::vector<double> scale_range;
    objects::GenerateOptions generate;
    int count = -1;
    double scale = 1.0, density = 0.0, mass = 0.0;
    objects::ConvexDecompositionOptions decomposition;
    std::vector<std::string> inputs;
    objects::FullCloudOptions full;
    std::vector<double> yaws = {0.0};
    unsigned long long noise_seed = 42;
  };
  auto a = std::make_shared<Args>();
  const std::string names = categoryNames();

  gen->add_option("--category", a->category, names)->required();
  gen->add_option("--split", a->split, "train|test")->check(CLI::IsMember({"train", "test"}));
  gen->add_option("--out", a->out, "Output directory")->required();
  gen->add_option("--seed", a->generate.seed, "The family's seed");
  gen->add_option("--count", a->count, "Instances (default: 12 train, 6 test)")->check(CLI::NonNegativeNumber);
  gen->add_option("--cell", a->generate.mesh_cell, "Surface grid cell (m)")->check(CLI::PositiveNumber);

  imp->add_option("file", a->file, "Mesh file")->required()->check(CLI::ExistingFile);
  imp->add_option("--category", a->category, names)->required();
  imp->add_option("--out", a->out, "Output directory")->required();
  imp->add_option("--name", a->name, "Instance name (default: the file's stem)");
  imp->add_option("--scale", a->scale, "Metres per file unit (0.001 for millimetres)")->check(CLI::PositiveNumber);
  imp->add_option("--up", a->up, "The file's up axis (x, y, z, -x, -y, -z)");
  imp->add_option("--forward", a->forward, "The file's axis that becomes +x (towards the spout or chuck)");
  auto* up = imp->get_option("--up");
  auto* forward = imp->get_option("--forward");
  auto* auto_frame = imp->add_flag("--auto-frame", a->auto_frame,
                                   "Find the up and forward axes (and with --scale-range the scale) by registering the "
                                   "mesh against the category's shape space")
                         ->excludes(up)
                         ->excludes(forward);
  imp->add_option("--scale-range", a->scale_range, "MIN MAX: metres per file unit searched by --auto-frame")
      ->expected(2)
      ->needs(auto_frame)
      ->excludes("--scale");
  imp->add_flag("--no-frame-check", a->no_frame_check,
                "Import with the given axes even when the shape space is sure of another frame")
      ->excludes(auto_frame);
  imp->add_option("--shape-space", a->shape_space,
                  "The category's model for --auto-frame and the frame check (default: models/shape_spaces/CATEGORY.json)");
  imp->add_option("--density", a->density, "kg/m^3 of the solid (exclusive with --mass)")->check(CLI::PositiveNumber);
  imp->add_option("--mass", a->mass, "kg (exclusive with --density)")->check(CLI::PositiveNumber);
  imp->add_option("--max-parts", a->decomposition.max_parts, "Convex parts at most")->check(CLI::PositiveNumber);
  imp->add_option("--concavity", a->decomposition.concavity, "m, HACD concavity")->check(CLI::PositiveNumber);

  clouds->add_option("instances", a->inputs, "Instance files (NAME.json)")->required()->check(CLI::ExistingFile);
  clouds->add_option("--out", a->out, "Output directory")->required();
  clouds->add_option("--voxel", a->full.voxel, "m, voxel grid leaf of the full cloud")->check(CLI::NonNegativeNumber);
  clouds->add_option("--subdivisions", a->full.subdivisions, "Tessellated sphere: 0 = 12, 1 = 42, 2 = 162 views")
      ->check(CLI::Range(0, 4));
  clouds->add_option("--yaws", a->yaws, "rad: one Kinect view on the table per yaw");
  clouds->add_option("--noise-seed", a->noise_seed, "Seed of the Kinect noise");

  return [a, list, gen, imp, clouds]() {
    if (list->parsed()) {
      for (const auto& c : objects::categories()) std::printf("%-14s %s\n", c.name.c_str(), c.description.c_str());
      return 0;
    }
    if (clouds->parsed()) {
      makeDirectories(a->out);
      nlohmann::json index = nlohmann::json::array();
      for (const auto& path : a->inputs) {
        const objects::ObjectInstance o = objects::readInstance(path);
        const auto full = objects::fullCloud(o.surface, a->full);
        objects::writePcd(a->out + "/" + o.name + "_full.pcd", full);
        nlohmann::json entry = {{"name", o.name}, {"full_points", full.size()}, {"views", nlohmann::json::array()}};
        for (size_t v = 0; v < a->yaws.size(); ++v) {
          sim::PartialCloudOptions po;
          po.yaw = a->yaws[v];
          po.sim.kinect_noise.seed = a->noise_seed + v;
          const sim::PartialCloud view = sim::partialCloud(o, po);
          if (view.status != sim::PartialCloudStatus::kOk) throw std::runtime_error(o.name + ": " + view.reason);
          const std::string file = o.name + "_view" + std::to_string(v) + ".pcd";
          const auto points = a->full.voxel > 0 ? objects::voxelDownsample(view.points_object, a->full.voxel)
                                                : view.points_object;
          objects::writePcd(a->out + "/" + file, points);
          const Eigen::Vector3d camera = (view.T_base_object.inverse() * view.T_base_camera).translation();
          entry["views"].push_back({{"file", file},
                                    {"yaw", po.yaw},
                                    {"points", points.size()},
                                    {"camera_object", {camera.x(), camera.y(), camera.z()}}});
        }
        spdlog::info("{}: full cloud {} points, {} Kinect views", o.name, full.size(), a->yaws.size());
        index.push_back(entry);
      }
      writeJson(a->out + "/clouds.json", index);
      return 0;
    }
    const objects::Category& category = objects::category(a->category);  // throws listing the names
    makeDirectories(a->out);
    nlohmann::json index = nlohmann::json::array();
    if (gen->parsed()) {
      const objects::Split split = objects::splitFromString(a->split);
      if (a->count >= 0) (split == objects::Split::kTrain ? a->generate.train_count : a->generate.test_count) = a->count;
      for (const auto& o : objects::generateSplit(category, a->generate, split)) {
        writeAll(a->out, o);
        index.push_back(summary(o));
        spdlog::info("{}: {:.3f} kg, {} triangles, {} convex parts", o.name, o.mass, o.surface.triangles.size(),
                     o.collision.size());
      }
      writeJson(a->out + "/" + a->category + "_" + a->split + ".json", index);
      return 0;
    }
    if (imp->parsed()) {
      if ((a->density > 0) == (a->mass > 0)) throw std::runtime_error("objects import: give exactly one of --density and --mass");
      objects::MeshImportOptions io;
      io.scale = a->scale;
      io.up_axis = a->up;
      io.forward_axis = a->forward;
      nlohmann::json frame;
      const std::string model_path = shapeSpaceFile(category.name, a->shape_space);
      if (!a->auto_frame && !a->no_frame_check) {
        const shape::FrameSearchResult check = checkGivenFrame(a->file, shape::loadShapeSpace(model_path), io);
        spdlog::info("{}: frame check: {} ({})", a->file, check.ok() ? "the given axes are the frame found" : "not sure, the given axes kept",
                     describe(check));
      }
      if (a->auto_frame) {
        std::array<double, 2> range = {a->scale, a->scale};
        if (!a->scale_range.empty()) range = {a->scale_range[0], a->scale_range[1]};
        if (!(range[0] > 0.0) || !(range[1] >= range[0]))
          throw std::runtime_error("objects import: --scale-range " + std::to_string(range[0]) + " " +
                                   std::to_string(range[1]) + ": must be 0 < MIN <= MAX");
        const MeshFrame found = findMeshFrame(a->file, shape::loadShapeSpace(model_path), range);
        spdlog::info("{}: {}", a->file, describe(found.search));
        for (std::size_t k = 0; k < found.search.coarse.size() && k < 8; ++k) {
          const auto& h = found.search.coarse[k];
          spdlog::info("  coarse {}: up {:>2}, forward {:>2}, scale {:.4g}: fit {:.1f} mm", k + 1, h.up, h.forward, h.scale,
                       1e3 * h.fit_error);
        }
        if (!found.search.ok()) throw std::runtime_error("objects import --auto-frame: '" + a->file + "': " + found.search.reason);
        io = found.import;
        frame = toJson(found.search);
      }
      const objects::ObjectInstance o =
          importedInstance(a->file, a->name.empty() ? std::filesystem::path(a->file).stem().string() : a->name,
                           category.name, io, a->decomposition, a->density, a->mass);
      writeAll(a->out, o);
      const double coverage = objects::coverageDistance(o.surface, o.collision, 4000, 1);
      nlohmann::json s = summary(o);
      s["coverage_distance_m"] = coverage;
      if (!frame.is_null()) s["auto_frame"] = frame;
      writeJson(a->out + "/" + o.name + "_import.json", s);
      spdlog::info("{}: {:.3f} kg, {} convex parts, surface-to-collision distance {:.4f} m", o.name, o.mass,
                   o.collision.size(), coverage);
      return 0;
    }
    return 1;
  };
}

}  // namespace dualpick::eval
