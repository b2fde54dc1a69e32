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

int run(int argc, char** argv) {
  const Args a = parse(argc, argv, 2,
                       {"output", "method", "iterations", "weight", "json",
                        "threads", "polish", "joint", "joint-target"},
                       {"no-slide"});
  if (a.positional.size() != 1 || !a.has("output"))
    throw InvalidInput(
        "usage: tthex smooth IN -o OUT [--method opt|cond|iso|skew|ar|thesis] "
        "[--iterations N] [--polish N] [--joint N] [--joint-target SJ] "
        "[--weight W] [--threads N] [--no-slide] [--json OUT]");
  const std::string in = a.positional[0], out = a.get("output");
  SmoothOptions opt;
  opt.method = parse_smooth_method(a.get("method", "opt"));
  const long it = a.integer("iterations", opt.iterations);
  if (it < 0 || it > 100000) throw InvalidInput("--iterations: must be in 0..100000");
  opt.iterations = static_cast<int>(it);
  opt.weight = a.number("weight", opt.weight);
  if (!(opt.weight >= 0 && opt.weight <= 1))
    throw InvalidInput("--weight: must be in [0, 1]");
  const long th = a.integer("threads", 0);
  if (th < 0) throw InvalidInput("--threads: must be >= 0");
  opt.threads = static_cast<unsigned>(th);
  opt.boundary_slide = !a.has("no-slide");
  const long po = a.integer("polish", opt.polish_sweeps);
  if (po < 0 || po > 100000) throw InvalidInput("--polish: must be in 0..100000");
  opt.polish_sweeps = static_cast<int>(po);
  const long jn = a.integer("joint", static_cast<long>(opt.joint_patches));
  if (jn < 0 || jn > 100000000) throw InvalidInput("--joint: must be in 0..100000000");
  opt.joint_patches = static_cast<std::size_t>(jn);
  opt.joint_target = a.number("joint-target", opt.joint_target);
  if (!(opt.joint_target > -1 && opt.joint_target <= 1))
    throw InvalidInput("--joint-target: must be in (-1, 1]");

  HexMesh m = read_hex_mesh(in);
  const SmoothReport r = smooth(m, opt);
  write_hex_mesh(m, out);
  std::printf("tthex smooth %s -> %s\n%s", in.c_str(), out.c_str(),
              format_smooth_report(r).c_str());
  if (a.has("json")) {
    Json j;
    j.add("input", in).add("output", out)
        .add("method", std::string(to_string(r.method)))
        .add("iterations", opt.iterations).add("weight", opt.weight)
        .add("sweeps", r.sweeps).add("polish_passes", r.polish_sweeps)
        .add("polish_node_visits", r.polish_nodes)
        .add("joint_patches", r.joint_patches)
        .add("joint_improved", r.joint_improved)
        .add("joint_locked", r.joint_locked).add("joint_seconds", r.joint_seconds)
        .add("moves_tried", r.moves_tried)
        .add("accepted", r.accepted).add("reverted", r.reverted)
        .add("boundary_rejected", r.boundary_rejected)
        .add("interior_nodes", r.interior_nodes)
        .add("plane_nodes", r.plane_nodes).add("line_nodes", r.line_nodes)
        .add("fixed_nodes", r.fixed_nodes)
        .add("hanging_nodes", r.hanging_nodes).add("colours", r.colours)
        .add("volume_change", r.volume_change)
        .add("volume_change_rel", r.volume_change_rel)
        .add("seconds", r.seconds).add("sweep_seconds", r.sweep_seconds);
    add_quality(j, "before", r.before);
    add_quality(j, "after", r.after);
    write_text(a.get("json"), j.str() + "\n");
  }
  return 0;
}

const Register reg("smooth", run,
                   "smooth IN -o OUT [--method opt|cond|iso|skew|ar|thesis] "
                   "[--iterations N] [--polish N] [--joint N] "
                   "[--joint-target SJ] [--weight W] [--threads N] [--no-slide] "
                   "[--json OUT]   smooth a hex mesh; no element is ever "
                   "inverted and the boundary stays where it is");

}  // namespace

}  // namespace tthex::cli
