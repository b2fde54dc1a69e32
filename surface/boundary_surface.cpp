#include "surface/boundary_surface.h"

#include "core/error.h"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <unordered_map>

namespace tthex {

namespace {
struct Traits : OpenMesh::DefaultTraits {
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status);
};
using OMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;
}  // namespace

struct BoundarySurface::Impl {
  OMesh om;
  OpenMesh::FPropHandleT<std::uint32_t> f_hf;
  OpenMesh::VPropHandleT<std::uint32_t> v_node;
  // Dense maps (node id -> vertex, half-face id -> face): O(1) without
  // hashing, which matters on big meshes.
  std::vector<OMesh::VertexHandle> vertex_of;
  std::vector<OMesh::FaceHandle> face_of;
  std::size_t n_faces = 0;

  Impl() {
    om.add_property(f_hf);
    om.add_property(v_node);
  }

  OMesh::VertexHandle vertex(const HexMesh& m, NodeId v) {
    if (v.idx() >= vertex_of.size()) vertex_of.resize(m.num_node_slots());
    if (vertex_of[v.idx()].is_valid()) return vertex_of[v.idx()];
    const Point& p = m.point(v);
    auto vh = om.add_vertex(OMesh::Point(static_cast<float>(p.x()),
                                         static_cast<float>(p.y()),
                                         static_cast<float>(p.z())));
    om.property(v_node, vh) = v.idx();
    vertex_of[v.idx()] = vh;
    return vh;
  }

  static std::vector<NodeId> polygon_of(const HexMesh& m, HalfFaceId h) {
    const CellId c = cell_of(h);
    const int lf = local_face(h);
    const auto q = m.face_corners(c, lf);
    std::vector<NodeId> p;
    for (int i = 0; i < 4; ++i) {
      p.push_back(q[i]);
      const NodeId mid = m.slot(c, 8 + ref::kFaceEdge[lf][i]);
      if (mid.is_valid()) p.push_back(mid);
    }
    return p;
  }

  bool add(const HexMesh& m, HalfFaceId h) {
    std::vector<OMesh::VertexHandle> vs;
    for (NodeId v : polygon_of(m, h)) vs.push_back(vertex(m, v));
    const auto fh = om.add_face(vs);
    if (!fh.is_valid()) return false;
    om.property(f_hf, fh) = h.idx();
    if (h.idx() >= face_of.size())
      face_of.resize(
          std::max<std::size_t>(h.idx() + 1, m.num_cell_slots() * 6));
    face_of[h.idx()] = fh;
    ++n_faces;
    return true;
  }

  [[nodiscard]] OMesh::FaceHandle face(HalfFaceId h) const {
    return h.idx() < face_of.size() ? face_of[h.idx()] : OMesh::FaceHandle();
  }
  [[nodiscard]] OMesh::VertexHandle vert(NodeId v) const {
    return v.idx() < vertex_of.size() ? vertex_of[v.idx()]
                                      : OMesh::VertexHandle();
  }

  void remove(HalfFaceId h) {
    const auto fh = face(h);
    if (!fh.is_valid()) return;
    om.delete_face(fh, false);
    face_of[h.idx()] = OMesh::FaceHandle();
    --n_faces;
  }
};

BoundarySurface::BoundarySurface(const HexMesh& m)
    : impl_(std::make_unique<Impl>()) {
  require_adjacency(m, "BoundarySurface");
  // OpenMesh prints "complex edge" warnings to omerr on failure; we report.
  omerr().disable();
  std::size_t failed = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(CellId(c), lf);
      if (m.is_boundary(h) && !impl_->add(m, h)) ++failed;
    }
  }
  if (failed)
    throw TopologyError("boundary surface of the hex mesh is not manifold (" +
                        std::to_string(failed) + " faces)");
}

BoundarySurface::~BoundarySurface() = default;
BoundarySurface::BoundarySurface(BoundarySurface&&) noexcept = default;
BoundarySurface& BoundarySurface::operator=(BoundarySurface&&) noexcept =
    default;

bool BoundarySurface::update(const HexMesh& m,
                             const std::vector<CellId>& cells) {
  std::vector<HalfFaceId> add;
  for (CellId c : cells)
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(c, lf);
      impl_->remove(h);
      if (m.is_alive(c) && m.is_boundary(h)) add.push_back(h);
    }
  bool ok = true;
  for (HalfFaceId h : add) ok = impl_->add(m, h) && ok;
  return ok;
}

bool BoundarySurface::on_surface(NodeId v) const {
  const auto vh = impl_->vert(v);
  if (!vh.is_valid()) return false;
  for (auto f : impl_->om.vf_range(vh)) {
    (void)f;
    return true;
  }
  return false;
}

std::vector<HalfFaceId> BoundarySurface::faces_at(NodeId v) const {
  std::vector<HalfFaceId> r;
  const auto vh = impl_->vert(v);
  if (!vh.is_valid()) return r;
  for (auto f : impl_->om.vf_range(vh))
    r.push_back(HalfFaceId(impl_->om.property(impl_->f_hf, f)));
  return r;
}

std::vector<HalfFaceId> BoundarySurface::neighbours(HalfFaceId h) const {
  std::vector<HalfFaceId> r;
  const auto fh = impl_->face(h);
  if (!fh.is_valid()) return r;
  for (auto f : impl_->om.ff_range(fh)) {
    const HalfFaceId g(impl_->om.property(impl_->f_hf, f));
    if (std::find(r.begin(), r.end(), g) == r.end()) r.push_back(g);
  }
  return r;
}

std::vector<NodeId> BoundarySurface::polygon(HalfFaceId h) const {
  std::vector<NodeId> r;
  const auto fh = impl_->face(h);
  if (!fh.is_valid()) return r;
  for (auto v : impl_->om.fv_range(fh))
    r.push_back(NodeId(impl_->om.property(impl_->v_node, v)));
  return r;
}

bool BoundarySurface::has_face(HalfFaceId h) const {
  return impl_->face(h).is_valid();
}

std::size_t BoundarySurface::num_faces() const { return impl_->n_faces; }

double BoundarySurface::area(const HexMesh& m) const {
  double a = 0;
  for (std::size_t h = 0; h < impl_->face_of.size(); ++h) {
    if (!impl_->face_of[h].is_valid()) continue;
    const auto p = Impl::polygon_of(m, HalfFaceId(h));
    for (std::size_t i = 1; i + 1 < p.size(); ++i)
      a += 0.5 * (m.point(p[i]) - m.point(p[0]))
                     .cross(m.point(p[i + 1]) - m.point(p[0]))
                     .norm();
  }
  return a;
}

bool BoundarySurface::is_closed() const {
  for (const auto& fh : impl_->face_of) {
    if (!fh.is_valid()) continue;
    for (auto he : impl_->om.fh_range(fh))
      if (impl_->om.is_boundary(impl_->om.opposite_halfedge_handle(he)))
        return false;
  }
  return true;
}

Point face_normal(const HexMesh& m, HalfFaceId h) {
  const auto q = m.face_corners(h);
  const Point d13 = m.point(q[2]) - m.point(q[0]);
  const Point d24 = m.point(q[3]) - m.point(q[1]);
  const Point n = d13.cross(d24);
  const double l = n.norm();
  return l > 0 ? Point(n / l) : Point::Zero();
}

}  // namespace tthex
