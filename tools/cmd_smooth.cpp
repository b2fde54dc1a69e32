// tthex smooth: smooth a hex mesh file (thesis smoothers or the optimiser).
#include "core/error.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/smooth/smooth.h"
#include "tools/cli.h"

#include <cstdio>
#include <string>

namespace tthex::cli {

namespace {

void add_quality(Json& j, const std::string& key, const SmoothQuality& q) {
  Json e;
  e.add("elements", q.elements)
      .add("scaled_jacobian_min", q.min_scaled_jacobian)
      .add("scaled_jacobian_mean", q.mean_scaled_jacobian)
      .add("scaled_jacobian_below_0_2", q.scaled_jacobian_below_0_2)
      .add("inverted", q.inverted)
      .add("dp_nonpositive", q.dp_nonpositive)
      .add("dp_nonpositive_pct", q.dp_nonpositive_pct)
      .add("outside_tolerance", q.outside_tolerance)
      .add("outside_tolerance_pct", q.outside_tolerance_pct)
      .add("volume", q.volume);
  j.add_raw(key, e.str(2));
}

int run(const Args& a) {
  const std::string in = a.positional[0], out = a.text("output");
  SmoothOptions opt;
  opt.method = parse_smooth_method(a.text("method"));
  opt.iterations = static_cast<int>(a.integer("iterations"));
  opt.weight = a.real("weight");
  opt.threads = static_cast<unsigned>(a.integer("threads"));
  opt.boundary_slide = !a.has("no-slide");
  opt.curved_slide_angle = a.real("slide-curved");
  if (a.has("no-slide") && a.has("slide-curved"))
    throw UsageError(
        "--no-slide keeps every boundary node fixed: drop "
        "--slide-curved");
  opt.polish_sweeps = static_cast<int>(a.integer("polish"));
  opt.full_sweeps = static_cast<int>(a.integer("full-sweeps"));
  opt.joint_patches = static_cast<std::size_t>(a.integer("joint"));
  opt.joint_target = a.real("joint-target");
  if (opt.method != SmoothMethod::opt)
    for (const char* o : {"polish", "joint", "joint-target"})
      if (a.has(o))
        throw UsageError(std::string("--") + o +
                         " is a step of --method opt only");
  if (a.has("full-sweeps") && opt.method != SmoothMethod::opt &&
      opt.method != SmoothMethod::cond)
    throw UsageError("--full-sweeps is a step of --method opt or cond only");
  if (a.has("weight") && opt.method != SmoothMethod::iso &&
      opt.method != SmoothMethod::thesis)
    throw UsageError(
        "--weight is eq 3.1's weight: --method iso or thesis only");
  Outputs files;

  HexMesh m = read_hex_mesh(in);
  if (!m.has_adjacency()) m.build_adjacency();
  // the finer side of a face matched on one side only is smoothed as boundary
  if (const NonConformity nc = find_nonconforming_faces(m); nc.faces)
    std::printf("warning: %s is non-conforming (%zu faces): %s\n", in.c_str(),
                nc.faces, nc.first.c_str());
  const SmoothReport r = smooth(m, opt);
  const WriteOptions wo = write_options(a);
  files.write(out, [&](const std::string& tmp) { write_hex_mesh(m, tmp, wo); });
  std::printf("tthex smooth %s -> %s\n%s", in.c_str(), out.c_str(),
              format_smooth_report(r).c_str());
  if (a.has("json")) {
    Json j;
    j.add("input", in)
        .add("output", out)
        .add("method", std::string(to_string(r.method)))
        .add("iterations", opt.iterations)
        .add("weight", opt.weight)
        .add("sweeps", r.sweeps)
        .add("polish_passes", r.polish_sweeps)
        .add("polish_node_visits", r.polish_nodes)
        .add("joint_patches", r.joint_patches)
        .add("joint_improved", r.joint_improved)
        .add("joint_locked", r.joint_locked)
        .add("joint_seconds", r.joint_seconds)
        .add("joint_capped", r.joint_capped)
        .add("joint_bad", r.joint_bad)
        .add("joint_work", r.joint_work)
        .add("sweep_work", r.sweep_work)
        .add("joint_budget_hit", r.joint_budget_hit)
        .add("sweep_node_visits", r.sweep_visits)
        .add("surface_cap", r.surface_cap)
        .add("moves_tried", r.moves_tried)
        .add("accepted", r.accepted)
        .add("reverted", r.reverted)
        .add("boundary_rejected", r.boundary_rejected)
        .add("interior_nodes", r.interior_nodes)
        .add("plane_nodes", r.plane_nodes)
        .add("line_nodes", r.line_nodes)
        .add("surface_nodes", r.surface_nodes)
        .add("curve_nodes", r.curve_nodes)
        .add("fixed_nodes", r.fixed_nodes)
        .add("hanging_nodes", r.hanging_nodes)
        .add("colours", r.colours)
        .add("volume_change", r.volume_change)
        .add("volume_change_rel", r.volume_change_rel)
        .add("seconds", r.seconds)
        .add("sweep_seconds", r.sweep_seconds);
    add_quality(j, "before", r.before);
    add_quality(j, "after", r.after);
    files.text(a.text("json"), j.str() + "\n");
  }
  files.commit();
  return kExitOk;
}

const Register reg(Command{
    .name = "smooth",
    .summary =
        "smooth a hex mesh; no element is ever inverted and the boundary stays "
        "where it is",
    .args = {{"IN", Type::Input, "a hex mesh", kHexFormats}},
    .options =
        {{.name = "output",
          .type = Type::Output,
          .meta = "OUT",
          .help = "the smoothed hex mesh",
          .values = ".vtu|.msh|.tth",
          .required = true},
         {.name = "method",
          .type = Type::Choice,
          .meta = "METHOD",
          .help =
              "opt = scaled-Jacobian optimisation, cond = condition number, "
              "iso = "
              "isoparametric eq 3.1, skew = Skew Rotate, ar = AR Fix, thesis = "
              "iso + skew + ar",
          .def = "opt",
          .values = "opt|cond|iso|skew|ar|thesis"},
         {.name = "iterations",
          .type = Type::Int,
          .meta = "N",
          .help =
              "sweeps over the nodes (a sweep that moves nothing ends early)",
          .def = "15",
          .min = 0,
          .max = 100000},
         {.name = "full-sweeps",
          .type = Type::Int,
          .meta = "N",
          .help = "opt, cond: sweeps over every node; the later ones visit "
                  "only the "
                  "nodes of the hexes under 0.4 and around far moves (N >= "
                  "--iterations: "
                  "every sweep visits every node)",
          .def = "7",
          .min = 0,
          .max = 100000},
         {.name = "polish",
          .type = Type::Int,
          .meta = "N",
          .help = "opt: node-by-node polish passes over the hexes under 0.35",
          .def = "20",
          .min = 0,
          .max = 100000},
         {.name = "joint",
          .type = Type::Int,
          .meta = "N",
          .help =
              "opt: hexes of the joint polish (all their movable corners moved "
              "together, worst first); 0 skips it",
          .def = "20000",
          .min = 0,
          .max = 100000000},
         {.name = "joint-target",
          .type = Type::Real,
          .meta = "SJ",
          .help = "opt: the joint polish takes the hexes whose scaled Jacobian "
                  "is under SJ",
          .def = "0.25",
          .min = -1,
          .max = 1,
          .min_open = true},
         {.name = "weight",
          .type = Type::Real,
          .meta = "W",
          .help =
              "iso, thesis: weight of eq 3.1 (0 = opposite corners, 1 = edge "
              "neighbours)",
          .def = "0.7",
          .min = 0,
          .max = 1},
         {.name = "threads",
          .type = Type::Int,
          .meta = "N",
          .help = "worker threads; 0 = every hardware thread (the result is "
                  "the same)",
          .def = "0",
          .min = 0,
          .max = 1024},
         {.name = "no-slide",
          .help = "keep every boundary node fixed (by default they slide "
                  "inside exactly "
                  "planar patches and along exactly straight edges)"},
         {.name = "slide-curved",
          .type = Type::Real,
          .meta = "DEG",
          .help =
              "boundary nodes on curved patches (no two of their faces "
              "turning by more than DEG) and on creases bending by at most "
              "DEG slide on their own initial faces / crease edges, so the "
              "boundary moves a little (0: they stay fixed and the boundary "
              "is unchanged)",
          .def = "0",
          .min = 0,
          .max = 90,
          .max_open = true},
         {.name = "json",
          .type = Type::Output,
          .meta = "FILE",
          .help = "also write the report as JSON (keys in docs/cli.md)"},
         kDropTransitionsOption,
         kAsciiOption},
    .run = run});

}  // namespace

}  // namespace tthex::cli
