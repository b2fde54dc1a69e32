// tthex view -- the session's steps over the library (coarsen, undo, smooth,
// quality, write), each answering with the new summary.
#include "view/session.h"

#include "core/error.h"
#include "core/file_io.h"
#include "core/region.h"
#include "hexmesh/coarsen/driver.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/quality/report.h"
#include "hexmesh/smooth/smooth.h"
#include "view/geometry.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace tthex::view {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Rough bytes of a mesh copy (points, cells, links, incidence), to bound
// the memory the undo steps take.
std::size_t mesh_bytes(const HexMesh& m) {
  return m.num_cell_slots() * 120 + m.num_node_slots() * 64;
}

// The page's pseudo-metric beside the quality metrics: occupied node slots
// (8 for a plain hex, up to 26 for a transition element).
constexpr const char* kSlotsMetric = "nodes_per_element";
constexpr std::size_t kHistogramBins = 1000;

json metric_names() {
  json names = json::array();
  for (auto n : kHexMetricNames) names.push_back(std::string(n));
  names.push_back(kSlotsMetric);
  return names;
}

long long parse_integer(const json& v, const std::string& what) {
  if (!v.is_number_integer())
    throw RequestError(400, what + ": expected an integer, got " + v.dump());
  return v.get<long long>();
}

}  // namespace

Session::Session(HexMesh m, SessionOptions opt)
    : m_(std::move(m)), opt_(std::move(opt)) {
  const Bounds b = bounds(m_);
  origin_ = 0.5 * (b.lo + b.hi);
}

void Session::changed() {
  ++version_;
  quality_.reset();
  rows_.reset();
  boundary_.reset();
  boundary_rows_.reset();
  summary_.reset();
}

void Session::push_undo(HexMesh before, std::string what) {
  undo_.push_back({std::move(before), std::move(what)});
  redo_.clear();
  std::size_t bytes = 0;
  for (const Step& s : undo_) bytes += mesh_bytes(s.mesh);
  while (undo_.size() > 1 &&
         (undo_.size() > opt_.max_undo || bytes > opt_.max_undo_bytes)) {
    bytes -= mesh_bytes(undo_.front().mesh);
    undo_.pop_front();
  }
}

const std::vector<HexQuality>& Session::quality() {
  if (!quality_) quality_ = compute_quality(m_, {.threads = 0});
  return *quality_;
}

const std::vector<std::uint32_t>& Session::rows() {
  if (!rows_) rows_ = cell_rows(m_);
  return *rows_;
}

json Session::summary() {
  std::lock_guard lock(mu_);
  return summary_locked();
}

json Session::summary_locked() {
  if (!summary_) summary_ = build_summary();
  (*summary_)["undo"] = undo_.size();
  (*summary_)["redo"] = redo_.size();
  json steps = json::array();
  for (const Step& s : undo_) steps.push_back(s.what);
  (*summary_)["undo_steps"] = steps;
  return *summary_;
}

json Session::build_summary() {
  const QualitySummary qs = summarize(m_, quality(), 20);
  json metrics = json::object();
  for (const MetricStats& s : qs.metrics) {
    json e = {{"min", s.min}, {"mean", s.mean}, {"max", s.max}};
    if (s.has_range) {
      e["range"] = {s.range.lo, s.range.hi};
      e["outside"] = s.outside;
    }
    metrics[s.name] = e;
  }
  std::size_t transition = 0, boundary_faces = 0;
  for (std::size_t c = 0; c < m_.num_cell_slots(); ++c) {
    if (!m_.is_alive(CellId(c))) continue;
    transition += m_.is_transition(CellId(c));
    for (int lf = 0; lf < 6; ++lf)
      boundary_faces += m_.is_boundary(half_face(CellId(c), lf));
  }
  const Bounds b = bounds(m_);
  return {{"version", version_},
          {"source", opt_.source},
          {"hexes", m_.num_cells()},
          {"nodes", m_.num_nodes()},
          {"transition", transition},
          {"boundary_faces", boundary_faces},
          {"bounds",
           {{"lo", {b.lo.x(), b.lo.y(), b.lo.z()}},
            {"hi", {b.hi.x(), b.hi.y(), b.hi.z()}}}},
          {"origin", {origin_.x(), origin_.y(), origin_.z()}},
          {"quality",
           {{"elements", qs.elements},
            {"inverted", qs.inverted},
            {"dp_nonpositive", qs.dp_nonpositive},
            {"metrics", metrics}}},
          {"metrics", metric_names()},
          {"coarsen_built", {{"2", true}, {"4", true}, {"8", true}}}};
}

