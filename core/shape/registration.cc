#include "dualpick/core/shape/registration.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "dualpick/core/shape/gaussian_kernel.h"

namespace dualpick::shape {

const char* toString(RegistrationStatus status) {
  switch (status) {
    case RegistrationStatus::kConverged: return "converged";
    case RegistrationStatus::kMaxIterations: return "max iterations";
    case RegistrationStatus::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

namespace {

// The deformed canonical shape as a linear function of the latent: Y(x) = P0 + sum_k x_k B_k.
struct LinearShape {
  Eigen::MatrixXd P0;              // M x 3
  std::vector<Eigen::MatrixXd> B;  // q of M x 3
  Eigen::MatrixXd at(const Eigen::VectorXd& x) const {
    Eigen::MatrixXd Y = P0;
    for (size_t k = 0; k < B.size(); ++k) Y += x[static_cast<Eigen::Index>(k)] * B[k];
    return Y;
  }
};

LinearShape linearShape(const ShapeSpaceModel& model) {
  const Eigen::MatrixXd G = gaussianKernel(model.canonical, model.canonical, model.beta);
  auto unflatten = [](const Eigen::VectorXd& w) {
    Eigen::MatrixXd W(w.size() / 3, 3);
    for (Eigen::Index m = 0; m < W.rows(); ++m) W.row(m) = w.segment<3>(3 * m).transpose();
    return W;
  };
  LinearShape s;
  s.P0 = model.canonical + G * unflatten(model.w_mean);
  for (int k = 0; k < model.latentDimension(); ++k) s.B.push_back(G * unflatten(model.w_basis.col(k)));
  return s;
}

Eigen::Matrix3d yawRotation(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

struct Start {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::VectorXd x;
  double sigma2 = 0.0;
  int iterations = 0;
  int seen_through = 0;
  int unseen_pulled = 0;
  bool converged = false;
  double energy = std::numeric_limits<double>::infinity();
};

// Posteriors (N x M) of the mixture: CPD's direction (each observed point explained by the model
// points, rows normalised) weighted by observation_weight, plus Eq. 12's direction as printed
// (each model point explained by the observed points, columns normalised) weighted by
// model_weight; each with CPD's uniform outlier term.
// exp(-d^2 / (2 sigma^2)) with the exponent floored: exp(-60) ~ 1e-26 is nothing against a
// mixture's other terms, and the floor keeps denormal numbers (30x slower arithmetic) out.
// Most entries of a fit sit at the floor once sigma has shrunk: only the others go through exp,
// packed into one array (the same vectorised exp, so the same values as exponentiating the whole
// matrix).
// D2: squaredDistances(observed, placed model), N x M.
Eigen::MatrixXd kernel(const Eigen::MatrixXd& D2, double sigma2) {
  constexpr double kMinExponent = -60.0;
  static const double kFloor = Eigen::Array2d::Constant(kMinExponent).exp()[0];
  Eigen::MatrixXd K = (-D2.array() / (2.0 * sigma2)).matrix();
  const Eigen::Index size = K.size();
  double* k = K.data();
  // Branch-free compaction of the live entries (above the floor) and their indices.
  Eigen::Array<Eigen::Index, Eigen::Dynamic, 1> live(size + 1);  // not zeroed: written before read
  Eigen::ArrayXd packed(size + 1);
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < size; ++i) {
    live[n] = i;
    packed[n] = k[i];
    n += k[i] > kMinExponent ? 1 : 0;
    k[i] = kFloor;
  }
  if (n % 2 == 1) {  // even: every entry takes the packet path; the padding goes nowhere
    packed[n] = kMinExponent;
    live[n++] = size;
  }
  packed.head(n) = packed.head(n).exp();
  for (Eigen::Index j = 0; j < n; ++j)
    if (live[j] < size) k[live[j]] = packed[j];
  return K;
}

Eigen::MatrixXd posteriors(const Eigen::MatrixXd& D2, double sigma2, const RegistrationOptions& o) {
  const Eigen::MatrixXd K = kernel(D2, sigma2);
  const double N = static_cast<double>(D2.rows()), M = static_cast<double>(D2.cols());
  const double uniform = std::pow(2.0 * M_PI * sigma2, 1.5) * o.outlier_weight / (1.0 - o.outlier_weight);
  Eigen::MatrixXd P;  // one of the weights is > 0 (invalidInput)
  if (o.observation_weight > 0.0) {
    const Eigen::VectorXd denom = K.rowwise().sum().array() + uniform * M / N;
    P = o.observation_weight * (K.array().colwise() / denom.array()).matrix();
  }
  if (o.model_weight > 0.0) {
    const Eigen::RowVectorXd denom = K.colwise().sum().array() + uniform * N / M;
    const Eigen::MatrixXd Pm = o.model_weight * (K.array().rowwise() / denom.array()).matrix();
    if (P.size() == 0) P = Pm;
    else P += Pm;
  }
  return P;
}

// Negative log-likelihood at a fixed sigma, both directions with their weights, per point (the
// common yardstick of the starts).
double selectionEnergy(const Eigen::MatrixXd& D2, double sigma, const RegistrationOptions& o) {
  const Eigen::MatrixXd K = kernel(D2, sigma * sigma);
  double e = 0.0;
  if (o.observation_weight > 0.0) e -= o.observation_weight * (K.rowwise().mean().array() + 1e-300).log().mean();
  if (o.model_weight > 0.0) e -= o.model_weight * (K.colwise().mean().array() + 1e-300).log().mean();
  return e;
}

Start initialStart(const LinearShape& shape, double yaw0, double scale2, const RegistrationOptions& o) {
  Start s;
  s.R = yawRotation(yaw0);
  s.x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(shape.B.size()));
  s.sigma2 = o.sigma2_init * scale2;
  return s;
}

// Runs EM iterations on `s` until it converges or has done `until` iterations in all.
// The view's evidence (registerView's), with the initial pose that maps the registration's
// object frame into the base frame, and the unseen sight lines in that object frame.
struct EvidenceView {
  const FreeSpacePull* pull = nullptr;
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();
  Eigen::Vector3d unseen_origin = Eigen::Vector3d::Zero();
  Eigen::MatrixXd unseen_ends = Eigen::MatrixXd(0, 3);
};

// Adds the free-space pull to the M-step's masses and (unnormalised) targets, object frame.
int addFreeSpacePull(const EvidenceView& view, const Eigen::MatrixXd& placed, double weight, Eigen::VectorXd& mass,
                     Eigen::MatrixXd& targets) {
  const Eigen::Isometry3d& T = view.T_base_object;
  const Eigen::MatrixXd base = (placed * T.linear().transpose()).rowwise() + T.translation().transpose();
  Eigen::MatrixXd pulled_base = base;
  std::vector<char> seen(static_cast<std::size_t>(placed.rows()), 0);
  view.pull->targets(base, pulled_base, seen);
  const Eigen::Isometry3d T_object_base = T.inverse();
  int count = 0;
  for (Eigen::Index m = 0; m < placed.rows(); ++m) {
    if (!seen[static_cast<std::size_t>(m)]) continue;
    mass[m] += weight;
    targets.row(m) += weight * (T_object_base * Eigen::Vector3d(pulled_base.row(m).transpose())).transpose();
    ++count;
  }
  return count;
}

// Adds each unseen sight line's pull on its nearest model point (object frame) to the M-step.
int addUnseenPull(const EvidenceView& view, const Eigen::MatrixXd& placed, double weight, double max_pull,
                  Eigen::VectorXd& mass, Eigen::MatrixXd& targets) {
  const Eigen::RowVector3d a = view.unseen_origin.transpose();
  const Eigen::MatrixXd rel = placed.rowwise() - a;
  int count = 0;
  for (Eigen::Index r = 0; r < view.unseen_ends.rows(); ++r) {
    const Eigen::RowVector3d d = view.unseen_ends.row(r) - a;
    const double len2 = d.squaredNorm();
    if (!(len2 > 0.0)) continue;
    const Eigen::VectorXd t = ((rel * d.transpose()) / len2).cwiseMax(0.0).cwiseMin(1.0);
    const Eigen::VectorXd dist2 = (rel - t * d).rowwise().squaredNorm();
    Eigen::Index m = 0;
    if (!(dist2.minCoeff(&m) <= max_pull * max_pull)) continue;
    mass[m] += weight;
    targets.row(m) += weight * (a + t[m] * d);
    ++count;
  }
  return count;
}

void iterate(Start& s, int until, const LinearShape& shape, const Eigen::MatrixXd& O, const Eigen::VectorXd& inv_var,
             double scale2, const RegistrationOptions& o, const EvidenceView& evidence) {
  const int q = static_cast<int>(shape.B.size());
  const int nr = o.yaw_only ? 1 : 3;
  const int dim = nr + 3 + q;
  const Eigen::Index M = shape.P0.rows();
  const double sigma2_min = o.sigma2_min * scale2;
  Eigen::MatrixXd Y = shape.at(s.x);
  auto placed = [&](const Eigen::MatrixXd& Ym) {
    return Eigen::MatrixXd((Ym * s.R.transpose()).rowwise() + s.t.transpose());
  };
  // The M-step's Jacobian of all model points stacked (3M x dim, rows 3m + d) and the weights.
  Eigen::MatrixXd J(3 * M, dim);
  Eigen::VectorXd weight3(3 * M), e(3 * M);
  // Squared distances at the current iterate: the E-step, the sigma update and the selection
  // energy share them.
  Eigen::MatrixXd D2 = squaredDistances(O, placed(Y));
  for (; !s.converged && s.iterations < until; ++s.iterations) {
    const Eigen::MatrixXd P = posteriors(D2, s.sigma2, o);
    Eigen::VectorXd mass = P.colwise().sum().transpose();  // per model point
    Eigen::MatrixXd targets = P.transpose() * O;           // M x 3, unnormalised
    const double Np = mass.sum();
    if (!(Np > 1e-12)) break;  // nothing explained: keep the last iterate
    if (evidence.pull && o.free_space_weight > 0.0)
      s.seen_through = addFreeSpacePull(evidence, placed(Y), o.free_space_weight * Np / static_cast<double>(M), mass, targets);
    if (evidence.unseen_ends.rows() > 0 && o.unseen_weight > 0.0)
      s.unseen_pulled = addUnseenPull(evidence, placed(Y), o.unseen_weight * Np / static_cast<double>(O.rows()),
                                      o.unseen_max_pull, mass, targets);
    for (Eigen::Index m = 0; m < M; ++m) weight3.segment<3>(3 * m).setConstant(mass[m]);
    for (int step = 0; step < o.gauss_newton_steps; ++step) {
      const Eigen::MatrixXd Yr = Y * s.R.transpose();
      for (Eigen::Index m = 0; m < M; ++m) {
        const Eigen::Vector3d y = Yr.row(m).transpose();
        const double sm = mass[m];
        e.segment<3>(3 * m) = sm > 1e-12 ? Eigen::Vector3d(targets.row(m).transpose() / sm - (y + s.t)) : Eigen::Vector3d::Zero();
        auto rows = J.middleRows<3>(3 * m);
        if (o.yaw_only) {
          rows.col(0) = Eigen::Vector3d(-y.y(), y.x(), 0.0);  // d(Rz(a) y)/da
        } else {
          rows.col(0) = Eigen::Vector3d(0.0, -y.z(), y.y());  // -[y]x: d(exp(d) y)/dd
          rows.col(1) = Eigen::Vector3d(y.z(), 0.0, -y.x());
          rows.col(2) = Eigen::Vector3d(-y.y(), y.x(), 0.0);
        }
        rows.middleCols<3>(nr).setIdentity();
      }
      for (int k = 0; k < q; ++k) {
        const Eigen::MatrixXd BR = shape.B[static_cast<size_t>(k)] * s.R.transpose();  // M x 3
        for (Eigen::Index m = 0; m < M; ++m) J.block<3, 1>(3 * m, nr + 3 + k) = BR.row(m).transpose();
      }
      const Eigen::MatrixXd WJ = weight3.asDiagonal() * J;
      Eigen::MatrixXd H = (J.transpose() * WJ) / s.sigma2;
      Eigen::VectorXd g = (WJ.transpose() * e) / s.sigma2;
      // The prior counts like latent_prior * Np observed points, so it keeps its weight as
      // sigma shrinks (a fixed weight vanishes against the 1/sigma^2 data term).
      const double prior = o.latent_prior * Np;
      for (int k = 0; k < q; ++k) {
        H(nr + 3 + k, nr + 3 + k) += prior * inv_var[k];
        g[nr + 3 + k] -= prior * inv_var[k] * s.x[k];
      }
      const Eigen::VectorXd delta = H.ldlt().solve(g);
      if (!delta.allFinite()) break;
      const Eigen::Vector3d rot = o.yaw_only ? Eigen::Vector3d(0.0, 0.0, delta[0]) : Eigen::Vector3d(delta.head<3>());
      if (rot.norm() > 0.0) s.R = Eigen::AngleAxisd(rot.norm(), rot.normalized()).toRotationMatrix() * s.R;
      s.t += delta.segment<3>(nr);
      s.x += delta.tail(q);
      // Inside the training distribution: the fields are only meaningful near it, and off the
      // surface (the pre-grasps) an extrapolated field folds.
      for (int k = 0; k < q; ++k) {
        const double bound = o.max_latent_sigmas / std::sqrt(inv_var[k]);
        s.x[k] = std::clamp(s.x[k], -bound, bound);
      }
      Y = shape.at(s.x);
    }
    // sigma^2 as in CPD: the posterior-weighted mean squared residual.
    D2 = squaredDistances(O, placed(Y));
    const double next = std::max(sigma2_min, (P.array() * D2.array()).sum() / (3.0 * Np));
    const bool done = std::abs(next - s.sigma2) <= o.tolerance * s.sigma2;
    s.sigma2 = next;
    if (done) {
      s.converged = true;
      ++s.iterations;
      break;
    }
  }
  s.energy = selectionEnergy(D2, o.selection_sigma, o);
}

std::string invalidInput(const ShapeSpaceModel& model, const Eigen::MatrixXd& observed,
                         const Eigen::Isometry3d& T0, const RegistrationOptions& o) {
  if (model.canonical.rows() == 0 || model.canonical.cols() != 3) return "model: no canonical cloud";
  if (model.w_basis.rows() != 3 * model.canonical.rows() || model.w_mean.size() != 3 * model.canonical.rows())
    return "model: latent basis does not match the canonical cloud";
  if (model.latent_variances.size() != model.latentDimension()) return "model: latent_variances size";
  if (observed.cols() != 3) return "observed cloud must have 3 columns";
  if (observed.rows() < 3) return "observed cloud has " + std::to_string(observed.rows()) + " points (needs >= 3)";
  if (!observed.allFinite()) return "observed cloud has non-finite points";
  if (!T0.matrix().allFinite()) return "initial pose is not finite";
  if (!(o.sigma2_init > 0.0) || !(o.sigma2_min > 0.0)) return "options: sigma2_init and sigma2_min must be > 0";
  if (!(o.outlier_weight >= 0.0 && o.outlier_weight < 1.0)) return "options: outlier_weight must be in [0, 1)";
  if (!(o.observation_weight >= 0.0) || !(o.model_weight >= 0.0) || !(o.observation_weight + o.model_weight > 0.0))
    return "options: observation_weight and model_weight must be >= 0, not both 0";
  if (o.max_iterations < 1 || o.gauss_newton_steps < 1 || o.screen_iterations < 1)
    return "options: max_iterations, screen_iterations and gauss_newton_steps must be >= 1";
  if (o.yaw_starts.empty()) return "options: yaw_starts is empty";
  if (o.max_observed_points < 3) return "options: max_observed_points must be >= 3";
  if (!(o.selection_sigma > 0.0) || !(o.latent_prior >= 0.0)) return "options: selection_sigma > 0, latent_prior >= 0";
  if (!(o.max_latent_sigmas > 0.0)) return "options: max_latent_sigmas must be > 0";
  if (!(o.free_space_weight >= 0.0)) return "options: free_space_weight must be >= 0";
  if (!(o.unseen_weight >= 0.0) || !(o.unseen_max_pull > 0.0))
    return "options: unseen_weight must be >= 0 and unseen_max_pull > 0";
  return {};
}

}  // namespace

RegistrationResult registerView(const ShapeSpaceModel& model, const Eigen::MatrixXd& observed_base,
                                const Eigen::Isometry3d& T_base_object_initial, const RegistrationOptions& options,
                                const ViewEvidence& evidence) {
  const auto t0 = std::chrono::steady_clock::now();
  RegistrationResult result;
  if (auto r = invalidInput(model, observed_base, T_base_object_initial, options); !r.empty()) {
    result.reason = r;
    return result;
  }
  // The view in the initial object frame, evenly subsampled.
  const Eigen::Isometry3d T_object_base = T_base_object_initial.inverse();
  const Eigen::Index n_all = observed_base.rows();
  const Eigen::Index n = std::min<Eigen::Index>(n_all, options.max_observed_points);
  Eigen::MatrixXd O(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index src = (i * n_all) / n;
    O.row(i) = (T_object_base * Eigen::Vector3d(observed_base.row(src).transpose())).transpose();
  }
  const LinearShape shape = linearShape(model);
  Eigen::VectorXd inv_var = model.latent_variances.cwiseMax(1e-12).cwiseInverse();
  const double scale2 = model.normalisation.scale * model.normalisation.scale;
  EvidenceView view{evidence.free_space ? &evidence.free_space : nullptr, T_base_object_initial};
  if (!evidence.unseen.empty()) {
    if (evidence.unseen.ends_base.cols() != 3 || !evidence.unseen.ends_base.allFinite() ||
        !evidence.unseen.origin_base.allFinite()) {
      result.reason = "unseen sight lines must be finite R x 3";
      return result;
    }
    view.unseen_origin = T_object_base * evidence.unseen.origin_base;
    view.unseen_ends = ((evidence.unseen.ends_base * T_object_base.linear().transpose()).rowwise() +
                        T_object_base.translation().transpose());
  }

  // Every start for a few iterations, then only the most promising one to the end.
  std::vector<Start> starts;
  for (const double yaw : options.yaw_starts) {
    starts.push_back(initialStart(shape, yaw, scale2, options));
    iterate(starts.back(), std::min(options.screen_iterations, options.max_iterations), shape, O, inv_var, scale2, options,
            view);
  }
  for (size_t k = 0; k < starts.size(); ++k)
    if (starts[k].energy < starts[static_cast<size_t>(result.best_start)].energy) result.best_start = static_cast<int>(k);
  Start& best = starts[static_cast<size_t>(result.best_start)];
  iterate(best, options.max_iterations, shape, O, inv_var, scale2, options, view);
  Eigen::Isometry3d theta = Eigen::Isometry3d::Identity();
  theta.linear() = best.R;
  theta.translation() = best.t;
  result.status = best.converged ? RegistrationStatus::kConverged : RegistrationStatus::kMaxIterations;
  result.latent = best.x;
  result.T_base_object = T_base_object_initial * theta;
  result.shape_base = ((shape.at(best.x) * result.T_base_object.linear().transpose()).rowwise() +
                       result.T_base_object.translation().transpose());
  const int variant = model.graspVariant(best.x);
  result.grasp_variant = model.grasp_regressions[static_cast<std::size_t>(variant)].variant;
  const ControlPoses g = model.transferGrasp(best.x, options.axis_length, variant);
  const Eigen::Isometry3d& T = result.T_base_object;
  result.grasp_base = {T * g.left_pregrasp, T * g.left_grasp, T * g.right_pregrasp, T * g.right_grasp};
  const AnchoredGrasp anchored = model.canonicalGrasp(best.x, variant);  // its anchor_in_hand: the palm contacts
  const auto& fraction = model.grasp_regressions[static_cast<std::size_t>(variant)].bar_fraction;
  result.palm_contact = {anchored.anchor_in_hand[1], anchored.anchor_in_hand[3]};
  for (auto [bar, pre, grasp, contact, along, hand] :
       {std::make_tuple(&result.left_bar, &result.grasp_base.left_pregrasp, &result.grasp_base.left_grasp,
                        anchored.anchor_in_hand[1], fraction[0], 0),
        std::make_tuple(&result.right_bar, &result.grasp_base.right_pregrasp, &result.grasp_base.right_grasp,
                        anchored.anchor_in_hand[3], fraction[1], 1)}) {
    BarRefinementOptions bars = options.bars;
    const auto& wide = options.wide_bar_search[static_cast<std::size_t>(hand)];
    if (wide[0] > 0.0) {
      bars.wide_search_radius = wide[0];
      bars.wide_max_shift = wide[1];
    }
    const auto& radius = options.bar_radius[static_cast<std::size_t>(hand)];
    if (radius[0] > 0.0) bars.min_radius = radius[0];
    if (radius[1] > 0.0) bars.max_radius = radius[1];
    bars.end_anchor = bars.end_anchor && options.bar_end_anchor[static_cast<std::size_t>(hand)];
    *bar = refineBarGrasp(observed_base, *grasp, contact, bars, along, &result.shape_base);
    *pre = bar->correction * *pre;
    *grasp = bar->correction * *grasp;
  }
  result.energy = best.energy;
  result.sigma2 = best.sigma2;
  result.iterations = best.iterations;
  result.seen_through = best.seen_through;
  result.unseen_pulled = best.unseen_pulled;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace dualpick::shape
