// TetGen behind one seam: the only file that includes tetgen.h.
//
// Numbering: we fill the tetgenio with firstnumber = 0 and pass "z" (zero
// based output) as well, then subtract out.firstnumber from every index we
// read back, so the result does not depend on which of the two TetGen
// honours.
//
// Isolation: TetGen does not only fail by throwing. Debian's libtet is built
// with TETLIBRARY, so terminatetetgen() throws the exit code as an int (1 out
// of memory, 2 internal error, 3 self-intersection, 4 small feature, 5 close
// facets, 10 input error), but on bad input it also dereferences null
// pointers (bones.off, which intersects itself, segfaults libtet 1.5.0) and
// some paths call exit(). So TetGen runs in a forked child process: the
// child writes the mesh to an unnamed temporary file and _exit()s with 0, or
// with TetGen's int code; the parent turns a non-zero status or a signal into
// BackendError with TetGen's last printed lines, and never dies with it.
// The child's stdout (TetGen's printf chatter, which "Q" does not fully
// silence) goes to another temporary file unless verbose. fork() copies the
// address space lazily, so the cost is a few milliseconds.
//
// Volume bound: TetGen enforces -a during refinement, but its optimisation
// (-O, flips and smoothing) then grows a few tets past it (on the fandisk at
// -a2e-6, 252 of 481,411, by up to 42 %). Those tets are bisected
// (tetmesh/bisect.h); only if that does not meet the bound is the surface
// meshed again with -O0, which keeps the bound exactly.

#include <signal.h>
#include <sys/wait.h>
#include <tetgen.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/parse.h"
#include "core/predicates.h"
#include "core/progress.h"
#include "tetmesh/bisect.h"
#include "tetmesh/tetrahedralize.h"
#include "tetmesh/validate.h"

namespace tthex {

namespace {

std::string fmt(double v) {
  char buf[400];
  // fixed notation: TetGen's switch parser reads digits and '.', and 'e'
  // is itself a switch letter
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (r.ec != std::errc()) return std::to_string(v);
  return std::string(buf, r.ptr);
}

// TetGen's -S budget: its counter is an int.
std::size_t point_budget(const TetOptions& opt) {
  return std::min<std::size_t>(opt.max_added_points,
                               std::numeric_limits<int>::max());
}

std::string fmt3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// An unnamed temporary file, closed on destruction.
class TempFile {
 public:
  TempFile() : f_(std::tmpfile()) {
    if (!f_)
      throw BackendError(std::string("TetGen: cannot create a temporary "
                                     "file: ") +
                         std::strerror(errno));
  }
  ~TempFile() { std::fclose(f_); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] std::FILE* get() const { return f_; }
  [[nodiscard]] int fd() const { return ::fileno(f_); }
  // Whole content (from the start).
  [[nodiscard]] std::string read_all() const {
    std::string text;
    std::fseek(f_, 0, SEEK_SET);
    char buf[1 << 16];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f_)) > 0) text.append(buf, n);
    return text;
  }

 private:
  std::FILE* f_;
};

// The last few non-empty lines of text, joined by " | ".
std::string tail(const std::string& text, std::size_t max_lines = 4) {
  std::vector<std::string> lines;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) {
    const auto b = l.find_first_not_of(" \t\r");
    if (b != std::string::npos) lines.push_back(l.substr(b));
  }
  std::string out;
  const std::size_t first =
      lines.size() > max_lines ? lines.size() - max_lines : 0;
  for (std::size_t i = first; i < lines.size(); ++i) {
    if (!out.empty()) out += " | ";
    out += lines[i];
  }
  return out;
}

constexpr int kWriteFailed = 120;  // child exit codes beyond TetGen's
constexpr int kUnknownException = 121;
constexpr std::int32_t kCodeMagic = 0x74677278;  // written before _exit(code)

std::string tetgen_error(int code) {
  switch (code) {
    case 1:
      return "out of memory";
    case 2:
      return "internal error";
    case 3:
      return "the input surface intersects itself";
    case 4:
      return "a very small input feature was detected (below TetGen's "
             "tolerance)";
    case 5:
      return "two very close input facets were detected";
    case 10:
      return "input error";
    case kWriteFailed:
      return "could not write its result to a temporary file";
    case kUnknownException:
      return "unknown exception";
    default:
      return "exit code " + std::to_string(code);
  }
}

