// CGAL peer: Constrained_Delaunay_triangulation_2 with the
// Exact_predicates_inexact_constructions_kernel, and nesting-parity domain marking as in
// CGAL's polygon_triangulation example (mark_domains). Reads an ISLB0001 file (see
// src/format.rs), then times, REPS times: insert all points (range insert, spatially
// sorted by CGAL), insert every ring edge as a constraint, mark domains, count the
// in-domain faces. Prints one JSON object.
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
#include <list>
#include <string>
#include <vector>

struct FaceInfo {
  int nesting_level = -1;
  bool in_domain() const { return nesting_level % 2 == 1; }
};

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K> Vb;
typedef CGAL::Triangulation_face_base_with_info_2<FaceInfo, K> Fbb;
typedef CGAL::Constrained_triangulation_face_base_2<K, Fbb> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds> CDT;
typedef CDT::Point Point;
typedef CDT::Face_handle Face_handle;

static void mark_domains(CDT& ct, Face_handle start, int index, std::list<CDT::Edge>& border) {
  if (start->info().nesting_level != -1) return;
  std::list<Face_handle> queue;
  queue.push_back(start);
  while (!queue.empty()) {
    Face_handle fh = queue.front();
    queue.pop_front();
    if (fh->info().nesting_level == -1) {
      fh->info().nesting_level = index;
      for (int i = 0; i < 3; i++) {
        CDT::Edge e(fh, i);
        Face_handle n = fh->neighbor(i);
        if (n->info().nesting_level == -1) {
          if (ct.is_constrained(e)) border.push_back(e);
          else queue.push_back(n);
        }
      }
    }
  }
}

static void mark_domains(CDT& cdt) {
  for (CDT::Face_handle f : cdt.all_face_handles()) f->info().nesting_level = -1;
  std::list<CDT::Edge> border;
  mark_domains(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    CDT::Edge e = border.front();
    border.pop_front();
    Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting_level == -1) mark_domains(cdt, n, e.first->info().nesting_level + 1, border);
  }
}

static long status_kb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  size_t n = std::strlen(key);
  while (std::getline(f, line))
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n);
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 3) { std::fprintf(stderr, "usage: cgal_cdt INPUT REPS\n"); return 2; }
  std::FILE* f = std::fopen(argv[1], "rb");
  if (!f) { std::fprintf(stderr, "error: cannot open %s\n", argv[1]); return 1; }
  char magic[8];
  std::uint64_t hdr[4];
  if (std::fread(magic, 1, 8, f) != 8 || std::memcmp(magic, "ISLB0001", 8) != 0 || std::fread(hdr, 8, 4, f) != 4) {
    std::fprintf(stderr, "error: not an ISLB0001 file\n"); return 1;
  }
  const std::size_t np = hdr[0], nr = hdr[1], ni = hdr[2];
  std::vector<double> xy(2 * np);
  std::vector<std::uint32_t> starts(nr + 1), idx(ni);
  bool ok = std::fread(xy.data(), 8, 2 * np, f) == 2 * np && std::fread(starts.data(), 4, nr + 1, f) == nr + 1 &&
            std::fread(idx.data(), 4, ni, f) == ni;
  std::fclose(f);
  if (!ok) { std::fprintf(stderr, "error: short file\n"); return 1; }

  std::vector<std::pair<Point, std::uint32_t>> pts;
  pts.reserve(np);
  for (std::size_t i = 0; i < np; i++) pts.emplace_back(Point(xy[2 * i], xy[2 * i + 1]), std::uint32_t(i));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> segs;
  segs.reserve(ni);
  for (std::size_t k = 0; k < nr; k++)
    for (std::uint32_t i = starts[k]; i < starts[k + 1]; i++) {
      std::uint32_t j = (i + 1 < starts[k + 1]) ? i + 1 : starts[k];
      segs.emplace_back(idx[i], idx[j]);
    }

  long rss_base = status_kb("VmRSS:");
  int reps = std::atoi(argv[2]);
  if (reps < 1) reps = 1;
  std::vector<double> times;
  std::size_t triangles = 0, vertices = 0;
  for (int r = 0; r < reps; r++) {
    auto* cdt = new CDT();
    auto t0 = std::chrono::steady_clock::now();
    cdt->insert(pts.begin(), pts.end());
    std::vector<CDT::Vertex_handle> vh(np);
    for (auto v : cdt->finite_vertex_handles()) vh[v->info()] = v;
    for (auto& s : segs) cdt->insert_constraint(vh[s.first], vh[s.second]);
    std::size_t count = 0;
    if (segs.empty()) {
      count = cdt->number_of_faces();
    } else {
      mark_domains(*cdt);
      for (auto fh : cdt->finite_face_handles())
        if (fh->info().in_domain()) count++;
    }
    auto t1 = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    triangles = count;
    vertices = cdt->number_of_vertices();
    delete cdt;  // not timed
  }
  std::printf("{\"peer\":\"cgal\",\"input\":\"%s\",\"points\":%zu,\"segments\":%zu,\"times_ms\":[", argv[1], np, segs.size());
  for (std::size_t i = 0; i < times.size(); i++) std::printf("%s%.6f", i ? "," : "", times[i]);
  std::printf("],\"triangles\":%zu,\"vertices\":%zu,\"rss_base_kb\":%ld,\"rss_peak_kb\":%ld}\n", triangles, vertices, rss_base,
              status_kb("VmHWM:"));
  return 0;
}
