// tthex Python module: the module, its exceptions, the array conversions and
// the mesh classes (HexMesh, TetMesh, Surface) with NumPy views of their
// arrays. The stages are in stages.cpp; python/tthex/__init__.py adds
// meshio interop and the conveniences written in Python (docs/python.md).
#include "core/error.h"
#include "core/hex_mesh.h"
#include "core/reference_hex.h"
#include "core/tet_mesh.h"
#include "hexmesh/io/mesh_io.h"
#include "python/module_detail.h"
#include "surface/surface.h"

#include <pybind11/stl.h>

#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace tthex::py_module {

static_assert(sizeof(Point) == 3 * sizeof(double),
              "points are viewed as (n, 3) float64 rows");
static_assert(sizeof(HexCorners) == 8 * sizeof(std::uint32_t),
              "hex corners are viewed as (m, 8) uint32 rows");
static_assert(sizeof(TetCorners) == 4 * sizeof(std::uint32_t),
              "tet corners are viewed as (m, 4) uint32 rows");

// ---- progress -----------------------------------------------------------

ProgressGuard::ProgressGuard(py::object callback)
    : callback_(std::move(callback)) {
  ProgressSink sink = [](std::string_view, double) {};
  if (!callback_.is_none())
    sink = [this](std::string_view stage, double done) {
      if (error_) return;
      py::gil_scoped_acquire gil;
      try {
        callback_(py::str(stage.data(), stage.size()), done);
      } catch (py::error_already_set& e) {
        error_.emplace(std::move(e));
      }
    };
  previous_ = set_progress_sink(std::move(sink));
}

ProgressGuard::~ProgressGuard() { set_progress_sink(std::move(previous_)); }

void ProgressGuard::rethrow() {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

// ---- arrays -------------------------------------------------------------

namespace {

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::array as_array(const py::handle& h, const std::string& what) {
  if (h.is_none()) throw InvalidInput(what + ": None is no array");
  py::array a = py::array::ensure(h);
  if (!a) throw InvalidInput(what + ": not convertible to a NumPy array");
  return a;
}

void check_shape(const py::array& a, py::ssize_t rows, py::ssize_t cols,
                 const std::string& what) {
  const bool ok = cols == 0 ? a.ndim() == 1 && (rows < 0 || a.shape(0) == rows)
                            : a.ndim() == 2 && a.shape(1) == cols &&
                                  (rows < 0 || a.shape(0) == rows);
  if (ok) return;
  std::string want = rows < 0 ? "n" : std::to_string(rows);
  want = cols == 0 ? "(" + want + ",)"
                   : "(" + want + ", " + std::to_string(cols) + ")";
  throw InvalidInput(what + ": shape " + shape_of(a) + ", expected " + want);
}

}  // namespace

py::array_t<double> float_rows(const py::handle& h, py::ssize_t cols,
                               const std::string& what) {
  const py::array a = as_array(h, what);
  const char k = a.dtype().kind();
  if (k != 'f' && k != 'i' && k != 'u')
    throw InvalidInput(what + ": dtype " +
                       py::str(a.dtype()).cast<std::string>() +
                       ", expected real numbers");
  if (a.size() == 0 && a.ndim() == 1)  // [] : no rows
    return py::array_t<double>(Shape{0, cols});
  check_shape(a, -1, cols, what);
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
      a);
}

