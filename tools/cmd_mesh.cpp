// tthex mesh: solid -> tets -> diced hexes -> file.
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "hexmesh/dice.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/grade.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/quality/metrics.h"
#include "hexmesh/quality/report.h"
#include "hexmesh/smooth/smooth.h"
#include "surface/remesh.h"
#include "surface/surface.h"
#include "tetmesh/mesh3.h"
#include "tetmesh/patch_distance.h"
#include "tetmesh/tetrahedralize.h"
#include "tetmesh/validate.h"
#include "tools/cli.h"
#include "tools/dice_write.h"
#include "tools/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <future>
#include <string>

namespace tthex::cli {

namespace {

std::string format(const char* fmt, auto... v) {
  char buf[320];
  std::snprintf(buf, sizeof buf, fmt, v...);
  return buf;
}

//! Remeshes the input (with --remesh) and reports it.
TriSurface prepare_surface(const TriSurface& input, const std::string& in,
                           const Args& a, const TetOptions& topt,
                           Summary& sum) {
  sum.json().add("remeshed", a.has("remesh"));
  if (!a.has("remesh")) return input;
  RemeshOptions ro;
  ro.feature_angle_deg = a.real("feature-angle");
  // the cap is --edge-size, or the edge TetGen's tets have at --max-volume
  ro.max_edge = topt.edge_size > 0    ? topt.edge_size
                : topt.max_volume > 0 ? bound_edge_size(topt.max_volume)
                                      : 0;
  RemeshReport rr;
  TriSurface out;
  try {
    out = remesh_surface(input, ro, &rr);
  } catch (const TopologyError& e) {
    throw TopologyError(
        in + ": " + e.what() +
        "; without --remesh the input triangles are meshed as they are");
  }
  sum.stage(
      "remesh", rr.seconds,
      format(
          "%zu -> %zu triangles, %zu patches, %zu feature edges, %zu corners, "
          "target edge %.3g-%.3g, smallest angle %.1f deg, volume %+.3f%%%s",
          rr.triangles_in, rr.triangles_out, rr.patches, rr.feature_edges,
          rr.corners, rr.min_length, rr.max_length, rr.min_angle_deg,
          100 * rr.volume_change_rel,
          rr.crossings_repaired
              ? format(", %zu crossing triangle pairs repaired",
                       rr.crossings_repaired)
                    .c_str()
              : ""));
  sum.json()
      .add("remesh_triangles", rr.triangles_out)
      .add("remesh_patches", rr.patches)
      .add("remesh_corners", rr.corners)
      .add("remesh_edge_min", rr.min_length)
      .add("remesh_edge_max", rr.max_length)
      .add("remesh_edge_mean", rr.mean_edge)
      .add("remesh_crossings_repaired", rr.crossings_repaired)
      .add("remesh_edges_flipped", rr.edges_flipped)
      .add("remesh_min_angle_deg", rr.min_angle_deg);
  return out;
}

Point bounds_lo(const TriSurface& s) {
  Point lo = Point::Constant(kInf);
  for (const Point& p : s.points) lo = lo.cwiseMin(p);
  return lo;
}

Point bounds_hi(const TriSurface& s) {
  Point hi = Point::Constant(-kInf);
  for (const Point& p : s.points) hi = hi.cwiseMax(p);
  return hi;
}

//! Refuses a --size zone that does not reach the solid (its bounding box,
//! then the solid itself): it would refine nothing, which is a mistake in
//! the spec.
void check_zones_reach(const TriSurface& s, const TetOptions& topt) {
  if (topt.zones.empty()) return;
  const Point lo = bounds_lo(s), hi = bounds_hi(s);
  Region box;
  box.lo = lo;
  box.hi = hi;
  for (const SizeZone& z : topt.zones) {
    const bool misses = z.region.kind == Region::Kind::kSphere
                            ? box.distance(z.region.centre) > z.region.radius
                            : (z.region.hi.array() < lo.array()).any() ||
                                  (z.region.lo.array() > hi.array()).any();
    if (misses)
      throw UsageError(format(
          "--size %s: the zone lies outside the solid's bounding box (%g, %g, "
          "%g) - (%g, %g, %g)",
          z.spec.c_str(), lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()));
  }
  const PatchDistance surface(s);
  for (const SizeZone& z : topt.zones)
    if (!zone_reaches_solid(z, s, surface))
      throw UsageError("--size " + z.spec +
                       ": the zone lies outside the solid (in its bounding "
                       "box, but in no part of it)");
}

// tets this many times the estimate get a note
constexpr double kFarAboveEstimate = 20;

const HexBoundWords kCliWords{"--max-hexes", "--edge-size", "--size zones",
                              "remesh the surface (--remesh)"};

//! Refuses a request whose estimated hex count exceeds --max-hexes, before
//! TetGen runs; returns the estimate.
double check_hex_estimate(const TriSurface& s, const TetOptions& topt,
                          const Args& a, Summary& sum, bool kept_surface) {
  const HexEstimate e = estimate_hexes(s, topt, kept_surface);
  sum.json().add("hexes_estimate", e.hexes);
  const std::string why = estimate_refusal(
      e, static_cast<std::size_t>(a.integer("max-hexes")), kCliWords);
  if (!why.empty()) throw InvalidInput(why);
  return e.hexes;
}

//! After the tets: the exact count against --max-hexes, and a note when the
//! tets came out far above the estimate.
void check_hex_count(const TetMesh& tets, double est, const Args& a) {
  const std::string why = count_refusal(
      tets.num_tets(), est, static_cast<std::size_t>(a.integer("max-hexes")),
      kCliWords);
  if (!why.empty()) throw InvalidInput(why);
  const double hexes = 4.0 * static_cast<double>(tets.num_tets());
  if (hexes > kFarAboveEstimate * est && hexes > 1e6)
    std::printf(
        "note: %.3g hexes, %.0f times the %.3g estimated from the sizes: the "
        "input's small angles drive TetGen's refinement; the smoothing will "
        "take long (--remesh, or --radius-edge 2, would make fewer)\n",
        hexes, hexes / est, est);
}

//! --slide-curved (0 with --keep-surface or --no-smooth; a boundary that
//! moves has its fidelity measured).
double slide_curved(const Args& a) {
  if (a.has("no-smooth") || a.has("keep-surface")) return 0;
  return a.real("slide-curved");
}

//! The fidelity of the hexes' boundary to the input surface; refuses above
//! --max-deviation.
void measure_fidelity(const HexMesh& hexes, const TriSurface& input,
                      const std::string& in, const Args& a, Summary& sum) {
  Timer t;
  const SurfaceFidelity f = compare_surfaces(input, boundary_triangles(hexes),
                                             a.real("feature-angle"));
  sum.stage("fidelity", t.seconds(),
            format("Hausdorff %.3g (%.2e of the diagonal), volume %+.3f%%, "
                   "feature edges kept %zu/%zu",
                   f.hausdorff, f.hausdorff_rel, 100 * f.volume_change_rel,
                   f.feature_edges_kept, f.feature_edges));
  sum.json()
      .add("hausdorff", f.hausdorff)
      .add("hausdorff_rel", f.hausdorff_rel)
      .add("volume_change_pct", 100 * f.volume_change_rel)
      .add("feature_edges", f.feature_edges)
      .add("feature_edges_kept", f.feature_edges_kept);
  if (a.has("max-deviation") && f.hausdorff > a.real("max-deviation"))
    throw InvalidInput(
        in + format(": the hex mesh's boundary lies up to %.4g from the "
                    "surface, more than --max-deviation %.4g",
                    f.hausdorff, a.real("max-deviation")));
}

//! --grade's stage: the coarse zone coarsened towards --coarsen-ratio, the
//! hexes per zone and the quality per stage reported.
void grade_stage(HexMesh& hexes, StageQuality& stages, const TetOptions& topt,
                 const Args& a, Summary& sum) {
  GradeOptions go;
  go.sizing = topt;
  go.coarsen_ratio = a.real("coarsen-ratio");
  if (a.has("min-quality")) go.min_scaled_jacobian = a.real("min-quality");
  Timer t;
  const GradeReport g = coarsen_coarse_zone(hexes, go);
  stages.emplace_back("coarsen", sj_stats(hexes));
  const double ratio = g.before.rest ? static_cast<double>(g.after.rest) /
                                           static_cast<double>(g.before.rest)
                                     : 1;
  sum.stage(
      "coarsen", t.seconds(),
      format("rest %zu -> %zu hexes (%.3f of them, goal %.3g, stopped "
             "by %s), fine zone %zu -> %zu (%zu kept as they were); %zu "
             "merged, %zu refused, quality floor %.3g",
             g.before.rest, g.after.rest, ratio, go.coarsen_ratio,
             g.run.stopped.c_str(), g.before.fine, g.after.fine, g.fine_kept,
             g.run.merged, g.run.refused, g.run.quality_floor));
  std::string line = "  quality per stage (scaled Jacobian min / mean):";
  Json jq;
  for (const auto& [name, q] : stages) {
    line += format(" %s %.3f / %.3f;", name.c_str(), q.min, q.mean);
    Json j;
    j.add("min", q.min).add("mean", q.mean);
    jq.add_raw(name, j.str(4));
  }
  line.back() = '\n';
  std::printf("%s", line.c_str());
  Json jg;
  jg.add("fine_hexes_before", g.before.fine)
      .add("fine_hexes", g.after.fine)
      .add("fine_hexes_kept", g.fine_kept)
      .add("rest_hexes_before", g.before.rest)
      .add("rest_hexes", g.after.rest)
      .add("coarsen_ratio", go.coarsen_ratio)
      .add("ratio_reached", ratio)
      .add("nodes_tried", g.nodes_tried)
      .add("merged", g.run.merged)
      .add("refused", g.run.refused)
      .add("passes", static_cast<long long>(g.run.passes))
      .add("stopped", g.run.stopped)
      .add("quality_floor", g.run.quality_floor)
      .add("boundary_area", g.run.boundary_area);
  sum.json().add_raw("grade", jg.str(2)).add_raw("stage_quality", jq.str(2));
}

//! --export: the CalculiX/Abaqus deck of the final mesh (tthex export's).
void export_deck(const HexMesh& hexes, const Args& a, Outputs& files,
                 Summary& sum) {
  const std::string path = a.text("export"), tr = a.text("transition");
  SolverWriteOptions so;
  so.transition =
      tr == "exact" ? TransitionExport::Exact : TransitionExport::Constraints;
  Timer t;
  const SolverMesh sm = make_solver_mesh(hexes, so.transition);
  files.write(path, [&](const std::string& tmp) { write_inp(sm, tmp, so); });
  sum.stage(
      "export", t.seconds(),
      format("%zu hexes, %zu nodes, %zu tied nodes (%s) -> %s", sm.hexes.size(),
             sm.points.size(), sm.equations.size(), tr.c_str(), path.c_str()));
  Json j;
  j.add("output", path)
      .add("transition", tr)
      .add("hexes", sm.hexes.size())
      .add("nodes", sm.points.size())
      .add("tied_nodes", sm.equations.size());
  sum.json().add_raw("export", j.str(2));
}

//! The TetGen options that mean nothing to Mesh_3 are refused with it.
void check_mesh3_options(const Args& a) {
  if (a.has("remesh"))
    throw UsageError(
        "--mesher cgal meshes the solid's surface itself (Mesh_3's facets "
        "follow the solid, not the input triangles): drop --remesh");
  if (a.has("keep-surface"))
    throw UsageError(
        "--keep-surface needs --mesher tetgen: Mesh_3 does not keep the "
        "input triangles");
  for (const char* o : {"min-dihedral", "max-dihedral"})
    if (a.has(o))
      throw UsageError(std::string("--") + o +
                       " is TetGen's: Mesh_3 has no dihedral criterion (its "
                       "perturber and exuder remove slivers)");
  if (a.has("tetgen-time-limit"))
    throw UsageError(
        "--tetgen-time-limit is TetGen's: Mesh_3's optimisers have their own "
        "limits (20 s each)");
  if (a.has("radius-edge") && !(a.real("radius-edge") > 2))
    throw UsageError(
        "--radius-edge must be > 2 with --mesher cgal (Mesh_3 terminates "
        "only above 2; its default here is 3)");
}

//! Tetrahedralizes s with the mesher asked for, and reports it.
TetMesh make_tets(const TriSurface& s, const TetOptions& opt, const Args& a,
                  Summary& sum) {
  Timer tt;
  sum.json().add("mesher", a.text("mesher"));
  if (a.text("mesher") == "cgal") {
    Mesh3Options mo;
    mo.feature_angle_deg = a.real("feature-angle");
    if (a.has("radius-edge")) mo.radius_edge = a.real("radius-edge");
    Mesh3Report mr;
    TetMesh tets = mesh3_tetrahedralize(s, opt, mo, &mr);
    sum.stage(
        "tetrahedralize", tt.seconds(),
        count(tets.num_tets(), "tets") + ", " +
            count(tets.num_nodes(), "nodes") +
            format(" (CGAL Mesh_3: edge %.3g, facet distance %.3g, %zu crease "
                   "edges protected; refine %.2f s, perturb + exude %.2f s; "
                   "min dihedral %.2f deg)",
                   mr.edge_size, mr.facet_distance, mr.feature_edges,
                   mr.refine_seconds, mr.optimise_seconds,
                   mr.min_dihedral_deg));
    sum.json()
        .add("mesh3_edge_size", mr.edge_size)
        .add("mesh3_crease_edges", mr.feature_edges)
        .add("mesh3_facet_distance", mr.facet_distance)
        .add("mesh3_refine_seconds", mr.refine_seconds)
        .add("mesh3_optimise_seconds", mr.optimise_seconds)
        .add("mesh3_min_dihedral", mr.min_dihedral_deg);
    return tets;
  }
  TetgenReport rep;
  TetMesh tets;
  try {
    tets = tetrahedralize(s, opt, &rep);
  } catch (const LimitExceeded& e) {
    throw InvalidInput(format(
        "%s; the bounds are --max-hexes %lld (one added point per %g "
        "hexes) and --tetgen-time-limit %g s: remesh the surface (--remesh), "
        "relax the quality bound (--radius-edge 2) or raise them",
        e.what(), a.integer("max-hexes"), kHexesPerAddedPoint,
        a.real("tetgen-time-limit")));
  }
  std::string what = count(tets.num_tets(), "tets") + ", " +
                     count(tets.num_nodes(), "nodes") + " (tetgen -" +
                     rep.switches + ")";
  if (rep.oversized)
    what += format(", %zu grown past the bound by TetGen's -O bisected",
                   rep.oversized);
  if (rep.flat_removed)
    what +=
        ", " +
        count(rep.flat_removed, rep.flat_removed == 1 ? "flat boundary tet"
                                                      : "flat boundary tets") +
        " removed";
  sum.stage("tetrahedralize", tt.seconds(), what);
  sum.json()
      .add("tets_flat_removed", rep.flat_removed)
      .add("tets_oversized_bisected", rep.oversized)
      .add("tets_bisected_edges", rep.bisected_edges)
      .add("tetgen_switches", rep.switches);
  return tets;
}

//! The tets' mean edge against what was asked (docs/meshing.md: TetGen's
//! volume bound is calibrated to it): over the mesh, and per --size zone
//! over the edges whose midpoint lies in the zone.
void report_sizes(const TetMesh& tets, const TetOptions& opt, Summary& sum) {
  Timer t;
  const std::size_t nz = opt.zones.size();
  std::vector<double> length(nz + 1, 0);
  std::vector<std::size_t> n(nz + 1, 0);
  for (const auto& [u, v] : tet_edges(tets)) {
    const Point &a = tets.point(u), &b = tets.point(v);
    const double l = (b - a).norm();
    length[nz] += l;
    ++n[nz];
    for (std::size_t z = 0; z < nz; ++z)
      if (opt.zones[z].contains(0.5 * (a + b))) {
        length[z] += l;
        ++n[z];
      }
  }
  auto mean = [&](std::size_t z) {
    return n[z] ? length[z] / static_cast<double>(n[z]) : 0.0;
  };
  std::string what = format("mean tet edge %.4g", mean(nz));
  if (opt.edge_size > 0) what += format(" (--edge-size %g)", opt.edge_size);
  std::string zones = "[";
  for (std::size_t z = 0; z < nz; ++z) {
    what += format("; %.4g in %s", mean(z), opt.zones[z].spec.c_str());
    zones += format("%s%.17g", z ? ", " : "", mean(z));
  }
  sum.stage("sizes", t.seconds(), what);
  sum.json()
      .add("tet_mean_edge", mean(nz))
      .add_raw("tet_mean_edge_zones", zones + "]");
}

TetOptions tet_options(const Args& a) {
  TetOptions opt;
  opt.max_volume = a.has("max-volume") ? a.real("max-volume") : 0;
  opt.edge_size = a.has("edge-size") ? a.real("edge-size") : 0;
  opt.radius_edge = a.real("radius-edge");
  opt.min_dihedral = a.real("min-dihedral");
  opt.max_dihedral = a.real("max-dihedral");
  opt.verbose = a.has("verbose");
  opt.time_limit_seconds = a.real("tetgen-time-limit");
  opt.max_added_points =
      added_points_for(static_cast<std::size_t>(a.integer("max-hexes")));
  for (const auto& z : a.all("size")) try {
      opt.zones.push_back(parse_size_zone(z));
    } catch (const InvalidInput& e) {
      throw UsageError(e.what());  // the command line's own mistake
    }
  opt.grading = a.real("grading");
  // the remeshed triangles are already what TetGen's splits would aim at
  opt.split_boundary = !a.has("remesh");
  if (!opt.zones.empty() && opt.radius_edge == 0)
    throw UsageError(
        "--size needs quality meshing, which --radius-edge 0 turns off");
  if (a.has("grade") && opt.zones.empty())
    throw UsageError(
        "--grade coarsens outside the fine zones: give at least one --size");
  for (const char* o : {"coarsen-ratio", "min-quality"})
    if (a.has(o) && !a.has("grade"))
      throw UsageError(std::string("--") + o + " is a step of --grade");
  if (a.has("transition") && !a.has("export"))
    throw UsageError("--transition is a choice of --export");
  const bool cgal = a.text("mesher") == "cgal";
  for (const char* o : {"feature-angle", "max-deviation"})
    if (a.has(o) && !a.has("remesh") && !cgal)
      throw UsageError(std::string("--") + o +
                       " is a step of --remesh or --mesher cgal");
  if (cgal) check_mesh3_options(a);
  if (opt.radius_edge == 0 && opt.min_dihedral > 0)
    throw UsageError(
        "--min-dihedral is part of the quality bound, which "
        "--radius-edge 0 turns off");
  return opt;
}

int run_mesh(const Args& a) {
  const std::string in = a.positional[0];
  const std::string out = a.text("output");
  const TetOptions opt = tet_options(a);
  const CentroidPlacement centroid =
      parse_centroid_placement(a.text("centroid"));

  Outputs files;
  Summary sum;
  std::printf("tthex mesh %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  TriSurface input = read_surface(in);
  sum.stage("read", t.seconds(),
            count(input.triangles.size(), "triangles") + ", " +
                count(input.points.size(), "vertices"));
  Timer tc;
  require_solid(input, in);
  sum.stage("surface check", tc.seconds(),
            "closed, manifold, no self-intersections");
  const bool cgal = a.text("mesher") == "cgal";
  const TriSurface s = prepare_surface(input, in, a, opt, sum);
  check_zones_reach(s, opt);
  double est = 0;
  if (cgal) {
    // Mesh_3's sizes do not follow the input triangles
    TetOptions far = opt;
    far.max_volume = 0;
    far.edge_size = mesh3_edge_size(s, opt);
    est = check_hex_estimate(s, far, a, sum, false);
  } else {
    est = check_hex_estimate(s, opt, a, sum, true);
  }
  TetMesh tets = make_tets(s, opt, a, sum);
  check_hex_count(tets, est, a);
  report_sizes(tets, opt, sum);
  if (a.has("tets")) {
    Timer tw;
    files.write(a.text("tets"), [&](const std::string& tmp) {
      write_tet_mesh(tets, tmp, write_options(a).vtu_ascii);
    });
    sum.stage("write tets", tw.seconds(), a.text("tets"));
  }
  sum.json()
      .add("input", in)
      .add("surface_triangles", input.triangles.size())
      .add("feature_angle", a.real("feature-angle"))
      .add("tets", tets.num_tets())
      .add("tet_volume", tets.total_volume());
  dice_and_write(
      tets, out, files, sum,
      {.full_quality = a.has("quality"),
       .check = true,
       .smooth = a.has("no-smooth") ? "" : a.text("smooth"),
       .iterations = static_cast<int>(a.integer("iterations")),
       .slide_curved = slide_curved(a),
       .centroid = centroid,
       .write = write_options(a),
       .inspect =
           [&](const HexMesh& h) {
             // the kept surface is the boundary by construction
             if (a.has("remesh") || a.text("mesher") == "cgal" ||
                 slide_curved(a) > 0)
               measure_fidelity(h, input, in, a, sum);
           },
       .grade = a.has("grade")
                    ? std::function([&](HexMesh& h, StageQuality& q) {
                        grade_stage(h, q, opt, a, sum);
                      })
                    : nullptr,
       .finish = a.has("export") ? std::function([&](const HexMesh& h) {
         export_deck(h, a, files, sum);
       })
                                 : nullptr});
  if (a.has("json")) sum.write_json(files, a.text("json"));
  files.commit();
  return kExitOk;
}

const Register reg_mesh(Command{
    .name = "mesh",
    .summary = "a closed surface -> (remeshed, on request) -> TetGen tets "
               "-> 4 hexes per tet, smoothed",
    .args = {{"INPUT", Type::Input,
              "the surface; it must bound a solid (closed, manifold, no "
              "self-intersections)",
              ".stl|.off"}},
    .options =
        {kHexOut,
         {.name = "mesher",
          .type = Type::Choice,
          .meta = "NAME",
          .help = "the tetrahedralizer: tetgen keeps the input triangles (or "
                  "the --remesh result); cgal is CGAL Mesh_3, whose boundary "
                  "approximates the solid with its own facets (their "
                  "centres within 1e-3 of its diagonal, creases kept; the "
                  "Hausdorff distance is larger, 1.4e-3 to 2.3e-3 of the "
                  "diagonal on the CAD samples: docs/meshing.md)",
          .def = "tetgen",
          .values = "tetgen|cgal"},
         {.name = "max-volume",
          .type = Type::Real,
          .meta = "V",
          .help = "largest tet volume (TetGen -a); without it or --edge-size, "
                  "no bound",
          .min = 0,
          .min_open = true},
         {.name = "edge-size",
          .type = Type::Real,
          .meta = "H",
          .help = "target tet edge length: TetGen's volume bound is 2.5 "
                  "regular tets of edge H, 2.5 H^3/(6 sqrt 2), as its "
                  "refinement leaves tets well below the bound: their mean "
                  "edge comes out near H",
          .min = 0,
          .min_open = true},
         {.name = "size",
          .type = Type::Text,
          .meta = "SPEC",
          .help = "a finer zone: box:x0,y0,z0,x1,y1,z1:H, sphere:x,y,z,r:H or "
                  "near:FILE:H (FILE a .off/.stl patch: fine near its "
                  "triangles), tets of edge H in it, growing by --grading per "
                  "layer away from it",
          .repeat = true},
         {.name = "grading",
          .type = Type::Real,
          .meta = "G",
          .help = "growth of the edge length per layer away from a --size zone",
          .def = "1.3",
          .min = 1,
          .max = 4,
          .min_open = true},
         {.name = "radius-edge",
          .type = Type::Real,
          .meta = "Q",
          .help =
              "TetGen's quality bound on the radius-edge ratio (-q); 0 turns "
              "quality meshing off",
          .def = "1.2",
          .min = 1,
          .zero_off = true},
         {.name = "min-dihedral",
          .type = Type::Real,
          .meta = "DEG",
          .help = "smallest dihedral angle of the quality bound (-q/DEG); 0 = "
                  "TetGen's own",
          .def = "0",
          .min = 0,
          .max = 70,
          .max_open = true},
         // 140, not TetGen's 165: the smoothed hexes' quality depends on
         // the tets' largest angles (docs/cli.md, docs/smoothing.md)
         {.name = "max-dihedral",
          .type = Type::Real,
          .meta = "DEG",
          .help = "largest dihedral angle TetGen's optimisation works towards "
                  "(-o/DEG); 0 = TetGen's own target, 165",
          .def = "140",
          .min = 70.6,
          .max = 180,
          .min_open = true,
          .max_open = true,
          .zero_off = true},
         {.name = "tets",
          .type = Type::Output,
          .meta = "TETS",
          .help = "also write TetGen's tets",
          .values = ".vtu|.msh"},
         kCentroid,
         {.name = "smooth",
          .type = Type::Choice,
          .meta = "METHOD",
          .help = "smoothing method (see tthex smooth)",
          .def = "opt",
          .values = "opt|cond|iso|skew|ar|thesis"},
         {.name = "iterations",
          .type = Type::Int,
          .meta = "N",
          .help = "smoothing sweeps",
          .def = "15",
          .min = 0,
          .max = 100000},
         {.name = "slide-curved",
          .type = Type::Real,
          .meta = "DEG",
          .help = "as tthex smooth --slide-curved: the nodes of curved "
                  "patches and creases turning by at most DEG slide on "
                  "their own faces during smoothing (a higher minimum "
                  "scaled Jacobian, but a larger stress error at curved "
                  "boundaries in docs/accuracy.md), and the boundary's "
                  "fidelity to the input is measured",
          .def = "0",
          .min = 0,
          .max = 90,
          .max_open = true},
         {.name = "no-smooth",
          .help = "keep the raw dicing (every hex convex with planar faces)"},
         {.name = "remesh",
          .help = "remesh the surface first (docs/meshing.md; not the default: "
                  "the element count grows 4-15 times on coarsely faceted "
                  "inputs, and the default's minimum is higher on three of the "
                  "four CAD samples)"},
         {.name = "keep-surface",
          .help =
              "keep the input triangles exactly: every input vertex is a "
              "node and the boundary is the input triangles, which TetGen "
              "splits where its quality bound needs it (no --slide-curved); "
              "an OFF's polygons are TetGen's facets, which it triangulates "
              "itself. The default meshes them too but lets the smoothing "
              "slide curved patches' nodes on them (--slide-curved)"},
         {.name = "feature-angle",
          .type = Type::Real,
          .meta = "DEG",
          .help =
              "an edge whose triangles' normals differ by more than DEG is a "
              "feature the remeshing or Mesh_3 keeps (and the fidelity counts)",
          .def = "35",
          .min = 0,
          .max = 180,
          .min_open = true,
          .max_open = true},
         {.name = "max-deviation",
          .type = Type::Real,
          .meta = "D",
          .help =
              "refuse (no output) when the hexes' boundary lies farther than D "
              "from the input surface (two-sided Hausdorff distance)",
          .min = 0},
         {.name = "max-hexes",
          .type = Type::Int,
          .meta = "N",
          .help = "refuse when the hex count would exceed N: estimated "
                  "before meshing, TetGen's added points bounded by N/16 "
                  "while it runs, the tets counted after it",
          .def = "20000000",  // kDefaultMaxHexes
          .min = 1},
         {.name = "tetgen-time-limit",
          .type = Type::Real,
          .meta = "S",
          .help = "stop TetGen after S seconds and refuse (0: no limit); "
                  "its point budget bounds the points it adds, not a "
                  "refinement loop that adds none",
          .def = "600",
          .min = 0},
         {.name = "grade",
          .help = "after smoothing, coarsen the rest (the hexes outside every "
                  "--size zone) towards --coarsen-ratio by 2-, 4- and 8-hex "
                  "merges into transition elements, the zones kept fine"},
         {.name = "coarsen-ratio",
          .type = Type::Real,
          .meta = "R",
          .help = "--grade's goal: the rest's hexes after / before",
          .def = "0.5",
          .min = 0,
          .max = 1,
          .min_open = true,
          .max_open = true},
         {.name = "min-quality",
          .type = Type::Real,
          .meta = "SJ",
          .help = "--grade's quality floor: no merge may leave a scaled "
                  "Jacobian below SJ (default: the worse of 0.2 and the "
                  "smoothed mesh's minimum)",
          .min = 0,
          .max = 1},
         {.name = "export",
          .type = Type::Output,
          .meta = "DECK",
          .help = "also write the final mesh as a CalculiX/Abaqus deck (as "
                  "tthex export does, E = 210000, nu = 0.3)",
          .values = ".inp"},
         kTransitionOption,
         kJson,
         kQuality,
         kDropTransitionsOption,
         kAsciiOption,
         {.name = "verbose", .help = "show TetGen's own output"}},
    .exclusive = {{"max-volume", "edge-size"},
                  {"no-smooth", "smooth"},
                  {"no-smooth", "iterations"},
                  {"no-smooth", "slide-curved"},
                  {"remesh", "keep-surface"},
                  {"keep-surface", "slide-curved"}},
    .notes =
        "With --remesh the surface is remeshed first (docs/meshing.md): "
        "features kept as "
        "polylines, each patch between features with its own edge length from "
        "its curvature, at most --edge-size (or the edge --max-volume stands "
        "for, cbrt(6 sqrt 2 V / 2.5), "
        "or "
        "the diagonal / 30), and the fidelity to the input is measured. The "
        "hex count is estimated "
        "before TetGen as 4 hexes per tet, the tets the larger of 2.5 per "
        "volume bound and 0.05 n^1.5 for n surface "
        "triangles. TetGen's switches: "
        "-pz[<Y>][q<Q>[/<MIN>]][a<V>]S<P>O2[o/<MAX>]Q with Y = the letter Y "
        "with --remesh (TetGen keeps the remeshed triangles unsplit), Q = "
        "--radius-edge (no q when 0), MIN = --min-dihedral (when > 0), V = the "
        "volume bound (--max-volume, or --edge-size's), P = --max-hexes / 16 "
        "(TetGen's budget of added points: a run that uses it all is "
        "refused), MAX = --max-dihedral "
        "(when "
        "> 0); V instead of the last Q with --verbose. When TetGen's "
        "optimisation "
        "leaves a tet above the volume bound, TetGen runs again with a smaller "
        "a<V>, at last without O2. The summary and the JSON key "
        "tetgen_switches "
        "give the switches as passed. With --mesher cgal, CGAL Mesh_3 "
        "tetrahedralizes the solid instead (docs/meshing.md): the far edge "
        "is --edge-size, --max-volume's regular edge or the input's mean "
        "edge, --size zones as for TetGen; facets within 1e-3 of the "
        "diagonal, creases at --feature-angle protected, slivers perturbed "
        "and exuded (20 s each at most); --remesh, --keep-surface, "
        "--min-dihedral and --max-dihedral are TetGen's and refused, "
        "--radius-edge must be > 2 (default 3).",
    .run = run_mesh});

}  // namespace

}  // namespace tthex::cli
