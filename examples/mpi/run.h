/*
 * One run of a sweep: build its scene, advance it from sample point to sample
 * point, observe it there, checkpoint it; and its fixed-size result record, which
 * is what travels between ranks, what the per-run files hold and what becomes the
 * run's CSV rows.
 *
 * A record is an array of uint64_t words (doubles by their bits), so that MPI can
 * move it as MPI_UINT64_T on any cluster:
 *   word 0           the run's index
 *   word 1           the number of sample points reached (fewer than the sweep's
 *                    when the run stopped early, e.g. at an inelastic collapse)
 *   then RUN_SAMPLE_WORDS words per sample point (RUN_W_* below).
 */
#ifndef RUN_H
#define RUN_H

#include "sweep_file.h"

#include <granular.h>
#include <stdint.h>
#include <stdio.h>

enum {
    RUN_W_STATUS, /* GR_OK, or the outcome that stopped the run (GR_COLLAPSE, ...) */
    RUN_W_TARGET, /* the sample point: cumulative collisions aimed at */
    RUN_W_NCOL,   /* collisions reached (below the target if the run stopped) */
    RUN_W_TIME,
    RUN_W_TAU,    /* t / t_aver, GR_TAU_INITIAL_ENERGY */
    RUN_W_ENERGY, /* E / E0 */
    RUN_W_M1,     /* cluster moments M_1..M_3, bond gap GR_DEFAULT_GAP */
    RUN_W_M2,
    RUN_W_M3,
    RUN_W_HASH, /* gr_state_hash */
    RUN_SAMPLE_WORDS
};

/* Words in a record of this sweep. */
size_t run_record_words(const Sweep *s);

/* How a rank runs its share, and its tallies. */
typedef struct {
    const Sweep *sweep;
    uint64_t stop_after; /* abort the job after this rank's K-th sample point (0 = never) */
    uint64_t poll_every; /* collisions between calls of poll, when poll is set */
    void (*poll)(void *ctx);
    void *poll_ctx;
    uint64_t runs, resumed, samples; /* done by this rank in this job */
    double busy;                     /* seconds in run_one */
} Runner;

/* Computes run i into record (run_record_words words), resuming it from its
 * checkpoint if the sweep has a checkpoint_dir holding one. */
void run_one(Runner *r, uint64_t i, uint64_t *record);

/* Creates the checkpoint directory if needed and checks that it belongs to this
 * sweep (its sweep.key file); aborts the job if it holds another sweep's runs. */
void run_prepare_checkpoint_dir(const Sweep *s);

/* Rank 0, before any work is handed out: builds each density's scene once, so that
 * a value the library refuses stops the job at start, not part-way through it. */
void run_validate(const Sweep *s);

/* Reads the result file of a finished run i into record: 1 if there is one, 0 if
 * not. */
int run_load_done(const Sweep *s, uint64_t i, uint64_t *record);

/* The CSV header line, and a run's rows (one per sample point reached). */
extern const char RUN_CSV_HEADER[];
void run_print_csv(FILE *f, const Sweep *s, const uint64_t *record);

/* Reads a whole file into a malloc'd buffer with a NUL after its `*len` bytes;
 * NULL (errno set) on error. */
unsigned char *run_read_file(const char *file, size_t *len);

/* Aborts the whole job (MPI_Abort) after printing the message with the rank. */
void run_die(const char *fmt, ...);

/* Aborts the job with the library's message unless status is GR_OK. */
void run_check(int32_t status, const char *what);

#endif
