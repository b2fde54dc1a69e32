#include "hexmesh/dice.h"

#include "core/error.h"
#include "core/predicates.h"
#include "core/progress.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace tthex {

namespace {

// Local tet edges (i<j) and their index.
constexpr int kTetEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
constexpr int tet_edge(int i, int j) {
  if (i > j) std::swap(i, j);
  return i == 0 ? j - 1 : (i == 1 ? j + 1 : 5);
}
// Local face k is the face opposite to vertex k.
// Even permutations starting at each vertex.
constexpr int kEven[4][4] = {{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1},
                             {3, 2, 1, 0}};

//! Assigns ids to the distinct keys of a list of sorted vertex tuples,
//! bucketed by their first vertex (counting sort): linear time, no hashing.
//! key(i) returns {first, rest} with rest a 64-bit packing of the others.
template <class KeyFn>
std::uint32_t number_unique(std::size_t n_items, std::size_t n_vertices,
                            KeyFn key, std::vector<std::uint32_t>& id_out) {
  std::vector<std::uint32_t> offset(n_vertices + 1, 0);
  for (std::size_t i = 0; i < n_items; ++i) ++offset[key(i).first + 1];
  for (std::size_t v = 0; v < n_vertices; ++v) offset[v + 1] += offset[v];
  struct Entry {
    std::uint64_t rest;
    std::uint32_t item;
  };
  std::vector<Entry> bucket(n_items);
  {
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t i = 0; i < n_items; ++i) {
      const auto k = key(i);
      bucket[fill[k.first]++] = {k.second, static_cast<std::uint32_t>(i)};
    }
  }
  id_out.assign(n_items, 0);
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < n_vertices; ++v) {
    Entry* b = bucket.data() + offset[v];
    Entry* e = bucket.data() + offset[v + 1];
    std::sort(b, e, [](const Entry& x, const Entry& y) {
      return x.rest < y.rest;
    });
    for (Entry* p = b; p != e; ++p) {
      if (p == b || p->rest != (p - 1)->rest) ++next;
      id_out[p->item] = next - 1;
    }
  }
  return next;
}

}  // namespace

HexMesh dice(const TetMesh& tm, const DiceOptions& opt, DiceStats* stats) {
  const std::size_t nv = tm.num_nodes();
  const std::size_t nt = tm.num_tets();
  const auto& tets = tm.tets();
  const auto& pts = tm.points();

  // Validate: node ids and positive orientation (exact predicate).
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& c = tets[t];
    for (int i = 0; i < 4; ++i)
      if (!c[i].is_valid() || c[i].idx() >= nv)
        throw InvalidInput("tet " + std::to_string(t) +
                           " references missing node " +
                           std::to_string(c[i].idx()));
    const int o = orient3d(pts[c[0].idx()], pts[c[1].idx()], pts[c[2].idx()],
                           pts[c[3].idx()]);
    if (o <= 0)
      throw InvalidInput("tet " + std::to_string(t) +
                         (o == 0 ? " is flat (zero volume)"
                                 : " is inverted (negative volume)") +
                         "; repair the tet mesh before dicing");
  }

  // Unique edges and faces.
  std::vector<std::uint32_t> edge_id, face_id;
  const std::uint32_t ne = number_unique(
      nt * 6, nv,
      [&](std::size_t i) {
        const auto& c = tets[i / 6];
        const int le = static_cast<int>(i % 6);
        std::uint32_t a = c[kTetEdge[le][0]].idx(), b = c[kTetEdge[le][1]].idx();
        if (a > b) std::swap(a, b);
        return std::pair<std::uint32_t, std::uint64_t>(a, b);
      },
      edge_id);
  const std::uint32_t nf = number_unique(
      nt * 4, nv,
      [&](std::size_t i) {
        const auto& c = tets[i / 4];
        const int lf = static_cast<int>(i % 4);
        std::uint32_t v[3];
        int k = 0;
        for (int j = 0; j < 4; ++j)
          if (j != lf) v[k++] = c[j].idx();
        std::sort(v, v + 3);
        return std::pair<std::uint32_t, std::uint64_t>(
            v[0], (std::uint64_t(v[1]) << 32) | v[2]);
      },
      face_id);

  HexMesh hm;
  const std::size_t n_nodes = nv + ne + nf + nt;
  if (n_nodes >= NodeId::kInvalid || nt * 4 >= CellId::kInvalid)
    throw InvalidInput("tet mesh too large to dice (" + std::to_string(nt) +
                       " tets)");
  hm.reserve(n_nodes, nt * 4);
  for (std::size_t v = 0; v < nv; ++v) hm.add_node(pts[v]);
  // Node positions: first occurrence of each edge/face decides it (the
  // midpoint / centroid is the same from every tet, up to summation order;
  // we compute it once so shared nodes are exact).
  std::vector<Point> mid(ne + nf);
  std::vector<std::uint8_t> done(ne + nf, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& c = tets[t];
    for (int le = 0; le < 6; ++le) {
      const std::uint32_t e = edge_id[t * 6 + le];
      if (done[e]) continue;
      done[e] = 1;
      mid[e] = 0.5 * (pts[c[kTetEdge[le][0]].idx()] +
                      pts[c[kTetEdge[le][1]].idx()]);
    }
    for (int lf = 0; lf < 4; ++lf) {
      const std::uint32_t f = ne + face_id[t * 4 + lf];
      if (done[f]) continue;
      done[f] = 1;
      // sum in sorted-id order so every tet computes the same value
      std::uint32_t v[3];
      int k = 0;
      for (int j = 0; j < 4; ++j)
        if (j != lf) v[k++] = c[j].idx();
      std::sort(v, v + 3);
      mid[f] = (pts[v[0]] + pts[v[1]] + pts[v[2]]) / 3.0;
    }
  }
  for (const auto& p : mid) hm.add_node(p);
  std::vector<Point>().swap(mid);
  std::vector<std::uint8_t>().swap(done);
  const std::uint32_t first_edge = static_cast<std::uint32_t>(nv);
  const std::uint32_t first_face = first_edge + ne;
  const std::uint32_t first_cent = first_face + nf;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& c = tets[t];
    hm.add_node(0.25 * (pts[c[0].idx()] + pts[c[1].idx()] + pts[c[2].idx()] +
                        pts[c[3].idx()]));
  }

  Progress progress("dicing", nt);
  for (std::size_t t = 0; t < nt; ++t) {
    progress.tick(t);
    const auto& c = tets[t];
    const int mat = tm.material(TetId(t));
    auto E = [&](int i, int j) {
      return NodeId(first_edge + edge_id[t * 6 + tet_edge(i, j)]);
    };
    // face through i,j,k = local face opposite the 4th vertex
    auto F = [&](int i, int j, int k) {
      return NodeId(first_face + face_id[t * 4 + (6 - i - j - k)]);
    };
    const NodeId centroid(first_cent + t);
    for (int v = 0; v < 4; ++v) {
      const int a = kEven[v][0], b = kEven[v][1], cc = kEven[v][2],
                d = kEven[v][3];
      hm.add_hex({c[a], E(a, b), F(a, b, cc), E(a, cc), E(a, d), F(a, b, d),
                  centroid, F(a, cc, d)},
                 mat);
    }
  }
  progress.finish();
  hm.material_names() = tm.material_names();
  if (stats) *stats = {nv, ne, nf, nt};
  if (opt.build_adjacency) hm.build_adjacency();
  return hm;
}

}  // namespace tthex
