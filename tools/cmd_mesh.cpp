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
#include <string>

namespace tthex::cli {

namespace {

std::string count(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what;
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
  bool drop_transitions = false;  //!< WriteOptions::drop_transitions
};

void dice_and_write(const TetMesh& tets, const std::string& out,
                    Outputs& files, Summary& sum, const Output& opt) {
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
  if (!opt.smooth.empty()) {
    if (!hexes.has_adjacency()) hexes.build_adjacency();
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
        .add("smooth_volume_change_rel", sr.volume_change_rel)
        .add("smooth_classify_seconds", sr.classify_seconds)
        .add("smooth_sweeps_seconds", sr.iterate_seconds)
        .add("smooth_polish_seconds", sr.polish_seconds)
        .add("smooth_joint_seconds", sr.joint_seconds)
        .add("smooth_polish_passes", sr.polish_sweeps)
        .add("smooth_joint_patches", sr.joint_patches)
        .add("smooth_surface_cap", sr.surface_cap)
        .add("smooth_node_visits", sr.sweep_visits + sr.polish_nodes)
        .add("smooth_movable_nodes",
             sr.interior_nodes + sr.plane_nodes + sr.line_nodes);
  }
  TopologyReport r;
  if (opt.check) {
    Timer tc;
    r = check_topology(hexes);
    if (!r.ok())
      throw TopologyError("diced mesh failed its check: " + r.problems[0]);
    sum.stage("check", tc.seconds(),
              count(r.interior_faces, "interior faces") + ", " +
                  count(r.boundary_faces, "boundary faces") + ", " +
                  count(r.inverted, "inverted"));
  }
  // Every metric when they go into the file (.vtu cell data) or when asked;
  // otherwise the scaled Jacobian alone (the fast path) and the check's
  // inverted count.
  Timer tq;
  const bool full = opt.full_quality || extension(out) == ".vtu";
  WriteOptions wo;
  wo.drop_transitions = opt.drop_transitions;
  Json jq;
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
  opt.gate();
  Timer tw;
  files.write(out, [&](const std::string& tmp) { write_hex_mesh(hexes, tmp, wo); });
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

int run_mesh(const Args& a) {
  const std::string in = a.positional[0];
  const std::string out = a.text("output");
  TetOptions opt;
  opt.max_volume = a.has("max-volume") ? a.real("max-volume") : 0;
  opt.edge_size = a.has("edge-size") ? a.real("edge-size") : 0;
  opt.radius_edge = a.real("radius-edge");
  opt.min_dihedral = a.real("min-dihedral");
  opt.max_dihedral = a.real("max-dihedral");
  opt.verbose = a.has("verbose");
  if (opt.radius_edge == 0 && opt.min_dihedral > 0)
    throw UsageError("--min-dihedral is part of the quality bound, which "
                     "--radius-edge 0 turns off");
  const CentroidPlacement centroid = parse_centroid_placement(a.text("centroid"));

  Outputs files;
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
  std::string switches;
  TetMesh tets = tetrahedralize(s, opt, &switches);
  sum.stage("tetrahedralize", tt.seconds(),
            count(tets.num_tets(), "tets") + ", " +
                count(tets.num_nodes(), "nodes") + " (tetgen -" + switches + ")");
  if (a.has("tets")) {
    Timer tw;
    files.write(a.text("tets"),
                [&](const std::string& tmp) { write_tet_mesh(tets, tmp); });
    sum.stage("write tets", tw.seconds(), a.text("tets"));
  }
  sum.json()
      .add("input", in)
      .add("surface_triangles", s.triangles.size())
      .add("tetgen_switches", switches)
      .add("tets", tets.num_tets())
      .add("tet_volume", tets.total_volume());
  dice_and_write(tets, out, files, sum,
                 {.full_quality = a.has("quality"), .check = true,
                  .smooth = a.has("no-smooth") ? "" : a.text("smooth"),
                  .iterations = static_cast<int>(a.integer("iterations")),
                  .centroid = centroid,
                  .drop_transitions = a.has("drop-transitions")});
  if (a.has("json")) sum.write_json(files, a.text("json"));
  files.commit();
  return kExitOk;
}

int run_dice(const Args& a) {
  const std::string in = a.positional[0];
  const std::string out = a.text("output");
  const CentroidPlacement centroid = parse_centroid_placement(a.text("centroid"));
  Outputs files;
  Summary sum;
  std::printf("tthex dice %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  // the file's ids, for messages (docs/formats.md, "Numbering")
  const TetFile file = read_tet_contents(in);
  TetMesh tets = to_tet_mesh(file);
  TetCheckOptions ids;
  ids.tet_ids = &file.tet_ids;
  ids.node_ids = &file.node_ids;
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
    const TetProblems pr = check_tet_mesh(tets, ids);
    if (!pr.ok()) {
      const TetRepairReport rep = repair_tet_mesh(tets, ids);
      sum.stage("repair", tv.seconds(), rep.describe());
      sum.json().add("repaired", rep.describe());
    } else {
      sum.stage("validate", tv.seconds(), "ok");
    }
    sum.json().add("input", in).add("tets", tets.num_tets());
    dice_and_write(tets, out, files, sum,
                   {.full_quality = a.has("quality"), .check = a.has("check"),
                    .smooth = "", .iterations = 0, .centroid = centroid,
                    .gate = [] {}, .drop_transitions = a.has("drop-transitions")});
  } else {
    Timer tv;
    auto pending = std::async(std::launch::async,
                              [&tets, &ids] { return check_tet_mesh(tets, ids); });
    bool checked = false;
    auto gate = [&] {
      if (checked) return;
      checked = true;
      const TetProblems pr = pending.get();
      if (!pr.ok())
        throw InvalidInput(in + ": " + pr.describe(ids) +
                           (pr.unrepairable() ? "" : " (--repair fixes this)"));
      sum.stage("validate", tv.seconds(), "ok (alongside dicing)");
    };
    sum.json().add("input", in).add("tets", tets.num_tets());
    try {
      dice_and_write(tets, out, files, sum,
                     {.full_quality = a.has("quality"), .check = a.has("check"),
                      .smooth = "", .iterations = 0, .centroid = centroid,
                      .gate = gate, .drop_transitions = a.has("drop-transitions")});
    } catch (...) {
      if (pending.valid()) pending.wait();  // never leave the thread running
      throw;
    }
  }
  if (a.has("json")) sum.write_json(files, a.text("json"));
  files.commit();
  return kExitOk;
}

// The options both commands share, in --help order.
const Option kCentroid{
    .name = "centroid", .type = Type::Choice, .meta = "WHERE",
    .help = "where each tet's centroid node goes: volume = its centre of volume "
            "(every hex convex with planar faces), shape = moved from there to raise "
            "the worst scaled Jacobian of the tet's 4 hexes",
    .def = "volume", .values = "volume|shape"};
const Option kQuality{
    .name = "quality",
    .help = "compute every quality metric (always done for .vtu output, where they "
            "become cell data); otherwise the scaled Jacobian alone"};
const Option kJson{.name = "json", .type = Type::Output, .meta = "FILE",
                   .help = "also write the summary as JSON (keys in docs/cli.md)"};
const Option kHexOut{.name = "output", .type = Type::Output, .meta = "OUT",
                     .help = "the hex mesh to write", .values = ".vtu|.msh|.tth",
                     .required = true};

const Register reg_mesh(Command{
    .name = "mesh",
    .summary = "a closed surface -> TetGen tets -> 4 hexes per tet, smoothed",
    .args = {{"INPUT", Type::Input,
              "the surface; it must bound a solid (closed, manifold, no "
              "self-intersections)",
              ".stl|.off"}},
    .options =
        {kHexOut,
         {.name = "max-volume", .type = Type::Real, .meta = "V",
          .help = "largest tet volume (TetGen -a); without it or --edge-size, no bound",
          .min = 0, .min_open = true},
         {.name = "edge-size", .type = Type::Real, .meta = "H",
          .help = "target tet edge length: the volume bound H^3/(6 sqrt 2) of a "
                  "regular tet of edge H",
          .min = 0, .min_open = true},
         {.name = "radius-edge", .type = Type::Real, .meta = "Q",
          .help = "TetGen's quality bound on the radius-edge ratio (-q); 0 turns "
                  "quality meshing off",
          .def = "1.2", .min = 1, .zero_off = true},
         {.name = "min-dihedral", .type = Type::Real, .meta = "DEG",
          .help = "smallest dihedral angle of the quality bound (-q/DEG); 0 = TetGen's own",
          .def = "0", .min = 0, .max = 70, .max_open = true},
         // 140, not TetGen's 165: the smoothed hexes' quality depends on
         // the tets' largest angles (docs/cli.md, docs/smoothing.md)
         {.name = "max-dihedral", .type = Type::Real, .meta = "DEG",
          .help = "largest dihedral angle TetGen's optimisation works towards "
                  "(-o/DEG); 0 = TetGen's own target, 165",
          .def = "140", .min = 70.6, .max = 180, .min_open = true,
          .max_open = true, .zero_off = true},
         {.name = "tets", .type = Type::Output, .meta = "TETS",
          .help = "also write TetGen's tets", .values = ".vtu|.msh"},
         kCentroid,
         {.name = "smooth", .type = Type::Choice, .meta = "METHOD",
          .help = "smoothing method (see tthex smooth)", .def = "opt",
          .values = "opt|cond|iso|skew|ar|thesis"},
         {.name = "iterations", .type = Type::Int, .meta = "N",
          .help = "smoothing sweeps", .def = "15", .min = 0, .max = 100000},
         {.name = "no-smooth",
          .help = "keep the raw dicing (every hex convex with planar faces)"},
         kJson,
         kQuality,
         kDropTransitionsOption,
         {.name = "verbose", .help = "show TetGen's own output"}},
    .exclusive = {{"max-volume", "edge-size"},
                  {"no-smooth", "smooth"},
                  {"no-smooth", "iterations"}},
    .notes = "TetGen's switches: -pz[q<Q>[/<MIN>]][a<V>]O2[o/<MAX>]Q with Q = "
             "--radius-edge (no q when 0), MIN = --min-dihedral (when > 0), V = the "
             "volume bound (--max-volume, or --edge-size's), MAX = --max-dihedral (when "
             "> 0); V instead of the last Q with --verbose. When TetGen's optimisation "
             "leaves a tet above the volume bound, TetGen runs again with a smaller "
             "a<V>, at last without O2. The summary and the JSON key tetgen_switches "
             "give the switches as passed.",
    .run = run_mesh});

const Register reg_dice(Command{
    .name = "dice",
    .summary = "a tet mesh made elsewhere -> 4 hexes per tet (no smoothing)",
    .args = {{"TETS", Type::Input,
              "the tets (every one positive and non-flat; .node/.ele: either file of "
              "the pair)",
              kTetFormats}},
    .options = {kHexOut, kCentroid,
                {.name = "repair",
                 .help = "fix what can be fixed without changing the domain "
                         "(duplicate or unused nodes, inverted tets, ...) instead "
                         "of refusing it"},
                {.name = "check",
                 .help = "also build the half-face adjacency and run the "
                         "topology check (as mesh always does)"},
                kQuality, kDropTransitionsOption, kJson},
    .run = run_dice});

}  // namespace

}  // namespace tthex::cli
