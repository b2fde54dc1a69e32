// CGAL Mesh_3 behind one seam: the only file that includes it (its headers
// take minutes and gigabytes to compile, so it stays in one translation
// unit).
//
// The solid is a Polyhedral_mesh_domain_with_features_3 of the input
// triangles; detect_features() protects the sharp edges as polylines (with
// protecting balls, so the boundary keeps its creases). Sizes: one field,
// the target edge length h(x) of TetOptions (the far size and the zones, as
// TetGen's callback reads it), turned into each criterion's own measure:
//  - cell_size bounds a tet's circumradius: a regular tet of edge h has
//    R = h sqrt(6) / 4;
//  - facet_size bounds a boundary facet's surface Delaunay ball radius,
//    about its circumradius: h / sqrt(3) for an equilateral triangle;
//  - edge_size bounds the spacing of the protecting balls along a feature,
//    the edge length there: h, or less where the crease curves (EdgeField).
// Mesh_3 refines, then perturbs and exudes slivers; both optimisers run
// without a time limit by default, so they get one here. CGAL's default
// random generator is seeded from the clock: it is reseeded (0) before each
// run so that two runs give the same mesh (unless a time limit cuts an
// optimiser short).

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Random.h>
#include <CGAL/exceptions.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "core/predicates.h"
#include "core/progress.h"
#include "surface/remesh.h"
#include "tetmesh/mesh3.h"
#include "tetmesh/validate.h"

namespace tthex {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default,
                                      CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index,
                                                     Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

// h(x) times a criterion's factor, as Mesh_3 asks for it.
struct Field {
  const TetOptions* sizing;
  double factor;
  K::FT operator()(const K::Point_3& p, int, const Domain::Index&) const {
    return factor * target_edge_size(*sizing, Point(p.x(), p.y(), p.z()));
  }
};

// How fast the protecting balls' spacing may grow along a crease, per unit
// of length (CreaseSpacing).
constexpr double kGrowth = 0.25;

// The protecting balls' spacing the input's creases need (creases: edges
// whose triangles' normals differ by more than the feature angle), so that
// the chords between the balls' centres stay within the facet distance d
// of them (Mesh_3 in CGAL 5.5 bounds the facets' distance only: at the
// input's mean edge the fandisk's creases ended 1.4e-3 of the diagonal
// from it). At a vertex where the crease turns by theta, its curvature is
// k = theta over the mean of its two segments (1/R on a faceted circle),
// and a chord of length L lies L^2 k / 8 inside it: L <= sqrt(8 d / k). A
// turn of more than 90 degrees needs no bound: detect_features() ends its
// polylines there, and a corner has a ball of its own. A ball swallows
// every crease point within it, so the spacing may grow by only kGrowth
// times the distance along the crease from where it is needed: part1's
// straight crease put a ball of radius 1.0 beside a crease arc of radius 1
// that needed 0.26, and the facets cut the arc by 7.1e-3 of the diagonal.
class CreaseSpacing {
 public:
  CreaseSpacing(const TriSurface& s, double angle_deg, double d);
  [[nodiscard]] std::size_t size() const { return segs_.size(); }
  //! The spacing at the crease point nearest p (+inf: no bound).
  [[nodiscard]] double at(const K::Point_3& p) const {
    if (segs_.empty()) return std::numeric_limits<double>::infinity();
    const auto [q, it] = tree_->closest_point_and_primitive(p);
    const auto i = static_cast<std::size_t>(it - segs_.begin());
    const double len = std::sqrt(CGAL::to_double(it->squared_length()));
    const double t =
        std::sqrt(CGAL::to_double(CGAL::squared_distance(it->source(), q)));
    return std::min(spacing_.at(ends_[i][0]) + kGrowth * t,
                    spacing_.at(ends_[i][1]) + kGrowth * (len - t));
  }

