#include "core/tet_mesh.h"

#include <algorithm>
#include <cstdint>

namespace tthex {

Scalar TetMesh::volume(TetId t) const {
  const auto& c = tets_[t.idx()];
  return tet_volume(points_[c[0].idx()], points_[c[1].idx()],
                    points_[c[2].idx()], points_[c[3].idx()]);
}

Scalar TetMesh::total_volume() const {
  // Kahan-compensated sum: the dicing invariant compares to 1e-12.
  Scalar s = 0, comp = 0;
  for (std::size_t t = 0; t < tets_.size(); ++t) {
    const Scalar y = volume(TetId(t)) - comp;
    const Scalar u = s + y;
    comp = (u - s) - y;
    s = u;
  }
  return s;
}

std::vector<std::array<NodeId, 2>> tet_edges(const TetMesh& m) {
  // one 64-bit key per (tet, edge), sorted: no hash table for 6 keys a tet
  std::vector<std::uint64_t> keys;
  keys.reserve(6 * m.num_tets());
  for (const TetCorners& c : m.tets())
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const std::uint64_t a = c[i].idx(), b = c[j].idx();
        keys.push_back(std::min(a, b) << 32 | std::max(a, b));
      }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::array<NodeId, 2>> edges;
  edges.reserve(keys.size());
  for (const std::uint64_t k : keys)
    edges.push_back({NodeId(static_cast<std::size_t>(k >> 32)),
                     NodeId(static_cast<std::size_t>(k & 0xffffffffu))});
  return edges;
}

}  // namespace tthex