// TetGen's raw output, as the child process hands it over.
struct RawMesh {
  std::int64_t first = 0, np = 0, nt = 0, corners = 0, nattr = 0;
  std::vector<double> points, attrs;
  std::vector<int> tets;
};

bool write_raw(std::FILE* f, const tetgenio& out) {
  const std::int64_t h[5] = {out.firstnumber, out.numberofpoints,
                             out.numberoftetrahedra, out.numberofcorners,
                             out.numberoftetrahedronattributes};
  const auto np = static_cast<std::size_t>(std::max(0, out.numberofpoints));
  const auto nt = static_cast<std::size_t>(std::max(0, out.numberoftetrahedra));
  const auto nc = static_cast<std::size_t>(std::max(0, out.numberofcorners));
  const auto na =
      static_cast<std::size_t>(std::max(0, out.numberoftetrahedronattributes));
  bool ok = std::fwrite(h, sizeof h, 1, f) == 1;
  if (np && out.pointlist)
    ok = ok && std::fwrite(out.pointlist, sizeof(double), 3 * np, f) == 3 * np;
  if (nt && out.tetrahedronlist)
    ok = ok &&
         std::fwrite(out.tetrahedronlist, sizeof(int), nc * nt, f) == nc * nt;
  if (nt && na && out.tetrahedronattributelist)
    ok = ok && std::fwrite(out.tetrahedronattributelist, sizeof(double),
                           na * nt, f) == na * nt;
  return std::fflush(f) == 0 && ok;
}

RawMesh read_raw(const std::string& d, const std::string& sw) {
  RawMesh r;
  std::size_t pos = 0;
  auto take = [&](void* dst, std::size_t bytes) {
    if (bytes == 0) return;
    if (d.size() - pos < bytes)
      throw BackendError("TetGen (-" + sw + "): truncated result");
    std::memcpy(dst, d.data() + pos, bytes);
    pos += bytes;
  };
  std::int64_t h[5];
  take(h, sizeof h);
  r.first = h[0];
  r.np = h[1];
  r.nt = h[2];
  r.corners = h[3];
  r.nattr = h[4];
  if (r.np < 0 || r.nt <= 0 || r.corners != 4 || r.nattr < 0)
    throw BackendError("TetGen (-" + sw +
                       ") produced no tetrahedra (is the surface closed?)");
  r.points.resize(3 * static_cast<std::size_t>(r.np));
  r.tets.resize(4 * static_cast<std::size_t>(r.nt));
  take(r.points.data(), r.points.size() * sizeof(double));
  take(r.tets.data(), r.tets.size() * sizeof(int));
  if (d.size() - pos ==
      static_cast<std::size_t>(r.nattr * r.nt) * sizeof(double)) {
    r.attrs.resize(static_cast<std::size_t>(r.nattr * r.nt));
    take(r.attrs.data(), r.attrs.size() * sizeof(double));
  } else {
    r.nattr = 0;
  }
  return r;
}

// Waits for the TetGen child: polls (1 ms at first, then up to 50 ms, so a
// small run loses no time), reports the share of the time limit spent, and
// kills the child at the limit (0: none).
// \throw LimitExceeded at the limit, BackendError when waitpid fails
int wait_tetgen(pid_t pid, double limit, const std::string& sw) {
  const Timer clock;
  // ticks of 4096 per poll: Progress reports at multiples of 4096
  constexpr std::size_t kTick = 4096;
  constexpr double kMaxPoll = 0.05;
  const std::size_t polls =
      limit > 0 ? static_cast<std::size_t>(limit / kMaxPoll) + 1 : 0;
  Progress progress("tetrahedralize (TetGen, share of its time limit)",
                    polls * kTick);
  int status = 0;
  double poll = 0.001;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR)
      throw BackendError(std::string("TetGen: waitpid failed: ") +
                         std::strerror(errno));
    const double t = clock.seconds();
    if (limit > 0 && t > limit) {
      ::kill(pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      throw LimitExceeded("TetGen (-" + sw + ") was stopped after " +
                          fmt3(limit) +
                          " s, its time limit, still refining: small angles "
                          "in the surface can keep it splitting without end");
    }
    if (limit > 0)
      progress.tick(static_cast<std::size_t>(t / kMaxPoll) * kTick);
    ::usleep(static_cast<useconds_t>(poll * 1e6));
    poll = std::min(kMaxPoll, 2 * poll);
  }
  progress.finish();
  return status;
}

