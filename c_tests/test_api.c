/*
 * test_api.c: C99 tests of every entry point of libislets, every status code that an
 * input can produce, and every NULL argument. Built -std=c99 -Wall -Wextra -Werror
 * -pedantic, run once under ASan/UBSan and once under valgrind (run.sh).
 *
 * Prints one line per failed check and a final "N passed, N failed"; exits 1 on failure.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "islets.h"

#include "check.h"

/* A 4x4 square of land with a 2x2 lake: 10 triangles in the hull, 8 kept. */
static const double SQUARE_XY[] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 3, 1, 3, 3, 1, 3};
static const uint32_t SQUARE_RING_INDICES[] = {0, 1, 2, 3, 4, 5, 6, 7};
static const uint32_t SQUARE_RING_STARTS[] = {0, 4, 8};

static islets_input square_input(void) {
    islets_input in;
    islets_input_init(&in);
    in.points_xy = SQUARE_XY;
    in.n_points = 8;
    in.ring_indices = SQUARE_RING_INDICES;
    in.n_ring_indices = 8;
    in.ring_starts = SQUARE_RING_STARTS;
    in.n_ring_starts = 3;
    return in;
}

/* Two breaklines crossing at (1, 1): (0,0)-(2,2) is breakline 0 (global segment 0),
 * (0,2)-(2,0) breakline 1 (global segment 2, after breakline 0's two entries). */
static const double CROSS_XY[] = {0, 0, 2, 2, 0, 2, 2, 0};
static const double CROSS_Z[] = {0, 2, 4, 6}; /* 1 along breakline 0 at (1, 1), 5 along 1 */
static const uint32_t CROSS_BL[] = {0, 1, 2, 3};
static const uint32_t CROSS_BL_STARTS[] = {0, 2, 4};

static islets_input cross_input(void) {
    islets_input in;
    islets_input_init(&in);
    in.points_xy = CROSS_XY;
    in.n_points = 4;
    in.breakline_indices = CROSS_BL;
    in.n_breakline_indices = 4;
    in.breakline_starts = CROSS_BL_STARTS;
    in.n_breakline_starts = 3;
    return in;
}

static islets_input points_input(const double *xy, size_t n) {
    islets_input in;
    islets_input_init(&in);
    in.points_xy = xy;
    in.n_points = n;
    return in;
}

/* Options with every other field 0 (the defaults: even-odd fill, crossings resolved, no
 * room for added points, the farthest point's placement, every core). */
static islets_options options(uint32_t domain, uint32_t keep_islets) {
    islets_options o;
    islets_options_init(&o);
    o.domain = domain;
    o.keep_islets = keep_islets;
    return o;
}

/* The defaults, but crossings refused: today's errors for crossing constraints. */
static islets_options refusing(void) {
    islets_options o = options(ISLETS_DOMAIN_NESTING, 0);
    o.crossings = ISLETS_CROSSINGS_REFUSE;
    return o;
}

static void fill_detail(islets_error_detail *d) { memset(d, 0xAB, sizeof *d); }

/* islets_triangulate_into with the arrays of an islets_output given one by one. */
static islets_status into(const islets_input *in, const islets_options *opt, void *ws,
                          size_t ws_bytes, uint32_t (*tris)[3], size_t tris_cap,
                          uint32_t *regions, size_t regions_cap, uint32_t *depths,
                          size_t depths_cap, islets_steiner *steiner, size_t steiner_cap,
                          islets_summary *sum, islets_error_detail *d) {
    islets_output out;
    islets_output_init(&out);
    out.triangles = tris;
    out.triangles_cap = tris_cap;
    out.regions = regions;
    out.regions_cap = regions_cap;
    out.depths = depths;
    out.depths_cap = depths_cap;
    out.steiner = steiner;
    out.steiner_cap = steiner_cap;
    return islets_triangulate_into(in, opt, ws, ws_bytes, &out, sum, d);
}

static int detail_untouched(const islets_error_detail *d) {
    const unsigned char *b = (const unsigned char *)d;
    size_t i;
    for (i = 0; i < sizeof *d; i++) {
        if (b[i] != 0xAB) {
            return 0;
        }
    }
    return 1;
}

/* Runs the handle API on `in` and expects `want`; on failure *out_mesh must stay as it
 * was and the detail must carry the same status. Returns the detail. */
static islets_error_detail expect_failure(const islets_input *in, const islets_options *opt,
                                          islets_status want, int line) {
    islets_error_detail d;
    islets_mesh *sentinel = (islets_mesh *)&d; /* any non-NULL value, never dereferenced */
    islets_mesh *mesh = sentinel;
    islets_status s;
    fill_detail(&d);
    s = islets_triangulate(in, opt, &mesh, &d);
    if (s != want) {
        failed++;
        printf("FAIL line %d: status %u (%s: %s), expected %u\n", line, (unsigned)s,
               islets_status_str(s), s == ISLETS_OK ? "" : d.message, (unsigned)want);
    } else {
        passed++;
    }
    CHECK(mesh == sentinel);
    CHECK(d.status == (uint32_t)want);
    CHECK(strlen(d.message) > 0 && strlen(d.message) < ISLETS_MESSAGE_BYTES);
    if (s == ISLETS_OK && mesh != sentinel) {
        islets_mesh_free(mesh);
    }
    return d;
}

/* Canonical form of a triangle list: each rotated to put its smallest vertex first,
 * then sorted. */
static int cmp_tri(const void *a, const void *b) {
    const uint32_t *x = (const uint32_t *)a, *y = (const uint32_t *)b;
    int k;
    for (k = 0; k < 3; k++) {
        if (x[k] != y[k]) {
            return x[k] < y[k] ? -1 : 1;
        }
    }
    return 0;
}

static void canonical(uint32_t *t, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) {
        uint32_t *v = t + 3 * i;
        while (v[0] > v[1] || v[0] > v[2]) {
            uint32_t a = v[0];
            v[0] = v[1];
            v[1] = v[2];
            v[2] = a;
        }
    }
    qsort(t, n, 3 * sizeof(uint32_t), cmp_tri);
}

static void test_version_and_status_strings(void) {
    char want[64];
    static const uint32_t all[] = {
        ISLETS_OK, ISLETS_NULL_ARGUMENT, ISLETS_MISALIGNED, ISLETS_BAD_ARGUMENT,
        ISLETS_INVALID_OPTION, ISLETS_STRUCT_SIZE, ISLETS_TOO_MANY_POINTS,
        ISLETS_TOO_FEW_POINTS,
        ISLETS_ALL_COLLINEAR, ISLETS_NON_FINITE_COORDINATE, ISLETS_COORDINATE_OUT_OF_RANGE,
        ISLETS_BAD_HOLE_SEED, ISLETS_BAD_POLYLINE_STARTS, ISLETS_POINT_INDEX_OUT_OF_RANGE,
        ISLETS_RING_TOO_SHORT, ISLETS_BREAKLINE_TOO_SHORT, ISLETS_RING_DEGENERATE,
        ISLETS_RING_SELF_TOUCHING, ISLETS_CONSTRAINTS_CROSS, ISLETS_CONSTRAINTS_OVERLAP,
        ISLETS_RINGS_CROSS, ISLETS_WORKSPACE_TOO_SMALL, ISLETS_OUTPUT_TOO_SMALL,
        ISLETS_CAPACITY_EXCEEDED, ISLETS_STEINER_CAPACITY, ISLETS_INVALID_VERTEX,
        ISLETS_INVALID_ORIENTATION,
        ISLETS_INVALID_EDGE_USED_TWICE, ISLETS_INVALID_NOT_DELAUNAY,
        ISLETS_INVALID_MISSING_RING_EDGE, ISLETS_INVALID_MISSING_BREAKLINE,
        ISLETS_INVALID_STRAY_BOUNDARY, ISLETS_INVALID_HULL_NOT_COVERED, ISLETS_PANIC,
        ISLETS_OUT_OF_MEMORY, ISLETS_INTERNAL, ISLETS_UNKNOWN_ERROR};
    size_t n = sizeof all / sizeof all[0], i, j;
    const char *unknown = islets_status_str(123456u);

    sprintf(want, "%d.%d.%d", ISLETS_VERSION_MAJOR, ISLETS_VERSION_MINOR, ISLETS_VERSION_PATCH);
    CHECK(islets_version() != NULL && strcmp(islets_version(), want) == 0);

    CHECK(unknown != NULL && strcmp(unknown, "unknown status value") == 0);
    CHECK(islets_status_str(1u) == unknown && islets_status_str(UINT32_MAX) == unknown);
    CHECK(strcmp(islets_status_str(ISLETS_OK), "success") == 0);
    /* Never renumbered: a few spot checks of the ABI numbers. */
    CHECK(ISLETS_OK == 0 && ISLETS_NULL_ARGUMENT == 100 && ISLETS_TOO_MANY_POINTS == 200);
    CHECK(ISLETS_WORKSPACE_TOO_SMALL == 300 && ISLETS_INVALID_VERTEX == 400);
    CHECK(ISLETS_STEINER_CAPACITY == 303 && ISLETS_INVALID_OPTION == 103);
    /* New in ABI 3: 104 (ABI 2's ISLETS_INVALID_QUALITY) is not used again. */
    CHECK(ISLETS_STRUCT_SIZE == 105 && ISLETS_INTERNAL == 902 && ISLETS_ABI_MAJOR == 3);
    CHECK(islets_status_str(104u) == unknown);
    CHECK(ISLETS_FILL_EVEN_ODD == 0 && ISLETS_FILL_WINDING == 1);
    CHECK(ISLETS_CROSSINGS_RESOLVE == 0 && ISLETS_CROSSINGS_REFUSE == 1);
    CHECK(ISLETS_PANIC == 900 && ISLETS_UNKNOWN_ERROR == 999);
    for (i = 0; i < n; i++) {
        const char *s = islets_status_str(all[i]);
        CHECK(s != NULL && s[0] != '\0' && s != unknown);
        for (j = 0; j < i; j++) {
            CHECK(strcmp(s, islets_status_str(all[j])) != 0);
        }
    }
}

static void test_sizes(void) {
    size_t bytes = 12345, tris = 12345;
    union {
        size_t s[3];
        char c[3 * sizeof(size_t)];
    } buf;

    CHECK_STATUS(islets_workspace_bound(8, 8, &bytes, NULL), ISLETS_OK);
    CHECK(bytes > 0 && bytes % 4 == 0);
    CHECK_STATUS(islets_workspace_bound(8, 8, NULL, NULL), ISLETS_NULL_ARGUMENT);
    CHECK_STATUS(islets_workspace_bound(8, 8, (size_t *)(void *)(buf.c + 1), NULL),
                 ISLETS_MISALIGNED);
    bytes = 777;
    CHECK_STATUS(islets_workspace_bound(ISLETS_MAX_POINTS + 1, 0, &bytes, NULL),
                 ISLETS_TOO_MANY_POINTS);
    CHECK_STATUS(islets_workspace_bound(10, SIZE_MAX, &bytes, NULL), ISLETS_CAPACITY_EXCEEDED);
    CHECK(bytes == 777); /* outputs written only on success */
    CHECK_STATUS(islets_workspace_bound(ISLETS_MAX_POINTS, 0, &bytes, NULL), ISLETS_OK);
    CHECK(bytes > (size_t)ISLETS_MAX_POINTS * 60);

    CHECK_STATUS(islets_max_triangles(8, &tris), ISLETS_OK);
    CHECK(tris == 11);
    CHECK_STATUS(islets_max_triangles(0, &tris), ISLETS_OK);
    CHECK(tris == 1);
    CHECK_STATUS(islets_max_triangles(8, NULL), ISLETS_NULL_ARGUMENT);
    CHECK_STATUS(islets_max_triangles(8, (size_t *)(void *)(buf.c + 1)), ISLETS_MISALIGNED);
    tris = 777;
    CHECK_STATUS(islets_max_triangles(ISLETS_MAX_POINTS + 1, &tris), ISLETS_TOO_MANY_POINTS);
    CHECK(tris == 777);
}

/* Workspace and output arrays for the firmware tests, statically allocated. */
static uint32_t g_ws[4096];
static uint32_t g_tris[64][3];
static uint32_t g_regions[64], g_depths[64];