 private:
  using SegIt = std::vector<K::Segment_3>::const_iterator;
  using Tree = CGAL::AABB_tree<
      CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, SegIt>>>;
  void relax(const TriSurface& s,
             const std::unordered_map<std::uint32_t,
                                      std::vector<std::uint32_t>>& arms);
  std::vector<K::Segment_3> segs_;
  std::vector<std::array<std::uint32_t, 2>> ends_;
  std::unordered_map<std::uint32_t, double> spacing_;  // per crease vertex
  std::unique_ptr<Tree> tree_;
};

CreaseSpacing::CreaseSpacing(const TriSurface& s, double angle_deg, double d) {
  const auto creases = crease_edges(s, angle_deg);
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> arms;
  for (const auto& [u, v] : creases) {
    arms[u].push_back(v);
    arms[v].push_back(u);
  }
  for (const auto& [v, a] : arms) {
    spacing_[v] = std::numeric_limits<double>::infinity();
    if (a.size() != 2) continue;  // a corner
    const Point in = s.points[v] - s.points[a[0]];
    const Point out = s.points[a[1]] - s.points[v];
    const double turn =
        std::acos(std::clamp(in.normalized().dot(out.normalized()), -1.0, 1.0));
    if (!(turn > 0) || turn > M_PI / 2) continue;
    const double k = turn / (0.5 * (in.norm() + out.norm()));
    spacing_[v] = std::sqrt(8 * d / k);
  }
  relax(s, arms);
  for (const auto& [u, v] : creases) {
    const Point& a = s.points[u];
    const Point& b = s.points[v];
    segs_.emplace_back(K::Point_3(a.x(), a.y(), a.z()),
                       K::Point_3(b.x(), b.y(), b.z()));
    ends_.push_back({u, v});
  }
  if (segs_.empty()) return;
  tree_ = std::make_unique<Tree>(segs_.cbegin(), segs_.cend());
  tree_->accelerate_distance_queries();
}

// spacing(v) <= spacing(u) + kGrowth |uv| along the creases (Dijkstra).
void CreaseSpacing::relax(
    const TriSurface& s,
    const std::unordered_map<std::uint32_t, std::vector<std::uint32_t>>& arms) {
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (const auto& [v, sp] : spacing_)
    if (std::isfinite(sp)) heap.emplace(sp, v);
  while (!heap.empty()) {
    const auto [sp, u] = heap.top();
    heap.pop();
    if (sp > spacing_[u]) continue;
    for (std::uint32_t v : arms.at(u)) {
      const double c = sp + kGrowth * (s.points[v] - s.points[u]).norm();
      if (c < spacing_[v]) {
        spacing_[v] = c;
        heap.emplace(c, v);
      }
    }
  }
}

// The protecting balls' spacing along a crease: h(x), and no more than the
// creases need (CreaseSpacing); not below h / 16, which bounds the balls a
// tight curve takes.
struct EdgeField {
  const TetOptions* sizing;
  const CreaseSpacing* crease;
  K::FT operator()(const K::Point_3& p, int, const Domain::Index&) const {
    const double h = target_edge_size(*sizing, Point(p.x(), p.y(), p.z()));
    const double sp = crease->at(p);
    if (!std::isfinite(sp)) return h;
    return std::clamp(sp, h / 16, h);
  }
};

double mean_edge(const TriSurface& s) {
  double sum = 0;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k)
      sum += (s.points[t[k]] - s.points[t[(k + 1) % 3]]).norm();
  return s.triangles.empty() ? 0 : sum / (3.0 * s.triangles.size());
}

Polyhedron to_polyhedron(const TriSurface& s) {
  std::vector<K::Point_3> pts;
  pts.reserve(s.points.size());
  for (const Point& p : s.points) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(s.triangles.size());
  for (const auto& t : s.triangles) faces.push_back({t[0], t[1], t[2]});
  Polyhedron poly;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, faces, poly);
  return poly;
}

// The cells in the complex, their vertices numbered by first use.
TetMesh to_tet_mesh(const C3t3& c3t3) {
  TetMesh m;
  std::unordered_map<Tr::Vertex_handle, std::uint32_t> id;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end();
       ++c) {
    TetCorners t;
    for (int i = 0; i < 4; ++i) {
      const Tr::Vertex_handle v = c->vertex(i);
      auto [it, fresh] = id.try_emplace(v, 0u);
      if (fresh) {
        const auto& p = v->point().point();
        it->second = m.add_node(Point(p.x(), p.y(), p.z())).idx();
      }
      t[static_cast<std::size_t>(i)] = NodeId(it->second);
    }
    const int o =
        orient3d(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3]));
    if (o == 0) throw BackendError("CGAL Mesh_3 produced a flat tet");
    if (o < 0) std::swap(t[2], t[3]);
    m.add_tet(t, 0);
  }
  return m;
}

double min_dihedral_deg(const TetMesh& m) {
  static constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3},
                                       {0, 3, 1, 2}, {1, 2, 0, 3},
                                       {1, 3, 0, 2}, {2, 3, 0, 1}};
  double lo = 180;
  for (std::size_t t = 0; t < m.num_tets(); ++t) {
    const TetCorners& c = m.tet(TetId(t));
    for (const auto& e : kEdges) {
      const Point a = m.point(c[e[0]]), b = m.point(c[e[1]]);
      const Point u = (b - a).normalized();
      Point p = m.point(c[e[2]]) - a, q = m.point(c[e[3]]) - a;
      p -= p.dot(u) * u;
      q -= q.dot(u) * u;
      const double cosv = p.normalized().dot(q.normalized());
      lo = std::min(lo, std::acos(std::clamp(cosv, -1.0, 1.0)) * 180 / M_PI);
    }
  }
  return lo;
}

