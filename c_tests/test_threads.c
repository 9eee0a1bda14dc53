/*
 * test_threads.c: islets_options.threads and islets_summary.threads, on both paths. On
 * 120 000 random points, alone and with rings (land, four lakes, an island in one of
 * them; kept with their region ids), the mesh on 2 threads (and on 0: every core, the
 * default, and on SIZE_MAX) is the same set of triangles, regions and depths as on 1
 * thread and as islets_triangulate_into's, and islets_summary.threads reports the threads
 * that ran. Quality refinement runs on one thread. NULL arguments and a bad option fail as
 * with one thread.
 * Built -std=c99 -Wall -Wextra -Werror -pedantic and run under ASan/UBSan (run.sh).
 *
 * Prints one line per failed check and a final "N passed, N failed"; exits 1 on failure.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "islets.h"

#include "check.h"

/* 120 000 scattered points: up to 117 strips of at least 1024 (MIN_STRIP_POINTS), at
 * most 64 (MAX_THREADS). */
#define N_SCATTERED 120000
/* The rings: land (4 corners), four lakes of LAKE vertices, an island of ISLAND. */
#define LAKE 48
#define ISLAND 24
#define N_RING_POINTS (4 + 4 * LAKE + ISLAND)
#define N_POINTS (N_SCATTERED + N_RING_POINTS)

static double g_xy[2 * N_POINTS];
static uint32_t g_rings[N_RING_POINTS];
static uint32_t g_starts[7];

static uint64_t g_rng = 0x9E3779B97F4A7C15u;

/* A uniform double in [0, 1) (xorshift64*). */
static double uniform(void) {
    g_rng ^= g_rng >> 12;
    g_rng ^= g_rng << 25;
    g_rng ^= g_rng >> 27;
    return (double)((g_rng * 2685821657736338717u) >> 11) / 9007199254740992.0;
}

/* A regular polygon of `k` vertices around (cx, cy), counter-clockwise, from point
 * `first`, appended to the ring arrays as ring `ring`. */
static void polygon(size_t first, size_t k, double cx, double cy, double r, size_t ring,
                    size_t *entry) {
    size_t i;
    g_starts[ring] = (uint32_t)*entry;
    for (i = 0; i < k; i++) {
        double a = 6.283185307179586 * (double)i / (double)k;
        g_xy[2 * (first + i)] = cx + r * cos(a);
        g_xy[2 * (first + i) + 1] = cy + r * sin(a);
        g_rings[(*entry)++] = (uint32_t)(first + i);
    }
    g_starts[ring + 1] = (uint32_t)*entry;
}

/* Scattered points in [0, 1000)^2, then the ring vertices: land around them, four lakes
 * and an island in the first lake. */
static void make_points(void) {
    static const double land[] = {-10, -10, 1010, -10, 1010, 1010, -10, 1010};
    static const double lakes[4][2] = {{250, 250}, {750, 250}, {250, 750}, {700, 700}};
    size_t i, entry = 0, first = N_SCATTERED;
    for (i = 0; i < 2 * N_SCATTERED; i++) {
        g_xy[i] = 1000.0 * uniform();
    }
    g_starts[0] = 0;
    for (i = 0; i < 4; i++) {
        g_xy[2 * (first + i)] = land[2 * i];
        g_xy[2 * (first + i) + 1] = land[2 * i + 1];
        g_rings[entry++] = (uint32_t)(first + i);
    }
    g_starts[1] = (uint32_t)entry;
    first += 4;
    for (i = 0; i < 4; i++) {
        polygon(first, LAKE, lakes[i][0] + 0.123, lakes[i][1] + 0.456, 150.0 - 20.0 * i, 1 + i,
                &entry);
        first += LAKE;
    }
    polygon(first, ISLAND, 250.789, 250.321, 60.0, 5, &entry);
}

static islets_input scattered_input(void) {
    islets_input in;
    islets_input_init(&in);
    in.points_xy = g_xy;
    in.n_points = N_SCATTERED;
    return in;
}

static islets_input ring_input(void) {
    islets_input in;
    islets_input_init(&in);
    in.points_xy = g_xy;
    in.n_points = N_POINTS;
    in.ring_indices = g_rings;
    in.n_ring_indices = N_RING_POINTS;
    in.ring_starts = g_starts;
    in.n_ring_starts = 7;
    return in;
}

