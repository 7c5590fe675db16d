// CollisionChecker with FCL 0.7: robot primitives, static obstacles and a voxelised cloud.
#include "dualpick/core/collision/collision_checker.h"

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
#include <unordered_set>

#include "dualpick/core/objects/convex_decomposition.h"

namespace dualpick::collision {
namespace {

using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;

void requireFinite(const Eigen::Vector3d& v, const std::string& what) {
  if (!v.allFinite()) throw std::invalid_argument("Environment: " + what + " is not finite");
}

void requirePositive(double value, const std::string& what) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument("Environment: " + what + " must be positive and finite, got " +
                                std::to_string(value));
  }
}

// Distance between two primitives: FCL's unsigned query, and for touching pairs the deepest
// contact of fcl::collide as a negative distance. (FCL 0.7's signed-distance request runs
// libccd's EPA, which never returns for concentric spheres; collide uses FCL's closed forms
// and libccd's MPR, which terminate.) Points are in the root frame.
double shapeDistance(const fcl::CollisionGeometryd* g1, const Eigen::Isometry3d& T1,
                     const fcl::CollisionGeometryd* g2, const Eigen::Isometry3d& T2, Eigen::Vector3d* p1,
                     Eigen::Vector3d* p2) {
  static const fcl::DistanceRequestd kUnsigned(true, false);
  fcl::DistanceResultd result;
  fcl::distance(g1, T1, g2, T2, kUnsigned, result);
  if (result.min_distance > 0.0) {
    if (p1) *p1 = result.nearest_points[0];
    if (p2) *p2 = result.nearest_points[1];
    return result.min_distance;
  }
  static const fcl::CollisionRequestd kContacts(1, true);
  fcl::CollisionResultd contacts;
  fcl::collide(g1, T1, g2, T2, kContacts, contacts);
  double depth = 0.0;
  Eigen::Vector3d at = result.nearest_points[0];
  if (contacts.numContacts() > 0) {
    const auto& contact = contacts.getContact(0);
    depth = std::max(0.0, contact.penetration_depth);
    at = contact.pos;
  }
  if (p1) *p1 = at;
  if (p2) *p2 = at;
  return -depth;
}

// Closest points of segments [p0, p1] and [q0, q1] (degenerate ones included).
void closestOnSegments(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                       const Eigen::Vector3d& q1, Eigen::Vector3d& on_p, Eigen::Vector3d& on_q) {
  constexpr double kDegenerate = 1e-18;
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kDegenerate) {
    t = e <= kDegenerate ? 0.0 : std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kDegenerate) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kDegenerate * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  on_p = p0 + s * d1;
  on_q = q0 + t * d2;
}

// Signed distance of two swept spheres (spheres and capsules): exact, penetration included.
double roundDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double rp, const Eigen::Vector3d& q0,
                     const Eigen::Vector3d& q1, double rq, Eigen::Vector3d* witness_p, Eigen::Vector3d* witness_q) {
  Eigen::Vector3d on_p, on_q;
  closestOnSegments(p0, p1, q0, q1, on_p, on_q);
  const Eigen::Vector3d gap = on_q - on_p;
  const double centre_distance = gap.norm();
  // Coincident axes: any direction is a separating one.
  const Eigen::Vector3d n = centre_distance > 1e-12 ? Eigen::Vector3d(gap / centre_distance) : Eigen::Vector3d::UnitZ();
  if (witness_p) *witness_p = on_p + rp * n;
  if (witness_q) *witness_q = on_q - rq * n;
  return centre_distance - rp - rq;
}

// Signed distance of point p (box frame) to the box [-h, h].
double boxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Signed distance of a swept sphere (segment [a, b] of radius r, root frame) to the box of half
// extents h at T_root_box: exact up to the line search. The box's signed distance is convex, so
// along the segment it has one minimum (a golden-section search finds it to ~1e-9 of the
// segment's length); FCL's GJK on capsule-box pairs costs several times more.
// Distances at or above stop_at are not needed: the search returns a value >= stop_at (and no
// witnesses) as soon as the bracket cannot hold a smaller one (the distance along the segment is
// |b - a|-Lipschitz).
double roundBoxDistance(const Eigen::Vector3d& a_root, const Eigen::Vector3d& b_root, double r,
                        const Eigen::Isometry3d& T_root_box, const Eigen::Vector3d& h, Eigen::Vector3d* witness_round,
                        Eigen::Vector3d* witness_box, double stop_at = std::numeric_limits<double>::infinity()) {
  const Eigen::Isometry3d T_box_root = T_root_box.inverse();
  const Eigen::Vector3d a = T_box_root * a_root, d = T_box_root * b_root - a;
  auto f = [&](double t) { return boxSignedDistance(a + t * d, h); };
  double t = 0.0;
  if (d.squaredNorm() > 1e-24) {
    constexpr double kInvPhi = 0.6180339887498949;
    constexpr int kIterations = 30;  // 0.618^30 ~ 5e-7 of the segment
    const double length = d.norm();
    double lo = 0.0, hi = 1.0;
    double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int i = 0; i < kIterations; ++i) {
      const double best = std::min(f1, f2);
      if (best - length * (hi - lo) - r >= stop_at) return best - r;
      if (f1 <= f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - kInvPhi * (hi - lo);
        f1 = f(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + kInvPhi * (hi - lo);
        f2 = f(x2);
      }
    }
    t = 0.5 * (lo + hi);
    // The ends are candidates too (the search never evaluates them exactly).
    if (f(0.0) <= f(t)) t = 0.0;
    if (f(1.0) < f(t)) t = 1.0;
  }
  const Eigen::Vector3d c = a + t * d;
  const double sd = f(t);
  Eigen::Vector3d on_box, n;  // n: from the segment towards the box surface point
  if (sd > 0.0) {
    on_box = c.cwiseMax(-h).cwiseMin(h);
    n = (on_box - c) / std::max((on_box - c).norm(), 1e-300);
  } else {
    // Inside: the nearest face.
    Eigen::Index axis = 0;
    (h - c.cwiseAbs()).minCoeff(&axis);
    on_box = c;
    const double sign = c[axis] >= 0.0 ? 1.0 : -1.0;
    on_box[axis] = sign * h[axis];
    n = Eigen::Vector3d::Zero();
    n[axis] = -sign;  // deeper into the box
  }
  if (witness_round) *witness_round = T_root_box * Eigen::Vector3d(c + r * n);
  if (witness_box) *witness_box = T_root_box * on_box;
  return sd - r;
}

