// tthex dice: a tet mesh made elsewhere -> 4 hexes per tet -> file.
#include "core/error.h"
#include "core/progress.h"
#include "tetmesh/tet_io.h"
#include "tetmesh/validate.h"
#include "tools/cli.h"
#include "tools/dice_write.h"
#include "tools/summary.h"

#include <cstdio>
#include <future>
#include <string>

namespace tthex::cli {

namespace {

int run_dice(const Args& a) {
  const std::string in = a.positional[0];
  const std::string out = a.text("output");
  const CentroidPlacement centroid =
      parse_centroid_placement(a.text("centroid"));
  Outputs files;
  Summary sum;
  std::printf("tthex dice %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  // the file's ids, for messages (docs/formats.md, "Numbering")
  const TetFile file = read_tet_contents(in);
  TetMesh tets = to_tet_mesh(file);
  TetCheckOptions ids;
  ids.tet_ids = &file.tet_ids;
  ids.node_ids = &file.node_ids;
  sum.stage(
      "read", t.seconds(),
      count(tets.num_tets(), "tets") + ", " + count(tets.num_nodes(), "nodes"));
  // Validate the tets (issue 4): refuse with every problem named, or repair
  // what can be repaired without changing the domain (--repair). Without
  // --repair the check runs on the second core while the tets are diced
  // (dice() itself refuses what it cannot dice), and nothing is written
  // until it has passed.
  Output o{.full_quality = a.has("quality"),
           .check = a.has("check"),
           .smooth = "",
           .iterations = 0,
           .centroid = centroid,
           .write = write_options(a)};
  if (a.has("repair")) {
    Timer tv;
    const TetProblems pr = check_tet_mesh(tets, ids);
    if (!pr.ok()) {
      const TetRepairReport rep = repair_tet_mesh(tets, ids);
      sum.stage("repair", tv.seconds(), rep.describe());
      sum.json().add("repaired", rep.describe());
    } else {
      sum.stage("validate", tv.seconds(), "ok");
    }
    sum.json().add("input", in).add("tets", tets.num_tets());
    dice_and_write(tets, out, files, sum, o);
  } else {
    Timer tv;
    auto pending = std::async(std::launch::async, [&tets, &ids] {
      return check_tet_mesh(tets, ids);
    });
    bool checked = false;
    o.gate = [&] {
      if (checked) return;
      checked = true;
      const TetProblems pr = pending.get();
      if (!pr.ok()) throw InvalidInput(in + ": " + pr.refusal("--repair", ids));
      sum.stage("validate", tv.seconds(), "ok (alongside dicing)");
    };
    sum.json().add("input", in).add("tets", tets.num_tets());
    try {
      dice_and_write(tets, out, files, sum, o);
    } catch (...) {
      if (pending.valid()) pending.wait();  // never leave the thread running
      throw;
    }
  }
  if (a.has("json")) sum.write_json(files, a.text("json"));
  files.commit();
  return kExitOk;
}

const Register reg_dice(Command{
    .name = "dice",
    .summary = "a tet mesh made elsewhere -> 4 hexes per tet (no smoothing)",
    .args = {{"TETS", Type::Input,
              "the tets (every one positive and non-flat; .node/.ele: either "
              "file of "
              "the pair)",
              kTetFormats}},
    .options = {kHexOut,
                kCentroid,
                {.name = "repair",
                 .help =
                     "fix what can be fixed without changing the domain "
                     "(duplicate or unused nodes, inverted tets, ...) instead "
                     "of refusing it"},
                {.name = "check",
                 .help = "also build the half-face adjacency and run the "
                         "topology check (as mesh always does)"},
                kQuality,
                kDropTransitionsOption,
                kAsciiOption,
                kJson},
    .run = run_dice});

}  // namespace

}  // namespace tthex::cli
