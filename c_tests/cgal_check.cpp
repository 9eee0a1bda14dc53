// cgal_check.cpp: differential test of libislets against CGAL 5.5.
//
// Every case is triangulated twice: by islets (handle API, both keep modes, and the
// firmware API) and by CGAL::Constrained_Delaunay_triangulation_2 with
// Exact_predicates_inexact_constructions_kernel, whose faces are marked by nesting
// parity as in CGAL's polygon_triangulation example (mark_domains): the nesting level
// is the number of constraint crossings from the infinite face, and a face is in the
// domain when its level is odd.
//
// A case passes when
//  * islets succeeds (or fails with an error status where the input is invalid);
//  * islets_validate accepts islets' triangles (and CGAL's);
//  * the triangle sets are identical in canonical form (each rotated so its smallest
//    vertex comes first, sorted), cocircular ties included: islets breaks them by the
//    same symbolic perturbation as CGAL's Triangulation_2 (side_of_oriented_circle with
//    perturb = true, which its CDT's flips use), so lattices must match exactly too;
//  * in keep mode, islets' depth of every triangle is CGAL's nesting level - 1;
//  * the manifest's expected triangle count, where the data folder gives one, matches.
//
// Generated cases (fixed seeds) cover scattered points (with duplicates), concave
// boundaries, many islets, nested islands, lattices, points on ring edges, islets
// touching each other or the boundary at a vertex, and dangling breaklines. Then every
// .poly/.node file under the data folder (argv[1]) is checked.
//
// Output: one line per failure or skip, then exactly "N passed, N failed".

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cctype>
#include <dirent.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "islets.h"

// ---------------------------------------------------------------------------------
// CGAL types

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point;

struct FaceInfo {
    int nesting_level = -1;
    bool in_domain() const { return nesting_level % 2 == 1; }
};

typedef CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K> Vb;
typedef CGAL::Triangulation_face_base_with_info_2<FaceInfo, K> Fbb;
typedef CGAL::Constrained_triangulation_face_base_2<K, Fbb> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
// Constraints that would need an intersection point throw: a valid input has none.
typedef CGAL::No_constraint_intersection_requiring_constructions_tag Itag;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, Itag> CDT;

typedef std::array<uint32_t, 3> Tri;
typedef std::vector<uint32_t> Poly;

// ---------------------------------------------------------------------------------
// A test case

enum class Expect { Ok, Error, Any };

struct Case {
    std::string name;
    std::vector<double> xy;  // interleaved
    std::vector<Poly> rings;
    std::vector<Poly> breaklines;
    std::vector<double> seeds;  // hole seeds, interleaved (ISLETS_DOMAIN_HOLE_SEEDS)
    // Rings neither touch nor share points: islets' depth is exactly CGAL's level - 1.
    // (Where rings touch, the fewest crossings from outside can exceed the nesting
    // depth, e.g. for a pocket of land closed off by a chain of touching lakes; then
    // only the parity must agree.)
    bool exact_depth = false;
    Expect expect = Expect::Ok;
    long expected_triangles = -1;   // from a manifest, -1 when unknown
    std::vector<std::array<uint32_t, 3>> raw_segments;  // as read from a .poly (a, b, marker)
    bool verbose = false;   // print a line when the case passes
    bool fallback = false;  // segments read as breaklines: the manifest counts do not apply
    size_t n() const { return xy.size() / 2; }
};

struct Csr {
    std::vector<uint32_t> idx, starts;
    explicit Csr(const std::vector<Poly>& ps) {
        if (ps.empty()) return;
        starts.push_back(0);
        for (const Poly& p : ps) {
            idx.insert(idx.end(), p.begin(), p.end());
            starts.push_back((uint32_t)idx.size());
        }
    }
};

struct CInput {
    Csr rings, bls;
    islets_input in;
    explicit CInput(const Case& c) : rings(c.rings), bls(c.breaklines) {
        islets_input_init(&in);
        in.points_xy = c.xy.data();
        in.n_points = c.n();
        in.ring_indices = rings.idx.data();
        in.n_ring_indices = rings.idx.size();
        in.ring_starts = rings.starts.data();
        in.n_ring_starts = rings.starts.size();
        in.breakline_indices = bls.idx.data();
        in.n_breakline_indices = bls.idx.size();
        in.breakline_starts = bls.starts.data();
        in.n_breakline_starts = bls.starts.size();
        in.hole_seeds_xy = c.seeds.data();
        in.n_hole_seeds = c.seeds.size() / 2;
    }
};

static Tri canon(Tri t) {
    while (t[0] > t[1] || t[0] > t[2]) t = Tri{t[1], t[2], t[0]};
    return t;
}

static std::vector<Tri> canonical(std::vector<Tri> ts) {
    for (Tri& t : ts) t = canon(t);
    std::sort(ts.begin(), ts.end());
    return ts;
}

static bool ends_with_poly(const std::string& s) {
    return s.size() >= 5 && s.compare(s.size() - 5, 5, ".poly") == 0;
}

// ---------------------------------------------------------------------------------
// islets

struct IsletsResult {
    islets_status status = ISLETS_OK;
    std::string message;
    std::vector<Tri> tris;
    std::vector<uint32_t> depths;
};

static IsletsResult run_islets(const Case& c, bool keep, uint32_t domain = ISLETS_DOMAIN_NESTING) {
    CInput ci(c);
    // Crossings refused, as CGAL's plain CDT here: crossing or overlapping constraints
    // stay an error on both sides.
    islets_options opt;
    islets_options_init(&opt);
    opt.domain = domain;
    opt.keep_islets = keep ? 1u : 0u;
    opt.regions = 1;  // depths in delete mode too
    opt.crossings = ISLETS_CROSSINGS_REFUSE;
    islets_mesh* mesh = nullptr;
    islets_error_detail d;
    IsletsResult r;
    r.status = islets_triangulate(&ci.in, &opt, &mesh, &d);
    if (r.status != ISLETS_OK) {
        r.message = d.message;
        return r;
    }
    size_t n = islets_mesh_triangle_count(mesh);
    const uint32_t* t = islets_mesh_triangles(mesh);
    const uint32_t* dp = islets_mesh_depths(mesh);
    for (size_t i = 0; i < n; i++) {
        r.tris.push_back(Tri{t[3 * i], t[3 * i + 1], t[3 * i + 2]});
        r.depths.push_back(dp[i]);
    }
    islets_mesh_free(mesh);
    return r;
}

