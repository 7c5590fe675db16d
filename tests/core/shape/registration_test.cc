#include "dualpick/core/shape/registration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dualpick/core/shape/gaussian_kernel.h"

namespace dualpick::shape {
namespace {

struct Tolerances {
  double latent;    // in units of the latent's standard deviation
  double position;  // m, the object's origin
  double yaw;       // rad
  double grasp;     // m, worst control pose
};
constexpr Tolerances kFullViewTol{0.3, 0.004, 0.03, 0.006};
// Half views: the fit shrinks the unseen extent a little (sigma stays near the model's point
// spacing, ~4 mm), so looser bounds; measured: 18/20 within 0.1 rad, most grasps within 1 cm.
constexpr Tolerances kHalfViewTol{0.45, 0.006, 0.1, 0.015};
constexpr double kMinSuccessRate = 0.9;
constexpr int kSeeds = 20;
constexpr double kMaxDisplacement = 0.015;  // m, of the synthetic shape space's unit latent

// A hand-made two-dimensional shape space over a can-like ellipsoid (M points, metres): latent 0
// stretches the shape in height, latent 1 makes it wider in x than in y; the fields are smooth
// (kernel-weighted), as CPD's are.
ShapeSpaceModel syntheticModel() {
  ShapeSpaceModel m;
  m.category = "synthetic";
  // An ellipsoidal body and a spout-like bulge towards +x, so that the yaw is well defined.
  const int rings = 20, per_ring = 32, spout = 60;
  m.canonical.resize(rings * per_ring + spout, 3);
  for (int r = 0; r < rings; ++r) {
    const double v = M_PI * (r + 0.5) / rings;
    for (int k = 0; k < per_ring; ++k) {
      const double u = 2.0 * M_PI * k / per_ring;
      m.canonical.row(r * per_ring + k) << 0.09 * std::sin(v) * std::cos(u), 0.07 * std::sin(v) * std::sin(u),
          0.12 - 0.12 * std::cos(v);
    }
  }
  for (int k = 0; k < spout; ++k) {  // a Fibonacci sphere of radius 2.5 cm
    const double z = 1.0 - 2.0 * (k + 0.5) / spout, r = std::sqrt(1.0 - z * z), a = 2.39996 * k;
    m.canonical.row(rings * per_ring + k) << 0.11 + 0.025 * r * std::cos(a), 0.025 * r * std::sin(a), 0.16 + 0.025 * z;
  }
  const Eigen::Index M = m.canonical.rows();
  m.beta = 0.08;
  m.normalisation.mean = m.canonical.colwise().mean().transpose();
  m.normalisation.scale = std::sqrt((m.canonical.rowwise() - m.normalisation.mean.transpose()).rowwise().squaredNorm().mean());
  m.w_mean = Eigen::VectorXd::Zero(3 * M);
  m.w_basis = Eigen::MatrixXd::Zero(3 * M, 2);
  const Eigen::Vector3d c = m.normalisation.mean;
  for (Eigen::Index i = 0; i < M; ++i) {
    const Eigen::Vector3d p = m.canonical.row(i).transpose() - c;
    m.w_basis(3 * i + 2, 0) = 0.02 * p.z();
    m.w_basis(3 * i + 0, 1) = 0.02 * p.x();
    m.w_basis(3 * i + 1, 1) = -0.02 * p.y();
  }
  // Scaled so that a unit latent moves the surface by at most 1.5 cm (G sums many neighbours).
  const Eigen::MatrixXd G = gaussianKernel(m.canonical, m.canonical, m.beta);
  for (int k = 0; k < 2; ++k) {
    Eigen::MatrixXd W(M, 3);
    for (Eigen::Index i = 0; i < M; ++i) W.row(i) = m.w_basis.col(k).segment<3>(3 * i).transpose();
    m.w_basis.col(k) *= kMaxDisplacement / (G * W).rowwise().norm().maxCoeff();
  }
  m.latent_variances = Eigen::Vector2d(1.0, 1.0);
  m.explained_ratio = Eigen::Vector2d(0.6, 0.4);
  // Grasps: both hands at the sides, palms facing in.
  ControlPoses g;
  auto pose = [](double y, double side) {  // palm normal (x) towards the object, fingers (z) up
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear().col(0) = Eigen::Vector3d(0.0, side, 0.0);
    T.linear().col(2) = Eigen::Vector3d::UnitZ();
    T.linear().col(1) = T.linear().col(2).cross(T.linear().col(0));
    T.translation() = Eigen::Vector3d(0.0, y, 0.12);
    return T;
  };
  g.left_pregrasp = pose(0.15, -1.0);
  g.left_grasp = pose(0.07, -1.0);
  g.right_pregrasp = pose(-0.15, 1.0);
  g.right_grasp = pose(-0.07, 1.0);
  // Anchored at the hands' own origins (a zero offset): the test is of registration, not anchors.
  GraspRegression r;
  r.offset = toDescriptor(anchorGrasp(g, g.left_grasp.translation(), g.right_grasp.translation()));
  r.matrix = Eigen::MatrixXd::Zero(r.offset.size(), 2);
  m.grasp_regressions = {r};
  return m;
}

// Random points on the synthetic model's canonical surface (not its sample points: a view never
// sees the model's own points).
Eigen::MatrixXd surfaceSamples(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Eigen::MatrixXd P(n, 3);
  for (int i = 0; i < n; ++i) {
    if (i % 9 == 0) {  // the spout
      const double z = 2.0 * u01(rng) - 1.0, r = std::sqrt(1.0 - z * z), a = 2.0 * M_PI * u01(rng);
      P.row(i) << 0.11 + 0.025 * r * std::cos(a), 0.025 * r * std::sin(a), 0.16 + 0.025 * z;
    } else {
      const double v = std::acos(1.0 - 2.0 * u01(rng)), a = 2.0 * M_PI * u01(rng);
      P.row(i) << 0.09 * std::sin(v) * std::cos(a), 0.07 * std::sin(v) * std::sin(a), 0.12 - 0.12 * std::cos(v);
    }
  }
  return P;
}

Eigen::MatrixXd transformed(const Eigen::Isometry3d& T, const Eigen::MatrixXd& P) {
  return (P * T.linear().transpose()).rowwise() + T.translation().transpose();
}

Eigen::Isometry3d tablePose(double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.9, 0.05, 0.8);
  return T;
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

struct Trial {
  bool latent_ok, pose_ok, grasp_ok;
};

Trial trial(const ShapeSpaceModel& model, unsigned seed, bool partial) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector2d x_true(1.2 * u(rng), 1.2 * u(rng));
  const Eigen::Isometry3d T_true = tablePose(0.3 * u(rng));
  const Eigen::MatrixXd local = model.field(x_true).warpPoints(surfaceSamples(400, rng));
  Eigen::MatrixXd view = transformed(T_true, local);
  if (partial) {  // the side a camera in front sees (a half-space of the object frame)
    std::vector<Eigen::Index> keep;
    for (Eigen::Index i = 0; i < local.rows(); ++i)
      if (local(i, 1) < 0.0) keep.push_back(i);  // a camera on the -y side, spout in view
    Eigen::MatrixXd half(static_cast<Eigen::Index>(keep.size()), 3);
    for (size_t k = 0; k < keep.size(); ++k) half.row(static_cast<Eigen::Index>(k)) = view.row(keep[k]);
    view = half;
  }
  for (Eigen::Index i = 0; i < view.rows(); ++i) view.row(i) += 0.001 * Eigen::RowVector3d(n01(rng), n01(rng), n01(rng));
  Eigen::Isometry3d T_initial = T_true;
  T_initial.linear() = T_true.linear() * Eigen::AngleAxisd(0.2 * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_initial.translation() += Eigen::Vector3d(0.01 * u(rng), 0.01 * u(rng), 0.0);
  const RegistrationResult r = registerView(model, view, T_initial);
  EXPECT_TRUE(r.ok()) << r.reason;
  const ControlPoses truth = model.transferGrasp(x_true);
  double grasp = 0.0;
  const Eigen::Isometry3d* est[] = {&r.grasp_base.left_pregrasp, &r.grasp_base.left_grasp, &r.grasp_base.right_pregrasp,
                                    &r.grasp_base.right_grasp};
  const Eigen::Isometry3d* tru[] = {&truth.left_pregrasp, &truth.left_grasp, &truth.right_pregrasp, &truth.right_grasp};
  for (int k = 0; k < 4; ++k) grasp = std::max(grasp, (est[k]->translation() - (T_true * *tru[k]).translation()).norm());
  const double yaw_error = std::abs(std::remainder(yawOf(r.T_base_object.linear()) - yawOf(T_true.linear()), 2 * M_PI));
  const Tolerances& tol = partial ? kHalfViewTol : kFullViewTol;
  return {(r.latent - x_true).cwiseAbs().maxCoeff() < tol.latent,
          (r.T_base_object.translation() - T_true.translation()).norm() < tol.position && yaw_error < tol.yaw,
          grasp < tol.grasp};
}

void expectRates(bool partial) {
  const ShapeSpaceModel model = syntheticModel();
  int latent = 0, pose = 0, grasp = 0;
  for (int s = 1; s <= kSeeds; ++s) {
    const Trial t = trial(model, static_cast<unsigned>(s), partial);
    latent += t.latent_ok;
    pose += t.pose_ok;
    grasp += t.grasp_ok;
  }
  EXPECT_GE(latent, kMinSuccessRate * kSeeds);
  EXPECT_GE(pose, kMinSuccessRate * kSeeds);
  EXPECT_GE(grasp, kMinSuccessRate * kSeeds);
}

TEST(Registration, RecoversLatentAndPoseOfFullViews) { expectRates(false); }

TEST(Registration, RecoversLatentAndPoseOfHalfViews) { expectRates(true); }

// A view of the lower half of a can says nothing of its top, and the fit slides the shape down
// into the table, its top far below the truth.
constexpr double kTopWithoutPull = 0.015;  // m: without the evidence, at least this far from the truth
constexpr double kPulledErrorShare = 0.5;  // with it, at most this share of that error left
constexpr double kMinPulledRate = 0.8;     // of the seeds (measured: free space 17/20, unseen 18/20)
constexpr double kPullWeight = 1.0;        // registration.free_space_weight and unseen_weight

struct HalfView {
  Eigen::MatrixXd view;        // the observed lower part, base frame
  Eigen::MatrixXd true_shape;  // the whole true shape, base frame
  Eigen::MatrixXd unseen;      // true surface points of the upper part, base frame
  Eigen::Isometry3d T_true;
  double top = 0.0, bottom = 0.0;
};

HalfView halfView(const ShapeSpaceModel& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector2d x_true(-2.5, 0.5 * u(rng));
  HalfView h;
  h.T_true = tablePose(0.3 * u(rng));
  const Eigen::MatrixXd local = model.field(x_true).warpPoints(surfaceSamples(400, rng));
  h.true_shape = transformed(h.T_true, model.field(x_true).warpPoints(model.canonical));
  h.top = h.true_shape.col(2).maxCoeff();
  h.bottom = h.true_shape.col(2).minCoeff();
  std::vector<Eigen::Index> keep, hidden;
  for (Eigen::Index i = 0; i < local.rows(); ++i) (local(i, 2) < 0.1 ? keep : hidden).push_back(i);
  const Eigen::MatrixXd all = transformed(h.T_true, local);
  h.view.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (size_t k = 0; k < keep.size(); ++k)
    h.view.row(static_cast<Eigen::Index>(k)) = all.row(keep[k]) + 0.001 * Eigen::RowVector3d(n01(rng), n01(rng), n01(rng));
  h.unseen.resize(static_cast<Eigen::Index>(hidden.size()), 3);
  for (size_t k = 0; k < hidden.size(); ++k) h.unseen.row(static_cast<Eigen::Index>(k)) = all.row(hidden[k]);
  return h;
}

struct TopError {
  double without_pull, with_pull;
};

// (a) The free-space pull: every model point below the table or above the true top moved back
// onto them (as the camera's view of the table and of the empty space above the can would).
TopError freeSpaceTopErrors(const ShapeSpaceModel& model, unsigned seed) {
  const HalfView h = halfView(model, seed);
  FreeSpacePull pull;
  pull.targets = [top = h.top, bottom = h.bottom](const Eigen::MatrixXd& points, Eigen::MatrixXd& targets,
                                                 std::vector<char>& seen) {
    for (Eigen::Index m = 0; m < points.rows(); ++m)
      if (points(m, 2) > top || points(m, 2) < bottom) {
        targets(m, 2) = std::clamp(points(m, 2), bottom, top);
        seen[static_cast<std::size_t>(m)] = 1;
      }
  };
  RegistrationOptions o;
  o.free_space_weight = kPullWeight;
  const RegistrationResult plain = registerView(model, h.view, h.T_true, o);
  const RegistrationResult pulled = registerView(model, h.view, h.T_true, o, ViewEvidence{pull, {}});
  EXPECT_TRUE(plain.ok() && pulled.ok());
  return {plain.shape_base.col(2).maxCoeff() - h.top, pulled.shape_base.col(2).maxCoeff() - h.top};
}

// (b) Unseen sight lines: a camera level with the can's top, its rays through the upper part's
// surface (the pixels the depth image left empty), running on past it. (From above, the lines
// alone would not bound the top: a taller shape touches them all too; the free-space pull does.)
TopError unseenTopErrors(const ShapeSpaceModel& model, unsigned seed) {
  const HalfView h = halfView(model, seed);
  UnseenRays rays;
  rays.origin_base = Eigen::Vector3d(h.T_true.translation().x() - 0.6, h.T_true.translation().y() + 0.05, h.top);
  rays.ends_base = ((h.unseen.rowwise() - rays.origin_base.transpose()) * 3.0).rowwise() + rays.origin_base.transpose();
  RegistrationOptions o;
  o.unseen_weight = kPullWeight;
  const RegistrationResult plain = registerView(model, h.view, h.T_true, o);
  const RegistrationResult pulled = registerView(model, h.view, h.T_true, o, ViewEvidence{{}, rays});
  EXPECT_TRUE(plain.ok() && pulled.ok());
  EXPECT_GT(pulled.unseen_pulled, 0);
  return {plain.shape_base.col(2).maxCoeff() - h.top, pulled.shape_base.col(2).maxCoeff() - h.top};
}

void expectTopRecovered(TopError (*errors)(const ShapeSpaceModel&, unsigned)) {
  const ShapeSpaceModel model = syntheticModel();
  int without = 0, with = 0;
  for (int s = 1; s <= kSeeds; ++s) {
    const TopError e = errors(model, static_cast<unsigned>(s));
    without += std::abs(e.without_pull) > kTopWithoutPull;
    with += std::abs(e.with_pull) < kPulledErrorShare * std::abs(e.without_pull);
  }
  EXPECT_GE(without, kMinSuccessRate * kSeeds);
  EXPECT_GE(with, kMinPulledRate * kSeeds);
}

TEST(Registration, FreeSpacePullKeepsTheUnseenTopOutOfEmptySpace) { expectTopRecovered(freeSpaceTopErrors); }

TEST(Registration, UnseenSightLinesPutTheUnseenTopWhereTheyRun) { expectTopRecovered(unseenTopErrors); }

TEST(Registration, UnseenSightLinesNeedFiniteRows) {
  const ShapeSpaceModel model = syntheticModel();
  const Eigen::MatrixXd view = transformed(tablePose(0.0), model.canonical);
  UnseenRays rays;
  rays.ends_base = Eigen::MatrixXd::Constant(2, 3, std::nan(""));
  RegistrationOptions o;
  o.unseen_weight = 1.0;
  EXPECT_NE(registerView(model, view, tablePose(0.0), o, ViewEvidence{{}, rays}).reason.find("unseen"), std::string::npos);
  o.unseen_weight = -1.0;
  rays.ends_base.setZero();
  EXPECT_NE(registerView(model, view, tablePose(0.0), o, ViewEvidence{{}, rays}).reason.find("unseen_weight"), std::string::npos);
}

TEST(Registration, NoPullAtWeightZero) {
  const ShapeSpaceModel model = syntheticModel();
  const Eigen::MatrixXd view = transformed(tablePose(0.0), model.canonical);
  FreeSpacePull pull;
  pull.targets = [](const Eigen::MatrixXd& points, Eigen::MatrixXd& targets, std::vector<char>& seen) {
    for (Eigen::Index m = 0; m < points.rows(); ++m) {
      targets(m, 2) -= 0.05;
      seen[static_cast<std::size_t>(m)] = 1;
    }
  };
  RegistrationOptions o;
  o.free_space_weight = 0.0;
  const RegistrationResult off = registerView(model, view, tablePose(0.0), o, ViewEvidence{pull, {}});
  const RegistrationResult none = registerView(model, view, tablePose(0.0), o);
  EXPECT_EQ(off.seen_through, 0);
  EXPECT_TRUE(off.shape_base.isApprox(none.shape_base));
  o.free_space_weight = -1.0;
  EXPECT_NE(registerView(model, view, tablePose(0.0), o, ViewEvidence{pull, {}}).reason.find("free_space_weight"), std::string::npos);
}

TEST(Registration, BadInputNamesIt) {
  const ShapeSpaceModel model = syntheticModel();
  const Eigen::Isometry3d T = tablePose(0.0);
  EXPECT_NE(registerView(model, Eigen::MatrixXd(2, 3), T).reason.find("points"), std::string::npos);
  Eigen::MatrixXd nan_view = transformed(T, model.canonical);
  nan_view(3, 1) = std::nan("");
  EXPECT_NE(registerView(model, nan_view, T).reason.find("non-finite"), std::string::npos);
  RegistrationOptions o;
  o.yaw_starts.clear();
  const auto r = registerView(model, transformed(T, model.canonical), T, o);
  EXPECT_EQ(r.status, RegistrationStatus::kInvalidInput);
  EXPECT_NE(r.reason.find("yaw_starts"), std::string::npos);
  ShapeSpaceModel broken = model;
  broken.w_basis.conservativeResize(10, 2);
  EXPECT_NE(registerView(broken, transformed(T, model.canonical), T).reason.find("model"), std::string::npos);
}

}  // namespace
}  // namespace dualpick::shape
