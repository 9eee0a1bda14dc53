/*
 * test_no_malloc.c: proves that the firmware path (islets_workspace_bound,
 * islets_workspace_size, islets_max_triangles, islets_triangulate_into with
 * options.threads 1) never calls the allocator, on success and on failure (a bad
 * struct_size among them), with crossings refused and resolved (added points written into
 * the caller's islets_steiner array), and refined with each placement (the farthest
 * point, the default; the off-center; the petal). Linked with
 * -Wl,--wrap=malloc,--wrap=calloc,... so that every allocator call made by libislets.a
 * goes through the counting wrappers below. As a control, the handle API
 * (islets_triangulate) must be seen allocating.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "islets.h"

/* The wrappers. The prototypes of __real_* are provided by the linker's --wrap. */
void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void __real_free(void *p);
int __real_posix_memalign(void **out, size_t align, size_t size);
void *__real_aligned_alloc(size_t align, size_t size);
void *__real_memalign(size_t align, size_t size);

void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);
void __wrap_free(void *p);
int __wrap_posix_memalign(void **out, size_t align, size_t size);
void *__wrap_aligned_alloc(size_t align, size_t size);
void *__wrap_memalign(size_t align, size_t size);

static volatile long calls;

void *__wrap_malloc(size_t size) { calls++; return __real_malloc(size); }
void *__wrap_calloc(size_t n, size_t size) { calls++; return __real_calloc(n, size); }
void *__wrap_realloc(void *p, size_t size) { calls++; return __real_realloc(p, size); }
void __wrap_free(void *p) { calls++; __real_free(p); }
int __wrap_posix_memalign(void **out, size_t align, size_t size) {
    calls++;
    return __real_posix_memalign(out, align, size);
}
void *__wrap_aligned_alloc(size_t align, size_t size) {
    calls++;
    return __real_aligned_alloc(align, size);
}
void *__wrap_memalign(size_t align, size_t size) {
    calls++;
    return __real_memalign(align, size);
}

#define NP 3000
#define GRID 10                   /* islets: GRID x GRID small squares */
#define NRING (4 + 4 * GRID * GRID)
#define NSTEINER 32               /* room for added points: the breakline below needs 20 */

static double g_xy[2 * NP];
static uint32_t g_ring_idx[NRING];
static uint32_t g_ring_starts[2 + GRID * GRID];
static uint32_t g_bl_idx[2];
static uint32_t g_bl_starts[2];
/* The budget is fixed at compile time, as on a device: 64 bytes a point is plenty, and
 * 768 bytes per added point; refinement adds about 48.5 bytes per vertex (its queue and
 * faces, README "Input limits") and 52 more with heights: 112 per vertex here. */
static uint32_t g_ws[(64 * NP + 64 * NRING + 768 * NSTEINER + 112 * (NP + NSTEINER)) / 4];
static uint32_t g_tris[2 * (NP + NSTEINER)][3];
static uint32_t g_regions[2 * (NP + NSTEINER)], g_depths[2 * (NP + NSTEINER)];
static islets_steiner g_steiner[NSTEINER], g_refined[NSTEINER];

static uint64_t lcg(uint64_t *s) {
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return *s >> 11;
}

static int failures;

/* The output arrays of the calls below, in one islets_output. */
static islets_output arrays(uint32_t (*tris)[3], size_t cap, uint32_t *regions, uint32_t *depths,
                            size_t regions_cap, islets_steiner *steiner, size_t steiner_cap) {
    islets_output o;
    islets_output_init(&o);
    o.triangles = tris;
    o.triangles_cap = cap;
    o.regions = regions;
    o.regions_cap = regions ? regions_cap : 0;
    o.depths = depths;
    o.depths_cap = depths ? regions_cap : 0;
    o.steiner = steiner;
    o.steiner_cap = steiner_cap;
    return o;
}
#define CHECK(cond)                                                                 \
    do {                                                                            \
        if (!(cond)) {                                                              \
            failures++;                                                             \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);                  \
        }                                                                           \
    } while (0)