NodeId Session::parse_node(const json& v) const {
  const long long id = parse_integer(v, "node id");
  if (id < 1 || static_cast<std::size_t>(id) > m_.num_node_slots() ||
      !m_.is_alive(NodeId(id - 1)))
    throw RequestError(404, "node " + std::to_string(id) + " does not exist");
  return NodeId(id - 1);
}

json Session::node(const std::string& id) {
  std::lock_guard lock(mu_);
  long long v = 0;
  auto r = std::from_chars(id.data(), id.data() + id.size(), v);
  if (id.empty() || r.ec != std::errc() || r.ptr != id.data() + id.size())
    throw RequestError(400, "not a node id: '" + id + "'");
  const NodeId n = parse_node(json(v));
  const Point p = m_.point(n);
  json cells = json::array();
  std::size_t transition = 0;
  for (CellId c : m_.cells_of(n)) {
    cells.push_back(rows()[c.idx()] + 1);
    transition += m_.is_transition(c);
  }
  return {{"id", v},
          {"position", {p.x(), p.y(), p.z()}},
          {"elements", cells.size()},
          {"transition_elements", transition},
          {"element_ids", cells},
          {"on_boundary", on_boundary(m_, n)},
          {"version", version_}};
}

json Session::coarsen(const json& req) {
  std::lock_guard lock(mu_);
  if (!req.is_object())
    throw RequestError(400, "coarsen: expected a JSON object");
  const long long n = req.contains("n") ? parse_integer(req["n"], "n") : 2;
  if (n != 2 && n != 4 && n != 8)
    throw RequestError(400, "n must be 2, 4 or 8, got " + std::to_string(n));
  std::vector<NodeId> nodes;
  if (req.contains("nodes")) {
    if (!req["nodes"].is_array())
      throw RequestError(400, "nodes: expected an array of node ids");
    for (const json& v : req["nodes"]) nodes.push_back(parse_node(v));
  }
  std::string region;
  if (req.contains("region")) {
    if (!req["region"].is_string())
      throw RequestError(
          400, "region: expected a string such as \"box:x0,y0,z0,x1,y1,z1\"");
    region = req["region"].get<std::string>();
    try {
      const std::vector<NodeId> in =
          nodes_in(m_, parse_region(region, "region"));
      nodes.insert(nodes.end(), in.begin(), in.end());
    } catch (const InvalidInput& e) {
      throw RequestError(400, e.what());
    }
  }
  if (!req.contains("nodes") && !req.contains("region"))
    throw RequestError(
        400, "coarsen: give \"nodes\": [ids] or \"region\": \"box:...\"");
  if (nodes.empty())
    throw RequestError(400,
                       "coarsen: no node to coarsen (empty list or region)");
  CoarsenRunOptions ro;
  // exactly n cells per merge, as GITTH's codes 2, 4 and 8 (the library's
  // default would try blocks first, then pairs)
  ro.coarsen.min_cells = ro.coarsen.max_cells = static_cast<int>(n);
  json attempts = json::array();
  ro.on_attempt = [&attempts](const CoarsenAttempt& a) {
    if (attempts.size() >= 500) return;  // enough to show; counts are complete
    json e = {{"node", a.node.idx() + 1}, {"merged", a.merged}};
    if (a.merged) {
      e["parent_scaled_jacobian"] = a.parent_scaled_jacobian;
    } else {
      e["rule"] = a.rule;
      e["explanation"] = explain_rule(a.rule);
    }
    attempts.push_back(e);
  };
  HexMesh before = m_;
  CoarsenRun run;
  try {
    run = coarsen_nodes(m_, nodes, ro);
    if (run.merged) {
      const TopologyReport t = check_topology(m_);
      if (!t.ok())
        throw TopologyError("coarsened mesh failed its check: " +
                            t.problems[0]);
    }
  } catch (const Error& e) {
    m_ = std::move(before);
    throw RequestError(
        422, std::string("coarsen: ") + e.what() + " (mesh unchanged)");
  }
  if (run.merged) {
    const std::string what = region.empty()
                                 ? "coarsen " + std::to_string(nodes.size()) +
                                       " node" + (nodes.size() > 1 ? "s" : "")
                                 : "coarsen " + region;
    push_undo(std::move(before), what);
    changed();
  }
  json by = json::object();
  for (const auto& [rule, k] : run.refused_by) by[rule] = k;
  return {{"merged", run.merged},
          {"refused", run.refused},
          {"refused_by", by},
          {"attempts", attempts},
          {"region",
           {{"hexes_before", run.region.hexes_before},
            {"hexes_after", run.region.hexes_after},
            {"scaled_jacobian_min_before", run.region.min_before},
            {"scaled_jacobian_min_after", run.region.min_after}}},
          {"summary", summary_locked()}};
}

