// Headless OpenGL for MuJoCo rendering. One context per thread: an OffscreenContext (and every
// RenderContext made in it) is owned by one object and used from one thread at a time; call
// makeCurrent() before rendering when a thread holds several. Not copyable, not movable.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

namespace dualpick::sim {

// How many OSMesa contexts (OffscreenContext) and MuJoCo render contexts (RenderContext) exist
// now and were ever made in this process: what a long batch shows to be flat (scripts/soak.sh).
struct GlCounts {
  long contexts_live = 0, contexts_made = 0;
  long render_live = 0, render_made = 0;
};
GlCounts glCounts();

// An OSMesa context (RGBA, 24-bit depth, 8-bit stencil) rendering into its own pixel buffer of
// width x height. Made current on construction. Throws std::runtime_error when OSMesa fails and
// std::invalid_argument for a non-positive size. MuJoCo renders into its own off-screen buffer
// (mjFB_OFFSCREEN), so that size need not be the images'.
class OffscreenContext {
 public:
  OffscreenContext(int width, int height);
  // The calling thread's context, made on its first call and kept until the thread ends (and
  // while a holder keeps it). Software GL compiles its shaders and builds its state per context:
  // mjr_makeContext and the first frame of a pick world are several times slower in a new
  // context than in one that rendered before, and a batch's worker builds a world per trial.
  // Made current before it is returned.
  static std::shared_ptr<OffscreenContext> thisThread();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  // Makes this context current in the calling thread; throws std::runtime_error on failure.
  void makeCurrent();
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
};

// MuJoCo's visualisation state for one mjModel: mjvScene, mjvOption and an mjrContext whose
// off-screen buffer is at least min_width x min_height. The model is taken const: when its
// vis.global.offwidth/offheight are too small, mjr_makeContext is given a by-value copy of the
// mjModel struct with a larger off-screen size (the copy shares the model's arrays and is read
// only during the call), so the caller's model is never modified. The OpenGL context that is
// current at construction must be current whenever this object is used and when it is destroyed.
// The model must outlive this object.
//
// A sensor passes its own buffer (RenderBuffer::sensor): exactly its size and no multisampling.
// mjr_makeContext is then markedly faster for a pick world (software GL, built once per trial),
// and a depth camera's pixels are not blended at the edges anyway.
struct RenderBuffer {
  int samples = -1;    // multisampling; -1: the model's vis.quality.offsamples
  bool exact = false;  // the off-screen buffer exactly min_width x min_height (not the model's if larger)
  static RenderBuffer sensor() { return {0, true}; }
};

class RenderContext {
 public:
  RenderContext(const mjModel* model, int min_width, int min_height, int max_geom = 10000,
                const RenderBuffer& buffer = {});
  ~RenderContext();
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;

  const mjModel* model() const { return model_; }
  mjvScene& scene() { return scene_; }
  mjvOption& option() { return option_; }
  mjrContext& context() { return context_; }
  int bufferWidth() const { return context_.offWidth; }
  int bufferHeight() const { return context_.offHeight; }

 private:
  const mjModel* model_;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
};

}  // namespace dualpick::sim
