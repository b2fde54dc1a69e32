// tthex -- VTK XML UnstructuredGrid (.vtu) writer: binary (appended, zlib
// blocks, as ParaView writes) or ASCII on request; point data node_id, cell
// data material, the transition elements' slot table and the caller's cell
// fields (docs/formats.md).
#include "core/file_io.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/io/mesh_io_detail.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include <zlib.h>

namespace tthex {
namespace {

constexpr int kVtkTetra = 10;
constexpr int kVtkHexahedron = 12;

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      case '\n':
        r += "&#10;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

// The writer's view of the two mesh kinds, with VTK's cell types.
template <class Mesh>
struct VtuSource;
template <>
struct VtuSource<HexMesh> : io::MeshAccess<HexMesh> {
  static constexpr int kType = kVtkHexahedron;
};
template <>
struct VtuSource<TetMesh> : io::MeshAccess<TetMesh> {
  static constexpr int kType = kVtkTetra;
};

// ---- the two encodings ------------------------------------------------------
//
// Every array is described once, as a function that puts its values in file
// order into a sink; the ASCII sink prints them (a tuple per line), the
// binary one packs them little-endian and compresses them as VTK's
// vtkZLibDataCompressor does: blocks of kBlock bytes, each deflated alone,
// behind a UInt64 header (block count, block size, last block's size, the
// compressed sizes). The binary arrays go to <AppendedData encoding="raw">,
// which is what ParaView writes by default.

constexpr std::size_t kBlock = 1 << 15;  // VTK's default block size

struct AsciiSink {
  AtomicWriter& w;
  int components;
  int at = 0;
  template <class T>
  void put(T v) {
    if constexpr (std::is_floating_point_v<T>) {
      // VTK's ASCII reader takes nan/inf as strtod does
      if (std::isfinite(v))
        w << v;
      else
        w << (std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
    } else if constexpr (sizeof(T) == 1) {
      w << static_cast<unsigned>(v);  // a number, not a character
    } else {
      w << v;
    }
    w << (++at == components ? (at = 0, '\n') : ' ');
  }
};

class ZlibSink {
 public:
  template <class T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (x86-64, arm64)
    raw_.append(b, sizeof(T));
    if (raw_.size() >= kBlock) flush(kBlock);
  }
  //! The header and the compressed blocks, as they go after the '_'.
  std::string finish() {
    while (!raw_.empty()) flush(std::min(raw_.size(), kBlock));
    std::string out;
    auto u64 = [&](std::uint64_t x) {
      char b[8];
      std::memcpy(b, &x, 8);
      out.append(b, 8);
    };
    u64(sizes_.size());
    u64(kBlock);
    u64(total_ % kBlock);  // the last block's size; 0: it is a whole block
    for (std::uint64_t c : sizes_) u64(c);
    return out + comp_;
  }

 private:
  void flush(std::size_t n) {
    uLongf len = compressBound(static_cast<uLong>(n));
    const std::size_t at = comp_.size();
    comp_.resize(at + len);
    // level 1: the file is written once per run and the CPU time is the
    // user's; it still shrinks a diced mesh's arrays several times
    if (compress2(reinterpret_cast<Bytef*>(comp_.data() + at), &len,
                  reinterpret_cast<const Bytef*>(raw_.data()),
                  static_cast<uLong>(n), 1) != Z_OK)
      throw IoError("zlib could not compress a .vtu array");
    comp_.resize(at + len);
    sizes_.push_back(len);
    total_ += n;
    raw_.erase(0, n);
  }
  std::string raw_, comp_;
  std::vector<std::uint64_t> sizes_;
  std::uint64_t total_ = 0;
};

// One DataArray: its VTK type, name, components, and its values.
template <class Emit>
struct Array {
  const char* type;
  std::string name;
  int components;
  Emit emit;     // emit(sink): sink.put(value) for every value in file order
  int per_line;  // values per line of ASCII (a cell's nodes for connectivity)
};

template <class Emit>
Array<Emit> array(const char* type, std::string name, int components, Emit emit,
                  int per_line = 0) {
  return {type, std::move(name), components, std::move(emit),
          per_line ? per_line : components};
}

// Writes the arrays' <DataArray> elements: ASCII inline, or binary as
// references into the appended data (appended grows by what they hold).
class ArrayWriter {
 public:
  ArrayWriter(AtomicWriter& w, bool binary) : w_(w), binary_(binary) {}
  template <class Emit>
  void write(const Array<Emit>& a) {
    w_ << "<DataArray type=\"" << a.type << "\" Name=\"" << xml_escape(a.name)
       << '"';
    if (a.components != 1)
      w_ << " NumberOfComponents=\"" << a.components << '"';
    if (!binary_) {
      w_ << " format=\"ascii\">\n";
      AsciiSink sink{w_, a.per_line};
      a.emit(sink);
      w_ << "</DataArray>\n";
      return;
    }
    ZlibSink sink;
    a.emit(sink);
    w_ << " format=\"appended\" offset=\"" << appended_.size() << "\"/>\n";
    appended_ += sink.finish();
  }
  void finish() {
    if (!binary_) return;
    w_ << "<AppendedData encoding=\"raw\">\n_";
    w_.put(appended_.data(), appended_.size());
    w_ << "\n</AppendedData>\n";
  }

