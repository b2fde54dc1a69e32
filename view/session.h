// tthex view -- one viewing session: the mesh being inspected, its undo and
// redo steps, and the answers of the JSON API. Every call takes the
// session's lock, so concurrent requests run one after the other. A failed
// step leaves the mesh as it was.
#pragma once

#include "core/hex_mesh.h"
#include "hexmesh/quality/metrics.h"
#include "view/blob.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tthex::view {

//! A request the session refuses: HTTP status and message. The mesh is
//! unchanged.
class RequestError : public std::runtime_error {
 public:
  RequestError(int status, const std::string& what)
      : std::runtime_error(what), status_(status) {}
  [[nodiscard]] int status() const { return status_; }

 private:
  int status_;
};

struct SessionOptions {
  //! Saves are confined to this folder (absolute, canonical).
  std::filesystem::path root;
  //! Undo steps kept (each a copy of the mesh), and the memory they may use
  //! together; the oldest go first, one step is always kept.
  std::size_t max_undo = 32;
  std::size_t max_undo_bytes = std::size_t(3) << 30;
  //! Where the mesh came from (shown by the page).
  std::string source;
};

class Session {
 public:
  //! \pre m.has_adjacency()
  Session(HexMesh m, SessionOptions opt);

  //! GET /api/summary: counts, quality summary, undo/redo depth, version.
  nlohmann::json summary();
  //! GET /api/node/ID (file id).
  nlohmann::json node(const std::string& id);
  //! POST /api/coarsen {"nodes": [...], "n": 2} or {"region": "box:..."}.
  nlohmann::json coarsen(const nlohmann::json& req);
  nlohmann::json undo();
  nlohmann::json redo();
  //! POST /api/smooth {"method": "opt", "iterations": N} (both optional).
  nlohmann::json smooth(const nlohmann::json& req);
  //! POST /api/save {"path": "NAME.ext"}: relative to the root, inside it.
  nlohmann::json save(const nlohmann::json& req);

  //! GET /api/boundary (binary, see geometry.h).
  std::string boundary();
  //! GET /api/cut?axis=x|y|z&offset=D&metric=M (binary; face_values: M of
  //! each exposed face's cell).
  std::string cut(const std::string& axis, const std::string& offset,
                  const std::string& metric);
  //! GET /api/metric?name=M: M of each boundary face's cell (in
  //! boundary()'s order) and a 1000-bin histogram of all cells over
  //! [min, max]; meta min/max/range.
  std::string metric(const std::string& name);

 private:
  struct Step {
    HexMesh mesh;
    std::string what;
  };
  // Caches of the current version, rebuilt on demand.
  const std::vector<HexQuality>& quality();
  const std::vector<std::uint32_t>& rows();
  nlohmann::json summary_locked();
  nlohmann::json build_summary();
  void push_undo(HexMesh before, std::string what);
  void changed();
  NodeId parse_node(const nlohmann::json& v) const;
  //! One value per cell row. \throw RequestError for an unknown metric
  std::vector<float> metric_values(const std::string& name);

  std::mutex mu_;
  HexMesh m_;
  SessionOptions opt_;
  std::uint64_t version_ = 1;
  std::deque<Step> undo_;
  std::vector<Step> redo_;
  Point origin_ = Point::Zero();
  std::optional<std::vector<HexQuality>> quality_;
  std::optional<std::vector<std::uint32_t>> rows_;
  std::optional<std::string> boundary_;
  std::optional<nlohmann::json> summary_;
  std::optional<std::vector<std::uint32_t>> boundary_rows_;
};

//! The rule a coarsening refusal names (CoarsenAttempt::rule), in words.
std::string explain_rule(const std::string& rule);

//! root / rel when rel names a file inside root: no absolute path, no "..",
//! no symbolic link on the way out of root nor as the file itself, an
//! existing folder. \throw RequestError (400 or 403) otherwise
std::filesystem::path confined_path(const std::filesystem::path& root,
                                    const std::string& rel);

}  // namespace tthex::view