// The firmware path on the same input: must give the same triangles.
static bool run_firmware(const Case& c, std::vector<Tri>& out, std::string& why) {
    CInput ci(c);
    size_t bytes = 0, cap = 0;
    if (islets_workspace_bound(c.n(), ci.in.n_ring_indices + ci.in.n_breakline_indices, &bytes,
                               nullptr) != ISLETS_OK ||
        islets_max_triangles(c.n(), &cap) != ISLETS_OK) {
        why = "size queries failed";
        return false;
    }
    std::vector<uint32_t> ws(bytes / 4 + 1);
    std::vector<uint32_t> tris(3 * cap);
    islets_summary sum;
    islets_summary_init(&sum);
    islets_output o;
    islets_output_init(&o);
    o.triangles = reinterpret_cast<uint32_t(*)[3]>(tris.data());
    o.triangles_cap = cap;
    islets_error_detail d;
    islets_status s = islets_triangulate_into(&ci.in, nullptr, ws.data(), bytes, &o, &sum, &d);
    if (s != ISLETS_OK) {
        why = std::string("islets_triangulate_into: ") + d.message;
        return false;
    }
    for (size_t i = 0; i < sum.triangles; i++)
        out.push_back(Tri{tris[3 * i], tris[3 * i + 1], tris[3 * i + 2]});
    return true;
}

// ---------------------------------------------------------------------------------
// CGAL

// CGAL's mark_domains (examples/Triangulation_2/polygon_triangulation.cpp).
static void mark_domains(CDT& ct, CDT::Face_handle start, int index,
                         std::vector<CDT::Edge>& border) {
    if (start->info().nesting_level != -1) return;
    std::vector<CDT::Face_handle> queue;
    queue.push_back(start);
    while (!queue.empty()) {
        CDT::Face_handle fh = queue.back();
        queue.pop_back();
        if (fh->info().nesting_level == -1) {
            fh->info().nesting_level = index;
            for (int i = 0; i < 3; i++) {
                CDT::Edge e(fh, i);
                CDT::Face_handle n = fh->neighbor(i);
                if (n->info().nesting_level == -1) {
                    if (ct.is_constrained(e))
                        border.push_back(e);
                    else
                        queue.push_back(n);
                }
            }
        }
    }
}

static void mark_domains(CDT& cdt) {
    for (CDT::Face_handle f : cdt.all_face_handles()) f->info().nesting_level = -1;
    std::vector<CDT::Edge> border;
    mark_domains(cdt, cdt.infinite_face(), 0, border);
    while (!border.empty()) {
        CDT::Edge e = border.back();
        border.pop_back();
        CDT::Face_handle n = e.first->neighbor(e.second);
        if (n->info().nesting_level == -1)
            mark_domains(cdt, n, e.first->info().nesting_level + 1, border);
    }
}

struct CgalResult {
    bool ok = false;
    std::string message;
    std::vector<Tri> tris;            // in the domain (odd level)
    std::map<Tri, int> level;         // every finite face (canonical) -> nesting level
    std::vector<Tri> hole_tris;       // kept in the hole-seeds domain
};

// First occurrence of each exactly equal point.
static std::vector<uint32_t> representatives(const Case& c) {
    std::map<std::pair<double, double>, uint32_t> first;
    std::vector<uint32_t> rep(c.n());
    for (size_t i = 0; i < c.n(); i++) {
        auto key = std::make_pair(c.xy[2 * i] + 0.0, c.xy[2 * i + 1] + 0.0);  // -0 == 0
        auto it = first.emplace(key, (uint32_t)i).first;
        rep[i] = it->second;
    }
    return rep;
}

