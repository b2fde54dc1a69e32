// Surface remeshing (CGAL PMP isotropic_remeshing, patch by patch) and the
// fidelity measures (two-sided Hausdorff distance, feature edges kept).
//
// CGAL 5.5's isotropic_remeshing takes one target length per call, so the
// sizing follows the geometry through the patches between feature edges:
// each patch is remeshed on its own, with the length its curvature needs
// (docs/meshing.md gives the rule). Patches go from the coarsest to the
// finest, so a shared feature polyline ends at the finer length; a patch
// whose border a finer neighbour split is then remeshed once more with its
// border protected, which replaces the fans the splits left in it.

#include "surface/remesh.h"

#include "core/error.h"
#include "core/progress.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/tangential_relaxation.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <utility>

namespace tthex {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;
using V3 = K::Vector_3;
using Mesh = CGAL::Surface_mesh<P3>;
using VI = Mesh::Vertex_index;
using FI = Mesh::Face_index;
using EI = Mesh::Edge_index;
using HI = Mesh::Halfedge_index;
namespace PMP = CGAL::Polygon_mesh_processing;

constexpr double kDeg = std::numbers::pi / 180.0;

Mesh to_mesh(const TriSurface& s) {
  Mesh m;
  m.reserve(static_cast<Mesh::size_type>(s.points.size()),
            static_cast<Mesh::size_type>(3 * s.triangles.size() / 2),
            static_cast<Mesh::size_type>(s.triangles.size()));
  for (const Point& p : s.points) m.add_vertex(P3(p.x(), p.y(), p.z()));
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& v = s.triangles[t];
    if (m.add_face(VI(v[0]), VI(v[1]), VI(v[2])) == Mesh::null_face())
      throw TopologyError("remesh: surface triangle " + std::to_string(t) +
                          " makes the surface non-manifold or misoriented "
                          "(run require_solid() first)");
  }
  return m;
}

// A mesh from a soup that need not be consistently oriented or manifold
// (CGAL duplicates pinched vertices): for distances only.
Mesh soup_mesh(const TriSurface& s) {
  std::vector<P3> pts;
  pts.reserve(s.points.size());
  for (const Point& p : s.points) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(s.triangles.size());
  for (const auto& t : s.triangles) polys.push_back({t[0], t[1], t[2]});
  PMP::orient_polygon_soup(pts, polys);
  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, m);
  return m;
}

TriSurface from_mesh(const Mesh& m) {
  TriSurface s;
  std::vector<std::uint32_t> id(
      m.number_of_vertices() + m.number_of_removed_vertices(),
      std::numeric_limits<std::uint32_t>::max());
  for (FI f : m.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (VI v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      std::uint32_t& i = id[v.idx()];
      if (i == std::numeric_limits<std::uint32_t>::max()) {
        i = static_cast<std::uint32_t>(s.points.size());
        const P3& p = m.point(v);
        s.points.emplace_back(p.x(), p.y(), p.z());
      }
      t[k++] = i;
    }
    s.triangles.push_back(t);
  }
  return s;
}

// Feature edges, patch ids and feature degrees from CGAL's segmentation.
struct Features {
  Mesh::Property_map<EI, bool> edge;
  Mesh::Property_map<FI, std::size_t> patch;
  Mesh::Property_map<VI, int> degree;
  std::size_t patches = 0;
};

Features segment(Mesh& m, double angle_deg) {
  Features f;
  f.edge = m.add_property_map<EI, bool>("e:feature", false).first;
  f.patch = m.add_property_map<FI, std::size_t>("f:patch", 0).first;
  f.degree = m.add_property_map<VI, int>("v:feature_degree", 0).first;
  f.patches = PMP::sharp_edges_segmentation(
      m, angle_deg, f.edge, f.patch,
      CGAL::parameters::vertex_feature_degree_map(f.degree).first_index(0));
  return f;
}