// Lower bound on the distance of a ball (centre, radius; root frame) to a box: tighter than the
// boxes' bounding spheres for long or flat boxes (a table top).
double ballBoxLowerBound(const Eigen::Vector3d& centre, double radius, const Eigen::Isometry3d& T_root_box,
                         const Eigen::Vector3d& h) {
  const Eigen::Vector3d local = T_root_box.linear().transpose() * (centre - T_root_box.translation());
  return boxSignedDistance(local, h) - radius;
}

// Lower bound on the distance of two boxes (half extents ha, hb): their widest gap along one of
// the six face normals (any separating axis bounds the distance; the edge axes are left out).
double boxBoxLowerBound(const Eigen::Isometry3d& Ta, const Eigen::Vector3d& ha, const Eigen::Isometry3d& Tb,
                        const Eigen::Vector3d& hb) {
  const Eigen::Matrix3d R = Ta.linear().transpose() * Tb.linear();  // b's axes in a's frame
  const Eigen::Matrix3d A = R.cwiseAbs();
  const Eigen::Vector3d t = Ta.linear().transpose() * (Tb.translation() - Ta.translation());
  const Eigen::Vector3d t_b = R.transpose() * t;
  double gap = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    gap = std::max(gap, std::abs(t[k]) - ha[k] - A.row(k).dot(hb));
    gap = std::max(gap, std::abs(t_b[k]) - hb[k] - A.col(k).dot(ha));
  }
  return gap;
}

// Radius of a sphere about the shape's origin holding the shape.
double boundingRadius(const kinematics::Shape& s) {
  switch (s.type) {
    case kinematics::ShapeType::kBox:
      return 0.5 * s.box_size.norm();
    case kinematics::ShapeType::kCylinder:
      return std::hypot(s.radius, 0.5 * s.length);
    case kinematics::ShapeType::kSphere:
      return s.radius;
    case kinematics::ShapeType::kCapsule:
      return s.radius + 0.5 * s.length;
  }
  return 0.0;
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometry<double>> fclGeometry(const kinematics::Shape& s) {
  switch (s.type) {
    case kinematics::ShapeType::kBox:
      return std::make_shared<fcl::Boxd>(s.box_size.x(), s.box_size.y(), s.box_size.z());
    case kinematics::ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case kinematics::ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(s.radius);
    case kinematics::ShapeType::kCapsule:
      return std::make_shared<fcl::Capsuled>(s.radius, s.length);
  }
  throw std::logic_error("fclGeometry: unknown shape type");
}

// ------------------------------------------------------------------------------------------
// Environment

struct Environment::Impl {
  struct Obstacle {
    std::string name;
    GeometryPtr geometry;  // null for a cloud
    // Closed forms against the robot's round shapes: a box (half extents) or a sphere.
    enum class Kind { kBox, kSphere, kConvex, kCloud } kind = Kind::kConvex;
    Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
    double sphere_radius = 0.0;
    Eigen::Isometry3d T_root_obstacle = Eigen::Isometry3d::Identity();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding sphere, root frame
    double radius = 0.0;
    // Point cloud: centres of occupied voxels of edge `voxel`.
    std::vector<Eigen::Vector3d> voxels;
    double voxel = 0.0;
  };
  std::vector<Obstacle> obstacles;

  void checkName(const std::string& name) const {
    if (name.empty()) throw std::invalid_argument("Environment: an obstacle name is empty");
    for (const auto& o : obstacles) {
      if (o.name == name) throw std::invalid_argument("Environment: duplicate obstacle name '" + name + "'");
    }
  }
};

Environment::Environment() : impl(std::make_shared<Impl>()) {}

size_t Environment::size() const { return impl->obstacles.size(); }

void Environment::addBox(const std::string& name, const Eigen::Isometry3d& T_root_box, const Eigen::Vector3d& size) {
  impl->checkName(name);
  for (int i = 0; i < 3; ++i) requirePositive(size[i], "box '" + name + "' size");
  requireFinite(T_root_box.translation(), "box '" + name + "' pose");
  Impl::Obstacle o;
  o.name = name;
  o.geometry = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  o.kind = Impl::Obstacle::Kind::kBox;
  o.half_extents = 0.5 * size;
  o.T_root_obstacle = T_root_box;
  o.centre = T_root_box.translation();
  o.radius = 0.5 * size.norm();
  impl->obstacles.push_back(std::move(o));
}

void Environment::addSphere(const std::string& name, const Eigen::Vector3d& centre, double radius) {
  impl->checkName(name);
  requirePositive(radius, "sphere '" + name + "' radius");
  requireFinite(centre, "sphere '" + name + "' centre");
  Impl::Obstacle o;
  o.name = name;
  o.geometry = std::make_shared<fcl::Sphered>(radius);
  o.kind = Impl::Obstacle::Kind::kSphere;
  o.sphere_radius = radius;
  o.T_root_obstacle.translation() = centre;
  o.centre = centre;
  o.radius = radius;
  impl->obstacles.push_back(std::move(o));
}

void Environment::addConvex(const std::string& name, const std::vector<Eigen::Vector3d>& points,
                            const Eigen::Isometry3d& T_root_object) {
  impl->checkName(name);
  requireFinite(T_root_object.translation(), "convex '" + name + "' pose");
  objects::ConvexHull hull;
  try {
    hull = objects::convexHull(points);
  } catch (const std::exception& e) {
    throw std::invalid_argument("Environment: convex '" + name + "': " + e.what());
  }
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(hull.triangles.size() * 4);
  for (const auto& t : hull.triangles) {
    faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  }
  Impl::Obstacle o;
  o.name = name;
  o.geometry = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
  o.T_root_obstacle = T_root_object;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : hull.vertices) mean += v;
  mean /= static_cast<double>(hull.vertices.size());
  for (const auto& v : hull.vertices) o.radius = std::max(o.radius, (v - mean).norm());
  o.centre = T_root_object * mean;
  impl->obstacles.push_back(std::move(o));
}

