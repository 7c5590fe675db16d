// MuJoCo's fatal errors reach C++ as MujocoError instead of ending the process.
#include "dualpick/sim/mujoco_errors.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <string>

#include "dualpick/sim/mujoco_handles.h"

namespace dualpick::sim {
namespace {

TEST(MujocoErrorsTest, AFatalErrorThrowsWithItsMessage) {
  installMujocoErrorHandlers();
  try {
    mju_error("provoked by the test");
    FAIL() << "mju_error returned";
  } catch (const MujocoError& e) {
    EXPECT_EQ(std::string(e.what()), "MuJoCo: provoked by the test");
  }
}

TEST(MujocoErrorsTest, AStepBeyondTheStackThrowsAndTheProcessGoesOn) {
  // A stack too small for one step (the compiler steps the model with its own, so shrink it
  // after): MuJoCo's own error, from inside mj_step.
  const ModelPtr model = loadModelFromXmlString(
      "<mujoco><worldbody><body><freejoint/><geom size=\"0.1\"/></body>"
      "<geom type=\"plane\" size=\"1 1 0.1\"/></worldbody></mujoco>",
      "tiny stack");
  model->nstack = 16;
  const DataPtr data = makeData(model.get());
  try {
    mj_step(model.get(), data.get());
    FAIL() << "mj_step returned";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("tack"), std::string::npos) << e.what();  // "Stack overflow"
  }
  // A model with room steps on in the same process.
  const ModelPtr roomy = loadModelFromXmlString(
      "<mujoco><worldbody><body><freejoint/><geom size=\"0.1\"/></body></worldbody></mujoco>", "roomy");
  const DataPtr d = makeData(roomy.get());
  for (int k = 0; k < 10; ++k) mj_step(roomy.get(), d.get());
  EXPECT_GT(d->time, 0.0);
}

TEST(MujocoErrorsTest, WarningsDoNotThrow) {
  installMujocoErrorHandlers();
  EXPECT_NO_THROW(mju_warning("a warning from the test"));
}

}  // namespace
}  // namespace dualpick::sim
