/*
 * Golden-trajectory regression test for a C host: record the run once, commit the
 * file, and verify it with every new build (compiler, platform, library).
 *
 * The run: N = 400 disks at rho* = 0.25, seed 7, thermalised for 2 collisions per
 * particle, r_M = 0.9 for 1500 collisions, then r_M = 0.8 for 1500 more; every
 * collision recorded, the trace hash every 500 events, a checkpoint every 2000.
 *
 *   trace_golden record FILE [--precision 32|64|128] [--poly] [--tc T]
 *   trace_golden verify FILE
 *
 * verify exits 0 when this build reproduces the file, 1 (printing the first
 * divergence) when it does not, 2 when the file cannot be read or is damaged.
 *
 * Build: cc -std=c11 examples/c/trace_golden.c $(pkg-config --cflags --libs granular)
 */
#include <granular.h>

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N 400

static void fail(int32_t status, const char *what, int code) {
    char message[2048];
    size_t written = 0;
    if (gr_last_error_message(message, sizeof message, &written) != GR_OK) {
        message[0] = '\0';
    }
    fprintf(stderr, "%s: %s\n  %s\n", what, gr_status_string(status), message);
    exit(code);
}

static void check(int32_t status, const char *what) {
    if (status != GR_OK) {
        fail(status, what, 2);
    }
}

static int record(const char *path, int32_t precision, int poly, double tc) {
    GrScene *scene = NULL;
    GrSimulation *sim = NULL, *final = NULL;
    GrTraceRecorder *rec = NULL;
    uint64_t hash = 0, events = 0;
    check(gr_scene_new_lattice(N, 0.25, &scene), "gr_scene_new_lattice");
    check(gr_scene_set_seed(scene, 7), "gr_scene_set_seed");
    check(gr_scene_set_thermalise(scene, 2.0), "gr_scene_set_thermalise");
    check(gr_scene_set_restitution(scene, GR_LAW_MOMENTUM_EXCHANGE, 0.9), "gr_scene_set_restitution");
    check(gr_scene_set_tc(scene, tc), "gr_scene_set_tc");
    check(gr_scene_set_precision(scene, precision), "gr_scene_set_precision");
    if (poly) {
        double d[N], m[N];
        int i;
        for (i = 0; i < N; i++) {
            d[i] = i % 2 == 0 ? 0.02 : 0.0275;
            m[i] = d[i] * d[i];
        }
        check(gr_scene_set_per_disk(scene, d, m, N), "gr_scene_set_per_disk");
    }
    check(gr_simulation_new(scene, &sim), "gr_simulation_new");
    gr_scene_destroy(scene);
    check(gr_trace_record_start(sim, path, GR_TRACE_COLLISIONS, 500, 2000, "trace example: N = 400", &rec),
          "gr_trace_record_start");
    gr_simulation_destroy(sim);
    check(gr_trace_record_advance_collisions(rec, 1500), "gr_trace_record_advance_collisions");
    check(gr_trace_record_set_restitution(rec, GR_LAW_MOMENTUM_EXCHANGE, 0.8, tc),
          "gr_trace_record_set_restitution");
    check(gr_trace_record_advance_collisions(rec, 1500), "gr_trace_record_advance_collisions");
    check(gr_trace_record_events(rec, &events), "gr_trace_record_events");
    check(gr_trace_record_finish(rec, &final), "gr_trace_record_finish");
    gr_trace_recorder_destroy(rec);
    check(gr_state_hash(final, &hash), "gr_state_hash");
    gr_simulation_destroy(final);
    printf("recorded %s: %" PRIu64 " events, final state hash %016" PRIx64 "\n", path, events, hash);
    return 0;
}

static int verify(const char *path) {
    GrDivergence d;
    int32_t st = gr_trace_verify_file(path, &d);
    if (st == GR_DIVERGED) {
        fprintf(stderr, "GOLDEN TRAJECTORY MISMATCH in %s: first divergence at event %" PRIu64
                        " (exact %d, field %d, last agreeing event %" PRIu64 ")\n",
                path, d.event, (int)d.exact, (int)d.field, d.last_agreeing);
        fail(st, "gr_trace_verify_file", 1);
    }
    check(st, "gr_trace_verify_file");
    printf("agree: %s is reproduced by libgranular %s\n", path, gr_version());
    return 0;
}

int main(int argc, char **argv) {
    int32_t precision = GR_PRECISION_F64;
    int poly = 0, i;
    double tc = 0.0;
    check(gr_check_abi(GR_ABI_VERSION), "gr_check_abi");
    if (argc >= 3 && strcmp(argv[1], "verify") == 0 && argc == 3) {
        return verify(argv[2]);
    }
    if (argc >= 3 && strcmp(argv[1], "record") == 0) {
        for (i = 3; i < argc; i++) {
            if (strcmp(argv[i], "--poly") == 0) {
                poly = 1;
            } else if (strcmp(argv[i], "--precision") == 0 && i + 1 < argc) {
                precision = (int32_t)strtol(argv[++i], NULL, 10);
            } else if (strcmp(argv[i], "--tc") == 0 && i + 1 < argc) {
                tc = strtod(argv[++i], NULL);
            } else {
                break;
            }
        }
        if (i == argc) {
            return record(argv[2], precision, poly, tc);
        }
    }
    fprintf(stderr, "usage: %s record FILE [--precision 32|64|128] [--poly] [--tc T]\n"
                    "       %s verify FILE\n", argv[0], argv[0]);
    return 2;
}
