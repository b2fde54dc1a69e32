// tthex quality: element quality report of a hex or tet mesh file.
#include "core/error.h"
#include "core/file_io.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/quality/report.h"
#include "tools/cli.h"

#include <chrono>
#include <cstdio>
#include <string>

namespace tthex::cli {

namespace {

std::string summary_json(const QualitySummary& s, const std::string& in,
                         double seconds) {
  Json j;
  j.add("input", in)
      .add("kind", s.tets ? "tets" : "hexes")
      .add("elements", s.elements);
  Json metrics;
  for (const auto& m : s.metrics) {
    Json e;
    e.add("min", m.min).add("mean", m.mean).add("max", m.max);
    if (m.has_range) {
      Json r;
      r.add("lo", m.range.lo)
          .add("hi", m.range.hi)
          .add("lo_open", m.range.lo_open)
          .add("hi_open", m.range.hi_open)
          .add("source", m.range.source);
      e.add_raw("acceptable", r.str(6))
          .add("outside", m.outside)
          .add("outside_pct", m.outside_pct);
    }
    metrics.add_raw(m.name, e.str(4));
  }
  j.add_raw("metrics", metrics.str(2));
  j.add("inverted", s.inverted).add("inverted_pct", s.inverted_pct);
  if (!s.tets) {
    j.add("dp_nonpositive", s.dp_nonpositive)
        .add("dp_nonpositive_pct", s.dp_nonpositive_pct)
        .add("aspect_ratio_over_2_5", s.aspect_out)
        .add("skew_outside_45_135", s.skew_out);
  }
  std::string worst = "[";
  for (std::size_t i = 0; i < s.worst.size(); ++i) {
    const WorstCell& w = s.worst[i];
    Json e;
    e.add("id", static_cast<long long>(w.id))
        .add("scaled_jacobian", w.scaled_jacobian);
    char c[128];
    std::snprintf(c, sizeof c, "[%.17g, %.17g, %.17g]", w.centroid.x(),
                  w.centroid.y(), w.centroid.z());
    e.add_raw("centroid", c);
    worst += (i ? ", " : "") + e.str(4);
  }
  j.add_raw("worst_scaled_jacobian", worst + "]");
  j.add("seconds", seconds);
  return j.str() + "\n";
}

int run(const Args& a) {
  const std::string in = a.positional[0];
  const QualityOptions opt{.threads =
                               static_cast<unsigned>(a.integer("threads"))};
  Outputs files;

  // a tet file's own element ids name its elements (docs/formats.md)
  MeshFile f;
  std::vector<std::int64_t> tet_ids;
  if (is_tet_file_extension(extension(in))) {
    TetFile t = read_tet_file(in);
    if (t.tets.empty()) {
      f = read_mesh(in);  // a hex deck, or the refusal naming what is read
    } else {
      f.tets = to_tet_mesh(t);
      tet_ids = std::move(t.tet_ids);
    }
  } else {
    f = read_mesh(in);
  }
  const auto t0 = std::chrono::steady_clock::now();
  QualitySummary s;
  if (f.hexes) {
    const auto q = compute_quality(*f.hexes, opt);
    s = summarize(*f.hexes, q);
    if (a.has("cells"))
      files.write(a.text("cells"),
                  [&](const std::string& tmp) { write_quality_csv(tmp, q); });
  } else if (f.tets) {
    const auto q = compute_quality(*f.tets, opt);
    s = summarize(*f.tets, q);
    if (!tet_ids.empty())
      for (auto& w : s.worst) w.id = tet_ids[w.row];
    if (a.has("cells"))
      files.write(a.text("cells"), [&](const std::string& tmp) {
        write_quality_csv(tmp, q, tet_ids.empty() ? nullptr : &tet_ids);
      });
  } else {
    throw InvalidInput(in + ": no hexahedra or tetrahedra");
  }
  const double sec =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();

  std::printf("%s\n%s\n%s", in.c_str(), format_summary(s).c_str(),
              format_histograms(s).c_str());
  if (a.has("plot")) files.text(a.text("plot"), histogram_svg(s, in));
  if (a.has("json")) files.text(a.text("json"), summary_json(s, in, sec));
  files.commit();
  return kExitOk;
}

const Register reg(Command{
    .name = "quality",
    .summary =
        "element quality of a hex or tet mesh: Verdict's and the thesis's "
        "metrics, histograms, the worst elements",
    .args = {{"FILE", Type::Input, "a hex or tet mesh", kMeshFormats}},
    .options =
        {{.name = "json",
          .type = Type::Output,
          .meta = "FILE",
          .help = "also write the report as JSON (keys in docs/cli.md)"},
         {.name = "cells",
          .type = Type::Output,
          .meta = "FILE",
          .help =
              "also write one CSV row of metrics per element, in file order",
          .values = ".csv"},
         {.name = "plot",
          .type = Type::Output,
          .meta = "FILE",
          .help = "also write the histograms as an SVG plot",
          .values = ".svg"},
         {.name = "threads",
          .type = Type::Int,
          .meta = "N",
          .help = "worker threads; 0 = every hardware thread",
          .def = "0",
          .min = 0,
          .max = 1024}},
    .run = run});

}  // namespace

}  // namespace tthex::cli
