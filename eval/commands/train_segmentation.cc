// dualpick train segmentation: trains the RefineNet-style segmentation network on the scenes of
// `perception make-data` (the last --validation frames are held out for the IoU log) and
// writes the weights file with its provenance (this command line and seed) in the header.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "commands/commands.h"
#include "commands/common.h"
#include "dualpick/core/perception/segmentation_training.h"

namespace dualpick::eval {

Runner setupTrainSegmentation(CLI::App& app) {
  struct Args {
    std::string data, out, log;
    int validation = 16;
    perception::SegmentationTrainOptions options;
    perception::NetworkConfig network;
    std::string command;
  };
  auto a = std::make_shared<Args>();
  // The command's defaults: a quarter-resolution input (128x106) and 64-pixel crops train ~0.1 s
  // an iteration on 2 cores; the cosine schedule ends at the time limit (18 min) when the
  // iterations take longer on a loaded machine.
  a->network.input_downscale = 4;
  a->options.crop = 64;
  a->options.batch = 12;
  a->options.iterations = 6000;
  a->options.log_every = 250;
  // One libtorch thread: on shared cores OpenMP workers wait on each other (several times slower).
  a->options.threads = 1;
  app.add_option("--data", a->data, "Directory written by perception make-data")->required();
  app.add_option("--out", a->out, "Weights file to write (e.g. models/segmentation/refinenet_small.pt)")->required();
  app.add_option("--log", a->log, "Loss/IoU log (JSON); default: OUT with .log.json");
  app.add_option("--validation", a->validation, "Frames held out at the end of DATA for the IoU log")
      ->check(CLI::Range(0, 100000));
  app.add_option("--iterations", a->options.iterations, "Training iterations (batches)")->check(CLI::Range(0, 10000000));
  app.add_option("--batch", a->options.batch, "Crops per batch")->check(CLI::Range(1, 1024));
  app.add_option("--crop", a->options.crop, "Crop size (network input pixels)")->check(CLI::Range(16, 4096));
  app.add_option("--lr", a->options.learning_rate, "Adam learning rate (cosine decay)");
  app.add_option("--object-crop-fraction", a->options.object_crop_fraction,
                 "Crops centred near the target object (the rest anywhere in the frame)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--object-weight", a->options.object_weight, "Cross-entropy weight of the object classes")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", a->options.threads, "libtorch CPU threads")->check(CLI::Range(1, 256));
  app.add_option("--time-limit", a->options.time_limit_s, "Stop after this many seconds of training");
  app.add_option("--log-every", a->options.log_every, "Iterations between log entries");
  app.add_option("--seed", a->options.seed, "Seed of initialisation, batches and augmentation");
  app.add_option("--stem-width", a->network.stem_width, "Channels at input resolution");
  app.add_option("--refine-width", a->network.refine_width, "Refinement channels");
  app.add_option("--downscale", a->network.input_downscale, "Network input = frame / this")->check(CLI::Range(1, 8));
  app.callback([a, &app]() {
    std::string c = "dualpick train segmentation";
    for (const auto* o : app.get_options())
      if (o->count() > 0 && !o->get_lnames().empty()) c += " --" + o->get_lnames()[0] + " " + o->as<std::string>();
    a->command = c;
  });
  return [a]() {
    std::vector<int> indices = perception::listLabelledFrames(a->data);
    if (indices.empty()) throw std::runtime_error("train segmentation: no frames in '" + a->data + "'");
    std::vector<perception::LabelledFrame> train, validation;
    const size_t held = std::min(indices.size() - 1, static_cast<size_t>(a->validation));
    for (size_t i = 0; i < indices.size(); ++i)
      (i + held >= indices.size() ? validation : train).push_back(perception::loadLabelledFrame(a->data, indices[i]));
    spdlog::info("{} training frames, {} validation frames from {}", train.size(), validation.size(), a->data);

    perception::Segmenter segmenter = perception::Segmenter::untrained(a->network, a->options.seed);
    const int total = a->options.iterations;
    auto bar = [total](int it, double loss) {
      constexpr int kWidth = 40;
      const int filled = total > 0 ? kWidth * it / total : kWidth;
      std::fprintf(stderr, "\r[%s%s] %d/%d loss %.4f", std::string(static_cast<size_t>(filled), '=').c_str(),
                   std::string(static_cast<size_t>(kWidth - filled), ' ').c_str(), it, total, loss);
      std::fflush(stderr);
    };
    nlohmann::json log = nlohmann::json::array();
    auto on_log = [&log](const perception::TrainLogEntry& e) {
      std::string iou;
      for (size_t c = 0; c < e.iou.size(); ++c)
        iou += fmt::format(" {} {:.3f}", perception::classNames()[c], e.iou[c]);
      std::fprintf(stderr, "\n");
      spdlog::info("iteration {} ({:.0f} s): loss {:.4f}, validation IoU{}", e.iteration, e.seconds, e.loss, iou);
      log.push_back({{"iteration", e.iteration}, {"seconds", e.seconds}, {"loss", e.loss}, {"iou", e.iou}});
    };
    const perception::SegmentationTrainResult r =
        perception::trainSegmenter(segmenter, train, validation, a->options, bar, on_log);
    std::fprintf(stderr, "\n");
    if (!r.ok) throw std::runtime_error("train segmentation: " + r.reason);
    const std::filesystem::path parent = std::filesystem::path(a->out).parent_path();
    if (!parent.empty()) makeDirectories(parent.string());
    const std::string provenance = a->command + " (" + std::to_string(train.size()) + " training frames, " +
                                   std::to_string(r.iterations_done) + " iterations, " +
                                   fmt::format("{:.0f}", r.seconds) + " s)";
    perception::saveSegmenter(segmenter, a->out, provenance);
    const std::string log_path = a->log.empty() ? a->out + ".log.json" : a->log;
    writeJson(log_path, {{"command", a->command},
                         {"iterations_done", r.iterations_done},
                         {"seconds", r.seconds},
                         {"threads", a->options.threads},
                         {"classes", perception::classNames()},
                         {"log", log}});
    spdlog::info("{} iterations in {:.0f} s; wrote {} ({} bytes) and {}", r.iterations_done, r.seconds, a->out,
                 std::filesystem::file_size(a->out), log_path);
    return 0;
  };
}

}  // namespace dualpick::eval
