/* A longer run from C than the example drivers': N disks at reduced density 0.25,
 * momentum-exchange restitution r_M = 0.9, seed 42, thermalised for 5 collisions per
 * particle, then C collisions in advance calls of at most 100000, with the state in
 * 32, 64 or 128 bits. Prints "collisions C" and "hash H" (the state hash), which
 * tests/cross_arch.rs compares with the Rust API's run on x86-64.
 *
 *   large_run N C BITS
 */
#include <granular.h>

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>

static void check(int32_t status, const char *what) {
    char message[512];
    size_t written = 0;
    if (status == GR_OK) {
        return;
    }
    if (gr_last_error_message(message, sizeof message, &written) != GR_OK) {
        message[0] = '\0';
    }
    fprintf(stderr, "%s: %s\n  %s\n", what, gr_status_string(status), message);
    exit(1);
}

int main(int argc, char **argv) {
    GrScene *scene = NULL;
    GrSimulation *sim = NULL;
    uint64_t n, total, done = 0, ncol = 0, hash = 0;
    int32_t bits;
    if (argc != 4) {
        fprintf(stderr, "usage: %s N COLLISIONS BITS\n", argv[0]);
        return 2;
    }
    n = strtoull(argv[1], NULL, 10);
    total = strtoull(argv[2], NULL, 10);
    bits = (int32_t)strtol(argv[3], NULL, 10);
    check(gr_check_abi(GR_ABI_VERSION), "gr_check_abi");
    check(gr_scene_new_lattice((size_t)n, 0.25, &scene), "gr_scene_new_lattice");
    check(gr_scene_set_seed(scene, 42), "gr_scene_set_seed");
    check(gr_scene_set_thermalise(scene, 5.0), "gr_scene_set_thermalise");
    check(gr_scene_set_restitution(scene, GR_LAW_MOMENTUM_EXCHANGE, 0.9),
          "gr_scene_set_restitution");
    check(gr_scene_set_precision(scene, bits), "gr_scene_set_precision");
    check(gr_simulation_new(scene, &sim), "gr_simulation_new");
    gr_scene_destroy(scene);
    while (done < total) {
        uint64_t step = total - done < 100000 ? total - done : 100000;
        check(gr_advance_collisions(sim, step), "gr_advance_collisions");
        done += step;
    }
    check(gr_collisions(sim, &ncol), "gr_collisions");
    check(gr_state_hash(sim, &hash), "gr_state_hash");
    printf("collisions %" PRIu64 "\n", ncol);
    printf("hash       %016" PRIx64 "\n", hash);
    gr_simulation_destroy(sim);
    return 0;
}
