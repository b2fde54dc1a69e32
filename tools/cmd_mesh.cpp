// tthex mesh / dice: solid -> tets -> diced hexes -> file.
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "hexmesh/dice.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/quality/report.h"
#include "hexmesh/smooth/smooth.h"
#include "surface/surface.h"
#include "tetmesh/tetrahedralize.h"
#include "tetmesh/validate.h"
#include "tools/cli.h"
#include "tools/summary.h"

#include <cstdio>
#include <functional>
#include <future>
#include <filesystem>
#include <string>

namespace tthex::cli {

namespace {

std::string count(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what;
}

void require_hex_output(const std::string& out) {
  const std::string e = extension(out);
  if (e != ".vtu" && e != ".msh" && e != ".tth")
    throw InvalidInput(out + ": unknown output format '" + e +
                       "' (use .vtu, .msh or .tth)");
  const auto dir = std::filesystem::path(out).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw IoError(out + ": folder " + dir.string() + " does not exist");
}

//! Dices, checks and writes; shared by `mesh` and `dice`.
struct Output {
  bool full_quality = false;  //!< every metric even when not written
  bool check = true;          //!< adjacency and check_topology()
  std::string smooth;         //!< smoothing method, empty = none
  int iterations = 15;
  CentroidPlacement centroid = CentroidPlacement::volume;
  //! Called before anything is written, and before a dicing error is
  //! reported: `dice` validates the tets concurrently and throws from here.
  std::function<void()> gate = [] {};
};

// dice_and_write()'s stages after the dicing.

void smooth_stage(HexMesh& hexes, const Output& opt, Summary& sum) {
  SmoothOptions so;
  so.method = parse_smooth_method(opt.smooth);
  so.iterations = opt.iterations;
  const SmoothReport sr = smooth(hexes, so);
  char what[200];
  std::snprintf(what, sizeof what,
                "%s: scaled Jacobian min %.3g -> %.3g, mean %.3g -> %.3g",
                opt.smooth.c_str(), sr.before.min_scaled_jacobian,
                sr.after.min_scaled_jacobian, sr.before.mean_scaled_jacobian,
                sr.after.mean_scaled_jacobian);
  sum.stage("smooth", sr.seconds, what);
  sum.json()
      .add("smooth_method", opt.smooth)
      .add("smooth_sweeps", sr.sweeps)
      .add("smooth_min_scaled_jacobian_before", sr.before.min_scaled_jacobian)
      .add("smooth_mean_scaled_jacobian_before", sr.before.mean_scaled_jacobian)
      .add("smooth_volume_change_rel", sr.volume_change_rel);
}

TopologyReport check_stage(const HexMesh& hexes, Summary& sum) {
  Timer tc;
  const TopologyReport r = check_topology(hexes);
  if (!r.ok())
    throw TopologyError("diced mesh failed its check: " + r.problems[0]);
  sum.stage("check", tc.seconds(),
            count(r.interior_faces, "interior faces") + ", " +
                count(r.boundary_faces, "boundary faces") + ", " +
                count(r.inverted, "inverted"));
  return r;
}

// Every metric when they go into the file (.vtu cell data) or when asked;
// otherwise the scaled Jacobian alone (the fast path) and the check's
// inverted count. The figures go into jq.
void quality_stage(const HexMesh& hexes, const std::string& out, const Output& opt,
                   Summary& sum, WriteOptions& wo, Json& jq) {
  Timer tq;
  const bool full = opt.full_quality || extension(out) == ".vtu";
  if (full) {
    const std::vector<HexQuality> q = compute_quality(hexes, {.threads = 0});
    const QualitySummary qs = summarize(hexes, q);
    sum.stage("quality", tq.seconds(), "21 metrics per hex");
    if (extension(out) == ".vtu") wo.cell_fields = quality_cell_fields(q);
    std::printf("%s", format_summary_short(qs).c_str());
    MetricStats sj;
    for (const auto& ms : qs.metrics)
      if (ms.name == "scaled_jacobian") sj = ms;
    jq.add("scaled_jacobian_min", sj.min)
        .add("scaled_jacobian_mean", sj.mean)
        .add("scaled_jacobian_max", sj.max)
        .add("inverted", qs.inverted)
        .add("dp_nonpositive", qs.dp_nonpositive)
        .add("dp_nonpositive_pct", qs.dp_nonpositive_pct)
        .add("aspect_out", qs.aspect_out)
        .add("skew_out", qs.skew_out);
  } else {
    const std::vector<double> sjv = compute_scaled_jacobian(hexes, {.threads = 0});
    double mn = sjv.empty() ? 0 : sjv[0], mx = mn, me = 0;
    for (double x : sjv) {
      mn = std::min(mn, x);
      mx = std::max(mx, x);
      me += x;
    }
    if (!sjv.empty()) me /= static_cast<double>(sjv.size());
    sum.stage("quality", tq.seconds(), "scaled Jacobian (--quality for all metrics)");
    std::printf("quality: %zu hexes, scaled Jacobian min %g mean %g max %g\n",
                sjv.size(), mn, me, mx);
    jq.add("scaled_jacobian_min", mn)
        .add("scaled_jacobian_mean", me)
        .add("scaled_jacobian_max", mx);
  }
}

void dice_and_write(const TetMesh& tets, const std::string& out,
                    Summary& sum, const Output& opt) {
  Timer t;
  DiceStats st;
  HexMesh hexes;
  try {
    hexes = dice(tets, {.build_adjacency = opt.check, .centroid = opt.centroid},
                 &st);
  } catch (const Error&) {
    opt.gate();  // the validation's full report wins over dice's first error
    throw;
  }
  sum.stage("dice", t.seconds(),
            count(hexes.num_cells(), "hexes") + ", " +
                count(hexes.num_nodes(), "nodes"));
  if (!opt.smooth.empty()) smooth_stage(hexes, opt, sum);
  TopologyReport r;
  if (opt.check) r = check_stage(hexes, sum);
  WriteOptions wo;
  Json jq;
  quality_stage(hexes, out, opt, sum, wo, jq);
  opt.gate();
  Timer tw;
  write_hex_mesh(hexes, out, wo);
  sum.stage("write", tw.seconds(), out);
  sum.json().add_raw("quality", jq.str(2));
  sum.json()
      .add("hexes", hexes.num_cells())
      .add("nodes", hexes.num_nodes())
      .add("output", out);
  if (opt.check)
    sum.json()
        .add("boundary_faces", r.boundary_faces)
        .add("inverted", r.inverted)
        .add("checked", true);
}

// TetGen's optimisation target for `mesh` (see docs/cli.md): the diced
// hexes' quality after smoothing depends on the tets' largest angles.
constexpr double kMeshMaxDihedral = 140;

int run_mesh(int argc, char** argv) {
  const Args a = parse(argc, argv, 2,
                       {"output", "max-volume", "edge-size", "radius-edge",
                        "min-dihedral", "max-dihedral", "tets", "json",
                        "smooth", "iterations",
                        "centroid"},
                       {"verbose", "quality", "no-smooth"});
  if (a.positional.size() != 1 || !a.has("output"))
    throw InvalidInput("usage: tthex mesh INPUT(.stl|.off) -o OUT");
  if (a.has("no-smooth") && (a.has("smooth") || a.has("iterations")))
    throw InvalidInput("--no-smooth cannot be combined with --smooth or --iterations");
  const std::string in = a.positional[0];
  const std::string out = a.get("output");
  require_hex_output(out);
  if (a.has("tets")) {
    const std::string e = extension(a.get("tets"));
    if (e != ".vtu" && e != ".msh")
      throw InvalidInput(a.get("tets") + ": tets are written as .vtu or .msh");
  }
  if (a.has("smooth")) (void)parse_smooth_method(a.get("smooth"));  // early
  const CentroidPlacement centroid =
      parse_centroid_placement(a.get("centroid", "volume"));
  if (a.integer("iterations", 15) < 0)
    throw InvalidInput("--iterations must be >= 0");
  TetOptions opt;
  opt.max_volume = a.number("max-volume", 0);
  opt.edge_size = a.number("edge-size", 0);
  opt.radius_edge = a.number("radius-edge", opt.radius_edge);
  opt.min_dihedral = a.number("min-dihedral", opt.min_dihedral);
  opt.max_dihedral = a.number("max-dihedral", kMeshMaxDihedral);
  opt.verbose = a.has("verbose");
  if (opt.max_volume < 0 || opt.edge_size < 0 || opt.radius_edge < 0)
    throw InvalidInput("--max-volume, --edge-size and --radius-edge must be >= 0");

  Summary sum;
  std::printf("tthex mesh %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  TriSurface s = read_surface(in);
  sum.stage("read", t.seconds(),
            count(s.triangles.size(), "triangles") + ", " +
                count(s.points.size(), "vertices"));
  Timer tc;
  require_solid(s, in);
  sum.stage("surface check", tc.seconds(), "closed, manifold, no self-intersections");
  Timer tt;
  TetMesh tets = tetrahedralize(s, opt);
  sum.stage("tetrahedralize", tt.seconds(),
            count(tets.num_tets(), "tets") + ", " +
                count(tets.num_nodes(), "nodes") + " (tetgen -" +
                tetgen_switches(opt) + ")");
  if (a.has("tets")) {
    Timer tw;
    write_tet_mesh(tets, a.get("tets"));
    sum.stage("write tets", tw.seconds(), a.get("tets"));
  }
  sum.json()
      .add("input", in)
      .add("surface_triangles", s.triangles.size())
      .add("tets", tets.num_tets())
      .add("tet_volume", tets.total_volume());
  dice_and_write(tets, out, sum,
                 {.full_quality = a.has("quality"), .check = true,
                  .smooth = a.has("no-smooth") ? "" : a.get("smooth", "opt"),
                  .iterations = static_cast<int>(a.integer("iterations", 15)),
                  .centroid = centroid});
  if (a.has("json")) sum.write_json(a.get("json"));
  return 0;
}

int run_dice(int argc, char** argv) {
  const Args a = parse(argc, argv, 2, {"output", "json", "centroid"},
                       {"quality", "check", "repair"});
  if (a.positional.size() != 1 || !a.has("output"))
    throw InvalidInput("usage: tthex dice TETS -o OUT");
  const std::string in = a.positional[0];
  const std::string out = a.get("output");
  require_hex_output(out);
  const CentroidPlacement centroid =
      parse_centroid_placement(a.get("centroid", "volume"));  // early
  Summary sum;
  std::printf("tthex dice %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  TetMesh tets = read_tet_mesh(in);
  sum.stage("read", t.seconds(),
            count(tets.num_tets(), "tets") + ", " +
                count(tets.num_nodes(), "nodes"));
  // Validate the tets (issue 4): refuse with every problem named, or repair
  // what can be repaired without changing the domain (--repair). Without
  // --repair the check runs on the second core while the tets are diced
  // (dice() itself refuses what it cannot dice), and nothing is written
  // until it has passed.
  if (a.has("repair")) {
    Timer tv;
    const TetProblems pr = check_tet_mesh(tets);
    if (!pr.ok()) {
      const TetRepairReport rep = repair_tet_mesh(tets);
      sum.stage("repair", tv.seconds(), rep.describe());
      sum.json().add("repaired", rep.describe());
    } else {
      sum.stage("validate", tv.seconds(), "ok");
    }
    sum.json().add("input", in).add("tets", tets.num_tets());
    dice_and_write(tets, out, sum,
                   {.full_quality = a.has("quality"), .check = a.has("check"),
                    .smooth = "", .iterations = 0, .centroid = centroid,
                    .gate = [] {}});
  } else {
    Timer tv;
    auto pending = std::async(std::launch::async,
                              [&tets] { return check_tet_mesh(tets); });
    bool checked = false;
    auto gate = [&] {
      if (checked) return;
      checked = true;
      const TetProblems pr = pending.get();
      if (!pr.ok())
        throw InvalidInput(in + ": " + pr.describe() +
                           (pr.unrepairable() ? "" : " (--repair fixes this)"));
      sum.stage("validate", tv.seconds(), "ok (alongside dicing)");
    };
    sum.json().add("input", in).add("tets", tets.num_tets());
    try {
      dice_and_write(tets, out, sum,
                     {.full_quality = a.has("quality"), .check = a.has("check"),
                      .smooth = "", .iterations = 0, .centroid = centroid,
                      .gate = gate});
    } catch (...) {
      if (pending.valid()) pending.wait();  // never leave the thread running
      throw;
    }
  }
  if (a.has("json")) sum.write_json(a.get("json"));
  return 0;
}

const Register reg_mesh(
    "mesh", run_mesh,
    "mesh INPUT(.stl|.off) -o OUT(.vtu|.msh|.tth) [--max-volume V | "
    "--edge-size H] [--radius-edge Q] [--min-dihedral DEG] [--max-dihedral DEG] "
    "[--tets TETS.vtu] "
    "[--centroid volume|shape] "
    "[--smooth opt|cond|iso|skew|ar|thesis [--iterations N] | --no-smooth] "
    "[--json SUMMARY.json] "
    "[--quality] [--verbose]");
const Register reg_dice("dice", run_dice,
                        "dice TETS(.vtu .msh .node/.ele .unv .inp .cdb .ans .mesh .vtk) "
                        "-o OUT(.vtu|.msh|.tth) [--centroid volume|shape] [--repair] "
                        "[--check] [--quality] "
                        "[--json SUMMARY.json]");

}  // namespace

}  // namespace tthex::cli
