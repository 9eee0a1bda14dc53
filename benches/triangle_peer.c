/* Triangle peer in C: Shewchuk's Triangle 1.6 called as a library (triangle.c built with
 * -DTRILIBRARY, see run.sh; the source is fetched at bench time and never kept in this
 * repository, whose licence it does not share). Reads an ISLB0001 or ISLB0002 file (see
 * src/format.rs) and builds Triangle's input arrays before timing, then times, REPS times,
 * one `triangulate(SWITCHES, &in, &out, NULL)` call: the constrained Delaunay triangulation
 * of the points, the ring segments and the breakline segments (with -p Triangle inserts a
 * vertex where segments cross), and hole eating from the hull and from each hole seed.
 * Freeing the output is not timed. Prints one JSON object.
 *
 *   triangle_peer INPUT REPS            switches "pzQ" ("zQ" for an input without segments)
 *   triangle_peer INPUT REPS q30 MESH   switches "pq30zQ", and the last mesh written to MESH
 *                                       (ISLM0001, islets-bench's mesh file) to be measured by
 *                                       `peer_triangle.py measure MESH` like every other mesh
 */
/* triangle.h takes these from its includer (run.sh passes them on the command line too). */
#ifndef REAL
#define REAL double
#endif
#ifndef VOID
#define VOID void
#endif
#include "triangle.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static long status_kb(const char *key) {
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  long v = 0;
  size_t n = strlen(key);
  if (!f) return 0;
  while (fgets(line, sizeof line, f))
    if (strncmp(line, key, n) == 0) { v = atol(line + n); break; }
  fclose(f);
  return v;
}

static void *xmalloc(size_t n) {
  void *p = malloc(n ? n : 1);
  if (!p) { fprintf(stderr, "error: out of memory\n"); exit(1); }
  return p;
}

static int read_all(FILE *f, void *dst, size_t size, size_t count) {
  return fread(dst, size, count, f) == count;
}

/* The input file, as Triangle's arrays: points, segments (rings closed, then breaklines). */
struct bench_input {
  uint64_t points, segments, seeds;
  double *xy, *holes;
  int *seg;
};

static int load(const char *path, struct bench_input *b) {
  FILE *f = fopen(path, "rb");
  char magic[8];
  uint64_t h[6] = {0, 0, 0, 0, 0, 0};
  int v2, ok;
  uint32_t *starts, *idx, *depth, *bstarts = NULL, *bidx = NULL;
  uint64_t np, nr, ni, ns, nb, nbi, k, i, s = 0;
  if (!f) { fprintf(stderr, "error: cannot open %s\n", path); return 0; }
  if (fread(magic, 1, 8, f) != 8 ||
      (memcmp(magic, "ISLB0001", 8) != 0 && memcmp(magic, "ISLB0002", 8) != 0)) {
    fprintf(stderr, "error: not an ISLB0001 or ISLB0002 file\n");
    return 0;
  }
  v2 = memcmp(magic, "ISLB0002", 8) == 0;
  if (!read_all(f, h, 8, v2 ? 6 : 4)) { fprintf(stderr, "error: short file\n"); return 0; }
  np = h[0], nr = h[1], ni = h[2], ns = h[3], nb = h[4], nbi = h[5];
  if (np > INT32_MAX || ni + nbi > INT32_MAX) { fprintf(stderr, "error: too big for Triangle's ints\n"); return 0; }
  b->xy = xmalloc(16 * np);
  b->holes = xmalloc(16 * ns);
  starts = xmalloc(4 * (nr + 1));
  idx = xmalloc(4 * ni);
  depth = xmalloc(4 * nr);
  ok = read_all(f, b->xy, 8, 2 * np) && read_all(f, starts, 4, nr + 1) && read_all(f, idx, 4, ni) &&
       read_all(f, depth, 4, nr) && read_all(f, b->holes, 8, 2 * ns);
  if (ok && v2) {
    bstarts = xmalloc(4 * (nb + 1));
    bidx = xmalloc(4 * nbi);
    ok = read_all(f, bstarts, 4, nb + 1) && read_all(f, bidx, 4, nbi);
  }
  fclose(f);
  if (!ok) { fprintf(stderr, "error: short file\n"); return 0; }
  /* Ring i's segments join each vertex to the next, the last to the first; a breakline's
   * join each vertex to the next. */
  b->seg = xmalloc(2 * sizeof(int) * (ni + nbi));
  for (k = 0; k < nr; k++)
    for (i = starts[k]; i < starts[k + 1]; i++) {
      b->seg[2 * s] = (int)idx[i];
      b->seg[2 * s + 1] = (int)idx[i + 1 < starts[k + 1] ? i + 1 : starts[k]];
      s++;
    }
  for (k = 0; k < nb; k++)
    for (i = bstarts[k]; i + 1 < bstarts[k + 1]; i++) {
      b->seg[2 * s] = (int)bidx[i];
      b->seg[2 * s + 1] = (int)bidx[i + 1];
      s++;
    }
  b->points = np, b->segments = s, b->seeds = ns;
  free(starts), free(idx), free(depth), free(bstarts), free(bidx);
  return 1;
}

