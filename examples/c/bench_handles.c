/* The cost of a call's handle borrowing (the busy flag) on the hot calls:
 * nanoseconds per gr_step (N = 10^4), per gr_kinetic_energy (N = 16, so that
 * the O(N) sum does not hide the call) and per gr_time (O(1)), the median of
 * several runs. Run it against libgranular.a of two commits to compare.
 *
 *   cargo build --release -p granular-c
 *   cc -O2 -Iinclude examples/c/bench_handles.c target/release/libgranular.a \
 *      -lm -lpthread -ldl -o target/bench_handles && target/bench_handles
 */
#include "granular.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define RUNS 9

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void check(int st) {
    if (st != GR_OK && st < GR_ERROR_BASE) return; /* outcomes are fine here */
    if (st != GR_OK) {
        fprintf(stderr, "status %d: %s\n", st, gr_status_string(st));
        exit(1);
    }
}

int main(void) {
    GrScene *scene;
    GrSimulation *sim, *small;
    check(gr_scene_new_lattice(10000, 0.25, &scene));
    check(gr_scene_set_seed(scene, 1));
    check(gr_simulation_new(scene, &sim));
    gr_scene_destroy(scene);
    check(gr_scene_new_lattice(16, 0.25, &scene));
    check(gr_simulation_new(scene, &small));
    gr_scene_destroy(scene);
    const long steps = 2000000, reads = 20000000;
    double step_ns[RUNS], read_ns[RUNS], time_ns[RUNS], sink = 0.0;
    for (int r = 0; r < RUNS; r++) {
        double t0 = now();
        for (long i = 0; i < steps; i++) check(gr_step(sim, NULL, NULL, NULL));
        double t1 = now();
        for (long i = 0; i < reads; i++) {
            double e;
            gr_kinetic_energy(small, &e);
            sink += e;
        }
        double t2 = now();
        for (long i = 0; i < reads; i++) {
            double t;
            gr_time(sim, &t);
            sink += t;
        }
        double t3 = now();
        step_ns[r] = 1e9 * (t1 - t0) / steps;
        read_ns[r] = 1e9 * (t2 - t1) / reads;
        time_ns[r] = 1e9 * (t3 - t2) / reads;
    }
    qsort(step_ns, RUNS, sizeof(double), by_value);
    qsort(read_ns, RUNS, sizeof(double), by_value);
    qsort(time_ns, RUNS, sizeof(double), by_value);
    printf("call               median ns   min ns   max ns   (%d runs)\n", RUNS);
    printf("gr_step            %9.2f %8.2f %8.2f\n", step_ns[RUNS / 2], step_ns[0], step_ns[RUNS - 1]);
    printf("gr_kinetic_energy  %9.2f %8.2f %8.2f\n", read_ns[RUNS / 2], read_ns[0], read_ns[RUNS - 1]);
    printf("gr_time            %9.2f %8.2f %8.2f\n", time_ns[RUNS / 2], time_ns[0], time_ns[RUNS - 1]);
    gr_simulation_destroy(sim);
    gr_simulation_destroy(small);
    return sink == 42.0; /* keeps the reads */
}