json Session::undo() {
  std::lock_guard lock(mu_);
  if (undo_.empty()) throw RequestError(409, "nothing to undo");
  redo_.push_back({std::move(m_), undo_.back().what});
  m_ = std::move(undo_.back().mesh);
  const std::string what = undo_.back().what;
  undo_.pop_back();
  changed();
  return {{"undone", what}, {"summary", summary_locked()}};
}

json Session::redo() {
  std::lock_guard lock(mu_);
  if (redo_.empty()) throw RequestError(409, "nothing to redo");
  undo_.push_back({std::move(m_), redo_.back().what});
  m_ = std::move(redo_.back().mesh);
  const std::string what = redo_.back().what;
  redo_.pop_back();
  changed();
  return {{"redone", what}, {"summary", summary_locked()}};
}

json Session::smooth(const json& req) {
  std::lock_guard lock(mu_);
  if (!req.is_object())
    throw RequestError(400, "smooth: expected a JSON object");
  SmoothOptions so;
  try {
    if (req.contains("method")) {
      if (!req["method"].is_string())
        throw RequestError(400, "method: expected a string");
      so.method = parse_smooth_method(req["method"].get<std::string>());
    }
  } catch (const InvalidInput& e) {
    throw RequestError(400, e.what());
  }
  if (req.contains("iterations")) {
    const long long it = parse_integer(req["iterations"], "iterations");
    if (it < 1 || it > 1000)
      throw RequestError(400, "iterations: expected 1 to 1000");
    so.iterations = static_cast<int>(it);
  }
  HexMesh before = m_;
  SmoothReport r;
  try {
    r = ::tthex::smooth(m_, so);
  } catch (const Error& e) {
    m_ = std::move(before);
    throw RequestError(
        422, std::string("smooth: ") + e.what() + " (mesh unchanged)");
  }
  if (r.accepted) {
    push_undo(std::move(before), "smooth " + std::string(to_string(so.method)));
    changed();
  }
  return {{"method", std::string(to_string(so.method))},
          {"sweeps", r.sweeps},
          {"moves", r.accepted},
          {"seconds", r.seconds},
          {"before",
           {{"min", r.before.min_scaled_jacobian},
            {"mean", r.before.mean_scaled_jacobian}}},
          {"after",
           {{"min", r.after.min_scaled_jacobian},
            {"mean", r.after.mean_scaled_jacobian}}},
          {"summary", summary_locked()}};
}

json Session::save(const json& req) {
  std::lock_guard lock(mu_);
  if (!req.is_object() || !req.contains("path") || !req["path"].is_string())
    throw RequestError(400, "save: expected {\"path\": \"NAME.ext\"}");
  const std::string rel = req["path"].get<std::string>();
  const fs::path p = confined_path(opt_.root, rel);
  const std::string ext = extension(rel);
  try {
    if (ext == ".vtu" || ext == ".msh" || ext == ".tth")
      write_hex_mesh(m_, p.string());
    else if (is_solver_extension(ext))
      write_solver_mesh(m_, p.string());
    else
      throw RequestError(
          400, "save: unknown format '" + ext +
                   "' (use .vtu, .msh, .tth, .inp, .k, .exo or .mesh)");
  } catch (const IoError& e) {
    throw RequestError(500, std::string("save: ") + e.what());
  } catch (const Error& e) {
    throw RequestError(422, std::string("save: ") + e.what());
  }
  std::error_code ec;
  const auto bytes = fs::file_size(p, ec);
  json r = {
      {"saved", rel}, {"bytes", ec ? 0 : bytes}, {"summary", summary_locked()}};
  if ((ext == ".vtu" || ext == ".msh") &&
      r["summary"]["transition"].get<std::size_t>() > 0)
    r["note"] =
        ext +
        " holds the 8 corners of each hex (and every node); .tth keeps the "
        "transition elements' midedge and midface nodes";
  return r;
}