/* A triangle with its region and depth, rotated to start at its smallest vertex. */
typedef struct {
    uint32_t v[3], region, depth;
} tri;

static int cmp_tri(const void *a, const void *b) {
    const uint32_t *x = (const uint32_t *)a, *y = (const uint32_t *)b;
    int k;
    for (k = 0; k < 5; k++) {
        if (x[k] != y[k]) {
            return x[k] < y[k] ? -1 : 1;
        }
    }
    return 0;
}

/* The mesh's triangles as a sorted array of canonical rotations (malloc'ed; NULL when
 * the mesh has none or memory ran out). */
static tri *canonical(const islets_mesh *mesh, size_t *n_out) {
    size_t n = islets_mesh_triangle_count(mesh), i;
    const uint32_t *t = islets_mesh_triangles(mesh);
    const uint32_t *r = islets_mesh_regions(mesh), *d = islets_mesh_depths(mesh);
    tri *out;
    *n_out = n;
    if (n == 0 || !t || !r || !d) {
        return NULL;
    }
    out = (tri *)malloc(n * sizeof *out);
    if (!out) {
        return NULL;
    }
    for (i = 0; i < n; i++) {
        uint32_t a = t[3 * i], b = t[3 * i + 1], c = t[3 * i + 2];
        while (a > b || a > c) {
            uint32_t x = a;
            a = b;
            b = c;
            c = x;
        }
        out[i].v[0] = a;
        out[i].v[1] = b;
        out[i].v[2] = c;
        out[i].region = r[i];
        out[i].depth = d[i];
    }
    qsort(out, n, sizeof *out, cmp_tri);
    return out;
}

/* `opt` (NULL: the defaults) with `threads`. */
static islets_options with_threads(const islets_options *opt, size_t threads) {
    islets_options o;
    if (opt) {
        o = *opt;
    } else {
        islets_options_init(&o);
    }
    o.threads = threads;
    return o;
}

/* The threads the Delaunay phase of `mesh` ran on (islets_summary.threads); 0 when the
 * summary cannot be read. */
static size_t mesh_threads(const islets_mesh *mesh) {
    islets_summary sum;
    islets_summary_init(&sum);
    return islets_mesh_summary(mesh, &sum) == ISLETS_OK ? sum.threads : 0;
}

/* Runs islets_triangulate(in, opt with `threads`); NULL (and a failed check) on error. */
static islets_mesh *run_threads(const islets_input *in, const islets_options *opt,
                                size_t threads, int line) {
    islets_mesh *mesh = NULL;
    islets_error_detail d;
    islets_options o = with_threads(opt, threads);
    islets_status s = islets_triangulate(in, &o, &mesh, &d);
    if (s != ISLETS_OK || !mesh) {
        failed++;
        printf("FAIL line %d: threads %zu: %s: %s\n", line, threads, islets_status_str(s),
               s == ISLETS_OK ? "" : d.message);
        return NULL;
    }
    passed++;
    return mesh;
}

/* Expects `mesh` to hold `want` (n triangles) and to have run on `threads` threads. */
static void expect_same(const islets_mesh *mesh, const tri *want, size_t n, size_t threads,
                        int line) {
    size_t got_n = 0;
    tri *got = mesh ? canonical(mesh, &got_n) : NULL;
    islets_summary sum;
    int same = got && want && got_n == n && memcmp(got, want, n * sizeof *got) == 0;
    islets_summary_init(&sum);
    if (!same || mesh_threads(mesh) != threads) {
        failed++;
        printf("FAIL line %d: %zu triangles (want %zu), %s, %zu threads (want %zu)\n", line,
               got_n, n, same ? "the same" : "different", mesh_threads(mesh), threads);
    } else {
        passed++;
    }
    CHECK(islets_mesh_summary(mesh, &sum) == ISLETS_OK && sum.triangles == n);
    free(got);
}

/* The firmware path on `threads` threads: the same set of triangles as `want` (n of
 * them), regions and depths, and the summary's threads `ran` (0: at least 1 and at most
 * `strips`). */
