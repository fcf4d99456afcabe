/* One run of a sweep, its record and its checkpoint files; see run.h. */
#define _POSIX_C_SOURCE 200809L /* fsync, fileno, mkdir */

#include "run.h"

#include <errno.h>
#include <inttypes.h>
#include <mpi.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* First bytes of a run's checkpoint or result file (then the record's word count,
 * the record, and for a checkpoint the library's checkpoint bytes). Words are in
 * the machine's byte order: the files are read back on the same cluster. */
static const char MAGIC[8] = {'G', 'R', 'S', 'W', 'E', 'E', 'P', '1'};

const char RUN_CSV_HEADER[] =
    "run,realisation,density,r_m,seed,sample,target,status,n_col,time,tau,E_over_E0,M_1,M_2,"
    "M_3,hash\n";

size_t run_record_words(const Sweep *s) {
    return 2 + RUN_SAMPLE_WORDS * s->n_samples;
}

void run_die(const char *fmt, ...) {
    va_list ap;
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    fprintf(stderr, "sweep (rank %d): ", rank);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
    exit(1); /* not reached */
}

void run_check(int32_t status, const char *what) {
    char message[2048];
    size_t written = 0;
    if (status == GR_OK) {
        return;
    }
    if (gr_last_error_message(message, sizeof message, &written) != GR_OK) {
        message[0] = '\0';
    }
    run_die("%s: %s\n  %s", what, gr_status_string(status), message);
}

