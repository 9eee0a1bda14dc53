// CGAL peer: Constrained_Delaunay_triangulation_2 with the
// Exact_predicates_inexact_constructions_kernel and No_constraint_intersection_tag (rings
// never cross), and nesting-parity domain marking as in CGAL's polygon_triangulation
// example (mark_domains; CGAL 5.5 has no mark_domain_in_triangulation), written with
// std::vector stacks. Reads an ISLB0001 file (see src/format.rs), then times, REPS times:
// insert all points (range insert of (point, index) pairs, spatially sorted by CGAL),
// insert every ring edge as a constraint on vertex handles, mark domains and count the
// in-domain faces. Prints one JSON object. Built with -O3 -DNDEBUG -DCGAL_NDEBUG (run.sh).
//
// An ISLB0002 file also has breaklines, which may cross: then the triangulation is
// CGAL's with intersections (Exact_predicates_tag: exact predicates, and each crossing
// point constructed in doubles and inserted), the breakline segments are inserted after
// the ring edges, and the ring edges are looked up and marked (inside the timing) so that
// mark_domains changes the nesting level only across a ring edge, never across a
// breakline. A ring edge that is no longer one edge (split by a crossing or a point on
// it) is an error: this peer does not follow ring pieces.
//
//   cgal_cdt INPUT REPS
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

struct FaceInfo {
  int nesting_level = -1;
};

// With breaklines: which of the face's edges are ring edges (bit i: edge i).
struct FaceInfoRings {
  int nesting_level = -1;
  unsigned char ring = 0;
};

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K> Vb;
typedef CGAL::Triangulation_face_base_with_info_2<FaceInfo, K> Fbb;
typedef CGAL::Constrained_triangulation_face_base_2<K, Fbb> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
// Rings only: no two constraints cross or overlap, which No_constraint_intersection_tag
// promises (CGAL throws Intersection_of_constraints_exception if an input breaks it).
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag> CDT;
typedef CDT::Point Point;
typedef CDT::Face_handle Face_handle;

typedef CGAL::Triangulation_face_base_with_info_2<FaceInfoRings, K> FbbX;
typedef CGAL::Constrained_triangulation_face_base_2<K, FbbX> FbX;
typedef CGAL::Triangulation_data_structure_2<Vb, FbX> TdsX;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, TdsX, CGAL::Exact_predicates_tag> CDTX;

// Where a region changes: at every constraint edge (rings only), or at ring edges only.
static bool boundary(const CDT& ct, const CDT::Edge& e) { return ct.is_constrained(e); }
static bool boundary(const CDTX&, const CDTX::Edge& e) { return (e.first->info().ring >> e.second) & 1; }

// Nesting-parity domain marking, a flood over faces with two std::vector stacks: `cur`
// holds the faces of the current nesting level still to visit, `next` the faces met
// across a region boundary, which start the next level. Each face gets its level when it
// is pushed (so none is pushed twice); the infinite faces are all level 0 (infinite edges
// are never constrained), so the odd faces, counted here, are all finite. No reset pass:
// every face of a fresh triangulation is constructed with level -1 (FaceInfo's default;
// Compact_container constructs reused slots anew) and nothing else writes it.
// Same levels as CGAL's polygon_triangulation example (a std::list queue per region and
// a std::list of border edges), without a list node per face.
template <class CDT>
static std::size_t mark_domains(CDT& ct) {
  typedef typename CDT::Face_handle Face_handle;
  std::vector<Face_handle> cur, next;
  std::size_t odd = 0;
  int level = 0;
  Face_handle inf = ct.infinite_face();
  inf->info().nesting_level = 0;
  cur.push_back(inf);
  while (!cur.empty()) {
    while (!cur.empty()) {
      Face_handle fh = cur.back();
      cur.pop_back();
      for (int i = 0; i < 3; i++) {
        Face_handle n = fh->neighbor(i);
        if (n->info().nesting_level != -1) continue;
        if (boundary(ct, typename CDT::Edge(fh, i))) {
          next.push_back(n);
        } else {
          n->info().nesting_level = level;
          odd += level & 1;
          cur.push_back(n);
        }
      }
    }
    level++;
    for (Face_handle n : next)
      if (n->info().nesting_level == -1) {
        n->info().nesting_level = level;
        odd += level & 1;
        cur.push_back(n);
      }
    next.clear();
  }
  return odd;
}

static long status_kb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  size_t n = std::strlen(key);
  while (std::getline(f, line))
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n);
  return 0;
}

typedef std::vector<std::pair<std::uint32_t, std::uint32_t>> Segments;

// Marks the ring edges of a triangulation with breaklines; false if one is not an edge.
static bool mark_rings(CDT&, const std::vector<CDT::Vertex_handle>&, const Segments&) { return true; }
static bool mark_rings(CDTX& cdt, const std::vector<CDTX::Vertex_handle>& vh, const Segments& rings) {
  for (auto& s : rings) {
    CDTX::Face_handle fh;
    int i;
    if (!cdt.is_edge(vh[s.first], vh[s.second], fh, i)) return false;
    fh->info().ring |= (unsigned char)(1 << i);
    CDTX::Face_handle n = fh->neighbor(i);
    n->info().ring |= (unsigned char)(1 << cdt.mirror_index(fh, i));
  }
  return true;
}