static void firmware_same(const islets_input *in, const islets_options *opt, size_t threads,
                          const tri *want, size_t n, size_t ran, size_t strips, int line) {
    islets_options o = with_threads(opt, threads);
    islets_output out;
    islets_summary sum;
    islets_error_detail d;
    size_t bytes = 0, cap = 0, i;
    void *ws;
    tri *got;
    islets_output_init(&out);
    islets_summary_init(&sum);
    CHECK_STATUS(islets_workspace_size(in, &o, &bytes, &d), ISLETS_OK);
    CHECK_STATUS(islets_max_triangles(in->n_points, &cap), ISLETS_OK);
    ws = malloc(bytes);
    out.triangles = (uint32_t(*)[3])malloc(cap * sizeof *out.triangles);
    out.regions = (uint32_t *)malloc(cap * sizeof *out.regions);
    out.depths = (uint32_t *)malloc(cap * sizeof *out.depths);
    out.triangles_cap = out.regions_cap = out.depths_cap = cap;
    got = (tri *)malloc(cap * sizeof *got);
    if (ws && out.triangles && out.regions && out.depths && got) {
        islets_status s = islets_triangulate_into(in, &o, ws, bytes, &out, &sum, &d);
        CHECK_STATUS(s, ISLETS_OK);
        for (i = 0; s == ISLETS_OK && i < sum.triangles; i++) {
            uint32_t a = out.triangles[i][0], b = out.triangles[i][1], c = out.triangles[i][2];
            while (a > b || a > c) {
                uint32_t x = a;
                a = b;
                b = c;
                c = x;
            }
            got[i].v[0] = a;
            got[i].v[1] = b;
            got[i].v[2] = c;
            got[i].region = out.regions[i];
            got[i].depth = out.depths[i];
        }
        qsort(got, sum.triangles, sizeof *got, cmp_tri);
        if (s != ISLETS_OK || sum.triangles != n || memcmp(got, want, n * sizeof *got) != 0 ||
            (ran ? sum.threads != ran : sum.threads < 1 || sum.threads > strips)) {
            failed++;
            printf("FAIL line %d: firmware path, %zu threads asked: %zu triangles (want %zu), "
                   "%zu threads ran (want %zu)\n",
                   line, threads, sum.triangles, n, sum.threads, ran);
        } else {
            passed++;
        }
    } else {
        CHECK(0); /* out of memory */
    }
    free(ws);
    free(out.triangles);
    free(out.regions);
    free(out.depths);
    free(got);
}

/* One input on 1, 2, 0 (every core) and SIZE_MAX threads, by islets_triangulate and by
 * islets_triangulate_into. */
static void same_for_any_threads(const islets_input *in, const islets_options *opt,
                                 size_t n_points) {
    size_t n = 0, strips = n_points / 1024 < 64 ? n_points / 1024 : 64;
    islets_options regions = with_threads(opt, 1);
    islets_mesh *one, *m;
    tri *want;
    /* Delete mode: regions and depths too, to compare them. */
    regions.regions = 1;
    one = run_threads(in, &regions, 1, __LINE__);
    want = one ? canonical(one, &n) : NULL;
    opt = &regions;
    CHECK(want != NULL && n > n_points);
    CHECK(mesh_threads(one) == 1);

    m = run_threads(in, opt, 2, __LINE__);
    expect_same(m, want, n, 2, __LINE__);
    islets_mesh_free(m);

    /* 0: every core the machine reports (at least 1; at most `strips`). */
    m = run_threads(in, opt, 0, __LINE__);
    CHECK(mesh_threads(m) >= 1 && mesh_threads(m) <= strips);
    expect_same(m, want, n, mesh_threads(m), __LINE__);
    islets_mesh_free(m);

    /* Far more threads than allowed: MAX_THREADS (64), each with a strip of at least
     * 1024 points. */
    m = run_threads(in, opt, SIZE_MAX, __LINE__);
    expect_same(m, want, n, strips, __LINE__);
    islets_mesh_free(m);

    /* The default options' threads (0: every core), the same mesh. */
    {
        islets_options d;
        islets_options_init(&d);
        d.keep_islets = opt->keep_islets;
        d.regions = 1;
        CHECK(d.threads == 0);
        m = NULL;
        CHECK_STATUS(islets_triangulate(in, &d, &m, NULL), ISLETS_OK);
        CHECK(mesh_threads(m) >= 1 && mesh_threads(m) <= strips);
        expect_same(m, want, n, mesh_threads(m), __LINE__);
        islets_mesh_free(m);
    }

    /* The firmware path honours the threads too, with the same triangles. */
    if (want != NULL) {
        firmware_same(in, opt, 1, want, n, 1, strips, __LINE__);
        firmware_same(in, opt, 2, want, n, 2, strips, __LINE__);
        firmware_same(in, opt, 0, want, n, 0, strips, __LINE__);
        firmware_same(in, opt, SIZE_MAX, want, n, strips, strips, __LINE__);
    }

    islets_mesh_free(one);
    free(want);
}

