// tthex coarsen: selective 2-element h-coarsening (thesis chapter 4).
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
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
    throw InvalidInput(where + ": node " + s +
                       " does not exist (the mesh has " +
                       std::to_string(m.num_nodes()) + " nodes)");
  return NodeId(id - 1);
}

//! The nodes to try, in order. A region that selects no node is refused: it
//! is a mistake in the region, and "0 merged" would hide it.
std::vector<NodeId> select_nodes(const Args& a,
                                 const std::vector<Region>& regions,
                                 const HexMesh& m) {
  std::vector<NodeId> nodes;
  for (const auto& s : a.all("node"))
    nodes.push_back(parse_node(s, "--node", m));
  if (a.has("nodes")) {
    const std::string path = a.text("nodes");
    std::stringstream ss(read_file(path));
    std::string line;
    int ln = 0;
    const std::size_t before = nodes.size();
    while (std::getline(ss, line)) {
      ++ln;
      if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
      std::stringstream ls(line);
      std::string tok;
      while (ls >> tok)
        nodes.push_back(
            parse_node(tok, path + ": line " + std::to_string(ln), m));
    }
    if (nodes.size() == before) throw InvalidInput(path + ": lists no node");
  }
  const std::vector<NodeId> in = nodes_in_regions(m, regions, a.all("region"),
                                                  "--region", a.positional[0]);
  nodes.insert(nodes.end(), in.begin(), in.end());
  if (a.has("all"))
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) nodes.emplace_back(v);
  return nodes;
}

