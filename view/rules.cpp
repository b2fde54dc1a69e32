// tthex view -- a coarsening refusal in words, for the page. The rule names
// are the coarsener's (CoarsenAttempt::rule); docs/coarsening.md has the
// checks in the thesis's order.
#include "view/session.h"

#include <array>
#include <utility>

namespace tthex::view {

std::string explain_rule(const std::string& rule) {
  static const std::array<std::pair<const char*, const char*>, 18> kWords = {{
      {"edge-check: 2 or fewer elements",
       "Edge check (thesis 4.6): the node has 2 or fewer elements, so there is "
       "no pair to merge."},
      {"edge-check: on an element edge between two free faces",
       "Edge check (thesis 4.6): the node lies on an element edge where two "
       "boundary faces of "
       "one element meet (a corner or feature edge of the surface); merging "
       "there would cut it off."},
      {"edge-check: free-face normals",
       "Edge check (thesis 4.6): the boundary faces around the node bend by "
       "more than the "
       "edge-check angle (20 degrees); merging would flatten the surface "
       "there."},
      {"element-edge",
       "Element-edge check (thesis 4.7.1): every pair has an element with two "
       "boundary faces on "
       "one edge, or a boundary face that bends away from its neighbour; "
       "merging would lose the edge."},
      {"material",
       "Material check (thesis 4.7.2): the two elements have different "
       "materials."},
      {"generation",
       "Siblings (rule C1): the two elements were merged a different number of "
       "times; the "
       "shift would put nodes in the middle of an uneven edge and distort the "
       "neighbours."},
      {"no-block",
       "The node has no 2x2x2 (or 2x2) block of elements around it."},
      {"face-match",
       "Face match (thesis 4.7.3): no two elements at the node share a full "
       "face (all 4 corners)."},
      {"binary-grading",
       "Binary grading (thesis 4.7.4): a midedge or midface node of an earlier "
       "merge would end "
       "up inside the parent; the mesh would grade by more than 2:1."},
      {"boundary-mismatch",
       "Grading: a side face of the parent would be half on the boundary and "
       "half inside."},
      {"dimple",
       "Surface-dimple check (thesis 4.7.5): the merge would join a surface "
       "element and an "
       "interior one (or two interior ones) at a surface node, making a "
       "dimple."},
      {"boundary-plane",
       "Exact boundary: moving the shared nodes to their midpoints would take "
       "a boundary node "
       "off its (exactly planar) boundary patch; the surface would change."},
      {"grading",
       "Grading: the parent would need a layout the 26-node transition element "
       "cannot hold "
       "(a side face already split 4 ways, or a midface node without its "
       "midedge nodes)."},
      {"boundary-surface",
       "Boundary surface: the merge would change the boundary surface (its "
       "faces would no "
       "longer match the mesh's)."},
      {"verification: distorted",
       "Verification (thesis 4.7.7): the parent or a reshaped neighbour would "
       "have a scaled "
       "Jacobian under the floor (the worse of 0.2 and the mesh's own "
       "minimum): too distorted."},
      {"verification: inverted",
       "Verification (thesis 4.7.7): the parent or a reshaped neighbour would "
       "be inverted "
       "(det J <= 0 at its centroid or a Gauss point)."},
      {"verification: wedge",
       "Wedge test (thesis 4.7.7): det J <= 0 at a node whose two adjacent "
       "faces are nearly "
       "flat (within 3 degrees): the parent would be a wedge."},
      {"no-pair", "No pair of elements at the node could be merged."},
  }};
  for (const auto& [key, words] : kWords)
    if (rule.rfind(key, 0) == 0) return words;
  if (rule == "no such node") return "The node does not exist (any more).";
  return "Refused by the rule '" + rule + "'.";
}

}  // namespace tthex::view
