// Tests of the headless OpenGL contexts: one per thread, reused by the thread's renderers.
#include "dualpick/sim/offscreen_context.h"

#include <GL/osmesa.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

#include "dualpick/sim/mujoco_handles.h"

namespace dualpick::sim {
namespace {

TEST(OffscreenContext, AThreadGetsItsOwnContextAgainAndAnotherThreadAnother) {
  const std::shared_ptr<OffscreenContext> a = OffscreenContext::thisThread();
  const std::shared_ptr<OffscreenContext> b = OffscreenContext::thisThread();
  EXPECT_EQ(a.get(), b.get());
  std::shared_ptr<OffscreenContext> elsewhere;
  std::thread([&] { elsewhere = OffscreenContext::thisThread(); }).join();
  ASSERT_NE(elsewhere, nullptr);
  EXPECT_NE(elsewhere.get(), a.get());
}

TEST(OffscreenContext, ThisThreadMakesItsContextCurrentAgain) {
  const std::shared_ptr<OffscreenContext> shared = OffscreenContext::thisThread();
  const OSMesaContext mine = OSMesaGetCurrentContext();
  {
    OffscreenContext own(8, 8);  // another context, current now
    EXPECT_NE(OSMesaGetCurrentContext(), mine);
    OffscreenContext::thisThread();
    EXPECT_EQ(OSMesaGetCurrentContext(), mine);
  }
}

TEST(OffscreenContext, ANonPositiveSizeIsRefused) {
  EXPECT_THROW(OffscreenContext(0, 4), std::invalid_argument);
  EXPECT_THROW(OffscreenContext(4, -1), std::invalid_argument);
}

TEST(RenderContext, ARenderContextNeedsACurrentContextAndAModel) {
  const ModelPtr model = loadModelFromXmlString("<mujoco><worldbody><geom size=\"0.1\"/></worldbody></mujoco>", "one_sphere");
  OffscreenContext::thisThread();
  EXPECT_THROW(RenderContext(nullptr, 16, 16), std::invalid_argument);
  const RenderContext ctx(model.get(), 64, 48, 100, RenderBuffer::sensor());
  EXPECT_EQ(ctx.bufferWidth(), 64);
  EXPECT_EQ(ctx.bufferHeight(), 48);
}

TEST(GlCounts, ContextsAreCountedWhileTheyLiveAndWhenMade) {
  const ModelPtr model = loadModelFromXmlString("<mujoco><worldbody><geom size=\"0.1\"/></worldbody></mujoco>", "one_sphere");
  const GlCounts before = glCounts();
  {
    OffscreenContext own(8, 8);
    const RenderContext render(model.get(), 16, 16, 100, RenderBuffer::sensor());
    const GlCounts during = glCounts();
    EXPECT_EQ(during.contexts_live, before.contexts_live + 1);
    EXPECT_EQ(during.render_live, before.render_live + 1);
  }
  const GlCounts after = glCounts();
  EXPECT_EQ(after.contexts_live, before.contexts_live);
  EXPECT_EQ(after.render_live, before.render_live);
  EXPECT_EQ(after.contexts_made, before.contexts_made + 1);
  EXPECT_EQ(after.render_made, before.render_made + 1);
  EXPECT_THROW(OffscreenContext(0, 4), std::invalid_argument);  // a refused one is not counted
  EXPECT_EQ(glCounts().contexts_made, after.contexts_made);
}

}  // namespace
}  // namespace dualpick::sim