// Fixed vertices: where 1 or 3+ feature edges meet, or where a feature
// polyline turns by more than the feature angle (relaxation would round
// such a kink off, since CGAL moves a polyline vertex towards the midpoint
// of its two polyline neighbours).
std::size_t mark_corners(const Mesh& m, const Features& f, double angle_deg,
                         Mesh::Property_map<VI, bool> corner) {
  const double cos_limit = std::cos((180.0 - angle_deg) * kDeg);
  std::size_t n = 0;
  for (VI v : m.vertices()) {
    const int d = f.degree[v];
    if (d == 0) continue;
    bool fixed = d != 2;
    if (d == 2) {
      std::vector<V3> arms;
      for (HI h : CGAL::halfedges_around_target(m.halfedge(v), m))
        if (f.edge[m.edge(h)])
          arms.push_back(m.point(m.source(h)) - m.point(v));
      if (arms.size() == 2) {
        const double c =
            arms[0] * arms[1] /
            std::sqrt(arms[0].squared_length() * arms[1].squared_length());
        fixed = c > cos_limit;
      }
    }
    corner[v] = fixed;
    n += fixed;
  }
  return n;
}

P3 centroid(const Mesh& m, FI f) {
  const HI h = m.halfedge(f);
  return CGAL::centroid(m.point(m.source(h)), m.point(m.target(h)),
                        m.point(m.target(m.next(h))));
}

// The length each patch needs to stay within tol of the input: over its
// non-feature edges, the smaller of the chord rule sqrt(27 tol / (8 kappa))
// (an equilateral triangle of side a = 4/3 L, the longest CGAL keeps, lies
// a^2 kappa / 6 inside a surface of curvature kappa at its centroid) for
// the curvature kappa = theta / d (theta the angle between the two
// triangles' normals, d the distance of their centroids, taken as at least
// `floor`, which the sizing cannot resolve anyway and which keeps needle
// triangles' normal noise from counting as curvature) and the crease rule
// 3 tol / sin(theta): a chord of length 4/3 L across a crease of the input
// facets cuts it by at most 4/3 L sin(theta) / 4.
std::vector<double> patch_need(const Mesh& m, const Features& f, double tol,
                               double floor) {
  std::vector<double> need(f.patches, std::numeric_limits<double>::infinity());
  for (EI e : m.edges()) {
    if (f.edge[e] || m.is_border(e)) continue;
    const HI h = m.halfedge(e);
    const FI a = m.face(h), b = m.face(m.opposite(h));
    const V3 na = PMP::compute_face_normal(a, m),
             nb = PMP::compute_face_normal(b, m);
    const double sine = std::sqrt(CGAL::cross_product(na, nb).squared_length());
    const double theta = std::atan2(sine, na * nb);
    if (!(theta > 0)) continue;
    const double d = std::max(floor, std::sqrt(CGAL::squared_distance(
                                         centroid(m, a), centroid(m, b))));
    const double l =
        std::min(std::sqrt(27.0 / 8.0 * tol * d / theta), 3.0 * tol / sine);
    double& n = need[f.patch[a]];
    n = std::min(n, l);
  }
  return need;
}

// Patches that share a feature edge.
std::set<std::pair<std::size_t, std::size_t>> patch_pairs(const Mesh& m,
                                                          const Features& f) {
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  for (EI e : m.edges()) {
    if (!f.edge[e] || m.is_border(e)) continue;
    const HI h = m.halfedge(e);
    const std::size_t p = f.patch[m.face(h)],
                      q = f.patch[m.face(m.opposite(h))];
    if (p != q) pairs.emplace(std::min(p, q), std::max(p, q));
  }
  return pairs;
}

struct Sizing {
  std::vector<double> length;  // per patch
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  double lmin = 0, lmax = 0;
};

