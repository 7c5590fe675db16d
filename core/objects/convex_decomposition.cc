#include "dualpick/core/objects/convex_decomposition.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

// Third-party C headers.
extern "C" {
#include <libqhull_r/qhull_ra.h>
}
#include <HACD/hacdHACD.h>

namespace dualpick::objects {
namespace {

// Squared distance from p to triangle (a, b, c), by the region of p's projection.
double pointTriangleDistanceSq(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (ap - ab * (d1 / (d1 - d3))).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (ap - ac * (d2 / (d2 - d6))).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (p - (b + (c - b) * w)).squaredNorm();
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return std::min({ap.squaredNorm(), bp.squaredNorm(), cp.squaredNorm()});
  const double v = vb / denom, w = vc / denom;
  return (ap - ab * v - ac * w).squaredNorm();
}

struct FileCloser {
  void operator()(FILE* f) const {
    if (f != nullptr) std::fclose(f);
  }
};

}  // namespace

double ConvexHull::volume() const {
  if (vertices.empty()) return 0.0;
  const Eigen::Vector3d& o = vertices.front();
  double v = 0.0;
  for (const auto& t : triangles) {
    v += (vertices[t[0]] - o).dot((vertices[t[1]] - o).cross(vertices[t[2]] - o));
  }
  return v / 6.0;
}

double ConvexHull::planeDistance(const Eigen::Vector3d& p) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& pl : planes) best = std::max(best, pl.head<3>().dot(p) + pl[3]);
  return best;
}

double ConvexHull::distance(const Eigen::Vector3d& p) const {
  if (planeDistance(p) <= 0.0) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : triangles) {
    best = std::min(best, pointTriangleDistanceSq(p, vertices[t[0]], vertices[t[1]], vertices[t[2]]));
  }
  return std::sqrt(best);
}

ConvexHull convexHull(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) {
    throw std::invalid_argument("convex hull needs at least 4 points, got " + std::to_string(points.size()));
  }
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("convex hull: a point is not finite");
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  }
  std::unique_ptr<FILE, FileCloser> sink(std::fopen("/dev/null", "w"));
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, sink.get());
  char command[] = "qhull Qt";
  const int exitcode = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, command,
                                    nullptr, sink.get());
  ConvexHull hull;
  if (exitcode == 0) {
    std::vector<int> index(points.size(), -1);
    vertexT* vertex;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      if (id >= 0 && id < static_cast<int>(points.size()) && index[id] < 0) {
        index[id] = static_cast<int>(hull.vertices.size());
        hull.vertices.push_back(points[id]);
      }
    }
    facetT* facet;
    FORALLfacets {
      if (facet->upperdelaunay && qh->ATinfinity) continue;
      std::vector<int> ids;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) ids.push_back(index[qh_pointid(qh, vertex->point)]);
      if (ids.size() != 3) continue;  // Qt triangulates every facet
      const Eigen::Vector3d n(facet->normal[0], facet->normal[1], facet->normal[2]);
      Eigen::Vector3i t(ids[0], ids[1], ids[2]);
      const Eigen::Vector3d& a = hull.vertices[t[0]];
      if ((hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).dot(n) < 0) std::swap(t[1], t[2]);
      hull.triangles.push_back(t);
      hull.planes.emplace_back(n.x(), n.y(), n.z(), facet->offset);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (exitcode != 0 || hull.triangles.size() < 4) {
    throw std::invalid_argument("convex hull of " + std::to_string(points.size()) +
                                " points failed: they are coplanar or degenerate (qhull exit code " +
                                std::to_string(exitcode) + ")");
  }
  return hull;
}

std::vector<Eigen::Vector4d> hullPlanes(const std::vector<Eigen::Vector3d>& points) {
  return convexHull(points).planes;
}