int run(const Args& a) {
  const std::string in = a.positional[0], out = a.text("output");
  const bool goal = a.has("target-ratio") || a.has("target-hexes");
  // with a goal, passes go on until it (or no progress) unless limited
  const long passes = a.has("passes") ? static_cast<long>(a.integer("passes"))
                      : goal          ? 1000
                                      : 1;
  std::vector<Region> regions;
  for (const auto& r : a.all("region")) regions.push_back(parse_region(r));
  Outputs files;
  Summary sum;
  std::printf("tthex coarsen %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  HexMesh m = read_hex_mesh(in);
  const std::size_t cells0 = m.num_cells(), nodes0 = m.num_nodes();
  sum.stage(
      "read", t.seconds(),
      std::to_string(cells0) + " hexes, " + std::to_string(nodes0) + " nodes");
  const std::vector<NodeId> nodes = select_nodes(a, regions, m);
  CoarsenRunOptions ro;
  ro.coarsen.shift = !a.has("no-shift");
  ro.coarsen.best_pair = !a.has("first-pair");
  ro.coarsen.max_cells = std::stoi(a.text("n"));
  if (a.has("min-quality"))
    ro.coarsen.min_scaled_jacobian = a.real("min-quality");
  if (a.has("repair-margin"))
    ro.coarsen.repair_margin = a.real("repair-margin");
  if (a.has("no-repair")) ro.coarsen.repair_margin = 0;
  ro.passes = passes;
  if (a.has("target-ratio")) {
    ro.target_ratio = a.real("target-ratio");
    ro.regions = regions;
  }
  if (a.has("target-hexes"))
    ro.target_hexes = static_cast<std::size_t>(a.integer("target-hexes"));
  for (const auto& k : a.all("keep"))
    ro.keep.push_back(tthex::parse_region(k, "--keep"));
  std::unique_ptr<AtomicWriter> log;
  if (a.has("log"))
    log = std::make_unique<AtomicWriter>(files.stage(a.text("log")));
  if (log)
    ro.on_attempt = [&log](const CoarsenAttempt& at) {
      *log << to_json(at) << '\n';
    };
  Timer tc;
  TopologyReport r;  // the result's check_topology()
  const CoarsenRun run = coarsen_checked(m, nodes, ro, in, &r);
  const std::size_t merged = run.merged, refused = run.refused;
  const auto& rules = run.refused_by;
  const double tc_seconds = tc.seconds();
  sum.stage("coarsen", tc_seconds,
            std::to_string(merged) + " merged, " + std::to_string(refused) +
                " refused");
  Timer tw;
  const WriteOptions wo = write_options(a);
  files.write(out, [&](const std::string& tmp) { write_hex_mesh(m, tmp, wo); });
  sum.stage("write", tw.seconds(), out);
  if (log) log->commit();
  std::printf("  hexes %zu -> %zu, nodes %zu -> %zu, merged %zu, refused %zu\n",
              cells0, m.num_cells(), nodes0, m.num_nodes(), merged, refused);
  std::printf("  %ld pass%s, stopped by %s", run.passes,
              run.passes == 1 ? "" : "es", run.stopped.c_str());
  if (goal)
    std::printf(" (%s hexes %zu -> %zu)",
                ro.regions.empty() ? "mesh" : "region", run.goal_hexes_before,
                run.goal_hexes_after);
  std::printf("\n");
  Json jr;
  int width = 0;  // the longest rule name sets the column
  for (const auto& [rule, n] : rules)
    width = std::max(width, static_cast<int>(rule.size()));
  for (const auto& [rule, n] : rules) {
    std::printf("    refused by %-*s %8zu\n", width, rule.c_str(), n);
    jr.add(rule, n);
  }
  Json jb;
  for (const auto& [rule, n] : run.block_refused_by) jb.add(rule, n);
  const auto sj = compute_scaled_jacobian(m, {.threads = 0});
  double mn = 1, mean = 0;
  for (double x : sj) {
    mn = std::min(mn, x);
    mean += x;
  }
  if (!sj.empty()) mean /= static_cast<double>(sj.size());
  std::printf(
      "  scaled Jacobian min %.4g mean %.4g, inverted %zu (quality floor "
      "%.4g)\n",
      mn, mean, r.inverted, run.quality_floor);
  // the repairs' share of the coarsen stage, and the cost per attempt
  // without them (every node's attempt, with the block sweeps' refusals)
  std::size_t attempts = merged + refused;
  for (const auto& [rule, n] : run.block_refused_by) attempts += n;
  const double us = attempts ? 1e6 * (tc_seconds - run.repair_seconds) /
                                   static_cast<double>(attempts)
                             : 0.0;
  std::printf(
      "  repair smoothing: %zu near misses smoothed, %zu merged, %.3g s of "
      "the %.3g s; %.3g us per attempt without it\n",
      run.repairs_tried, run.repaired, run.repair_seconds, tc_seconds, us);
  const RegionQuality& rq = run.region;
  if (merged)
    std::printf(
        "  coarsened region: %zu -> %zu hexes, scaled Jacobian min %.4g -> "
        "%.4g, mean %.4g -> %.4g\n",
        rq.hexes_before, rq.hexes_after, rq.min_before, rq.min_after,
        rq.mean_before, rq.mean_after);
  if (a.has("json")) {
    Json jreg;
    jreg.add("hexes_before", rq.hexes_before)
        .add("hexes_after", rq.hexes_after)
        .add("scaled_jacobian_min_before", rq.min_before)
        .add("scaled_jacobian_min_after", rq.min_after)
        .add("scaled_jacobian_mean_before", rq.mean_before)
        .add("scaled_jacobian_mean_after", rq.mean_after);
    sum.json().add_raw("region", jreg.str(2));
    if (goal) {
      Json jg;
      jg.add("hexes_before", run.goal_hexes_before)
          .add("hexes_after", run.goal_hexes_after);
      if (a.has("target-ratio")) jg.add("target_ratio", ro.target_ratio);
      if (a.has("target-hexes")) jg.add("target_hexes", ro.target_hexes);
      sum.json().add_raw("goal", jg.str(2));
    }
    sum.json()
        .add("input", in)
        .add("hexes_before", cells0)
        .add("hexes", m.num_cells())
        .add("nodes_before", nodes0)
        .add("nodes", m.num_nodes())
        .add("merged", merged)
        .add("refused", refused)
        .add_raw("refused_by", jr.str(2))
        .add_raw("block_refused_by", jb.str(2))
        .add("scaled_jacobian_min", mn)
        .add("scaled_jacobian_mean", mean)
        .add("inverted", r.inverted)
        .add("boundary_area", run.boundary_area)
        .add("quality_floor", run.quality_floor)
        .add("repair_margin", ro.coarsen.repair_margin)
        .add("repairs_tried", run.repairs_tried)
        .add("repaired", run.repaired)
        .add("repair_seconds", run.repair_seconds)
        .add("us_per_attempt", us)
        .add("passes", static_cast<long long>(run.passes))
        .add("stopped", run.stopped)
        .add("output", out);
    sum.write_json(files, a.text("json"));
  }
  files.commit();
  return kExitOk;
}

const Register reg(Command{
    .name = "coarsen",
    .summary =
        "selective 2-element h-coarsening into 8- to 26-node transition hexes "
        "(docs/coarsening.md)",
    .args = {{"IN", Type::Input, "a hex mesh (transition elements included)",
              kHexFormats}},
    .options =
        {{.name = "output",
          .type = Type::Output,
          .meta = "OUT",
          .help = "the coarsened hex mesh",
          .values = ".vtu|.msh|.tth",
          .required = true},
         {.name = "node",
          .type = Type::Int,
          .meta = "ID",
          .help = "try to coarsen at this node (the file's node id)",
          .min = 1,
          .repeat = true},
         {.name = "nodes",
          .type = Type::Input,
          .meta = "FILE",
          .help = "try the node ids listed in FILE (whitespace-separated, # "
                  "comments)"},
         {.name = "region",
          .type = Type::Text,
          .meta = "SPEC",
          .help = "try every node inside box:x0,y0,z0,x1,y1,z1 or "
                  "sphere:x,y,z,r; a "
                  "region with no node inside is refused",
          .repeat = true},
         {.name = "all", .help = "try every node"},
         {.name = "passes",
          .type = Type::Int,
          .meta = "N",
          .help =
              "passes over the selected nodes at most (stops early when a pass "
              "merges nothing; default 1, or 1000 with a --target-*)",
          .min = 1,
          .max = 1000},
         {.name = "target-ratio",
          .type = Type::Real,
          .meta = "R",
          .help =
              "coarsen until the hexes whose centre is in the --region(s) (the "
              "whole mesh without one) are at most R times as many as before "
              "(0.5 leaves half), the quality floor or no progress stops it",
          .min = 0,
          .max = 1,
          .min_open = true},
         {.name = "target-hexes",
          .type = Type::Int,
          .meta = "N",
          .help = "coarsen until the whole mesh has at most N hexes (or the "
                  "floor or "
                  "no progress stops it)",
          .min = 1},
         {.name = "keep",
          .type = Type::Text,
          .meta = "SPEC",
          .help = "a region that stays fine (box:... or sphere:..., as "
                  "--region): no "
                  "hex with a corner inside is merged",
          .repeat = true},
         {.name = "min-quality",
          .type = Type::Real,
          .meta = "SJ",
          .help = "the parent and every reshaped neighbour must keep a scaled "
                  "Jacobian above SJ (0: only no negative corner; default: the "
                  "worse "
                  "of 0.2 and the input's own minimum, so merges keep what the "
                  "mesh had)",
          .min = 0,
          .max = 1,
          .max_open = true},
         {.name = "repair-margin",
          .type = Type::Real,
          .meta = "F",
          .help = "repair smoothing: a merge whose worst scaled Jacobian "
                  "misses the quality floor by less than F times the floor "
                  "(and is positive) is tried again with the interior nodes "
                  "around it smoothed, and rolled back if it still fails "
                  "(default 0.5; 0: no repair)",
          .min = 0,
          .max = 1},
         {.name = "no-repair",
          .help = "no repair smoothing (as --repair-margin 0)"},
         {.name = "n",
          .type = Type::Choice,
          .meta = "CELLS",
          .help = "the most hexes one merge takes: 8 tries the 2x2x2 block "
                  "around the "
                  "node, then its 2x2 blocks, then pairs; 4 starts at the 2x2 "
                  "blocks; 2 "
                  "merges pairs only (the thesis)",
          .def = "8",
          .values = "2|4|8"},
         {.name = "no-shift",
          .help = "leave hanging nodes where they are (by default they move to "
                  "their parent edge's midpoint or face's centre)"},
         {.name = "first-pair",
          .help =
              "merge the first legal pair in the thesis's order instead of the "
              "best one"},
         {.name = "log",
          .type = Type::Output,
          .meta = "FILE",
          .help = "also write one JSON line per attempt (docs/coarsening.md)"},
         kDropTransitionsOption,
         kAsciiOption,
         {.name = "json",
          .type = Type::Output,
          .meta = "FILE",
          .help = "also write the summary as JSON (keys in docs/cli.md)"}},
    .exclusive = {{"all", "node"},
                  {"all", "nodes"},
                  {"all", "region"},
                  {"target-ratio", "target-hexes"},
                  {"repair-margin", "no-repair"}},
    .one_of = {"node", "nodes", "region", "all"},
    .run = run});

}  // namespace

}  // namespace tthex::cli
