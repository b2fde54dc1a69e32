// tthex info: what a surface or mesh file holds.
#include "core/error.h"
#include "core/file_io.h"
#include "core/predicates.h"
#include "hexmesh/io/mesh_io.h"
#include "surface/surface.h"
#include "tetmesh/tet_io.h"
#include "tetmesh/validate.h"
#include "tools/cli.h"

#include <cstdio>
#include <map>
#include <optional>
#include <string>

namespace tthex::cli {

namespace {

struct Box {
  Point lo = Point::Constant(std::numeric_limits<double>::infinity());
  Point hi = Point::Constant(-std::numeric_limits<double>::infinity());
  void add(const Point& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  [[nodiscard]] std::string json() const {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "[[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g]]", lo.x(),
                  lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    return buf;
  }
  void print() const {
    std::printf("  bounding box   (%g, %g, %g) - (%g, %g, %g)\n", lo.x(),
                lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
  }
};

std::string materials_json(const std::map<int, std::size_t>& mats) {
  std::string r = "{";
  bool first = true;
  for (const auto& [m, n] : mats) {
    r += (first ? "" : ", ") + json_quote(std::to_string(m)) + ": " +
         std::to_string(n);
    first = false;
  }
  return r + "}";
}

void print_materials(const std::map<int, std::size_t>& mats,
                     const std::map<int, std::string>& names) {
  for (const auto& [m, n] : mats) {
    auto it = names.find(m);
    std::printf("  material %-5d %zu elements%s%s\n", m, n,
                it == names.end() ? "" : "  ",
                it == names.end() ? "" : it->second.c_str());
  }
}

int run(const Args& a) {
  const std::string in = a.positional[0];
  const std::string ext = extension(in);
  Json j;
  j.add("input", in);
  std::printf("%s\n", in.c_str());
  if (ext == ".stl" || ext == ".off") {
    TriSurface s = read_surface(in);
    const SurfaceReport r = check_solid(s);
    Box b;
    for (const auto& p : s.points) b.add(p);
    std::printf("  surface        %zu triangles, %zu vertices\n",
                s.triangles.size(), s.points.size());
    b.print();
    std::printf("  solid          %s\n",
                r.ok() ? "yes (closed, manifold, no self-intersections)"
                       : r.describe().c_str());
    std::printf("  volume         %.10g\n  area           %.10g\n", r.volume,
                r.area);
    j.add("kind", "surface")
        .add("triangles", s.triangles.size())
        .add("vertices", s.points.size())
        .add_raw("bounding_box", b.json())
        .add("solid", r.ok())
        .add("border_edges", r.border_edges)
        .add("nonmanifold_edges", r.nonmanifold_edges)
        .add("nonmanifold_vertices", r.nonmanifold_vertices)
        .add("degenerate_triangles", r.degenerate_triangles)
        .add("self_intersections", r.self_intersections)
        .add("components", r.components)
        .add("volume", r.volume)
        .add("area", r.area);
  } else {
    std::optional<TetFile> tf;
    MeshFile f;
    if (is_tet_file_extension(ext)) {
      TetFile t = read_tet_file(in);
      if (t.tets.empty()) {
        f = read_mesh(in);  // a hex deck (tthex export's), or the refusal
                            // naming what is read
      } else {
        tf = std::move(t);
        f.tets = to_tet_mesh(*tf);
      }
    } else {
      f = read_mesh(in);
    }
    if (f.tets) {
      const TetMesh& t = *f.tets;
      Box b;
      for (const auto& p : t.points()) b.add(p);
      std::map<int, std::size_t> mats;
      for (std::size_t i = 0; i < t.num_tets(); ++i)
        ++mats[t.material(TetId(i))];
      TetCheckOptions opt;
      if (tf) {
        opt.tet_ids = &tf->tet_ids;
        opt.node_ids = &tf->node_ids;
      }
      const TetProblems r = check_tet_mesh(t, opt);
      std::printf("  tet mesh       %zu tets, %zu nodes%s%s\n", t.num_tets(),
                  t.num_nodes(), tf ? ", format " : "",
                  tf ? tf->format.c_str() : "");
      b.print();
      print_materials(mats, t.material_names());
      const std::vector<std::string>& warn = tf ? tf->warnings : f.warnings;
      for (const auto& w : warn)
        std::printf("  warning        %s\n", w.c_str());
      if (tf && tf->skipped_elements)
        std::printf("  skipped        %zu elements of other kinds\n",
                    tf->skipped_elements);
      std::printf(
          "  volume         %.10g\n  min norm. vol. %.4g (1 = regular tet)\n",
          t.total_volume(), r.min_normalized_volume);
      std::printf("  faces          %zu interior, %zu boundary\n",
                  r.interior_faces, r.boundary_faces);
      std::printf(
          "  problems       %zu inverted, %zu zero-volume, %zu slivers, "
          "%zu duplicate nodes, %zu unused nodes, %zu faces in >2 tets, "
          "%zu non-manifold nodes, %zu non-manifold edges, %zu parts\n",
          r.inverted.size(), r.zero_volume.size(), r.slivers.size(),
          r.duplicate_nodes.size(), r.unused_nodes.size(),
          r.overshared_faces.size(), r.nonmanifold_nodes.size(),
          r.nonmanifold_edges.size(), r.components);
      std::printf("  status         %s%s\n",
                  r.ok()             ? "ok"
                  : r.unrepairable() ? "refused: "
                                     : "repairable: ",
                  r.ok() ? "" : r.describe(opt).c_str());
      j.add("kind", "tets")
          .add("tets", t.num_tets())
          .add("nodes", t.num_nodes())
          .add_raw("bounding_box", b.json())
          .add_raw("materials", materials_json(mats))
          .add("volume", t.total_volume())
          .add("inverted", r.inverted.size())
          .add("flat", r.zero_volume.size())
          .add("zero_volume", r.zero_volume.size())
          .add("slivers", r.slivers.size())
          .add("min_normalized_volume", r.min_normalized_volume)
          .add("duplicate_nodes", r.duplicate_nodes.size())
          .add("unused_nodes", r.unused_nodes.size())
          .add("overshared_faces", r.overshared_faces.size())
          .add("nonmanifold_nodes", r.nonmanifold_nodes.size())
          .add("nonmanifold_edges", r.nonmanifold_edges.size())
          .add("components", r.components)
          .add("boundary_faces", r.boundary_faces)
          .add("interior_faces", r.interior_faces)
          .add("ok", r.ok())
          .add("repairable", !r.ok() && !r.unrepairable());
      if (tf)
        j.add("format", tf->format)
            .add("skipped_elements", tf->skipped_elements);
    } else {
      HexMesh& h = *f.hexes;
      h.build_adjacency();
      const TopologyReport r = check_topology(h);
      Box b;
      for (std::size_t v = 0; v < h.num_node_slots(); ++v)
        if (h.is_alive(NodeId(v))) b.add(h.point(NodeId(v)));
      std::map<int, std::size_t> mats;
      std::size_t transition = 0;
      double vol = 0, comp = 0;
      for (std::size_t c = 0; c < h.num_cell_slots(); ++c) {
        if (!h.is_alive(CellId(c))) continue;
        ++mats[h.material(CellId(c))];
        transition += h.is_transition(CellId(c));
        // Kahan sum: the dicing invariant is checked to 1e-12
        const double y = trilinear_volume(h.cell_points(CellId(c))) - comp;
        const double t = vol + y;
        comp = (t - vol) - y;
        vol = t;
      }
      std::printf("  hex mesh       %zu hexes (%zu transition), %zu nodes\n",
                  h.num_cells(), transition, h.num_nodes());
      b.print();
      print_materials(mats, h.material_names());
      // faces matched on one side only come first: they are what a lost
      // slot table looks like
      const std::string topo = r.ok() ? "ok"
                               : r.nonconforming_faces
                                   ? "non-conforming (" +
                                         std::to_string(r.nonconforming_faces) +
                                         " faces)"
                                   : r.problems[0];
      std::printf(
          "  volume         %.10g\n  faces          %zu interior, %zu "
          "boundary, %zu graded\n"
          "  inverted       %zu\n  topology       %s\n",
          vol, r.interior_faces, r.boundary_faces, r.graded_faces, r.inverted,
          topo.c_str());
      for (const auto& p : r.problems)
        if (p.rfind("non-conforming", 0) == 0)
          std::printf("                 %s\n", p.c_str());
      j.add("kind", "hexes")
          .add("hexes", h.num_cells())
          .add("transition", transition)
          .add("nodes", h.num_nodes())
          .add_raw("bounding_box", b.json())
          .add_raw("materials", materials_json(mats))
          .add("volume", vol)
          .add("interior_faces", r.interior_faces)
          .add("boundary_faces", r.boundary_faces)
          .add("graded_faces", r.graded_faces)
          .add("inverted", r.inverted)
          .add("nonconforming_faces", r.nonconforming_faces)
          .add("topology_ok", r.ok());
    }
  }
  if (a.has("json")) {
    Outputs files;
    files.text(a.text("json"), j.str() + "\n");
    files.commit();
  }
  return kExitOk;
}

const Register reg(Command{
    .name = "info",
    .summary =
        "what a surface or mesh file holds: counts, materials, bounding box, "
        "volume, problems",
    .args = {{"FILE", Type::Input,
              "a surface (.stl, .off), a tet mesh or a hex mesh", kAnyFormats}},
    .options = {{.name = "json",
                 .type = Type::Output,
                 .meta = "FILE",
                 .help =
                     "also write the report as JSON (keys in docs/cli.md)"}},
    .run = run});

}  // namespace

}  // namespace tthex::cli