void Environment::addPointCloud(const std::string& name, const std::vector<Eigen::Vector3d>& points_root,
                                double voxel) {
  impl->checkName(name);
  requirePositive(voxel, "point cloud '" + name + "' voxel");
  if (points_root.empty()) throw std::invalid_argument("Environment: point cloud '" + name + "' is empty");
  std::set<std::tuple<long, long, long>> keys;
  for (const auto& p : points_root) {
    requireFinite(p, "a point of cloud '" + name + "'");
    keys.emplace(static_cast<long>(std::floor(p.x() / voxel)), static_cast<long>(std::floor(p.y() / voxel)),
                 static_cast<long>(std::floor(p.z() / voxel)));
  }
  Impl::Obstacle o;
  o.name = name;
  o.kind = Impl::Obstacle::Kind::kCloud;
  o.voxel = voxel;
  o.voxels.reserve(keys.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& [i, j, k] : keys) {
    const Eigen::Vector3d c = (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * voxel;
    o.voxels.push_back(c);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  o.centre = 0.5 * (lo + hi);
  o.radius = 0.5 * (hi - lo).norm() + 0.5 * std::sqrt(3.0) * voxel;
  impl->obstacles.push_back(std::move(o));
}

// ------------------------------------------------------------------------------------------
// CollisionChecker

struct CollisionChecker::Impl {
  struct ShapeData {
    GeometryPtr geometry;
    Eigen::Isometry3d T_link_shape;
    double radius = 0.0;                                  // bounding sphere about the shape origin
    bool round = false;        // a sphere or a capsule: closed-form distances between them
    double round_radius = 0.0;
    double half_length = 0.0;  // of the capsule's segment (the cylinder's half height) along its z
    bool cylinder = false;     // bounded below by its enclosing capsule (same radius and segment)
    bool box = false;          // closed-form distances to round shapes
    Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
    Eigen::Isometry3d T_root_shape = Eigen::Isometry3d::Identity();  // at the set poses
    std::unique_ptr<fcl::CollisionObjectd> object;        // for the cloud's broad phase
  };
  struct LinkData {
    std::string name;
    std::vector<ShapeData> shapes;
    Eigen::Vector3d centre_link = Eigen::Vector3d::Zero();  // bounding sphere of all shapes
    double radius = 0.0;
    Eigen::Vector3d centre_root = Eigen::Vector3d::Zero();
    // The shapes' root poses follow T_root_link when a query first needs them: most links are
    // culled by their spheres first.
    Eigen::Isometry3d T_root_link = Eigen::Isometry3d::Identity();
    bool shapes_posed = false;
    void poseShapes() {
      if (shapes_posed) return;
      for (auto& s : shapes) s.T_root_shape = T_root_link * s.T_link_shape;
      shapes_posed = true;
    }
  };
  struct Cloud {
    std::shared_ptr<fcl::Boxd> box;
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> voxels;
    std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager;
  };

  std::shared_ptr<const Environment::Impl> env;
  double max_distance = 0.5;
  std::vector<LinkData> links;                // indexed like RobotModel::links()
  std::vector<std::pair<int, int>> self_pairs;  // link indices
  std::vector<int> geometric_links;           // links with geometry (each checked vs every obstacle)
  std::vector<std::unique_ptr<Cloud>> clouds;  // per obstacle; null unless a cloud
  // Links in clusters (a rigid group, a hand, or one link): a cluster whose sphere is far from
  // another's, or from an obstacle, skips all its links' pairs with it. Most of Centauro's 1262
  // self pairs are a hand's 16-24 links against the other hand or a distant link.
  struct Cluster {
    std::vector<int> links;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // root frame, at the set poses
    double radius = 0.0;
  };
  struct ClusterPair {
    int a, b;
    std::vector<std::pair<int, int>> links;  // the self pairs between them
  };
  std::vector<Cluster> clusters;
  std::vector<ClusterPair> cluster_pairs;
  // Obstacles in groups of a few neighbours (an object's 80 spheres) with a bounding sphere, so
  // that a cluster far from a group skips its members; large obstacles (a table top) stand alone,
  // where their own box-aware bound is tighter.
  struct ObstacleGroup {
    std::vector<size_t> members;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0.0;
  };
  std::vector<ObstacleGroup> obstacle_groups;

  void groupObstacles() {
    constexpr double kAlone = 0.1;       // m: obstacles this large are groups of their own
    constexpr size_t kGroupSize = 8;
    std::vector<size_t> small;
    for (size_t o = 0; o < env->obstacles.size(); ++o) {
      if (env->obstacles[o].radius > kAlone) obstacle_groups.push_back({{o}, env->obstacles[o].centre, env->obstacles[o].radius});
      else small.push_back(o);
    }
    // Median splits along the widest axis until the groups are small.
    std::vector<std::vector<size_t>> pending{small};
    while (!pending.empty()) {
      std::vector<size_t> g = std::move(pending.back());
      pending.pop_back();
      if (g.empty()) continue;
      if (g.size() > kGroupSize) {
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        for (const size_t o : g) {
          lo = lo.cwiseMin(env->obstacles[o].centre);
          hi = hi.cwiseMax(env->obstacles[o].centre);
        }
        Eigen::Index axis = 0;
        (hi - lo).maxCoeff(&axis);
        std::sort(g.begin(), g.end(), [&](size_t a, size_t b) { return env->obstacles[a].centre[axis] < env->obstacles[b].centre[axis]; });
        pending.emplace_back(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(g.size() / 2));
        pending.emplace_back(g.begin() + static_cast<std::ptrdiff_t>(g.size() / 2), g.end());
        continue;
      }
      ObstacleGroup group;
      group.members = g;
      for (const size_t o : g) group.centre += env->obstacles[o].centre;
      group.centre /= static_cast<double>(g.size());
      for (const size_t o : g)
        group.radius = std::max(group.radius, (env->obstacles[o].centre - group.centre).norm() + env->obstacles[o].radius);
      obstacle_groups.push_back(std::move(group));
    }
  }

  // Calls visit(a, b) for every self pair whose clusters lie closer than bound(), and
  // visit(link, obstacle) for every link whose cluster lies closer than bound() to the obstacle;
  // false from visit stops. bound() is read before each cluster test (it may shrink).
  template <class Bound, class Visit>
  bool selfCandidates(const Bound& bound, const Visit& visit) const {
    for (const auto& cp : cluster_pairs) {
      const Cluster& ca = clusters[static_cast<size_t>(cp.a)];
      const Cluster& cb = clusters[static_cast<size_t>(cp.b)];
      if ((ca.centre - cb.centre).norm() - ca.radius - cb.radius >= bound()) continue;
      for (const auto& [a, b] : cp.links)
        if (!visit(a, b)) return false;
    }
    return true;
  }
  template <class Bound, class Visit>
  bool obstacleCandidates(const Bound& bound, const Visit& visit) const {
    for (const auto& c : clusters)
      for (const auto& g : obstacle_groups) {
        if (g.members.size() > 1 && (c.centre - g.centre).norm() - c.radius - g.radius >= bound()) continue;
        for (const size_t o : g.members) {
          const double b = bound();
          if (c.links.size() > 1 && lowerBound(c.centre, c.radius, env->obstacles[o], b) >= b) continue;
          for (const int link : c.links)
            if (!visit(link, o)) return false;
        }
      }
    return true;
  }

  // Candidate pairs: the callback decides whether a pair still matters (its threshold) and
  // receives its exact distance. Returns false when the callback asked to stop.
  struct Hit {
    double distance;
    Eigen::Vector3d p1, p2;
  };

  // The segment and radius of a round shape, or of the capsule that holds a cylinder.
  static bool capsuleOf(const ShapeData& s, Eigen::Vector3d& a, Eigen::Vector3d& b, double& r) {
    if (!s.round && !s.cylinder) return false;
    const Eigen::Vector3d h = s.half_length * s.T_root_shape.linear().col(2);
    a = s.T_root_shape.translation() - h;
    b = s.T_root_shape.translation() + h;
    r = s.round_radius;
    return true;
  }
  // Lower bounds for the pairs that go to GJK, which costs ~10 times more (a box's face axes,
  // a cylinder's capsule); -inf where there is none. Only for separated pairs (threshold > 0):
  // FCL's penetration depths are estimates that may exceed any bound.
  static double gjkLowerBound(const ShapeData& s, const Environment::Impl::Obstacle& o, double threshold) {
    using Kind = Environment::Impl::Obstacle::Kind;
    Eigen::Vector3d a, b;
    double r = 0.0;
    if (o.kind == Kind::kBox && s.box) return boxBoxLowerBound(s.T_root_shape, s.half_extents, o.T_root_obstacle, o.half_extents);
    if (o.kind == Kind::kBox && capsuleOf(s, a, b, r))
      return roundBoxDistance(a, b, r, o.T_root_obstacle, o.half_extents, nullptr, nullptr, threshold);
    if (o.kind == Kind::kSphere && capsuleOf(s, a, b, r)) {
      const Eigen::Vector3d& c = o.T_root_obstacle.translation();
      return roundDistance(a, b, r, c, c, o.sphere_radius, nullptr, nullptr);
    }
    return -std::numeric_limits<double>::infinity();
  }
  static double gjkLowerBound(const ShapeData& sa, const ShapeData& sb, double threshold) {
    Eigen::Vector3d a0, a1, b0, b1;
    double ra = 0.0, rb = 0.0;
    if (sa.box && sb.box) return boxBoxLowerBound(sa.T_root_shape, sa.half_extents, sb.T_root_shape, sb.half_extents);
    const bool round_a = capsuleOf(sa, a0, a1, ra), round_b = capsuleOf(sb, b0, b1, rb);
    if (round_a && round_b) return roundDistance(a0, a1, ra, b0, b1, rb, nullptr, nullptr);
    if (round_a && sb.box) return roundBoxDistance(a0, a1, ra, sb.T_root_shape, sb.half_extents, nullptr, nullptr, threshold);
    if (round_b && sa.box) return roundBoxDistance(b0, b1, rb, sa.T_root_shape, sa.half_extents, nullptr, nullptr, threshold);
    return -std::numeric_limits<double>::infinity();
  }

  // Link shape vs the obstacle o's geometry; threshold: distances at or above it are not needed.
  bool linkVsObstacle(LinkData& link, size_t o, double threshold, Hit& hit) const {
    const auto& obstacle = env->obstacles[o];
    link.poseShapes();
    bool found = false;
    for (auto& s : link.shapes) {
      if (lowerBound(s.T_root_shape.translation(), s.radius, obstacle, threshold) >= threshold) continue;
      double d;
      Eigen::Vector3d p1, p2;
      using Kind = Environment::Impl::Obstacle::Kind;
      if (s.round && obstacle.kind == Kind::kBox) {
        const Eigen::Vector3d h = s.half_length * s.T_root_shape.linear().col(2);
        const Eigen::Vector3d& c = s.T_root_shape.translation();
        d = roundBoxDistance(c - h, c + h, s.round_radius, obstacle.T_root_obstacle, obstacle.half_extents, &p1, &p2,
                             threshold);
      } else if (s.round && obstacle.kind == Kind::kSphere) {
        const Eigen::Vector3d h = s.half_length * s.T_root_shape.linear().col(2);
        const Eigen::Vector3d& c = s.T_root_shape.translation();
        const Eigen::Vector3d& centre = obstacle.T_root_obstacle.translation();
        d = roundDistance(c - h, c + h, s.round_radius, centre, centre, obstacle.sphere_radius, &p1, &p2);
      } else if (obstacle.geometry) {
        if (threshold > 0.0 && gjkLowerBound(s, obstacle, threshold) >= threshold) continue;
        d = shapeDistance(s.geometry.get(), s.T_root_shape, obstacle.geometry.get(), obstacle.T_root_obstacle, &p1, &p2);
      } else {
        d = cloudDistance(s, *clouds[o], threshold, p1, p2);
      }
      if (d < threshold) {
        threshold = d;
        hit = {d, p1, p2};
        found = true;
      }
    }
    return found;
  }

  struct CloudQuery {
    double best;
    Eigen::Vector3d p1, p2;
    bool stop_at_contact;  // inCollision: any penetration will do
  };

  static bool cloudCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& dist) {
    auto* query = static_cast<CloudQuery*>(data);
    Eigen::Vector3d p1, p2;
    const double d = shapeDistance(o1->collisionGeometry().get(), o1->getTransform(), o2->collisionGeometry().get(),
                                   o2->getTransform(), &p1, &p2);
    if (d < query->best) {
      query->best = d;
      // The manager passes (tree object, query object) or the other way round.
      if (o1->getUserData() == query) {
        query->p1 = p1;
        query->p2 = p2;
      } else {
        query->p1 = p2;
        query->p2 = p1;
      }
    }
    // The tree visits boxes whose AABB distance is below dist; overlapping AABBs are at 0, so
    // dist stays above 0 until a penetration is found.
    constexpr double kVisitOverlapping = 1e-12;
    dist = std::max(query->best, kVisitOverlapping);
    return query->stop_at_contact && query->best < 0.0;
  }

  double cloudDistance(ShapeData& s, const Cloud& cloud, double threshold, Eigen::Vector3d& p1,
                       Eigen::Vector3d& p2) const {
    s.object->setTransform(s.T_root_shape);
    s.object->computeAABB();
    CloudQuery query{threshold, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), threshold <= 0.0};
    s.object->setUserData(&query);
    cloud.manager->distance(s.object.get(), &query, &CollisionChecker::Impl::cloudCallback);
    s.object->setUserData(nullptr);
    p1 = query.p1;
    p2 = query.p2;
    return query.best;
  }

  // Shape-level distance of two links below threshold.
  bool linkVsLink(LinkData& a, LinkData& b, double threshold, Hit& hit) const {
    a.poseShapes();
    b.poseShapes();
    bool found = false;
    for (const auto& sa : a.shapes) {
      for (const auto& sb : b.shapes) {
        const double lb =
            (sa.T_root_shape.translation() - sb.T_root_shape.translation()).norm() - sa.radius - sb.radius;
        if (lb >= threshold) continue;
        // Box bounds only cull separated pairs: FCL's penetration depths are estimates that may
        // exceed them.
        if (threshold > 0.0 && sb.box && ballBoxLowerBound(sa.T_root_shape.translation(), sa.radius, sb.T_root_shape, sb.half_extents) >= threshold)
          continue;
        if (threshold > 0.0 && sa.box && ballBoxLowerBound(sb.T_root_shape.translation(), sb.radius, sa.T_root_shape, sa.half_extents) >= threshold)
          continue;
        Eigen::Vector3d p1, p2;
        double d;
        if (sa.round && sb.round) {
          const Eigen::Vector3d ha = sa.half_length * sa.T_root_shape.linear().col(2);
          const Eigen::Vector3d hb = sb.half_length * sb.T_root_shape.linear().col(2);
          const Eigen::Vector3d& ca = sa.T_root_shape.translation();
          const Eigen::Vector3d& cb = sb.T_root_shape.translation();
          d = roundDistance(ca - ha, ca + ha, sa.round_radius, cb - hb, cb + hb, sb.round_radius, &p1, &p2);
        } else if (sa.round && sb.box) {
          const Eigen::Vector3d ha = sa.half_length * sa.T_root_shape.linear().col(2);
          const Eigen::Vector3d& ca = sa.T_root_shape.translation();
          d = roundBoxDistance(ca - ha, ca + ha, sa.round_radius, sb.T_root_shape, sb.half_extents, &p1, &p2, threshold);
        } else if (sa.box && sb.round) {
          const Eigen::Vector3d hb = sb.half_length * sb.T_root_shape.linear().col(2);
          const Eigen::Vector3d& cb = sb.T_root_shape.translation();
          d = roundBoxDistance(cb - hb, cb + hb, sb.round_radius, sa.T_root_shape, sa.half_extents, &p2, &p1, threshold);
        } else {
          if (threshold > 0.0 && gjkLowerBound(sa, sb, threshold) >= threshold) continue;
          d = shapeDistance(sa.geometry.get(), sa.T_root_shape, sb.geometry.get(), sb.T_root_shape, &p1, &p2);
        }
        if (d < threshold) {
          threshold = d;
          hit = {d, p1, p2};
          found = true;
        }
      }
    }
    return found;
  }

  static double sphereGap(const LinkData& a, const Eigen::Vector3d& c, double r) {
    return (a.centre_root - c).norm() - a.radius - r;
  }
  // Lower bound on the distance of a ball to an obstacle (box-aware).
  static double lowerBound(const Eigen::Vector3d& centre, double radius, const Environment::Impl::Obstacle& o,
                           double threshold) {
    // Box bounds only for separated pairs (threshold > 0): FCL's penetration depths are
    // estimates that may exceed them.
    const double spheres = (centre - o.centre).norm() - radius - o.radius;
    if (o.kind != Environment::Impl::Obstacle::Kind::kBox || threshold <= 0.0) return spheres;
    return std::max(spheres, ballBoxLowerBound(centre, radius, o.T_root_obstacle, o.half_extents));
  }
};

