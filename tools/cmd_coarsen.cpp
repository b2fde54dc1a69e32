// tthex coarsen: selective 2-element h-coarsening (thesis chapter 4).
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "hexmesh/coarsen.h"
#include "hexmesh/mesh_io.h"
#include "hexmesh/quality.h"
#include "tools/cli.h"
#include "tools/summary.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <sstream>

namespace tthex::cli {

namespace {

std::vector<double> numbers(const std::string& what, const std::string& list,
                            std::size_t n) {
  std::vector<double> v;
  std::stringstream ss(list);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (tok.empty() || *end != '\0' || !std::isfinite(x))
      throw InvalidInput("--region " + what + ": not a number: '" + tok + "'");
    v.push_back(x);
  }
  if (v.size() != n)
    throw InvalidInput("--region " + what + ": needs " + std::to_string(n) +
                       " numbers, got " + std::to_string(v.size()));
  return v;
}

NodeId parse_node(const std::string& s, const std::string& where,
                  const HexMesh& m) {
  long long id = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), id);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw InvalidInput(where + ": not a node id: '" + s + "'");
  if (id < 1 || static_cast<std::size_t>(id) > m.num_node_slots() ||
      !m.is_alive(NodeId(id - 1)))
    throw InvalidInput(where + ": node " + s + " does not exist");
  return NodeId(id - 1);
}

std::vector<NodeId> select_nodes(const Args& a, const HexMesh& m) {
  std::vector<NodeId> nodes;
  for (const auto& s : a.all("node")) nodes.push_back(parse_node(s, "--node", m));
  if (a.has("nodes")) {
    const std::string path = a.get("nodes");
    std::stringstream ss(read_file(path));
    std::string line;
    int ln = 0;
    while (std::getline(ss, line)) {
      ++ln;
      if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
      std::stringstream ls(line);
      std::string tok;
      while (ls >> tok)
        nodes.push_back(parse_node(tok, path + ": line " + std::to_string(ln), m));
    }
  }
  for (const auto& r : a.all("region")) {
    const auto colon = r.find(':');
    const std::string kind = r.substr(0, colon);
    const std::string rest = colon == std::string::npos ? "" : r.substr(colon + 1);
    std::function<bool(const Point&)> inside;
    if (kind == "box") {
      const auto v = numbers("box", rest, 6);
      const Point lo(std::min(v[0], v[3]), std::min(v[1], v[4]), std::min(v[2], v[5]));
      const Point hi(std::max(v[0], v[3]), std::max(v[1], v[4]), std::max(v[2], v[5]));
      inside = [lo, hi](const Point& p) {
        return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
      };
    } else if (kind == "sphere") {
      const auto v = numbers("sphere", rest, 4);
      const Point c(v[0], v[1], v[2]);
      const double r2 = v[3] * v[3];
      inside = [c, r2](const Point& p) { return (p - c).squaredNorm() <= r2; };
    } else {
      throw InvalidInput("--region: expected box:x0,y0,z0,x1,y1,z1 or sphere:x,y,z,r, got '" + r + "'");
    }
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v)) && inside(m.point(NodeId(v)))) nodes.emplace_back(v);
  }
  if (a.has("all"))
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) nodes.emplace_back(v);
  return nodes;
}