static CgalResult run_cgal(const Case& c) {
    CgalResult r;
    std::vector<uint32_t> rep = representatives(c);
    std::vector<std::pair<Point, uint32_t>> pts;
    for (size_t i = 0; i < c.n(); i++)
        if (rep[i] == i) pts.emplace_back(Point(c.xy[2 * i], c.xy[2 * i + 1]), (uint32_t)i);
    CDT cdt;
    cdt.insert(pts.begin(), pts.end());
    std::vector<CDT::Vertex_handle> vh(c.n());
    for (CDT::Vertex_handle v : cdt.finite_vertex_handles()) vh[v->info()] = v;
    try {
        auto add = [&](const Poly& p, bool closed) {
            size_t m = p.size();
            for (size_t i = 0; i + (closed ? 0 : 1) < m; i++) {
                uint32_t a = rep[p[i]], b = rep[p[(i + 1) % m]];
                if (a != b) cdt.insert_constraint(vh[a], vh[b]);
            }
        };
        for (const Poly& p : c.rings) add(p, true);
        for (const Poly& p : c.breaklines) add(p, false);
    } catch (const std::exception& e) {
        r.message = std::string("CGAL: constraints intersect: ") + e.what();
        return r;
    }
    if (!cdt.is_valid()) {
        r.message = "CGAL: triangulation not valid";
        return r;
    }
    mark_domains(cdt);
    for (CDT::Face_handle f : cdt.finite_face_handles()) {
        Tri t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
        // With no ring at all, the domain is the convex hull (as islets' nesting domain).
        int level = c.rings.empty() ? 1 : f->info().nesting_level;
        r.level[canon(t)] = level;
        if (level % 2 == 1) r.tris.push_back(t);
    }
    // The hole-seeds domain (Triangle's): remove what is reachable without crossing a
    // constraint from the hull (when there is a constraint) and from each seed.
    for (CDT::Face_handle f : cdt.all_face_handles()) f->info().nesting_level = -1;
    auto flood = [&](CDT::Face_handle start) {
        std::vector<CDT::Face_handle> stack{start};
        while (!stack.empty()) {
            CDT::Face_handle f = stack.back();
            stack.pop_back();
            if (f->info().nesting_level == 0) continue;
            f->info().nesting_level = 0;
            for (int i = 0; i < 3; i++)
                if (!cdt.is_constrained(CDT::Edge(f, i)) && f->neighbor(i)->info().nesting_level != 0)
                    stack.push_back(f->neighbor(i));
        }
    };
    if (cdt.constrained_edges_begin() != cdt.constrained_edges_end()) flood(cdt.infinite_face());
    for (size_t k = 0; k < c.seeds.size() / 2; k++) {
        CDT::Face_handle f = cdt.locate(Point(c.seeds[2 * k], c.seeds[2 * k + 1]));
        if (f != CDT::Face_handle() && !cdt.is_infinite(f)) flood(f);
    }
    for (CDT::Face_handle f : cdt.finite_face_handles())
        if (f->info().nesting_level != 0)
            r.hole_tris.push_back(Tri{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
    r.ok = true;
    return r;
}

// ---------------------------------------------------------------------------------
// comparison

static std::string tri_str(const Tri& t) {
    char b[64];
    snprintf(b, sizeof b, "(%u %u %u)", t[0], t[1], t[2]);
    return b;
}

static int passed = 0, failed = 0, skipped = 0;

// With CGAL_CHECK_DUMP=DIR, a failed case is written to DIR as a .poly file (1-based;
// ring k's segments have marker k + 1, breakline k's segments marker 1000001 + k) for a
// reproducer.
static void dump_case(const Case& c) {
    const char* dir = getenv("CGAL_CHECK_DUMP");
    if (!dir) return;
    std::string file = c.name;
    for (char& ch : file)
        if (ch == '/') ch = '_';
    std::ofstream f(std::string(dir) + "/" + file + (ends_with_poly(file) ? "" : ".poly"));
    f.precision(17);
    f << "# " << c.name << " (cgal_check dump)\n" << c.n() << " 2 0 0\n";
    for (size_t i = 0; i < c.n(); i++) f << i + 1 << " " << c.xy[2 * i] << " " << c.xy[2 * i + 1] << "\n";
    size_t ns = 0;
    for (const Poly& p : c.rings) ns += p.size();
    for (const Poly& p : c.breaklines) ns += p.size() - 1;
    f << ns << " 1\n";
    size_t k = 1;
    for (size_t r = 0; r < c.rings.size(); r++)
        for (size_t i = 0; i < c.rings[r].size(); i++)
            f << k++ << " " << c.rings[r][i] + 1 << " " << c.rings[r][(i + 1) % c.rings[r].size()] + 1
              << " " << r + 1 << "\n";
    for (size_t b = 0; b < c.breaklines.size(); b++)
        for (size_t i = 0; i + 1 < c.breaklines[b].size(); i++)
            f << k++ << " " << c.breaklines[b][i] + 1 << " " << c.breaklines[b][i + 1] + 1 << " "
              << 1000001 + b << "\n";
    f << "0\n";
}

static void fail(const Case& c, const std::string& why) {
    failed++;
    printf("FAIL %s: %s\n", c.name.c_str(), why.c_str());
    dump_case(c);
}

static void check_case(const Case& c) {
    IsletsResult ir = run_islets(c, false);
    if (ir.status != ISLETS_OK) {
        if (c.expect == Expect::Ok)
            return fail(c, std::string("islets error ") + std::to_string(ir.status) + ": " +
                               ir.message);
        passed++;
        if (c.expect == Expect::Any)
            printf("ok   %s: rejected (%u: %s)\n", c.name.c_str(), (unsigned)ir.status,
                   ir.message.c_str());
        return;
    }
    if (c.expect == Expect::Error)
        return fail(c, "islets accepted an invalid input");
    CInput ci(c);
    islets_error_detail d;
    if (islets_validate(&ci.in, nullptr, reinterpret_cast<const uint32_t(*)[3]>(ir.tris.data()),
                        ir.tris.size(), &d) != ISLETS_OK)
        return fail(c, std::string("islets_validate rejects islets' output: ") + d.message);
    std::vector<Tri> fw;
    std::string why;
    if (!run_firmware(c, fw, why)) return fail(c, why);
    if (canonical(fw) != canonical(ir.tris))
        return fail(c, "firmware and handle paths differ");

    CgalResult cr = run_cgal(c);
    if (!cr.ok) return fail(c, "islets accepted it but " + cr.message);
    std::vector<Tri> a = canonical(ir.tris), b = canonical(cr.tris);
    std::string verdict = "identical to CGAL";
    if (a != b) {
        std::vector<Tri> only_a, only_b;
        std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(only_a));
        std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(only_b));
        return fail(c, "triangles differ from CGAL's: " + std::to_string(only_a.size()) +
                           " triangles only in islets" +
                           (only_a.empty() ? "" : " e.g. " + tri_str(only_a[0])) + ", " +
                           std::to_string(only_b.size()) + " only in CGAL" +
                           (only_b.empty() ? "" : " e.g. " + tri_str(only_b[0])));
    }
    if (!c.seeds.empty()) {
        verdict += "; hole-seeds domain (" + std::to_string(c.seeds.size() / 2) + " seeds) also matches";
    }

    if (c.expected_triangles >= 0 && (long)ir.tris.size() != c.expected_triangles)
        return fail(c, "islets gives " + std::to_string(ir.tris.size()) +
                           " triangles, the manifest (and Triangle) expect " +
                           std::to_string(c.expected_triangles));

    // Keep mode: every face of the rings' union, with depth = CGAL level - 1.
    IsletsResult kr = run_islets(c, true);
    if (kr.status != ISLETS_OK) return fail(c, "keep mode: islets error " + kr.message);
    size_t want = 0;
    for (const auto& kv : cr.level) want += kv.second >= 1;
    if (kr.tris.size() != want)
        return fail(c, "keep mode: " + std::to_string(kr.tris.size()) +
                           " triangles, CGAL has " + std::to_string(want) + " at level >= 1");
    for (size_t i = 0; i < kr.tris.size(); i++) {
        auto it = cr.level.find(canon(kr.tris[i]));
        if (it == cr.level.end()) return fail(c, "keep mode: triangle not in CGAL");
        long want_depth = it->second - 1;
        bool same = c.exact_depth ? (long)kr.depths[i] == want_depth
                                  : (long)kr.depths[i] % 2 == want_depth % 2;
        if (!same)
            return fail(c, "keep mode: triangle " + tri_str(kr.tris[i]) + " has depth " +
                               std::to_string(kr.depths[i]) + ", CGAL level " +
                               std::to_string(it->second));
    }
    // The convex-hull domain: the hull is land at depth 0, so a face is in the domain
    // when its CGAL level is even, and in keep mode its depth is the level.
    for (int keep = 0; keep < 2; keep++) {
        IsletsResult hr = run_islets(c, keep, ISLETS_DOMAIN_CONVEX_HULL);
        if (hr.status != ISLETS_OK) return fail(c, "convex hull: islets error " + hr.message);
        std::vector<Tri> want_ch;
        for (const auto& kv : cr.level)
            if (keep || kv.second % 2 == 0) want_ch.push_back(kv.first);
        if (c.rings.empty()) want_ch.clear(), std::transform(cr.level.begin(), cr.level.end(),
                                                            std::back_inserter(want_ch),
                                                            [](const std::pair<const Tri, int>& kv) { return kv.first; });
        std::vector<Tri> ha = canonical(hr.tris), hb = canonical(want_ch);
        if (ha.size() != hb.size())
            return fail(c, std::string("convex hull") + (keep ? " keep" : "") + ": " +
                               std::to_string(ha.size()) + " triangles, CGAL " +
                               std::to_string(hb.size()));
        if (ha != hb) {
            std::vector<Tri> oa, ob;
            std::set_difference(ha.begin(), ha.end(), hb.begin(), hb.end(), std::back_inserter(oa));
            std::set_difference(hb.begin(), hb.end(), ha.begin(), ha.end(), std::back_inserter(ob));
            return fail(c, std::string("convex hull") + (keep ? " keep" : "") +
                               ": triangles differ: " + std::to_string(oa.size()) +
                               " only in islets, " + std::to_string(ob.size()) + " only in CGAL");
        }
        for (size_t i = 0; keep && i < hr.tris.size(); i++) {
            auto it = cr.level.find(canon(hr.tris[i]));
            if (it == cr.level.end()) continue;
            long want_depth = c.rings.empty() ? 0 : it->second;
            bool same = c.exact_depth ? (long)hr.depths[i] == want_depth
                                      : (long)hr.depths[i] % 2 == want_depth % 2;
            if (!same)
                return fail(c, "convex hull keep: triangle " + tri_str(hr.tris[i]) + " has depth " +
                                   std::to_string(hr.depths[i]) + ", CGAL level " +
                                   std::to_string(it->second));
        }
    }

    // The hole-seeds domain against the same CGAL triangulation.
    IsletsResult hr = run_islets(c, false, ISLETS_DOMAIN_HOLE_SEEDS);
    if (hr.status != ISLETS_OK) return fail(c, "hole seeds: islets error " + hr.message);
    {
        islets_options hopt;
        islets_options_init(&hopt);
        hopt.domain = ISLETS_DOMAIN_HOLE_SEEDS;
        hopt.crossings = ISLETS_CROSSINGS_REFUSE;
        if (islets_validate(&ci.in, &hopt, reinterpret_cast<const uint32_t(*)[3]>(hr.tris.data()),
                            hr.tris.size(), &d) != ISLETS_OK)
            return fail(c, std::string("hole seeds: islets_validate rejects: ") + d.message);
        std::vector<Tri> ha = canonical(hr.tris), hb = canonical(cr.hole_tris);
        if (ha != hb) {
            std::vector<Tri> oa, ob;
            std::set_difference(ha.begin(), ha.end(), hb.begin(), hb.end(), std::back_inserter(oa));
            std::set_difference(hb.begin(), hb.end(), ha.begin(), ha.end(), std::back_inserter(ob));
            std::string diff = std::to_string(oa.size()) + " only in islets, " +
                               std::to_string(ob.size()) + " only in CGAL (of " +
                               std::to_string(hb.size()) + ")";
            return fail(c, "hole seeds: triangles differ: " + diff);
        }
    }
    passed++;
    if (c.verbose)
        printf("ok   %s: %zu triangles, %s%s\n", c.name.c_str(), a.size(), verdict.c_str(),
               c.expected_triangles >= 0 ? ", as the manifest expects" : "");
}

