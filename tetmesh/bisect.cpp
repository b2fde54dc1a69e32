// tthex -- longest-edge bisection of the tets above a volume bound.
#include "tetmesh/bisect.h"

#include "core/error.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tthex {

namespace {

// tet_edge_key() packed into one word, for hashing.
std::uint64_t edge_id(const TetCorners& c, int le) {
  const auto [a, b] = tet_edge_key(c, le);
  return (std::uint64_t{a} << 32) | b;
}

// The local edge of t that is longest (the first of equal ones).
int longest_edge(const TetMesh& m, const TetCorners& t) {
  int best = 0;
  double len = -1;
  for (int e = 0; e < 6; ++e) {
    const double l =
        (m.point(t[kTetEdge[e][0]]) - m.point(t[kTetEdge[e][1]])).squaredNorm();
    if (l > len) {
      len = l;
      best = e;
    }
  }
  return best;
}

// The tets over the bound, largest first (ties by id).
std::vector<std::uint32_t> oversized(const TetMesh& m, double bound) {
  std::vector<std::uint32_t> over;
  std::vector<double> vol(m.num_tets());
  for (std::size_t t = 0; t < m.num_tets(); ++t) {
    vol[t] = m.volume(TetId(t));
    if (vol[t] > bound) over.push_back(static_cast<std::uint32_t>(t));
  }
  std::stable_sort(
      over.begin(), over.end(),
      [&](std::uint32_t a, std::uint32_t b) { return vol[a] > vol[b]; });
  return over;
}

// One pass: picks the longest edges of the oversized tets, no two in one tet,
// and splits them. Returns the number of edges split.
std::size_t bisect_pass(TetMesh& m, const std::vector<std::uint32_t>& over,
                        BisectStats& st) {
  // the tets around each candidate edge, in one sweep over the mesh
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> ring;
  std::vector<std::uint64_t> want(over.size());
  for (std::size_t i = 0; i < over.size(); ++i) {
    const TetCorners& t = m.tet(TetId(over[i]));
    want[i] = edge_id(t, longest_edge(m, t));
    ring.try_emplace(want[i]);
  }
  for (std::size_t t = 0; t < m.num_tets(); ++t) {
    const TetCorners& c = m.tet(TetId(t));
    for (int e = 0; e < 6; ++e)
      if (auto it = ring.find(edge_id(c, e)); it != ring.end())
        it->second.push_back(static_cast<std::uint32_t>(t));
  }
  std::vector<std::uint8_t> used(m.num_tets(), 0);
  std::size_t split = 0;
  for (const std::uint64_t key : want) {
    const std::vector<std::uint32_t>& around = ring[key];
    if (std::any_of(around.begin(), around.end(),
                    [&](std::uint32_t t) { return used[t] != 0; }))
      continue;  // shares a tet with an edge split in this pass: next pass
    for (std::uint32_t t : around) used[t] = 1;
    const NodeId a(static_cast<std::uint32_t>(key >> 32));
    const NodeId b(static_cast<std::uint32_t>(key & 0xffffffffu));
    const NodeId mid = m.add_node(0.5 * (m.point(a) + m.point(b)));
    for (std::uint32_t t : around) {
      // each half replaces one end by the midpoint: same orientation
      TetCorners lo = m.tet(TetId(t)), hi = lo;
      std::replace(lo.begin(), lo.end(), b, mid);
      std::replace(hi.begin(), hi.end(), a, mid);
      m.set_tet(TetId(t), lo);
      m.add_tet(hi, m.material(TetId(t)));
      ++st.added;
    }
    ++split;
  }
  st.edges += split;
  return split;
}

}  // namespace

BisectStats bisect_oversized(TetMesh& m, const BisectOptions& opt) {
  if (!(opt.max_volume > 0))
    throw InvalidInput("bisect_oversized: max_volume must be > 0");
  if (opt.max_passes < 1)
    throw InvalidInput("bisect_oversized: max_passes must be >= 1");
  BisectStats st;
  for (;; ++st.passes) {
    const std::vector<std::uint32_t> over = oversized(m, opt.max_volume);
    if (st.passes == 0) st.over = over.size();
    if (over.empty()) {
      st.met = true;
      return st;
    }
    if (st.passes == opt.max_passes || bisect_pass(m, over, st) == 0) return st;
  }
}

}  // namespace tthex