static void test_firmware_path(void) {
    islets_input in = square_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_summary sum, untouched;
    islets_error_detail d;
    size_t ws_bytes = 0, i;
    union {
        double d[20];
        char c[20 * sizeof(double)];
    } mis;
    islets_input bad;
    islets_summary_init(&sum);

    CHECK_STATUS(islets_workspace_bound(8, 8, &ws_bytes, NULL), ISLETS_OK);
    CHECK(ws_bytes <= sizeof g_ws);

    fill_detail(&d);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, g_regions, 64,
                      g_depths, 64, NULL, 0, &sum, &d),
                 ISLETS_OK);
    CHECK(detail_untouched(&d)); /* the detail is written only on failure */
    CHECK(sum.triangles == 8 && sum.removed == 2 && sum.points == 8 && sum.vertices == 8);
    CHECK(sum.rings == 2 && sum.duplicates == 0 && sum.islet_triangles == 2);
    CHECK(sum.workspace_bytes == ws_bytes && sum.constraint_edges == 8 && sum.splits == 0);
    for (i = 0; i < sum.triangles; i++) {
        CHECK(g_regions[i] == 0 && g_depths[i] == 0);
        /* no triangle uses only lake vertices */
        CHECK(!(g_tris[i][0] >= 4 && g_tris[i][1] >= 4 && g_tris[i][2] >= 4));
    }
    CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])g_tris, sum.triangles, &d),
                 ISLETS_OK);

    /* NULL options mean the defaults; regions and depths are optional. */
    CHECK_STATUS(into(&in, NULL, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, NULL),
                 ISLETS_OK);
    CHECK(sum.triangles == 8);

    /* keep_islets: the lake's 2 triangles come back with region 2 (ring 1) and depth 1. */
    opt.keep_islets = 1;
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, g_regions, 64,
                      g_depths, 64, NULL, 0, &sum, NULL),
                 ISLETS_OK);
    CHECK(sum.triangles == 10 && sum.islet_triangles == 2);
    {
        size_t lake = 0;
        for (i = 0; i < sum.triangles; i++) {
            if (g_regions[i] != 0) {
                lake++;
                CHECK(g_regions[i] == 2 && g_depths[i] == 1);
            } else {
                CHECK(g_depths[i] == 0);
            }
        }
        CHECK(lake == 2);
    }
    opt.keep_islets = 0;

    /* Size queries through NULL/0. */
    fill_detail(&d);
    memset(&untouched, 0x5A, sizeof untouched);
    untouched.struct_size = sizeof untouched;
    sum = untouched;
    CHECK_STATUS(into(&in, &opt, NULL, 0, g_tris, 64, NULL, 0, NULL, 0, NULL, 0,
                      &sum, &d),
                 ISLETS_WORKSPACE_TOO_SMALL);
    CHECK(d.status == ISLETS_WORKSPACE_TOO_SMALL && d.needed == ws_bytes && d.got == 0);
    CHECK(memcmp(&sum, &untouched, sizeof sum) == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes - 4, g_tris, 64, NULL, 0, NULL,
                      0, NULL, 0, &sum, &d),
                 ISLETS_WORKSPACE_TOO_SMALL);
    CHECK(d.needed == ws_bytes && d.got == ws_bytes - 4);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, NULL, 0, NULL, 0, NULL, 0, NULL,
                      0, &sum, &d),
                 ISLETS_OUTPUT_TOO_SMALL);
    CHECK(d.needed == 8 && d.got == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 7, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_OUTPUT_TOO_SMALL);
    CHECK(d.needed == 8 && d.got == 7);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, g_regions, 3, NULL,
                      0, NULL, 0, &sum, &d),
                 ISLETS_OUTPUT_TOO_SMALL);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, g_depths,
                      5, NULL, 0, &sum, &d),
                 ISLETS_OUTPUT_TOO_SMALL);
    CHECK(memcmp(&sum, &untouched, sizeof sum) == 0);

    /* NULL arguments. */
    CHECK_STATUS(into(NULL, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK(d.argument != NULL && strcmp(d.argument, "input") == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, NULL, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "out_summary") == 0);
    CHECK_STATUS(into(&in, &opt, NULL, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "workspace") == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, NULL, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "output->triangles") == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 64, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "output->regions") == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 64,
                      NULL, 0, &sum, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "output->depths") == 0);
    {
        static const char *names[] = {"input->points_xy", "input->ring_indices",
                                      "input->ring_starts", "input->breakline_indices",
                                      "input->breakline_starts", "input->hole_seeds_xy"};
        int k;
        for (k = 0; k < 6; k++) {
            bad = square_input();
            switch (k) {
            case 0: bad.points_xy = NULL; break;
            case 1: bad.ring_indices = NULL; break;
            case 2: bad.ring_starts = NULL; break;
            case 3: bad.n_breakline_indices = 2; break;
            case 4: bad.n_breakline_starts = 2; break;
            default: bad.n_hole_seeds = 1; break;
            }
            CHECK_STATUS(into(&bad, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0,
                              NULL, 0, NULL, 0, &sum, &d),
                         ISLETS_NULL_ARGUMENT);
            CHECK(d.argument != NULL && strcmp(d.argument, names[k]) == 0);
            CHECK(expect_failure(&bad, NULL, ISLETS_NULL_ARGUMENT, __LINE__).argument != NULL);
            CHECK_STATUS(islets_validate(&bad, NULL, NULL, 0, &d), ISLETS_NULL_ARGUMENT);
        }
    }
    CHECK(memcmp(&sum, &untouched, sizeof sum) == 0);

    /* Misaligned pointers. */
    memcpy(mis.c + 1, SQUARE_XY, sizeof SQUARE_XY);
    bad = square_input();
    bad.points_xy = (const double *)(void *)(mis.c + 1);
    CHECK_STATUS(into(&bad, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_MISALIGNED);
    CHECK(strcmp(d.argument, "input->points_xy") == 0);
    bad = square_input();
    bad.ring_indices = (const uint32_t *)(const void *)((const char *)SQUARE_RING_INDICES + 2);
    bad.n_ring_indices = 4;
    CHECK_STATUS(into(&bad, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_MISALIGNED);
    CHECK_STATUS(into(&in, &opt, (char *)g_ws + 1, ws_bytes, g_tris, 64, NULL, 0,
                      NULL, 0, NULL, 0, &sum, &d),
                 ISLETS_MISALIGNED);
    CHECK(strcmp(d.argument, "workspace") == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes,
                      (uint32_t(*)[3])(void *)((char *)g_tris + 2), 60, NULL, 0,
                      NULL, 0, NULL, 0, &sum, &d),
                 ISLETS_MISALIGNED);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, (islets_summary *)(void *)((char *)&mis + 4), &d),
                 ISLETS_MISALIGNED);

    /* Overlapping buffers. */
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, (uint32_t(*)[3])g_ws, 16, NULL,
                      0, NULL, 0, NULL, 0, &sum, &d),
                 ISLETS_BAD_ARGUMENT);
    CHECK(strstr(d.message, "overlaps") != NULL);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, g_tris[0], 64, NULL,
                      0, NULL, 0, &sum, &d),
                 ISLETS_BAD_ARGUMENT);
    {
        /* An output on top of the input points. */
        double pts[32];
        islets_input alias = square_input();
        memcpy(pts, SQUARE_XY, sizeof SQUARE_XY);
        alias.points_xy = pts;
        CHECK_STATUS(into(&alias, &opt, g_ws, ws_bytes, g_tris, 64,
                          (uint32_t *)(void *)pts, 8, NULL, 0, NULL, 0, &sum, &d),
                     ISLETS_BAD_ARGUMENT);
        CHECK(memcmp(pts, SQUARE_XY, sizeof SQUARE_XY) == 0); /* nothing was zeroed */
    }
    /* A byte size that overflows the address space. */
    bad = square_input();
    bad.n_ring_indices = SIZE_MAX / 2;
    CHECK_STATUS(into(&bad, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_BAD_ARGUMENT);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, SIZE_MAX / 4, NULL, 0,
                      NULL, 0, NULL, 0, &sum, &d),
                 ISLETS_BAD_ARGUMENT);

    /* Invalid option values. */
    opt.domain = 3;
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_INVALID_OPTION);
    CHECK(strcmp(d.argument, "options->domain") == 0);
    opt.domain = ISLETS_DOMAIN_NESTING;
    opt.keep_islets = 2;
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_INVALID_OPTION);
    CHECK(strcmp(d.argument, "options->keep_islets") == 0);
    CHECK(memcmp(&sum, &untouched, sizeof sum) == 0);

    /* Too many points: the count is checked before any pointer is used. */
    bad = points_input(SQUARE_XY, (size_t)ISLETS_MAX_POINTS + 1);
    CHECK_STATUS(into(&bad, NULL, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_TOO_MANY_POINTS);
    CHECK(d.needed == ISLETS_MAX_POINTS && d.got == (size_t)ISLETS_MAX_POINTS + 1);
}

static void test_handle_path(void) {
    islets_input in = square_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_mesh *mesh = NULL;
    islets_summary sum;
    islets_error_detail d;
    uint32_t fw[64 * 3];
    size_t ws_bytes = 0, n, i;
    const uint32_t *tris;
    union {
        void *p[2];
        char c[2 * sizeof(void *)];
    } mis;
    islets_summary_init(&sum);

    fill_detail(&d);
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    CHECK(mesh != NULL && detail_untouched(&d));
    n = islets_mesh_triangle_count(mesh);
    CHECK(n == 8);
    tris = islets_mesh_triangles(mesh);
    /* Delete mode: region ids and depths only with options.regions (ABI 3). */
    CHECK(tris != NULL && islets_mesh_regions(mesh) == NULL && islets_mesh_depths(mesh) == NULL);
    {
        islets_options with = opt;
        islets_mesh *r = NULL;
        with.regions = 1;
        CHECK_STATUS(islets_triangulate(&in, &with, &r, &d), ISLETS_OK);
        CHECK(islets_mesh_triangle_count(r) == n && islets_mesh_triangles(r) != NULL);
        CHECK(islets_mesh_regions(r) != NULL && islets_mesh_depths(r) != NULL);
        for (i = 0; i < n && islets_mesh_regions(r) && islets_mesh_depths(r); i++) {
            CHECK(islets_mesh_regions(r)[i] == 0 && islets_mesh_depths(r)[i] == 0);
        }
        islets_mesh_free(r);
        with.regions = 2;
        expect_failure(&in, &with, ISLETS_INVALID_OPTION, __LINE__);
    }
    CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
    CHECK(sum.triangles == n && sum.removed == 2 && sum.rings == 2 && sum.threads == 1);
    CHECK(sum.struct_size == sizeof sum); /* the caller's, never written */
    CHECK_STATUS(islets_mesh_summary(mesh, NULL), ISLETS_NULL_ARGUMENT);
    CHECK_STATUS(islets_mesh_summary(mesh, (islets_summary *)(void *)(mis.c + 1)),
                 ISLETS_MISALIGNED);
    CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])tris, n, &d), ISLETS_OK);

    /* The same triangles as the firmware path. */
    CHECK_STATUS(islets_workspace_bound(8, 8, &ws_bytes, NULL), ISLETS_OK);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, NULL),
                 ISLETS_OK);
    CHECK(sum.triangles == n);
    if (sum.triangles == n) {
        memcpy(fw, g_tris, n * 3 * sizeof(uint32_t));
        {
            uint32_t *h = (uint32_t *)malloc(n * 3 * sizeof(uint32_t));
            CHECK(h != NULL);
            if (h) {
                memcpy(h, tris, n * 3 * sizeof(uint32_t));
                canonical(h, n);
                canonical(fw, n);
                CHECK(memcmp(h, fw, n * 3 * sizeof(uint32_t)) == 0);
                free(h);
            }
        }
    }
    islets_mesh_free(mesh);

    /* NULL handles and out-params. */
    islets_mesh_free(NULL);
    CHECK(islets_mesh_triangle_count(NULL) == 0);
    CHECK(islets_mesh_triangles(NULL) == NULL);
    CHECK(islets_mesh_regions(NULL) == NULL);
    CHECK(islets_mesh_depths(NULL) == NULL);
    CHECK_STATUS(islets_mesh_summary(NULL, &sum), ISLETS_NULL_ARGUMENT);
    CHECK_STATUS(islets_triangulate(&in, &opt, NULL, &d), ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "out_mesh") == 0);
    CHECK_STATUS(islets_triangulate(NULL, &opt, &mesh, &d), ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "input") == 0);
    CHECK_STATUS(islets_triangulate(&in, &opt, (islets_mesh **)(void *)(mis.c + 1), NULL),
                 ISLETS_MISALIGNED);
    CHECK_STATUS(islets_triangulate(NULL, NULL, NULL, NULL), ISLETS_NULL_ARGUMENT);
    opt.domain = 7;
    expect_failure(&in, &opt, ISLETS_INVALID_OPTION, __LINE__);
    opt.domain = 0;
    opt.keep_islets = 0xFFFFFFFFu;
    expect_failure(&in, &opt, ISLETS_INVALID_OPTION, __LINE__);

    /* Keep mode: regions and depths through the accessors. */
    opt.keep_islets = 1;
    mesh = NULL;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    n = islets_mesh_triangle_count(mesh);
    CHECK(n == 10);
    {
        const uint32_t *r = islets_mesh_regions(mesh), *dp = islets_mesh_depths(mesh);
        size_t lake = 0;
        for (i = 0; r && dp && i < n; i++) {
            lake += r[i] == 2;
            CHECK(dp[i] == (r[i] == 2 ? 1u : 0u));
        }
        CHECK(lake == 2);
    }
    islets_mesh_free(mesh);
}

