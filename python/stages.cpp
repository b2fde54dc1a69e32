// tthex Python module: the pipeline's stages as functions with keyword
// options named as the fields of the library's options structs (the CLI's
// option in brackets where it differs, docs/python.md). Each converts its
// arguments, runs the library with the GIL released and its progress routed
// to the optional callback, and converts the report to a dict.
#include "core/error.h"
#include "core/file_io.h"
#include "core/region.h"
#include "hexmesh/coarsen/driver.h"
#include "hexmesh/dice.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/fem/verify.h"
#include "hexmesh/generate.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/quality/metrics.h"
#include "hexmesh/smooth/smooth.h"
#include "python/module_detail.h"
#include "surface/remesh.h"
#include "surface/surface.h"
#include "tetmesh/mesh3.h"
#include "tetmesh/tet_io.h"
#include "tetmesh/tetrahedralize.h"
#include "tetmesh/validate.h"

#include <pybind11/stl.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace tthex::py_module {

namespace {

using py::arg;

void warn(const std::vector<std::string>& warnings, const std::string& path) {
  for (const auto& w : warnings)
    PyErr_WarnEx(PyExc_UserWarning, (path + ": " + w).c_str(), 1);
}

py::dict surface_report(const SurfaceReport& r) {
  py::dict d;
  d["ok"] = r.ok();
  d["problems"] = r.ok() ? std::string() : r.describe();
  d["vertices"] = r.vertices;
  d["triangles"] = r.triangles;
  d["border_edges"] = r.border_edges;
  d["nonmanifold_edges"] = r.nonmanifold_edges;
  d["nonmanifold_vertices"] = r.nonmanifold_vertices;
  d["degenerate_triangles"] = r.degenerate_triangles;
  d["self_intersections"] = r.self_intersections;
  d["misoriented_edges"] = r.misoriented_edges;
  d["components"] = r.components;
  d["volume"] = r.volume;
  d["area"] = r.area;
  return d;
}

void bind_surface_stages(py::module_& m) {
  m.def(
      "read_surface",
      [](const std::string& path) {
        py::gil_scoped_release nogil;
        return read_surface(path);
      },
      arg("path"), "An .stl or .off surface (surface/surface.h).");
  m.def(
      "check_solid",
      [](const TriSurface& s) {
        const SurfaceReport r = [&] {
          py::gil_scoped_release nogil;
          return check_solid(s);
        }();
        return surface_report(r);
      },
      arg("surface"),
      "What check_solid() finds, as a dict; raises nothing ('ok' says).");
  m.def(
      "require_solid",
      [](TriSurface& s, const std::string& name) {
        const SurfaceReport r = [&] {
          py::gil_scoped_release nogil;
          return require_solid(s, name);
        }();
        return surface_report(r);
      },
      arg("surface"), arg("name") = "surface",
      "check_solid(), raising TopologyError unless the surface bounds a "
      "solid; orients it outward in place (tetrahedralize() needs that).");
  m.def(
      "remesh_surface",
      [](const TriSurface& s, double feature_angle, double max_edge,
         double chord_tolerance, double min_edge, double grading,
         int iterations, std::size_t max_triangles, const py::object& cb) {
        RemeshOptions o{.feature_angle_deg = feature_angle,
                        .max_edge = max_edge,
                        .chord_tolerance = chord_tolerance,
                        .min_edge = min_edge,
                        .grading = grading,
                        .iterations = iterations,
                        .max_triangles = max_triangles};
        RemeshReport r;
        py::object out =
            py::cast(run_stage(cb, [&] { return remesh_surface(s, o, &r); }));
        py::dict d;
        d["triangles_in"] = r.triangles_in;
        d["triangles_out"] = r.triangles_out;
        d["patches"] = r.patches;
        d["feature_edges"] = r.feature_edges;
        d["corners"] = r.corners;
        d["min_length"] = r.min_length;
        d["max_length"] = r.max_length;
        d["mean_edge"] = r.mean_edge;
        d["volume_change_rel"] = r.volume_change_rel;
        d["crossings_repaired"] = r.crossings_repaired;
        d["edges_flipped"] = r.edges_flipped;
        d["min_angle_deg"] = r.min_angle_deg;
        d["seconds"] = r.seconds;
        out.attr("report") = d;
        return out;
      },
      arg("surface"), py::kw_only(), arg("feature_angle") = 35.0,
      arg("max_edge") = 0.0, arg("chord_tolerance") = 0.0,
      arg("min_edge") = 0.0, arg("grading") = 2.0, arg("iterations") = 3,
      arg("max_triangles") = std::size_t{5'000'000},
      arg("progress") = py::none(),
      "surface/remesh.h's remesh_surface() (tthex mesh --remesh); the "
      "report in the result's .report.");
}

// The one bound on a request's hexes (tthex mesh --max-hexes; the rule and
// its messages are the library's), in the module's words.
const HexBoundWords kPyWords{"max_hexes", "edge_size", "sizes",
                             "remesh_surface() first"};

void check_estimate(const HexEstimate& e, std::size_t max_hexes,
                    const char* stage) {
  if (max_hexes < 1)
    throw InvalidInput(std::string(stage) + ": max_hexes must be >= 1");
  const std::string why = estimate_refusal(e, max_hexes, kPyWords);
  if (!why.empty()) throw InvalidInput(std::string(stage) + ": " + why);
}

void check_count(const TetMesh& t, const HexEstimate& e, std::size_t max_hexes,
                 const char* stage) {
  const std::string why =
      count_refusal(t.num_tets(), e.hexes, max_hexes, kPyWords);
  if (!why.empty()) throw InvalidInput(std::string(stage) + ": " + why);
}

void bind_tet_stages(py::module_& m) {
  m.def(
      "tetrahedralize",
      [](const TriSurface& s, double max_volume, double edge_size,
         double radius_edge, double min_dihedral, double max_dihedral,
         int optimize_level, std::size_t max_added_points,
         double time_limit_seconds, const std::vector<std::string>& sizes,
         double grading, bool split_boundary, std::size_t max_hexes,
         bool verbose, const py::object& cb) {
        TetOptions o{.max_volume = max_volume,
                     .edge_size = edge_size,
                     .radius_edge = radius_edge,
                     .min_dihedral = min_dihedral,
                     .optimize_level = optimize_level,
                     .max_dihedral = max_dihedral,
                     .max_added_points = max_added_points,
                     .time_limit_seconds = time_limit_seconds,
                     .split_boundary = split_boundary,
                     .verbose = verbose,
                     .grading = grading};
        for (const auto& z : sizes)
          o.zones.push_back(parse_size_zone(z, "sizes"));
        const HexEstimate est = estimate_hexes(s, o, true);
        check_estimate(est, max_hexes, "tetrahedralize");
        if (o.max_added_points == 0)
          o.max_added_points = added_points_for(max_hexes);
        TetgenReport rep;
        py::object out = py::cast(run_stage(cb, [&] {
          TetMesh t = tetrahedralize(s, o, &rep);
          check_count(t, est, max_hexes, "tetrahedralize");
          return t;
        }));
        py::dict d;
        d["hexes_estimate"] = est.hexes;
        d["tetgen_switches"] = rep.switches;
        d["tets_flat_removed"] = rep.flat_removed;
        d["tets_oversized_bisected"] = rep.oversized;
        out.attr("report") = d;
        return out;
      },
      arg("surface"), py::kw_only(), arg("max_volume") = 0.0,
      arg("edge_size") = 0.0, arg("radius_edge") = 1.2,
      arg("min_dihedral") = 0.0, arg("max_dihedral") = 140.0,
      arg("optimize_level") = 2, arg("max_added_points") = std::size_t{0},
      arg("time_limit_seconds") = 0.0,
      arg("sizes") = std::vector<std::string>{}, arg("grading") = 1.3,
      arg("split_boundary") = true, arg("max_hexes") = kDefaultMaxHexes,
      arg("verbose") = false, arg("progress") = py::none(),
      "TetGen's tets of a surface that passed require_solid(); defaults as "
      "tthex mesh's (max_dihedral 140); max_hexes (--max-hexes): refuse "
      "with InvalidInput when the estimate before TetGen or the count after "
      "it exceeds max_hexes hexes (4 per tet); max_added_points: TetGen's "
      "-S budget (0: max_hexes / 16, as tthex mesh) and time_limit_seconds "
      "TetGen's time (0: none; a run that reaches either raises "
      "InvalidInput); sizes: 'box:...:H' or 'sphere:...:H' strings "
      "(--size); split_boundary=False: TetGen's -Y, the boundary triangles "
      "kept unsplit (as tthex mesh --remesh does). The switches and the "
      "estimate in .report.");
  m.def(
      "mesh3_tetrahedralize",
      [](const TriSurface& s, double max_volume, double edge_size,
         const std::vector<std::string>& sizes, double grading,
         double feature_angle, double facet_distance, double facet_angle,
         double radius_edge, double perturb_seconds, double exude_seconds,
         std::size_t max_hexes, const py::object& cb) {
        TetOptions o{.max_volume = max_volume,
                     .edge_size = edge_size,
                     .grading = grading};
        for (const auto& z : sizes)
          o.zones.push_back(parse_size_zone(z, "sizes"));
        // Mesh_3's sizes do not follow the input triangles
        TetOptions far = o;
        far.max_volume = 0;
        far.edge_size = mesh3_edge_size(s, o);
        const HexEstimate est = estimate_hexes(s, far, false);
        check_estimate(est, max_hexes, "mesh3_tetrahedralize");
        const Mesh3Options mo{.feature_angle_deg = feature_angle,
                              .facet_distance = facet_distance,
                              .facet_angle = facet_angle,
                              .radius_edge = radius_edge,
                              .perturb_seconds = perturb_seconds,
                              .exude_seconds = exude_seconds};
        Mesh3Report r;
        py::object out = py::cast(run_stage(cb, [&] {
          TetMesh t = mesh3_tetrahedralize(s, o, mo, &r);
          check_count(t, est, max_hexes, "mesh3_tetrahedralize");
          return t;
        }));
        py::dict d;
        d["hexes_estimate"] = est.hexes;
        d["edge_size"] = r.edge_size;
        d["facet_distance"] = r.facet_distance;
        d["crease_edges"] = r.feature_edges;
        d["refine_seconds"] = r.refine_seconds;
        d["optimise_seconds"] = r.optimise_seconds;
        d["min_dihedral"] = r.min_dihedral_deg;
        out.attr("report") = d;
        return out;
      },
      arg("surface"), py::kw_only(), arg("max_volume") = 0.0,
      arg("edge_size") = 0.0, arg("sizes") = std::vector<std::string>{},
      arg("grading") = 1.3, arg("feature_angle") = 35.0,
      arg("facet_distance") = 0.0, arg("facet_angle") = 25.0,
      arg("radius_edge") = 3.0, arg("perturb_seconds") = 20.0,
      arg("exude_seconds") = 20.0, arg("max_hexes") = kDefaultMaxHexes,
      arg("progress") = py::none(),
      "CGAL Mesh_3's tets of a surface that passed require_solid() (tthex "
      "mesh --mesher cgal): the boundary approximates the surface, creases "
      "kept. Sizes and max_hexes as tetrahedralize()'s; the rest "
      "Mesh3Options' fields. Its figures in .report.");
  m.def(
      "read_tets",
      [](const std::string& path) {
        TetFile f = [&] {
          py::gil_scoped_release nogil;
          return read_tet_contents(path);
        }();
        warn(f.warnings, path);
        return to_tet_mesh(f);
      },
      arg("path"), "A tet mesh file of any format tthex dice reads.");
  m.def(
      "check_tets",
      [](const TetMesh& t) {
        const TetProblems p = check_tet_mesh(t);
        py::dict d;
        d["ok"] = p.ok();
        d["unrepairable"] = p.unrepairable();
        d["problems"] = p.describe();
        d["components"] = p.components;
        d["boundary_faces"] = p.boundary_faces;
        d["interior_faces"] = p.interior_faces;
        d["min_normalized_volume"] = p.min_normalized_volume;
        return d;
      },
      arg("tets"), "check_tet_mesh() of tetmesh/validate.h as a dict.");
  m.def(
      "dice",
      [](const TetMesh& t, const std::string& centroid, bool repair,
         bool build_adjacency, const py::object& cb) {
        DiceOptions o{.build_adjacency = build_adjacency,
                      .centroid = parse_centroid_placement(centroid)};
        DiceStats st;
        std::string repaired;
        py::object out = py::cast(run_stage(cb, [&] {
          // as tthex dice: refuse broken tets naming every problem, or
          // repair a copy of them (repair=True, --repair)
          const TetProblems p = check_tet_mesh(t);
          if (p.ok()) return dice(t, o, &st);
          if (!repair) throw InvalidInput("dice: " + p.refusal("repair=True"));
          TetMesh fixed = t;
          repaired = repair_tet_mesh(fixed).describe();
          return dice(fixed, o, &st);
        }));
        py::dict d;
        d["tet_nodes"] = st.tet_nodes;
        d["edges"] = st.edges;
        d["faces"] = st.faces;
        d["tets"] = st.tets;
        d["repaired"] = repaired;
        out.attr("report") = d;
        return out;
      },
      arg("tets"), py::kw_only(), arg("centroid") = "volume",
      arg("repair") = false, arg("build_adjacency") = true,
      arg("progress") = py::none(),
      "Every tet into 4 hexes (hexmesh/dice.h), after the tets' check of "
      "tthex dice; centroid 'volume' or 'shape'. Counts in .report.");
}

py::dict smooth_quality_dict(const SmoothQuality& q) {
  py::dict d;
  d["elements"] = q.elements;
  d["scaled_jacobian_min"] = q.min_scaled_jacobian;
  d["scaled_jacobian_mean"] = q.mean_scaled_jacobian;
  d["scaled_jacobian_below_0_2"] = q.scaled_jacobian_below_0_2;
  d["inverted"] = q.inverted;
  d["dp_nonpositive"] = q.dp_nonpositive;
  d["outside_tolerance"] = q.outside_tolerance;
  d["volume"] = q.volume;
  return d;
}

py::dict smooth_dict(const SmoothReport& r) {
  py::dict d;
  d["method"] = std::string(to_string(r.method));
  d["sweeps"] = r.sweeps;
  d["sweep_node_visits"] = r.sweep_visits;
  d["moves_tried"] = r.moves_tried;
  d["accepted"] = r.accepted;
  d["reverted"] = r.reverted;
  d["boundary_rejected"] = r.boundary_rejected;
  d["interior_nodes"] = r.interior_nodes;
  d["plane_nodes"] = r.plane_nodes;
  d["line_nodes"] = r.line_nodes;
  d["fixed_nodes"] = r.fixed_nodes;
  d["hanging_nodes"] = r.hanging_nodes;
  d["surface_nodes"] = r.surface_nodes;
  d["curve_nodes"] = r.curve_nodes;
  d["polish_passes"] = r.polish_sweeps;
  d["joint_patches"] = r.joint_patches;
  d["joint_improved"] = r.joint_improved;
  d["surface_cap"] = r.surface_cap;
  d["volume_change_rel"] = r.volume_change_rel;
  d["seconds"] = r.seconds;
  d["before"] = smooth_quality_dict(r.before);
  d["after"] = smooth_quality_dict(r.after);
  d["text"] = format_smooth_report(r);
  return d;
}

void bind_smooth(py::module_& m) {
  const SmoothOptions def;
  m.def(
      "smooth",
      [](HexMesh& h, const std::string& method, int iterations, double weight,
         bool boundary_slide, double boundary_tolerance,
         double curved_slide_angle, unsigned threads, int inner_steps,
         bool active_set, int full_sweeps, int polish_sweeps,
         double joint_target, std::size_t joint_patches, const py::object& cb) {
        SmoothOptions o;
        o.method = parse_smooth_method(method);
        o.iterations = iterations;
        o.weight = weight;
        o.boundary_slide = boundary_slide;
        o.boundary_tolerance = boundary_tolerance;
        o.curved_slide_angle = curved_slide_angle;
        o.threads = threads;
        o.inner_steps = inner_steps;
        o.active_set = active_set;
        o.full_sweeps = full_sweeps;
        o.polish_sweeps = polish_sweeps;
        o.joint_target = joint_target;
        o.joint_patches = joint_patches;
        return smooth_dict(run_stage(cb, [&] { return smooth(h, o); }));
      },
      arg("mesh"), py::kw_only(), arg("method") = "opt",
      arg("iterations") = def.iterations, arg("weight") = def.weight,
      arg("boundary_slide") = def.boundary_slide,
      arg("boundary_tolerance") = def.boundary_tolerance,
      arg("curved_slide_angle") = def.curved_slide_angle,
      arg("threads") = def.threads, arg("inner_steps") = def.inner_steps,
      arg("active_set") = def.active_set, arg("full_sweeps") = def.full_sweeps,
      arg("polish_sweeps") = def.polish_sweeps,
      arg("joint_target") = def.joint_target,
      arg("joint_patches") = def.joint_patches, arg("progress") = py::none(),
      "Smooths the mesh in place (hexmesh/smooth/smooth.h, tthex smooth); "
      "returns the report as a dict.");
}

//! The metrics of every element as a dict of NumPy arrays, one per CSV
//! column, viewing the library's result (a strided column each, no copy).
template <class Q, std::size_t N>
py::dict metric_columns(std::vector<Q>&& q,
                        const std::array<std::string_view, N>& names,
                        const std::array<double Q::*, N>& fields) {
  auto* owned = new std::vector<Q>(std::move(q));
  const py::capsule keep(
      owned, [](void* p) { delete static_cast<std::vector<Q>*>(p); });
  const Q probe{};
  const auto rows = static_cast<py::ssize_t>(owned->size());
  py::dict d;
  for (std::size_t k = 0; k < N; ++k) {
    const auto offset = reinterpret_cast<const char*>(&(probe.*fields[k])) -
                        reinterpret_cast<const char*>(&probe);
    const double* p =
        rows ? reinterpret_cast<const double*>(
                   reinterpret_cast<const char*>(owned->data()) + offset)
             : nullptr;
    py::array a =
        rows ? py::array_t<double>(Shape{rows},
                                   Shape{static_cast<py::ssize_t>(sizeof(Q))},
                                   p, keep)
             : py::array_t<double>(0);
    a.attr("setflags")(py::arg("write") = false);
    d[py::str(names[k].data(), names[k].size())] = a;
  }
  return d;
}

void bind_quality(py::module_& m) {
  m.def(
      "quality",
      [](const HexMesh& h, unsigned threads) {
        std::vector<HexQuality> q;
        {
          py::gil_scoped_release nogil;
          q = compute_quality(h, {.threads = threads});
        }
        return metric_columns(std::move(q), kHexMetricNames, kHexMetricFields);
      },
      arg("mesh"), py::kw_only(), arg("threads") = 0u,
      "Every metric of every live hex, keyed as tthex quality --cells' "
      "columns (hexmesh/quality/metrics.h), rows in cell order.");
  m.def(
      "quality",
      [](const TetMesh& t, unsigned threads) {
        std::vector<TetQuality> q;
        {
          py::gil_scoped_release nogil;
          q = compute_quality(t, {.threads = threads});
        }
        return metric_columns(std::move(q), kTetMetricNames, kTetMetricFields);
      },
      arg("mesh"), py::kw_only(), arg("threads") = 0u);
  m.attr("hex_metric_names") = py::tuple(py::cast(std::vector<std::string>(
      kHexMetricNames.begin(), kHexMetricNames.end())));
  m.attr("tet_metric_names") = py::tuple(py::cast(std::vector<std::string>(
      kTetMetricNames.begin(), kTetMetricNames.end())));
}

//! The nodes to try, as tthex coarsen selects them: the ids given, then the
//! nodes inside each region (a region with none inside is refused: "0
//! merged" would hide the mistake), or every live node.
//! Runs without the GIL: `nodes` was converted before.
std::vector<NodeId> coarsen_selection(const HexMesh& h,
                                      const std::vector<std::int64_t>& nodes,
                                      const std::vector<Region>& regions,
                                      const std::vector<std::string>& specs,
                                      bool all) {
  std::vector<NodeId> sel;
  for (const std::int64_t v : nodes) {
    if (v < 0 || static_cast<std::size_t>(v) >= h.num_node_slots() ||
        !h.is_alive(NodeId(v)))
      throw InvalidInput("nodes: node " + std::to_string(v) +
                         " does not exist (the mesh has " +
                         std::to_string(h.num_nodes()) + " nodes)");
    sel.emplace_back(v);
  }
  const std::vector<NodeId> in =
      nodes_in_regions(h, regions, specs, "region", "the mesh");
  sel.insert(sel.end(), in.begin(), in.end());
  if (all)
    for (std::size_t v = 0; v < h.num_node_slots(); ++v)
      if (h.is_alive(NodeId(v))) sel.emplace_back(v);
  if (sel.empty())
    throw InvalidInput("coarsen: give nodes, region or all=True");
  return sel;
}

py::dict coarsen_dict(const CoarsenRun& r, std::vector<std::string>&& log) {
  py::dict d;
  d["merged"] = r.merged;
  d["refused"] = r.refused;
  d["passes"] = r.passes;
  d["stopped"] = r.stopped;
  d["goal_hexes_before"] = r.goal_hexes_before;
  d["goal_hexes_after"] = r.goal_hexes_after;
  d["refused_by"] = r.refused_by;
  d["block_refused_by"] = r.block_refused_by;
  d["boundary_area"] = r.boundary_area;
  d["quality_floor"] = r.quality_floor;
  py::dict q;
  q["hexes_before"] = r.region.hexes_before;
  q["hexes_after"] = r.region.hexes_after;
  q["scaled_jacobian_min_before"] = r.region.min_before;
  q["scaled_jacobian_min_after"] = r.region.min_after;
  q["scaled_jacobian_mean_before"] = r.region.mean_before;
  q["scaled_jacobian_mean_after"] = r.region.mean_after;
  d["region"] = q;
  if (!log.empty()) {
    const py::object loads = py::module_::import("json").attr("loads");
    py::list l;
    for (const auto& s : log) l.append(loads(s));
    d["log"] = l;
  }
  return d;
}

void bind_coarsen(py::module_& m) {
  m.def(
      "coarsen",
      [](HexMesh& h, const py::object& nodes,
         const std::vector<std::string>& region, bool all,
         std::optional<long> passes, double target_ratio,
         std::size_t target_hexes, const std::vector<std::string>& keep,
         bool shift, bool best_pair, int max_cells,
         std::optional<double> min_quality, bool log, const py::object& cb) {
        std::vector<Region> regions;
        for (const auto& r : region)
          regions.push_back(parse_region(r, "region"));
        CoarsenRunOptions ro;
        ro.coarsen.shift = shift;
        ro.coarsen.best_pair = best_pair;
        ro.coarsen.max_cells = max_cells;
        if (min_quality) ro.coarsen.min_scaled_jacobian = *min_quality;
        const bool goal = target_ratio > 0 || target_hexes > 0;
        ro.passes = passes ? *passes : goal ? 1000 : 1;
        ro.target_ratio = target_ratio;
        if (target_ratio > 0) ro.regions = regions;
        ro.target_hexes = target_hexes;
        for (const auto& k : keep) ro.keep.push_back(parse_region(k, "keep"));
        std::vector<std::int64_t> ids;
        if (!nodes.is_none()) {
          const auto a = int_rows(nodes, -1, 0, "nodes");
          ids.assign(a.data(), a.data() + a.size());
        }
        std::vector<std::string> lines;
        if (log)
          ro.on_attempt = [&lines](const CoarsenAttempt& a) {
            lines.push_back(to_json(a));
          };
        const CoarsenRun run = run_stage(cb, [&] {
          const auto sel = coarsen_selection(h, ids, regions, region, all);
          return coarsen_checked(h, sel, ro, "coarsen");
        });
        return coarsen_dict(run, std::move(lines));
      },
      arg("mesh"), py::kw_only(), arg("nodes") = py::none(),
      arg("region") = std::vector<std::string>{}, arg("all") = false,
      arg("passes") = py::none(), arg("target_ratio") = 0.0,
      arg("target_hexes") = std::size_t{0},
      arg("keep") = std::vector<std::string>{}, arg("shift") = true,
      arg("best_pair") = true, arg("max_cells") = 8,
      arg("min_quality") = py::none(), arg("log") = false,
      arg("progress") = py::none(),
      "Coarsens the mesh in place at the given node ids (rows of points), "
      "the nodes in the regions ('box:x0,y0,z0,x1,y1,z1' or "
      "'sphere:x,y,z,r') or all of them (hexmesh/coarsen/driver.h, tthex "
      "coarsen); returns the run as a dict (log=True: every attempt).");
}

py::dict patch_dict(const PatchResult& p) {
  py::dict d;
  d["run"] = p.run;
  d["dofs"] = p.dofs;
  d["free_dofs"] = p.free_dofs;
  d["max_error"] = p.max_error;
  d["max_value"] = p.max_value;
  d["rel_error"] = p.rel_error;
  d["max_gradient_error"] = p.max_gradient_error;
  d["iterations"] = p.iterations;
  d["seconds"] = p.seconds;
  return d;
}

void bind_verify(py::module_& m) {
  m.def(
      "verify",
      [](HexMesh& h, const std::string& solver, bool free_z, bool check_mesh,
         double poisson, bool heat, bool elasticity, double cg_tolerance,
         double tol, const py::object& cb) {
        VerifyOptions o;
        if (solver == "cg")
          o.solver = VerifyOptions::Solver::ConjugateGradient;
        else if (solver == "direct")
          o.solver = VerifyOptions::Solver::Direct;
        else if (solver != "auto")
          throw InvalidInput("verify: solver '" + solver +
                             "', expected auto, direct or cg");
        o.free_z = free_z;
        o.check_mesh = check_mesh;
        o.poisson = poisson;
        o.heat = heat;
        o.elasticity = elasticity;
        o.cg_tolerance = cg_tolerance;
        const VerifyReport r = run_stage(cb, [&] {
          if (!h.has_adjacency()) h.build_adjacency();
          return verify_patch(h, o);
        });
        if (const std::string why = nothing_solved(r, o, "free_z=True");
            !why.empty())
          throw InvalidInput("verify: " + why);
        py::dict d;
        d["passed"] = r.worst() <= tol;
        d["worst"] = r.worst();
        d["tolerance"] = tol;
        d["cells"] = r.cells;
        d["transition_cells"] = r.transition_cells;
        d["nodes"] = r.nodes;
        d["boundary_nodes"] = r.boundary_nodes;
        d["fixed_nodes"] = r.fixed_nodes;
        d["hanging_nodes"] = r.hanging_nodes;
        d["quadrature_points"] = r.quadrature_points;
        d["heat"] = patch_dict(r.heat);
        d["elasticity"] = patch_dict(r.elasticity);
        return d;
      },
      arg("mesh"), py::kw_only(), arg("solver") = "auto", arg("free_z") = false,
      arg("check_mesh") = true, arg("poisson") = 0.3, arg("heat") = true,
      arg("elasticity") = true, arg("cg_tolerance") = 1e-14, arg("tol") = 1e-8,
      arg("progress") = py::none(),
      "The patch test (hexmesh/fem/verify.h, tthex verify) as a dict; "
      "'passed' compares the worst relative error with tol.");
}

py::object read_any(const std::string& path) {
  MeshFile f = [&] {
    py::gil_scoped_release nogil;
    return read_mesh(path);
  }();
  warn(f.warnings, path);
  if (f.hexes) return py::cast(std::move(*f.hexes));
  if (f.tets) return py::cast(std::move(*f.tets));
  throw InvalidInput(path + ": no hexahedra or tetrahedra");
}

void bind_files(py::module_& m) {
  m.def("read", &read_any, arg("path"),
        "The hex or tet mesh of a file, by extension (hexmesh/io/mesh_io.h).");
  m.def(
      "write",
      [](const HexMesh& h, const std::string& path, bool ascii,
         bool drop_transitions, const std::map<std::string, py::object>& data) {
        WriteOptions o{.drop_transitions = drop_transitions,
                       .vtu_ascii = ascii};
        for (const auto& [name, values] : data) {
          const auto a =
              float_rows(values.attr("reshape")(-1, 1), 1, "cell_data " + name);
          if (static_cast<std::size_t>(a.shape(0)) != h.num_cells())
            throw InvalidInput("cell_data " + name + ": " +
                               std::to_string(a.shape(0)) + " values for " +
                               std::to_string(h.num_cells()) + " hexes");
          o.cell_fields.push_back(
              {name, std::vector<double>(a.data(), a.data() + a.size())});
        }
        py::gil_scoped_release nogil;
        write_hex_mesh(h, path, o);
      },
      arg("mesh"), arg("path"), py::kw_only(), arg("ascii") = false,
      arg("drop_transitions") = false,
      arg("cell_data") = std::map<std::string, py::object>{},
      "Writes .vtu, .msh or .tth by extension; cell_data: name -> one value "
      "per hex (.vtu).");
  m.def(
      "write",
      [](const TetMesh& t, const std::string& path, bool ascii) {
        py::gil_scoped_release nogil;
        write_tet_mesh(t, path, ascii);
      },
      arg("mesh"), arg("path"), py::kw_only(), arg("ascii") = false);
  m.def(
      "export",
      [](HexMesh& h, const std::string& path, const std::string& transition,
         bool equations, double young, double poisson, double density) {
        SolverWriteOptions o{.equations = equations,
                             .young = young,
                             .poisson = poisson,
                             .density = density};
        if (transition == "exact")
          o.transition = TransitionExport::Exact;
        else if (transition != "constraints")
          throw InvalidInput("export: transition '" + transition +
                             "', expected constraints or exact");
        py::gil_scoped_release nogil;
        if (!h.has_adjacency()) h.build_adjacency();
        write_solver_mesh(h, path, o);
      },
      arg("mesh"), arg("path"), py::kw_only(),
      arg("transition") = "constraints", arg("equations") = true,
      arg("young") = 210000.0, arg("poisson") = 0.3, arg("density") = 7.85e-9,
      "A solver deck by extension: .inp, .k, .exo, .mesh (tthex export).");
  m.def(
      "generate_box",
      [](int nx, int ny, int nz, double lx, double ly, double lz) {
        if (nx < 1 || ny < 1 || nz < 1)
          throw InvalidInput("generate_box: every count must be at least 1");
        py::gil_scoped_release nogil;
        HexMesh h = box_mesh(nx, ny, nz, lx, ly, lz);
        h.build_adjacency();
        return h;
      },
      arg("nx"), arg("ny"), arg("nz"), arg("lx") = 1.0, arg("ly") = 1.0,
      arg("lz") = 1.0, "nx x ny x nz hexes filling [0,lx]x[0,ly]x[0,lz].");
}

}  // namespace

void bind_stages(py::module_& m) {
  bind_surface_stages(m);
  bind_tet_stages(m);
  bind_smooth(m);
  bind_quality(m);
  bind_coarsen(m);
  bind_verify(m);
  bind_files(m);
}

}  // namespace tthex::py_module