Sizing patch_sizing(const Mesh& m, const Features& f, const RemeshOptions& opt,
                    double diag) {
  Sizing s;
  s.lmax = opt.max_edge > 0 ? opt.max_edge : diag / 30.0;
  s.lmin = std::min(s.lmax, opt.min_edge > 0 ? opt.min_edge : s.lmax / 64.0);
  const double tol =
      opt.chord_tolerance > 0 ? opt.chord_tolerance : 7e-4 * diag;
  s.length = patch_need(m, f, tol, s.lmin);
  for (double& l : s.length) l = std::clamp(l, s.lmin, s.lmax);
  // grading: no patch more than `grading` times coarser than a neighbour
  s.pairs = patch_pairs(m, f);
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [p, q] : s.pairs) {
      double &lp = s.length[p], &lq = s.length[q];
      if (lp > opt.grading * lq * (1 + 1e-12))
        lp = opt.grading * lq, changed = true;
      if (lq > opt.grading * lp * (1 + 1e-12))
        lq = opt.grading * lp, changed = true;
    }
  }
  // down to the next step lmax / sqrt(2)^k, so that patches share calls
  for (double& l : s.length)
    l = s.lmax *
        std::pow(std::sqrt(0.5), std::ceil(2 * std::log2(s.lmax / l) - 1e-9));
  return s;
}

double estimated_triangles(const Mesh& m, const Features& f, const Sizing& s) {
  std::vector<double> area(f.patches, 0.0);
  for (FI t : m.faces()) area[f.patch[t]] += PMP::face_area(t, m);
  double n = 0;
  for (std::size_t p = 0; p < f.patches; ++p)
    n += area[p] / (std::sqrt(3.0) / 4.0 * s.length[p] * s.length[p]);
  return n;
}

void check_options(const RemeshOptions& o) {
  if (!(o.feature_angle_deg > 0 && o.feature_angle_deg < 180))
    throw InvalidInput(
        "remesh: feature angle must lie in (0, 180) degrees, not " +
        std::to_string(o.feature_angle_deg));
  if (!(o.max_edge >= 0) || !(o.min_edge >= 0) || !(o.chord_tolerance >= 0) ||
      !(o.grading >= 1) || o.iterations < 1)
    throw InvalidInput(
        "remesh: lengths must be >= 0, grading >= 1, iterations >= 1");
}

using Segment = K::Segment_3;
using SegIt = std::vector<Segment>::const_iterator;
using SegTree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, SegIt>>>;
using Tri = K::Triangle_3;
using TriIt = std::vector<Tri>::const_iterator;
using TriTree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, TriIt>>>;
using PatchPair = std::pair<std::size_t, std::size_t>;

// The two patches on either side of halfedge h's edge, in order.
PatchPair sides(const Mesh& m, const Features& f, HI h) {
  const std::size_t p = f.patch[m.face(h)], q = f.patch[m.face(m.opposite(h))];
  return {std::min(p, q), std::max(p, q)};
}

// The input surface, kept for projection: its triangles per patch and its
// feature segments per pair of patches. Every pass projects onto these, not
// onto the partly remeshed surface, so errors do not add up over passes.
class Reference {
 public:
  Reference(const Mesh& m, const Features& f) : tris_(f.patches) {
    for (FI t : m.faces()) {
      const HI h = m.halfedge(t);
      tris_[f.patch[t]].emplace_back(m.point(m.source(h)), m.point(m.target(h)),
                                     m.point(m.target(m.next(h))));
    }
    for (const auto& v : tris_) {
      trees_.push_back(std::make_unique<TriTree>(v.begin(), v.end()));
      trees_.back()->accelerate_distance_queries();
    }
    for (EI e : m.edges())
      if (f.edge[e]) {
        const HI h = m.halfedge(e);
        segs_[sides(m, f, h)].emplace_back(m.point(m.source(h)),
                                           m.point(m.target(h)));
      }
    for (const auto& [key, v] : segs_) {
      auto& t = seg_trees_[key] = std::make_unique<SegTree>(v.begin(), v.end());
      t->accelerate_distance_queries();
    }
  }
  [[nodiscard]] P3 on_patch(std::size_t p, const P3& q) const {
    return tris_[p].empty() ? q : trees_[p]->closest_point(q);
  }
  [[nodiscard]] P3 on_polyline(const PatchPair& key, const P3& q) const {
    const auto it = seg_trees_.find(key);
    return it == seg_trees_.end() ? q : it->second->closest_point(q);
  }

