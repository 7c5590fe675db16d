#include "dualpick/sim/offscreen_context.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>

namespace dualpick::sim {
namespace {

std::atomic<long> contexts_live{0}, contexts_made{0}, render_live{0}, render_made{0};

}  // namespace

GlCounts glCounts() { return {contexts_live.load(), contexts_made.load(), render_live.load(), render_made.load()}; }

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // RGBA, OSMesa's default frame buffer
};

OffscreenContext::OffscreenContext(int width, int height) : impl_(new Impl), width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("OffscreenContext: size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be positive");
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!impl_->context)
    throw std::runtime_error("OffscreenContext: OSMesaCreateContextExt(RGBA, depth 24, stencil 8) failed");
  impl_->buffer.assign(static_cast<size_t>(width) * static_cast<size_t>(height) * 4, 0);
  try {
    makeCurrent();
  } catch (...) {
    OSMesaDestroyContext(impl_->context);
    throw;
  }
  ++contexts_live;
  ++contexts_made;
}

OffscreenContext::~OffscreenContext() {
  if (impl_ && impl_->context) {
    if (OSMesaGetCurrentContext() == impl_->context) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(impl_->context);
    --contexts_live;
  }
}

std::shared_ptr<OffscreenContext> OffscreenContext::thisThread() {
  constexpr int kSide = 16;  // the default frame buffer is never drawn to (see the header)
  thread_local std::shared_ptr<OffscreenContext> context;
  if (!context) context = std::make_shared<OffscreenContext>(kSide, kSide);
  context->makeCurrent();
  return context;
}

void OffscreenContext::makeCurrent() {
  if (OSMesaGetCurrentContext() == impl_->context) return;
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("OffscreenContext: OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
                             std::to_string(height_) + " buffer");
}

RenderContext::RenderContext(const mjModel* model, int min_width, int min_height, int max_geom, const RenderBuffer& buffer)
    : model_(model) {
  if (!model) throw std::invalid_argument("RenderContext: model is null");
  if (min_width <= 0 || min_height <= 0)
    throw std::invalid_argument("RenderContext: image size " + std::to_string(min_width) + "x" +
                                std::to_string(min_height) + " must be positive");
  if (!OSMesaGetCurrentContext())
    throw std::runtime_error("RenderContext: no OpenGL context is current (create an OffscreenContext first)");
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(model, &scene_, max_geom);

  // A shallow copy of the model struct: same arrays, larger off-screen size where needed.
  mjModel sized = *model;
  sized.vis.global.offwidth = std::max(model->vis.global.offwidth, min_width);
  sized.vis.global.offheight = std::max(model->vis.global.offheight, min_height);
  if (buffer.exact) {
    sized.vis.global.offwidth = min_width;
    sized.vis.global.offheight = min_height;
  }
  if (buffer.samples >= 0) sized.vis.quality.offsamples = buffer.samples;
  mjr_makeContext(&sized, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < min_width || context_.offHeight < min_height) {
    const std::string got = std::to_string(context_.offWidth) + "x" + std::to_string(context_.offHeight);
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw std::runtime_error("RenderContext: MuJoCo could not make a " + std::to_string(min_width) + "x" +
                             std::to_string(min_height) + " off-screen buffer (got " + got + ")");
  }
  ++render_live;
  ++render_made;
}

RenderContext::~RenderContext() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  --render_live;
}

}  // namespace dualpick::sim
