// cgal_crossings.cpp: CGAL's side of the crossing-constraints cross-check (issue #10).
//
// Reads one Triangle .poly file -- the file `islets triangulate` reads -- and
// triangulates it with CGAL::Constrained_Delaunay_triangulation_2 over the
// Exact_predicates_exact_constructions_kernel with Exact_intersections_tag: constraints
// may cross, and every crossing point is inserted exactly (several constraints through
// one point give one vertex), in a Constrained_triangulation_plus_2. Then it prints
// what the driver (cgal_crossings.py) compares with islets:
//
//   input_vertices N      distinct input points
//   vertices V            vertices of the triangulation (N + the added points)
//   added A               points CGAL added at crossings
//   inexact I             added points whose exact coordinates are not doubles
//   ring_segments R       segments of closed rings (0: the domain is the convex hull)
//   triangles T           triangles in the domain
//   ties K                non-constraint edges between two finite faces whose four
//                         points are exactly cocircular (0: the CDT is unique)
//   t x0 y0 x1 y1 x2 y2   T lines: each triangle of the domain, counter-clockwise
//   a x y                 A lines: each added point
//
// Coordinates are the exact ones rounded to the nearest double (ties to even), printed
// with 17 significant digits (exact round trip).
//
// Segments are grouped by boundary marker, as islets' reader does; a group whose
// segments form one closed loop is a ring, anything else is breaklines. The domain is
// islets' default (nesting, even-odd fill): with no ring, every finite face; otherwise
// a face is in when a ray from its centroid crosses an odd number of ring segments
// (the parity of the sum of the rings' winding numbers). Breaklines never change it.
//
//   cgal_crossings FILE.poly

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_exact_constructions_kernel K;
typedef K::Point_2 Point;
typedef K::FT FT;
typedef CGAL::Triangulation_vertex_base_2<K> Vb;
typedef CGAL::Constrained_triangulation_face_base_2<K> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_intersections_tag> CDT_base;
// The _plus_ hierarchy computes each crossing from the input segments, not from pieces of
// pieces (CGAL's advice with an exact number type).
typedef CGAL::Constrained_triangulation_plus_2<CDT_base> CDT;

// The double nearest to an exact number (ties to even): CGAL's to_double is within an
// ulp (Gmpq's truncates), so the answer is it or one of its two neighbours.
static double nearest(const FT& v, bool& exact) {
    auto q = CGAL::exact(v);
    double d = CGAL::to_double(q);
    double best = d;
    auto err = CGAL::abs(decltype(q)(d) - q);
    for (double c : {std::nextafter(d, -INFINITY), std::nextafter(d, INFINITY)}) {
        auto e = CGAL::abs(decltype(q)(c) - q);
        uint64_t bits;
        std::memcpy(&bits, &c, sizeof bits);
        bool even = (bits & 1) == 0;
        if (e < err || (e == err && even)) best = c, err = e;
    }
    exact = err == 0;
    return best;
}

struct Seg {
    size_t a, b;
    long marker;
};

static bool read_poly(const std::string& path, std::vector<Point>& pts, std::vector<Seg>& segs,
                      std::string& why) {
    std::ifstream f(path);
    if (!f) return why = "cannot open " + path, false;
    std::vector<std::vector<std::string>> lines;
    std::string line;
    while (std::getline(f, line)) {
        size_t h = line.find('#');
        if (h != std::string::npos) line = line.substr(0, h);
        std::istringstream ls(line);
        std::vector<std::string> t;
        std::string w;
        while (ls >> w) t.push_back(w);
        if (!t.empty()) lines.push_back(t);
    }
    size_t at = 0;
    if (lines.empty()) return why = "empty file", false;
    size_t nv = std::stoul(lines[at++][0]);
    long base = 0;
    for (size_t i = 0; i < nv; i++, at++) {
        if (at >= lines.size() || lines[at].size() < 3) return why = "short vertex list", false;
        if (i == 0) base = std::stol(lines[at][0]);
        // strtod is correctly rounded: the same doubles islets reads.
        pts.emplace_back(std::strtod(lines[at][1].c_str(), nullptr),
                         std::strtod(lines[at][2].c_str(), nullptr));
    }
    if (at >= lines.size()) return why = "no segment header", false;
    size_t ns = std::stoul(lines[at][0]);
    bool markers = lines[at].size() > 1 && lines[at][1] != "0";
    at++;
    for (size_t i = 0; i < ns; i++, at++) {
        if (at >= lines.size() || lines[at].size() < 3) return why = "short segment list", false;
        long a = std::stol(lines[at][1]) - base, b = std::stol(lines[at][2]) - base;
        if (a < 0 || b < 0 || (size_t)a >= nv || (size_t)b >= nv)
            return why = "segment index out of range", false;
        long m = markers && lines[at].size() > 3 ? std::stol(lines[at][3]) : 0;
        segs.push_back({(size_t)a, (size_t)b, m});
    }
    return true;
}