ConvexHull partHull(const ConvexPart& part, double min_thickness) {
  const auto& pts = part.points;
  if (pts.empty()) throw std::invalid_argument("convex part '" + part.name + "' has no points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  std::vector<Eigen::Vector3d> points = pts;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis = eig.eigenvectors().col(k);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : pts) {
      lo = std::min(lo, axis.dot(p - mean));
      hi = std::max(hi, axis.dot(p - mean));
    }
    if (hi - lo < min_thickness) {
      const double grow = 0.5 * (min_thickness - (hi - lo));
      const size_t n = points.size();
      for (size_t i = 0; i < n; ++i) {
        points.push_back(points[i] + grow * axis);
        points[i] -= grow * axis;
      }
    }
  }
  try {
    return convexHull(points);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("convex part '" + part.name + "': " + e.what());
  }
}

std::vector<ConvexPart> decomposeConvex(const TriangleMesh& input, const ConvexDecompositionOptions& options) {
  if (options.max_parts < 1) {
    throw std::invalid_argument("convex decomposition option max_parts must be >= 1, got " +
                                std::to_string(options.max_parts));
  }
  if (options.max_vertices_per_part < 4) {
    throw std::invalid_argument("convex decomposition option max_vertices_per_part must be >= 4, got " +
                                std::to_string(options.max_vertices_per_part));
  }
  if (!(options.concavity >= 0.0) || !(options.connect_distance >= 0.0) || !(options.min_thickness > 0.0) ||
      !(options.simplify_tolerance >= 0.0)) {
    throw std::invalid_argument(
        "convex decomposition options concavity, connect_distance, simplify_tolerance must be >= 0 and "
        "min_thickness > 0");
  }
  if (input.empty()) throw std::invalid_argument("convex decomposition of an empty mesh");
  TriangleMesh mesh = options.simplify_tolerance > 0.0 ? welded(input, options.simplify_tolerance) : input;
  if (options.max_triangles > 0 && static_cast<int>(mesh.triangles.size()) > options.max_triangles) {
    double tolerance = std::max(options.simplify_tolerance, 1e-3 * input.bounds().sizes().maxCoeff());
    while (static_cast<int>(mesh.triangles.size()) > options.max_triangles) {
      mesh = welded(input, tolerance);
      tolerance *= 1.5;
    }
  }
  if (mesh.empty()) throw std::invalid_argument("convex decomposition: the simplified mesh is empty");

  // HACD works best on coordinates in [0, 1000] (its own normalisation convention): map the
  // bounding box there and scale the lengths with it.
  const Eigen::AlignedBox3d box = mesh.bounds();
  const double extent = box.sizes().maxCoeff();
  if (!(extent > 0.0)) throw std::invalid_argument("convex decomposition of a mesh with zero extent");
  const double s = 1000.0 / extent;
  const Eigen::Vector3d origin = box.min();

  std::vector<HACD::Vec3<HACD::Real>> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d q = s * (v - origin);
    points.emplace_back(q.x(), q.y(), q.z());
  }
  std::vector<HACD::Vec3<long>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);

  auto run = [&](size_t min_clusters, double concavity) {
    std::vector<HACD::Vec3<HACD::Real>> pts = points;  // HACD may modify its input
    std::vector<HACD::Vec3<long>> tris = triangles;
    auto hacd = std::make_unique<HACD::HACD>();
    hacd->SetPoints(pts.data());
    hacd->SetNPoints(pts.size());
    hacd->SetTriangles(tris.data());
    hacd->SetNTriangles(tris.size());
    hacd->SetCompacityWeight(options.compacity_weight);
    hacd->SetVolumeWeight(options.volume_weight);
    hacd->SetConnectDist(s * options.connect_distance);
    hacd->SetNClusters(min_clusters);
    hacd->SetNVerticesPerCH(static_cast<size_t>(options.max_vertices_per_part));
    hacd->SetConcavity(concavity);
    hacd->SetAddExtraDistPoints(options.add_extra_distance_points);
    hacd->SetAddNeighboursDistPoints(false);
    hacd->SetAddFacesPoints(options.add_face_points);
    if (!hacd->Compute()) throw std::runtime_error("convex decomposition: HACD failed on a mesh of " +
                                                   std::to_string(tris.size()) + " triangles");
    std::vector<ConvexPart> parts;
    for (size_t c = 0; c < hacd->GetNClusters(); ++c) {
      const size_t np = hacd->GetNPointsCH(c), nt = hacd->GetNTrianglesCH(c);
      if (np == 0) continue;
      std::vector<HACD::Vec3<HACD::Real>> ch_points(np);
      std::vector<HACD::Vec3<long>> ch_triangles(std::max<size_t>(nt, 1));
      if (!hacd->GetCH(c, ch_points.data(), ch_triangles.data())) continue;
      ConvexPart part;
      for (const auto& p : ch_points) part.points.push_back(origin + Eigen::Vector3d(p.X(), p.Y(), p.Z()) / s);
      parts.push_back(std::move(part));
    }
    return parts;
  };

  std::vector<ConvexPart> parts = run(1, s * options.concavity);
  if (static_cast<int>(parts.size()) > options.max_parts) {
    parts = run(static_cast<size_t>(options.max_parts), std::numeric_limits<double>::max());
  }
  if (parts.empty()) {
    throw std::runtime_error("convex decomposition: HACD produced no convex part for a mesh of " +
                             std::to_string(mesh.triangles.size()) + " triangles");
  }
  // Canonical part points: the hull's vertices (thickened when flat), in a fixed order.
  std::vector<ConvexHull> hulls;
  for (size_t k = 0; k < parts.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "part_%02zu", k);
    parts[k].name = name;
    hulls.push_back(partHull(parts[k], options.min_thickness));
    parts[k].points = hulls.back().vertices;
  }
  if (options.cover_vertices) {
    constexpr double kInside = 1e-6;  // m
    std::vector<bool> grown(parts.size(), false);
    for (const auto& v : input.vertices) {
      double best = std::numeric_limits<double>::infinity();
      size_t nearest = 0;
      for (size_t k = 0; k < hulls.size(); ++k) {
        if (hulls[k].planeDistance(v) >= best) continue;
        const double d = hulls[k].distance(v);
        if (d < best) best = d, nearest = k;
        if (best <= kInside) break;
      }
      if (best > kInside) {
        parts[nearest].points.push_back(v);
        grown[nearest] = true;
      }
    }
    for (size_t k = 0; k < parts.size(); ++k) {
      if (grown[k]) parts[k].points = partHull(parts[k], options.min_thickness).vertices;
    }
  }
  return parts;
}

