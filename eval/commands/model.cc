// dualpick model mjcf: writes the MJCF the simulation builds from the URDF and options, so it
// can be inspected or opened in MuJoCo's own tools.
#include <spdlog/spdlog.h>

#include <fstream>

#include "commands/commands.h"
#include "commands/common.h"
#include "dualpick/sim/mjcf_writer.h"
#include "dualpick/sim/mujoco_handles.h"

namespace dualpick::eval {

Runner setupModel(CLI::App& app) {
  auto* mjcf = app.add_subcommand("mjcf", "Write the generated MJCF (robot, table, cameras) to a file");
  app.require_subcommand(1);
  auto options = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  mjcf->add_option("--options", *options, "Simulation options YAML (defaults when omitted)")->check(CLI::ExistingFile);
  mjcf->add_option("--out", *out, "Output MJCF file")->required();
  return [=]() {
    const sim::SimOptions o = simOptionsFrom(*options);
    const auto robot = kinematics::RobotModel::fromUrdfFile(sim::resolveModelPath(o.urdf));
    const std::string xml = sim::writeMjcf(robot, sim::RobotLayout::make(robot, o), o);
    sim::loadModelFromXmlString(xml, "generated MJCF");  // never write a file MuJoCo rejects
    std::ofstream file(*out);
    if (!(file << xml)) throw std::runtime_error("cannot write '" + *out + "'");
    spdlog::info("wrote {} ({} bytes)", *out, xml.size());
    return 0;
  };
}

}  // namespace dualpick::eval