// Per marker: is the group one closed loop (connected, every vertex of degree 2)?
static std::set<long> ring_markers(const std::vector<Seg>& segs) {
    std::map<long, std::vector<const Seg*>> groups;
    for (const Seg& s : segs) groups[s.marker].push_back(&s);
    std::set<long> rings;
    for (const auto& g : groups) {
        std::map<size_t, std::vector<size_t>> adj;
        for (const Seg* s : g.second) {
            if (s->a == s->b) continue;
            adj[s->a].push_back(s->b);
            adj[s->b].push_back(s->a);
        }
        bool loop = adj.size() >= 3;
        for (const auto& kv : adj) loop = loop && kv.second.size() == 2;
        if (!loop) continue;
        // Connected: walk the loop from one vertex.
        size_t start = adj.begin()->first, prev = start, cur = adj[start][0], steps = 1;
        while (cur != start && steps <= adj.size()) {
            size_t next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
            prev = cur, cur = next, steps++;
        }
        if (cur == start && steps == adj.size()) rings.insert(g.first);
    }
    return rings;
}

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: cgal_crossings FILE.poly\n");
        return 2;
    }
    std::vector<Point> pts;
    std::vector<Seg> segs;
    std::string why;
    if (!read_poly(argv[1], pts, segs, why)) {
        std::fprintf(stderr, "error: %s: %s\n", argv[1], why.c_str());
        return 1;
    }
    CDT cdt;
    std::vector<CDT::Vertex_handle> vh;
    for (const Point& p : pts) vh.push_back(cdt.insert(p));  // equal points: one vertex
    std::set<CDT::Vertex_handle> input(vh.begin(), vh.end());
    std::set<long> rm = ring_markers(segs);
    std::vector<std::pair<Point, Point>> ring;
    for (const Seg& s : segs) {
        if (s.a == s.b) continue;
        cdt.insert_constraint(vh[s.a], vh[s.b]);
        if (rm.count(s.marker)) ring.emplace_back(pts[s.a], pts[s.b]);
    }
    if (!cdt.is_valid()) {
        std::fprintf(stderr, "error: CGAL's triangulation is not valid\n");
        return 1;
    }
    // Even-odd: does the ray from p towards +x cross an odd number of ring segments?
    auto inside = [&](const Point& p) {
        if (ring.empty()) return true;
        bool odd = false;
        for (const auto& s : ring) {
            const Point &a = s.first, &b = s.second;
            if ((a.y() > p.y()) == (b.y() > p.y())) continue;
            // The crossing is right of p when p is on the left of the upward segment.
            CGAL::Orientation o = a.y() < b.y() ? CGAL::orientation(a, b, p) : CGAL::orientation(b, a, p);
            if (o == CGAL::LEFT_TURN) odd = !odd;
        }
        return odd;
    };
    std::vector<CDT::Face_handle> faces;
    for (CDT::Face_handle f : cdt.finite_face_handles()) {
        Point c = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
        if (inside(c)) faces.push_back(f);
    }
    size_t ties = 0;
    for (CDT::Edge e : cdt.finite_edges()) {
        CDT::Face_handle f = e.first, g = f->neighbor(e.second);
        if (cdt.is_constrained(e) || cdt.is_infinite(f) || cdt.is_infinite(g)) continue;
        const Point& far = g->vertex(g->index(f))->point();
        if (CGAL::side_of_oriented_circle(f->vertex(0)->point(), f->vertex(1)->point(),
                                          f->vertex(2)->point(), far) == CGAL::ON_ORIENTED_BOUNDARY)
            ties++;
    }
    std::vector<CDT::Vertex_handle> added;
    for (CDT::Vertex_handle v : cdt.finite_vertex_handles())
        if (!input.count(v)) added.push_back(v);
    size_t inexact = 0;
    auto xy = [&](const Point& p, char* buf, size_t n) {
        bool ex = true, ey = true;
        double x = nearest(p.x(), ex), y = nearest(p.y(), ey);
        std::snprintf(buf, n, "%.17g %.17g", x, y);
        return ex && ey;
    };
    char b0[80], b1[80], b2[80];
    for (CDT::Vertex_handle v : added) inexact += !xy(v->point(), b0, sizeof b0);
    std::printf("input_vertices %zu\nvertices %zu\nadded %zu\ninexact %zu\nring_segments %zu\n",
                input.size(), cdt.number_of_vertices(), added.size(), inexact, ring.size());
    std::printf("triangles %zu\nties %zu\n", faces.size(), ties);
    for (CDT::Face_handle f : faces) {
        xy(f->vertex(0)->point(), b0, sizeof b0);
        xy(f->vertex(1)->point(), b1, sizeof b1);
        xy(f->vertex(2)->point(), b2, sizeof b2);
        std::printf("t %s %s %s\n", b0, b1, b2);
    }
    for (CDT::Vertex_handle v : added) {
        xy(v->point(), b0, sizeof b0);
        std::printf("a %s\n", b0);
    }
    return 0;
}