// Runs check_case in a child process with a time limit, so that a hang or a crash of
// the library is one failed case, not a dead test run.
static void run_case(const Case& c, unsigned seconds = 120) {
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) {
        perror("fork");
        exit(2);
    }
    if (pid == 0) {
        alarm(seconds);
        passed = failed = 0;
        check_case(c);
        fflush(stdout);
        _exit(failed == 0 && passed == 1 ? 0 : 1);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0) {
        passed++;
    } else if (WIFEXITED(st)) {
        failed++;  // the child printed why
    } else {
        int sig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
        fail(c, sig == SIGALRM ? "timed out after " + std::to_string(seconds) + " s (a hang?)"
                               : "crashed with signal " + std::to_string(sig));
    }
}

// ---------------------------------------------------------------------------------
// generated cases

struct Gen {
    std::mt19937_64 rng;
    explicit Gen(uint64_t seed) : rng(seed) {}
    double u(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
    size_t i(size_t lo, size_t hi) { return std::uniform_int_distribution<size_t>(lo, hi)(rng); }
};

static uint32_t add_point(Case& c, double x, double y) {
    c.xy.push_back(x);
    c.xy.push_back(y);
    return (uint32_t)(c.n() - 1);
}

// A star-shaped polygon around (cx, cy) with vertex radii in [rmin, rmax], as a ring.
// The angles are stratified (k >= 3 strata, each vertex in the middle half of its
// stratum), so consecutive vertices are less than pi apart and the centre is inside.
static Poly star(Case& c, Gen& g, double cx, double cy, double rmin, double rmax, size_t k) {
    Poly p;
    double phase = g.u(0, 2 * M_PI);
    for (size_t j = 0; j < k; j++) {
        double a = phase + 2 * M_PI * ((double)j + g.u(0.25, 0.75)) / (double)k;
        double r = g.u(rmin, rmax);
        p.push_back(add_point(c, cx + r * std::cos(a), cy + r * std::sin(a)));
    }
    if (g.i(0, 1)) std::reverse(p.begin(), p.end());  // orientation is never trusted
    return p;
}

// Distance from (cx, cy) to the nearest edge of ring p: the ring contains that disc.
static double inradius(const Case& c, const Poly& p, double cx, double cy) {
    double best = 1e300;
    for (size_t i = 0; i < p.size(); i++) {
        double ax = c.xy[2 * p[i]] - cx, ay = c.xy[2 * p[i] + 1] - cy;
        double bx = c.xy[2 * p[(i + 1) % p.size()]] - cx;
        double by = c.xy[2 * p[(i + 1) % p.size()] + 1] - cy;
        double dx = bx - ax, dy = by - ay;
        double t = std::max(0.0, std::min(1.0, -(ax * dx + ay * dy) / (dx * dx + dy * dy)));
        best = std::min(best, std::hypot(ax + t * dx, ay + t * dy));
    }
    return best;
}

static void scatter(Case& c, Gen& g, size_t n, double lo, double hi) {
    for (size_t j = 0; j < n; j++) add_point(c, g.u(lo, hi), g.u(lo, hi));
}

static std::vector<Case> generated(int round) {
    std::vector<Case> cases;
    char name[64];
    const uint64_t R = 100000 * (uint64_t)round;  // seed offset of this round
    const std::string prefix = round ? "gen" + std::to_string(round) + "/" : "gen/";
    for (int s = 0; s < 100; s++) {  // scattered points, some duplicated
        Gen g(R + 1000 + s);
        Case c;
        snprintf(name, sizeof name, "%sscattered-%d", prefix.c_str(), s);
        c.name = name;
        scatter(c, g, g.i(3, s < 50 ? 60 : 3000), -100, 100);
        size_t dups = s % 3 == 0 ? g.i(1, 5) : 0;
        for (size_t j = 0; j < dups; j++) {
            size_t k = g.i(0, c.n() - 1);
            add_point(c, c.xy[2 * k], c.xy[2 * k + 1]);
        }
        cases.push_back(c);
    }
    for (int s = 0; s < 100; s++) {  // concave boundary with points inside and out
        Gen g(R + 2000 + s);
        Case c;
        snprintf(name, sizeof name, "%sconcave-%d", prefix.c_str(), s);
        c.name = name;
        c.exact_depth = true;
        c.rings.push_back(star(c, g, 0, 0, 20, 100, g.i(5, 80)));
        scatter(c, g, g.i(0, 400), -110, 110);
        cases.push_back(c);
    }
    for (int s = 0; s < 100; s++) {  // many islets in a grid of cells
        Gen g(R + 3000 + s);
        Case c;
        snprintf(name, sizeof name, "%sislets-%d", prefix.c_str(), s);
        c.name = name;
        c.exact_depth = true;
        size_t m = g.i(1, 7);
        double cell = 200.0 / (double)m;
        // An outer ring around the whole 200 x 200 grid (its inradius exceeds the half
        // diagonal 141.5 once there are 8 or more vertices at radius >= 175).
        c.rings.push_back(star(c, g, 100, 100, 175, 250, g.i(8, 30)));
        for (size_t a = 0; a < m; a++)
            for (size_t b = 0; b < m; b++)
                if (g.i(0, 3)) {
                    c.rings.push_back(star(c, g, cell * (a + 0.5), cell * (b + 0.5),
                                           0.1 * cell, 0.45 * cell, g.i(3, 12)));
                    if (g.i(0, 1)) {  // a hole seed at the centre, inside the islet
                        c.seeds.push_back(cell * (a + 0.5));
                        c.seeds.push_back(cell * (b + 0.5));
                    }
                }
        scatter(c, g, g.i(10, 600), 0, 200);
        cases.push_back(c);
    }
    for (int s = 0; s < 100; s++) {  // nested: land > lake > island > pond ...
        Gen g(R + 4000 + s);
        Case c;
        snprintf(name, sizeof name, "%snested-%d", prefix.c_str(), s);
        c.name = name;
        c.exact_depth = true;
        size_t depth = g.i(2, 5);
        double r = 100;
        for (size_t d = 0; d < depth; d++) {
            Poly p = star(c, g, 0, 0, 0.75 * r, r, g.i(3, 40));
            c.rings.push_back(p);
            double inr = inradius(c, p, 0, 0);
            if (d == 1 && g.i(0, 1)) {
                // A side islet in the ring-free band between 0.55 and 0.85 of the
                // inradius, outside the next ring (radius <= 0.45 of it).
                double a = g.u(0, 2 * M_PI);
                c.rings.push_back(star(c, g, 0.7 * inr * std::cos(a), 0.7 * inr * std::sin(a),
                                       0.08 * inr, 0.15 * inr, g.i(3, 8)));
                r = 0.45 * inr;
            } else {
                r = 0.9 * inr;
            }
        }
        scatter(c, g, g.i(0, 500), -120, 120);
        cases.push_back(c);
    }
    for (int s = 0; s < 60; s++) {  // lattice: cocircular everywhere
        Gen g(R + 5000 + s);
        Case c;
        snprintf(name, sizeof name, "%slattice-%d", prefix.c_str(), s);
        c.name = name;
        c.exact_depth = true;
        int w = (int)g.i(3, 30), h = (int)g.i(3, 30);
        double step = s % 2 ? 1.0 : 0.5;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) add_point(c, x * step, y * step);
        auto at = [&](int x, int y) { return (uint32_t)(y * w + x); };
        if (s % 4 != 0) {
            c.rings.push_back({at(0, 0), at(w - 1, 0), at(w - 1, h - 1), at(0, h - 1)});
            if (w >= 5 && h >= 5) {  // a lattice-aligned lake, sometimes with an island
                int x0 = (int)g.i(1, w - 4), y0 = (int)g.i(1, h - 4);
                int x1 = (int)g.i(x0 + 2, w - 2), y1 = (int)g.i(y0 + 2, h - 2);
                c.rings.push_back({at(x0, y0), at(x1, y0), at(x1, y1), at(x0, y1)});
                if (x1 - x0 >= 4 && y1 - y0 >= 4 && g.i(0, 1))
                    c.rings.push_back({at(x0 + 1, y0 + 1), at(x0 + 2, y0 + 1),
                                       at(x0 + 2, y0 + 2), at(x0 + 1, y0 + 2)});
            }
        }
        cases.push_back(c);
    }
    for (int s = 0; s < 60; s++) {  // points lying exactly on ring edges
        Gen g(R + 6000 + s);
        Case c;
        snprintf(name, sizeof name, "%son-edge-%d", prefix.c_str(), s);
        c.name = name;
        c.exact_depth = true;
        // Outer square and a diamond lake with integer corners; points at exact
        // fractions of their edges (multiples of 1/8 are exact in binary).
        double L = 64;
        Poly outer = {add_point(c, 0, 0), add_point(c, L, 0), add_point(c, L, L),
                      add_point(c, 0, L)};
        Poly lake = {add_point(c, 32, 8), add_point(c, 56, 32), add_point(c, 32, 56),
                     add_point(c, 8, 32)};
        c.rings.push_back(outer);
        c.rings.push_back(lake);
        for (size_t j = 0, k = g.i(1, 20); j < k; j++) {
            double t = (double)g.i(1, 63) / 64.0;
            switch (g.i(0, 3)) {
                case 0: add_point(c, t * L, 0); break;
                case 1: add_point(c, L, t * L); break;
                case 2: add_point(c, 32 + 24 * t, 8 + 24 * t); break;  // lake edge 0
                default: add_point(c, 32 - 24 * t, 56 - 24 * t); break;  // lake edge 2
            }
        }
        scatter(c, g, g.i(0, 200), 0.5, 63.5);
        cases.push_back(c);
    }
    for (int s = 0; s < 60; s++) {  // islets touching each other or the boundary
        Gen g(R + 7000 + s);
        Case c;
        snprintf(name, sizeof name, "%stouching-%d", prefix.c_str(), s);
        c.name = name;
        // Outer ring with a vertex V in the middle of its bottom edge; an islet with
        // vertex V touches the boundary there.
        double vx = g.u(30, 70);
        uint32_t V = 0;
        Poly outer = {add_point(c, 0, 0), V = add_point(c, vx, 0), add_point(c, 100, 0),
                      add_point(c, 100, 100), add_point(c, 0, 100)};
        c.rings.push_back(outer);
        if (s % 2 == 0)
            c.rings.push_back({V, add_point(c, vx + g.u(3, 10), g.u(5, 15)),
                               add_point(c, vx - g.u(3, 10), g.u(5, 15))});
        // Pairs of triangular islets sharing one vertex, in cells of a 3x3 grid above.
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                if (!g.i(0, 2)) continue;
                double cx = 20 + 30 * a + g.u(-2, 2), cy = 30 + 25 * b + g.u(-2, 2);
                uint32_t P = add_point(c, cx, cy);
                double th = g.u(0, 2 * M_PI);
                auto pt = [&](double ang, double r) {
                    return add_point(c, cx + r * std::cos(ang), cy + r * std::sin(ang));
                };
                c.rings.push_back({P, pt(th, g.u(4, 9)), pt(th + g.u(0.3, 1.0), g.u(4, 9))});
                c.rings.push_back({P, pt(th + M_PI, g.u(4, 9)),
                                   pt(th + M_PI + g.u(0.3, 1.0), g.u(4, 9))});
            }
        scatter(c, g, g.i(0, 300), 0.1, 99.9);
        cases.push_back(c);
    }
    for (int s = 0; s < 60; s++) {  // dangling breaklines: constraints, not boundaries
        Gen g(R + 8000 + s);
        Case c;
        snprintf(name, sizeof name, "%sbreaklines-%d", prefix.c_str(), s);
        c.name = name;
        c.exact_depth = true;
        Poly outer = star(c, g, 0, 0, 90, 100, g.i(6, 20));
        c.rings.push_back(outer);
        double rmax = 0.9 * inradius(c, outer, 0, 0);
        c.rings.push_back(star(c, g, 0, 0, 10, 20, g.i(3, 10)));  // a lake
        // Polylines in disjoint sectors of the annulus 25 < r < rmax, each step under
        // 0.5 rad: they cross nothing and bound nothing.
        size_t k = g.i(1, 8);
        for (size_t j = 0; j < k; j++) {
            double a0 = 2 * M_PI * j / k + 0.05, a1 = 2 * M_PI * (j + 1) / k - 0.05;
            size_t m = g.i(2, 5);
            double step = std::min((a1 - a0) / (double)(m - 1), 0.5);
            Poly bl;
            for (size_t q = 0; q < m; q++) {
                double a = a0 + step * (double)q, rr = g.u(25, rmax);
                bl.push_back(add_point(c, rr * std::cos(a), rr * std::sin(a)));
            }
            c.breaklines.push_back(bl);
        }
        scatter(c, g, g.i(0, 300), -100, 100);
        cases.push_back(c);
    }
    for (int s = 0; s < 100; s++) {  // everything at once
        Gen g(R + 9000 + s);
        Case c;
        snprintf(name, sizeof name, "%smixed-%d", prefix.c_str(), s);
        c.name = name;
        // Outer square 0..128 with collinear vertices along its edges (multiples of 8),
        // sometimes with a repeated closing point.
        Poly outer;
        for (int side = 0; side < 4; side++)
            for (int k = 0; k < 16; k++) {
                if (k > 0 && g.i(0, 2)) continue;  // keep the corner, some edge points
                double t = 8.0 * k;
                double x = side == 0 ? t : side == 1 ? 128 : side == 2 ? 128 - t : 0;
                double y = side == 0 ? 0 : side == 1 ? t : side == 2 ? 128 : 128 - t;
                outer.push_back(add_point(c, x, y));
            }
        if (g.i(0, 1)) outer.push_back(outer[0]);
        c.rings.push_back(outer);
        // A dangling breakline from an outer ring vertex inwards, with a point exactly
        // on it.
        {
            uint32_t a = outer[g.i(0, outer.size() - 1)];
            double ax = c.xy[2 * a], ay = c.xy[2 * a + 1];
            double bx = ax + (ax < 64 ? 8 : -8), by = ay + (ay < 64 ? 6 : -6);
            uint32_t b = add_point(c, bx, by);
            c.breaklines.push_back({a, b});
            add_point(c, (ax + bx) / 2, (ay + by) / 2);  // exact: coordinates are small integers
        }
        // Fans of islets around shared centres (3 x 3 cells of 40 x 40 from 4 to 124),
        // the centre sometimes given as a separate, duplicate point per islet.
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                if (g.i(0, 3) == 0) continue;
                double cx = 24 + 40 * a + g.u(-3, 3), cy = 24 + 40 * b + g.u(-3, 3);
                uint32_t P = add_point(c, cx, cy);
                size_t m = g.i(1, 5);
                double th = g.u(0, 2 * M_PI);
                bool dup_centre = g.i(0, 1);
                for (size_t j = 0; j < m; j++) {
                    double a0 = th + 2 * M_PI * (double)j / (double)m;
                    double a1 = a0 + g.u(0.3, 0.8) * 2 * M_PI / (double)m;
                    uint32_t centre = dup_centre && j > 0 ? add_point(c, cx, cy) : P;
                    Poly islet = {centre};
                    size_t corners = g.i(2, 4);
                    for (size_t q = 0; q < corners; q++) {
                        double ang = a0 + (a1 - a0) * (double)q / (double)(corners - 1);
                        double r = g.u(6, 15);
                        islet.push_back(add_point(c, cx + r * std::cos(ang), cy + r * std::sin(ang)));
                    }
                    if (g.i(0, 3) == 0) islet.push_back(centre);  // repeated closing point
                    c.rings.push_back(islet);
                    // Sometimes an island inside a wedge islet (a small triangle).
                    // (m >= 2 keeps the wedge's outer chords beyond radius 4.8.)
                    if (m >= 2 && corners >= 3 && g.i(0, 2) == 0) {
                        double am = (a0 + a1) / 2, rm = 3.5;
                        double ix = cx + rm * std::cos(am), iy = cy + rm * std::sin(am);
                        double e = 0.4 * std::min(1.0, rm * std::sin((a1 - a0) / 2));
                        c.rings.push_back({add_point(c, ix - e, iy - e), add_point(c, ix + e, iy - e),
                                           add_point(c, ix, iy + e)});
                    }
                }
            }
        scatter(c, g, g.i(0, 800), 0.01, 127.99);
        cases.push_back(c);
    }
    for (int s = 0; s < 40; s++) {  // a lattice perturbed by a few ulps: near ties
        Gen g(R + 10000 + s);
        Case c;
        snprintf(name, sizeof name, "%snear-lattice-%d", prefix.c_str(), s);
        c.name = name;
        c.exact_depth = true;
        int w = (int)g.i(3, 25), h = (int)g.i(3, 25);
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                double px = 1000 + x, py = 1000 + y;
                for (int k = (int)g.i(0, 3); k > 0; k--) px = std::nextafter(px, g.i(0, 1) ? 1e9 : 0.0);
                for (int k = (int)g.i(0, 3); k > 0; k--) py = std::nextafter(py, g.i(0, 1) ? 1e9 : 0.0);
                add_point(c, px, py);
            }
        auto at = [&](int x, int y) { return (uint32_t)(y * w + x); };
        if (w >= 5 && h >= 5 && s % 2) {
            c.rings.push_back({at(0, 0), at(w - 1, 0), at(w - 1, h - 1), at(0, h - 1)});
            c.rings.push_back({at(1, 1), at(w - 2, 1), at(w - 2, h - 2), at(1, h - 2)});
        }
        cases.push_back(c);
    }
    for (int s = 0; s < 2; s++) {  // big: 30000 points, up to 400 islets
        Gen g(R + 11000 + s);
        Case c;
        snprintf(name, sizeof name, "%sbig-%d", prefix.c_str(), s);
        c.name = name;
        c.exact_depth = true;
        c.rings.push_back(star(c, g, 500, 500, 720, 800, 64));
        for (int a = 0; a < 20; a++)
            for (int b = 0; b < 20; b++)
                if (g.i(0, 4))
                    c.rings.push_back(star(c, g, 50 * (a + 0.5), 50 * (b + 0.5), 5, 22, g.i(3, 16)));
        scatter(c, g, 30000 - c.n(), 0, 1000);
        cases.push_back(c);
    }
    return cases;
}