/* An island inside a lake inside land, and the other two domains. */
static void test_nesting_and_domains(void) {
    static const double xy[] = {0, 0, 10, 0, 10, 10, 0, 10,   /* land */
                                2, 2, 8,  2, 8,  8,  2, 8,    /* lake */
                                4, 4, 6,  4, 6,  6,  4, 6};   /* island */
    static const uint32_t idx[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
    static const uint32_t starts[] = {0, 4, 8, 12};
    static const double seed[] = {3, 5};
    islets_input in = points_input(xy, 12);
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 1);
    islets_mesh *mesh = NULL;
    size_t n, i, by_depth[3] = {0, 0, 0};
    in.ring_indices = idx;
    in.n_ring_indices = 12;
    in.ring_starts = starts;
    in.n_ring_starts = 4;

    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    n = islets_mesh_triangle_count(mesh);
    CHECK(n == 2 * 12 - 2 - 4); /* every hull triangle is kept */
    for (i = 0; i < n; i++) {
        uint32_t dp = islets_mesh_depths(mesh)[i], r = islets_mesh_regions(mesh)[i];
        CHECK(dp <= 2);
        if (dp <= 2) {
            by_depth[dp]++;
        }
        CHECK(r == (dp == 1 ? 2u : 0u));
    }
    CHECK(by_depth[0] == 8 && by_depth[1] == 8 && by_depth[2] == 2);
    islets_mesh_free(mesh);

    opt.keep_islets = 0;
    opt.regions = 1; /* depths in delete mode too */
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    CHECK(islets_mesh_triangle_count(mesh) == 10);
    CHECK(islets_mesh_depths(mesh) != NULL);
    for (i = 0; islets_mesh_depths(mesh) && i < islets_mesh_triangle_count(mesh); i++) {
        CHECK(islets_mesh_depths(mesh)[i] == 0 || islets_mesh_depths(mesh)[i] == 2);
    }
    islets_mesh_free(mesh);

    opt.regions = 0;
    /* Convex hull domain: the outer square becomes an islet (removed), its inside too. */
    opt.domain = ISLETS_DOMAIN_CONVEX_HULL;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    CHECK(islets_mesh_triangle_count(mesh) == 8); /* the lake ring is land at depth 2 */
    islets_mesh_free(mesh);

    /* Hole seeds: a seed in the lake removes the lake only. */
    opt.domain = ISLETS_DOMAIN_HOLE_SEEDS;
    in.hole_seeds_xy = seed;
    in.n_hole_seeds = 1;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    CHECK(islets_mesh_triangle_count(mesh) == 10);
    CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])islets_mesh_triangles(mesh),
                                 islets_mesh_triangle_count(mesh), NULL),
                 ISLETS_OK);
    islets_mesh_free(mesh);
}

static void test_input_errors(void) {
    static const double two[] = {0, 0, 1, 1};
    static const double line[] = {0, 0, 1, 1, 2, 2, 3, 3};
    static const double sq[] = {0, 0, 2, 2, 0, 2, 2, 0};
    double pts[8];
    islets_input in;
    islets_error_detail d;
    islets_options seeds = options(ISLETS_DOMAIN_HOLE_SEEDS, 0);
    /* The constraint errors below are what ISLETS_CROSSINGS_REFUSE reports. */
    islets_options refuse = refusing();

    in = points_input(two, 2);
    d = expect_failure(&in, NULL, ISLETS_TOO_FEW_POINTS, __LINE__);
    CHECK(d.needed == 3 && d.got == 2);
    in = points_input(NULL, 0);
    expect_failure(&in, NULL, ISLETS_TOO_FEW_POINTS, __LINE__);
    in = points_input(line, 4);
    expect_failure(&in, NULL, ISLETS_ALL_COLLINEAR, __LINE__);

    memcpy(pts, sq, sizeof pts);
    pts[5] = NAN;
    in = points_input(pts, 4);
    d = expect_failure(&in, NULL, ISLETS_NON_FINITE_COORDINATE, __LINE__);
    CHECK(d.point == 2);
    pts[5] = -INFINITY;
    d = expect_failure(&in, NULL, ISLETS_NON_FINITE_COORDINATE, __LINE__);
    CHECK(d.point == 2);
    pts[5] = 2;
    pts[6] = 1e300;
    d = expect_failure(&in, NULL, ISLETS_COORDINATE_OUT_OF_RANGE, __LINE__);
    CHECK(d.point == 3 && d.value == 1e300);
    pts[6] = 1e-300;
    d = expect_failure(&in, NULL, ISLETS_COORDINATE_OUT_OF_RANGE, __LINE__);
    CHECK(d.point == 3);
    pts[6] = 2;

    {
        double seed[4] = {1, 1, NAN, 0};
        in = points_input(sq, 4);
        in.hole_seeds_xy = seed;
        in.n_hole_seeds = 2;
        d = expect_failure(&in, &seeds, ISLETS_BAD_HOLE_SEED, __LINE__);
        CHECK(d.seed == 1);
    }
    {
        static const uint32_t idx[] = {0, 3, 1, 2};
        static const uint32_t bad_starts[] = {0, 5};
        static const uint32_t bad_first[] = {1, 4};
        static const uint32_t oob[] = {0, 3, 9};
        static const uint32_t oob_starts[] = {0, 3};
        static const uint32_t two_idx[] = {0, 3};
        static const uint32_t two_starts[] = {0, 2};
        static const uint32_t rep_idx[] = {1, 1};
        in = points_input(sq, 4);
        in.ring_indices = idx;
        in.n_ring_indices = 4;
        in.ring_starts = bad_starts;
        in.n_ring_starts = 2;
        d = expect_failure(&in, NULL, ISLETS_BAD_POLYLINE_STARTS, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_RING && d.position == 1);
        CHECK_STATUS(islets_validate(&in, NULL, NULL, 0, &d), ISLETS_BAD_POLYLINE_STARTS);
        in.ring_starts = bad_first;
        d = expect_failure(&in, NULL, ISLETS_BAD_POLYLINE_STARTS, __LINE__);
        CHECK(d.position == 0);
        in.ring_starts = NULL;
        in.n_ring_starts = 0; /* indices without starts */
        expect_failure(&in, NULL, ISLETS_BAD_POLYLINE_STARTS, __LINE__);
        in = points_input(sq, 4);
        in.breakline_indices = idx;
        in.n_breakline_indices = 4;
        in.breakline_starts = bad_starts;
        in.n_breakline_starts = 2;
        d = expect_failure(&in, NULL, ISLETS_BAD_POLYLINE_STARTS, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_BREAKLINE && d.position == 1);

        in = points_input(sq, 4);
        in.ring_indices = oob;
        in.n_ring_indices = 3;
        in.ring_starts = oob_starts;
        in.n_ring_starts = 2;
        d = expect_failure(&in, NULL, ISLETS_POINT_INDEX_OUT_OF_RANGE, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_RING && d.first.index == 0);
        CHECK(d.position == 2 && d.point == 9);
        CHECK_STATUS(islets_validate(&in, NULL, NULL, 0, &d), ISLETS_POINT_INDEX_OUT_OF_RANGE);
        CHECK(d.point == 9);
        in.breakline_indices = in.ring_indices;
        in.n_breakline_indices = 3;
        in.breakline_starts = oob_starts;
        in.n_breakline_starts = 2;
        in.ring_indices = NULL;
        in.n_ring_indices = 0;
        in.ring_starts = NULL;
        in.n_ring_starts = 0;
        d = expect_failure(&in, NULL, ISLETS_POINT_INDEX_OUT_OF_RANGE, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_BREAKLINE);

        in = points_input(sq, 4);
        in.ring_indices = two_idx;
        in.n_ring_indices = 2;
        in.ring_starts = two_starts;
        in.n_ring_starts = 2;
        d = expect_failure(&in, NULL, ISLETS_RING_TOO_SHORT, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_RING && d.first.index == 0 && d.got == 2);

        in = points_input(sq, 4);
        in.breakline_indices = rep_idx;
        in.n_breakline_indices = 2;
        in.breakline_starts = two_starts;
        in.n_breakline_starts = 2;
        d = expect_failure(&in, NULL, ISLETS_BREAKLINE_TOO_SHORT, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_BREAKLINE && d.first.index == 0);
    }
    {
        /* A ring of three collinear points: its closing edge 2 runs back over edges 0
         * and 1, which the core names as an overlap of ring 0 with itself (before it
         * would call the ring flat: ISLETS_RING_DEGENERATE, which valid-looking input
         * can no longer reach). */
        static const double xy[] = {0, 0, 1, 0, 2, 0, 0, 5};
        static const uint32_t idx[] = {0, 1, 2};
        static const uint32_t starts[] = {0, 3};
        in = points_input(xy, 4);
        in.ring_indices = idx;
        in.n_ring_indices = 3;
        in.ring_starts = starts;
        in.n_ring_starts = 2;
        d = expect_failure(&in, &refuse, ISLETS_CONSTRAINTS_OVERLAP, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_RING && d.first.index == 0);
        CHECK(d.second.kind == ISLETS_POLYLINE_RING && d.second.index == 0);
        CHECK(d.first.edge != d.second.edge && d.first.edge <= 2 && d.second.edge <= 2);
    }
    {
        /* A bow tie through its centre point 4 twice. */
        static const double xy[] = {0, 0, 2, 0, 2, 2, 0, 2, 1, 1};
        static const uint32_t idx[] = {0, 1, 4, 2, 3, 4};
        static const uint32_t starts[] = {0, 6};
        in = points_input(xy, 5);
        in.ring_indices = idx;
        in.n_ring_indices = 6;
        in.ring_starts = starts;
        in.n_ring_starts = 2;
        d = expect_failure(&in, &refuse, ISLETS_RING_SELF_TOUCHING, __LINE__);
        CHECK(d.first.index == 0 && d.point == 4);
    }
    {
        /* Two breaklines crossing, then one given twice. */
        static const uint32_t idx[] = {0, 1, 2, 3};
        static const uint32_t twice[] = {0, 1, 1, 0};
        static const uint32_t starts[] = {0, 2, 4};
        in = points_input(sq, 4);
        in.breakline_indices = idx;
        in.n_breakline_indices = 4;
        in.breakline_starts = starts;
        in.n_breakline_starts = 3;
        d = expect_failure(&in, &refuse, ISLETS_CONSTRAINTS_CROSS, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_BREAKLINE && d.second.kind == ISLETS_POLYLINE_BREAKLINE);
        CHECK(d.first.index + d.second.index == 1 && d.first.edge == 0 && d.second.edge == 0);
        in.breakline_indices = twice;
        d = expect_failure(&in, &refuse, ISLETS_CONSTRAINTS_OVERLAP, __LINE__);
        CHECK(d.first.index + d.second.index == 1);
    }
    {
        /* Two rings sharing points 0 and 2 and crossing at both. */
        static const double xy[] = {0, 0, 2, -1, 4, 0, 2, 1, 5, 0, 5, 4, -1, 4, -1, 0};
        static const uint32_t idx[] = {0, 1, 2, 3, 0, 2, 4, 5, 6, 7};
        static const uint32_t starts[] = {0, 4, 10};
        in = points_input(xy, 8);
        in.ring_indices = idx;
        in.n_ring_indices = 10;
        in.ring_starts = starts;
        in.n_ring_starts = 3;
        d = expect_failure(&in, &refuse, ISLETS_RINGS_CROSS, __LINE__);
        CHECK(d.first.kind == ISLETS_POLYLINE_RING && d.second.kind == ISLETS_POLYLINE_RING);
        CHECK(d.first.index + d.second.index == 1 && (d.point == 0 || d.point == 2));
    }
    /* Too many points through the handle API: rejected before the pointer is read. */
    in = points_input(sq, (size_t)ISLETS_MAX_POINTS + 1);
    d = expect_failure(&in, NULL, ISLETS_TOO_MANY_POINTS, __LINE__);
    CHECK(d.got == (size_t)ISLETS_MAX_POINTS + 1);
}

