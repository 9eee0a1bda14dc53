#include <stdio.h>
#include "islets.h"

int main(void) {
    /* A 4x4 square of land with a 2x2 lake in the middle. */
    const double xy[] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 3, 1, 3, 3, 1, 3};
    const uint32_t rings[] = {0, 1, 2, 3, 4, 5, 6, 7}, starts[] = {0, 4, 8};
    islets_input in;
    islets_mesh *mesh = NULL;
    islets_error_detail err;
    islets_input_init(&in); /* struct_size set, every other field 0 */
    in.points_xy = xy, in.n_points = 8;
    in.ring_indices = rings, in.n_ring_indices = 8;
    in.ring_starts = starts, in.n_ring_starts = 3;
    if (islets_triangulate(&in, NULL, &mesh, &err) != ISLETS_OK) {
        fprintf(stderr, "error: %s\n", err.message);
        return 1;
    }
    printf("%zu triangles\n", islets_mesh_triangle_count(mesh)); /* 8: the lake is removed */
    islets_mesh_free(mesh);
    return 0;
}
