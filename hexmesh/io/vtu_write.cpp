// tthex -- VTK XML UnstructuredGrid (.vtu) writer: ASCII, point data
// node_id, cell data material, the transition elements' slot table and the
// caller's cell fields (docs/formats.md).
#include "core/file_io.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/io/mesh_io_detail.h"

#include <cmath>

namespace tthex {
namespace {

constexpr int kVtkTetra = 10;
constexpr int kVtkHexahedron = 12;

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      case '\n': r += "&#10;"; break;
      default: r += c;
    }
  }
  return r;
}

// Writes one cell type's mesh; Cells(c) gives the corners of live cell c.
template <class Mesh>
struct VtuSource;

template <>
struct VtuSource<HexMesh> {
  const HexMesh& m;
  static constexpr int kNodes = 8, kType = kVtkHexahedron;
  [[nodiscard]] std::size_t node_slots() const { return m.num_node_slots(); }
  [[nodiscard]] bool node_alive(std::size_t v) const { return m.is_alive(NodeId(v)); }
  [[nodiscard]] std::size_t cell_slots() const { return m.num_cell_slots(); }
  [[nodiscard]] bool cell_alive(std::size_t c) const { return m.is_alive(CellId(c)); }
  [[nodiscard]] int material(std::size_t c) const { return m.material(CellId(c)); }
  [[nodiscard]] const HexCorners& corners(std::size_t c) const { return m.corners(CellId(c)); }
  [[nodiscard]] const Point& point(std::size_t v) const { return m.point(NodeId(v)); }
  [[nodiscard]] std::size_t live_cells() const { return m.num_cells(); }
  [[nodiscard]] std::size_t live_nodes() const { return m.num_nodes(); }
  [[nodiscard]] bool graded() const { return io::has_transitions(m); }
  [[nodiscard]] bool is_transition(std::size_t c) const { return m.is_transition(CellId(c)); }
  [[nodiscard]] NodeId slot(std::size_t c, int s) const { return m.slot(CellId(c), s); }
};

template <>
struct VtuSource<TetMesh> {
  const TetMesh& m;
  static constexpr int kNodes = 4, kType = kVtkTetra;
  [[nodiscard]] std::size_t node_slots() const { return m.num_nodes(); }
  [[nodiscard]] bool node_alive(std::size_t) const { return true; }
  [[nodiscard]] std::size_t cell_slots() const { return m.num_tets(); }
  [[nodiscard]] bool cell_alive(std::size_t) const { return true; }
  [[nodiscard]] int material(std::size_t c) const { return m.material(TetId(c)); }
  [[nodiscard]] const TetCorners& corners(std::size_t c) const { return m.tet(TetId(c)); }
  [[nodiscard]] const Point& point(std::size_t v) const { return m.point(NodeId(v)); }
  [[nodiscard]] std::size_t live_cells() const { return m.num_tets(); }
  [[nodiscard]] std::size_t live_nodes() const { return m.num_nodes(); }
  [[nodiscard]] bool graded() const { return false; }
  [[nodiscard]] bool is_transition(std::size_t) const { return false; }
  [[nodiscard]] NodeId slot(std::size_t, int) const { return NodeId(); }
};

// The transition elements as cell data: "tthex_slots" (18 components per
// cell: the node_id of the node in slot 8+k, 0 when empty) for the reader,
// "transition" (1 for a transition element) for ParaView.
template <class Mesh>
void write_slot_table(AtomicWriter& w, const VtuSource<Mesh>& a) {
  w << "<DataArray type=\"Int64\" Name=\"" << io::kVtuSlotArray
    << "\" NumberOfComponents=\"18\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < a.cell_slots(); ++c) {
    if (!a.cell_alive(c)) continue;
    if (!a.is_transition(c)) {
      w << "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";
      continue;
    }
    for (int s = 8; s < 26; ++s) {
      const NodeId v = a.slot(c, s);
      w << (v.is_valid() ? v.idx() + 1 : 0u) << (s == 25 ? '\n' : ' ');
    }
  }
  w << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"transition\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < a.cell_slots(); ++c)
    if (a.cell_alive(c)) w << (a.is_transition(c) ? "1\n" : "0\n");
  w << "</DataArray>\n";
}