 private:
  std::vector<std::vector<Tri>> tris_;
  std::vector<std::unique_ptr<TriTree>> trees_;
  std::map<PatchPair, std::vector<Segment>> segs_;
  std::map<PatchPair, std::unique_ptr<SegTree>> seg_trees_;
};

// CGAL's projection step for vertices inside a patch: onto the input
// patch.
struct ToInputPatch {
  const Mesh* m;
  const Features* f;
  const Reference* ref;
  P3 operator()(VI v) const {
    HI h = m->halfedge(v);
    if (m->is_border(h)) h = m->opposite(h);
    return ref->on_patch(f->patch[m->face(h)], m->point(v));
  }
};

// CGAL 5.5 projects no vertex on a patch border, and its relaxation moves
// a polyline vertex towards the midpoint of its neighbours, which shrinks a
// curved feature a little every iteration; so after each iteration every
// polyline vertex (not a corner) goes back onto the input's feature
// segments between the same two patches.
void project_polylines(Mesh& m, const Features& f,
                       Mesh::Property_map<VI, bool> corner,
                       const Reference& ref) {
  for (VI v : m.vertices()) {
    if (corner[v] || m.is_isolated(v)) continue;
    HI along;
    int n = 0;
    for (HI h : CGAL::halfedges_around_target(m.halfedge(v), m))
      if (f.edge[m.edge(h)]) along = h, ++n;
    if (n != 2) continue;
    // a move that turns a face over (a vertex near a kink may find the
    // other arm's segment closest) is not made
    const P3 old = m.point(v);
    std::vector<V3> before;
    for (FI t : CGAL::faces_around_target(m.halfedge(v), m))
      if (t != Mesh::null_face())
        before.push_back(PMP::compute_face_normal(t, m));
    m.point(v) = ref.on_polyline(sides(m, f, along), old);
    std::size_t k = 0;
    for (FI t : CGAL::faces_around_target(m.halfedge(v), m))
      if (t != Mesh::null_face() &&
          !(PMP::compute_face_normal(t, m) * before[k++] > 0.5)) {
        m.point(v) = old;
        break;
      }
  }
}

// The tangential relaxation of one remeshing iteration, on the vertices of
// the given faces. CGAL 5.5's isotropic_remeshing relaxes with a vertex
// constraint of its own (a vertex is held only when no edge of it is in the
// remeshed patches) and ignores vertex_is_constrained_map there: it slid
// part1's corners, where 3 features meet, 0.02 off the solid per iteration
// (and the triangles then crossed). PMP's tangential_relaxation itself
// honours the map, so it runs here after the remeshing's own (switched
// off), with the feature edges held as polylines, then the moved vertices
// go back onto the input patch they lie on, as CGAL's projection does.
void relax_patches(Mesh& m, const Features& f,
                   Mesh::Property_map<VI, bool> corner, const Reference& ref,
                   const std::vector<FI>& faces) {
  std::vector<VI> verts;
  for (FI t : faces)
    for (VI v : CGAL::vertices_around_face(m.halfedge(t), m))
      verts.push_back(v);
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  PMP::tangential_relaxation(verts, m,
                             CGAL::parameters::number_of_iterations(1)
                                 .edge_is_constrained_map(f.edge)
                                 .vertex_is_constrained_map(corner)
                                 .relax_constraints(true));
  const ToInputPatch onto{&m, &f, &ref};
  for (VI v : verts) {
    if (corner[v]) continue;
    bool on_feature = false;
    for (HI h : CGAL::halfedges_around_target(m.halfedge(v), m))
      on_feature = on_feature || f.edge[m.edge(h)];
    if (!on_feature) m.point(v) = onto(v);
  }
}