// ---------------------------------------------------------------------------------
// data files

// A minimal JSON reader: enough for the manifests (objects, arrays, numbers, strings).
struct Json {
    enum T { Null, Num, Str, Arr, Obj } t = Null;
    double num = 0;
    std::string str;
    std::vector<Json> arr;
    std::map<std::string, Json> obj;
    const Json* get(const std::string& k) const {
        auto it = obj.find(k);
        return it == obj.end() ? nullptr : &it->second;
    }
    double number(const std::string& k, double dflt) const {
        const Json* j = get(k);
        return j && j->t == Num ? j->num : dflt;
    }
};

struct JsonParser {
    const std::string& s;
    size_t p = 0;
    explicit JsonParser(const std::string& text) : s(text) {}
    void ws() {
        while (p < s.size() && isspace((unsigned char)s[p])) p++;
    }
    std::string string() {
        std::string out;
        p++;  // "
        while (p < s.size() && s[p] != '"') {
            if (s[p] == '\\') p++;
            if (p < s.size()) out += s[p++];
        }
        p++;
        return out;
    }
    Json value() {
        ws();
        Json j;
        if (p >= s.size()) return j;
        char ch = s[p];
        if (ch == '{') {
            j.t = Json::Obj;
            p++;
            ws();
            while (p < s.size() && s[p] != '}') {
                ws();
                std::string k = string();
                ws();
                p++;  // :
                j.obj[k] = value();
                ws();
                if (p < s.size() && s[p] == ',') p++;
                ws();
            }
            p++;
        } else if (ch == '[') {
            j.t = Json::Arr;
            p++;
            ws();
            while (p < s.size() && s[p] != ']') {
                j.arr.push_back(value());
                ws();
                if (p < s.size() && s[p] == ',') p++;
                ws();
            }
            p++;
        } else if (ch == '"') {
            j.t = Json::Str;
            j.str = string();
        } else if (ch == 't' || ch == 'f' || ch == 'n') {
            while (p < s.size() && isalpha((unsigned char)s[p])) p++;
        } else {
            j.t = Json::Num;
            size_t q = p;
            while (q < s.size() && (isdigit((unsigned char)s[q]) || strchr("+-.eE", s[q]))) q++;
            j.num = atof(s.substr(p, q - p).c_str());
            p = q;
        }
        return j;
    }
};