static void test_validate(void) {
    islets_input in = square_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_error_detail d;
    islets_mesh *mesh = NULL;
    uint32_t t[16][3];
    size_t n, i;

    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    n = islets_mesh_triangle_count(mesh);
    CHECK(n == 8);
    if (n != 8) {
        islets_mesh_free(mesh);
        return;
    }
    memcpy(t, islets_mesh_triangles(mesh), n * sizeof t[0]);
    islets_mesh_free(mesh);

    fill_detail(&d);
    CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])t, n, &d), ISLETS_OK);
    CHECK(detail_untouched(&d));
    CHECK_STATUS(islets_validate(&in, NULL, (const uint32_t(*)[3])t, n, NULL), ISLETS_OK);
    CHECK_STATUS(islets_validate(NULL, &opt, (const uint32_t(*)[3])t, n, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK_STATUS(islets_validate(&in, &opt, NULL, n, &d), ISLETS_NULL_ARGUMENT);
    CHECK(strcmp(d.argument, "triangles") == 0);
    CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])(const void *)((const char *)t + 1), n, &d),
                 ISLETS_MISALIGNED);
    opt.domain = 9;
    CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])t, n, &d), ISLETS_INVALID_OPTION);
    opt.domain = 0;

    /* Each broken invariant. */
    {
        uint32_t b[16][3];
        memcpy(b, t, sizeof t);
        b[3][1] = 99;
        CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])b, n, &d),
                     ISLETS_INVALID_VERTEX);
        CHECK(d.triangle == 3);

        memcpy(b, t, sizeof t);
        i = b[5][1];
        b[5][1] = b[5][2];
        b[5][2] = (uint32_t)i;
        CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])b, n, &d),
                     ISLETS_INVALID_ORIENTATION);
        CHECK(d.triangle == 5);

        memcpy(b, t, sizeof t);
        memcpy(b[n], b[0], sizeof b[0]);
        CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])b, n + 1, &d),
                     ISLETS_INVALID_EDGE_USED_TWICE);
        CHECK(d.from != ISLETS_NO_INDEX && d.to != ISLETS_NO_INDEX);

        /* Without its last triangle, the mesh has a hole: a stray boundary or a missing
         * ring edge, depending on which triangle is last. Remove one with a ring edge
         * on the outer square: drop a triangle made only of outer vertices, or the
         * first triangle with an edge strictly inside. */
        CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])t, 0, &d),
                     ISLETS_INVALID_MISSING_RING_EDGE);
        CHECK(d.first.kind == ISLETS_POLYLINE_RING && d.first.edge != ISLETS_NO_INDEX);
    }
    {
        /* Not Delaunay: a flat kite must use its short diagonal 1-3, not 0-2. */
        static const double xy[] = {0, 0, 10, -1, 20, 0, 10, 1};
        static const uint32_t bad[2][3] = {{0, 1, 2}, {0, 2, 3}};
        static const uint32_t good[2][3] = {{0, 1, 3}, {1, 2, 3}};
        islets_input k = points_input(xy, 4);
        CHECK_STATUS(islets_validate(&k, NULL, bad, 2, &d), ISLETS_INVALID_NOT_DELAUNAY);
        CHECK((d.from == 0 && d.to == 2) || (d.from == 2 && d.to == 0));
        CHECK_STATUS(islets_validate(&k, NULL, good, 2, &d), ISLETS_OK);
        /* Only one triangle: its edge 1-3 is a boundary on neither ring nor hull. */
        CHECK_STATUS(islets_validate(&k, NULL, good, 1, &d), ISLETS_INVALID_STRAY_BOUNDARY);
        CHECK((d.from == 1 && d.to == 3) || (d.from == 3 && d.to == 1));
    }
    {
        /* A breakline 0-2 through the kite's triangles when the mesh uses 1-3. */
        static const double xy[] = {0, 0, 10, -5, 20, 0, 10, 5};
        static const uint32_t mesh13[2][3] = {{0, 1, 3}, {1, 2, 3}};
        static const uint32_t bl[] = {0, 2};
        static const uint32_t bl_starts[] = {0, 2};
        islets_input k = points_input(xy, 4);
        k.breakline_indices = bl;
        k.n_breakline_indices = 2;
        k.breakline_starts = bl_starts;
        k.n_breakline_starts = 2;
        CHECK_STATUS(islets_validate(&k, NULL, mesh13, 2, &d), ISLETS_INVALID_MISSING_BREAKLINE);
        CHECK(d.first.kind == ISLETS_POLYLINE_BREAKLINE && d.first.index == 0 && d.first.edge == 0);
    }
    {
        /* Convex hull domain in keep mode: dropping the lake is not covering the hull. */
        islets_options keep = options(ISLETS_DOMAIN_CONVEX_HULL, 1);
        static const uint32_t lake_ring_idx[] = {4, 5, 6, 7};
        static const uint32_t lake_starts[] = {0, 4};
        islets_input lake = square_input();
        lake.ring_indices = lake_ring_idx;
        lake.n_ring_indices = 4;
        lake.ring_starts = lake_starts;
        lake.n_ring_starts = 2;
        CHECK_STATUS(islets_validate(&lake, &keep, (const uint32_t(*)[3])t, n, &d),
                     ISLETS_INVALID_HULL_NOT_COVERED);
        CHECK(d.needed == 10 && d.got == 8);
    }
}

static void test_workspace_size_for(void) {
    islets_input in = square_input(), bad;
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    size_t plain = 0, bytes = 0, room = 0, refused = 0;
    union {
        size_t s[3];
        char c[3 * sizeof(size_t)];
    } buf;

    CHECK_STATUS(islets_workspace_bound(8, 8, &plain, NULL), ISLETS_OK);
    /* NULL options and zeroed options are the defaults: the same as the plain size. */
    CHECK_STATUS(islets_workspace_size(&in, NULL, &bytes, NULL), ISLETS_OK);
    CHECK(bytes == plain);
    CHECK_STATUS(islets_workspace_size(&in, &opt, &bytes, NULL), ISLETS_OK);
    CHECK(bytes == plain);
    /* Room for added points takes more; refusing crossings needs no more. */
    opt.steiner_capacity = 4;
    CHECK_STATUS(islets_workspace_size(&in, &opt, &room, NULL), ISLETS_OK);
    CHECK(room > plain && room % 4 == 0);
    opt.crossings = ISLETS_CROSSINGS_REFUSE;
    CHECK_STATUS(islets_workspace_size(&in, &opt, &refused, NULL), ISLETS_OK);
    CHECK(refused <= plain);
    opt = options(ISLETS_DOMAIN_NESTING, 0);

    /* Failures leave *out_bytes alone. */
    bytes = 777;
    CHECK_STATUS(islets_workspace_size(NULL, &opt, &bytes, NULL), ISLETS_NULL_ARGUMENT);
    CHECK_STATUS(islets_workspace_size(&in, &opt, NULL, NULL), ISLETS_NULL_ARGUMENT);
    CHECK_STATUS(islets_workspace_size(&in, &opt, (size_t *)(void *)(buf.c + 1), NULL),
                 ISLETS_MISALIGNED);
    opt.fill = 5;
    CHECK_STATUS(islets_workspace_size(&in, &opt, &bytes, NULL), ISLETS_INVALID_OPTION);
    opt = options(ISLETS_DOMAIN_NESTING, 0);
    bad = square_input();
    bad.ring_indices = NULL;
    CHECK_STATUS(islets_workspace_size(&bad, &opt, &bytes, NULL), ISLETS_NULL_ARGUMENT);
    bad = points_input(SQUARE_XY, (size_t)ISLETS_MAX_POINTS + 1);
    CHECK_STATUS(islets_workspace_size(&bad, NULL, &bytes, NULL), ISLETS_TOO_MANY_POINTS);
    CHECK(bytes == 777);
    /* The most room the point limit leaves is still a size (nothing is allocated). */
    opt.steiner_capacity = (size_t)ISLETS_MAX_POINTS - 8;
    CHECK_STATUS(islets_workspace_size(&in, &opt, &bytes, NULL), ISLETS_OK);
    CHECK(bytes > (size_t)ISLETS_MAX_POINTS * 60);
}

/* Each new option field is checked and named, on every entry point that takes options. */
static void test_options(void) {
    static const char *fields[] = {"options->fill", "options->fill", "options->crossings",
                                   "options->crossings", "options->steiner_capacity",
                                   "options->steiner_capacity", "options->placement",
                                   "options->placement", "options->regions",
                                   "options->search_stack", "options->search_stack"};
    islets_input in = square_input();
    islets_summary sum, untouched;
    islets_error_detail d;
    size_t ws_bytes = 0, bytes = 777;
    int k;
    islets_summary_init(&sum);

    CHECK_STATUS(islets_workspace_bound(8, 8, &ws_bytes, NULL), ISLETS_OK);
    memset(&untouched, 0x5A, sizeof untouched);
    untouched.struct_size = sizeof untouched;
    for (k = 0; k < 11; k++) {
        islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
        switch (k) {
        case 0: opt.fill = 2; break;
        case 1: opt.fill = UINT32_MAX; break;
        case 2: opt.crossings = 2; break;
        case 3: opt.crossings = UINT32_MAX; break;
        case 4: opt.steiner_capacity = (size_t)ISLETS_MAX_POINTS - 7; break; /* 8 points */
        case 5: opt.steiner_capacity = SIZE_MAX; break;
        case 6: opt.placement = 3; break;
        case 7: opt.placement = UINT32_MAX; break;
        case 8: opt.regions = 2; break;
        case 9: opt.search_stack = ISLETS_DEFAULT_STACK + 1; break;
        default: opt.search_stack = UINT32_MAX; break;
        }
        d = expect_failure(&in, &opt, ISLETS_INVALID_OPTION, __LINE__);
        CHECK(d.argument != NULL && strcmp(d.argument, fields[k]) == 0);
        CHECK(strncmp(d.message, fields[k], strlen(fields[k])) == 0);
        sum = untouched;
        CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL,
                          0, NULL, 0, &sum, &d),
                     ISLETS_INVALID_OPTION);
        CHECK(d.argument != NULL && strcmp(d.argument, fields[k]) == 0);
        CHECK(memcmp(&sum, &untouched, sizeof sum) == 0);
        CHECK_STATUS(islets_validate(&in, &opt, NULL, 0, &d), ISLETS_INVALID_OPTION);
        CHECK(d.argument != NULL && strcmp(d.argument, fields[k]) == 0);
        CHECK_STATUS(islets_workspace_size(&in, &opt, &bytes, NULL), ISLETS_INVALID_OPTION);
        CHECK(bytes == 777);
    }
    {
        /* Valid values of every field are accepted on a square without crossings. */
        islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
        opt.crossings = ISLETS_CROSSINGS_REFUSE;
        opt.steiner_capacity = 3; /* ignored when crossings are refused */
        CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL,
                          0, NULL, 0, &sum, &d),
                     ISLETS_OK);
        CHECK(sum.triangles == 8 && sum.steiner == 0 && sum.crossings == 0);
        CHECK(sum.overlaps == 0 && sum.z_conflicts == 0);
        /* The fields new in ABI 3, each at a value other than its default. */
        opt.placement = ISLETS_PLACEMENT_PETAL;
        opt.threads = 2;
        opt.regions = 1;
        opt.search_stack = 1;
        opt.crossing_capacity = 1;
        CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, g_regions, 64, NULL, 0, NULL, 0,
                          &sum, &d),
                     ISLETS_OK);
        CHECK(sum.triangles == 8 && sum.threads == 1); /* one strip: one thread */
        opt.search_stack = ISLETS_DEFAULT_STACK;
        CHECK_STATUS(islets_validate(&in, &opt, (const uint32_t(*)[3])g_tris, sum.triangles, &d),
                     ISLETS_OK);
        opt.fill = ISLETS_FILL_WINDING;
        opt.crossings = ISLETS_CROSSINGS_RESOLVE;
        opt.steiner_capacity = 0;
        CHECK_STATUS(islets_validate(&in, &opt, NULL, 0, &d), ISLETS_INVALID_MISSING_RING_EDGE);
    }
}

/* The winding rule: the lake ring, given counter-clockwise like the land ring, adds to
 * it (winding number 2: land, at depth 1); given clockwise it cancels it (a lake). */
static void test_winding_fill(void) {
    static const uint32_t cw_lake[] = {0, 1, 2, 3, 7, 6, 5, 4};
    islets_input in = square_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_mesh *mesh = NULL;
    size_t i, n;

    opt.fill = ISLETS_FILL_WINDING;
    opt.regions = 1; /* depths in delete mode too */
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    n = islets_mesh_triangle_count(mesh);
    CHECK(n == 10);
    CHECK(islets_mesh_depths(mesh) != NULL && islets_mesh_regions(mesh) != NULL);
    for (i = 0; i < n && islets_mesh_depths(mesh) != NULL; i++) {
        const uint32_t *t = islets_mesh_triangles(mesh) + 3 * i;
        int in_lake = t[0] >= 4 && t[1] >= 4 && t[2] >= 4;
        CHECK(islets_mesh_regions(mesh)[i] == 0);
        CHECK(islets_mesh_depths(mesh)[i] == (in_lake ? 1u : 0u));
    }
    islets_mesh_free(mesh);

    in.ring_indices = cw_lake;
    mesh = NULL;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    CHECK(islets_mesh_triangle_count(mesh) == 8);
    islets_mesh_free(mesh);
    /* Even-odd does not look at the orientation. */
    opt.fill = ISLETS_FILL_EVEN_ODD;
    mesh = NULL;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, NULL), ISLETS_OK);
    CHECK(islets_mesh_triangle_count(mesh) == 8);
    islets_mesh_free(mesh);
}

/* input->z: checked like every array; without crossings it changes nothing. */
static void test_z(void) {
    static const double z[8] = {10, 10, 10, 10, 0, 0, 0, 0};
    islets_input in = square_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_mesh *mesh = NULL;
    islets_summary sum;
    islets_error_detail d;
    size_t ws_bytes = 0;
    union {
        double d[9];
        char c[9 * sizeof(double)];
    } mis;
    islets_summary_init(&sum);

    in.z = z;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    CHECK(islets_mesh_triangle_count(mesh) == 8 && islets_mesh_steiner_count(mesh) == 0);
    CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
    CHECK(sum.z_conflicts == 0 && sum.steiner == 0);
    islets_mesh_free(mesh);

    CHECK_STATUS(islets_workspace_size(&in, &opt, &ws_bytes, NULL), ISLETS_OK);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_OK);
    CHECK(sum.triangles == 8);

    /* Misaligned, and overlapped by an output. */
    memcpy(mis.c + 1, z, sizeof z);
    in.z = (const double *)(void *)(mis.c + 1);
    d = expect_failure(&in, &opt, ISLETS_MISALIGNED, __LINE__);
    CHECK(d.argument != NULL && strcmp(d.argument, "input->z") == 0);
    {
        double zz[8];
        memcpy(zz, z, sizeof z);
        in.z = zz;
        CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64,
                          (uint32_t *)(void *)zz, 8, NULL, 0, NULL, 0, &sum,
                          &d),
                     ISLETS_BAD_ARGUMENT);
        CHECK(strstr(d.message, "input->z") != NULL);
        CHECK(memcmp(zz, z, sizeof z) == 0); /* nothing was zeroed */
    }
    /* Without points, z is not read. */
    in = points_input(NULL, 0);
    in.z = (const double *)(void *)(mis.c + 1);
    expect_failure(&in, NULL, ISLETS_TOO_FEW_POINTS, __LINE__);
}

