#include "hexmesh/generate.h"

#include "core/error.h"

#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace tthex {

HexMesh box_mesh(int nx, int ny, int nz, double lx, double ly, double lz) {
  if (nx < 1 || ny < 1 || nz < 1 || !(lx > 0) || !(ly > 0) || !(lz > 0))
    throw InvalidInput("box: counts must be >= 1 and sizes > 0");
  HexMesh m;
  auto id = [&](int i, int j, int k) {
    return NodeId((static_cast<std::size_t>(k) * (ny + 1) + j) * (nx + 1) + i);
  };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.add_node(Point(lx * i / nx, ly * j / ny, lz * k / nz));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        m.add_hex({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
                   id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1),
                   id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
  m.build_adjacency();
  return m;
}

HexMesh cylinder_mesh(double r, double h, int n, int nr, int nz,
                      double grading) {
  if (!(r > 0) || !(h > 0) || n < 1 || nr < 1 || nz < 1 || !(grading > 0))
    throw InvalidInput("cylinder: sizes must be > 0 and counts >= 1");
  // A 2-D O-grid in the unit disk: core square [-a,a]^2 with a = r/2 on
  // (2n+1)^2 lattice... the core is n x n cells over [-a, a]; ring k (0..nr)
  // blends the square's boundary to the circle.
  const double a = 0.5 * r;
  std::map<std::pair<int, int>, int> index;  // (ring/core coords) -> 2-D id
  std::vector<Point> pts2;
  auto add2 = [&](int key1, int key2, double x, double y) {
    auto [it, ok] = index.emplace(std::make_pair(key1, key2),
                                  static_cast<int>(pts2.size()));
    if (ok) pts2.emplace_back(x, y, 0);
    return it->second;
  };
  std::vector<std::array<int, 4>> quads;
  // core lattice (i,j) in [0,n]^2, keys offset so they never clash with rings
  auto core = [&](int i, int j) {
    return add2(i, j, -a + 2 * a * i / n, -a + 2 * a * j / n);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      quads.push_back(
          {core(i, j), core(i + 1, j), core(i + 1, j + 1), core(i, j + 1)});
  // square boundary, counter-clockwise, 4n points starting at (-a,-a)
  std::vector<std::pair<int, int>> loop;
  for (int i = 0; i < n; ++i) loop.emplace_back(i, 0);
  for (int j = 0; j < n; ++j) loop.emplace_back(n, j);
  for (int i = n; i > 0; --i) loop.emplace_back(i, n);
  for (int j = n; j > 0; --j) loop.emplace_back(0, j);
  const int L = static_cast<int>(loop.size());
  double total = 0, step = 1;
  for (int k = 0; k < nr; ++k, step *= grading) total += step;
  std::vector<double> t(nr + 1, 0.0);
  step = 1;
  for (int k = 1; k <= nr; ++k, step *= grading) t[k] = t[k - 1] + step / total;
  auto ring = [&](int k, int s) {
    s = (s % L + L) % L;
    if (k == 0) return core(loop[s].first, loop[s].second);
    const Point sq(-a + 2 * a * loop[s].first / n,
                   -a + 2 * a * loop[s].second / n, 0);
    const double ang = std::atan2(sq.y(), sq.x());
    const Point c(r * std::cos(ang), r * std::sin(ang), 0);
    const Point p = (1 - t[k]) * sq + t[k] * c;
    return add2(1000000 + k, s, p.x(), p.y());
  };
  for (int k = 0; k < nr; ++k)
    for (int s = 0; s < L; ++s)
      quads.push_back(
          {ring(k, s), ring(k + 1, s), ring(k + 1, s + 1), ring(k, s + 1)});
  HexMesh m;
  const int np = static_cast<int>(pts2.size());
  for (int z = 0; z <= nz; ++z)
    for (const Point& p : pts2) m.add_node(Point(p.x(), p.y(), h * z / nz));
  for (int z = 0; z < nz; ++z)
    for (auto q : quads) {
      // orient the quad counter-clockwise seen from +z
      const Point& p0 = pts2[q[0]];
      const double cr = (pts2[q[1]] - p0).cross(pts2[q[3]] - p0).z();
      if (cr < 0) std::swap(q[1], q[3]);
      HexCorners c;
      for (int i = 0; i < 4; ++i) {
        c[i] = NodeId(z * np + q[i]);
        c[i + 4] = NodeId((z + 1) * np + q[i]);
      }
      m.add_hex(c);
    }
  m.build_adjacency();
  return m;
}

TetMesh kuhn_tets(int n, double jitter, unsigned seed, bool two_materials) {
  if (n < 1 || !(jitter >= 0) || jitter >= 0.5)
    throw InvalidInput("kuhn_tets: n must be >= 1 and jitter in [0, 0.5)");
  TetMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  auto id = [n](int i, int j, int k) {
    return NodeId((static_cast<std::size_t>(k) * (n + 1) + j) * (n + 1) + i);
  };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        Point p(i, j, k);
        const int c[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          if (jitter > 0 && c[a] > 0 && c[a] < n) p[a] += u(rng);
        m.add_node(p);
      }
  // paths from the cube's corner (0,0,0) to (1,1,1) along the 6 orders
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                           {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms) {
          int x[3] = {i, j, k};
          TetCorners t;
          t[0] = id(x[0], x[1], x[2]);
          for (int s = 0; s < 3; ++s) {
            ++x[p[s]];
            t[s + 1] = id(x[0], x[1], x[2]);
          }
          if (tet_volume(m.point(t[0]), m.point(t[1]), m.point(t[2]),
                         m.point(t[3])) < 0)
            std::swap(t[2], t[3]);
          m.add_tet(t, two_materials ? (i < n / 2 ? 1 : 2) : 0);
        }
  return m;
}

}  // namespace tthex