// Runs TetGen on in with switches sw in a child process, for at most
// `limit` seconds (0: no limit).
// \throw BackendError when TetGen fails, crashes or exits; LimitExceeded
// at the time limit
RawMesh run_tetgen(tetgenio& in, std::string sw, bool verbose, double limit) {
  TempFile result, log;
  std::fflush(nullptr);  // nothing buffered may be written twice
  const pid_t pid = ::fork();
  if (pid < 0)
    throw BackendError(std::string("TetGen: fork failed: ") +
                       std::strerror(errno));
  if (pid == 0) {  // child: never returns
    if (!verbose) {
      ::dup2(log.fd(), 1);
      ::dup2(log.fd(), 2);
    }
    int code = 0;
    tetgenio out;
    try {
      tetrahedralize(sw.data(), &in, &out);
      code = write_raw(result.get(), out) ? 0 : kWriteFailed;
    } catch (int c) {
      code = c > 0 && c < kWriteFailed ? c : 2;
    } catch (const std::bad_alloc&) {
      code = 1;
    } catch (...) {
      code = kUnknownException;
    }
    if (code != 0) {  // the record that tells our exit from anyone else's
      const std::int32_t rec[2] = {kCodeMagic, code};
      std::fseek(result.get(), 0, SEEK_SET);
      std::fwrite(rec, sizeof rec, 1, result.get());
      std::fflush(result.get());
    }
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(code);
  }
  const int status = wait_tetgen(pid, limit, sw);
  auto failure = [&](const std::string& what) {
    std::string msg = "TetGen (-" + sw + ") failed: " + what;
    if (const std::string t = tail(log.read_all()); !t.empty())
      msg += " [TetGen: " + t + "]";
    return BackendError(msg);
  };
  if (WIFSIGNALED(status))
    throw failure(std::string("crashed with signal ") +
                  std::to_string(WTERMSIG(status)) + " (" +
                  ::strsignal(WTERMSIG(status)) +
                  "); the input is probably self-intersecting or degenerate");
  if (!WIFEXITED(status)) throw failure("stopped abnormally");
  const std::string d = result.read_all();
  if (const int code = WEXITSTATUS(status); code != 0) {
    std::int32_t rec[2] = {0, 0};
    if (d.size() >= sizeof rec) std::memcpy(rec, d.data(), sizeof rec);
    if (rec[0] == kCodeMagic && rec[1] == code)
      throw failure(tetgen_error(code));
    // TetGen (or a sanitizer) called exit() itself
    throw failure("the TetGen process exited with status " +
                  std::to_string(code));
  }
  return read_raw(d, sw);
}

void validate(const TriSurface& s, const TetOptions& opt) {
  if (s.triangles.empty())
    throw InvalidInput("tetrahedralize: the surface has no triangles");
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (std::uint32_t v : s.triangles[t])
      if (v >= s.points.size())
        throw InvalidInput("tetrahedralize: triangle " + std::to_string(t) +
                           ": vertex index " + std::to_string(v) +
                           " out of range");
  for (std::size_t v = 0; v < s.points.size(); ++v)
    if (!s.points[v].allFinite())
      throw InvalidInput("tetrahedralize: vertex " + std::to_string(v) +
                         ": non-finite coordinate");
  if (s.points.size() > 0x7ffffff0u || s.triangles.size() > 0x7ffffff0u)
    throw InvalidInput("tetrahedralize: surface too large for TetGen");
  auto bad = [](double x) { return !std::isfinite(x) || x < 0; };
  if (bad(opt.max_volume) || bad(opt.edge_size) || bad(opt.radius_edge) ||
      bad(opt.min_dihedral) || bad(opt.time_limit_seconds))
    throw InvalidInput(
        "tetrahedralize: options must be finite and non-negative");
  if (opt.radius_edge > 0 && opt.radius_edge < 1.0)
    throw InvalidInput("tetrahedralize: radius-edge ratio " +
                       fmt(opt.radius_edge) +
                       " below 1.0 (TetGen may not terminate)");
  if (opt.min_dihedral >= 70)
    throw InvalidInput("tetrahedralize: minimum dihedral angle " +
                       fmt(opt.min_dihedral) + " is unreachable");
  if (!std::isfinite(opt.max_dihedral) ||
      (opt.max_dihedral != 0 &&
       (opt.max_dihedral <= 70.6 || opt.max_dihedral >= 180)))
    throw InvalidInput("tetrahedralize: maximum dihedral angle " +
                       fmt(opt.max_dihedral) +
                       " outside (70.6, 180) degrees (0 = TetGen's own)");
  if (!opt.zones.empty() && opt.radius_edge <= 0)
    throw InvalidInput(
        "tetrahedralize: size zones need quality meshing "
        "(a radius-edge bound > 0: TetGen asks for sizes only while it "
        "refines)");
  if (!opt.zones.empty() && !(opt.grading > 1 && std::isfinite(opt.grading)))
    throw InvalidInput("tetrahedralize: grading " + fmt(opt.grading) +
                       " must be > 1");
  for (const SizeZone& z : opt.zones)
    if (!(z.size > 0 && std::isfinite(z.size)))
      throw InvalidInput("tetrahedralize: a size zone's size " + fmt(z.size) +
                         " must be > 0");
  if (opt.optimize_level < 0 || opt.optimize_level > 10)
    throw InvalidInput("tetrahedralize: optimize level " +
                       std::to_string(opt.optimize_level) + " outside 0-10");
}

