// tthex coarsen: selective 2-element h-coarsening (thesis chapter 4).
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "core/region.h"
#include "hexmesh/coarsen/driver.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/quality/metrics.h"
#include "tools/cli.h"
#include "tools/summary.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <sstream>

namespace tthex::cli {

namespace {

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
    const std::vector<NodeId> in = nodes_in(m, parse_region(r));
    nodes.insert(nodes.end(), in.begin(), in.end());
  }
  if (a.has("all"))
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) nodes.emplace_back(v);
  return nodes;
}

int run(int argc, char** argv) {
  const Args a = parse(argc, argv, 2,
                       {"output", "node", "nodes", "region", "passes", "log", "json", "min-quality"},
                       {"all", "no-shift", "first-pair"});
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
  CoarsenRunOptions ro;
  ro.coarsen.shift = !a.has("no-shift");
  ro.coarsen.best_pair = !a.has("first-pair");
  ro.coarsen.min_scaled_jacobian =
      a.number("min-quality", ro.coarsen.min_scaled_jacobian);
  ro.passes = passes;
  std::unique_ptr<AtomicWriter> log;
  if (a.has("log")) log = std::make_unique<AtomicWriter>(a.get("log"));
  if (log) ro.on_attempt = [&log](const CoarsenAttempt& at) { *log << to_json(at) << '\n'; };
  Timer tc;
  const CoarsenRun run = coarsen_nodes(m, nodes, ro);
  const std::size_t merged = run.merged, refused = run.refused;
  sum.stage("coarsen", tc.seconds(),
            std::to_string(merged) + " merged, " + std::to_string(refused) + " refused");
  const TopologyReport r = check_topology(m);
  if (!r.ok()) throw TopologyError("coarsened mesh failed its check: " + r.problems[0]);
  Timer tw;
  write_hex_mesh(m, out);
  sum.stage("write", tw.seconds(), out);
  if (log) log->commit();
  std::printf("  hexes %zu -> %zu, nodes %zu -> %zu, merged %zu, refused %zu\n", cells0,
              m.num_cells(), nodes0, m.num_nodes(), merged, refused);
  Json jr;
  for (const auto& [rule, n] : run.refused_by) {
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
  const RegionQuality& rq = run.region;
  if (merged)
    std::printf("  coarsened region: %zu -> %zu hexes, scaled Jacobian min %.4g -> %.4g, mean %.4g -> %.4g\n",
                rq.hexes_before, rq.hexes_after, rq.min_before, rq.min_after, rq.mean_before,
                rq.mean_after);
  if (a.has("json")) {
    Json jreg;
    jreg.add("hexes_before", rq.hexes_before).add("hexes_after", rq.hexes_after)
        .add("scaled_jacobian_min_before", rq.min_before)
        .add("scaled_jacobian_min_after", rq.min_after)
        .add("scaled_jacobian_mean_before", rq.mean_before)
        .add("scaled_jacobian_mean_after", rq.mean_after);
    sum.json().add_raw("region", jreg.str(2));
    sum.json().add("input", in).add("hexes_before", cells0).add("hexes", m.num_cells())
        .add("nodes_before", nodes0).add("nodes", m.num_nodes()).add("merged", merged)
        .add("refused", refused).add_raw("refused_by", jr.str(2))
        .add("scaled_jacobian_min", mn).add("scaled_jacobian_mean", mean)
        .add("inverted", r.inverted).add("boundary_area", run.boundary_area)
        .add("output", out);
    sum.write_json(a.get("json"));
  }
  return 0;
}

const Register reg("coarsen", run,
                   "coarsen IN -o OUT (--node ID ... | --nodes FILE | --region box:x0,y0,z0,x1,y1,z1 | "
                   "--region sphere:x,y,z,r | --all) [--passes N] [--log LOG.jsonl] [--no-shift] "
                   "[--first-pair] [--min-quality SJ] [--json OUT]");

}  // namespace

}  // namespace tthex::cli