template <class Mesh>
void write_vtu_impl(const VtuSource<Mesh>& a, const std::string& path,
                    const WriteOptions& opt) {
  using S = VtuSource<Mesh>;
  const std::size_t nc = a.live_cells(), np = a.live_nodes();
  for (const auto& f : opt.cell_fields)
    if (f.values.size() != nc)
      throw InvalidInput(path + ": cell field '" + f.name + "' has " +
                         std::to_string(f.values.size()) + " values for " +
                         std::to_string(nc) + " cells");
  // new point index of every live node
  std::vector<std::uint32_t> index(a.node_slots(), MeshContents::kNoPoint);
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < a.node_slots(); ++v)
    if (a.node_alive(v)) index[v] = next++;
  const bool slots = a.graded() && !opt.drop_transitions;
  for (std::size_t c = 0; c < a.cell_slots(); ++c) {
    if (!a.cell_alive(c)) continue;
    auto check = [&](NodeId v) {
      if (!v.is_valid() || v.idx() >= index.size() ||
          index[v.idx()] == MeshContents::kNoPoint)
        throw InvalidInput(path + ": cell " + std::to_string(c + 1) +
                           " uses a missing or dead node");
    };
    for (NodeId v : a.corners(c)) check(v);
    for (int s = 8; slots && s < 26; ++s)
      if (const NodeId v = a.slot(c, s); v.is_valid()) check(v);
  }

  AtomicWriter w(path);
  w << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
       "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
       "<UnstructuredGrid>\n"
    << "<Piece NumberOfPoints=\"" << np << "\" NumberOfCells=\"" << nc
    << "\">\n";
  w << "<PointData>\n<DataArray type=\"Int64\" Name=\"node_id\" "
       "format=\"ascii\">\n";
  for (std::size_t v = 0; v < a.node_slots(); ++v)
    if (a.node_alive(v)) w << v + 1 << '\n';  // the file's 1-based ids
  w << "</DataArray>\n</PointData>\n";
  w << "<CellData>\n<DataArray type=\"Int32\" Name=\"material\" "
       "format=\"ascii\">\n";
  for (std::size_t c = 0; c < a.cell_slots(); ++c)
    if (a.cell_alive(c)) w << a.material(c) << '\n';
  w << "</DataArray>\n";
  // the element ids of .tth/.msh and of tthex's messages, for ParaView
  w << "<DataArray type=\"Int64\" Name=\"element_id\" format=\"ascii\">\n";
  for (std::size_t c = 1; c <= nc; ++c) w << c << '\n';
  w << "</DataArray>\n";
  if (slots) write_slot_table(w, a);
  for (const auto& f : opt.cell_fields) {
    w << "<DataArray type=\"Float64\" Name=\"" << xml_escape(f.name)
      << "\" format=\"ascii\">\n";
    for (double v : f.values) {
      // VTK's ASCII reader takes nan/inf as strtod does
      if (std::isfinite(v))
        w << v;
      else
        w << (std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
      w << '\n';
    }
    w << "</DataArray>\n";
  }
  w << "</CellData>\n";
  w << "<Points>\n<DataArray type=\"Float64\" Name=\"Points\" "
       "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t v = 0; v < a.node_slots(); ++v)
    if (a.node_alive(v)) {
      const Point& p = a.point(v);
      w << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    }
  w << "</DataArray>\n</Points>\n";
  w << "<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (std::size_t c = 0; c < a.cell_slots(); ++c) {
    if (!a.cell_alive(c)) continue;
    bool first = true;
    for (NodeId v : a.corners(c)) {
      if (!first) w << ' ';
      first = false;
      w << index[v.idx()];
    }
    w << '\n';
  }
  w << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
       "format=\"ascii\">\n";
  for (std::size_t c = 1; c <= nc; ++c) w << c * S::kNodes << '\n';
  w << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" "
       "format=\"ascii\">\n";
  for (std::size_t c = 0; c < nc; ++c) w << S::kType << '\n';
  w << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  w.commit();
}

}  // namespace

void write_vtu(const HexMesh& m, const std::string& path,
               const WriteOptions& opt) {
  write_vtu_impl(VtuSource<HexMesh>{m}, path, opt);
}

namespace io {

void write_vtu_tets(const TetMesh& m, const std::string& path) {
  write_vtu_impl(VtuSource<TetMesh>{m}, path, {});
}

}  // namespace io
}  // namespace tthex