double coverageDistance(const TriangleMesh& surface, const std::vector<ConvexPart>& parts, int samples,
                        unsigned seed) {
  if (parts.empty()) throw std::invalid_argument("coverageDistance: no convex parts");
  if (samples < 1) throw std::invalid_argument("coverageDistance: samples must be >= 1, got " + std::to_string(samples));
  std::vector<ConvexHull> hulls;
  hulls.reserve(parts.size());
  for (const auto& part : parts) hulls.push_back(partHull(part, 1e-9));
  double worst = 0.0;
  for (const auto& p : sampleSurface(surface, samples, seed)) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& hull : hulls) {
      if (hull.planeDistance(p) >= best) continue;  // a lower bound already worse
      best = std::min(best, hull.distance(p));
      if (best == 0.0) break;
    }
    worst = std::max(worst, best);
  }
  return worst;
}

MassProperties massFromParts(const std::vector<ConvexPart>& parts, double min_thickness) {
  if (parts.empty()) throw std::invalid_argument("massFromParts: no convex parts");
  std::vector<MassProperties> each;
  MassProperties total;
  for (const auto& part : parts) {
    each.push_back(massProperties(partHull(part, min_thickness).mesh()));
    total.volume += each.back().volume;
    total.centroid += each.back().volume * each.back().centroid;
  }
  if (!(total.volume > 0.0)) throw std::runtime_error("massFromParts: the parts have no volume");
  total.centroid /= total.volume;
  for (const auto& m : each) {
    const Eigen::Vector3d d = m.centroid - total.centroid;
    total.inertia_unit += m.inertia_unit + m.volume * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return total;
}

double excessVolume(const TriangleMesh& surface, const std::vector<ConvexPart>& parts) {
  double hulls = 0.0;
  for (const auto& part : parts) hulls += partHull(part, 1e-9).volume();
  return hulls - massProperties(surface).volume;
}

}  // namespace dualpick::objects
