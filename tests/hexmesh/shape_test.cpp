#include "hexmesh/element/shape.h"
#include "core/error.h"
#include "core/reference_hex.h"
#include "fixtures.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/generate.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <vector>

using namespace tthex;

namespace {

// Every legal mask: any subset of midedges, and midfaces only on faces whose
// 4 midedges are present.
std::vector<SlotMask> legal_masks() {
  std::vector<SlotMask> out;
  for (std::uint32_t e = 0; e < (1u << 12); ++e) {
    const SlotMask base = kCornerMask | (e << 8);
    std::vector<int> full;
    for (int f = 0; f < 6; ++f) {
      bool ok = true;
      for (int k : ref::kFaceEdge[f]) ok &= (e >> k) & 1u;
      if (ok) full.push_back(f);
    }
    for (std::uint32_t fs = 0; fs < (1u << full.size()); ++fs) {
      SlotMask m = base;
      for (std::size_t i = 0; i < full.size(); ++i)
        if ((fs >> i) & 1u) m |= 1u << (20 + full[i]);
      out.push_back(m);
    }
  }
  return out;
}

std::array<double, 3> rst(int s) {
  const auto c = ref::slot_rst(s);
  return {double(c[0]), double(c[1]), double(c[2])};
}

}  // namespace

TEST(Shape, LegalMaskCount) {
  const auto masks = legal_masks();
  // every mask the enumeration makes is legal, and some are not
  for (SlotMask m : masks) ASSERT_TRUE(is_legal_slot_mask(m));
  EXPECT_FALSE(is_legal_slot_mask(kCornerMask | (1u << 20)));
  EXPECT_FALSE(is_legal_slot_mask(0x7fu));
  EXPECT_FALSE(is_legal_slot_mask(kAllSlotsMask | (1u << 26)));
  EXPECT_TRUE(is_legal_slot_mask(kAllSlotsMask));
  EXPECT_GT(masks.size(), 4096u);
}

// Partition of unity (N and dN), exact linear fields and their gradients, at
// random points, for every legal subset of optional nodes.
TEST(Shape, PartitionOfUnityAndLinearCompletenessAllLegalSubsets) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 6; ++i) pts.push_back({u(rng), u(rng), u(rng)});
  pts.push_back({0.0, 0.3, -0.7});  // on a kink plane
  const auto masks = legal_masks();
  ShapeValues sv;
  double worst = 0;
  for (SlotMask m : masks) {
    const double a = u(rng), b0 = u(rng), b1 = u(rng), b2 = u(rng);
    for (const auto& p : pts) {
      transition_shape(m, p[0], p[1], p[2], sv);
      double sum = 0, lin = 0;
      std::array<double, 3> dsum{}, grad{};
      for (int k = 0; k < 26; ++k) {
        if (!(m & (1u << k))) {
          ASSERT_EQ(sv.n[k], 0.0);
          continue;
        }
        const auto c = rst(k);
        const double uk = a + b0 * c[0] + b1 * c[1] + b2 * c[2];
        sum += sv.n[k];
        lin += sv.n[k] * uk;
        for (int d = 0; d < 3; ++d) {
          dsum[d] += sv.dn[k][d];
          grad[d] += sv.dn[k][d] * uk;
        }
      }
      worst = std::max(worst, std::abs(sum - 1));
      worst = std::max(worst,
                       std::abs(lin - (a + b0 * p[0] + b1 * p[1] + b2 * p[2])));
      for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(dsum[d]));
      worst = std::max({worst, std::abs(grad[0] - b0), std::abs(grad[1] - b1),
                        std::abs(grad[2] - b2)});
    }
  }
  EXPECT_LT(worst, 1e-13);
}

TEST(Shape, KroneckerDeltaAllLegalSubsets) {
  ShapeValues sv;
  double worst = 0;
  for (SlotMask m : legal_masks())
    for (int i = 0; i < 26; ++i) {
      if (!(m & (1u << i))) continue;
      const auto p = rst(i);
      transition_shape(m, p[0], p[1], p[2], sv);
      for (int k = 0; k < 26; ++k)
        if (m & (1u << k))
          worst = std::max(worst, std::abs(sv.n[k] - (k == i)));
    }
  EXPECT_LT(worst, 1e-15);
}

TEST(Shape, NoOptionalNodeIsTrilinear) {
  ShapeValues sv;
  for (double r : {-0.9, 0.1, 0.6})
    for (double s : {-0.3, 0.8})
      for (double t : {-1.0, 0.25}) {
        transition_shape(kCornerMask, r, s, t, sv);
        for (int a = 0; a < 8; ++a) {
          const auto& c = ref::kCornerRst[a];
          EXPECT_NEAR(sv.n[a],
                      0.125 * (1 + c[0] * r) * (1 + c[1] * s) * (1 + c[2] * t),
                      1e-15);
        }
        EXPECT_EQ(kink_directions(kCornerMask), 0u);
      }
}

