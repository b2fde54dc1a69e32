// tthex view -- boundary faces, crinkle-clip faces, node facts.
#include "view/geometry.h"

#include "core/reference_hex.h"

#include <algorithm>
#include <limits>

namespace tthex::view {

namespace {

// Faces gathered for the page, with their nodes numbered locally.
class FaceSet {
 public:
  FaceSet(const HexMesh& m, const std::vector<std::uint32_t>& rows,
          const Point& origin)
      : m_(m),
        rows_(rows),
        origin_(origin),
        local_(m.num_node_slots(), kNoRow) {}

  void add(CellId c, int lf) {
    for (NodeId v : m_.face_corners(c, lf)) quads_.push_back(local(v));
    row_.push_back(rows_[c.idx()]);
  }
  [[nodiscard]] std::size_t faces() const { return row_.size(); }
  [[nodiscard]] const std::vector<std::uint32_t>& rows() const { return row_; }

  Blob blob() {
    Blob b;
    b.meta()["faces"] = row_.size();
    b.meta()["nodes"] = ids_.size();
    b.meta()["origin"] = {origin_.x(), origin_.y(), origin_.z()};
    b.add("positions", std::move(pos_));
    b.add("node_ids", std::move(ids_));
    b.add("quads", std::move(quads_));
    b.add("face_row", std::move(row_));
    return b;
  }

 private:
  std::uint32_t local(NodeId v) {
    std::uint32_t& l = local_[v.idx()];
    if (l == kNoRow) {
      l = static_cast<std::uint32_t>(ids_.size());
      ids_.push_back(v.idx() + 1);
      const Point p = m_.point(v) - origin_;
      pos_.insert(pos_.end(),
                  {static_cast<float>(p.x()), static_cast<float>(p.y()),
                   static_cast<float>(p.z())});
    }
    return l;
  }
  const HexMesh& m_;
  const std::vector<std::uint32_t>& rows_;
  Point origin_;
  std::vector<std::uint32_t> local_, ids_, quads_, row_;
  std::vector<float> pos_;
};

Point cell_min(const HexMesh& m, CellId c) {
  Point lo = Point::Constant(std::numeric_limits<double>::infinity());
  for (NodeId v : m.corners(c)) lo = lo.cwiseMin(m.point(v));
  return lo;
}

}  // namespace

std::vector<std::uint32_t> cell_rows(const HexMesh& m) {
  std::vector<std::uint32_t> rows(m.num_cell_slots(), kNoRow);
  std::uint32_t r = 0;
  for (std::size_t c = 0; c < rows.size(); ++c)
    if (m.is_alive(CellId(c))) rows[c] = r++;
  return rows;
}

Bounds bounds(const HexMesh& m) {
  Bounds b;
  b.lo = Point::Constant(std::numeric_limits<double>::infinity());
  b.hi = -b.lo;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    if (!m.is_alive(NodeId(v))) continue;
    b.lo = b.lo.cwiseMin(m.point(NodeId(v)));
    b.hi = b.hi.cwiseMax(m.point(NodeId(v)));
  }
  if (!(b.lo.x() <= b.hi.x())) b.lo = b.hi = Point::Zero();  // no nodes
  return b;
}

Blob boundary_blob(const HexMesh& m, const std::vector<std::uint32_t>& rows,
                   const Point& origin) {
  FaceSet fs(m, rows, origin);
  std::vector<float> cmin;
  for (std::size_t i = 0; i < m.num_cell_slots(); ++i) {
    const CellId c(i);
    if (!m.is_alive(c)) continue;
    bool any = false;
    for (int lf = 0; lf < ref::kFaces; ++lf) {
      if (!m.is_boundary(half_face(c, lf))) continue;
      fs.add(c, lf);
      any = true;
    }
    if (!any) continue;
    const Point lo = cell_min(m, c) - origin;
    for (std::size_t k = cmin.size() / 3; k < fs.faces(); ++k)
      cmin.insert(cmin.end(),
                  {static_cast<float>(lo.x()), static_cast<float>(lo.y()),
                   static_cast<float>(lo.z())});
  }
  Blob b = fs.blob();
  b.add("face_cell_min", std::move(cmin));
  return b;
}

std::vector<std::uint32_t> boundary_face_rows(
    const HexMesh& m, const std::vector<std::uint32_t>& rows) {
  std::vector<std::uint32_t> r;
  for (std::size_t i = 0; i < m.num_cell_slots(); ++i) {
    const CellId c(i);
    if (!m.is_alive(c)) continue;
    for (int lf = 0; lf < ref::kFaces; ++lf)
      if (m.is_boundary(half_face(c, lf))) r.push_back(rows[i]);
  }
  return r;
}

Blob cut_blob(const HexMesh& m, const std::vector<std::uint32_t>& rows,
              const Point& origin, int axis, double offset,
              std::vector<std::uint32_t>* face_rows) {
  // removed[c]: the clip takes the whole cell away
  std::vector<std::uint8_t> removed(m.num_cell_slots(), 1);
  std::vector<CellId> cut;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < m.num_cell_slots(); ++i) {
    const CellId c(i);
    if (!m.is_alive(c)) continue;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (NodeId v : m.corners(c)) {
      lo = std::min(lo, m.point(v)[axis]);
      hi = std::max(hi, m.point(v)[axis]);
    }
    if (!(lo < offset)) continue;
    removed[i] = 0;
    ++kept;
    if (hi >= offset) cut.push_back(c);
  }
  FaceSet fs(m, rows, origin);
  for (CellId c : cut) {
    for (int lf = 0; lf < ref::kFaces; ++lf) {
      const HalfFaceId h = half_face(c, lf);
      if (m.is_boundary(h)) continue;  // drawn with the boundary
      bool exposed = false;
      if (m.is_master(h)) {
        const NcFace* nc = m.nc_face(h);
        for (int k = 0; nc && k < nc->count; ++k)
          exposed |= removed[cell_of(nc->slaves[k]).idx()] != 0;
      } else if (const HalfFaceId o = m.opposite(h); o.is_valid()) {
        exposed = removed[cell_of(o).idx()] != 0;
      }
      if (exposed) fs.add(c, lf);
    }
  }
  if (face_rows) *face_rows = fs.rows();
  Blob b = fs.blob();
  b.meta()["cut_cells"] = cut.size();
  b.meta()["kept_cells"] = kept;
  b.meta()["axis"] = std::string(1, "xyz"[axis]);
  b.meta()["offset"] = offset;
  return b;
}

bool on_boundary(const HexMesh& m, NodeId v) {
  for (CellId c : m.cells_of(v)) {
    for (int lf = 0; lf < ref::kFaces; ++lf) {
      if (!m.is_boundary(half_face(c, lf))) continue;
      for (int i = 0; i < 4; ++i) {
        if (m.corners(c)[ref::kFace[lf][i]] == v) return true;
        if (m.slot(c, ref::kFirstMidEdge + ref::kFaceEdge[lf][i]) == v)
          return true;
      }
      if (m.slot(c, ref::kFirstMidFace + lf) == v) return true;
    }
  }
  return false;
}

}  // namespace tthex::view
