// tthex -- coarsening a set of nodes: passes over them with one Coarsener,
// the refusals counted by rule, and the quality of the coarsened region
// before and after.
#pragma once

#include "core/hex_mesh.h"
#include "core/region.h"
#include "hexmesh/coarsen/coarsen.h"

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace tthex {

struct CoarsenRunOptions {
  CoarsenOptions coarsen;
  //! Passes over the nodes at most; a pass that merges nothing ends the
  //! run, and so does a goal reached (below).
  long passes = 1;
  //! Goal, the region's way: stop once the hexes in `regions` (the cells
  //! whose corner average lies inside one; the whole mesh when empty) are
  //! at most this fraction of what they were. 0: no such goal.
  double target_ratio = 0;
  std::vector<Region> regions;
  //! Goal, the whole mesh's way: stop once it has at most this many hexes.
  //! 0: no such goal.
  std::size_t target_hexes = 0;
  //! Regions that stay fine: a hex with a corner inside one is never merged
  //! (and nodes inside are not tried).
  std::vector<Region> keep;
  //! Called after every attempt (e.g. to log it); may be empty.
  std::function<void(const CoarsenAttempt&)> on_attempt;
};

//! Scaled Jacobian of the coarsened region: before, the merged cells and
//! their face neighbours in the input; after, the parents and theirs.
struct RegionQuality {
  std::size_t hexes_before = 0, hexes_after = 0;
  double min_before = 0, min_after = 0;
  double mean_before = 0, mean_after = 0;
};

struct CoarsenRun {
  std::size_t merged = 0, refused = 0;
  long passes = 0;  //!< passes made
  //! What ended the run: "goal" (reached), "quality-floor" (a pass merged
  //! nothing and the floor refused some of its attempts), "no-progress" (a
  //! pass merged nothing, the floor refused none), "passes" (the limit).
  std::string stopped;
  //! The goal's hexes (in `regions`, or the whole mesh) before and after.
  std::size_t goal_hexes_before = 0, goal_hexes_after = 0;
  //! rule -> attempts. With blocks, a node's attempt in a pass is its
  //! merge in any sweep, or the refusal of the last sweep (pairs).
  std::map<std::string, std::size_t> refused_by;
  //! rule -> refusals of the sweeps of blocks (8 or 4 cells) before it.
  std::map<std::string, std::size_t> block_refused_by;
  //! Repair smoothing (CoarsenOptions::repair_margin): near misses
  //! smoothed and judged again, how many of them merged, and the seconds
  //! they took (part of the run's time; apart, the cost per attempt
  //! without them).
  std::size_t repairs_tried = 0, repaired = 0;
  double repair_seconds = 0;
  double boundary_area = 0;  //!< after the run (the C5 invariant)
  double quality_floor = 0;  //!< the min scaled Jacobian merges had to keep
  RegionQuality region;
};

//! The live nodes inside r, in id order.
std::vector<NodeId> nodes_in(const HexMesh& m, const Region& r);

//! The live nodes inside each region in turn (nodes_in()), for the nodes a
//! run tries. A region with no node inside is a mistake in the region, and
//! "0 merged" would hide it. \throw InvalidInput "<option> <specs[i]>: no
//! node of <name> is inside (its nodes span (x, y, z) - (x, y, z))"
std::vector<NodeId> nodes_in_regions(const HexMesh& m,
                                     const std::vector<Region>& regions,
                                     const std::vector<std::string>& specs,
                                     const std::string& option,
                                     const std::string& name);

//! Coarsens m at each node in turn (nodes removed by an earlier merge are
//! skipped, and so are nodes inside opt.keep), pass after pass until the
//! goal, no progress or opt.passes, reporting progress. Builds the
//! adjacency when m has none.
//! \throw TopologyError as Coarsener's constructor
CoarsenRun coarsen_nodes(HexMesh& m, const std::vector<NodeId>& nodes,
                         const CoarsenRunOptions& opt = {});

//! coarsen_nodes() as the front ends run it (tthex coarsen, the Python
//! module): a mesh with faces matched on one side only is refused first
//! (they would pass for boundary), and the result must pass
//! check_topology(), whose report goes to *check when given.
//! \throw TopologyError "<name>: non-conforming (N faces): ...; coarsening
//! needs a conforming mesh" or "coarsened mesh failed its check: ..."
CoarsenRun coarsen_checked(HexMesh& m, const std::vector<NodeId>& nodes,
                           const CoarsenRunOptions& opt,
                           const std::string& name,
                           TopologyReport* check = nullptr);

}  // namespace tthex