void validate(const Mesh3Options& o) {
  if (!(o.feature_angle_deg > 0 && o.feature_angle_deg < 180))
    throw InvalidInput("mesh3: the feature angle must be in (0, 180)");
  if (!(o.facet_angle > 0 && o.facet_angle <= 30))
    throw InvalidInput("mesh3: the facet angle must be in (0, 30]");
  if (!(o.radius_edge > 2))
    throw InvalidInput(
        "mesh3: the radius-edge bound must be > 2 (Mesh_3 terminates only "
        "above 2)");
  if (!(o.facet_distance >= 0 && o.perturb_seconds >= 0 &&
        o.exude_seconds >= 0))
    throw InvalidInput("mesh3: facet distance and time limits must be >= 0");
}

// Mesh_3 meshes the domain, not a manifold of it: where the solid is
// thinner than the sizes (the cheese's walls at its default size), cells
// can meet at an edge or a vertex alone, and a flat cell can stand on its
// own (the femur's stay pinched at 0.6 times its default size and with no
// features, so a smaller size is no sure cure). Dicing such tets cannot give a
// valid hex mesh (the cheese's made an inverted hex, refused only after
// smoothing), so they are refused here, with what was wrong.
void refuse_nonmanifold(const TetMesh& m, double edge_size) {
  const TetProblems p = check_tet_mesh(m);
  if (p.nonmanifold_nodes.empty() && p.nonmanifold_edges.empty() &&
      p.overshared_faces.empty())
    return;
  char size[32];
  std::snprintf(size, sizeof size, "%.3g", edge_size);
  throw BackendError(
      "CGAL Mesh_3's tets are not a manifold solid (" +
      std::to_string(p.nonmanifold_nodes.size()) + " non-manifold nodes, " +
      std::to_string(p.nonmanifold_edges.size()) + " non-manifold edges, " +
      std::to_string(p.overshared_faces.size()) +
      " faces in more than 2 tets, " + std::to_string(p.components) +
      " face-connected parts) at edge size " + size +
      ": Mesh_3 pinches a solid where it is thinner than its cells or its "
      "surface comes close to itself; a smaller edge size may help, or mesh "
      "with TetGen");
}

}  // namespace

double mesh3_edge_size(const TriSurface& s, const TetOptions& sizing) {
  if (sizing.edge_size > 0) return sizing.edge_size;
  if (sizing.max_volume > 0)
    return std::cbrt(6 * std::sqrt(2.0) * sizing.max_volume);
  return mean_edge(s);
}

TetMesh mesh3_tetrahedralize(const TriSurface& s, const TetOptions& sizing,
                             const Mesh3Options& opt, Mesh3Report* report) {
  validate(opt);
  if (s.triangles.empty()) throw InvalidInput("mesh3: the surface is empty");
  TetOptions field = sizing;
  field.edge_size = mesh3_edge_size(s, sizing);
  const double facet_distance =
      opt.facet_distance > 0 ? opt.facet_distance : 1e-3 * bbox_diagonal(s);
  Mesh3Report rep;
  rep.edge_size = field.edge_size;
  rep.facet_distance = facet_distance;
  TetMesh m;
  try {
    namespace p = CGAL::parameters;
    CGAL::get_default_random() = CGAL::Random(0);
    Polyhedron poly = to_polyhedron(s);
    Domain domain(poly);
    domain.detect_features(opt.feature_angle_deg);
    const CreaseSpacing crease(s, opt.feature_angle_deg, facet_distance);
    rep.feature_edges = crease.size();
    const Criteria criteria(p::edge_size = EdgeField{&field, &crease},
                            p::facet_angle = opt.facet_angle,
                            p::facet_size = Field{&field, 1 / std::sqrt(3.0)},
                            p::facet_distance = facet_distance,
                            p::cell_radius_edge_ratio = opt.radius_edge,
                            p::cell_size = Field{&field, std::sqrt(6.0) / 4});
    Timer tr;
    C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_perturb(),
                                        p::no_exude());
    rep.refine_seconds = tr.seconds();
    Timer to;
    if (opt.perturb_seconds > 0)
      CGAL::perturb_mesh_3(c3t3, domain, p::time_limit = opt.perturb_seconds);
    if (opt.exude_seconds > 0)
      CGAL::exude_mesh_3(c3t3, p::time_limit = opt.exude_seconds);
    rep.optimise_seconds = to.seconds();
    m = to_tet_mesh(c3t3);
  } catch (const CGAL::Failure_exception& e) {
    throw BackendError(std::string("CGAL Mesh_3 failed: ") + e.what());
  }
  if (m.num_tets() == 0) throw BackendError("CGAL Mesh_3 made no tet");
  refuse_nonmanifold(m, field.edge_size);
  rep.min_dihedral_deg = min_dihedral_deg(m);
  if (report) *report = rep;
  return m;
}

}  // namespace tthex