static islets_options keep_islets(void) {
    islets_options o;
    islets_options_init(&o);
    o.keep_islets = 1;
    return o;
}

static void test_scattered(void) {
    islets_input in = scattered_input();
    same_for_any_threads(&in, NULL, N_SCATTERED);
}

static void test_rings(void) {
    islets_input in = ring_input();
    islets_options keep = keep_islets();
    islets_mesh *m;
    size_t i, n, lake = 0, island = 0;
    same_for_any_threads(&in, &keep, N_POINTS);
    same_for_any_threads(&in, NULL, N_POINTS);
    /* The kept lakes and the island in the first one are there, on 2 threads. */
    m = run_threads(&in, &keep, 2, __LINE__);
    n = islets_mesh_triangle_count(m);
    for (i = 0; m && i < n; i++) {
        lake += islets_mesh_depths(m)[i] == 1;
        island += islets_mesh_depths(m)[i] == 2;
    }
    CHECK(lake > 1000 && island > 100);
    CHECK(mesh_threads(m) == 2);
    islets_mesh_free(m);
}

/* Quality refinement builds on one thread whatever is asked. */
static void test_quality_is_one_thread(void) {
    islets_input in = ring_input();
    islets_options o;
    islets_mesh *m;
    islets_options_init(&o);
    o.min_angle = 20;
    o.max_steiner = 200;
    m = run_threads(&in, &o, 2, __LINE__);
    CHECK(m != NULL && mesh_threads(m) == 1);
    islets_mesh_free(m);
}

/* A small input runs on one thread; errors and NULLs as islets_triangulate's. */
static void test_small_and_errors(void) {
    static const double xy[] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 3, 1, 3, 3, 1, 3};
    static const uint32_t rings[] = {0, 1, 2, 3, 4, 5, 6, 7}, starts[] = {0, 4, 8};
    islets_input in;
    islets_options o;
    islets_error_detail d;
    islets_mesh *mesh = NULL, *sentinel = (islets_mesh *)&d;
    islets_summary sum;
    islets_options two = with_threads(NULL, 2), zero = with_threads(NULL, 0);
    islets_input_init(&in);
    islets_summary_init(&sum);
    in.points_xy = xy, in.n_points = 8;
    in.ring_indices = rings, in.n_ring_indices = 8;
    in.ring_starts = starts, in.n_ring_starts = 3;
    CHECK_STATUS(islets_triangulate(&in, &two, &mesh, NULL), ISLETS_OK);
    CHECK(islets_mesh_triangle_count(mesh) == 8 && mesh_threads(mesh) == 1);
    islets_mesh_free(mesh);

    CHECK(mesh_threads(NULL) == 0);
    CHECK_STATUS(islets_mesh_summary(NULL, &sum), ISLETS_NULL_ARGUMENT);
    CHECK_STATUS(islets_triangulate(NULL, &two, &mesh, &d), ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "input") == 0);
    CHECK_STATUS(islets_triangulate(&in, &two, NULL, &d), ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "out_mesh") == 0);
    CHECK_STATUS(islets_triangulate(NULL, &zero, NULL, NULL), ISLETS_NULL_ARGUMENT);
    islets_options_init(&o);
    o.threads = 2;
    o.domain = 7;
    mesh = sentinel;
    CHECK_STATUS(islets_triangulate(&in, &o, &mesh, &d), ISLETS_INVALID_OPTION);
    CHECK(mesh == sentinel && d.status == (uint32_t)ISLETS_INVALID_OPTION);
    CHECK(strcmp(d.argument, "options->domain") == 0);
}

int main(void) {
    make_points();
    test_scattered();
    test_rings();
    test_quality_is_one_thread();
    test_small_and_errors();
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