static void free_output(struct triangulateio *o) {
  /* holelist and regionlist are the input's pointers, copied out: not freed here. */
  free(o->pointlist), free(o->pointattributelist), free(o->pointmarkerlist);
  free(o->trianglelist), free(o->triangleattributelist), free(o->neighborlist);
  free(o->segmentlist), free(o->segmentmarkerlist), free(o->edgelist), free(o->edgemarkerlist);
  free(o->normlist);
}

/* ISLM0001: magic, u64 vertices, u64 triangles, f64 x, y per vertex, u32 x 3 per triangle. */
static int save_mesh(const char *path, const struct triangulateio *o) {
  FILE *f = fopen(path, "wb");
  uint64_t h[2] = {(uint64_t)o->numberofpoints, (uint64_t)o->numberoftriangles};
  int ok;
  size_t i, n = 3 * (size_t)o->numberoftriangles;
  uint32_t *t = xmalloc(4 * n);
  if (!f) { fprintf(stderr, "error: cannot write %s\n", path); return 0; }
  for (i = 0; i < n; i++) t[i] = (uint32_t)o->trianglelist[i];
  ok = fwrite("ISLM0001", 1, 8, f) == 8 && fwrite(h, 8, 2, f) == 2 &&
       fwrite(o->pointlist, 16, h[0], f) == h[0] && fwrite(t, 4, n, f) == n;
  free(t);
  return fclose(f) == 0 && ok;
}

int main(int argc, char **argv) {
  struct bench_input b;
  struct triangulateio in, out;
  char switches[64];
  const char *q = argc > 3 ? argv[3] : "";
  const char *mesh = argc > 4 ? argv[4] : NULL;
  double *times;
  long rss_base;
  int reps, r, triangles = 0, vertices = 0;
  if (argc < 3 || (q[0] && (q[0] != 'q' || strspn(q + 1, "0123456789.") != strlen(q + 1) || !mesh))) {
    fprintf(stderr, "usage: triangle_peer INPUT REPS [qANGLE MESH]\n");
    return 2;
  }
  if (!load(argv[1], &b)) return 1;
  reps = atoi(argv[2]);
  if (reps < 1) reps = 1;
  snprintf(switches, sizeof switches, "%s%szQ", b.segments ? "p" : "", q);
  memset(&in, 0, sizeof in);
  in.pointlist = b.xy;
  in.numberofpoints = (int)b.points;
  in.segmentlist = b.seg;
  in.numberofsegments = (int)b.segments;
  in.holelist = b.holes;
  in.numberofholes = b.segments ? (int)b.seeds : 0;
  times = xmalloc(sizeof(double) * reps);
  rss_base = status_kb("VmRSS:");
  for (r = 0; r < reps; r++) {
    double t0;
    memset(&out, 0, sizeof out);
    t0 = now_ms();
    triangulate(switches, &in, &out, NULL);
    times[r] = now_ms() - t0;
    triangles = out.numberoftriangles;
    vertices = out.numberofpoints;
    if (r + 1 == reps && mesh && !save_mesh(mesh, &out)) return 1;
    free_output(&out); /* not timed */
  }
  printf("{\"peer\":\"triangle_c\",\"input\":\"%s\",\"points\":%llu,\"segments\":%llu,\"times_ms\":[", argv[1],
         (unsigned long long)b.points, (unsigned long long)b.segments);
  for (r = 0; r < reps; r++) printf("%s%.6f", r ? "," : "", times[r]);
  printf("],\"triangles\":%d,\"vertices_out\":%d,\"steiner\":%lld,\"rss_base_kb\":%ld,\"rss_peak_kb\":%ld,"
         "\"switches\":\"%s\"}\n",
         triangles, vertices, (long long)vertices - (long long)b.points, rss_base, status_kb("VmHWM:"), switches);
  return 0;
}