py::array_t<std::int64_t> int_rows(const py::handle& h, py::ssize_t rows,
                                   py::ssize_t cols, const std::string& what) {
  const py::array a = as_array(h, what);
  const char k = a.dtype().kind();
  // an empty list becomes float64 in NumPy: take it as no rows
  if (k != 'i' && k != 'u' && !(a.size() == 0 && k == 'f'))
    throw InvalidInput(what + ": dtype " +
                       py::str(a.dtype()).cast<std::string>() +
                       ", expected integers");
  if (a.size() == 0 && a.ndim() == 1 && cols > 0)
    return py::array_t<std::int64_t>(Shape{0, cols});
  check_shape(a, rows, cols, what);
  if (k == 'u' && a.itemsize() == 8) {  // uint64 above int64's range
    const auto u = py::array_t<std::uint64_t, py::array::c_style>::ensure(a);
    const std::uint64_t* p = u.data();
    for (py::ssize_t i = 0; i < u.size(); ++i)
      if (p[i] >
          static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
        throw InvalidInput(what + ": value " + std::to_string(p[i]) +
                           " out of range");
  }
  return py::array_t<std::int64_t,
                     py::array::c_style | py::array::forcecast>::ensure(a);
}

std::uint32_t index_of(std::int64_t v, const std::string& what) {
  if (v < 0 || v >= static_cast<std::int64_t>(MeshContents::kNoPoint))
    throw InvalidInput(what + ": index " + std::to_string(v) +
                       (v < 0 ? " is negative" : " out of range"));
  return static_cast<std::uint32_t>(v);
}

namespace {

//! A view of n rows of `cols` T at p that keeps `owner` alive.
template <class T>
py::array view(const T* p, std::size_t n, py::ssize_t cols,
               const py::object& owner, bool writable) {
  const auto rows = static_cast<py::ssize_t>(n);
  if (n == 0) return py::array_t<T>(Shape{rows, cols});
  py::array a = py::array_t<T>(Shape{rows, cols},
                               Shape{cols * static_cast<py::ssize_t>(sizeof(T)),
                                     static_cast<py::ssize_t>(sizeof(T))},
                               p, owner);
  if (!writable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

std::vector<Point> points_of(const py::handle& h, const std::string& what) {
  const auto a = float_rows(h, 3, what);
  const double* p = a.data();
  std::vector<Point> pts(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < pts.size(); ++i)
    pts[i] = Point(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  return pts;
}

template <std::size_t N>
std::vector<std::array<std::uint32_t, N>> rows_of(const py::handle& h,
                                                  const std::string& what) {
  const auto a = int_rows(h, -1, N, what);
  const std::int64_t* p = a.data();
  std::vector<std::array<std::uint32_t, N>> r(
      static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t k = 0; k < N; ++k)
      r[i][k] = index_of(p[N * i + k], what + "[" + std::to_string(i) + ", " +
                                           std::to_string(k) + "]");
  return r;
}

std::vector<int> materials_of(const py::object& h, std::size_t n,
                              const std::string& what) {
  if (h.is_none()) return std::vector<int>(n, 0);
  const auto a = int_rows(h, static_cast<py::ssize_t>(n), 0, what);
  std::vector<int> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t v = a.data()[i];
    if (v < std::numeric_limits<int>::min() ||
        v > std::numeric_limits<int>::max())
      throw InvalidInput(what + ": material " + std::to_string(v) +
                         " out of range");
    r[i] = static_cast<int>(v);
  }
  return r;
}

//! The (k, 3) table of (hex, slot, point) as MeshContents::extra rows.
void slots_of(const py::object& h, MeshContents& c) {
  if (h.is_none()) return;
  const auto a = int_rows(h, -1, 3, "slots");
  std::map<std::uint32_t, std::array<std::uint32_t, 18>> rows;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    const std::int64_t* r = a.data() + 3 * i;
    const std::string at = "slots[" + std::to_string(i) + "]";
    if (r[1] < ref::kFirstMidEdge || r[1] >= ref::kSlots)
      throw InvalidInput(at + ": slot " + std::to_string(r[1]) +
                         ", expected 8-25 (core/reference_hex.h)");
    auto [it, fresh] = rows.try_emplace(index_of(r[0], at + " hex"));
    if (fresh) it->second.fill(MeshContents::kNoPoint);
    std::uint32_t& s = it->second[static_cast<std::size_t>(r[1] - 8)];
    if (s != MeshContents::kNoPoint)
      throw InvalidInput(at + ": slot " + std::to_string(r[1]) + " of hex " +
                         std::to_string(r[0]) + " given twice");
    s = index_of(r[2], at + " node");
  }
  for (const auto& [cell, e] : rows) c.extra.emplace_back(cell, e);
}

HexMesh make_hex(const py::object& points, const py::object& hexes,
                 const py::object& materials, const py::object& slots,
                 const py::object& node_ids,
                 const std::map<int, std::string>& names) {
  MeshContents c;
  c.points = points_of(points, "points");
  c.hexes = rows_of<8>(hexes, "hexes");
  c.hex_materials = materials_of(materials, c.hexes.size(), "materials");
  slots_of(slots, c);
  if (!node_ids.is_none()) {
    const auto a = int_rows(node_ids, -1, 0, "node_ids");
    c.node_ids.assign(a.data(), a.data() + a.size());
  }
  c.material_names = names;
  HexMesh m = make_hex_mesh(c, "HexMesh");
  py::gil_scoped_release nogil;
  m.build_adjacency();
  return m;
}

TetMesh make_tet(const py::object& points, const py::object& tets,
                 const py::object& materials,
                 const std::map<int, std::string>& names) {
  MeshContents c;
  c.points = points_of(points, "points");
  c.tets = rows_of<4>(tets, "tets");
  c.tet_materials = materials_of(materials, c.tets.size(), "materials");
  c.material_names = names;
  return make_tet_mesh(std::move(c), "TetMesh");
}

py::array live_hexes(const py::object& self) {
  const HexMesh& m = self.cast<const HexMesh&>();
  if (m.num_cells() == m.num_cell_slots())  // nothing removed: a view
    return view(m.num_cells() ? reinterpret_cast<const std::uint32_t*>(
                                    &m.corners(CellId(0)))
                              : nullptr,
                m.num_cells(), 8, self, false);
  py::array_t<std::uint32_t> a(
      Shape{static_cast<py::ssize_t>(m.num_cells()), 8});
  auto r = a.mutable_unchecked<2>();
  py::ssize_t row = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c))) {
      for (int k = 0; k < 8; ++k) r(row, k) = m.corners(CellId(c))[k].idx();
      ++row;
    }
  return a;
}