// A graded edge (midedge present) is piecewise linear: it equals the two
// small neighbours' edges a-m and m-b.
TEST(Shape, GradedEdgeIsPiecewiseLinear) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  ShapeValues sv;
  for (int e = 0; e < 12; ++e) {
    // the edge's own midedge, plus random other optional nodes (legal)
    for (SlotMask extra : {SlotMask(0), SlotMask(0x3ffffu << 8)}) {
      SlotMask m = kCornerMask | (1u << (8 + e)) | extra;
      if (!is_legal_slot_mask(m)) continue;
      std::array<double, 26> val;
      for (auto& v : val) v = u(rng);
      const auto pa = rst(ref::kEdge[e][0]), pb = rst(ref::kEdge[e][1]);
      const double ua = val[ref::kEdge[e][0]], ub = val[ref::kEdge[e][1]],
                   um = val[8 + e];
      for (int i = 0; i <= 40; ++i) {
        const double l = i / 40.0;  // a -> b
        std::array<double, 3> p;
        for (int d = 0; d < 3; ++d) p[d] = (1 - l) * pa[d] + l * pb[d];
        transition_shape(m, p[0], p[1], p[2], sv);
        double f = 0;
        for (int k = 0; k < 26; ++k) f += sv.n[k] * val[k];
        const double ref =
            l <= 0.5 ? ua + (um - ua) * (2 * l) : um + (ub - um) * (2 * l - 1);
        EXPECT_NEAR(f, ref, 1e-13) << "edge " << e << " l " << l;
      }
    }
  }
}

// A 4:1 face (4 midedges + midface) is bilinear on each quarter: the field on
// the face is the bilinear interpolation of the 3x3 face lattice.
TEST(Shape, GradedFaceIsBilinearPerQuarter) {
  ShapeValues sv;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const SlotMask m = kAllSlotsMask;
  std::array<double, 26> val;
  for (auto& v : val) v = u(rng);
  // z- face (t = -1): slots at (r,s) lattice
  auto nodal = [&](int i, int j) {  // i,j in {0,1,2}
    for (int k = 0; k < 26; ++k) {
      const auto c = ref::slot_rst(k);
      if (c[0] == i - 1 && c[1] == j - 1 && c[2] == -1) return val[k];
    }
    return 0.0;
  };
  for (double r : {-0.8, -0.3, 0.2, 0.7})
    for (double s : {-0.6, -0.1, 0.4, 0.9}) {
      transition_shape(m, r, s, -1, sv);
      double f = 0;
      for (int k = 0; k < 26; ++k) f += sv.n[k] * val[k];
      const int i = r < 0 ? 0 : 1, j = s < 0 ? 0 : 1;
      const double a = r - (i - 1.0), b = s - (j - 1.0);  // in [0,1]
      const double ref =
          (1 - a) * (1 - b) * nodal(i, j) + a * (1 - b) * nodal(i + 1, j) +
          a * b * nodal(i + 1, j + 1) + (1 - a) * b * nodal(i, j + 1);
      EXPECT_NEAR(f, ref, 1e-13);
    }
}

TEST(Shape, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  ShapeValues a, b, c;
  const auto masks = legal_masks();
  for (int it = 0; it < 300; ++it) {
    const SlotMask m = masks[rng() % masks.size()];
    double p[3] = {u(rng), u(rng), u(rng)};
    bool near_kink = false;
    for (double x : p) near_kink |= std::abs(x) < 1e-3;
    if (near_kink) continue;
    transition_shape(m, p[0], p[1], p[2], a);
    const double h = 1e-6;
    for (int d = 0; d < 3; ++d) {
      double q[3] = {p[0], p[1], p[2]}, w[3] = {p[0], p[1], p[2]};
      q[d] += h;
      w[d] -= h;
      transition_shape(m, q[0], q[1], q[2], b);
      transition_shape(m, w[0], w[1], w[2], c);
      for (int k = 0; k < 26; ++k)
        EXPECT_NEAR((b.n[k] - c.n[k]) / (2 * h), a.dn[k][d], 1e-8);
    }
  }
}

TEST(Shape, QuadratureSplitsOnlyKinkedDirections) {
  EXPECT_EQ(transition_quadrature(kCornerMask).size(), 8u);
  EXPECT_EQ(transition_quadrature(kCornerMask | (1u << 8)).size(),
            16u);  // edge (0,1) along r
  EXPECT_EQ(
      transition_quadrature(kCornerMask | (1u << 24) | (0xfu << 8)).size(),
      32u);
  EXPECT_EQ(transition_quadrature(kAllSlotsMask).size(), 64u);
  for (unsigned d = 0; d < 8; ++d) {
    double w = 0;
    SlotMask m = kCornerMask;
    if (d & 1) m |= 1u << 8;   // r
    if (d & 2) m |= 1u << 9;   // s
    if (d & 4) m |= 1u << 16;  // t
    for (const auto& q : transition_quadrature(m)) {
      w += q.w;
      for (double x : {q.r, q.s, q.t}) EXPECT_NE(x, 0.0);
    }
    EXPECT_NEAR(w, 8.0, 1e-14);
  }
}