double volume_bound(const TetOptions& opt) {
  if (opt.max_volume > 0) return opt.max_volume;
  if (opt.edge_size > 0) return edge_volume_bound(opt.edge_size);
  return 0;
}

// The TetGen input: only the points that triangles use (TetGen would insert
// any other point inside the solid as a node), facets numbered from 0.
// One facet of `in` per polygon of s (polygons), else per triangle.
void fill_input(const TriSurface& s, tetgenio& in, bool polygons) {
  std::vector<int> new_id(s.points.size(), -1);
  std::vector<std::uint32_t> old_id;
  for (const auto& t : s.triangles)
    for (std::uint32_t v : t)
      if (new_id[v] < 0) {
        new_id[v] = static_cast<int>(old_id.size());
        old_id.push_back(v);
      }
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(old_id.size());
  in.pointlist = new REAL[3 * old_id.size()];
  for (std::size_t i = 0; i < old_id.size(); ++i)
    for (int c = 0; c < 3; ++c)
      in.pointlist[3 * i + c] = s.points[old_id[i]][c];
  const std::size_t nf = polygons ? s.polygons.size() : s.triangles.size();
  in.numberoffacets = static_cast<int>(nf);
  in.facetlist = new tetgenio::facet[nf];
  in.facetmarkerlist = new int[nf];
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t* v =
        polygons ? s.polygons[f].data() : s.triangles[f].data();
    const std::size_t n = polygons ? s.polygons[f].size() : 3;
    tetgenio::facet& fc = in.facetlist[f];
    tetgenio::init(&fc);
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fc.polygonlist[0]);
    fc.polygonlist[0].numberofvertices = static_cast<int>(n);
    fc.polygonlist[0].vertexlist = new int[n];
    for (std::size_t k = 0; k < n; ++k)
      fc.polygonlist[0].vertexlist[k] = new_id[v[k]];
    in.facetmarkerlist[f] = 1;
  }
}

// Builds the TetMesh: referenced nodes only, in TetGen's order (input
// points first), every tet positive.
TetMesh to_tet_mesh(const RawMesh& r, const std::string& sw) {
  const auto np = static_cast<std::size_t>(r.np);
  const auto nt = static_cast<std::size_t>(r.nt);
  std::vector<std::uint32_t> node(np, NodeId::kInvalid);
  for (int& v : const_cast<std::vector<int>&>(r.tets)) {
    v -= static_cast<int>(r.first);
    if (v < 0 || static_cast<std::size_t>(v) >= np)
      throw BackendError("TetGen (-" + sw + ") produced a node index " +
                         std::to_string(v + r.first) + " out of range");
    node[static_cast<std::size_t>(v)] = 0;
  }
  TetMesh m;
  m.reserve(np, nt);
  for (std::size_t v = 0; v < np; ++v)
    if (node[v] != NodeId::kInvalid)
      node[v] = m.add_node(Point(r.points[3 * v], r.points[3 * v + 1],
                                 r.points[3 * v + 2]))
                    .idx();
  const auto na = static_cast<std::size_t>(r.nattr);
  for (std::size_t t = 0; t < nt; ++t) {
    TetCorners c;
    for (std::size_t k = 0; k < 4; ++k)
      c[k] = NodeId(node[static_cast<std::size_t>(r.tets[4 * t + k])]);
    // TetGen's tets already have det[b-a, c-a, d-a] > 0 (checked on its
    // .ele output); decide with the exact predicate regardless.
    const int o =
        orient3d(m.point(c[0]), m.point(c[1]), m.point(c[2]), m.point(c[3]));
    if (o == 0)
      throw BackendError("TetGen (-" + sw + ") produced a flat tet (" +
                         std::to_string(t) + ")");
    if (o < 0) std::swap(c[2], c[3]);
    const int material =
        na > 0 ? static_cast<int>(std::lround(r.attrs[t * na])) : 0;
    m.add_tet(c, material);
  }
  return m;
}