py::array hex_materials(const HexMesh& m) {
  py::array_t<std::int32_t> a(static_cast<py::ssize_t>(m.num_cells()));
  auto r = a.mutable_unchecked<1>();
  py::ssize_t row = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c))) r(row++) = m.material(CellId(c));
  return a;
}

//! (cell row, slot, node id) of every filled optional slot, by row and slot.
py::array slot_table(const HexMesh& m) {
  std::vector<std::int64_t> t;
  std::int64_t row = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    if (m.is_transition(CellId(c)))
      for (int s = ref::kFirstMidEdge; s < ref::kSlots; ++s)
        if (const NodeId v = m.slot(CellId(c), s); v.is_valid())
          t.insert(t.end(), {row, s, static_cast<std::int64_t>(v.idx())});
    ++row;
  }
  py::array_t<std::int64_t> a(Shape{static_cast<py::ssize_t>(t.size() / 3), 3});
  std::copy(t.begin(), t.end(), a.mutable_data());
  return a;
}

py::dict topology_dict(const TopologyReport& r) {
  py::dict d;
  d["ok"] = r.ok();
  d["cells"] = r.cells;
  d["nodes"] = r.nodes;
  d["interior_faces"] = r.interior_faces;
  d["boundary_faces"] = r.boundary_faces;
  d["graded_faces"] = r.graded_faces;
  d["nonreciprocal"] = r.nonreciprocal;
  d["inverted"] = r.inverted;
  d["bad_nodes"] = r.bad_nodes;
  d["unused_nodes"] = r.unused_nodes;
  d["nonconforming_faces"] = r.nonconforming_faces;
  d["problems"] = r.problems;
  return d;
}

