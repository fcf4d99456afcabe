/*
 * The sweep description: a small key = value text file (format in README.md here),
 * parsed and validated into a Sweep, and the fixed map from a run's index to its
 * parameters and seed. Everything here is plain C99 and independent of MPI, so
 * every rank derives the same runs from the same text.
 */
#ifndef SWEEP_FILE_H
#define SWEEP_FILE_H

#include <stddef.h>
#include <stdint.h>

#define SWEEP_MAX_VALUES 256   /* densities, r_M values */
#define SWEEP_MAX_SAMPLES 1024 /* sample points per run */
#define SWEEP_MAX_RUNS 100000000u
#define SWEEP_MAX_PATH 1024
#define SWEEP_MAX_DISKS ((1u << 28) - 2) /* the library's limit (granular::MAX_DISKS) */

typedef struct {
    uint64_t n;                       /* disks per run */
    double density[SWEEP_MAX_VALUES]; /* reduced densities rho* */
    size_t n_density;
    double rm[SWEEP_MAX_VALUES]; /* momentum-exchange restitution r_M */
    size_t n_rm;
    uint64_t realisations;
    uint64_t collisions; /* collisions after thermalisation */
    /* Cumulative collision counts at which a run is observed: strictly increasing,
     * the last one equal to `collisions`. */
    uint64_t samples[SWEEP_MAX_SAMPLES];
    size_t n_samples;
    double thermalise; /* elastic collisions per particle before time zero */
    double tc;         /* TC model duration, 0 = off */
    uint64_t seed;     /* base seed; run i uses sweep_seed(seed, i) */
    char checkpoint_dir[SWEEP_MAX_PATH]; /* "" = no checkpoints */
} Sweep;

/* One run of a sweep. */
typedef struct {
    uint64_t index;
    double density;
    double rm;
    uint64_t realisation;
    uint64_t seed;
} SweepRun;

/* Parses `text` (the contents of the file `name`, used in messages). Returns 0, or
 * -1 with a message "name:line: key `k`: ..." in `err`. */
int sweep_parse(const char *text, const char *name, Sweep *out, char *err, size_t err_len);

/* Number of runs: densities x r_M values x realisations. */
uint64_t sweep_runs(const Sweep *s);

/* Run i: i = (density_index * n_rm + rm_index) * realisations + realisation. */
SweepRun sweep_run(const Sweep *s, uint64_t i);

/* The seed of run i: splitmix64(base + i), wrapping arithmetic. Never the rank. */
uint64_t sweep_seed(uint64_t base, uint64_t i);

/* Writes a canonical description of what the runs compute (every key except
 * checkpoint_dir, floats bit-exact, and the library's version) into buf, at most
 * len bytes with the NUL, as snprintf does; returns its full length (so
 * sweep_describe(s, NULL, 0) sizes the buffer). Two sweeps with the same
 * description give the same results. */
size_t sweep_describe(const Sweep *s, char *buf, size_t len);

#endif