// One isotropic_remeshing call on the live faces of the given patches.
// (one iteration per call, so that the polylines are projected in between)
void remesh_patches(Mesh& m, const Features& f,
                    Mesh::Property_map<VI, bool> corner, const Reference& ref,
                    const std::vector<char>& selected, double length,
                    int iterations, bool protect) {
  for (int it = 0; it < iterations; ++it) {
    std::vector<FI> faces;
    for (FI t : m.faces())
      if (selected[f.patch[t]]) faces.push_back(t);
    if (faces.empty()) return;
    // the degenerate triangles an earlier iteration left go first: CGAL
    // 5.5's tangential relaxation reads out of range at a vertex whose
    // triangles are all degenerate (the femur crashed there)
    if (std::any_of(faces.begin(), faces.end(), [&](FI t) {
          return PMP::is_degenerate_triangle_face(t, m);
        })) {
      PMP::remove_degenerate_faces(m);
      faces.clear();
      for (FI t : m.faces())
        if (selected[f.patch[t]]) faces.push_back(t);
    }
    PMP::isotropic_remeshing(
        faces, length, m,
        CGAL::parameters::number_of_iterations(1)
            .number_of_relaxation_steps(0)  // relax_patches() instead
            .edge_is_constrained_map(f.edge)
            .vertex_is_constrained_map(corner)
            .face_patch_map(f.patch)
            .protect_constraints(protect)
            .do_project(true)
            .projection_functor(ToInputPatch{&m, &f, &ref}));
    faces.clear();
    for (FI t : m.faces())
      if (selected[f.patch[t]]) faces.push_back(t);
    relax_patches(m, f, corner, ref, faces);
    project_polylines(m, f, corner, ref);
  }
}

double mean_edge_length(const TriSurface& s) {
  double sum = 0;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k)
      sum += (s.points[t[k]] - s.points[t[(k + 1) % 3]]).norm();
  return s.triangles.empty()
             ? 0
             : sum / (3.0 * static_cast<double>(s.triangles.size()));
}

// The patches by target length, coarsest first: one CGAL call per length
// (the lengths are quantized to steps of sqrt 2, so there are few).
void run_remeshing(Mesh& m, const Features& f,
                   Mesh::Property_map<VI, bool> corner, const Sizing& sz,
                   int iterations) {
  const Reference ref(m, f);
  std::vector<double> levels = sz.length;
  std::sort(levels.begin(), levels.end(), std::greater<>());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  // patches with a finer neighbour: again, their (finer) border protected
  std::vector<char> coarser(f.patches, 0);
  for (const auto& [p, q] : sz.pairs) {
    if (sz.length[p] > sz.length[q]) coarser[p] = 1;
    if (sz.length[q] > sz.length[p]) coarser[q] = 1;
  }
  Progress progress("remesh", 2 * levels.size());
  std::size_t done = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (double l : levels) {
      std::vector<char> sel(f.patches, 0);
      bool any = false;
      for (std::size_t p = 0; p < f.patches; ++p)
        if (sz.length[p] == l && (pass == 0 || coarser[p]))
          sel[p] = 1, any = true;
      if (any) remesh_patches(m, f, corner, ref, sel, l, iterations, pass == 1);
      progress.tick(++done);
    }
  progress.finish();
}

// The angle at `apex` of triangle (apex, a, b), in radians.
double angle_at(const Mesh& m, VI apex, VI a, VI b) {
  const V3 u = m.point(a) - m.point(apex), w = m.point(b) - m.point(apex);
  const double d = std::sqrt(u.squared_length() * w.squared_length());
  return d > 0 ? std::acos(std::clamp(u * w / d, -1.0, 1.0)) : 0.0;
}

