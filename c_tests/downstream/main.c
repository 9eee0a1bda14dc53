/* A program outside the repository's build: it finds libislets through an installed
 * prefix (pkg-config or CMake), checks that the header and the library it linked agree,
 * and triangulates the README's square with a lake through ABI 1's options. Prints
 * "islets X.Y.Z: 8 triangles". */
#include <islets.h>
#include <stdio.h>
#include <string.h>

int main(void) {
    const double xy[] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 3, 1, 3, 3, 1, 3};
    const uint32_t rings[] = {0, 1, 2, 3, 4, 5, 6, 7}, starts[] = {0, 4, 8};
    char header_version[32];
    islets_input in = {0};
    islets_options opt;
    islets_mesh *mesh = NULL;
    islets_error_detail err;
    snprintf(header_version, sizeof header_version, "%d.%d.%d", ISLETS_VERSION_MAJOR,
             ISLETS_VERSION_MINOR, ISLETS_VERSION_PATCH);
    if (strcmp(header_version, islets_version()) != 0) {
        fprintf(stderr, "header %s, library %s\n", header_version, islets_version());
        return 1;
    }
    in.points_xy = xy, in.n_points = 8;
    in.ring_indices = rings, in.n_ring_indices = 8;
    in.ring_starts = starts, in.n_ring_starts = 3;
    /* Options of ABI 1 (libislets.so.1): a zeroed struct is the defaults. */
    memset(&opt, 0, sizeof opt);
    opt.crossings = ISLETS_CROSSINGS_RESOLVE;
    if (islets_triangulate(&in, &opt, &mesh, &err) != ISLETS_OK) {
        fprintf(stderr, "error: %s\n", err.message);
        return 1;
    }
    if (islets_mesh_steiner_count(mesh) != 0 || islets_mesh_steiner(mesh) != NULL) {
        fprintf(stderr, "added points where no constraints cross\n");
        return 1;
    }
    printf("islets %s: %zu triangles\n", islets_version(), islets_mesh_triangle_count(mesh));
    islets_mesh_free(mesh);
    return 0;
}