template <class CDT>
static int run(const char* path, const std::vector<std::pair<Point, std::uint32_t>>& pts, const Segments& segs,
               const Segments& breaklines, int reps) {
  const std::size_t np = pts.size();
  long rss_base = status_kb("VmRSS:");
  std::vector<double> times;
  std::size_t triangles = 0, vertices = 0;
  for (int r = 0; r < reps; r++) {
    auto* cdt = new CDT();
    auto t0 = std::chrono::steady_clock::now();
    cdt->insert(pts.begin(), pts.end());
    std::vector<typename CDT::Vertex_handle> vh(np);
    for (auto v : cdt->finite_vertex_handles()) vh[v->info()] = v;
    for (auto& s : segs) cdt->insert_constraint(vh[s.first], vh[s.second]);
    for (auto& s : breaklines) cdt->insert_constraint(vh[s.first], vh[s.second]);
    if (!mark_rings(*cdt, vh, segs)) {
      std::fprintf(stderr, "error: a ring edge was split (this peer does not follow ring pieces)\n");
      return 1;
    }
    std::size_t count = 0;
    if (segs.empty()) {
      count = cdt->number_of_faces();
    } else {
      count = mark_domains(*cdt);
    }
    auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    triangles = count;
    vertices = cdt->number_of_vertices();
    delete cdt;  // not timed
  }
  std::printf("{\"peer\":\"cgal\",\"input\":\"%s\",\"points\":%zu,\"segments\":%zu,\"times_ms\":[", path, np,
              segs.size() + breaklines.size());
  for (std::size_t i = 0; i < times.size(); i++) std::printf("%s%.6f", i ? "," : "", times[i]);
  std::printf("],\"triangles\":%zu,\"vertices\":%zu,\"rss_base_kb\":%ld,\"rss_peak_kb\":%ld}\n", triangles, vertices,
              rss_base, status_kb("VmHWM:"));
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 3) { std::fprintf(stderr, "usage: cgal_cdt INPUT REPS\n"); return 2; }
  std::FILE* f = std::fopen(argv[1], "rb");
  if (!f) { std::fprintf(stderr, "error: cannot open %s\n", argv[1]); return 1; }
  char magic[8];
  std::uint64_t hdr[6] = {0, 0, 0, 0, 0, 0};
  bool v2 = false;
  if (std::fread(magic, 1, 8, f) != 8 || (std::memcmp(magic, "ISLB0001", 8) != 0 &&
                                          !(v2 = std::memcmp(magic, "ISLB0002", 8) == 0)) ||
      std::fread(hdr, 8, v2 ? 6 : 4, f) != (v2 ? 6u : 4u)) {
    std::fprintf(stderr, "error: not an ISLB0001 or ISLB0002 file\n"); return 1;
  }
  const std::size_t np = hdr[0], nr = hdr[1], ni = hdr[2], ns = hdr[3], nb = hdr[4], nbi = hdr[5];
  std::vector<double> xy(2 * np), seeds(2 * ns);
  std::vector<std::uint32_t> starts(nr + 1), idx(ni), depth(nr), bstarts(v2 ? nb + 1 : 0), bidx(nbi);
  bool ok = std::fread(xy.data(), 8, 2 * np, f) == 2 * np && std::fread(starts.data(), 4, nr + 1, f) == nr + 1 &&
            std::fread(idx.data(), 4, ni, f) == ni;
  if (v2)  // the rest of the file: depths and seeds (not used here), then the breaklines
    ok = ok && std::fread(depth.data(), 4, nr, f) == nr && std::fread(seeds.data(), 8, 2 * ns, f) == 2 * ns &&
         std::fread(bstarts.data(), 4, nb + 1, f) == nb + 1 && std::fread(bidx.data(), 4, nbi, f) == nbi;
  std::fclose(f);
  if (!ok) { std::fprintf(stderr, "error: short file\n"); return 1; }

  std::vector<std::pair<Point, std::uint32_t>> pts;
  pts.reserve(np);
  for (std::size_t i = 0; i < np; i++) pts.emplace_back(Point(xy[2 * i], xy[2 * i + 1]), std::uint32_t(i));
  Segments segs, breaklines;
  segs.reserve(ni);
  for (std::size_t k = 0; k < nr; k++)
    for (std::uint32_t i = starts[k]; i < starts[k + 1]; i++) {
      std::uint32_t j = (i + 1 < starts[k + 1]) ? i + 1 : starts[k];
      segs.emplace_back(idx[i], idx[j]);
    }
  for (std::size_t k = 0; k < nb; k++)
    for (std::uint32_t i = bstarts[k]; i + 1 < bstarts[k + 1]; i++) breaklines.emplace_back(bidx[i], bidx[i + 1]);

  int reps = std::atoi(argv[2]);
  if (reps < 1) reps = 1;
  return breaklines.empty() ? run<CDT>(argv[1], pts, segs, breaklines, reps)
                            : run<CDTX>(argv[1], pts, segs, breaklines, reps);
}
