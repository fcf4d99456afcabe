/*
 * sweep: many independent libgranular runs over MPI (restitution sweeps and
 * realisations), gathered into one CSV on rank 0.
 *
 *   mpirun -n P sweep [--timing FILE] [--stop-after K] [--dispatch-only] SWEEP OUT.csv
 *
 *   SWEEP            the sweep description (key = value lines; README.md here)
 *   OUT.csv          the results, one row per run and sample point, in run order;
 *                    the same bytes whatever P, the order runs finish in, and
 *                    whether the job was killed and restarted
 *   --timing FILE    each rank's runs, samples, busy and wall seconds, as CSV
 *                    (stderr gets the same table)
 *   --stop-after K   abort the job after some rank's K-th sample point, like a kill
 *                    (for testing restarts from checkpoint_dir)
 *   --dispatch-only  with P >= 2, rank 0 only hands out work (see below)
 *
 * Work is handed out dynamically, one run at a time, because runs differ a lot in
 * cost (a collapse ends one early, clusters slow another). Rank 0 holds the queue:
 * a worker sends its last result (or an empty request) and gets the next run's
 * index, or "stop". By default rank 0 also computes, serving requests between
 * chunks of POLL_COLLISIONS collisions of its own run: on a small allocation a
 * dispatcher alone would leave a core idle (or, oversubscribed, busy-poll one),
 * and a request mostly waits one chunk (~1-3 ms), against runs of seconds; but
 * while rank 0 builds, thermalises, restores or checkpoints a run it polls nothing
 * (every worker gets its first run before rank 0 starts one). With many ranks, or
 * long thermalisations, --dispatch-only keeps rank 0 responsive instead.
 *
 * Seeds come from the run's index (sweep_file.h), records are written to the CSV
 * sorted by index, and chunking never changes the library's bits: hence the same
 * CSV for any P.
 */
#include "run.h"
#include "sweep_file.h"

#include <inttypes.h>
#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#define TAG_RESULT 1 /* worker -> rank 0: a record, or a request (word 0 NO_RUN) */
#define TAG_WORK 2   /* rank 0 -> worker: a run index, or NO_RUN to stop */
#define NO_RUN UINT64_MAX
#define POLL_COLLISIONS 2000
#define MAX_SWEEP_FILE (1 << 20) /* a sweep file is a few lines */

/* The work queue on rank 0. */
typedef struct {
    const Sweep *sweep;
    size_t words;      /* per record */
    uint64_t *records; /* every run's, by index */
    uint64_t *pending; /* runs to compute, in index order */
    uint64_t n_pending, next;
    int active; /* workers not yet told to stop */
    uint64_t *msg;
} Queue;

static int take(Queue *q, uint64_t *i) {
    if (q->next == q->n_pending) {
        return 0;
    }
    *i = q->pending[q->next++];
    return 1;
}

/* Answers one request (blocking) or all waiting ones (not blocking). */
static void serve(Queue *q, int blocking) {
    for (;;) {
        MPI_Status st;
        int flag = 1;
        uint64_t reply;
        if (!blocking) {
            MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &st);
            if (!flag) {
                return;
            }
        }
        MPI_Recv(q->msg, (int)q->words, MPI_UINT64_T, blocking ? MPI_ANY_SOURCE : st.MPI_SOURCE,
                 TAG_RESULT, MPI_COMM_WORLD, &st);
        if (q->msg[0] != NO_RUN) {
            if (q->msg[0] >= sweep_runs(q->sweep)) {
                run_die("rank %d sent a result for run %" PRIu64, st.MPI_SOURCE, q->msg[0]);
            }
            memcpy(q->records + q->msg[0] * q->words, q->msg, q->words * sizeof *q->msg);
        }
        if (!take(q, &reply)) {
            reply = NO_RUN;
            q->active--;
        }
        MPI_Send(&reply, 1, MPI_UINT64_T, st.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
        if (blocking) {
            return;
        }
    }
}

static void poll_queue(void *q) {
    serve(q, 0);
}

static void *alloc(size_t n, size_t size) {
    void *p = calloc(n > 0 ? n : 1, size);
    if (p == NULL) {
        run_die("out of memory (%zu x %zu bytes)", n, size);
    }
    return p;
}

/* Rank 0: reads back finished runs, hands out the rest (computing some itself
 * unless dispatch_only), and returns every run's record. */