// Flips edge h (inside a patch) when its two opposite angles sum to more
// than 180 deg and the two new triangles stay within 20 deg of the pair's
// larger triangle, so that the flip neither folds the surface nor leaves
// its plane; false when it does not.
bool delaunay_flip(Mesh& m, HI h) {
  const HI o = m.opposite(h);
  const VI a = m.source(h), b = m.target(h);
  const VI c = m.target(m.next(h)), d = m.target(m.next(o));
  if (c == d || CGAL::halfedge(c, d, m).second) return false;  // c-d exists
  if (angle_at(m, c, a, b) + angle_at(m, d, b, a) <= std::numbers::pi + 1e-6)
    return false;
  const P3 &pa = m.point(a), &pb = m.point(b), &pc = m.point(c),
           &pd = m.point(d);
  const V3 nh = CGAL::cross_product(pb - pa, pc - pa);
  const V3 no = CGAL::cross_product(pa - pb, pd - pb);
  const V3 ref = nh.squared_length() > no.squared_length() ? nh : no;
  // the triangles after the flip: the quad b, c, a, d split along c-d
  const V3 n1 = CGAL::cross_product(pa - pc, pd - pc);
  const V3 n2 = CGAL::cross_product(pb - pd, pc - pd);
  const double c20 = std::cos(20 * kDeg);
  const auto close = [&](const V3& n) {
    return n * ref > c20 * std::sqrt(n.squared_length() * ref.squared_length());
  };
  if (!close(n1) || !close(n2)) return false;
  CGAL::Euler::flip_edge(h, m);
  return true;
}

// Delaunay flips inside the patches, after the passes. CGAL's remeshing
// flips for valence only, and it can leave a sliver next to a feature
// polyline whose apex lies on its base (on the hinge: 0.12 deg, where a
// polyline vertex went back onto the input's circle); a triangle whose
// angle at a fixed vertex is t caps the hex there at sin t. No vertex
// moves. Bounded: a few sweeps (on a curved patch the flips need not settle).
std::size_t flip_slivers(Mesh& m, const Features& f) {
  std::size_t total = 0;
  for (int sweep = 0; sweep < 8; ++sweep) {
    std::size_t n = 0;
    for (EI e : m.edges())
      if (!f.edge[e] && !m.is_border(e)) n += delaunay_flip(m, m.halfedge(e));
    total += n;
    if (n == 0) break;
  }
  return total;
}

// The smallest angle of any triangle, in degrees.
double min_angle_deg(const Mesh& m) {
  double a = std::numbers::pi;
  for (FI t : m.faces()) {
    const HI h = m.halfedge(t);
    const VI v0 = m.source(h), v1 = m.target(h), v2 = m.target(m.next(h));
    a = std::min({a, angle_at(m, v0, v1, v2), angle_at(m, v1, v2, v0),
                  angle_at(m, v2, v0, v1)});
  }
  return a / kDeg;
}

// CGAL 5.5's isotropic remeshing can leave a few triangles that cross each
// other. PMP's (experimental) repair removes them with a ring around them
// and refills the holes, constrained to stay within 1e-3 of the diagonal of
// the surface (its polyhedral envelope, the fidelity bound docs/meshing.md
// states). Returns the crossing pairs found before the repair.
std::size_t repair_mesh_crossings(Mesh& m, double diagonal) {
  std::vector<std::pair<FI, FI>> pairs;
  PMP::self_intersections(m, std::back_inserter(pairs));
  if (pairs.empty()) return 0;
  PMP::experimental::remove_self_intersections(
      m, CGAL::parameters::polyhedral_envelope_epsilon(1e-3 * diagonal)
             .preserve_genus(true));
  m.collect_garbage();
  return pairs.size();
}

}  // namespace

std::vector<std::pair<std::uint32_t, std::uint32_t>> crease_edges(
    const TriSurface& s, double angle_deg) {
  Mesh m = to_mesh(s);  // vertex i is s.points[i]
  auto e = m.add_property_map<EI, bool>("e:feature", false).first;
  PMP::detect_sharp_edges(m, angle_deg, e);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (EI x : m.edges())
    if (e[x])
      out.push_back(std::minmax(
          static_cast<std::uint32_t>(m.source(m.halfedge(x)).idx()),
          static_cast<std::uint32_t>(m.target(m.halfedge(x)).idx())));
  std::sort(out.begin(), out.end());
  return out;
}

