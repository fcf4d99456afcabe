/*
 * A C host of libgranular: the paper's kind of run, small.
 *
 * N = 2500 disks at reduced density 0.25, momentum-exchange restitution r_M = 0.9,
 * seed 42, thermalised for 5 collisions per particle, then 100000 collisions in
 * several advance calls. Prints time, collision count, E/E0 and the state hash
 * (which is the same bits for every host, chunking and checkpoint/restore).
 *
 *   driver [--chunks K] [--checkpoint-after J] [--collisions C] [--precision B]
 *     --chunks K            split the collisions into K advance calls (default 4)
 *     --checkpoint-after J  after chunk J, checkpoint to a buffer, destroy the
 *                           simulation and restore it from the buffer
 *     --collisions C        total collisions after thermalisation (default 100000)
 *
 * Build (see bindings/README.md):
 *   cc -std=c11 examples/c/driver.c $(pkg-config --cflags --libs granular) -o driver
 */
#include <granular.h>

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Prints the status and the library's message, and exits, unless status is GR_OK. */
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

static void report(const GrSimulation *sim, const char *label) {
    double t, e, e0;
    uint64_t ncol, hash;
    check(gr_time(sim, &t), "gr_time");
    check(gr_collisions(sim, &ncol), "gr_collisions");
    check(gr_kinetic_energy(sim, &e), "gr_kinetic_energy");
    check(gr_initial_energy(sim, &e0), "gr_initial_energy");
    check(gr_state_hash(sim, &hash), "gr_state_hash");
    printf("%-14s t = %-24.17g N_col = %-8" PRIu64 " E/E0 = %-24.17g hash = %016" PRIx64 "\n",
           label, t, ncol, e / e0, hash);
}

/* Replaces *sim by a simulation restored from its checkpoint. */
static void checkpoint_and_restore(GrSimulation **sim) {
    size_t size = 0, written = 0;
    uint8_t *bytes;
    check(gr_checkpoint(*sim, NULL, 0, &size), "gr_checkpoint (size query)");
    bytes = malloc(size);
    if (bytes == NULL) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    check(gr_checkpoint(*sim, bytes, size, &written), "gr_checkpoint");
    gr_simulation_destroy(*sim);
    *sim = NULL;
    check(gr_restore(bytes, written, sim), "gr_restore");
    free(bytes);
    printf("checkpointed (%zu bytes), destroyed and restored\n", written);
}

/* Two metrics of the final state (they never perturb the trajectory): the cluster
 * moment M_2 (the paper's Eq. 1, bond gap 0.1 sigma) and the exact anti-percolation
 * function P(sigma_B = sigma). */
static void observables(const GrSimulation *sim) {
    GrClusters *clusters = NULL;
    GrClusterSummary summary;
    double moments[2], p, *diameters;
    size_t n = 0, written = 0;
    check(gr_n(sim, &n), "gr_n");
    diameters = malloc(n * sizeof *diameters);
    if (diameters == NULL) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    check(gr_diameters(sim, diameters, n, &written), "gr_diameters");
    check(gr_clusters_new(sim, GR_DEFAULT_GAP, &clusters), "gr_clusters_new");
    check(gr_clusters_summary(clusters, &summary), "gr_clusters_summary");
    check(gr_clusters_moments(clusters, 2, moments, 2, &written), "gr_clusters_moments");
    gr_clusters_destroy(clusters);
    check(gr_observe_anti_percolation(sim, diameters, 1, &p), "gr_observe_anti_percolation");
    free(diameters);
    printf("clusters   n_c = %zu, largest = %zu, M_2 = %.17g\n", summary.count, summary.largest,
           moments[1]);
    printf("P(sigma)   %.17g\n", p);
}

int main(int argc, char **argv) {
    uint64_t chunks = 4, total = 100000, checkpoint_after = 0, done = 0, k;
    int32_t precision = GR_PRECISION_F64;
    GrScene *scene = NULL;
    GrSimulation *sim = NULL;
    char label[32];
    double t, e, e0;
    uint64_t ncol, hash;
    int i;

    for (i = 1; i + 1 < argc; i += 2) {
        uint64_t v = strtoull(argv[i + 1], NULL, 10);
        if (strcmp(argv[i], "--chunks") == 0 && v > 0) {
            chunks = v;
        } else if (strcmp(argv[i], "--checkpoint-after") == 0) {
            checkpoint_after = v;
        } else if (strcmp(argv[i], "--collisions") == 0) {
            total = v;
        } else if (strcmp(argv[i], "--precision") == 0) {
            precision = (int32_t)v; /* 32, 64 or 128 bits; the library checks it */
        } else {
            fprintf(stderr,
                    "usage: %s [--chunks K] [--checkpoint-after J] [--collisions C] "
                    "[--precision 32|64|128]\n",
                    argv[0]);
            return 2;
        }
    }
    if (i < argc) {
        fprintf(stderr, "%s: option %s needs a value\n", argv[0], argv[i]);
        return 2;
    }

    /* The header and the library must agree on the ABI. */
    check(gr_check_abi(GR_ABI_VERSION), "gr_check_abi");
    printf("libgranular %s (ABI %u), C host\n", gr_version(), (unsigned)gr_abi_version());

    check(gr_scene_new_lattice(2500, 0.25, &scene), "gr_scene_new_lattice");
    check(gr_scene_set_seed(scene, 42), "gr_scene_set_seed");
    check(gr_scene_set_thermalise(scene, 5.0), "gr_scene_set_thermalise");
    check(gr_scene_set_restitution(scene, GR_LAW_MOMENTUM_EXCHANGE, 0.9),
          "gr_scene_set_restitution");
    check(gr_scene_set_precision(scene, precision), "gr_scene_set_precision");
    check(gr_simulation_new(scene, &sim), "gr_simulation_new");
    gr_scene_destroy(scene);
    report(sim, "start");

    for (k = 1; k <= chunks; k++) {
        uint64_t target = total * k / chunks; /* cumulative collisions after chunk k */
        check(gr_advance_collisions(sim, target - done), "gr_advance_collisions");
        done = target;
        snprintf(label, sizeof label, "chunk %" PRIu64, k);
        report(sim, label);
        if (k == checkpoint_after) {
            checkpoint_and_restore(&sim);
        }
    }

    check(gr_time(sim, &t), "gr_time");
    check(gr_collisions(sim, &ncol), "gr_collisions");
    check(gr_kinetic_energy(sim, &e), "gr_kinetic_energy");
    check(gr_initial_energy(sim, &e0), "gr_initial_energy");
    check(gr_state_hash(sim, &hash), "gr_state_hash");
    printf("time       %.17g\n", t);
    printf("collisions %" PRIu64 "\n", ncol);
    printf("E/E0       %.17g\n", e / e0);
    printf("hash       %016" PRIx64 "\n", hash);
    observables(sim);
    gr_simulation_destroy(sim);
    return 0;
}