int run(int argc, char** argv) {
  const Args a = parse(argc, argv, 2,
                       {"output", "node", "nodes", "region", "passes", "log", "json", "min-quality"},
                       {"all", "no-shift", "first-pair", "drop-transitions"});
  if (a.positional.size() != 1 || !a.has("output"))
    throw InvalidInput("usage: tthex coarsen IN -o OUT (--node ID ... | --nodes FILE | --region ... | --all)");
  if (!a.has("node") && !a.has("nodes") && !a.has("region") && !a.has("all"))
    throw InvalidInput("say where to coarsen: --node ID, --nodes FILE, --region or --all");
  const std::string in = a.positional[0], out = a.get("output");
  const long passes = a.integer("passes", 1);
  if (passes < 1) throw InvalidInput("--passes must be at least 1");
  {
    const std::string e = extension(out);
    if (e != ".vtu" && e != ".msh" && e != ".tth")
      throw InvalidInput(out + ": unknown output format '" + e + "' (use .vtu, .msh or .tth)");
  }
  Summary sum;
  std::printf("tthex coarsen %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  HexMesh m = read_hex_mesh(in);
  const std::size_t cells0 = m.num_cells(), nodes0 = m.num_nodes();
  sum.stage("read", t.seconds(), std::to_string(cells0) + " hexes, " +
                                     std::to_string(nodes0) + " nodes");
  const std::vector<NodeId> nodes = select_nodes(a, m);
  // quality of the coarsened region before (the merged cells and their face
  // neighbours in the input) and after (the parents and theirs)
  std::vector<double> sj0(m.num_cell_slots(), 0);
  {
    const auto v = compute_scaled_jacobian(m, {.threads = 0});
    std::size_t k = 0;
    for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
      if (m.is_alive(CellId(c))) sj0[c] = v[k++];
  }
  HexMesh input = m;
  if (!input.has_adjacency()) input.build_adjacency();
  // faces matched on one side only would pass for boundary
  if (const NonConformity nc = find_nonconforming_faces(input); nc.faces)
    throw TopologyError(in + ": non-conforming (" + std::to_string(nc.faces) +
                        " faces): " + nc.first + "; coarsening needs a conforming mesh");
  std::vector<CellId> merged_cells, parents;
  Timer tc;
  CoarsenOptions copt;
  copt.shift = !a.has("no-shift");
  copt.best_pair = !a.has("first-pair");
  copt.min_scaled_jacobian = a.number("min-quality", copt.min_scaled_jacobian);
  Coarsener co(m, copt);
  std::unique_ptr<AtomicWriter> log;
  if (a.has("log")) log = std::make_unique<AtomicWriter>(a.get("log"));
  std::size_t merged = 0, refused = 0;
  std::map<std::string, std::size_t> rules;
  Progress progress("coarsening", nodes.size() * static_cast<std::size_t>(passes));
  std::size_t done = 0;
  for (long pass = 0; pass < passes; ++pass) {
    std::size_t merged_this_pass = 0;
    for (NodeId v : nodes) {
      progress.tick(done++);
      if (!m.is_alive(v)) continue;  // removed as redundant by a merge
      const CoarsenAttempt at = co.coarsen_at(v);
      if (at.merged) {
        ++merged;
        ++merged_this_pass;
        for (CellId c : {at.a, at.b})
          if (c.idx() < input.num_cell_slots()) merged_cells.push_back(c);
        parents.push_back(at.a);
      } else {
        ++refused;
        ++rules[at.rule];
      }
      if (log) *log << to_json(at) << '\n';
    }
    if (merged_this_pass == 0) break;
  }
  progress.finish();
  sum.stage("coarsen", tc.seconds(),
            std::to_string(merged) + " merged, " + std::to_string(refused) + " refused");
  const TopologyReport r = check_topology(m);
  if (!r.ok()) throw TopologyError("coarsened mesh failed its check: " + r.problems[0]);
  Timer tw;
  WriteOptions wo;
  wo.drop_transitions = a.has("drop-transitions");
  write_hex_mesh(m, out, wo);
  sum.stage("write", tw.seconds(), out);
  if (log) log->commit();
  std::printf("  hexes %zu -> %zu, nodes %zu -> %zu, merged %zu, refused %zu\n", cells0,
              m.num_cells(), nodes0, m.num_nodes(), merged, refused);
  Json jr;
  for (const auto& [rule, n] : rules) {
    std::printf("    refused by %-40s %zu\n", rule.c_str(), n);
    jr.add(rule, n);
  }
  const auto sj = compute_scaled_jacobian(m, {.threads = 0});
  double mn = 1, mean = 0;
  for (double x : sj) {
    mn = std::min(mn, x);
    mean += x;
  }
  if (!sj.empty()) mean /= static_cast<double>(sj.size());
  std::printf("  scaled Jacobian min %.4g mean %.4g, inverted %zu\n", mn, mean, r.inverted);
  auto region = [](const HexMesh& mesh, std::vector<CellId> cells) {
    std::vector<CellId> r;
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    for (CellId c : cells) {
      if (!mesh.is_alive(c)) continue;
      r.push_back(c);
      for (int lf = 0; lf < 6; ++lf) {
        const HalfFaceId h = half_face(c, lf);
        if (mesh.opposite(h).is_valid()) r.push_back(cell_of(mesh.opposite(h)));
        if (const NcFace* nc = mesh.nc_face(h))
          for (int i = 0; i < nc->count; ++i) r.push_back(cell_of(nc->slaves[i]));
      }
    }
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    return r;
  };
  auto stats = [](const std::vector<double>& v) {
    double mn = v.empty() ? 0 : 1e300, me = 0;
    for (double x : v) {
      mn = std::min(mn, x);
      me += x;
    }
    return std::pair<double, double>(mn, v.empty() ? 0 : me / static_cast<double>(v.size()));
  };
  std::vector<double> before, after;
  for (CellId c : region(input, merged_cells)) before.push_back(sj0[c.idx()]);
  for (CellId c : region(m, parents)) after.push_back(hex_scaled_jacobian(m.cell_points(c)));
  const auto [b_min, b_mean] = stats(before);
  const auto [a_min, a_mean] = stats(after);
  if (merged)
    std::printf("  coarsened region: %zu -> %zu hexes, scaled Jacobian min %.4g -> %.4g, mean %.4g -> %.4g\n",
                before.size(), after.size(), b_min, a_min, b_mean, a_mean);
  if (a.has("json")) {
    Json jreg;
    jreg.add("hexes_before", before.size()).add("hexes_after", after.size())
        .add("scaled_jacobian_min_before", b_min).add("scaled_jacobian_min_after", a_min)
        .add("scaled_jacobian_mean_before", b_mean).add("scaled_jacobian_mean_after", a_mean);
    sum.json().add_raw("region", jreg.str(2));
    sum.json().add("input", in).add("hexes_before", cells0).add("hexes", m.num_cells())
        .add("nodes_before", nodes0).add("nodes", m.num_nodes()).add("merged", merged)
        .add("refused", refused).add_raw("refused_by", jr.str(2))
        .add("scaled_jacobian_min", mn).add("scaled_jacobian_mean", mean)
        .add("inverted", r.inverted).add("boundary_area", co.boundary_area())
        .add("output", out);
    sum.write_json(a.get("json"));
  }
  return 0;
}

const Register reg("coarsen", run,
                   "coarsen IN -o OUT (--node ID ... | --nodes FILE | --region box:x0,y0,z0,x1,y1,z1 | "
                   "--region sphere:x,y,z,r | --all) [--passes N] [--log LOG.jsonl] [--no-shift] "
                   "[--first-pair] [--min-quality SJ] [--drop-transitions] [--json OUT]");

}  // namespace

}  // namespace tthex::cli
