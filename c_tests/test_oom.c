/*
 * test_oom.c: running out of memory in the handle API is a status, not an abort.
 * A 20-million-point input (a read-only zero mapping: never touched) needs about 1.2 GB
 * of workspace; with the address space limited to what the process already uses plus
 * 64 MB, islets_triangulate must return ISLETS_OUT_OF_MEMORY, leave *out_mesh alone,
 * and the library must keep working afterwards. (Not run under ASan or valgrind: both
 * need far more address space than the limit allows.)
 */
#define _DEFAULT_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include "islets.h"

int main(void) {
    const size_t n = 20000000;
    const size_t bytes = n * 2 * sizeof(double);
    islets_input in;
    islets_error_detail d;
    islets_mesh *mesh = NULL, *sentinel = (islets_mesh *)&d;
    islets_status s;
    unsigned long pages = 0;
    struct rlimit rl;
    int failures = 0;
    FILE *statm;
    void *xy = mmap(NULL, bytes, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (xy == MAP_FAILED) {
        perror("mmap");
        return 1;
    }
    statm = fopen("/proc/self/statm", "r");
    if (!statm || fscanf(statm, "%lu", &pages) != 1) {
        printf("cannot read /proc/self/statm\n");
        return 1;
    }
    fclose(statm);
    rl.rlim_cur = rl.rlim_max = (rlim_t)pages * (rlim_t)sysconf(_SC_PAGESIZE) + (64u << 20);
    if (setrlimit(RLIMIT_AS, &rl) != 0) {
        perror("setrlimit");
        return 1;
    }

    islets_input_init(&in);
    in.points_xy = (const double *)xy;
    in.n_points = n;
    mesh = sentinel;
    s = islets_triangulate(&in, NULL, &mesh, &d);
    if (s != ISLETS_OUT_OF_MEMORY) {
        printf("FAIL: status %u (%s), expected ISLETS_OUT_OF_MEMORY\n", (unsigned)s,
               islets_status_str(s));
        failures++;
    } else if (d.status != ISLETS_OUT_OF_MEMORY || d.needed < (size_t)1 << 20 ||
               strstr(d.message, "allocate") == NULL) {
        printf("FAIL: detail %u, needed %zu, message '%s'\n", (unsigned)d.status, d.needed,
               d.message);
        failures++;
    }
    if (mesh != sentinel) {
        printf("FAIL: *out_mesh was written on failure\n");
        failures++;
    }

    /* Still usable: a small triangulation succeeds within the limit. */
    {
        static const double sq[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.25};
        islets_input small;
        islets_input_init(&small);
        small.points_xy = sq;
        small.n_points = 5;
        mesh = NULL;
        s = islets_triangulate(&small, NULL, &mesh, &d);
        if (s != ISLETS_OK || islets_mesh_triangle_count(mesh) != 4) {
            printf("FAIL: small triangulation after OOM: %u\n", (unsigned)s);
            failures++;
        }
        islets_mesh_free(mesh);
    }
    printf("oom: %s (%s)\n", failures ? "FAILED" : "ok", d.message);
    return failures ? 1 : 0;
}