std::string Session::boundary() {
  std::lock_guard lock(mu_);
  if (!boundary_) {
    Blob b = boundary_blob(m_, rows(), origin_);
    b.meta()["version"] = version_;
    boundary_ = b.str();
  }
  return *boundary_;
}

std::string Session::cut(const std::string& axis, const std::string& offset,
                         const std::string& metric) {
  std::lock_guard lock(mu_);
  const std::vector<float> v = metric_values(metric);
  if (axis.size() != 1 || axis.find_first_of("xyz") != 0)
    throw RequestError(400, "cut: axis must be x, y or z, got '" + axis + "'");
  char* end = nullptr;
  const double d = std::strtod(offset.c_str(), &end);
  if (offset.empty() || *end != '\0' || !std::isfinite(d))
    throw RequestError(400,
                       "cut: offset must be a number, got '" + offset + "'");
  std::vector<std::uint32_t> face_rows;
  Blob b = cut_blob(m_, rows(), origin_, axis[0] - 'x', d, &face_rows);
  std::vector<float> faces;
  faces.reserve(face_rows.size());
  for (std::uint32_t r : face_rows) faces.push_back(v[r]);
  b.add("face_values", std::move(faces));
  b.meta()["version"] = version_;
  b.meta()["metric"] = metric;
  return b.str();
}

std::vector<float> Session::metric_values(const std::string& name) {
  std::vector<float> v;
  v.reserve(m_.num_cells());
  if (name == kSlotsMetric) {
    for (std::size_t c = 0; c < m_.num_cell_slots(); ++c)
      if (m_.is_alive(CellId(c)))
        v.push_back(static_cast<float>(m_.num_slots_used(CellId(c))));
    return v;
  }
  const auto it =
      std::find(kHexMetricNames.begin(), kHexMetricNames.end(), name);
  if (it == kHexMetricNames.end())
    throw RequestError(400, "unknown metric '" + name + "' (one of " +
                                metric_names().dump() + ")");
  const auto field =
      kHexMetricFields[static_cast<std::size_t>(it - kHexMetricNames.begin())];
  for (const HexQuality& q : quality())
    v.push_back(static_cast<float>(q.*field));
  return v;
}

// The page needs the values of the faces it draws, and the histogram of
// all cells: kHistogramBins bins over [min, max], so that the threshold
// slider's 1000 steps are bin edges and the count under it is exact.
std::string Session::metric(const std::string& name) {
  std::lock_guard lock(mu_);
  const std::vector<float> v = metric_values(name);
  float lo = INFINITY, hi = -INFINITY;
  for (float x : v)
    if (std::abs(x) < 1e29f) lo = std::min(lo, x), hi = std::max(hi, x);
  std::vector<std::uint32_t> hist(kHistogramBins, 0);
  std::uint32_t degenerate = 0;
  const double span = hi > lo ? double(hi) - lo : 1.0;
  for (float x : v) {
    if (!(std::abs(x) < 1e29f)) {
      ++degenerate;
      continue;
    }
    const auto b = static_cast<long>((double(x) - lo) / span * kHistogramBins);
    ++hist[static_cast<std::size_t>(
        std::clamp(b, 0L, long(kHistogramBins) - 1))];
  }
  std::vector<float> faces;
  if (!boundary_rows_) boundary_rows_ = boundary_face_rows(m_, rows());
  faces.reserve(boundary_rows_->size());
  for (std::uint32_t r : *boundary_rows_) faces.push_back(v[r]);
  Blob b;
  b.meta()["name"] = name;
  b.meta()["version"] = version_;
  b.meta()["cells"] = v.size();
  b.meta()["degenerate"] = degenerate;
  b.meta()["min"] = std::isfinite(lo) ? json(lo) : json(nullptr);
  b.meta()["max"] = std::isfinite(hi) ? json(hi) : json(nullptr);
  if (const AcceptableRange* r = hex_acceptable_range(name))
    b.meta()["range"] = {r->lo, r->hi};
  b.add("boundary_values", std::move(faces));
  b.add("histogram", std::move(hist));
  return b.str();
}

}  // namespace tthex::view