static void test_steiner_accessors(void) {
    islets_input in = square_input();
    islets_mesh *mesh = NULL;

    CHECK(islets_mesh_steiner_count(NULL) == 0);
    CHECK(islets_mesh_steiner(NULL) == NULL);
    CHECK_STATUS(islets_triangulate(&in, NULL, &mesh, NULL), ISLETS_OK);
    CHECK(islets_mesh_steiner_count(mesh) == 0);
    CHECK(islets_mesh_steiner(mesh) == NULL);
    islets_mesh_free(mesh);
    CHECK(sizeof(islets_steiner) == 32);
}

/* Checks the mesh of CROSS_XY: 4 triangles around the added vertex 4 at (1, 1). */
static void check_cross_triangles(const uint32_t *t, size_t n) {
    size_t i;
    CHECK(n == 4);
    for (i = 0; i < n && n == 4; i++) {
        CHECK(t[3 * i] < 5 && t[3 * i + 1] < 5 && t[3 * i + 2] < 5);
        CHECK(t[3 * i] == 4 || t[3 * i + 1] == 4 || t[3 * i + 2] == 4);
    }
}

/* Crossing breaklines resolved through the handle API (the default). */
static void test_crossings_handle(void) {
    islets_input in = cross_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_mesh *mesh = NULL;
    islets_summary sum;
    islets_error_detail d;
    const islets_steiner *p;

    islets_summary_init(&sum);
    CHECK_STATUS(islets_triangulate(&in, NULL, &mesh, &d), ISLETS_OK);
    CHECK(islets_mesh_steiner_count(mesh) == 1);
    p = islets_mesh_steiner(mesh);
    CHECK(p != NULL);
    if (p != NULL) {
        CHECK(p->x == 1 && p->y == 1 && isnan(p->z));
        CHECK(p->segment0 == 0 && p->segment1 == 2);
    }
    check_cross_triangles(islets_mesh_triangles(mesh), islets_mesh_triangle_count(mesh));
    CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
    CHECK(sum.points == 4 && sum.steiner == 1 && sum.crossings == 1 && sum.z_conflicts == 0);
    islets_mesh_free(mesh);

    /* With heights: breakline 0 (embedded first) gives z = 1; breakline 1 would give 5. */
    in.z = CROSS_Z;
    mesh = NULL;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    p = islets_mesh_steiner(mesh);
    CHECK(p != NULL && p->z == 1);
    CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
    CHECK(sum.steiner == 1 && sum.z_conflicts == 1);
    islets_mesh_free(mesh);

    /* Refused: today's error, naming both breaklines. */
    opt.crossings = ISLETS_CROSSINGS_REFUSE;
    d = expect_failure(&in, &opt, ISLETS_CONSTRAINTS_CROSS, __LINE__);
    CHECK(d.first.kind == ISLETS_POLYLINE_BREAKLINE && d.second.kind == ISLETS_POLYLINE_BREAKLINE);
}

/* Crossing breaklines on the firmware path: the caller's steiner array, its capacity. */
static void test_crossings_firmware(void) {
    islets_input in = cross_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_summary sum;
    islets_error_detail d;
    islets_steiner pts[3];
    size_t ws_bytes = 0, ws0 = 0, cap = 0;
    union {
        islets_steiner s[2];
        char c[2 * sizeof(islets_steiner)];
    } mis;
    islets_summary_init(&sum);

    opt.steiner_capacity = 1;
    CHECK_STATUS(islets_workspace_size(&in, &opt, &ws_bytes, NULL), ISLETS_OK);
    CHECK(ws_bytes <= sizeof g_ws);
    CHECK_STATUS(islets_max_triangles(4 + opt.steiner_capacity, &cap), ISLETS_OK);
    CHECK(cap == 5);

    /* Argument checks of the steiner array (no crossing needs resolving for these). */
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, cap, NULL, 0, NULL, 0,
                      NULL, 1, &sum, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK(d.argument != NULL && strcmp(d.argument, "output->steiner") == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, cap, NULL, 0, NULL, 0,
                      (islets_steiner *)(void *)(mis.c + 4), 1, &sum, &d),
                 ISLETS_MISALIGNED);
    CHECK(d.argument != NULL && strcmp(d.argument, "output->steiner") == 0);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, cap, NULL, 0, NULL, 0,
                      (islets_steiner *)(void *)g_ws, 1, &sum, &d),
                 ISLETS_BAD_ARGUMENT);
    CHECK(strstr(d.message, "overlaps") != NULL);
    /* Shorter than the capacity. */
    opt.steiner_capacity = 3;
    CHECK_STATUS(islets_workspace_size(&in, &opt, &ws_bytes, NULL), ISLETS_OK);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      pts, 2, &sum, &d),
                 ISLETS_OUTPUT_TOO_SMALL);
    CHECK(d.needed == 3 && d.got == 2 && strstr(d.message, "steiner") != NULL);
    /* Refused crossings ignore the capacity and report the crossing. */
    opt.crossings = ISLETS_CROSSINGS_REFUSE;
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, 64, NULL, 0, NULL, 0,
                      NULL, 0, &sum, &d),
                 ISLETS_CONSTRAINTS_CROSS);

    /* Resolved: one added point, written into the caller's array. */
    opt = options(ISLETS_DOMAIN_NESTING, 0);
    opt.steiner_capacity = 1;
    in.z = CROSS_Z;
    CHECK_STATUS(islets_workspace_size(&in, &opt, &ws_bytes, NULL), ISLETS_OK);
    memset(pts, 0xAB, sizeof pts);
    islets_summary_init(&sum);
    CHECK_STATUS(into(&in, &opt, g_ws, ws_bytes, g_tris, cap, g_regions, cap,
                      NULL, 0, pts, 1, &sum, &d),
                 ISLETS_OK);
    CHECK(sum.steiner == 1 && sum.crossings == 1 && sum.z_conflicts == 1 && sum.points == 4);
    CHECK(pts[0].x == 1 && pts[0].y == 1 && pts[0].z == 1);
    CHECK(pts[0].segment0 == 0 && pts[0].segment1 == 2);
    check_cross_triangles(&g_tris[0][0], sum.triangles);

    /* No room: ISLETS_STEINER_CAPACITY with what was needed and what was given. */
    opt.steiner_capacity = 0;
    CHECK_STATUS(islets_workspace_size(&in, &opt, &ws0, NULL), ISLETS_OK);
    CHECK(ws0 < ws_bytes);
    fill_detail(&d);
    CHECK_STATUS(into(&in, &opt, g_ws, ws0, g_tris, cap, NULL, 0, NULL, 0, NULL,
                      0, &sum, &d),
                 ISLETS_STEINER_CAPACITY);
    CHECK(d.status == ISLETS_STEINER_CAPACITY && d.needed >= 1 && d.got == 0);
}

/* Quality refinement (#13): land with an 11.4-degree corner (two ring segments) and a
 * lake. Ring 0: (0,0) (10,0) (30,2) (10,4) (0,4), the sharp corner at (30,2); ring 1, the
 * lake: (2,1) (6,1) (6,3) (2,3). Points 9 to 12 are survey points around it, outside the
 * land (removed), so that no ring edge is a convex-hull edge; without them (the first 9
 * points) the land is its own convex hull. */
static const double Q_XY[] = {0,  0,  10, 0,  30, 2,  10, 4, 0,  4, 2, 1, 6,
                              1,  6,  3,  2,  3,  -5, -5, 35, -5, 35, 9, -5, 9};
static const double Q_Z[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 9};
static const uint32_t Q_RINGS[] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
static const uint32_t Q_STARTS[] = {0, 5, 9};

static islets_input quality_input(void) {
    islets_input in;
    islets_input_init(&in);
    in.points_xy = Q_XY;
    in.n_points = 13;
    in.ring_indices = Q_RINGS;
    in.n_ring_indices = 9;
    in.ring_starts = Q_STARTS;
    in.n_ring_starts = 3;
    return in;
}

/* Coordinates of vertex v: an input point, or added point v - n. */
static void vertex_xy(const islets_input *in, const islets_steiner *added, uint32_t v,
                      double out[2]) {
    if (v < in->n_points) {
        out[0] = in->points_xy[2 * v];
        out[1] = in->points_xy[2 * v + 1];
    } else {
        out[0] = added[v - in->n_points].x;
        out[1] = added[v - in->n_points].y;
    }
}

/* Does the segment u-v lie on an input ring segment (within rounding: added points on
 * a segment are rounded to doubles)? */
static int on_ring_segment(const islets_input *in, const double u[2], const double v[2]) {
    size_t r, k;
    for (r = 0; r + 1 < in->n_ring_starts; r++) {
        uint32_t s0 = in->ring_starts[r], s1 = in->ring_starts[r + 1];
        for (k = s0; k < s1; k++) {
            uint32_t ia = in->ring_indices[k], ib = in->ring_indices[k + 1 < s1 ? k + 1 : s0];
            double ax = in->points_xy[2 * ia], ay = in->points_xy[2 * ia + 1];
            double dx = in->points_xy[2 * ib] - ax, dy = in->points_xy[2 * ib + 1] - ay;
            double len2 = dx * dx + dy * dy;
            double cu = dx * (u[1] - ay) - dy * (u[0] - ax);
            double cv = dx * (v[1] - ay) - dy * (v[0] - ax);
            double tu = (dx * (u[0] - ax) + dy * (u[1] - ay)) / len2;
            double tv = (dx * (v[0] - ax) + dy * (v[1] - ay)) / len2;
            double tol = 1e-9 * len2;
            if (fabs(cu) <= tol && fabs(cv) <= tol && tu >= -1e-9 && tu <= 1 + 1e-9 &&
                tv >= -1e-9 && tv <= 1 + 1e-9) {
                return 1;
            }
        }
    }
    return 0;
}

/* The angle at a between b and c, in degrees. */
static double angle_at(const double a[2], const double b[2], const double c[2]) {
    double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
    return atan2(fabs(ux * vy - uy * vx), ux * vx + uy * vy) * 180.0 / 3.14159265358979323846;
}

/* Checks a refined mesh: every triangle has a smallest angle of at least `bound` (less
 * a rounding margin) unless the two edges at that angle lie on input segments (case (a)
 * of the input-angle exception), and is no larger than `max_area` (when not 0). Case (b)
 * (two points on the concentric shells of one corner) cannot be seen from outside, so the
 * other failing triangles are only counted: with the (a) ones, at most the summary's
 * `left_input_angle` plus `unexplained` (the count of those refinement could not fix,
 * e.g. `left_unsplit`). No added point is inside the lake (2,1)-(6,3); the smallest
 * angle matches the summary's. Returns the (a) triangles. */