CollisionChecker::CollisionChecker(const kinematics::RobotModel& model, const Environment& environment,
                                   const CollisionOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!(options.max_distance > 0.0) || !std::isfinite(options.max_distance)) {
    throw std::invalid_argument("CollisionOptions.max_distance must be positive and finite, got " +
                                std::to_string(options.max_distance));
  }
  if (options.exclude_within_joints < 0) {
    throw std::invalid_argument("CollisionOptions.exclude_within_joints must be >= 0, got " +
                                std::to_string(options.exclude_within_joints));
  }
  auto index = [&](const std::string& name, const std::string& field) {
    if (!model.hasLink(name)) {
      throw std::invalid_argument("CollisionOptions." + field + ": unknown link '" + name + "' in robot '" +
                                  model.name() + "'");
    }
    return model.linkIndex(name);
  };
  auto& im = *impl_;
  // A snapshot: obstacles added to `environment` later do not change this checker.
  im.env = std::make_shared<const Environment::Impl>(*environment.impl);
  im.max_distance = options.max_distance;

  const auto& links = model.links();
  const auto& joints = model.joints();
  const size_t n = links.size();

  // Tree bookkeeping: parent link, depth and movable joints from the root.
  std::vector<int> parent(n, -1), depth(n, 0), movable(n, 0);
  for (size_t i = 1; i < n; ++i) {
    const auto& j = joints[static_cast<size_t>(links[i].parent_joint)];
    parent[i] = j.parent_link;
    depth[i] = depth[static_cast<size_t>(j.parent_link)] + 1;  // parents come before children
    movable[i] = movable[static_cast<size_t>(j.parent_link)] + (j.movable() ? 1 : 0);
  }
  auto jointsBetween = [&](int a, int b) {
    int x = a, y = b;
    while (depth[static_cast<size_t>(x)] > depth[static_cast<size_t>(y)]) x = parent[static_cast<size_t>(x)];
    while (depth[static_cast<size_t>(y)] > depth[static_cast<size_t>(x)]) y = parent[static_cast<size_t>(y)];
    while (x != y) {
      x = parent[static_cast<size_t>(x)];
      y = parent[static_cast<size_t>(y)];
    }
    return movable[static_cast<size_t>(a)] + movable[static_cast<size_t>(b)] - 2 * movable[static_cast<size_t>(x)];
  };

  // Rigid groups: group id of each link (the innermost group root above it, itself included).
  std::vector<int> group(n, -1);
  for (const auto& root_name : options.rigid_groups) {
    const int root = index(root_name, "rigid_groups");
    for (size_t i = static_cast<size_t>(root); i < n; ++i) {
      int x = static_cast<int>(i);
      while (x != -1 && x != root) x = parent[static_cast<size_t>(x)];
      if (x == root) group[i] = root;
    }
  }
  std::set<std::pair<int, int>> excluded;
  for (const auto& [first, second] : options.excluded_pairs) {
    const int a = index(first, "excluded_pairs"), b = index(second, "excluded_pairs");
    excluded.emplace(std::min(a, b), std::max(a, b));
  }

  im.links.resize(n);
  for (size_t i = 0; i < n; ++i) {
    auto& ld = im.links[i];
    ld.name = links[i].name;
    for (const auto& shape : links[i].collisions) {
      Impl::ShapeData sd;
      sd.geometry = fclGeometry(shape);
      sd.T_link_shape = shape.T_link_shape;
      sd.radius = boundingRadius(shape);
      sd.round = shape.type == kinematics::ShapeType::kSphere || shape.type == kinematics::ShapeType::kCapsule;
      sd.round_radius = shape.radius;
      sd.cylinder = shape.type == kinematics::ShapeType::kCylinder;
      sd.half_length = sd.cylinder || shape.type == kinematics::ShapeType::kCapsule ? 0.5 * shape.length : 0.0;
      sd.box = shape.type == kinematics::ShapeType::kBox;
      sd.half_extents = 0.5 * shape.box_size;
      sd.object = std::make_unique<fcl::CollisionObjectd>(sd.geometry);
      ld.shapes.push_back(std::move(sd));
    }
    if (ld.shapes.empty()) continue;
    im.geometric_links.push_back(static_cast<int>(i));
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& s : ld.shapes) mean += s.T_link_shape.translation();
    ld.centre_link = mean / static_cast<double>(ld.shapes.size());
    for (const auto& s : ld.shapes) {
      ld.radius = std::max(ld.radius, (s.T_link_shape.translation() - ld.centre_link).norm() + s.radius);
    }
  }

  for (size_t ia = 0; ia < im.geometric_links.size(); ++ia) {
    for (size_t ib = ia + 1; ib < im.geometric_links.size(); ++ib) {
      const int a = im.geometric_links[ia], b = im.geometric_links[ib];
      // Within exclude_within_joints movable joints (welded links, at 0, included): never checked.
      if (jointsBetween(a, b) <= options.exclude_within_joints) continue;
      if (group[static_cast<size_t>(a)] != -1 && group[static_cast<size_t>(a)] == group[static_cast<size_t>(b)]) {
        continue;
      }
      if (excluded.count({a, b})) continue;
      im.self_pairs.emplace_back(a, b);
    }
  }
  std::vector<int> cluster_of(n, -1);
  std::map<int, int> group_cluster;
  for (const int a : im.geometric_links) {
    const int g = group[static_cast<size_t>(a)];
    if (g == -1 || !group_cluster.count(g)) {
      if (g != -1) group_cluster[g] = static_cast<int>(im.clusters.size());
      im.clusters.emplace_back();
    }
    cluster_of[static_cast<size_t>(a)] = g == -1 ? static_cast<int>(im.clusters.size()) - 1 : group_cluster[g];
    im.clusters[static_cast<size_t>(cluster_of[static_cast<size_t>(a)])].links.push_back(a);
  }
  std::map<std::pair<int, int>, size_t> pair_index;
  for (const auto& [a, b] : im.self_pairs) {
    const int ca = cluster_of[static_cast<size_t>(a)], cb = cluster_of[static_cast<size_t>(b)];
    // Links of one cluster share a rigid group, whose pairs among themselves are never checked.
    if (ca == cb) throw std::logic_error("CollisionChecker: a self pair within one cluster");
    const auto key = std::make_pair(std::min(ca, cb), std::max(ca, cb));
    auto [it, added] = pair_index.emplace(key, im.cluster_pairs.size());
    if (added) im.cluster_pairs.push_back({key.first, key.second, {}});
    im.cluster_pairs[it->second].links.emplace_back(a, b);
  }

  im.groupObstacles();
  for (const auto& obstacle : im.env->obstacles) {
    if (obstacle.geometry) {
      im.clouds.push_back(nullptr);
      continue;
    }
    auto cloud = std::make_unique<Impl::Cloud>();
    cloud->box = std::make_shared<fcl::Boxd>(obstacle.voxel, obstacle.voxel, obstacle.voxel);
    cloud->manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    std::vector<fcl::CollisionObjectd*> objects;
    for (const auto& c : obstacle.voxels) {
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.translation() = c;
      cloud->voxels.push_back(std::make_unique<fcl::CollisionObjectd>(cloud->box, T));
      cloud->voxels.back()->computeAABB();
      objects.push_back(cloud->voxels.back().get());
    }
    cloud->manager->registerObjects(objects);
    cloud->manager->setup();
    im.clouds.push_back(std::move(cloud));
  }

  // Start at the root-frame identity poses so that queries before setLinkPoses are defined.
  setLinkPoses(std::vector<Eigen::Isometry3d>(n, Eigen::Isometry3d::Identity()));
}

CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

void CollisionChecker::setLinkPoses(const std::vector<Eigen::Isometry3d>& T_root_links) {
  if (T_root_links.size() != impl_->links.size()) {
    throw std::invalid_argument("CollisionChecker::setLinkPoses: T_root_links has " +
                                std::to_string(T_root_links.size()) + " poses, the robot has " +
                                std::to_string(impl_->links.size()) + " links");
  }
  for (const int i : impl_->geometric_links) {
    auto& link = impl_->links[static_cast<size_t>(i)];
    const auto& T = T_root_links[static_cast<size_t>(i)];
    link.centre_root = T * link.centre_link;
    link.T_root_link = T;
    link.shapes_posed = false;
  }
  for (auto& c : impl_->clusters) {
    c.centre.setZero();
    for (const int i : c.links) c.centre += impl_->links[static_cast<size_t>(i)].centre_root;
    c.centre /= static_cast<double>(c.links.size());
    c.radius = 0.0;
    for (const int i : c.links) {
      const auto& link = impl_->links[static_cast<size_t>(i)];
      c.radius = std::max(c.radius, (link.centre_root - c.centre).norm() + link.radius);
    }
  }
}

DistanceResult CollisionChecker::minDistance() const {
  auto& im = *impl_;
  DistanceResult out;
  out.distance = im.max_distance;
  Impl::Hit hit{};
  // The names are looked up once at the end (the planner's cost calls this per configuration).
  int first = -1, second = -1;
  bool second_is_obstacle = false;
  const auto bound = [&out] { return out.distance; };
  im.selfCandidates(bound, [&](int a, int b) {
    auto& la = im.links[static_cast<size_t>(a)];
    auto& lb = im.links[static_cast<size_t>(b)];
    if (Impl::sphereGap(la, lb.centre_root, lb.radius) >= out.distance) return true;
    if (im.linkVsLink(la, lb, out.distance, hit)) {
      out.distance = hit.distance;
      out.point_first = hit.p1;
      out.point_second = hit.p2;
      first = a;
      second = b;
    }
    return true;
  });
  im.obstacleCandidates(bound, [&](int a, size_t o) {
    auto& la = im.links[static_cast<size_t>(a)];
    if (Impl::lowerBound(la.centre_root, la.radius, im.env->obstacles[o], out.distance) >= out.distance) return true;
    if (im.linkVsObstacle(la, o, out.distance, hit)) {
      out.distance = hit.distance;
      out.point_first = hit.p1;
      out.point_second = hit.p2;
      first = a;
      second = static_cast<int>(o);
      second_is_obstacle = true;
    }
    return true;
  });
  if (first >= 0) {
    out.first = im.links[static_cast<size_t>(first)].name;
    out.second = second_is_obstacle ? im.env->obstacles[static_cast<size_t>(second)].name
                                    : im.links[static_cast<size_t>(second)].name;
  }
  return out;
}