static uint64_t *lead(const Sweep *s, Runner *r, int ranks, int dispatch_only,
                      uint64_t *read_back) {
    Queue q;
    uint64_t n = sweep_runs(s), i;
    int k;
    q.sweep = s;
    q.words = run_record_words(s);
    q.records = alloc(n * q.words, sizeof(uint64_t));
    q.pending = alloc(n, sizeof(uint64_t));
    q.msg = alloc(q.words, sizeof(uint64_t));
    q.n_pending = q.next = 0;
    q.active = ranks - 1;
    *read_back = 0;
    run_validate(s);
    for (i = 0; i < n; i++) {
        q.records[i * q.words] = NO_RUN; /* "no result yet", whatever the run */
    }
    if (s->checkpoint_dir[0] != '\0') {
        run_prepare_checkpoint_dir(s);
    }
    for (i = 0; i < n; i++) {
        uint64_t *rec = q.records + i * q.words;
        if (s->checkpoint_dir[0] != '\0' && run_load_done(s, i, rec)) {
            (*read_back)++;
        } else {
            q.pending[q.n_pending++] = i;
        }
    }
    if (ranks > 1) {
        r->poll = poll_queue;
        r->poll_ctx = &q;
        r->poll_every = POLL_COLLISIONS;
    }
    /* Every worker's first request, before rank 0 starts a run of its own: building
     * and thermalising a scene polls nothing, and would keep them all waiting. */
    for (k = 1; k < ranks; k++) {
        serve(&q, 1);
    }
    for (;;) {
        serve(&q, 0);
        if ((ranks == 1 || !dispatch_only) && take(&q, &i)) {
            run_one(r, i, q.records + i * q.words);
        } else if (q.active > 0) {
            serve(&q, 1);
        } else {
            break;
        }
    }
    free(q.pending);
    free(q.msg);
    return q.records;
}