 private:
  AtomicWriter& w_;
  bool binary_;
  std::string appended_;
};

// The transition elements as cell data: "tthex_slots" (18 components per
// cell: the node_id of the node in slot 8+k, 0 when empty) for the reader,
// "transition" (1 for a transition element) for ParaView.
template <class Mesh>
void write_slot_table(ArrayWriter& out, const VtuSource<Mesh>& a) {
  out.write(array("Int64", io::kVtuSlotArray, 18, [&](auto& sink) {
    for (std::size_t c = 0; c < a.cell_slots(); ++c) {
      if (!a.cell_alive(c)) continue;
      const bool t = a.is_transition(c);
      for (int s = 8; s < 26; ++s) {
        const NodeId v = t ? a.slot(c, s) : NodeId();
        sink.put(std::int64_t{v.is_valid() ? v.idx() + 1 : 0});
      }
    }
  }));
  out.write(array("UInt8", "transition", 1, [&](auto& sink) {
    for (std::size_t c = 0; c < a.cell_slots(); ++c)
      if (a.cell_alive(c))
        sink.put(static_cast<std::uint8_t>(a.is_transition(c) ? 1 : 0));
  }));
}

// Every live node has a point index; every live cell's nodes are live.
template <class Mesh>
std::vector<std::uint32_t> point_index(const VtuSource<Mesh>& a,
                                       const std::string& path, bool slots) {
  std::vector<std::uint32_t> index(a.node_slots(), MeshContents::kNoPoint);
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < a.node_slots(); ++v)
    if (a.node_alive(v)) index[v] = next++;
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
  return index;
}

template <class Mesh>
void write_cell_data(ArrayWriter& out, const VtuSource<Mesh>& a, bool slots,
                     const WriteOptions& opt) {
  const std::size_t nc = a.live_cells();
  out.write(array("Int32", "material", 1, [&](auto& sink) {
    for (std::size_t c = 0; c < a.cell_slots(); ++c)
      if (a.cell_alive(c)) sink.put(a.material(c));
  }));
  // the element ids of .tth/.msh and of tthex's messages, for ParaView
  out.write(array("Int64", "element_id", 1, [&](auto& sink) {
    for (std::size_t c = 1; c <= nc; ++c)
      sink.put(static_cast<std::int64_t>(c));
  }));
  if (slots) write_slot_table(out, a);
  for (const auto& f : opt.cell_fields)
    out.write(array("Float64", f.name, 1, [&](auto& sink) {
      for (double v : f.values) sink.put(v);
    }));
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
  const bool slots = a.graded() && !opt.drop_transitions;
  const std::vector<std::uint32_t> index = point_index(a, path, slots);

  AtomicWriter w(path);
  ArrayWriter out(w, !opt.vtu_ascii);
  w << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
       "byte_order=\"LittleEndian\" header_type=\"UInt64\""
    << (opt.vtu_ascii ? "" : " compressor=\"vtkZLibDataCompressor\"") << ">\n"
    << "<UnstructuredGrid>\n"
    << "<Piece NumberOfPoints=\"" << np << "\" NumberOfCells=\"" << nc
    << "\">\n";
  w << "<PointData>\n";
  out.write(array("Int64", "node_id", 1, [&](auto& sink) {
    for (std::size_t v = 0; v < a.node_slots(); ++v)
      if (a.node_alive(v))
        sink.put(static_cast<std::int64_t>(v + 1));  // 1-based ids
  }));
  w << "</PointData>\n<CellData>\n";
  write_cell_data(out, a, slots, opt);
  w << "</CellData>\n<Points>\n";
  out.write(array("Float64", "Points", 3, [&](auto& sink) {
    for (std::size_t v = 0; v < a.node_slots(); ++v)
      if (a.node_alive(v))
        for (int k = 0; k < 3; ++k) sink.put(a.point(v)[k]);
  }));
  w << "</Points>\n<Cells>\n";
  out.write(array(
      "Int64", "connectivity", 1,
      [&](auto& sink) {
        for (std::size_t c = 0; c < a.cell_slots(); ++c)
          if (a.cell_alive(c))
            for (NodeId v : a.corners(c))
              sink.put(static_cast<std::int64_t>(index[v.idx()]));
      },
      S::kNodes));
  out.write(array("Int64", "offsets", 1, [&](auto& sink) {
    for (std::size_t c = 1; c <= nc; ++c)
      sink.put(static_cast<std::int64_t>(c * S::kNodes));
  }));
  out.write(array("UInt8", "types", 1, [&](auto& sink) {
    for (std::size_t c = 0; c < nc; ++c)
      sink.put(static_cast<std::uint8_t>(S::kType));
  }));
  w << "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
  out.finish();
  w << "</VTKFile>\n";
  w.commit();
}

}  // namespace

void write_vtu(const HexMesh& m, const std::string& path,
               const WriteOptions& opt) {
  write_vtu_impl(VtuSource<HexMesh>{{m}}, path, opt);
}

namespace io {

void write_vtu_tets(const TetMesh& m, const std::string& path, bool ascii) {
  WriteOptions opt;
  opt.vtu_ascii = ascii;
  write_vtu_impl(VtuSource<TetMesh>{{m}}, path, opt);
}

}  // namespace io
}  // namespace tthex