static Json read_json(const std::string& path) {
    std::ifstream f(path);
    if (!f) return Json();
    std::stringstream ss;
    ss << f.rdbuf();
    std::string text = ss.str();
    return JsonParser(text).value();
}

// Tokens of a Triangle file without comments.
static std::vector<std::string> tokens_of(const std::string& path) {
    std::ifstream f(path);
    std::vector<std::string> lines;
    std::string line;
    std::vector<std::string> tok;
    while (std::getline(f, line)) {
        size_t h = line.find('#');
        if (h != std::string::npos) line = line.substr(0, h);
        std::istringstream ls(line);
        std::string t;
        std::vector<std::string> row;
        while (ls >> t) row.push_back(t);
        if (row.empty()) continue;
        tok.push_back("\n");  // line marker
        tok.insert(tok.end(), row.begin(), row.end());
    }
    return tok;
}

// Lines of numbers of a Triangle file.
static std::vector<std::vector<double>> number_lines(const std::string& path) {
    std::vector<std::vector<double>> out;
    for (const std::string& t : tokens_of(path)) {
        if (t == "\n")
            out.emplace_back();
        else
            out.back().push_back(atof(t.c_str()));
    }
    return out;
}

// Reads the vertices of a .node or .poly; returns the index of the next line.
static bool read_vertices(const std::vector<std::vector<double>>& L, size_t& line, Case& c,
                          long& base, std::string& why) {
    if (line >= L.size() || L[line].size() < 2) return why = "no vertex header", false;
    size_t nv = (size_t)L[line][0];
    line++;
    base = -1;
    for (size_t i = 0; i < nv; i++, line++) {
        if (line >= L.size() || L[line].size() < 3) return why = "short vertex list", false;
        if (base < 0) base = (long)L[line][0];
        add_point(c, L[line][1], L[line][2]);
    }
    return true;
}