double bbox_diagonal(const TriSurface& s) {
  if (s.points.empty()) return 0;
  Eigen::AlignedBox<double, 3> box;
  for (const Point& p : s.points) box.extend(p);
  return box.diagonal().norm();
}

std::size_t detail::repair_crossings(TriSurface& s, double diagonal) {
  Mesh m = to_mesh(s);
  const std::size_t n = repair_mesh_crossings(m, diagonal);
  if (n > 0) s = from_mesh(m);
  return n;
}

TriSurface remesh_surface(const TriSurface& s, const RemeshOptions& opt,
                          RemeshReport* report) {
  check_options(opt);
  if (s.triangles.empty()) throw InvalidInput("remesh: empty surface");
  Timer timer;
  RemeshReport r;
  r.triangles_in = s.triangles.size();
  r.diagonal = bbox_diagonal(s);
  TriSurface out;
  try {
    Mesh m = to_mesh(s);
    const Features f = segment(m, opt.feature_angle_deg);
    auto corner = m.add_property_map<VI, bool>("v:corner", false).first;
    r.corners = mark_corners(m, f, opt.feature_angle_deg, corner);
    for (EI e : m.edges()) r.feature_edges += f.edge[e];
    r.patches = f.patches;
    const Sizing sz = patch_sizing(m, f, opt, r.diagonal);
    r.min_length = *std::min_element(sz.length.begin(), sz.length.end());
    r.max_length = *std::max_element(sz.length.begin(), sz.length.end());
    const double est = estimated_triangles(m, f, sz);
    if (est > static_cast<double>(opt.max_triangles))
      throw InvalidInput("remesh: the sizing would make about " +
                         std::to_string(static_cast<long long>(est)) +
                         " triangles (more than " +
                         std::to_string(opt.max_triangles) +
                         "); give a larger edge size");
    run_remeshing(m, f, corner, sz, opt.iterations);
    r.edges_flipped = flip_slivers(m, f);
    m.collect_garbage();
    r.crossings_repaired = repair_mesh_crossings(m, r.diagonal);
    r.min_angle_deg = min_angle_deg(m);
    out = from_mesh(m);
  } catch (const CGAL::Failure_exception& e) {
    throw BackendError(std::string("remesh: CGAL failed: ") + e.what());
  }
  const SurfaceReport check = check_solid(out);
  if (!check.ok())
    throw TopologyError("remeshed surface is not a solid: " + check.describe());
  r.triangles_out = out.triangles.size();
  r.mean_edge = mean_edge_length(out);
  r.volume_change_rel = signed_volume(out) / signed_volume(s) - 1.0;
  r.seconds = timer.seconds();
  if (report) *report = r;
  return out;
}

namespace {

std::vector<Segment> feature_segments(const Mesh& m, double angle_deg) {
  Mesh copy = m;
  auto e = copy.add_property_map<EI, bool>("e:feature", false).first;
  PMP::detect_sharp_edges(copy, angle_deg, e);
  std::vector<Segment> out;
  for (EI x : copy.edges())
    if (e[x])
      out.emplace_back(copy.point(copy.source(copy.halfedge(x))),
                       copy.point(copy.target(copy.halfedge(x))));
  return out;
}

}  // namespace