/* Any other rank: asks for runs until told to stop. */
static void work(const Sweep *s, Runner *r) {
    size_t words = run_record_words(s);
    uint64_t *rec = alloc(words, sizeof(uint64_t));
    uint64_t i;
    rec[0] = NO_RUN;
    MPI_Send(rec, 1, MPI_UINT64_T, 0, TAG_RESULT, MPI_COMM_WORLD);
    for (;;) {
        MPI_Recv(&i, 1, MPI_UINT64_T, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (i == NO_RUN) {
            break;
        }
        run_one(r, i, rec);
        MPI_Send(rec, (int)words, MPI_UINT64_T, 0, TAG_RESULT, MPI_COMM_WORLD);
    }
    free(rec);
}

/* Writes the CSV through a temporary file, so a partial one never looks finished. */
static void write_csv(const char *out, const Sweep *s, const uint64_t *records) {
    char tmp[4096];
    size_t words = run_record_words(s);
    uint64_t i;
    FILE *f;
    if (snprintf(tmp, sizeof tmp, "%s.tmp", out) >= (int)sizeof tmp) {
        run_die("output path too long: %s", out);
    }
    if ((f = fopen(tmp, "w")) == NULL) {
        run_die("cannot write %s", tmp);
    }
    fputs(RUN_CSV_HEADER, f);
    for (i = 0; i < sweep_runs(s); i++) {
        if (records[i * words] != i) {
            run_die("run %" PRIu64 " has no result", i);
        }
        run_print_csv(f, s, records + i * words);
    }
    if (ferror(f) || fclose(f) != 0 || rename(tmp, out) != 0) {
        run_die("cannot write %s", out);
    }
}

/* Gathers every rank's tallies and prints them (stderr, and the --timing file). */
static void report(const Runner *r, double wall, int rank, int ranks, uint64_t read_back,
                   const char *timing) {
    double mine[5], *all = NULL;
    int k;
    mine[0] = (double)r->runs;
    mine[1] = (double)r->resumed;
    mine[2] = (double)r->samples;
    mine[3] = r->busy;
    mine[4] = wall;
    if (rank == 0) {
        all = alloc((size_t)ranks * 5, sizeof(double));
    }
    MPI_Gather(mine, 5, MPI_DOUBLE, all, 5, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (rank != 0) {
        return;
    }
    fprintf(stderr, "sweep: %.3f s wall on %d ranks; %" PRIu64 " finished runs read back\n", wall,
            ranks, read_back);
    fprintf(stderr, "rank   runs resumed samples   busy_s   wall_s\n");
    for (k = 0; k < ranks; k++) {
        double *t = all + 5 * k;
        fprintf(stderr, "%4d %6.0f %7.0f %7.0f %8.3f %8.3f\n", k, t[0], t[1], t[2], t[3], t[4]);
    }
    if (timing != NULL) {
        FILE *f = fopen(timing, "w");
        if (f == NULL) {
            run_die("cannot write %s", timing);
        }
        fprintf(f, "rank,runs,resumed,read_back,samples,busy_s,wall_s\n");
        for (k = 0; k < ranks; k++) {
            double *t = all + 5 * k;
            fprintf(f, "%d,%.0f,%.0f,%" PRIu64 ",%.0f,%.6f,%.6f\n", k, t[0], t[1],
                    k == 0 ? read_back : 0, t[2], t[3], t[4]);
        }
        if (ferror(f) || fclose(f) != 0) {
            run_die("cannot write %s", timing);
        }
    }
    free(all);
}

/* Rank 0 reads the sweep file and broadcasts it; every rank parses the same text.
 * Returns 0, or -1 after rank 0 printed why. */
static int load_sweep(const char *file, Sweep *s, int rank) {
    char err[1024];
    char *text = NULL;
    size_t len = 0;
    long long n = -1;
    int ok;
    if (rank == 0) {
        text = (char *)run_read_file(file, &len);
        if (text == NULL) {
            fprintf(stderr, "sweep: cannot read %s\n", file);
        } else if (strlen(text) != len) {
            fprintf(stderr, "sweep: %s contains a NUL byte\n", file);
        } else if (len > MAX_SWEEP_FILE) {
            fprintf(stderr, "sweep: %s is larger than %d bytes\n", file, MAX_SWEEP_FILE);
        } else {
            n = (long long)len;
        }
    }
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    if (n < 0) {
        free(text);
        return -1;
    }
    if (rank != 0) {
        text = alloc((size_t)n + 1, 1);
    }
    MPI_Bcast(text, (int)n + 1, MPI_CHAR, 0, MPI_COMM_WORLD);
    ok = sweep_parse(text, file, s, err, sizeof err) == 0;
    if (!ok && rank == 0) {
        fprintf(stderr, "sweep: %s\n", err);
    }
    free(text);
    return ok ? 0 : -1;
}

int main(int argc, char **argv) {
    static Sweep sweep; /* large: not on the stack */
    const char *timing = NULL, *files[2] = {NULL, NULL};
    Runner r;
    int rank, ranks, dispatch_only = 0, nfiles = 0, i, bad = 0;
    uint64_t read_back = 0, *records = NULL;
    double t0;

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    memset(&r, 0, sizeof r);
    for (i = 1; i < argc && !bad; i++) {
        char *end = NULL;
        if (strcmp(argv[i], "--timing") == 0 && i + 1 < argc) {
            timing = argv[++i];
        } else if (strcmp(argv[i], "--stop-after") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            r.stop_after = strtoull(v, &end, 10);
            bad = *v < '0' || *v > '9' || *end != '\0' || r.stop_after == 0;
        } else if (strcmp(argv[i], "--dispatch-only") == 0) {
            dispatch_only = 1;
        } else if (argv[i][0] != '-' && nfiles < 2) {
            files[nfiles++] = argv[i];
        } else {
            bad = 1;
        }
    }
    if (bad || nfiles != 2) {
        if (rank == 0) {
            fprintf(stderr, "usage: %s [--timing FILE] [--stop-after K] [--dispatch-only] "
                            "SWEEP OUT.csv\n",
                    argv[0]);
        }
        MPI_Finalize();
        return 2;
    }
    if (load_sweep(files[0], &sweep, rank) != 0) {
        MPI_Finalize();
        return 2;
    }
    run_check(gr_check_abi(GR_ABI_VERSION), "gr_check_abi");
    r.sweep = &sweep;

    MPI_Barrier(MPI_COMM_WORLD);
    t0 = MPI_Wtime();
    if (rank == 0) {
        records = lead(&sweep, &r, ranks, dispatch_only, &read_back);
        write_csv(files[1], &sweep, records);
        free(records);
    } else {
        work(&sweep, &r);
    }
    report(&r, MPI_Wtime() - t0, rank, ranks, read_back, timing);
    MPI_Finalize();
    return 0;
}