static uint64_t bits(double x) {
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static double real(uint64_t u) {
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* ---- files ---- */

static void path(const Sweep *s, uint64_t i, const char *ext, char *buf, size_t len) {
    if (snprintf(buf, len, "%s/run-%08" PRIu64 ".%s", s->checkpoint_dir, i, ext) >= (int)len) {
        run_die("checkpoint path too long in %s", s->checkpoint_dir);
    }
}

/* Writes head then body to `file` through a temporary file and a rename, so that a
 * job killed at any moment leaves either the old file or the whole new one. */
static void write_atomic(const char *file, const void *head, size_t head_len, const void *body,
                         size_t body_len) {
    char tmp[SWEEP_MAX_PATH + 32];
    FILE *f;
    snprintf(tmp, sizeof tmp, "%s.tmp", file);
    f = fopen(tmp, "wb");
    if (f == NULL || fwrite(head, 1, head_len, f) != head_len ||
        (body_len > 0 && fwrite(body, 1, body_len, f) != body_len) || fflush(f) != 0 ||
        fsync(fileno(f)) != 0 || fclose(f) != 0 || rename(tmp, file) != 0) {
        run_die("cannot write %s: %s", file, strerror(errno));
    }
}

unsigned char *run_read_file(const char *file, size_t *len) {
    FILE *f = fopen(file, "rb");
    unsigned char *buf = NULL;
    long size = -1;
    int saved;
    if (f == NULL) {
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) == 0 && (size = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (buf = malloc((size_t)size + 1)) != NULL &&
        fread(buf, 1, (size_t)size, f) == (size_t)size) {
        buf[size] = '\0';
        *len = (size_t)size;
        fclose(f);
        return buf;
    }
    saved = errno != 0 ? errno : EIO;
    free(buf);
    fclose(f);
    errno = saved;
    return NULL;
}

/* As run_read_file, aborting the job on any error but a missing file. */
static unsigned char *read_all(const char *file, size_t *len) {
    unsigned char *buf;
    errno = 0;
    buf = run_read_file(file, len);
    if (buf == NULL && errno != ENOENT) {
        run_die("cannot read %s: %s", file, strerror(errno));
    }
    return buf;
}

/* Stores a record (and checkpoint bytes, for a .ckpt file). */
static void save(const Sweep *s, const char *file, const uint64_t *record, const uint8_t *ckpt,
                 size_t ckpt_len) {
    size_t words = run_record_words(s);
    size_t head_len = sizeof MAGIC + (1 + words) * sizeof(uint64_t);
    unsigned char *head = malloc(head_len);
    uint64_t w = words;
    if (head == NULL) {
        run_die("out of memory");
    }
    memcpy(head, MAGIC, sizeof MAGIC);
    memcpy(head + sizeof MAGIC, &w, sizeof w);
    memcpy(head + sizeof MAGIC + sizeof w, record, words * sizeof(uint64_t));
    write_atomic(file, head, head_len, ckpt, ckpt_len);
    free(head);
}

/* Reads a file written by save() for run i: the record into `record`; returns the
 * buffer (free it) and the offset and length of the checkpoint bytes after the
 * record, or NULL if the file does not exist. */
static unsigned char *load(const Sweep *s, uint64_t i, const char *file, uint64_t *record,
                           size_t *ckpt_at, size_t *ckpt_len) {
    size_t words = run_record_words(s), len = 0;
    size_t head_len = sizeof MAGIC + (1 + words) * sizeof(uint64_t);
    unsigned char *buf = read_all(file, &len);
    uint64_t w = 0;
    if (buf == NULL) {
        return NULL;
    }
    if (len >= sizeof MAGIC + sizeof w) {
        memcpy(&w, buf + sizeof MAGIC, sizeof w);
    }
    if (len < head_len || memcmp(buf, MAGIC, sizeof MAGIC) != 0 || w != words) {
        run_die("%s is not a result of this sweep (bad header or size)", file);
    }
    memcpy(record, buf + sizeof MAGIC + sizeof w, words * sizeof(uint64_t));
    if (record[0] != i || record[1] > s->n_samples) {
        run_die("%s holds another run (%" PRIu64 ")", file, record[0]);
    }
    *ckpt_at = head_len;
    *ckpt_len = len - head_len;
    return buf;
}

void run_prepare_checkpoint_dir(const Sweep *s) {
    char key[SWEEP_MAX_PATH + 16], *want;
    size_t len = 0, n = sweep_describe(s, NULL, 0);
    unsigned char *have;
    if ((want = malloc(n + 1)) == NULL) {
        run_die("out of memory (%zu bytes)", n + 1);
    }
    sweep_describe(s, want, n + 1);
    if (mkdir(s->checkpoint_dir, 0777) != 0 && errno != EEXIST) {
        run_die("cannot create checkpoint_dir %s: %s", s->checkpoint_dir, strerror(errno));
    }
    snprintf(key, sizeof key, "%s/sweep.key", s->checkpoint_dir);
    have = read_all(key, &len);
    if (have == NULL) {
        write_atomic(key, want, n, NULL, 0);
    } else if (len != n || memcmp(have, want, len) != 0) {
        run_die("checkpoint_dir %s holds the runs of another sweep (see its sweep.key); "
                "use a new directory",
                s->checkpoint_dir);
    }
    free(have);
    free(want);
}

int run_load_done(const Sweep *s, uint64_t i, uint64_t *record) {
    char file[SWEEP_MAX_PATH + 32];
    size_t at = 0, extra = 0;
    unsigned char *buf;
    path(s, i, "done", file, sizeof file);
    buf = load(s, i, file, record, &at, &extra);
    if (buf == NULL) {
        return 0;
    }
    free(buf);
    if (extra != 0) {
        run_die("%s: trailing bytes", file);
    }
    return 1;
}

/* ---- the run ---- */

/* Run i's scene, thermalised for `thermalise` collisions per particle. */
static GrScene *scene_of(const Sweep *s, uint64_t i, double thermalise) {
    SweepRun run = sweep_run(s, i);
    GrScene *scene = NULL;
    run_check(gr_scene_new_lattice((size_t)s->n, run.density, &scene), "gr_scene_new_lattice");
    run_check(gr_scene_set_seed(scene, run.seed), "gr_scene_set_seed");
    run_check(gr_scene_set_thermalise(scene, thermalise), "gr_scene_set_thermalise");
    run_check(gr_scene_set_restitution(scene, GR_LAW_MOMENTUM_EXCHANGE, run.rm),
              "gr_scene_set_restitution");
    run_check(gr_scene_set_tc(scene, s->tc), "gr_scene_set_tc");
    return scene;
}

static GrSimulation *start(const Sweep *s, uint64_t i) {
    GrScene *scene = scene_of(s, i, s->thermalise);
    GrSimulation *sim = NULL;
    run_check(gr_simulation_new(scene, &sim), "gr_simulation_new");
    gr_scene_destroy(scene);
    return sim;
}

void run_validate(const Sweep *s) {
    size_t d;
    for (d = 0; d < s->n_density; d++) {
        /* The first run of each density, unthermalised: the library refuses what
         * the parser cannot judge (a lattice too dense to hold N disks, say). */
        uint64_t i = (uint64_t)d * s->n_rm * s->realisations;
        GrScene *scene = scene_of(s, i, 0.0);
        GrSimulation *sim = NULL;
        char what[128];
        snprintf(what, sizeof what, "density = %.17g cannot be simulated with n = %" PRIu64,
                 s->density[d], s->n);
        run_check(gr_simulation_new(scene, &sim), what);
        gr_scene_destroy(scene);
        gr_simulation_destroy(sim);
    }
}

/* Advances to `target` collisions since time zero, calling the poll hook every
 * poll_every collisions (chunking never changes the bits). Returns GR_OK or the
 * outcome that stopped the run early. */
static int32_t advance(Runner *r, GrSimulation *sim, uint64_t target) {
    uint64_t ncol = 0;
    run_check(gr_collisions(sim, &ncol), "gr_collisions");
    while (ncol < target) {
        uint64_t step = target - ncol;
        int32_t st;
        if (r->poll != NULL && r->poll_every > 0 && step > r->poll_every) {
            step = r->poll_every;
        }
        st = gr_advance_collisions(sim, step);
        if (st >= GR_ERROR_BASE) {
            run_check(st, "gr_advance_collisions");
        }
        if (st != GR_OK) {
            return st;
        }
        ncol += step;
        if (r->poll != NULL) {
            r->poll(r->poll_ctx);
        }
    }
    return GR_OK;
}

static void observe(GrSimulation *sim, int32_t status, uint64_t target, uint64_t *w) {
    GrClusters *clusters = NULL;
    double t, tau, e, e0, m[3];
    size_t written = 0;
    run_check(gr_collisions(sim, &w[RUN_W_NCOL]), "gr_collisions");
    run_check(gr_time(sim, &t), "gr_time");
    run_check(gr_observe_tau(sim, GR_TAU_INITIAL_ENERGY, &tau), "gr_observe_tau");
    run_check(gr_kinetic_energy(sim, &e), "gr_kinetic_energy");
    run_check(gr_initial_energy(sim, &e0), "gr_initial_energy");
    run_check(gr_clusters_new(sim, GR_DEFAULT_GAP, &clusters), "gr_clusters_new");
    run_check(gr_clusters_moments(clusters, 3, m, 3, &written), "gr_clusters_moments");
    gr_clusters_destroy(clusters);
    run_check(gr_state_hash(sim, &w[RUN_W_HASH]), "gr_state_hash");
    w[RUN_W_STATUS] = (uint64_t)status;
    w[RUN_W_TARGET] = target;
    w[RUN_W_TIME] = bits(t);
    w[RUN_W_TAU] = bits(tau);
    w[RUN_W_ENERGY] = bits(e / e0);
    w[RUN_W_M1] = bits(m[0]);
    w[RUN_W_M2] = bits(m[1]);
    w[RUN_W_M3] = bits(m[2]);
}

/* Restores run i from its checkpoint file, if there is one. */
static GrSimulation *resume(const Sweep *s, uint64_t i, uint64_t *record) {
    char file[SWEEP_MAX_PATH + 32];
    size_t at = 0, len = 0;
    GrSimulation *sim = NULL;
    unsigned char *buf;
    path(s, i, "ckpt", file, sizeof file);
    buf = load(s, i, file, record, &at, &len);
    if (buf == NULL) {
        return NULL;
    }
    run_check(gr_restore(buf + at, len, &sim), file);
    free(buf);
    return sim;
}

static void checkpoint(const Sweep *s, uint64_t i, const GrSimulation *sim,
                       const uint64_t *record) {
    char file[SWEEP_MAX_PATH + 32];
    size_t size = 0, written = 0;
    uint8_t *bytes;
    run_check(gr_checkpoint(sim, NULL, 0, &size), "gr_checkpoint (size query)");
    bytes = malloc(size);
    if (bytes == NULL) {
        run_die("out of memory for a checkpoint of %zu bytes", size);
    }
    run_check(gr_checkpoint(sim, bytes, size, &written), "gr_checkpoint");
    path(s, i, "ckpt", file, sizeof file);
    save(s, file, record, bytes, written);
    free(bytes);
}

static void finish(const Sweep *s, uint64_t i, const uint64_t *record) {
    char file[SWEEP_MAX_PATH + 32];
    path(s, i, "done", file, sizeof file);
    save(s, file, record, NULL, 0);
    path(s, i, "ckpt", file, sizeof file);
    if (remove(file) != 0 && errno != ENOENT) {
        run_die("cannot remove %s: %s", file, strerror(errno));
    }
}

void run_one(Runner *r, uint64_t i, uint64_t *record) {
    const Sweep *s = r->sweep;
    double t0 = MPI_Wtime();
    int keep = s->checkpoint_dir[0] != '\0';
    GrSimulation *sim = NULL;
    size_t k;

    memset(record, 0, run_record_words(s) * sizeof *record);
    record[0] = i;
    if (keep && (sim = resume(s, i, record)) != NULL) {
        r->resumed++;
    } else {
        sim = start(s, i);
    }
    for (k = (size_t)record[1]; k < s->n_samples; k++) {
        int32_t st = advance(r, sim, s->samples[k]);
        int last = st != GR_OK || k + 1 == s->n_samples;
        observe(sim, st, s->samples[k], record + 2 + RUN_SAMPLE_WORDS * k);
        record[1] = k + 1;
        r->samples++;
        if (keep && last) {
            finish(s, i, record);
        } else if (keep) {
            checkpoint(s, i, sim, record);
        }
        if (r->stop_after > 0 && r->samples == r->stop_after) {
            /* --stop-after: a kill, for testing restarts; the files are consistent. */
            fprintf(stderr, "sweep: stopping the job after %" PRIu64 " sample points (--stop-after)\n",
                    r->samples);
            MPI_Abort(MPI_COMM_WORLD, 3);
        }
        if (last) {
            break;
        }
    }
    gr_simulation_destroy(sim);
    r->runs++;
    r->busy += MPI_Wtime() - t0;
}

static const char *status_name(uint64_t status) {
    switch (status) {
    case GR_OK:
        return "ok";
    case GR_COLLAPSE:
        return "collapse";
    case GR_NO_COLLISIONS:
        return "no_collisions";
    case GR_STALLED:
        return "stalled";
    default:
        return "other";
    }
}

void run_print_csv(FILE *f, const Sweep *s, const uint64_t *record) {
    SweepRun run = sweep_run(s, record[0]);
    uint64_t k;
    for (k = 0; k < record[1]; k++) {
        const uint64_t *w = record + 2 + RUN_SAMPLE_WORDS * k;
        fprintf(f,
                "%" PRIu64 ",%" PRIu64 ",%.17g,%.17g,%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%s,%" PRIu64
                ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%016" PRIx64 "\n",
                run.index, run.realisation, run.density, run.rm, run.seed, k, w[RUN_W_TARGET],
                status_name(w[RUN_W_STATUS]), w[RUN_W_NCOL], real(w[RUN_W_TIME]),
                real(w[RUN_W_TAU]), real(w[RUN_W_ENERGY]), real(w[RUN_W_M1]), real(w[RUN_W_M2]),
                real(w[RUN_W_M3]), w[RUN_W_HASH]);
    }
}