// The sub-cell rule integrates N exactly (compared with a 4x4x4-per-octant
// Gauss rule), and the Laplace stiffness of a fully graded element has a
// single zero eigenvalue (constants); one 2x2x2 rule would leave spurious
// modes.
TEST(Shape, SubCellIntegrationExactAndStable) {
  const SlotMask m = kAllSlotsMask;
  ShapeValues sv;
  std::array<double, 26> coarse{}, fine{};
  for (const auto& q : transition_quadrature(m)) {
    transition_shape(m, q.r, q.s, q.t, sv);
    for (int k = 0; k < 26; ++k) coarse[k] += q.w * sv.n[k];
  }
  const double g4[4] = {-0.8611363115940526, -0.3399810435848563,
                        0.3399810435848563, 0.8611363115940526};
  const double w4[4] = {0.3478548451374538, 0.6521451548625461,
                        0.6521451548625461, 0.3478548451374538};
  for (int o = 0; o < 8; ++o)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) {
          const double r = (o & 1 ? 0.5 : -0.5) + 0.5 * g4[i];
          const double s = (o & 2 ? 0.5 : -0.5) + 0.5 * g4[j];
          const double t = (o & 4 ? 0.5 : -0.5) + 0.5 * g4[k];
          transition_shape(m, r, s, t, sv);
          for (int n = 0; n < 26; ++n)
            fine[n] += 0.125 * w4[i] * w4[j] * w4[k] * sv.n[n];
        }
  for (int k = 0; k < 26; ++k) EXPECT_NEAR(coarse[k], fine[k], 1e-14);

  auto zero_eigs = [&](std::span<const QuadPoint> rule) {
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(26, 26);
    for (const auto& q : rule) {
      transition_shape(m, q.r, q.s, q.t, sv);
      for (int a = 0; a < 26; ++a)
        for (int b = 0; b < 26; ++b)
          for (int d = 0; d < 3; ++d)
            K(a, b) += q.w * sv.dn[a][d] * sv.dn[b][d];
    }
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
    int z = 0;
    for (int i = 0; i < 26; ++i) z += std::abs(ev[i]) < 1e-10;
    return z;
  };
  EXPECT_EQ(zero_eigs(transition_quadrature(m)), 1);
  EXPECT_GT(zero_eigs(transition_quadrature(kCornerMask)), 1);  // 2x2x2 only
}

// Isoparametric element on a distorted transition hex: physical gradients of
// a linear field are exact at every quadrature point, volume = octant volume.
TEST(Shape, ElementBasisReproducesLinearFieldsOnDistortedHex) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  HexMesh m = box_mesh(1, 1, 1, 1, 1, 1);
  for (std::size_t v = 0; v < 8; ++v)
    m.set_point(NodeId(v), m.point(NodeId(v)) + Point(u(rng), u(rng), u(rng)));
  const CellId c(0);
  // optional nodes at perturbed positions on edges 0, 1, 2, 3 and face z- (24)
  for (int s : {8, 9, 10, 11, 24, 17}) {
    Point p = Point::Zero();
    if (s < 20) {
      p = 0.5 * (m.point(m.corners(c)[ref::kEdge[s - 8][0]]) +
                 m.point(m.corners(c)[ref::kEdge[s - 8][1]]));
    } else {
      for (int k : ref::kFace[s - 20]) p += 0.25 * m.point(m.corners(c)[k]);
    }
    m.set_slot(c, s, m.add_node(p + Point(u(rng), u(rng), u(rng)) * 0.3));
  }
  ASSERT_TRUE(is_legal_slot_mask(slot_mask(m, c)));
  const ElementBasis b = element_basis(m, c);
  EXPECT_EQ(b.n, 14);
  double vol = 0;
  for (const auto& o : transition_octants(m, c)) vol += trilinear_volume(o);
  EXPECT_NEAR(b.volume, vol, 1e-13);
  const Eigen::Vector3d g(0.3, -1.2, 0.7);
  for (const auto& q : b.qp) {
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int i = 0; i < b.n; ++i)
      grad += Eigen::Vector3d(q.dndx[i][0], q.dndx[i][1], q.dndx[i][2]) *
              (2.0 + g.dot(m.point(b.node[i])));
    EXPECT_LT((grad - g).norm(), 1e-12);
  }
}

TEST(Shape, ElementBasisRefusesInvertedHex) {
  HexMesh m = box_mesh(1, 1, 1, 1, 1, 1);
  m.set_point(NodeId(6), Point(-1, -1, -1));
  EXPECT_THROW(element_basis(m, CellId(0)), InvalidInput);
}