static size_t check_refined(const islets_input *in, const uint32_t *tris, size_t n_tris,
                            const islets_steiner *added, size_t n_added,
                            const islets_summary *sum, double bound, double max_area,
                            size_t unexplained) {
    size_t i, limited = 0, bad = 0;
    double smallest = 180;
    for (i = 0; i < n_tris; i++) {
        double p[3][2], ang[3], area;
        int k, at = 0;
        for (k = 0; k < 3; k++) {
            vertex_xy(in, added, tris[3 * i + k], p[k]);
        }
        for (k = 0; k < 3; k++) {
            ang[k] = angle_at(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            if (ang[k] < ang[at]) {
                at = k;
            }
        }
        if (ang[at] < smallest) {
            smallest = ang[at];
        }
        area = 0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) -
                      (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
        CHECK(area > 0);
        if (ang[at] < bound - 1e-9 && on_ring_segment(in, p[at], p[(at + 1) % 3]) &&
            on_ring_segment(in, p[at], p[(at + 2) % 3])) {
            limited++;
        } else if (ang[at] < bound - 1e-9 || (max_area > 0 && area > max_area * (1 + 1e-12))) {
            bad++;
        }
    }
    CHECK(limited + bad <= sum->left_input_angle + unexplained);
    if (limited + bad > sum->left_input_angle + unexplained) {
        printf("FAIL: %zu triangles input-limited by their segments, %zu others fail; the "
               "summary counts %zu input angles, %zu unsplit, %zu over budget\n",
               limited, bad, sum->left_input_angle, sum->left_unsplit, sum->left_budget);
    }
    CHECK(fabs(smallest - sum->min_angle_deg) < 1e-6);
    for (i = 0; i < n_added; i++) {
        CHECK(!(added[i].x > 2 && added[i].x < 6 && added[i].y > 1 && added[i].y < 3));
    }
    return limited;
}

/* The firmware path's buffers for `room` added points: a workspace of
 * islets_workspace_size_for's size, islets_max_triangles' triangles and the steiner
 * array (one entry spare). */
typedef struct fw_buffers {
    void *ws;
    size_t ws_bytes;
    uint32_t (*tris)[3];
    size_t cap;
    islets_steiner *pts;
} fw_buffers;

/* Sizes and allocates `b`; 0 (a failed check) when a size call or an allocation fails. */
static int fw_alloc(const islets_input *in, const islets_options *opt, size_t room,
                    fw_buffers *b) {
    memset(b, 0, sizeof *b);
    CHECK_STATUS(islets_workspace_size(in, opt, &b->ws_bytes, NULL), ISLETS_OK);
    CHECK_STATUS(islets_max_triangles(in->n_points + room, &b->cap), ISLETS_OK);
    b->ws = malloc(b->ws_bytes);
    b->tris = malloc(b->cap * sizeof *b->tris);
    b->pts = malloc((room + 1) * sizeof *b->pts);
    CHECK(b->ws != NULL && b->tris != NULL && b->pts != NULL);
    return b->ws != NULL && b->tris != NULL && b->pts != NULL;
}

static void fw_free(fw_buffers *b) {
    free(b->ws);
    free(b->tris);
    free(b->pts);
}

static void test_quality(void) {
    islets_input in = quality_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_mesh *mesh = NULL;
    islets_summary sum;
    islets_error_detail d;
    size_t n_tris, n_added, i, limited;
    const islets_steiner *added;
    islets_summary_init(&sum);
    /* The off-center, the C default under libislets.so.2 that these expectations were
     * written for: with it, every triangle left below 30 degrees has both edges at its
     * small angle on segments (below). The default placement, the farthest point, is
     * test_placement's. */
    opt.placement = ISLETS_PLACEMENT_OFF_CENTER;

    /* Without refinement: no added point, and the summary's quality fields are 0. */
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
    CHECK(sum.steiner == 0 && sum.refined == 0 && sum.min_angle_deg == 0);
    CHECK(sum.left_input_angle == 0 && sum.left_budget == 0 && sum.left_unsplit == 0);
    islets_mesh_free(mesh);
    mesh = NULL;

    /* Triangle's -q: 30 degrees. */
    opt.min_angle = 30;
    in.z = Q_Z;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    if (mesh == NULL) {
        printf("FAIL: refinement: %s\n", d.message);
        return;
    }
    CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
    n_tris = islets_mesh_triangle_count(mesh);
    n_added = islets_mesh_steiner_count(mesh);
    added = islets_mesh_steiner(mesh);
    CHECK(sum.triangles == n_tris && sum.steiner == n_added);
    CHECK(sum.refined > 0 && sum.refined == n_added && sum.crossings == 0);
    CHECK(sum.left_budget == 0);
    CHECK(sum.left_unsplit == 0);
    limited =
        check_refined(&in, islets_mesh_triangles(mesh), n_tris, added, n_added, &sum, 30, 0, 0);
    /* The 11.4-degree corner stays; everything below 30 is input-limited. */
    CHECK(sum.min_angle_deg > 11 && sum.min_angle_deg < 12);
    CHECK(limited >= 1);
    /* Here every triangle below 30 degrees has both edges at its small angle on segments
     * (no shell pair, nothing unsplit). */
    CHECK(limited == sum.left_input_angle);
    for (i = 0; i < n_added; i++) {
        /* Refinement points: one segment or none, and a height from the input's TIN. */
        CHECK(added[i].segment1 == ISLETS_NO_INDEX);
        CHECK(added[i].segment0 == ISLETS_NO_INDEX || added[i].segment0 < in.n_ring_indices);
        CHECK(!isnan(added[i].z));
    }
    islets_mesh_free(mesh);
    mesh = NULL;

    /* An area bound as well. */
    opt.max_area = 0.5;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    if (mesh != NULL) {
        size_t before = sum.refined;
        CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
        CHECK(sum.refined > before && sum.left_budget == 0 && sum.left_unsplit == 0);
        check_refined(&in, islets_mesh_triangles(mesh), islets_mesh_triangle_count(mesh),
                      islets_mesh_steiner(mesh), islets_mesh_steiner_count(mesh), &sum, 30, 0.5,
                      0);
        islets_mesh_free(mesh);
        mesh = NULL;
    }
    /* The land as its own convex hull: ring edges on the hull may stay whole (a split
     * point rounded off the line would dent the hull); those triangles are counted. */
    in.n_points = 9;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    if (mesh != NULL) {
        CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
        CHECK(sum.refined > 0 && sum.left_budget == 0);
        check_refined(&in, islets_mesh_triangles(mesh), islets_mesh_triangle_count(mesh),
                      islets_mesh_steiner(mesh), islets_mesh_steiner_count(mesh), &sum, 30, 0.5,
                      sum.left_unsplit);
        islets_mesh_free(mesh);
        mesh = NULL;
    }
    in.n_points = 13;
    opt.max_area = 0;

    /* A budget: at most 3 points, the rest counted as left for the budget. */
    opt.max_steiner = 3;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    if (mesh != NULL) {
        CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
        CHECK(sum.refined <= 3 && sum.left_budget > 0);
        islets_mesh_free(mesh);
        mesh = NULL;
    }
    opt.max_steiner = 0;

    /* Segments kept whole: no added point on a ring. */
    opt.no_split_segments = 1;
    CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
    if (mesh != NULL) {
        CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
        added = islets_mesh_steiner(mesh);
        for (i = 0; i < islets_mesh_steiner_count(mesh); i++) {
            CHECK(added[i].segment0 == ISLETS_NO_INDEX && added[i].segment1 == ISLETS_NO_INDEX);
            CHECK(!(added[i].x > 2 && added[i].x < 6 && added[i].y > 1 && added[i].y < 3));
        }
        islets_mesh_free(mesh);
        mesh = NULL;
    }
    opt.no_split_segments = 0;

    /* The firmware path: room from the handle run's count, no allocation by the library. */
    {
        size_t room = sum.steiner;
        islets_summary fw;
        fw_buffers b;
        islets_summary_init(&fw);
        CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
        CHECK_STATUS(islets_mesh_summary(mesh, &sum), ISLETS_OK);
        room = sum.steiner;
        opt.steiner_capacity = room;
        opt.crossings = ISLETS_CROSSINGS_REFUSE; /* the room is for refinement too */
        if (fw_alloc(&in, &opt, room, &b)) {
            CHECK_STATUS(into(&in, &opt, b.ws, b.ws_bytes, b.tris, b.cap,
                              NULL, 0, NULL, 0, b.pts, room, &fw, &d),
                         ISLETS_OK);
            CHECK(fw.triangles == sum.triangles && fw.refined == sum.refined);
            CHECK(fw.min_angle_deg == sum.min_angle_deg);
            CHECK(memcmp(b.tris, islets_mesh_triangles(mesh), fw.triangles * sizeof *b.tris) == 0);
            CHECK(memcmp(b.pts, islets_mesh_steiner(mesh), fw.steiner * sizeof *b.pts) == 0);
            /* The steiner array must have room for the capacity, also with crossings
             * refused when refinement is on. */
            CHECK_STATUS(into(&in, &opt, b.ws, b.ws_bytes, b.tris, b.cap,
                              NULL, 0, NULL, 0, b.pts, room - 1, &fw, &d),
                         ISLETS_OUTPUT_TOO_SMALL);
            /* One point short of the room refinement needs. */
            opt.steiner_capacity = room - 1;
            CHECK_STATUS(islets_workspace_size(&in, &opt, &b.ws_bytes, NULL), ISLETS_OK);
            fill_detail(&d);
            CHECK_STATUS(into(&in, &opt, b.ws, b.ws_bytes, b.tris, b.cap,
                              NULL, 0, NULL, 0, b.pts, room - 1, &fw, &d),
                         ISLETS_STEINER_CAPACITY);
            CHECK(d.got == room - 1 && d.needed >= room);
        }
        fw_free(&b);
        islets_mesh_free(mesh);
        mesh = NULL;
        opt = options(ISLETS_DOMAIN_NESTING, 0);
    }

    /* Bad criteria name their field. */
    {
        static const double bad_angles[] = {-1, 60, 75};
        static const char *fields[] = {"options->min_angle", "options->min_angle",
                                       "options->min_angle", "options->min_angle",
                                       "options->max_area", "options->max_area"};
        size_t bytes = 777;
        int k;
        for (k = 0; k < 6; k++) {
            opt = options(ISLETS_DOMAIN_NESTING, 0);
            if (k < 3) {
                opt.min_angle = bad_angles[k];
            } else if (k == 3) {
                opt.min_angle = NAN;
            } else if (k == 4) {
                opt.max_area = -1;
            } else {
                opt.max_area = NAN;
            }
            d = expect_failure(&in, &opt, ISLETS_INVALID_OPTION, __LINE__);
            CHECK(d.argument != NULL && strcmp(d.argument, fields[k]) == 0);
            CHECK(strncmp(d.message, fields[k], strlen(fields[k])) == 0);
            CHECK_STATUS(islets_workspace_size(&in, &opt, &bytes, NULL), ISLETS_INVALID_OPTION);
            CHECK(bytes == 777);
        }
        opt = options(ISLETS_DOMAIN_NESTING, 0);
        opt.no_split_segments = 2;
        d = expect_failure(&in, &opt, ISLETS_INVALID_OPTION, __LINE__);
        CHECK(d.argument != NULL && strcmp(d.argument, "options->no_split_segments") == 0);
        /* Infinity is no area limit; SIZE_MAX no budget. */
        opt = options(ISLETS_DOMAIN_NESTING, 0);
        opt.max_area = INFINITY;
        opt.max_steiner = SIZE_MAX;
        CHECK_STATUS(islets_triangulate(&in, &opt, &mesh, &d), ISLETS_OK);
        CHECK(islets_mesh_steiner_count(mesh) == 0);
        islets_mesh_free(mesh);
    }
}

/* The quality input with 48 scattered survey points on the land around the lake (a
 * fixed pseudo-random sequence), so that refinement has something to choose. */
static double PL_XY[2 * (13 + 48)];

static islets_input placement_input(void) {
    islets_input in = quality_input();
    uint32_t state = 12345u;
    size_t i = 0;
    memcpy(PL_XY, Q_XY, sizeof Q_XY);
    while (i < 48) {
        double x, y;
        state = state * 1664525u + 1013904223u;
        x = (double)(state >> 8) / 16777216.0 * 30.0;
        state = state * 1664525u + 1013904223u;
        y = (double)(state >> 8) / 16777216.0 * 4.0;
        /* On the land: inside the outer ring (0,0) (10,0) (30,2) (10,4) (0,4) and off
         * the lake's box, with a margin. */
        if (x < 0.5 || (x > 1.5 && x < 6.5 && y > 0.5 && y < 3.5) || y < 0.3 || y > 3.7 ||
            (x > 10 && (y < (x - 10) * 0.1 + 0.3 || y > 4 - (x - 10) * 0.1 - 0.3)) ||
            x > 28) {
            continue;
        }
        PL_XY[2 * (13 + i)] = x;
        PL_XY[2 * (13 + i) + 1] = y;
        i++;
    }
    in.points_xy = PL_XY;
    in.n_points = 13 + 48;
    return in;
}

/* The name of a placement value, for messages. */
static const char *placement_name(uint32_t placement) {
    switch (placement) {
    case ISLETS_PLACEMENT_FARTHEST: return "farthest";
    case ISLETS_PLACEMENT_OFF_CENTER: return "off-center";
    case ISLETS_PLACEMENT_PETAL: return "petal";
    default: return "bad";
    }
}

/* A refusal of `opt` (its placement out of range) by islets_triangulate,
 * islets_workspace_size and islets_triangulate_into (in the fixed workspace):
 * ISLETS_INVALID_OPTION naming options->placement, with `message` (after the field's name)
 * as the detail's message, and no mesh. The detail is read only when the status is the
 * one expected (it is written only on failure). */
static void expect_placement_refused(const islets_input *in, const islets_options *opt,
                                     const char *message) {
    static const char field[] = "options->placement";
    char want[ISLETS_MESSAGE_BYTES];
    islets_error_detail d;
    islets_mesh *mesh = NULL;
    islets_status st;
    int path;
    snprintf(want, sizeof want, "%s: %s", field, message);
    for (path = 0; path < 3; path++) {
        fill_detail(&d);
        if (path == 0) {
            st = islets_triangulate(in, opt, &mesh, &d);
            CHECK(mesh == NULL);
            islets_mesh_free(mesh);
            mesh = NULL;
        } else if (path == 1) {
            size_t bytes = 777;
            st = islets_workspace_size(in, opt, &bytes, &d);
            CHECK(bytes == 777);
        } else {
            islets_summary fw;
            memset(&fw, 0x5A, sizeof fw);
            fw.struct_size = sizeof fw;
            st = into(in, opt, g_ws, sizeof g_ws, g_tris, 64, NULL, 0, NULL, 0, NULL, 0, &fw,
                      &d);
            /* The summary is written only on success. */
            CHECK(fw.triangles == (size_t)0x5A5A5A5A5A5A5A5Aull);
        }
        CHECK_STATUS(st, ISLETS_INVALID_OPTION);
        if (st != ISLETS_INVALID_OPTION) {
            printf("  placement %u, path %d: not refused\n", (unsigned)opt->placement, path);
            continue;
        }
        CHECK(d.status == (uint32_t)ISLETS_INVALID_OPTION);
        CHECK(d.argument != NULL && strcmp(d.argument, field) == 0);
        CHECK(d.value == (double)opt->placement);
        CHECK(strcmp(d.message, want) == 0);
        if (strcmp(d.message, want) != 0) {
            printf("  message \"%s\", expected \"%s\"\n", d.message, want);
        }
    }
}

/* `placement` on both paths, refined to 30 degrees as `opt` says (`plain` is the default
 * placement's mesh, `sum` its summary): the same criteria met as the default meets them,
 * with other points, and islets_triangulate_into the handle's mesh in exactly the
 * handle's room. Returns the handle's mesh (NULL on failure), its summary in *out. */
static islets_mesh *check_placement(const islets_input *in, islets_options opt,
                                    uint32_t placement, const islets_mesh *plain,
                                    const islets_summary *sum, islets_summary *out) {
    const char *name = placement_name(placement);
    islets_mesh *mesh = NULL;
    islets_error_detail d;
    size_t n_tris, room;
    islets_summary fw;
    fw_buffers b;
    islets_summary_init(out);
    islets_summary_init(&fw);
    opt.placement = placement;
    CHECK_STATUS(islets_triangulate(in, &opt, &mesh, &d), ISLETS_OK);
    if (mesh == NULL) {
        printf("FAIL: %s placement: %s\n", name, d.message);
        return NULL;
    }
    CHECK_STATUS(islets_mesh_summary(mesh, out), ISLETS_OK);
    n_tris = islets_mesh_triangle_count(mesh);
    CHECK(n_tris == out->triangles);
    CHECK(out->refined > 0 && out->refined == out->steiner && out->left_budget == 0);
    CHECK(out->threads == 1); /* refinement runs on one thread */
    check_refined(in, islets_mesh_triangles(mesh), n_tris, islets_mesh_steiner(mesh),
                  islets_mesh_steiner_count(mesh), out, 30, 0, out->left_unsplit);
    CHECK(out->steiner != sum->steiner ||
          memcmp(islets_mesh_steiner(mesh), islets_mesh_steiner(plain),
                 sum->steiner * sizeof(islets_steiner)) != 0);

    /* The firmware path: the handle's mesh, in exactly its room. */
    room = out->steiner;
    opt.steiner_capacity = room;
    if (fw_alloc(in, &opt, room, &b)) {
        CHECK_STATUS(into(in, &opt, b.ws, b.ws_bytes, b.tris, b.cap, NULL, 0, NULL, 0, b.pts,
                          room, &fw, &d),
                     ISLETS_OK);
        CHECK(fw.triangles == n_tris && fw.steiner == room && fw.refined == out->refined);
        CHECK(fw.left_input_angle == out->left_input_angle && fw.left_budget == 0);
        CHECK(fw.min_angle_deg == out->min_angle_deg);
        CHECK(memcmp(b.tris, islets_mesh_triangles(mesh), n_tris * sizeof *b.tris) == 0);
        CHECK(memcmp(b.pts, islets_mesh_steiner(mesh), fw.steiner * sizeof *b.pts) == 0);
        check_refined(in, &b.tris[0][0], fw.triangles, b.pts, fw.steiner, &fw, 30, 0,
                      fw.left_unsplit);
        /* The default placement in the same room. */
        opt.placement = ISLETS_PLACEMENT_FARTHEST;
        CHECK_STATUS(into(in, &opt, b.ws, b.ws_bytes, b.tris, b.cap, NULL, 0, NULL, 0, b.pts,
                          room, &fw, &d),
                     room >= sum->steiner ? ISLETS_OK : ISLETS_STEINER_CAPACITY);
        opt.placement = placement;
    }
    fw_free(&b);
    /* One point short of the room: out of room, as with the default. */
    if (room > 0) {
        opt.steiner_capacity = room - 1;
        if (fw_alloc(in, &opt, room - 1, &b)) {
            fill_detail(&d);
            CHECK_STATUS(into(in, &opt, b.ws, b.ws_bytes, b.tris, b.cap, NULL, 0, NULL, 0,
                              b.pts, room - 1, &fw, &d),
                         ISLETS_STEINER_CAPACITY);
        }
        fw_free(&b);
    }
    return mesh;
}

static void test_placement(void) {
    islets_input in = placement_input();
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0);
    islets_mesh *plain = NULL, *same = NULL, *pmesh, *omesh;
    islets_summary sum, psum, osum;
    islets_error_detail d;
    islets_summary_init(&sum);
    /* The values are the ABI's (c_tests/abi.txt): 0, the default, is the farthest point
     * (ABI 3; under libislets.so.2, 0 was the off-center). */
    CHECK(ISLETS_PLACEMENT_FARTHEST == 0 && ISLETS_PLACEMENT_OFF_CENTER == 1 &&
          ISLETS_PLACEMENT_PETAL == 2);
    CHECK(opt.placement == ISLETS_PLACEMENT_FARTHEST); /* islets_options_init's */
    opt.min_angle = 30;

    /* The default placement is the farthest point: the same mesh as asking for it. */
    CHECK_STATUS(islets_triangulate(&in, &opt, &plain, &d), ISLETS_OK);
    opt.placement = ISLETS_PLACEMENT_FARTHEST;
    CHECK_STATUS(islets_triangulate(&in, &opt, &same, &d), ISLETS_OK);
    if (plain == NULL || same == NULL) {
        printf("FAIL: placement: %s\n", d.message);
        islets_mesh_free(plain);
        islets_mesh_free(same);
        return;
    }
    CHECK_STATUS(islets_mesh_summary(plain, &sum), ISLETS_OK);
    CHECK(sum.refined > 0);
    CHECK(islets_mesh_triangle_count(same) == sum.triangles);
    CHECK(memcmp(islets_mesh_triangles(same), islets_mesh_triangles(plain),
                 sum.triangles * 3 * sizeof(uint32_t)) == 0);
    islets_mesh_free(same);
    same = NULL;
    /* NULL options are no refinement: nothing added. */
    CHECK_STATUS(islets_triangulate(&in, NULL, &same, &d), ISLETS_OK);
    CHECK(same != NULL && islets_mesh_steiner_count(same) == 0);
    islets_mesh_free(same);
    same = NULL;

    /* The petal and the off-center: the same criteria met, with other points, on both
     * paths; and each its own choice (two placements giving one mesh would mean one of
     * them is not the one asked for). */
    pmesh = check_placement(&in, opt, ISLETS_PLACEMENT_PETAL, plain, &sum, &psum);
    omesh = check_placement(&in, opt, ISLETS_PLACEMENT_OFF_CENTER, plain, &sum, &osum);
    if (pmesh != NULL && omesh != NULL) {
        CHECK(osum.steiner != psum.steiner ||
              memcmp(islets_mesh_steiner(omesh), islets_mesh_steiner(pmesh),
                     psum.steiner * sizeof(islets_steiner)) != 0);
    }
    islets_mesh_free(pmesh);
    islets_mesh_free(omesh);

    /* An area bound alone is quality refinement too: every placement is accepted, and
     * with no angle bound no triangle is below it, so all give the default's mesh. */
    {
        static const uint32_t rs[2] = {ISLETS_PLACEMENT_PETAL, ISLETS_PLACEMENT_OFF_CENTER};
        int k;
        islets_mesh *area = NULL;
        islets_summary asum;
        islets_summary_init(&asum);
        opt.min_angle = 0;
        opt.max_area = 0.5;
        opt.placement = ISLETS_PLACEMENT_FARTHEST;
        CHECK_STATUS(islets_triangulate(&in, &opt, &area, &d), ISLETS_OK);
        if (area != NULL) {
            CHECK_STATUS(islets_mesh_summary(area, &asum), ISLETS_OK);
            CHECK(asum.refined > 0);
            for (k = 0; k < 2; k++) {
                same = NULL;
                opt.placement = rs[k];
                CHECK_STATUS(islets_triangulate(&in, &opt, &same, &d), ISLETS_OK);
                CHECK(same != NULL && islets_mesh_triangle_count(same) == asum.triangles &&
                      islets_mesh_steiner_count(same) == asum.steiner);
                if (same != NULL && islets_mesh_triangle_count(same) == asum.triangles) {
                    CHECK(memcmp(islets_mesh_triangles(same), islets_mesh_triangles(area),
                                 asum.triangles * 3 * sizeof(uint32_t)) == 0);
                }
                islets_mesh_free(same);
            }
        }
        islets_mesh_free(area);
        opt.max_area = 0;
        opt.min_angle = 30;
    }

    /* The first value past the last placement, and the largest, name the field, on every
     * path, with or without a criterion. */
    opt.placement = 3;
    expect_placement_refused(&in, &opt, "3 is not 0 (farthest), 1 (off-center) or 2 (petal)");
    opt.placement = UINT32_MAX;
    expect_placement_refused(&in, &opt,
                             "4294967295 is not 0 (farthest), 1 (off-center) or 2 (petal)");
    opt.min_angle = 0;
    opt.placement = 3;
    expect_placement_refused(&in, &opt, "3 is not 0 (farthest), 1 (off-center) or 2 (petal)");
    /* The bad value is refused before the workspace is looked at. */
    {
        islets_summary fw;
        uint32_t tri[8][3];
        islets_summary_init(&fw);
        fill_detail(&d);
        CHECK_STATUS(into(&in, &opt, NULL, 0, tri, 8, NULL, 0, NULL, 0, NULL, 0, &fw, &d),
                     ISLETS_INVALID_OPTION);
        CHECK(d.status == (uint32_t)ISLETS_INVALID_OPTION && d.argument != NULL &&
              strcmp(d.argument, "options->placement") == 0);
    }
    /* Without a criterion every placement is accepted (as in Rust and Python, where the
     * placement is a part of the quality settings): nothing to refine, no point added,
     * the unrefined mesh. (Under libislets.so.2 the petal and the farthest point without
     * a criterion were ISLETS_INVALID_OPTION.) */
    {
        static const uint32_t all[3] = {ISLETS_PLACEMENT_FARTHEST, ISLETS_PLACEMENT_OFF_CENTER,
                                        ISLETS_PLACEMENT_PETAL};
        islets_mesh *none = NULL;
        int k;
        CHECK_STATUS(islets_triangulate(&in, NULL, &none, &d), ISLETS_OK);
        for (k = 0; k < 3 && none != NULL; k++) {
            same = NULL;
            opt.placement = all[k];
            CHECK_STATUS(islets_triangulate(&in, &opt, &same, &d), ISLETS_OK);
            CHECK(same != NULL && islets_mesh_steiner_count(same) == 0);
            CHECK(islets_mesh_triangle_count(same) == islets_mesh_triangle_count(none));
            if (same != NULL &&
                islets_mesh_triangle_count(same) == islets_mesh_triangle_count(none)) {
                CHECK(memcmp(islets_mesh_triangles(same), islets_mesh_triangles(none),
                             islets_mesh_triangle_count(none) * 3 * sizeof(uint32_t)) == 0);
            }
            islets_mesh_free(same);
        }
        islets_mesh_free(none);
    }
    islets_mesh_free(plain);
}

