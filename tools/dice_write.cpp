// tthex CLI -- dicing a tet mesh into hexes, then smoothing, checking,
// measuring and writing them (tools/dice_write.h).
#include "tools/dice_write.h"

#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "hexmesh/quality/metrics.h"
#include "hexmesh/quality/report.h"
#include "hexmesh/smooth/smooth.h"

#include <algorithm>
#include <cstdio>

namespace tthex::cli {

std::string count(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what;
}

SjStats sj_stats(const std::vector<double>& sj) {
  SjStats q;
  if (sj.empty()) return q;
  q.min = q.max = sj[0];
  for (double x : sj) {
    q.min = std::min(q.min, x);
    q.max = std::max(q.max, x);
    q.mean += x;
  }
  q.mean /= static_cast<double>(sj.size());
  return q;
}

SjStats sj_stats(const HexMesh& m) {
  return sj_stats(compute_scaled_jacobian(m, {.threads = 0}));
}

void dice_and_write(const TetMesh& tets, const std::string& out, Outputs& files,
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
  StageQuality stages;
  if (opt.grade) stages.emplace_back("dice", sj_stats(hexes));
  if (!opt.smooth.empty()) {
    if (!hexes.has_adjacency()) hexes.build_adjacency();
    SmoothOptions so;
    so.method = parse_smooth_method(opt.smooth);
    so.iterations = opt.iterations;
    so.curved_slide_angle = opt.slide_curved;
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
        .add("smooth_mean_scaled_jacobian_before",
             sr.before.mean_scaled_jacobian)
        .add("smooth_volume_change_rel", sr.volume_change_rel)
        .add("smooth_classify_seconds", sr.classify_seconds)
        .add("smooth_sweeps_seconds", sr.iterate_seconds)
        .add("smooth_polish_seconds", sr.polish_seconds)
        .add("smooth_joint_seconds", sr.joint_seconds)
        .add("smooth_polish_passes", sr.polish_sweeps)
        .add("smooth_joint_patches", sr.joint_patches)
        .add("smooth_surface_cap", sr.surface_cap)
        .add("smooth_node_visits", sr.sweep_visits + sr.polish_nodes)
        .add("smooth_movable_nodes", sr.interior_nodes + sr.plane_nodes +
                                         sr.line_nodes + sr.surface_nodes +
                                         sr.curve_nodes)
        .add("smooth_curved_nodes", sr.surface_nodes + sr.curve_nodes);
    if (opt.grade)
      stages.emplace_back("smooth", SjStats{sr.after.min_scaled_jacobian,
                                            sr.after.mean_scaled_jacobian, 0});
  }
  if (opt.grade) opt.grade(hexes, stages);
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
  opt.inspect(hexes);
  // Every metric when asked (and then as .vtu cell data); otherwise the
  // scaled Jacobian alone (the fast path, and the one cell array of a .vtu:
  // 21 arrays made a 6M-hex file several GB) and the check's inverted count.
  Timer tq;
  const bool full = opt.full_quality;
  WriteOptions wo = opt.write;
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
    const std::vector<double> sjv =
        compute_scaled_jacobian(hexes, {.threads = 0});
    const SjStats q = sj_stats(sjv);
    const double mn = q.min, me = q.mean, mx = q.max;
    sum.stage("quality", tq.seconds(),
              "scaled Jacobian (--quality for all metrics)");
    std::printf("quality: %zu hexes, scaled Jacobian min %g mean %g max %g\n",
                sjv.size(), mn, me, mx);
    jq.add("scaled_jacobian_min", mn)
        .add("scaled_jacobian_mean", me)
        .add("scaled_jacobian_max", mx);
    if (extension(out) == ".vtu") wo.cell_fields = {{"scaled_jacobian", sjv}};
  }
  opt.gate();
  Timer tw;
  files.write(out,
              [&](const std::string& tmp) { write_hex_mesh(hexes, tmp, wo); });
  sum.stage("write", tw.seconds(), out);
  if (opt.finish) opt.finish(hexes);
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

}  // namespace tthex::cli
