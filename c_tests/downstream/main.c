/* A program outside the repository's build: it finds libislets through an installed
 * prefix (pkg-config or CMake), checks that the header and the library it linked agree,
 * and triangulates the README's square with a lake through ABI 3's options, once plain
 * and once refined to 30 degrees. Prints "islets X.Y.Z: 8 triangles". */
#include <islets.h>
#include <stdio.h>
#include <string.h>

#if ISLETS_ABI_MAJOR != 3
#error "written for libislets.so.3 (ABI 3)"
#endif

int main(void) {
    const double xy[] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 3, 1, 3, 3, 1, 3};
    const uint32_t rings[] = {0, 1, 2, 3, 4, 5, 6, 7}, starts[] = {0, 4, 8};
    char header_version[32];
    islets_input in;
    islets_options opt;
    islets_mesh *mesh = NULL;
    islets_error_detail err;
    snprintf(header_version, sizeof header_version, "%d.%d.%d", ISLETS_VERSION_MAJOR,
             ISLETS_VERSION_MINOR, ISLETS_VERSION_PATCH);
    if (strcmp(header_version, islets_version()) != 0) {
        fprintf(stderr, "header %s, library %s\n", header_version, islets_version());
        return 1;
    }
    islets_input_init(&in);
    in.points_xy = xy, in.n_points = 8;
    in.ring_indices = rings, in.n_ring_indices = 8;
    in.ring_starts = starts, in.n_ring_starts = 3;
    /* Options of ABI 3 (libislets.so.3): struct_size set, every field 0, the defaults. */
    islets_options_init(&opt);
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
    mesh = NULL;
    /* Quality refinement: every angle of the square with a lake can reach 30 degrees. */
    opt.min_angle = 30;
    if (islets_triangulate(&in, &opt, &mesh, &err) != ISLETS_OK) {
        fprintf(stderr, "refinement error: %s\n", err.message);
        return 1;
    }
    {
        islets_summary sum;
        islets_summary_init(&sum);
        if (islets_mesh_summary(mesh, &sum) != ISLETS_OK || sum.refined != sum.steiner ||
            sum.min_angle_deg < 30 - 1e-9 || sum.threads != 1) {
            fprintf(stderr, "refinement: %zu points, smallest angle %g\n", sum.refined,
                    sum.min_angle_deg);
            islets_mesh_free(mesh);
            return 1;
        }
    }
    islets_mesh_free(mesh);
    return 0;
}