/* Expects `st` to be ISLETS_STRUCT_SIZE naming `field`, with `got` in the detail. */
static void expect_struct_size(islets_status st, const islets_error_detail *d,
                               const char *field, size_t got, int line) {
    if (st != ISLETS_STRUCT_SIZE) {
        failed++;
        printf("FAIL line %d: status %u (%s), expected ISLETS_STRUCT_SIZE for %s\n", line,
               (unsigned)st, islets_status_str(st), field);
        return;
    }
    passed++;
    CHECK(d->status == (uint32_t)ISLETS_STRUCT_SIZE);
    CHECK(d->argument != NULL && strcmp(d->argument, field) == 0);
    CHECK(strncmp(d->message, field, strlen(field)) == 0);
    CHECK(d->got == got);
    if (d->argument == NULL || strcmp(d->argument, field) != 0 || d->got != got) {
        printf("  line %d: argument %s, got %zu, message %s\n", line,
               d->argument ? d->argument : "(null)", d->got, d->message);
    }
}

/* struct_size (ABI 3): every struct that grows is checked, by every call that takes it;
 * an older header's struct gets the defaults past its end; a newer header's is accepted
 * when its unknown bytes are 0. */
static void test_struct_size(void) {
    static const size_t bad_sizes[] = {0, 8, ISLETS_OPTIONS_MIN_SIZE - 1,
                                       ISLETS_STRUCT_SIZE_MAX + 1, SIZE_MAX};
    islets_input in = square_input(), bad_in;
    islets_options opt = options(ISLETS_DOMAIN_NESTING, 0), bad_opt;
    islets_output out;
    islets_summary sum, untouched;
    islets_error_detail d;
    islets_mesh *mesh = NULL, *sentinel = (islets_mesh *)&d;
    size_t ws_bytes = 0, bytes = 777, i;
    islets_status st;

    islets_summary_init(&sum);
    islets_output_init(&out);
    out.triangles = g_tris;
    out.triangles_cap = 64;
    CHECK(in.struct_size == sizeof(islets_input) && opt.struct_size == sizeof(islets_options));
    CHECK(out.struct_size == sizeof(islets_output) && sum.struct_size == sizeof(islets_summary));
    CHECK(sizeof(islets_input) == ISLETS_INPUT_MIN_SIZE);
    CHECK(sizeof(islets_output) == ISLETS_OUTPUT_MIN_SIZE);
    CHECK(ISLETS_OPTIONS_MIN_SIZE == offsetof(islets_options, threads) + sizeof(size_t));
    CHECK(ISLETS_SUMMARY_MIN_SIZE == offsetof(islets_summary, left_unsplit) + sizeof(size_t));
    CHECK_STATUS(islets_workspace_size(&in, &opt, &ws_bytes, &d), ISLETS_OK);
    CHECK(ws_bytes <= sizeof g_ws);
    CHECK_STATUS(islets_triangulate_into(&in, &opt, g_ws, ws_bytes, &out, &sum, &d), ISLETS_OK);
    CHECK(sum.triangles == 8);

    /* Too small (0: never set), too large (never set either): refused, naming the field,
     * by every call, before anything is read or written. */
    for (i = 0; i < sizeof bad_sizes / sizeof bad_sizes[0]; i++) {
        size_t z = bad_sizes[i];
        bad_opt = opt;
        bad_opt.struct_size = z;
        fill_detail(&d);
        mesh = sentinel;
        st = islets_triangulate(&in, &bad_opt, &mesh, &d);
        expect_struct_size(st, &d, "options->struct_size", z, __LINE__);
        CHECK(mesh == sentinel);
        if (z < ISLETS_OPTIONS_MIN_SIZE) {
            CHECK(d.needed == ISLETS_OPTIONS_MIN_SIZE && strstr(d.message, "below") != NULL);
        } else {
            CHECK(strstr(d.message, "ISLETS_STRUCT_SIZE_MAX") != NULL);
        }
        st = islets_workspace_size(&in, &bad_opt, &bytes, &d);
        expect_struct_size(st, &d, "options->struct_size", z, __LINE__);
        CHECK(bytes == 777);
        untouched = sum;
        st = islets_triangulate_into(&in, &bad_opt, g_ws, ws_bytes, &out, &sum, &d);
        expect_struct_size(st, &d, "options->struct_size", z, __LINE__);
        CHECK(memcmp(&sum, &untouched, sizeof sum) == 0);
        st = islets_validate(&in, &bad_opt, NULL, 0, &d);
        expect_struct_size(st, &d, "options->struct_size", z, __LINE__);

        bad_in = in;
        bad_in.struct_size = z;
        st = islets_triangulate(&bad_in, &opt, &mesh, &d);
        expect_struct_size(st, &d, "input->struct_size", z, __LINE__);
        CHECK(mesh == sentinel);
        st = islets_workspace_size(&bad_in, NULL, &bytes, &d);
        expect_struct_size(st, &d, "input->struct_size", z, __LINE__);
        st = islets_triangulate_into(&bad_in, NULL, g_ws, ws_bytes, &out, &sum, &d);
        expect_struct_size(st, &d, "input->struct_size", z, __LINE__);
        st = islets_validate(&bad_in, NULL, NULL, 0, &d);
        expect_struct_size(st, &d, "input->struct_size", z, __LINE__);
        if (z < ISLETS_INPUT_MIN_SIZE) {
            CHECK(d.needed == ISLETS_INPUT_MIN_SIZE);
        }

        {
            islets_output bad_out = out;
            bad_out.struct_size = z;
            st = islets_triangulate_into(&in, NULL, g_ws, ws_bytes, &bad_out, &sum, &d);
            expect_struct_size(st, &d, "output->struct_size", z, __LINE__);
            CHECK(memcmp(&sum, &untouched, sizeof sum) == 0);
        }
        if (z < ISLETS_SUMMARY_MIN_SIZE || z > ISLETS_STRUCT_SIZE_MAX) {
            islets_summary bad_sum = sum;
            bad_sum.struct_size = z;
            untouched = bad_sum;
            st = islets_triangulate_into(&in, NULL, g_ws, ws_bytes, &out, &bad_sum, &d);
            expect_struct_size(st, &d, "out_summary->struct_size", z, __LINE__);
            CHECK(memcmp(&bad_sum, &untouched, sizeof bad_sum) == 0);
        }
    }
    /* A struct that was never initialised: its first bytes are garbage. */
    memset(&bad_opt, 0xAB, sizeof bad_opt);
    st = islets_triangulate(&in, &bad_opt, &mesh, &d);
    expect_struct_size(st, &d, "options->struct_size", bad_opt.struct_size, __LINE__);
    /* NULL is still the defaults for options, and an error for the others. */
    CHECK_STATUS(islets_triangulate_into(&in, NULL, g_ws, ws_bytes, NULL, &sum, &d),
                 ISLETS_NULL_ARGUMENT);
    CHECK(d.argument != NULL && strcmp(d.argument, "output") == 0);
    {
        union {
            islets_output o;
            char c[sizeof(islets_output) + 8];
        } mis;
        memcpy(mis.c + 4, &out, sizeof out);
        CHECK_STATUS(islets_triangulate_into(&in, NULL, g_ws, ws_bytes,
                                             (const islets_output *)(void *)(mis.c + 4), &sum,
                                             &d),
                     ISLETS_MISALIGNED);
        CHECK(d.argument != NULL && strcmp(d.argument, "output") == 0);
    }

    /* An older header's options: struct_size ends at `threads` (ISLETS_OPTIONS_MIN_SIZE),
     * and the fields after it (regions, search_stack, crossing_capacity) take their
     * defaults whatever the memory past it holds (here values that would be refused). */
    {
        islets_options old = options(ISLETS_DOMAIN_NESTING, 0);
        islets_mesh *m = NULL;
        old.struct_size = offsetof(islets_options, threads) + sizeof old.threads;
        old.threads = 1;
        old.regions = 7;
        old.search_stack = UINT32_MAX;
        old.crossing_capacity = SIZE_MAX;
        fill_detail(&d);
        CHECK_STATUS(islets_triangulate(&in, &old, &m, &d), ISLETS_OK);
        CHECK(m != NULL && islets_mesh_triangle_count(m) == 8);
        CHECK(islets_mesh_regions(m) == NULL); /* regions: 0, the default */
        islets_mesh_free(m);
        CHECK_STATUS(islets_workspace_size(&in, &old, &bytes, &d), ISLETS_OK);
        CHECK(bytes == ws_bytes);
        CHECK_STATUS(islets_triangulate_into(&in, &old, g_ws, ws_bytes, &out, &sum, &d),
                     ISLETS_OK);
        CHECK(sum.triangles == 8);
        CHECK_STATUS(islets_validate(&in, &old, (const uint32_t(*)[3])g_tris, 8, &d), ISLETS_OK);
        /* The same fields inside the caller's struct_size are read, and refused. */
        old.struct_size = sizeof old;
        CHECK_STATUS(islets_triangulate(&in, &old, &m, &d), ISLETS_INVALID_OPTION);
        CHECK(d.argument != NULL && strcmp(d.argument, "options->regions") == 0);
    }
    /* An older header's summary: struct_size ends at left_unsplit; `threads`, past it, is
     * not written (the caller's memory there keeps what it held). */
    {
        islets_summary old;
        islets_mesh *m = NULL;
        memset(&old, 0x5A, sizeof old);
        old.struct_size = ISLETS_SUMMARY_MIN_SIZE;
        CHECK_STATUS(islets_triangulate_into(&in, NULL, g_ws, ws_bytes, &out, &old, &d),
                     ISLETS_OK);
        CHECK(old.struct_size == ISLETS_SUMMARY_MIN_SIZE && old.triangles == 8);
        CHECK(old.left_unsplit == 0 && old.threads == (size_t)0x5A5A5A5A5A5A5A5Aull);
        CHECK_STATUS(islets_triangulate(&in, NULL, &m, &d), ISLETS_OK);
        memset(&old, 0x5A, sizeof old);
        old.struct_size = ISLETS_SUMMARY_MIN_SIZE;
        CHECK_STATUS(islets_mesh_summary(m, &old), ISLETS_OK);
        CHECK(old.triangles == 8 && old.threads == (size_t)0x5A5A5A5A5A5A5A5Aull);
        old.struct_size = 0;
        CHECK_STATUS(islets_mesh_summary(m, &old), ISLETS_STRUCT_SIZE);
        old.struct_size = ISLETS_STRUCT_SIZE_MAX + 1;
        CHECK_STATUS(islets_mesh_summary(m, &old), ISLETS_STRUCT_SIZE);
        islets_mesh_free(m);
    }
    /* A newer header's structs: larger, with fields this library does not know. Zero
     * (their defaults): accepted and, in the summary, written as zeros; anything else in
     * what the caller fills in: refused. */
    {
        struct {
            islets_options o;
            uint64_t newer[3];
        } big_opt;
        struct {
            islets_input i;
            uint64_t newer[2];
        } big_in;
        struct {
            islets_output o;
            uint64_t newer[2];
        } big_out;
        struct {
            islets_summary s;
            uint64_t newer[4];
        } big_sum;
        islets_mesh *m = NULL;
        memset(&big_opt, 0, sizeof big_opt);
        big_opt.o = opt;
        big_opt.o.struct_size = sizeof big_opt;
        memset(&big_in, 0, sizeof big_in);
        big_in.i = in;
        big_in.i.struct_size = sizeof big_in;
        memset(&big_out, 0, sizeof big_out);
        big_out.o = out;
        big_out.o.struct_size = sizeof big_out;
        memset(&big_sum, 0xAB, sizeof big_sum);
        big_sum.s.struct_size = sizeof big_sum;
        CHECK_STATUS(islets_triangulate_into(&big_in.i, &big_opt.o, g_ws, ws_bytes, &big_out.o,
                                             &big_sum.s, &d),
                     ISLETS_OK);
        CHECK(big_sum.s.struct_size == sizeof big_sum && big_sum.s.triangles == 8);
        CHECK(big_sum.newer[0] == 0 && big_sum.newer[1] == 0 && big_sum.newer[2] == 0 &&
              big_sum.newer[3] == 0);
        CHECK_STATUS(islets_triangulate(&big_in.i, &big_opt.o, &m, &d), ISLETS_OK);
        memset(&big_sum, 0xAB, sizeof big_sum);
        big_sum.s.struct_size = sizeof big_sum;
        CHECK_STATUS(islets_mesh_summary(m, &big_sum.s), ISLETS_OK);
        CHECK(big_sum.s.triangles == 8 && big_sum.newer[3] == 0);
        islets_mesh_free(m);
        CHECK_STATUS(islets_workspace_size(&big_in.i, &big_opt.o, &bytes, &d), ISLETS_OK);
        CHECK(bytes == ws_bytes);

        big_opt.newer[2] = 1; /* a field a newer header set */
        st = islets_triangulate(&in, &big_opt.o, &m, &d);
        expect_struct_size(st, &d, "options->struct_size", sizeof big_opt, __LINE__);
        CHECK(strstr(d.message, "newer") != NULL && d.needed == sizeof(islets_options));
        st = islets_workspace_size(&in, &big_opt.o, &bytes, &d);
        expect_struct_size(st, &d, "options->struct_size", sizeof big_opt, __LINE__);
        big_opt.newer[2] = 0;
        big_in.newer[0] = (uint64_t)1 << 40;
        st = islets_triangulate(&big_in.i, &big_opt.o, &m, &d);
        expect_struct_size(st, &d, "input->struct_size", sizeof big_in, __LINE__);
        big_in.newer[0] = 0;
        big_out.newer[1] = 3;
        st = islets_triangulate_into(&big_in.i, &big_opt.o, g_ws, ws_bytes, &big_out.o,
                                     &big_sum.s, &d);
        expect_struct_size(st, &d, "output->struct_size", sizeof big_out, __LINE__);
    }
}