int main(void) {
    uint64_t seed = 42;
    size_t n = 0, r = 0, nr = 0, i, j, ws_bytes = 0, ws_bytes2 = 0, ws_bytes3 = 0, cap = 0;
    size_t cap3 = 0;
    long seen;
    islets_input in;
    islets_options opt;
    islets_summary sum, sum2, sum3;
    islets_error_detail detail, detail3, detail4;
    islets_status st[17];
    size_t ws_bytes4 = 0;
    islets_summary sum4, sum5, sum6;
    islets_error_detail detail5, detail6, detail7;
    islets_output out;
    islets_mesh *mesh = NULL;

    islets_options_init(&opt);
    opt.domain = ISLETS_DOMAIN_NESTING;
    opt.keep_islets = 1;
    /* One thread: the firmware path then never calls the allocator (other counts may,
     * for the strips' copies and to ask the machine for its cores). */
    opt.threads = 1;
    islets_summary_init(&sum);
    islets_summary_init(&sum2);
    islets_summary_init(&sum3);
    islets_summary_init(&sum4);
    islets_summary_init(&sum5);
    islets_summary_init(&sum6);
    /* Outer square 0..100, GRID x GRID islets of side 4, random points elsewhere. */
    g_ring_starts[nr++] = 0;
    {
        static const double corner[4][2] = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
        for (i = 0; i < 4; i++) {
            g_xy[2 * n] = corner[i][0];
            g_xy[2 * n + 1] = corner[i][1];
            g_ring_idx[r++] = (uint32_t)n++;
        }
        g_ring_starts[nr++] = (uint32_t)r;
    }
    for (i = 0; i < GRID; i++) {
        for (j = 0; j < GRID; j++) {
            double x0 = 5 + 9.5 * (double)i, y0 = 5 + 9.5 * (double)j;
            double sq[4][2];
            int k;
            sq[0][0] = x0; sq[0][1] = y0;
            sq[1][0] = x0 + 4; sq[1][1] = y0;
            sq[2][0] = x0 + 4; sq[2][1] = y0 + 4;
            sq[3][0] = x0; sq[3][1] = y0 + 4;
            for (k = 0; k < 4; k++) {
                g_xy[2 * n] = sq[k][0];
                g_xy[2 * n + 1] = sq[k][1];
                g_ring_idx[r++] = (uint32_t)n++;
            }
            g_ring_starts[nr++] = (uint32_t)r;
        }
    }
    while (n < NP) {
        g_xy[2 * n] = 0.5 + (double)(lcg(&seed) % 99000) / 1000.0;
        g_xy[2 * n + 1] = 0.5 + (double)(lcg(&seed) % 99000) / 1000.0 + 1e-7 * (double)(n % 7);
        n++;
    }
    islets_input_init(&in);
    in.points_xy = g_xy;
    in.n_points = n;
    in.ring_indices = g_ring_idx;
    in.n_ring_indices = r;
    in.ring_starts = g_ring_starts;
    in.n_ring_starts = nr;

    calls = 0;
    st[0] = islets_workspace_bound(n, r, &ws_bytes, &detail);
    st[1] = islets_max_triangles(n, &cap);
    out = arrays(g_tris, cap, g_regions, g_depths, cap, NULL, 0);
    st[2] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes, &out, &sum, &detail);
    /* Failure paths must not allocate either. */
    out = arrays(g_tris, cap, NULL, NULL, 0, NULL, 0);
    st[3] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes / 2, &out, &sum, &detail);
    out = arrays(g_tris, 10, NULL, NULL, 0, NULL, 0);
    st[4] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes, &out, &sum, &detail);
    out = arrays(g_tris, cap, NULL, NULL, 0, NULL, 0);
    st[5] = islets_triangulate_into(NULL, &opt, g_ws, ws_bytes, &out, &sum, &detail);
    /* A struct_size not set, in the options and in the summary. */
    opt.struct_size = 0;
    st[14] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes, &out, &sum, &detail);
    opt.struct_size = sizeof opt;
    sum.struct_size = 0;
    st[15] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes, &out, &sum, &detail);
    sum.struct_size = sizeof sum;
    st[16] = islets_workspace_size(&in, &opt, &ws_bytes2, &detail);
    /* A breakline crossing 10 islets, 2 edges each: refused, an input error found deep in
     * the run; resolved, 20 added points. */
    g_bl_idx[0] = 3; /* outer corner (0, 100) */
    g_bl_idx[1] = 1; /* outer corner (100, 0): x + y = 100 cuts the islets with i + j = 9 */
    g_bl_starts[0] = 0;
    g_bl_starts[1] = 2;
    in.breakline_indices = g_bl_idx;
    in.n_breakline_indices = 2;
    in.breakline_starts = g_bl_starts;
    in.n_breakline_starts = 2;
    opt.crossings = ISLETS_CROSSINGS_REFUSE;
    st[6] = islets_workspace_size(&in, &opt, &ws_bytes2, &detail);
    if (st[6] == ISLETS_OK) {
        out = arrays(g_tris, cap, NULL, NULL, 0, NULL, 0);
        st[6] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes2, &out, &sum2, &detail);
    }
    opt.crossings = ISLETS_CROSSINGS_RESOLVE;
    opt.steiner_capacity = NSTEINER;
    st[8] = islets_workspace_size(&in, &opt, &ws_bytes3, &detail3);
    st[9] = islets_max_triangles(n + NSTEINER, &cap3);
    if (st[8] == ISLETS_OK && st[9] == ISLETS_OK && ws_bytes3 <= sizeof g_ws) {
        out = arrays(g_tris, cap3, g_regions, g_depths, cap3, g_steiner, NSTEINER);
        st[8] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes3, &out, &sum3, &detail3);
    }
    /* Too little room: a failure found deep in the run. */
    opt.steiner_capacity = 10;
    st[10] = islets_workspace_size(&in, &opt, &ws_bytes2, &detail4);
    if (st[10] == ISLETS_OK) {
        out = arrays(g_tris, cap3, NULL, NULL, 0, g_steiner, 10);
        st[10] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes2, &out, &sum2, &detail4);
    }
    opt.steiner_capacity = 0;
    in.breakline_indices = NULL;
    in.n_breakline_indices = 0;
    in.breakline_starts = NULL;
    in.n_breakline_starts = 0;
    /* Quality refinement (#13) with a budget of NSTEINER points, in the same fixed room. */
    opt.min_angle = 20;
    opt.max_steiner = NSTEINER;
    opt.steiner_capacity = NSTEINER;
    /* The off-center's points. */
    opt.placement = ISLETS_PLACEMENT_OFF_CENTER;
    st[11] = islets_workspace_size(&in, &opt, &ws_bytes4, &detail5);
    if (st[11] == ISLETS_OK && ws_bytes4 <= sizeof g_ws) {
        out = arrays(g_tris, cap3, g_regions, g_depths, cap3, g_refined, NSTEINER);
        st[11] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes4, &out, &sum4, &detail5);
    }
    /* The same with the petal's points, in the same room. */
    opt.placement = ISLETS_PLACEMENT_PETAL;
    st[12] = ISLETS_BAD_ARGUMENT;
    if (st[11] == ISLETS_OK) {
        out = arrays(g_tris, cap3, g_regions, g_depths, cap3, g_refined, NSTEINER);
        st[12] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes4, &out, &sum5, &detail6);
    }
    /* And with the farthest point (ISLETS_PLACEMENT_FARTHEST, the default), in the same
     * room. */
    opt.placement = ISLETS_PLACEMENT_FARTHEST;
    st[13] = ISLETS_BAD_ARGUMENT;
    if (st[11] == ISLETS_OK) {
        out = arrays(g_tris, cap3, g_regions, g_depths, cap3, g_refined, NSTEINER);
        st[13] = islets_triangulate_into(&in, &opt, g_ws, ws_bytes4, &out, &sum6, &detail7);
    }
    opt.min_angle = 0;
    opt.max_steiner = 0;
    opt.steiner_capacity = 0;
    seen = calls;

    CHECK(seen == 0);
    CHECK(st[0] == ISLETS_OK && st[1] == ISLETS_OK);
    CHECK(ws_bytes <= sizeof g_ws && cap <= sizeof g_tris / sizeof g_tris[0]);
    CHECK(st[2] == ISLETS_OK);
    CHECK(st[2] != ISLETS_OK || sum.threads == 1);
    CHECK(st[3] == ISLETS_WORKSPACE_TOO_SMALL);
    CHECK(st[4] == ISLETS_OUTPUT_TOO_SMALL);
    CHECK(st[5] == ISLETS_NULL_ARGUMENT);
    CHECK(st[14] == ISLETS_STRUCT_SIZE && st[15] == ISLETS_STRUCT_SIZE && st[16] == ISLETS_OK);
    CHECK(st[6] == ISLETS_CONSTRAINTS_CROSS);
    if (st[6] != ISLETS_CONSTRAINTS_CROSS) {
        printf("  crossing breakline: status %u (%s)\n", (unsigned)st[6], detail.message);
    }
    CHECK(ws_bytes3 <= sizeof g_ws && cap3 <= sizeof g_tris / sizeof g_tris[0]);
    CHECK(st[8] == ISLETS_OK);
    if (st[8] != ISLETS_OK) {
        printf("  resolved crossings: status %u (%s)\n", (unsigned)st[8], detail3.message);
    } else {
        CHECK(sum3.steiner == 20 && sum3.crossings == 20);
        for (i = 0; i < sum3.steiner && i < NSTEINER; i++) {
            /* on the breakline x + y = 100, to a few ulps */
            double d = g_steiner[i].x + g_steiner[i].y - 100;
            CHECK(d < 1e-12 && d > -1e-12);
        }
    }
    CHECK(st[10] == ISLETS_STEINER_CAPACITY);
    if (st[10] != ISLETS_STEINER_CAPACITY) {
        printf("  steiner capacity 10: status %u (%s)\n", (unsigned)st[10], detail4.message);
    } else {
        CHECK(detail4.needed > 10 && detail4.got == 10);
    }

    CHECK(ws_bytes4 <= sizeof g_ws);
    CHECK(st[11] == ISLETS_OK);
    if (st[11] != ISLETS_OK) {
        printf("  refinement: status %u (%s), %zu bytes of workspace\n", (unsigned)st[11],
               detail5.message, ws_bytes4);
    } else {
        CHECK(sum4.refined == sum4.steiner && sum4.refined <= NSTEINER && sum4.refined > 0);
        CHECK(sum4.left_budget > 0 && sum4.min_angle_deg > 0);
    }
    CHECK(st[12] == ISLETS_OK);
    if (st[12] != ISLETS_OK) {
        printf("  petal refinement: status %u (%s)\n", (unsigned)st[12], detail6.message);
    } else {
        CHECK(sum5.refined == sum5.steiner && sum5.refined <= NSTEINER && sum5.refined > 0);
    }
    CHECK(st[13] == ISLETS_OK);
    if (st[13] != ISLETS_OK) {
        printf("  farthest refinement: status %u (%s)\n", (unsigned)st[13], detail7.message);
    } else {
        CHECK(sum6.refined == sum6.steiner && sum6.refined <= NSTEINER && sum6.refined > 0);
        CHECK(sum6.left_budget > 0 && sum6.min_angle_deg > 0);
    }

    /* Control: the handle API allocates, and the wrappers see it. */
    calls = 0;
    st[7] = islets_triangulate(&in, &opt, &mesh, NULL);
    CHECK(st[7] == ISLETS_OK);
    CHECK(calls > 0);
    if (st[7] == ISLETS_OK && st[2] == ISLETS_OK) {
        CHECK(islets_mesh_triangle_count(mesh) == sum.triangles || sum.triangles == 0);
    }
    islets_mesh_free(mesh);

    printf("no-malloc: %ld allocator calls on the firmware path (%u triangles, %zu bytes of "
           "workspace), %s\n",
           seen, st[2] == ISLETS_OK ? (unsigned)sum.triangles : 0u, ws_bytes,
           failures ? "FAILED" : "ok");
    if (st[2] != ISLETS_OK) {
        printf("  triangulate_into: %s\n", detail.message);
    }
    return failures == 0 ? 0 : 1;
}
