/* Parsing and validation of sweep files; see sweep_file.h and README.md here. */
#include "sweep_file.h"

#include <granular.h>

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
    K_N,
    K_DENSITY,
    K_RM,
    K_REALISATIONS,
    K_COLLISIONS,
    K_SAMPLES,
    K_SAMPLE_EVERY,
    K_THERMALISE,
    K_TC,
    K_SEED,
    K_CHECKPOINT_DIR,
    K_COUNT
};

static const char *const KEYS[K_COUNT] = {
    "n",          "density",      "rm",         "realisations", "collisions",    "samples",
    "sample_every", "thermalise", "tc",         "seed",         "checkpoint_dir"};

/* Where a message goes, and the line and key it is about. */
typedef struct {
    const char *name;
    char *buf;
    size_t len;
    int line;
    const char *key;
} Err;

static int fail(const Err *e, const char *fmt, ...) {
    va_list ap;
    int k = 0;
    if (e->line > 0) {
        k = snprintf(e->buf, e->len, "%s:%d: ", e->name, e->line);
    } else {
        k = snprintf(e->buf, e->len, "%s: ", e->name);
    }
    if (e->key != NULL && k >= 0 && (size_t)k < e->len) {
        k += snprintf(e->buf + k, e->len - k, "key `%s`: ", e->key);
    }
    if (k >= 0 && (size_t)k < e->len) {
        va_start(ap, fmt);
        vsnprintf(e->buf + k, e->len - k, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* Splits a value into tokens separated by blanks or commas (in place). */
static size_t tokens(char *value, char **tok, size_t max) {
    size_t n = 0;
    char *p = value;
    for (;;) {
        while (*p == ',' || isspace((unsigned char)*p)) {
            p++;
        }
        if (*p == '\0') {
            return n;
        }
        if (n < max) {
            tok[n] = p;
        }
        n++;
        while (*p != '\0' && *p != ',' && !isspace((unsigned char)*p)) {
            p++;
        }
        if (*p != '\0') {
            *p++ = '\0';
        }
    }
}

static int parse_u64(const char *t, uint64_t *v) {
    char *end;
    const char *p;
    for (p = t; *p != '\0'; p++) {
        if (!isdigit((unsigned char)*p)) {
            return -1; /* strtoull would accept "-1" and " 1" */
        }
    }
    errno = 0;
    *v = strtoull(t, &end, 10);
    return (p == t || *end != '\0' || errno == ERANGE) ? -1 : 0;
}

static int parse_double(const char *t, double *v) {
    char *end;
    errno = 0;
    *v = strtod(t, &end);
    return (end == t || *end != '\0' || errno == ERANGE || !isfinite(*v)) ? -1 : 0;
}

/* Reads 1..max numbers (exactly one when max == 1) of the given kind. */
static int numbers(const Err *e, char *value, size_t max, double *d, uint64_t *u, size_t *count) {
    char *tok[SWEEP_MAX_SAMPLES];
    size_t n = tokens(value, tok, SWEEP_MAX_SAMPLES), i;
    if (n == 0) {
        return fail(e, "no value");
    }
    if (n > max) {
        return max == 1 ? fail(e, "one value expected, got %zu", n)
                        : fail(e, "at most %zu values, got %zu", max, n);
    }
    for (i = 0; i < n; i++) {
        if (d != NULL && parse_double(tok[i], &d[i]) != 0) {
            return fail(e, "`%s` is not a finite number", tok[i]);
        }
        if (u != NULL && parse_u64(tok[i], &u[i]) != 0) {
            return fail(e, "`%s` is not an integer in [0, 2^64)", tok[i]);
        }
    }
    *count = n;
    return 0;
}

/* Checks lo <= v <= hi (lo < v when lo_open) for n values. */
static int in_range(const Err *e, const double *v, size_t n, double lo, int lo_open, double hi,
                    const char *what) {
    size_t i;
    for (i = 0; i < n; i++) {
        if (!(lo_open ? v[i] > lo : v[i] >= lo) || !(v[i] <= hi)) {
            return fail(e, "%.17g is out of range (%s)", v[i], what);
        }
    }
    return 0;
}

static int set_key(Sweep *s, int k, char *value, const Err *e, uint64_t *sample_every) {
    size_t n = 0;
    uint64_t u = 0;
    switch (k) {
    case K_N:
    case K_REALISATIONS:
    case K_COLLISIONS:
    case K_SAMPLE_EVERY:
    case K_SEED:
        if (numbers(e, value, 1, NULL, &u, &n) != 0) {
            return -1;
        }
        if (k != K_SEED && u == 0) {
            return fail(e, "must be at least 1");
        }
        if (k == K_N && u > SWEEP_MAX_DISKS) {
            return fail(e, "%" PRIu64 " disks: at most %" PRIu64, u, (uint64_t)SWEEP_MAX_DISKS);
        }
        if (k == K_N) {
            s->n = u;
        } else if (k == K_REALISATIONS) {
            s->realisations = u;
        } else if (k == K_COLLISIONS) {
            s->collisions = u;
        } else if (k == K_SAMPLE_EVERY) {
            *sample_every = u;
        } else {
            s->seed = u;
        }
        return 0;
    case K_DENSITY:
        if (numbers(e, value, SWEEP_MAX_VALUES, s->density, NULL, &s->n_density) != 0) {
            return -1;
        }
        return in_range(e, s->density, s->n_density, 0.0, 1, HUGE_VAL, "> 0");
    case K_RM:
        if (numbers(e, value, SWEEP_MAX_VALUES, s->rm, NULL, &s->n_rm) != 0) {
            return -1;
        }
        return in_range(e, s->rm, s->n_rm, 0.5, 0, 1.0, "0.5 <= r_M <= 1");
    case K_SAMPLES:
        return numbers(e, value, SWEEP_MAX_SAMPLES, NULL, s->samples, &s->n_samples);
    case K_THERMALISE:
    case K_TC:
        if (numbers(e, value, 1, k == K_TC ? &s->tc : &s->thermalise, NULL, &n) != 0) {
            return -1;
        }
        return in_range(e, k == K_TC ? &s->tc : &s->thermalise, 1, 0.0, 0, HUGE_VAL, ">= 0");
    default: /* K_CHECKPOINT_DIR: the rest of the line, a path */
        if (value[0] == '\0') {
            return fail(e, "no value");
        }
        if (strlen(value) >= sizeof s->checkpoint_dir) {
            return fail(e, "path longer than %d bytes", SWEEP_MAX_PATH - 1);
        }
        strcpy(s->checkpoint_dir, value);
        return 0;
    }
}

/* The sample points, once every key is read: from `samples`, or every
 * `sample_every` collisions; `collisions` is always the last one. */
static int finish_samples(Sweep *s, const int *line, uint64_t every, Err *e) {
    size_t i;
    e->line = line[K_SAMPLES];
    e->key = KEYS[K_SAMPLES];
    if (line[K_SAMPLES] > 0 && line[K_SAMPLE_EVERY] > 0) {
        return fail(e, "give either `samples` or `sample_every` (line %d), not both",
                    line[K_SAMPLE_EVERY]);
    }
    for (i = 0; i < s->n_samples; i++) {
        if (i > 0 && s->samples[i] <= s->samples[i - 1]) {
            return fail(e, "sample points must increase (%" PRIu64 " after %" PRIu64 ")",
                        s->samples[i], s->samples[i - 1]);
        }
        if (s->samples[i] > s->collisions) {
            return fail(e, "sample point %" PRIu64 " is beyond collisions = %" PRIu64,
                        s->samples[i], s->collisions);
        }
    }
    if (every > 0) {
        e->line = line[K_SAMPLE_EVERY];
        e->key = KEYS[K_SAMPLE_EVERY];
        uint64_t m = s->collisions / every; /* the multiples of every up to collisions */
        if (m > SWEEP_MAX_SAMPLES || (m == SWEEP_MAX_SAMPLES && s->collisions % every != 0)) {
            return fail(e, "more than %d sample points", SWEEP_MAX_SAMPLES);
        }
        for (i = 0; i < m; i++) { /* (i + 1) * every <= collisions: no overflow */
            s->samples[i] = (uint64_t)(i + 1) * every;
        }
        s->n_samples = (size_t)m;
    }
    if (s->n_samples == 0 || s->samples[s->n_samples - 1] != s->collisions) {
        if (s->n_samples == SWEEP_MAX_SAMPLES) {
            return fail(e, "more than %d sample points with collisions = %" PRIu64 " added",
                        SWEEP_MAX_SAMPLES, s->collisions);
        }
        s->samples[s->n_samples++] = s->collisions;
    }
    return 0;
}

static char *trim(char *p) {
    char *end;
    while (isspace((unsigned char)*p)) {
        p++;
    }
    end = p + strlen(p);
    while (end > p && isspace((unsigned char)end[-1])) {
        *--end = '\0';
    }
    return p;
}

int sweep_parse(const char *text, const char *name, Sweep *out, char *err, size_t err_len) {
    static const int required[] = {K_N, K_DENSITY, K_RM, K_REALISATIONS, K_COLLISIONS};
    int line[K_COUNT] = {0};
    uint64_t every = 0;
    Err e;
    char buf[8192];
    const char *p = text;
    int number = 0, k;
    size_t i;

    memset(out, 0, sizeof *out);
    e.name = name;
    e.buf = err;
    e.len = err_len;
    while (*p != '\0') {
        const char *nl = strchr(p, '\n');
        size_t len = nl != NULL ? (size_t)(nl - p) : strlen(p);
        char *key, *value, *eq, *hash;
        number++;
        e.line = number;
        e.key = NULL;
        if (len >= sizeof buf) {
            return fail(&e, "line longer than %zu bytes", sizeof buf - 1);
        }
        memcpy(buf, p, len);
        buf[len] = '\0';
        p += nl != NULL ? len + 1 : len;
        if ((hash = strchr(buf, '#')) != NULL) {
            *hash = '\0'; /* a comment */
        }
        key = trim(buf);
        if (*key == '\0') {
            continue;
        }
        if ((eq = strchr(key, '=')) == NULL) {
            return fail(&e, "expected `key = value`, got `%s`", key);
        }
        *eq = '\0';
        key = trim(key);
        value = trim(eq + 1);
        for (k = 0; k < K_COUNT && strcmp(key, KEYS[k]) != 0; k++) {
        }
        if (k == K_COUNT) {
            return fail(&e, "unknown key `%s` (known: n, density, rm, realisations, "
                            "collisions, samples, sample_every, thermalise, tc, seed, "
                            "checkpoint_dir)",
                        key);
        }
        e.key = KEYS[k];
        if (line[k] > 0) {
            return fail(&e, "given twice (first on line %d)", line[k]);
        }
        line[k] = number;
        if (set_key(out, k, value, &e, &every) != 0) {
            return -1;
        }
    }
    e.line = 0;
    for (i = 0; i < sizeof required / sizeof required[0]; i++) {
        if (line[required[i]] == 0) {
            e.key = KEYS[required[i]];
            return fail(&e, "missing (required keys: n, density, rm, realisations, collisions)");
        }
    }
    if (finish_samples(out, line, every, &e) != 0) {
        return -1;
    }
    e.line = line[K_REALISATIONS];
    e.key = KEYS[K_REALISATIONS];
    if (out->realisations > SWEEP_MAX_RUNS / (out->n_density * out->n_rm)) {
        return fail(&e, "more than %u runs in all", SWEEP_MAX_RUNS);
    }
    return 0;
}

uint64_t sweep_runs(const Sweep *s) {
    return (uint64_t)s->n_density * s->n_rm * s->realisations;
}

SweepRun sweep_run(const Sweep *s, uint64_t i) {
    SweepRun r;
    uint64_t per_density = (uint64_t)s->n_rm * s->realisations;
    r.index = i;
    r.density = s->density[i / per_density];
    r.rm = s->rm[i % per_density / s->realisations];
    r.realisation = i % s->realisations;
    r.seed = sweep_seed(s->seed, i);
    return r;
}

uint64_t sweep_seed(uint64_t base, uint64_t i) {
    uint64_t z = base + i + UINT64_C(0x9E3779B97F4A7C15);
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

size_t sweep_describe(const Sweep *s, char *buf, size_t len) {
    size_t k = 0, i;
    int w;
    /* snprintf's convention: count everything, write what fits. */
#define PUT(...)                                                                   \
    do {                                                                           \
        w = snprintf(k < len ? buf + k : NULL, k < len ? len - k : 0, __VA_ARGS__); \
        k += w > 0 ? (size_t)w : 0;                                                \
    } while (0)
    PUT("n = %" PRIu64 "\ndensity =", s->n);
    for (i = 0; i < s->n_density; i++) {
        PUT(" %.17g", s->density[i]);
    }
    PUT("\nrm =");
    for (i = 0; i < s->n_rm; i++) {
        PUT(" %.17g", s->rm[i]);
    }
    PUT("\nrealisations = %" PRIu64 "\ncollisions = %" PRIu64 "\nsamples =", s->realisations,
        s->collisions);
    for (i = 0; i < s->n_samples; i++) {
        PUT(" %" PRIu64, s->samples[i]);
    }
    PUT("\nthermalise = %.17g\ntc = %.17g\nseed = %" PRIu64 "\n", s->thermalise, s->tc, s->seed);
    /* Results of another library version may have other bits: never mix them. */
    PUT("libgranular = %s (ABI %u)\n", gr_version(), (unsigned)gr_abi_version());
#undef PUT
    return k;
}