// Assembles closed rings from a segment list. By marker (1-based ring id, segments of
// each ring in order) when `by_marker`; otherwise from the segment graph: a component
// whose vertices all have degree 2 is a ring, a simple path is a breakline, and any
// vertex of degree 3 or more makes the file unreadable as rings.
static bool assemble(const std::vector<std::array<uint32_t, 3>>& segs, size_t n, bool by_marker,
                     Case& c, std::string& why) {
    if (by_marker) {
        std::map<uint32_t, std::vector<std::pair<uint32_t, uint32_t>>> per;
        for (const auto& s : segs) per[s[2]].push_back({s[0], s[1]});
        for (auto& kv : per) {
            if (kv.first == 0) return why = "segment with marker 0", false;
            Poly ring;
            const auto& es = kv.second;
            for (size_t i = 0; i < es.size(); i++) {
                if (i > 0 && es[i].first != es[i - 1].second)
                    return why = "ring " + std::to_string(kv.first) + " is not a chain", false;
                ring.push_back(es[i].first);
            }
            // An open chain (a ring reduced to 1 or 2 points) is passed on as it is:
            // rings are implicitly closed, and islets must reject what is too short.
            if (es.back().second != es.front().first) ring.push_back(es.back().second);
            c.rings.push_back(ring);
        }
        return true;
    }
    std::vector<std::vector<uint32_t>> adj(n);
    std::set<std::pair<uint32_t, uint32_t>> seen;
    for (const auto& s : segs) {
        auto key = std::make_pair(std::min(s[0], s[1]), std::max(s[0], s[1]));
        if (s[0] == s[1] || !seen.insert(key).second)
            return why = "zero-length or repeated segment", false;
        adj[s[0]].push_back(s[1]);
        adj[s[1]].push_back(s[0]);
    }
    for (size_t v = 0; v < n; v++)
        if (adj[v].size() > 2)
            return why = "vertex " + std::to_string(v) + " has " +
                         std::to_string(adj[v].size()) + " segments: no ring structure",
                   false;
    std::vector<bool> done(n, false);
    auto walk = [&](uint32_t start) {
        Poly p{start};
        done[start] = true;
        uint32_t prev = UINT32_MAX, cur = start;
        for (;;) {
            uint32_t next = UINT32_MAX;
            for (uint32_t w : adj[cur])
                if (w != prev && !done[w]) {
                    next = w;
                    break;
                }
            if (next == UINT32_MAX) break;
            p.push_back(next);
            done[next] = true;
            prev = cur;
            cur = next;
        }
        return p;
    };
    for (size_t v = 0; v < n; v++)  // paths first, from their ends
        if (!done[v] && adj[v].size() == 1) c.breaklines.push_back(walk((uint32_t)v));
    for (size_t v = 0; v < n; v++)
        if (!done[v] && adj[v].size() == 2) c.rings.push_back(walk((uint32_t)v));
    return true;
}