void CollisionChecker::linkDistances(std::vector<double>& per_link) const {
  auto& im = *impl_;
  per_link.assign(im.links.size(), im.max_distance);
  Impl::Hit hit{};
  // No link's threshold exceeds max_distance.
  const auto bound = [&im] { return im.max_distance; };
  im.selfCandidates(bound, [&](int a, int b) {
    auto& la = im.links[static_cast<size_t>(a)];
    auto& lb = im.links[static_cast<size_t>(b)];
    double& da = per_link[static_cast<size_t>(a)];
    double& db = per_link[static_cast<size_t>(b)];
    const double threshold = std::max(da, db);
    if (Impl::sphereGap(la, lb.centre_root, lb.radius) >= threshold) return true;
    if (im.linkVsLink(la, lb, threshold, hit)) {
      da = std::min(da, hit.distance);
      db = std::min(db, hit.distance);
    }
    return true;
  });
  im.obstacleCandidates(bound, [&](int a, size_t o) {
    auto& la = im.links[static_cast<size_t>(a)];
    double& da = per_link[static_cast<size_t>(a)];
    if (Impl::lowerBound(la.centre_root, la.radius, im.env->obstacles[o], da) >= da) return true;
    if (im.linkVsObstacle(la, o, da, hit)) da = hit.distance;
    return true;
  });
}

bool CollisionChecker::inCollision() const {
  auto& im = *impl_;
  constexpr double kContact = 0.0;  // only pairs whose spheres overlap can be in contact
  Impl::Hit hit{};
  const auto bound = [] { return kContact; };
  // visit returns false (stop) on the first contact.
  const bool free_self = im.selfCandidates(bound, [&](int a, int b) {
    auto& la = im.links[static_cast<size_t>(a)];
    auto& lb = im.links[static_cast<size_t>(b)];
    return Impl::sphereGap(la, lb.centre_root, lb.radius) >= kContact || !im.linkVsLink(la, lb, kContact, hit);
  });
  if (!free_self) return true;
  return !im.obstacleCandidates(bound, [&](int a, size_t o) {
    auto& la = im.links[static_cast<size_t>(a)];
    return Impl::lowerBound(la.centre_root, la.radius, im.env->obstacles[o], kContact) >= kContact ||
           !im.linkVsObstacle(la, o, kContact, hit);
  });
}

size_t CollisionChecker::selfPairCount() const { return impl_->self_pairs.size(); }

size_t CollisionChecker::environmentPairCount() const {
  return impl_->geometric_links.size() * impl_->env->obstacles.size();
}

}  // namespace dualpick::collision
