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

GeometryPtr makeGeometry(const kinematics::Shape& s) {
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
  return nullptr;
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Environment

struct Environment::Impl {
  struct Obstacle {
    std::string name;
    GeometryPtr geometry;  // null for a cloud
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
    double half_length = 0.0;  // of the capsule's segment along its z
    Eigen::Isometry3d T_root_shape = Eigen::Isometry3d::Identity();  // at the set poses
    std::unique_ptr<fcl::CollisionObjectd> object;        // for the cloud's broad phase
  };
  struct LinkData {
    std::string name;
    std::vector<ShapeData> shapes;
    Eigen::Vector3d centre_link = Eigen::Vector3d::Zero();  // bounding sphere of all shapes
    double radius = 0.0;
    Eigen::Vector3d centre_root = Eigen::Vector3d::Zero();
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

  // Candidate pairs: the callback decides whether a pair still matters (its threshold) and
  // receives its exact distance. Returns false when the callback asked to stop.
  struct Hit {
    double distance;
    Eigen::Vector3d p1, p2;
  };

  // Link shape vs the obstacle o's geometry; threshold: distances at or above it are not needed.
  bool linkVsObstacle(LinkData& link, size_t o, double threshold, Hit& hit) const {
    const auto& obstacle = env->obstacles[o];
    bool found = false;
    for (auto& s : link.shapes) {
      const double lb = (s.T_root_shape.translation() - obstacle.centre).norm() - s.radius - obstacle.radius;
      if (lb >= threshold) continue;
      double d;
      Eigen::Vector3d p1, p2;
      if (obstacle.geometry) {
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
    bool found = false;
    for (const auto& sa : a.shapes) {
      for (const auto& sb : b.shapes) {
        const double lb =
            (sa.T_root_shape.translation() - sb.T_root_shape.translation()).norm() - sa.radius - sb.radius;
        if (lb >= threshold) continue;
        Eigen::Vector3d p1, p2;
        double d;
        if (sa.round && sb.round) {
          const Eigen::Vector3d ha = sa.half_length * sa.T_root_shape.linear().col(2);
          const Eigen::Vector3d hb = sb.half_length * sb.T_root_shape.linear().col(2);
          const Eigen::Vector3d& ca = sa.T_root_shape.translation();
          const Eigen::Vector3d& cb = sb.T_root_shape.translation();
          d = roundDistance(ca - ha, ca + ha, sa.round_radius, cb - hb, cb + hb, sb.round_radius, &p1, &p2);
        } else {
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
      sd.geometry = makeGeometry(shape);
      sd.T_link_shape = shape.T_link_shape;
      sd.radius = boundingRadius(shape);
      sd.round = shape.type == kinematics::ShapeType::kSphere || shape.type == kinematics::ShapeType::kCapsule;
      sd.round_radius = shape.radius;
      sd.half_length = shape.type == kinematics::ShapeType::kCapsule ? 0.5 * shape.length : 0.0;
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
    for (auto& s : link.shapes) s.T_root_shape = T * s.T_link_shape;
  }
}

DistanceResult CollisionChecker::minDistance() const {
  auto& im = *impl_;
  DistanceResult out;
  out.distance = im.max_distance;
  Impl::Hit hit{};
  for (const auto& [a, b] : im.self_pairs) {
    auto& la = im.links[static_cast<size_t>(a)];
    auto& lb = im.links[static_cast<size_t>(b)];
    if (Impl::sphereGap(la, lb.centre_root, lb.radius) >= out.distance) continue;
    if (im.linkVsLink(la, lb, out.distance, hit)) {
      out = {hit.distance, la.name, lb.name, hit.p1, hit.p2};
    }
  }
  for (const int a : im.geometric_links) {
    auto& la = im.links[static_cast<size_t>(a)];
    for (size_t o = 0; o < im.env->obstacles.size(); ++o) {
      const auto& obstacle = im.env->obstacles[o];
      if (Impl::sphereGap(la, obstacle.centre, obstacle.radius) >= out.distance) continue;
      if (im.linkVsObstacle(la, o, out.distance, hit)) {
        out = {hit.distance, la.name, obstacle.name, hit.p1, hit.p2};
      }
    }
  }
  return out;
}

void CollisionChecker::linkDistances(std::vector<double>& per_link) const {
  auto& im = *impl_;
  per_link.assign(im.links.size(), im.max_distance);
  Impl::Hit hit{};
  for (const auto& [a, b] : im.self_pairs) {
    auto& la = im.links[static_cast<size_t>(a)];
    auto& lb = im.links[static_cast<size_t>(b)];
    double& da = per_link[static_cast<size_t>(a)];
    double& db = per_link[static_cast<size_t>(b)];
    const double threshold = std::max(da, db);
    if (Impl::sphereGap(la, lb.centre_root, lb.radius) >= threshold) continue;
    if (im.linkVsLink(la, lb, threshold, hit)) {
      da = std::min(da, hit.distance);
      db = std::min(db, hit.distance);
    }
  }
  for (const int a : im.geometric_links) {
    auto& la = im.links[static_cast<size_t>(a)];
    double& da = per_link[static_cast<size_t>(a)];
    for (size_t o = 0; o < im.env->obstacles.size(); ++o) {
      const auto& obstacle = im.env->obstacles[o];
      if (Impl::sphereGap(la, obstacle.centre, obstacle.radius) >= da) continue;
      if (im.linkVsObstacle(la, o, da, hit)) da = hit.distance;
    }
  }
}

bool CollisionChecker::inCollision() const {
  auto& im = *impl_;
  constexpr double kContact = 0.0;  // only pairs whose spheres overlap can be in contact
  Impl::Hit hit{};
  for (const auto& [a, b] : im.self_pairs) {
    auto& la = im.links[static_cast<size_t>(a)];
    auto& lb = im.links[static_cast<size_t>(b)];
    if (Impl::sphereGap(la, lb.centre_root, lb.radius) >= kContact) continue;
    if (im.linkVsLink(la, lb, kContact, hit)) return true;
  }
  for (const int a : im.geometric_links) {
    auto& la = im.links[static_cast<size_t>(a)];
    for (size_t o = 0; o < im.env->obstacles.size(); ++o) {
      const auto& obstacle = im.env->obstacles[o];
      if (Impl::sphereGap(la, obstacle.centre, obstacle.radius) >= kContact) continue;
      if (im.linkVsObstacle(la, o, kContact, hit)) return true;
    }
  }
  return false;
}

size_t CollisionChecker::selfPairCount() const { return impl_->self_pairs.size(); }

size_t CollisionChecker::environmentPairCount() const {
  return impl_->geometric_links.size() * impl_->env->obstacles.size();
}

}  // namespace dualpick::collision