static bool read_poly(const std::string& path, bool by_marker, Case& c, std::string& why) {
    auto L = number_lines(path);
    size_t line = 0;
    long base = 0;
    if (!read_vertices(L, line, c, base, why)) return false;
    if (line >= L.size()) return why = "no segment header", false;
    size_t ns = (size_t)L[line][0];
    bool markers = L[line].size() > 1 && L[line][1] != 0;
    line++;
    std::vector<std::array<uint32_t, 3>> segs;
    for (size_t i = 0; i < ns; i++, line++) {
        if (line >= L.size() || L[line].size() < 3) return why = "short segment list", false;
        long a = (long)L[line][1] - base, b = (long)L[line][2] - base;
        if (a < 0 || b < 0 || (size_t)a >= c.n() || (size_t)b >= c.n())
            return why = "segment index out of range", false;
        uint32_t m = markers && L[line].size() > 3 ? (uint32_t)L[line][3] : 0;
        segs.push_back({(uint32_t)a, (uint32_t)b, m});
    }
    c.raw_segments = segs;
    if (line < L.size() && !L[line].empty()) {  // hole seeds: i x y
        size_t nh = (size_t)L[line][0];
        line++;
        for (size_t i = 0; i < nh && line < L.size() && L[line].size() >= 3; i++, line++) {
            c.seeds.push_back(L[line][1]);
            c.seeds.push_back(L[line][2]);
        }
    }
    return assemble(segs, c.n(), by_marker && markers, c, why);
}

static std::vector<std::string> list_dir(const std::string& dir) {
    std::vector<std::string> out;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d)) out.push_back(e->d_name);
        closedir(d);
    }
    std::sort(out.begin(), out.end());
    return out;
}

static bool ends_with(const std::string& s, const std::string& suf) {
    return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
}

// Triangle's triangle counts from data/triangle_reference_check.txt, for the files where
// it inserted no vertex ("FILE ok V v S s H h T t Vout v").
static std::map<std::string, long> triangle_counts(const std::string& root) {
    std::map<std::string, long> out;
    std::ifstream f(root + "/triangle_reference_check.txt");
    std::string line;
    while (std::getline(f, line)) {
        std::istringstream ls(line);
        std::string file, status, key;
        long v = -1, t = -1, vout = -2, x;
        ls >> file >> status;
        while (ls >> key >> x) {
            if (key == "V") v = x;
            if (key == "T") t = x;
            if (key == "Vout") vout = x;
        }
        if (status == "ok" && v == vout) out[file] = t;
    }
    return out;
}

static void data_cases(const std::string& root, unsigned limit) {
    std::map<std::string, long> triangle_t = triangle_counts(root);
    // The inputs data/README.md lists as clean (valid, must triangulate).
    static const std::set<std::string> earcut_clean = {
        "building", "dude",    "earcut",  "eberly-6", "filtered-bridge-jhl",
        "hilbert",  "issue16", "issue17", "issue29",  "issue34",
        "issue35",  "issue52", "water-huge3", "touching2"};
    struct Folder {
        std::string dir, manifest;
        bool by_marker;
    };
    const Folder folders[] = {
        {"earcut/poly", "earcut/poly/manifest.json", true},
        {"gshhg_basemap", "gshhg_basemap/manifest.json", true},
        {"cdt/poly", "cdt/poly/manifest.json", false},
        {"triangle_pypi", "", false},
        {"terrain_matplotlib", "", false},
    };
    for (const Folder& f : folders) {
        Json manifest = f.manifest.empty() ? Json() : read_json(root + "/" + f.manifest);
        for (const std::string& file : list_dir(root + "/" + f.dir)) {
            bool poly = ends_with(file, ".poly"), node = ends_with(file, ".node");
            if (!poly && !node) continue;
            std::string stem = file.substr(0, file.size() - 5);
            Case c;
            c.name = f.dir + "/" + file;
            std::string why;
            bool ok;
            if (node) {
                auto L = number_lines(root + "/" + f.dir + "/" + file);
                size_t line = 0;
                long base = 0;
                ok = read_vertices(L, line, c, base, why);
            } else {
                ok = read_poly(root + "/" + f.dir + "/" + file, f.by_marker, c, why);
                if (!ok && !c.raw_segments.empty()) {
                    // No ring structure: check the segments as breaklines over the convex
                    // hull instead (a CDT comparison that needs no nesting).
                    printf("note %s: %s: segments checked as breaklines\n", c.name.c_str(),
                           why.c_str());
                    c.rings.clear();
                    c.breaklines.clear();
                    for (const auto& sg : c.raw_segments) c.breaklines.push_back({sg[0], sg[1]});
                    c.fallback = true;
                    ok = true;
                }
            }
            if (!ok) {
                skipped++;
                printf("skip %s: %s\n", c.name.c_str(), why.c_str());
                continue;
            }
            const Json* m = manifest.get(stem);
            c.verbose = true;
            c.expect = Expect::Any;
            if (f.dir == "earcut/poly") {
                if (earcut_clean.count(stem)) {
                    c.expect = Expect::Ok;
                    // V + 2H - 2C holds when rings neither touch nor share points: use it
                    // where Triangle's count agrees (touching2 is clean but touches).
                    auto t = triangle_t.find("earcut/" + file);
                    long formula = m ? (long)m->number("v_plus_2h_minus_2", -1) : -1;
                    if (m && m->number("duplicate_points", 1) == 0 &&
                        (t == triangle_t.end() || t->second == formula))
                        c.expected_triangles = formula;
                }
            } else if (f.dir == "gshhg_basemap") {
                c.expect = Expect::Ok;  // all five are valid and clean
                if (m) c.expected_triangles = (long)m->number("expected_triangles", -1);
            } else if (f.dir == "cdt/poly" && m) {
                static const char* bad[] = {"duplicate_points", "duplicate_segments",
                                            "zero_length_segments",
                                            "crossing_or_touching_segment_pairs",
                                            "dangling_segment_ends"};
                bool clean = true;
                for (const char* k : bad) clean = clean && m->number(k, 1) == 0;
                const Json* ce = m->get("cdt_expected");
                const Json* aa = ce ? ce->get("auto_ignore_auto") : nullptr;
                if (clean && aa && !c.fallback) {
                    c.expect = Expect::Ok;
                    c.expected_triangles = (long)aa->number("triangles", -1);
                }
            } else if (node) {
                c.expect = Expect::Ok;  // plain point sets
            }
            run_case(c, limit);
        }
    }
}

int main(int argc, char** argv) {
    setvbuf(stdout, nullptr, _IOLBF, 0);
    unsigned limit = getenv("CGAL_CHECK_TIMEOUT") ? (unsigned)atoi(getenv("CGAL_CHECK_TIMEOUT")) : 120;
    // CGAL_CHECK_ROUNDS=k runs k rounds of generated cases with other seeds (default 1).
    int rounds = getenv("CGAL_CHECK_ROUNDS") ? atoi(getenv("CGAL_CHECK_ROUNDS")) : 1;
    for (int round = 0; round < rounds; round++)
        for (const Case& c : generated(round)) run_case(c, limit);
    int generated_total = passed + failed;
    printf("generated cases: %d\n", generated_total);
    if (argc > 1) data_cases(argv[1], limit);
    printf("skipped: %d\n", skipped);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