// The zones of the run in progress: TetGen's callback takes no user data.
// Set before the fork, so the TetGen child reads its own copy.
const TetOptions* g_sizing = nullptr;

// TetGen's tetunsuitable callback: split a tet whose volume exceeds the
// bound of the target edge length at its centroid (the -a bound's rule,
// applied pointwise).
bool size_unsuitable(REAL* a, REAL* b, REAL* c, REAL* d, REAL*, REAL) {
  const Point pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]), pc(c[0], c[1], c[2]),
      pd(d[0], d[1], d[2]);
  const double h = target_edge_size(*g_sizing, 0.25 * (pa + pb + pc + pd));
  if (!std::isfinite(h)) return false;
  const double v = std::abs((pb - pa).dot((pc - pa).cross(pd - pa))) / 6.0;
  return v > edge_volume_bound(h);
}

// A tet is flat when its normalized volume (1 for a regular tet) is below
// this.
constexpr double kFlatTet = 1e-10;

// How many of m's first nodes are the input's vertices: to_tet_mesh() keeps
// TetGen's order (the input's points first) and drops unused points.
std::size_t input_vertices(const TetMesh& m, const TriSurface& s) {
  std::size_t k = 0;
  for (const Point& p : s.points)
    if (k < m.num_nodes() && m.point(NodeId(k)) == p) ++k;
  return k;
}

// TetGen leaves, rarely, a flat tet against the boundary where two facets
// are coplanar (joint at -a 9.66e-6: normalized volume 4e-16, two of its
// faces on the boundary). Its 4 hexes are as flat, and its corners are
// boundary nodes that smoothing may not move: the dicing check failed on
// it, smoothed or not. Such a tet is removed as repair_tet_mesh() removes
// one: the boundary then runs over its other two faces, within its
// thickness of the old one. Every input vertex must stay (a Steiner point
// that only the flat tet used goes with it). A flat tet inside the solid
// stays: its nodes are interior, and smoothing moves them apart.
std::size_t remove_flat_tets(TetMesh& m, std::size_t input_vertices) {
  // one pass over the tets first: the whole check builds the face table
  if (!has_flat_tets(m, kFlatTet)) return 0;
  TetCheckOptions o;
  o.sliver_threshold = kFlatTet;
  o.keep_slivers = true;
  const TetProblems p = check_tet_mesh(m, o);
  if (p.slivers.empty() && p.zero_volume.empty()) return 0;
  TetMesh w = m;
  TetRepairReport rep;
  try {
    rep = repair_tet_mesh(w, o);
  } catch (const TopologyError& e) {
    throw BackendError(std::string("TetGen's tets: ") + e.what());
  }
  for (std::size_t v = 0; v < input_vertices; ++v)
    if (v >= rep.new_to_old_node.size() || rep.new_to_old_node[v] != v)
      return 0;  // the flat tets stay: the boundary keeps its vertices
  m = std::move(w);
  return rep.removed_tets;
}

// The smallest angle of s's triangles, in degrees: what makes TetGen's
// refinement cascade (each needle it must keep is a small input angle).
double smallest_angle_deg(const TriSurface& s, std::size_t& where) {
  double best = 180;
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Point& p = s.points[s.triangles[t][k]];
      const Point u = s.points[s.triangles[t][(k + 1) % 3]] - p;
      const Point w = s.points[s.triangles[t][(k + 2) % 3]] - p;
      const double a =
          std::atan2(u.cross(w).norm(), u.dot(w)) * (180.0 / std::numbers::pi);
      if (a < best) {
        best = a;
        where = t;
      }
    }
  return best;
}