/* Whatever the option values, every call returns a status: no panic (ISLETS_PANIC), no
 * broken invariant (ISLETS_INTERNAL), no abort, and each failure names a field. */
static void test_no_panic(void) {
    static const double angles[] = {0, -1, 15, 25, 30, 60, 75, NAN, INFINITY};
    static const double areas[] = {0, -1, 0.05, 0.5, 3, INFINITY, NAN};
    islets_input in = square_input(), cross = cross_input();
    uint64_t state = 2026;
    int k;
    for (k = 0; k < 200; k++) {
        islets_options o = options(ISLETS_DOMAIN_NESTING, 0);
        islets_mesh *mesh = NULL;
        islets_error_detail d;
        islets_summary sum;
        const islets_input *use = k % 2 ? &in : &cross;
        size_t bytes = 0;
        islets_status s;
#define RAND(n) ((state = state * 6364136223846793005ull + 1442695040888963407ull), \
                 (uint32_t)((state >> 33) % (n)))
        o.domain = RAND(4);
        o.keep_islets = RAND(3);
        o.fill = RAND(3);
        o.crossings = RAND(3);
        o.steiner_capacity = RAND(24);
        o.min_angle = angles[RAND(9)];
        o.max_area = areas[RAND(7)];
        o.max_steiner = RAND(40);
        o.no_split_segments = RAND(3);
        o.placement = RAND(4);
        o.threads = RAND(4);
        o.regions = RAND(3);
        o.search_stack = RAND(3) == 0 ? RAND(2000) : 0;
        o.crossing_capacity = RAND(4);
#undef RAND
        islets_summary_init(&sum);
        s = islets_triangulate(use, &o, &mesh, &d);
        CHECK(s < 900);
        if (s != ISLETS_OK) {
            CHECK(d.status == (uint32_t)s && strlen(d.message) > 0);
            CHECK(s != ISLETS_INVALID_OPTION || (d.argument != NULL &&
                                                 strncmp(d.argument, "options->", 9) == 0));
        }
        islets_mesh_free(mesh);
        s = islets_workspace_size(use, &o, &bytes, &d);
        CHECK(s < 900);
        if (s == ISLETS_OK && bytes <= sizeof g_ws) {
            static islets_steiner pts[24];
            s = into(use, &o, g_ws, bytes, g_tris, 64, g_regions, 64, g_depths, 64, pts, 24,
                     &sum, &d);
            CHECK(s < 900);
            if (s >= 900) {
                printf("  case %d: %s\n", k, d.message);
            }
        }
        CHECK(islets_validate(use, &o, NULL, 0, &d) < 900);
    }
}

int main(void) {
    test_version_and_status_strings();
    test_sizes();
    test_firmware_path();
    test_handle_path();
    test_nesting_and_domains();
    test_input_errors();
    test_validate();
    test_workspace_size_for();
    test_options();
    test_z();
    test_steiner_accessors();
    /* These need the core to resolve crossings and apply the winding rule (issue #10). */
    test_winding_fill();
    test_crossings_handle();
    test_crossings_firmware();
    test_quality();
    test_placement();
    test_struct_size();
    test_no_panic();
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
