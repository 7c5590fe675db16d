// Deterministic test clouds and known smooth deformations for the shape-space tests.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace dualpick::shape::testing {

constexpr double kPi = 3.14159265358979323846;

// n points on the surface of an axis-aligned ellipsoid (Fibonacci lattice), n x 3.
inline Eigen::MatrixXd fibonacciEllipsoid(int n, const Eigen::Vector3d& semi_axes, const Eigen::Vector3d& centre) {
  Eigen::MatrixXd P(n, 3);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    const Eigen::Vector3d unit(r * std::cos(phi), r * std::sin(phi), z);
    P.row(i) = (centre + semi_axes.cwiseProduct(unit)).transpose();
  }
  return P;
}

// An asymmetric object of about 0.35 m, a watering-can-like union of three ellipsoid surfaces:
// body (60 % of the n points), handle off to +x and up (20 %), spout to -x, tilted up (20 %).
inline Eigen::MatrixXd testObject(int n) {
  const int body = (3 * n) / 5;
  const int handle = n / 5;
  const int spout = n - body - handle;
  Eigen::MatrixXd P(n, 3);
  P.topRows(body) = fibonacciEllipsoid(body, Eigen::Vector3d(0.10, 0.07, 0.06), Eigen::Vector3d::Zero());
  P.middleRows(body, handle) =
      fibonacciEllipsoid(handle, Eigen::Vector3d(0.025, 0.015, 0.05), Eigen::Vector3d(0.10, 0.0, 0.05));
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-0.6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::MatrixXd s = fibonacciEllipsoid(spout, Eigen::Vector3d(0.07, 0.012, 0.012), Eigen::Vector3d::Zero());
  P.bottomRows(spout) = (s * tilt.transpose()).rowwise() + Eigen::RowVector3d(-0.13, 0.0, 0.04);
  return P;
}

// A smooth displacement field: a sum of Gaussian bumps sum_k a_k exp(-|y - c_k|^2 / (2 r^2)).
struct BumpField {
  Eigen::MatrixXd centres;     // K x 3
  Eigen::MatrixXd amplitudes;  // K x 3
  double radius = 0.1;
  Eigen::MatrixXd operator()(const Eigen::MatrixXd& Y) const {
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(Y.rows(), 3);
    for (Eigen::Index i = 0; i < Y.rows(); ++i)
      for (Eigen::Index k = 0; k < centres.rows(); ++k) {
        const double d2 = (Y.row(i) - centres.row(k)).squaredNorm();
        V.row(i) += std::exp(-d2 / (2.0 * radius * radius)) * amplitudes.row(k);
      }
    return V;
  }
};

// Three bumps of the given amplitude (m) about the test object.
inline BumpField testBumps(double amplitude, double radius = 0.1) {
  BumpField f;
  f.radius = radius;
  f.centres.resize(3, 3);
  f.centres << 0.08, 0.02, 0.0,  //
      -0.07, -0.03, 0.02,        //
      0.10, 0.0, 0.06;
  f.amplitudes.resize(3, 3);
  f.amplitudes << 1.0, 0.3, -0.2,  //
      -0.4, 0.8, 0.5,              //
      0.2, -0.5, 0.9;
  f.amplitudes *= amplitude;
  return f;
}

inline Eigen::MatrixXd gaussianNoise(Eigen::Index rows, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, sigma);
  Eigen::MatrixXd N(rows, 3);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int j = 0; j < 3; ++j) N(i, j) = normal(rng);
  return N;
}

inline Eigen::MatrixXd shuffledRows(const Eigen::MatrixXd& P, std::mt19937& rng) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(P.rows()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::shuffle(order.begin(), order.end(), rng);
  Eigen::MatrixXd out(P.rows(), P.cols());
  for (Eigen::Index i = 0; i < P.rows(); ++i) out.row(i) = P.row(order[static_cast<std::size_t>(i)]);
  return out;
}

// Rows of P for which keep(row) is true.
template <typename Pred>
Eigen::MatrixXd selectRows(const Eigen::MatrixXd& P, Pred keep) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (keep(Eigen::Vector3d(P.row(i).transpose()))) rows.push_back(i);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), P.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = P.row(rows[i]);
  return out;
}

inline double rmsRowDistance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return std::sqrt((A - B).rowwise().squaredNorm().mean());
}

// A rotation by a uniformly random axis and an angle uniform in [0, max_angle].
inline Eigen::Matrix3d randomRotation(double max_angle, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, max_angle);
  Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
  axis.normalize();
  return Eigen::AngleAxisd(uniform(rng), axis).toRotationMatrix();
}

inline double rotationAngle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

}  // namespace dualpick::shape::testing