// A run that used all of -S's points stopped refining before its bounds
// held: refused, with the surface's smallest angle, the usual cause.
// `given`: the points TetGen was given (fill_input() passes only those the
// triangles use).
void check_point_budget(const RawMesh& raw, std::int64_t given,
                        const TriSurface& s, const TetOptions& opt,
                        const std::string& sw) {
  if (opt.max_added_points == 0) return;
  const auto added =
      static_cast<std::size_t>(std::max<std::int64_t>(0, raw.np - given));
  if (added < point_budget(opt)) return;
  std::size_t where = 0;
  const double angle = smallest_angle_deg(s, where);
  throw LimitExceeded(
      "TetGen (-" + sw + ") added its whole budget of " +
      std::to_string(added) + " points to the " + std::to_string(given) +
      " of the surface before its bounds " +
      "held (the surface's smallest angle is " + fmt3(angle) +
      " deg, in triangle " + std::to_string(where) +
      "; small angles make TetGen refine far past the sizes asked)");
}

// Whether s's polygons can be TetGen's facets: each a loop of 3 or more
// vertices of s, their fan split the triangles (the polygons of a surface
// whose triangles were changed since are ignored).
bool use_polygons(const TriSurface& s) {
  if (s.polygons.empty()) return false;
  const auto sorted = [](std::array<std::uint32_t, 3> t) {
    std::sort(t.begin(), t.end());
    return t;
  };
  std::size_t t = 0;
  for (const auto& p : s.polygons) {
    if (p.size() < 3) return false;
    for (std::uint32_t v : p)
      if (v >= s.points.size()) return false;
    // the fan's triangles, in either orientation (the solid check may flip)
    for (std::size_t i = 1; i + 1 < p.size(); ++i, ++t)
      if (t >= s.triangles.size() ||
          sorted(s.triangles[t]) != sorted({p[0], p[i], p[i + 1]}))
        return false;
  }
  return t == s.triangles.size();
}

// tetrahedralize() with one facet per polygon of s (polygons) or per
// triangle.
TetMesh tetrahedralize_facets(const TriSurface& s, const TetOptions& opt,
                              bool polygons, TetgenReport& rep) {
  tetgenio in;
  fill_input(s, in, polygons);
  if (!opt.zones.empty()) {
    g_sizing = &opt;
    in.tetunsuitable = &size_unsuitable;
  }
  const double bound = volume_bound(opt);
  TetOptions o = opt;
  o.max_volume = bound;
  for (;;) {
    const std::string sw = tetgen_switches(o);
    RawMesh raw = run_tetgen(in, sw, opt.verbose, opt.time_limit_seconds);
    check_point_budget(raw, in.numberofpoints, s, opt, sw);
    TetMesh m = to_tet_mesh(raw, sw);
    rep = {.switches = sw};
    bool within = bound <= 0 || o.optimize_level == 0;
    if (!within) {  // a mesh within the bound costs one pass over the tets
      const BisectStats b = bisect_oversized(m, {.max_volume = bound});
      rep.oversized = b.over;
      rep.bisected_edges = b.edges;
      within = b.met;
    }
    if (within) {
      rep.flat_removed = remove_flat_tets(m, input_vertices(m, s));
      return m;
    }
    o.optimize_level = 0;  // no optimisation: the bound holds exactly
  }
}

}  // namespace

std::string tetgen_switches(const TetOptions& opt) {
  std::string sw = "pz";  // PLC input, zero-based numbering
  if (!opt.split_boundary) sw.append(1, 'Y');
  if (opt.radius_edge > 0) {
    sw.append(1, 'q').append(fmt(opt.radius_edge));
    if (opt.min_dihedral > 0) sw.append(1, '/').append(fmt(opt.min_dihedral));
  }
  if (const double a = volume_bound(opt); a > 0)
    sw.append(1, 'a').append(fmt(a));
  if (opt.max_added_points > 0)
    sw.append(1, 'S').append(std::to_string(point_budget(opt)));
  sw.append(1, 'O').append(std::to_string(opt.optimize_level));
  if (opt.max_dihedral > 0) sw.append("o/").append(fmt(opt.max_dihedral));
  sw.append(1, opt.verbose ? 'V' : 'Q');
  return sw;
}

TetMesh tetrahedralize(const TriSurface& s, const TetOptions& opt,
                       TetgenReport* report) {
  validate(s, opt);
  TetgenReport scratch;
  TetgenReport& rep = report ? *report : scratch;
  if (use_polygons(s)) try {
      return tetrahedralize_facets(s, opt, true, rep);
    } catch (const BackendError&) {
      // TetGen refused the polygons as facets (too far from planar for its
      // facet triangulation): their fan split, which passed the solid check
    }
  return tetrahedralize_facets(s, opt, false, rep);
}

}  // namespace tthex