// Largest distance from sample points of a to b: a's vertices and, on each
// triangle, a barycentric grid whose spacing is about b's mean edge (so
// a big input triangle is sampled as finely as the remeshed surface), at
// least 2 steps per edge (the edge midpoints count).
double one_sided(const TriSurface& a, const TriSurface& b) {
  std::vector<Tri> tris;
  tris.reserve(b.triangles.size());
  auto p3 = [](const Point& p) { return P3(p.x(), p.y(), p.z()); };
  for (const auto& t : b.triangles)
    tris.emplace_back(p3(b.points[t[0]]), p3(b.points[t[1]]),
                      p3(b.points[t[2]]));
  TriTree tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();
  const double h = std::max(mean_edge_length(b), 1e-300);
  double worst = 0;
  P3 hint = tris.front().vertex(0);
  auto sample = [&](const Point& q) {
    const P3 x = p3(q);
    hint = tree.closest_point(x, hint);
    worst = std::max(worst, CGAL::squared_distance(x, hint));
  };
  for (const Point& q : a.points) sample(q);
  for (const auto& t : a.triangles) {
    const Point &x = a.points[t[0]], &y = a.points[t[1]], &z = a.points[t[2]];
    const double longest =
        std::max({(x - y).norm(), (y - z).norm(), (z - x).norm()});
    const int n =
        static_cast<int>(std::clamp(std::ceil(longest / h), 2.0, 32.0));
    if (n == 2) {
      // the edge midpoints, each edge once (as its lower-to-higher side)
      for (int k = 0; k < 3; ++k)
        if (t[k] < t[(k + 1) % 3])
          sample(0.5 * (a.points[t[k]] + a.points[t[(k + 1) % 3]]));
      continue;
    }
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        if (i + j > 0 && i < n && j < n)
          sample(x + (y - x) * (double(i) / n) + (z - x) * (double(j) / n));
  }
  return std::sqrt(worst);
}

SurfaceFidelity compare_surfaces(const TriSurface& reference,
                                 const TriSurface& other,
                                 double feature_angle_deg) {
  if (reference.triangles.empty() || other.triangles.empty())
    throw InvalidInput("compare_surfaces: empty surface");
  SurfaceFidelity fid;
  fid.diagonal = bbox_diagonal(reference);
  fid.hausdorff =
      std::max(one_sided(reference, other), one_sided(other, reference));
  const Mesh a = soup_mesh(reference), b = soup_mesh(other);
  fid.hausdorff_rel = fid.diagonal > 0 ? fid.hausdorff / fid.diagonal : 0;
  fid.volume_change_rel =
      std::abs(signed_volume(other)) / std::abs(signed_volume(reference)) - 1.0;

  const std::vector<Segment> fa = feature_segments(a, feature_angle_deg);
  const std::vector<Segment> fb = feature_segments(b, feature_angle_deg);
  fid.feature_edges = fa.size();
  if (fb.empty()) return fid;
  SegTree tree(fb.begin(), fb.end());
  tree.accelerate_distance_queries();
  const double tol2 = std::pow(1e-3 * fid.diagonal, 2);
  for (const Segment& s : fa) {
    bool kept = true;
    for (double t : {0.25, 0.5, 0.75})
      kept = kept && tree.squared_distance(
                         s.source() + t * (s.target() - s.source())) <= tol2;
    fid.feature_edges_kept += kept;
  }
  return fid;
}

TriSurface boundary_triangles(const HexMesh& m) {
  TriSurface s;
  std::vector<std::uint32_t> id(m.num_node_slots(),
                                std::numeric_limits<std::uint32_t>::max());
  auto index = [&](NodeId v) {
    std::uint32_t& i = id[v.idx()];
    if (i == std::numeric_limits<std::uint32_t>::max()) {
      i = static_cast<std::uint32_t>(s.points.size());
      s.points.push_back(m.point(v));
    }
    return i;
  };
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    const CellId cell(c);
    if (!m.is_alive(cell)) continue;
    for (int lf = 0; lf < 6; ++lf) {
      if (!m.is_boundary(half_face(cell, lf))) continue;
      const auto q = m.face_corners(cell, lf);
      const std::uint32_t a = index(q[0]), b = index(q[1]), c2 = index(q[2]),
                          d = index(q[3]);
      s.triangles.push_back({a, b, c2});
      s.triangles.push_back({a, c2, d});
    }
  }
  return s;
}

}  // namespace tthex
