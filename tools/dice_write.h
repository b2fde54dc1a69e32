// tthex CLI -- dicing a tet mesh into hexes, then smoothing, checking,
// measuring and writing them: what `mesh` and `dice` share.
#pragma once

#include "core/hex_mesh.h"
#include "core/tet_mesh.h"
#include "hexmesh/dice.h"
#include "hexmesh/io/mesh_io.h"
#include "tools/cli.h"
#include "tools/summary.h"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace tthex::cli {

//! "12 hexes"
std::string count(std::size_t n, const char* what);

//! The scaled Jacobian's minimum and mean over a mesh.
struct SjStats {
  double min = 0, mean = 0, max = 0;
};

//! The smallest, mean and largest of sj / of m's scaled Jacobians.
SjStats sj_stats(const std::vector<double>& sj);
SjStats sj_stats(const HexMesh& m);

//! The mesh's quality after each stage (--grade's summary).
using StageQuality = std::vector<std::pair<std::string, SjStats>>;

//! Dices, checks and writes; shared by `mesh` and `dice`.
struct Output {
  bool full_quality = false;  //!< every metric even when not written
  bool check = true;          //!< adjacency and check_topology()
  std::string smooth;         //!< smoothing method, empty = none
  int iterations = 15;
  double slide_curved = 0;  //!< SmoothOptions::curved_slide_angle
  CentroidPlacement centroid = CentroidPlacement::volume;
  //! Called before anything is written, and before a dicing error is
  //! reported: `dice` validates the tets concurrently and throws from here.
  std::function<void()> gate = [] {};
  WriteOptions write;  //!< --drop-transitions, --ascii
  //! Called with the checked hexes before quality and output (`mesh`
  //! measures the boundary's fidelity here and may refuse).
  std::function<void(const HexMesh&)> inspect = [](const HexMesh&) {};
  //! When set, runs after smoothing (`mesh --grade` coarsens here), with
  //! the quality after dicing and smoothing in `stages`.
  std::function<void(HexMesh&, StageQuality&)> grade = nullptr;
  //! When set, runs after the mesh is written (--export).
  std::function<void(const HexMesh&)> finish = nullptr;
};

void dice_and_write(const TetMesh& tets, const std::string& out, Outputs& files,
                    Summary& sum, const Output& opt);

// The options both commands share, in --help order.
inline constexpr Option kCentroid{
    .name = "centroid",
    .type = Type::Choice,
    .meta = "WHERE",
    .help =
        "where each tet's centroid node goes: volume = its centre of volume "
        "(every hex convex with planar faces), shape = moved from there to "
        "raise "
        "the worst scaled Jacobian of the tet's 4 hexes",
    .def = "volume",
    .values = "volume|shape"};
inline constexpr Option kQuality{
    .name = "quality",
    .help =
        "compute every quality metric (a .vtu output then holds them all as "
        "cell "
        "data); otherwise the scaled Jacobian alone (a .vtu holds that one)"};
inline constexpr Option kJson{
    .name = "json",
    .type = Type::Output,
    .meta = "FILE",
    .help = "also write the summary as JSON (keys in docs/cli.md)"};
inline constexpr Option kHexOut{.name = "output",
                                .type = Type::Output,
                                .meta = "OUT",
                                .help = "the hex mesh to write",
                                .values = ".vtu|.msh|.tth",
                                .required = true};

}  // namespace tthex::cli