void bind_hex_mesh(py::module_& m) {
  py::class_<HexMesh>(m, "HexMesh", py::dynamic_attr(), R"(
A hex mesh of 8- to 26-node elements (docs/python.md).

HexMesh(points, hexes, materials=None, slots=None, node_ids=None,
        material_names=None): points (n, 3) real, hexes (m, 8) integer rows
into points (VTK_HEXAHEDRON corner order), materials (m,) integers, slots a
(k, 3) table of (hex row, slot 8-25, point row), node_ids (n,) the nodes'
ids (as a file's node_id - 1). Checked as a file is; raises InvalidInput.)")
      .def(py::init(&make_hex), py::arg("points"), py::arg("hexes"),
           py::arg("materials") = py::none(), py::arg("slots") = py::none(),
           py::arg("node_ids") = py::none(),
           py::arg("material_names") = std::map<int, std::string>{})
      .def_property_readonly(
          "points",
          [](const py::object& self) {
            const HexMesh& h = self.cast<const HexMesh&>();
            return view(h.points().empty() ? nullptr : h.points()[0].data(),
                        h.num_node_slots(), 3, self, true);
          },
          "(node slots, 3) float64 view: row i is node i (dead nodes too, "
          "see node_alive); writable")
      .def_property_readonly("hexes", &live_hexes,
                             "(cells, 8) uint32 corners of the live cells "
                             "(a read-only view while no cell was removed)")
      .def_property_readonly("materials", &hex_materials)
      .def_property_readonly("slots", &slot_table,
                             "(k, 3) int64 (cell row, slot 8-25, node)")
      .def_property_readonly(
          "node_alive",
          [](const HexMesh& h) {
            py::array_t<bool> a(static_cast<py::ssize_t>(h.num_node_slots()));
            for (std::size_t v = 0; v < h.num_node_slots(); ++v)
              a.mutable_data()[v] = h.is_alive(NodeId(v));
            return a;
          })
      .def_property_readonly("num_nodes", &HexMesh::num_nodes)
      .def_property_readonly("num_cells", &HexMesh::num_cells)
      .def_property(
          "material_names", [](const HexMesh& h) { return h.material_names(); },
          [](HexMesh& h, const std::map<int, std::string>& n) {
            h.material_names() = n;
          })
      .def("copy", [](const HexMesh& h) { return HexMesh(h); })
      .def(
          "check_topology",
          [](HexMesh& h) {
            if (!h.has_adjacency()) h.build_adjacency();
            return topology_dict(check_topology(h));
          },
          "check_topology() of core/hex_mesh.h as a dict")
      .def("__repr__", [](const HexMesh& h) {
        return "<tthex.HexMesh: " + std::to_string(h.num_cells()) + " hexes, " +
               std::to_string(h.num_nodes()) + " nodes>";
      });
}

void bind_tet_mesh(py::module_& m) {
  py::class_<TetMesh>(m, "TetMesh", py::dynamic_attr(), R"(
A tet mesh. TetMesh(points, tets, materials=None, material_names=None):
points (n, 3) real, tets (m, 4) integer rows into points, positively
oriented as in VTK and TetGen. Raises InvalidInput for bad arrays.)")
      .def(py::init(&make_tet), py::arg("points"), py::arg("tets"),
           py::arg("materials") = py::none(),
           py::arg("material_names") = std::map<int, std::string>{})
      .def_property_readonly(
          "points",
          [](const py::object& self) {
            const TetMesh& t = self.cast<const TetMesh&>();
            return view(t.points().empty() ? nullptr : t.points()[0].data(),
                        t.num_nodes(), 3, self, true);
          })
      .def_property_readonly(
          "tets",
          [](const py::object& self) {
            const TetMesh& t = self.cast<const TetMesh&>();
            return view(
                t.tets().empty()
                    ? nullptr
                    : reinterpret_cast<const std::uint32_t*>(t.tets().data()),
                t.num_tets(), 4, self, false);
          })
      .def_property_readonly("materials",
                             [](const TetMesh& t) {
                               return py::array_t<int>(
                                   static_cast<py::ssize_t>(t.num_tets()),
                                   t.materials().data());
                             })
      .def_property_readonly("num_nodes", &TetMesh::num_nodes)
      .def_property_readonly("num_tets", &TetMesh::num_tets)
      .def_property_readonly(
          "material_names", [](const TetMesh& t) { return t.material_names(); })
      .def("total_volume", &TetMesh::total_volume)
      .def("__repr__", [](const TetMesh& t) {
        return "<tthex.TetMesh: " + std::to_string(t.num_tets()) + " tets, " +
               std::to_string(t.num_nodes()) + " nodes>";
      });
}

void bind_surface(py::module_& m) {
  py::class_<TriSurface>(m, "Surface", py::dynamic_attr(), R"(
A closed triangle surface. Surface(points, triangles): (n, 3) real and
(m, 3) integer rows into points.)")
      .def(py::init([](const py::object& p, const py::object& t) {
             TriSurface s;
             s.points = points_of(p, "points");
             s.triangles = rows_of<3>(t, "triangles");
             for (std::size_t i = 0; i < s.triangles.size(); ++i)
               for (std::uint32_t v : s.triangles[i])
                 if (v >= s.points.size())
                   throw InvalidInput("Surface: triangle " + std::to_string(i) +
                                      " names point " + std::to_string(v) +
                                      ", but there are " +
                                      std::to_string(s.points.size()) +
                                      " points");
             for (std::size_t i = 0; i < s.points.size(); ++i)
               if (!s.points[i].allFinite())
                 throw InvalidInput("Surface: point " + std::to_string(i) +
                                    " has a NaN or infinite coordinate");
             return s;
           }),
           py::arg("points"), py::arg("triangles"))
      .def_property_readonly(
          "points",
          [](const py::object& self) {
            const TriSurface& s = self.cast<const TriSurface&>();
            return view(s.points.empty() ? nullptr : s.points[0].data(),
                        s.points.size(), 3, self, true);
          })
      .def_property_readonly(
          "triangles",
          [](const py::object& self) {
            const TriSurface& s = self.cast<const TriSurface&>();
            return view(s.triangles.empty()
                            ? nullptr
                            : reinterpret_cast<const std::uint32_t*>(
                                  s.triangles.data()),
                        s.triangles.size(), 3, self, false);
          })
      .def("__repr__", [](const TriSurface& s) {
        return "<tthex.Surface: " + std::to_string(s.triangles.size()) +
               " triangles, " + std::to_string(s.points.size()) + " points>";
      });
}

}  // namespace

void bind_meshes(py::module_& m) {
  bind_hex_mesh(m);
  bind_tet_mesh(m);
  bind_surface(m);
}

}  // namespace tthex::py_module

PYBIND11_MODULE(_tthex, m) {
  namespace py = pybind11;
  using namespace tthex;
  m.doc() = "tthex's library from Python (the tthex package wraps this)";
  // The base first: a translator registered later is tried first, and each
  // catches its class and the classes derived from it.
  const auto base =
      py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<InvalidInput>(m, "InvalidInput", base);
  py::register_exception<IoError>(m, "IoError", base);
  py::register_exception<TopologyError>(m, "TopologyError", base);
  py::register_exception<BackendError>(m, "BackendError", base);
  tthex::py_module::bind_meshes(m);
  tthex::py_module::bind_stages(m);
}
