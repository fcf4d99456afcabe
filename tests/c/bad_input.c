/*
 * Bad input over the C ABI: every entry point with NULL handles and arrays, NaN and
 * infinite values, negative and zero sizes, r outside [0, 1], r_M < 0.5, overlapping
 * disks, buffers one element too small, truncated and bit-flipped checkpoints, and
 * an ABI-version mismatch. Each call must return its documented status with a
 * non-empty message, nothing may crash, and the handles must stay usable (their
 * state unchanged by refused calls). Run by tests/abi_hosts.rs, also under valgrind.
 *
 * Prints one line per failed check and "bad_input: N passed, M failed"; exits 1 if
 * any check failed.
 */
#include <granular.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int passed = 0, failed = 0;

/* The calling thread's last error message (static buffer). */
static const char *message(void) {
    static char buf[1024];
    size_t written = 0;
    if (gr_last_error_message(buf, sizeof buf, &written) != GR_OK) {
        snprintf(buf, sizeof buf, "<gr_last_error_message failed>");
    }
    return buf;
}

static void expect_at(int32_t got, int32_t want, const char *call, int line) {
    const char *m = message();
    int ok = got == want;
    if (ok && want != GR_OK && m[0] == '\0') {
        ok = 0; /* every status other than GR_OK comes with a message */
    }
    if (ok && want == GR_OK && m[0] != '\0') {
        ok = 0; /* a successful call clears the message */
    }
    if (ok) {
        passed++;
    } else {
        failed++;
        printf("FAIL line %d: %s\n  returned %d (%s), expected %d (%s); message: \"%s\"\n", line,
               call, (int)got, gr_status_string(got), (int)want, gr_status_string(want), m);
    }
}
#define EXPECT(call, want) expect_at((call), (want), #call, __LINE__)

/* A *_destroy call: GR_OK, and the last error message as it was before. */
static void keeps_message_at(int32_t got, const char *before, const char *call, int line) {
    if (got == GR_OK && strcmp(message(), before) == 0) {
        passed++;
    } else {
        failed++;
        printf("FAIL line %d: %s\n  returned %d, message \"%s\" (was \"%s\")\n", line, call,
               (int)got, message(), before);
    }
}
#define KEEPS_MESSAGE(call)                                                        \
    do {                                                                           \
        char before_[1024];                                                        \
        snprintf(before_, sizeof before_, "%s", message());                       \
        keeps_message_at((call), before_, #call, __LINE__);                        \
    } while (0)

static void check_at(int cond, const char *what, int line) {
    if (cond) {
        passed++;
    } else {
        failed++;
        printf("FAIL line %d: %s\n", line, what);
    }
}
#define CHECK(cond) check_at((cond) ? 1 : 0, #cond, __LINE__)

static uint64_t hash_of(const GrSimulation *sim) {
    uint64_t h = 0;
    EXPECT(gr_state_hash(sim, &h), GR_OK);
    return h;
}

static GrScene *small_scene(void) {
    GrScene *s = NULL;
    EXPECT(gr_scene_new_lattice(100, 0.2, &s), GR_OK);
    EXPECT(gr_scene_set_seed(s, 1), GR_OK);
    EXPECT(gr_scene_set_thermalise(s, 1.0), GR_OK);
    EXPECT(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 0.9), GR_OK);
    return s;
}

static void versions_and_messages(void) {
    char buf[64];
    size_t written = 0, size = 0;
    int32_t st;
    const int32_t all[] = {GR_OK,
                           GR_COLLAPSE,
                           GR_BUDGET_EXHAUSTED,
                           GR_NO_COLLISIONS,
                           GR_STALLED,
                           GR_ERR_NULL_POINTER,
                           GR_ERR_INVALID_ARGUMENT,
                           GR_ERR_OVERLAP,
                           GR_ERR_BUFFER_TOO_SMALL,
                           GR_ERR_CHECKPOINT_CORRUPT,
                           GR_ERR_CHECKPOINT_TRUNCATED,
                           GR_ERR_CHECKPOINT_VERSION,
                           GR_ERR_ABI_MISMATCH,
                           GR_ERR_INTERNAL,
                           -1,
                           9999};
    size_t i;

    CHECK(gr_version() != NULL && strlen(gr_version()) >= 5);
    CHECK(gr_abi_version() == GR_ABI_VERSION);
    for (i = 0; i < sizeof all / sizeof all[0]; i++) {
        CHECK(gr_status_string(all[i]) != NULL && gr_status_string(all[i])[0] != '\0');
    }
    EXPECT(gr_check_abi(GR_ABI_VERSION), GR_OK);
    EXPECT(gr_check_abi(GR_ABI_VERSION + 1), GR_ERR_ABI_MISMATCH);
    EXPECT(gr_check_abi(0), GR_ERR_ABI_MISMATCH);

    /* The message API: size query, NULL, a buffer one byte too small, exact fit. */
    CHECK(gr_check_abi(GR_ABI_VERSION + 1) == GR_ERR_ABI_MISMATCH);
    CHECK(gr_last_error_message(NULL, 0, NULL) == GR_ERR_NULL_POINTER);
    CHECK(gr_last_error_message(NULL, 0, &size) == GR_OK && size > 1);
    CHECK(gr_last_error_message(NULL, 10, &written) == GR_ERR_NULL_POINTER);
    {
        char *exact = malloc(size);
        memset(buf, 'X', sizeof buf);
        if (size - 1 <= sizeof buf) {
            st = gr_last_error_message(buf, size - 1, &written);
            CHECK(st == GR_ERR_BUFFER_TOO_SMALL && written == size);
            CHECK(buf[0] == 'X' && buf[size - 2] == 'X'); /* nothing written */
        }
        CHECK(exact != NULL && gr_last_error_message(exact, size, &written) == GR_OK);
        CHECK(exact != NULL && written == size && strlen(exact) == size - 1);
        CHECK(exact != NULL && strstr(exact, "ABI") != NULL);
        free(exact);
    }
    /* The message query leaves the message alone; a successful call clears it. */
    CHECK(gr_last_error_message(NULL, 0, &written) == GR_OK && written == size);
    EXPECT(gr_check_abi(GR_ABI_VERSION), GR_OK);
    CHECK(gr_last_error_message(NULL, 0, &written) == GR_OK && written == 1);
}

static void scene_builder(void) {
    GrScene *s = (GrScene *)&passed; /* garbage, to see failed calls set it to NULL */
    double pos[4] = {0.25, 0.25, 0.75, 0.75}, vel[4] = {1, 0, -1, 0};
    double d[100], m[100];
    size_t n = 0, i;
    GrSimulation *sim = NULL;

    EXPECT(gr_scene_new_lattice(0, 0.25, &s), GR_ERR_INVALID_ARGUMENT);
    CHECK(s == NULL);
    EXPECT(gr_scene_new_lattice(100, NAN, &s), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_new_lattice(100, INFINITY, &s), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_new_lattice(100, -0.25, &s), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_new_lattice(100, 0.0, &s), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_new_lattice((size_t)-1, 0.25, &s), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_new_lattice(100, 0.25, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_new_given(2, NULL, vel, &s), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_new_given(2, pos, NULL, &s), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_new_given(0, pos, vel, &s), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_new_given((size_t)-1, pos, vel, &s), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_new_given(2, pos, vel, NULL), GR_ERR_NULL_POINTER);
    CHECK(s == NULL);
    EXPECT(gr_scene_from_simulation(NULL, &s), GR_ERR_NULL_POINTER);
    KEEPS_MESSAGE(gr_scene_destroy(NULL));

    /* Every setter with a NULL scene. */
    EXPECT(gr_scene_set_box(NULL, 1, 1), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_restitution(NULL, GR_LAW_ELASTIC, 1), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_tc(NULL, 0), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_diameter(NULL, 0.01), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_density(NULL, 0.25), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_mass(NULL, 1), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_per_disk(NULL, d, m, 100), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_seed(NULL, 1), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_kt(NULL, 1), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_thermalise(NULL, 1), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_arrangement(NULL, GR_ARRAY_SQUARE), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_engine_options(NULL, 1, 2.25, 1e-10, 1000), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_n(NULL, &n), GR_ERR_NULL_POINTER);
    EXPECT(gr_simulation_new(NULL, &sim), GR_ERR_NULL_POINTER);

    /* A lattice scene: every invalid value is refused, the scene stays usable. */
    s = small_scene();
    EXPECT(gr_scene_n(s, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_n(s, &n), GR_OK);
    CHECK(n == 100);
    EXPECT(gr_scene_set_box(s, NAN, 1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_box(s, 1, INFINITY), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_box(s, 0, 1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_box(s, 1, -1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 1.5), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, -0.1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, NAN), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 0.4), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 1.01), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, -INFINITY),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_restitution(s, 7, 0.9), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_restitution(s, -1, 0.9), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_tc(s, -1e-5), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_tc(s, NAN), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_tc(s, INFINITY), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_diameter(s, 0), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_diameter(s, -0.01), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_diameter(s, NAN), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_density(s, 0), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_density(s, INFINITY), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_mass(s, 0), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_mass(s, NAN), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_kt(s, -1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_kt(s, NAN), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_thermalise(s, -1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_thermalise(s, INFINITY), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_arrangement(s, 5), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_engine_options(s, 0.5, 2.25, 1e-10, 1000), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_engine_options(s, NAN, 2.25, 1e-10, 1000), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_engine_options(s, 1, 0, 1e-10, 1000), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_engine_options(s, 1, 2.25, -1, 1000), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_engine_options(s, 1, 2.25, 1e-10, 0), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_engine_options(s, 1, 2.25, 1e-10, 70000), GR_ERR_INVALID_ARGUMENT);
    for (i = 0; i < 100; i++) {
        d[i] = 0.02;
        m[i] = 1.0;
    }
    EXPECT(gr_scene_set_per_disk(s, NULL, NULL, 100), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_set_per_disk(s, d, m, 99), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_per_disk(s, d, m, 0), GR_ERR_INVALID_ARGUMENT);
    d[7] = NAN;
    EXPECT(gr_scene_set_per_disk(s, d, m, 100), GR_ERR_INVALID_ARGUMENT);
    d[7] = 0.02;
    m[3] = -1.0;
    EXPECT(gr_scene_set_per_disk(s, d, m, 100), GR_ERR_INVALID_ARGUMENT);
    m[3] = 1.0;
    /* Still usable after all that, and unchanged: it builds. */
    EXPECT(gr_simulation_new(s, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_simulation_new(s, &sim), GR_OK);
    gr_simulation_destroy(sim);
    /* Too dense for its lattice: the disks would overlap. */
    EXPECT(gr_scene_set_density(s, 2.0), GR_OK);
    sim = (GrSimulation *)&passed;
    EXPECT(gr_simulation_new(s, &sim), GR_ERR_OVERLAP);
    CHECK(sim == NULL);
    gr_scene_destroy(s);

    /* Host-given disks. */
    EXPECT(gr_scene_new_given(2, pos, vel, &s), GR_OK);
    EXPECT(gr_simulation_new(s, &sim), GR_ERR_INVALID_ARGUMENT); /* no size yet */
    EXPECT(gr_scene_set_seed(s, 3), GR_ERR_INVALID_ARGUMENT);     /* lattice only */
    EXPECT(gr_scene_set_kt(s, 1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_thermalise(s, 1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_arrangement(s, GR_ARRAY_TRIANGULAR), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_scene_set_diameter(s, 0.1), GR_OK);
    EXPECT(gr_simulation_new(s, &sim), GR_OK);
    gr_simulation_destroy(sim);
    gr_scene_destroy(s);
    {
        double close[4] = {0.5, 0.5, 0.55, 0.5}; /* 0.05 apart, diameter 0.1 */
        EXPECT(gr_scene_new_given(2, close, vel, &s), GR_OK);
        EXPECT(gr_scene_set_diameter(s, 0.1), GR_OK);
        EXPECT(gr_simulation_new(s, &sim), GR_ERR_OVERLAP);
        CHECK(strstr(message(), "overlap") != NULL);
        gr_scene_destroy(s);
    }
    {
        double bad[4] = {0.25, NAN, 0.75, 0.75};
        EXPECT(gr_scene_new_given(2, bad, vel, &s), GR_OK);
        EXPECT(gr_scene_set_diameter(s, 0.1), GR_OK);
        EXPECT(gr_simulation_new(s, &sim), GR_ERR_INVALID_ARGUMENT);
        gr_scene_destroy(s);
        bad[1] = 1.5; /* outside the unit box */
        EXPECT(gr_scene_new_given(2, bad, vel, &s), GR_OK);
        EXPECT(gr_scene_set_diameter(s, 0.1), GR_OK);
        EXPECT(gr_simulation_new(s, &sim), GR_ERR_INVALID_ARGUMENT);
        gr_scene_destroy(s);
    }
    {
        double fast[4] = {1, 0, -INFINITY, 0};
        EXPECT(gr_scene_new_given(2, pos, fast, &s), GR_OK);
        EXPECT(gr_scene_set_diameter(s, 0.1), GR_OK);
        EXPECT(gr_simulation_new(s, &sim), GR_ERR_INVALID_ARGUMENT);
        gr_scene_destroy(s);
    }
}

static void null_simulation(void) {
    GrSimulation *out = (GrSimulation *)&passed;
    GrScene *scene = NULL;
    double x = 0, y = 0, buf[4];
    uint64_t u = 0, u2 = 0, u3 = 0, u4 = 0;
    uint32_t w1 = 0, w2 = 0;
    int32_t k = 0;
    size_t a = 0, b = 0, written = 0;
    uint8_t bytes[16];

    EXPECT(gr_simulation_clone(NULL, &out), GR_ERR_NULL_POINTER);
    CHECK(out == NULL);
    KEEPS_MESSAGE(gr_simulation_destroy(NULL));
    EXPECT(gr_scene_from_simulation(NULL, &scene), GR_ERR_NULL_POINTER);
    EXPECT(gr_step(NULL, &k, &a, &b), GR_ERR_NULL_POINTER);
    EXPECT(gr_advance_to(NULL, 1.0), GR_ERR_NULL_POINTER);
    EXPECT(gr_advance_to_bounded(NULL, 1.0, 10), GR_ERR_NULL_POINTER);
    EXPECT(gr_advance_collisions(NULL, 10), GR_ERR_NULL_POINTER);
    EXPECT(gr_advance_collisions_bounded(NULL, 10, 10), GR_ERR_NULL_POINTER);
    EXPECT(gr_set_restitution(NULL, GR_LAW_ELASTIC, 1, 0), GR_ERR_NULL_POINTER);
    EXPECT(gr_restitution(NULL, &k, &x, &y), GR_ERR_NULL_POINTER);
    EXPECT(gr_collapse_info(NULL, &k, &x, &a, &b, &w1, &y), GR_ERR_NULL_POINTER);
    EXPECT(gr_n(NULL, &a), GR_ERR_NULL_POINTER);
    EXPECT(gr_time(NULL, &x), GR_ERR_NULL_POINTER);
    EXPECT(gr_collisions(NULL, &u), GR_ERR_NULL_POINTER);
    EXPECT(gr_kinetic_energy(NULL, &x), GR_ERR_NULL_POINTER);
    EXPECT(gr_initial_energy(NULL, &x), GR_ERR_NULL_POINTER);
    EXPECT(gr_collision_virial(NULL, &x), GR_ERR_NULL_POINTER);
    EXPECT(gr_state_hash(NULL, &u), GR_ERR_NULL_POINTER);
    EXPECT(gr_is_polydisperse(NULL, &k), GR_ERR_NULL_POINTER);
    EXPECT(gr_heap_bytes(NULL, &a), GR_ERR_NULL_POINTER);
    EXPECT(gr_counters(NULL, &u, &u2, &u3, &u4), GR_ERR_NULL_POINTER);
    EXPECT(gr_momentum(NULL, &x, &y), GR_ERR_NULL_POINTER);
    EXPECT(gr_box_size(NULL, &x, &y), GR_ERR_NULL_POINTER);
    EXPECT(gr_cells(NULL, &w1, &w2), GR_ERR_NULL_POINTER);
    EXPECT(gr_positions(NULL, buf, 4, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_velocities(NULL, buf, 4, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_diameters(NULL, buf, 4, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_masses(NULL, buf, 4, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_checkpoint(NULL, bytes, 16, &written), GR_ERR_NULL_POINTER);
}

/* A buffer one element too small, a zero-length one, NULL with a length, NULL
 * `written`: none writes anything. */
static void arrays(GrSimulation *sim) {
    typedef int32_t (*reader)(const GrSimulation *, double *, size_t, size_t *);
    const reader readers[] = {gr_positions, gr_velocities, gr_diameters, gr_masses};
    const size_t per[] = {2, 2, 1, 1};
    size_t i, j, written = 0, n = 0;
    EXPECT(gr_n(sim, &n), GR_OK);
    for (i = 0; i < 4; i++) {
        size_t need = per[i] * n;
        double *buf = malloc((need + 1) * sizeof(double));
        for (j = 0; j <= need; j++) {
            buf[j] = -12345.0;
        }
        EXPECT(readers[i](sim, NULL, 0, &written), GR_OK);
        CHECK(written == need);
        written = 0;
        EXPECT(readers[i](sim, buf, need - 1, &written), GR_ERR_BUFFER_TOO_SMALL);
        CHECK(written == need);
        EXPECT(readers[i](sim, buf, 0, &written), GR_ERR_BUFFER_TOO_SMALL);
        EXPECT(readers[i](sim, NULL, need, &written), GR_ERR_NULL_POINTER);
        EXPECT(readers[i](sim, buf, need, NULL), GR_ERR_NULL_POINTER);
        for (j = 0; j <= need; j++) {
            if (buf[j] != -12345.0) {
                break;
            }
        }
        CHECK(j == need + 1); /* nothing was written */
        EXPECT(readers[i](sim, buf, need + 1, &written), GR_OK);
        CHECK(written == need && buf[need] == -12345.0 && buf[0] != -12345.0);
        free(buf);
    }
}

static void simulation_calls(void) {
    GrScene *scene = small_scene();
    GrSimulation *sim = NULL, *copy = NULL;
    double t = 0, x = 0, y = 0, value = 0, tc = 0;
    uint64_t u = 0, u2 = 0, u3 = 0, u4 = 0, h;
    uint32_t w1 = 0, w2 = 0;
    int32_t k = -1, model = -1;
    size_t a = 0, b = 0;

    EXPECT(gr_simulation_new(scene, &sim), GR_OK);
    gr_scene_destroy(scene);

    /* NULL out-parameters with a valid handle. */
    EXPECT(gr_simulation_clone(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_scene_from_simulation(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_restitution(sim, NULL, &value, &tc), GR_ERR_NULL_POINTER);
    EXPECT(gr_restitution(sim, &model, NULL, &tc), GR_ERR_NULL_POINTER);
    EXPECT(gr_restitution(sim, &model, &value, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_collapse_info(sim, NULL, &x, &a, &b, &w1, &y), GR_ERR_NULL_POINTER);
    EXPECT(gr_collapse_info(sim, &k, &x, &a, &b, &w1, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_n(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_time(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_collisions(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_kinetic_energy(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_initial_energy(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_collision_virial(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_state_hash(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_is_polydisperse(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_heap_bytes(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_counters(sim, &u, NULL, &u3, &u4), GR_ERR_NULL_POINTER);
    EXPECT(gr_momentum(sim, NULL, &y), GR_ERR_NULL_POINTER);
    EXPECT(gr_box_size(sim, &x, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_cells(sim, NULL, &w2), GR_ERR_NULL_POINTER);
    EXPECT(gr_step(sim, NULL, NULL, NULL), GR_OK); /* the event outputs are optional */
    EXPECT(gr_step(sim, &k, &a, &b), GR_OK);
    CHECK(k >= GR_EVENT_COLLISION && k <= GR_EVENT_INVALIDATED);
    CHECK(k == GR_EVENT_COLLISION ? b < 100 : b == GR_NO_DISK);
    arrays(sim);

    /* Refused advances change nothing. */
    EXPECT(gr_advance_collisions(sim, 500), GR_OK);
    h = hash_of(sim);
    EXPECT(gr_time(sim, &t), GR_OK);
    EXPECT(gr_advance_to(sim, NAN), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_advance_to(sim, INFINITY), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_advance_to(sim, -1.0), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_advance_to(sim, t * 0.5), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_advance_to_bounded(sim, NAN, 10), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_set_restitution(sim, GR_LAW_CONTACT_VELOCITY, 2.0, 0), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_set_restitution(sim, GR_LAW_CONTACT_VELOCITY, -0.5, 0), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_set_restitution(sim, GR_LAW_MOMENTUM_EXCHANGE, 0.3, 0), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_set_restitution(sim, GR_LAW_MOMENTUM_EXCHANGE, 0.9, -1), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_set_restitution(sim, GR_LAW_MOMENTUM_EXCHANGE, 0.9, NAN), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_set_restitution(sim, 42, 0.9, 0), GR_ERR_INVALID_ARGUMENT);
    CHECK(hash_of(sim) == h);
    EXPECT(gr_restitution(sim, &model, &value, &tc), GR_OK);
    CHECK(model == GR_LAW_MOMENTUM_EXCHANGE && value == 0.9 && tc == 0.0);

    /* Budgets. */
    EXPECT(gr_advance_collisions_bounded(sim, 1000, 0), GR_BUDGET_EXHAUSTED);
    CHECK(hash_of(sim) == h);
    EXPECT(gr_advance_collisions_bounded(sim, 1000000, 50), GR_BUDGET_EXHAUSTED);
    EXPECT(gr_advance_to_bounded(sim, t + 100.0, 50), GR_BUDGET_EXHAUSTED);
    /* ... and still usable. */
    EXPECT(gr_advance_collisions(sim, 100), GR_OK);
    EXPECT(gr_time(sim, &t), GR_OK);
    EXPECT(gr_advance_to(sim, t + 0.01), GR_OK);
    EXPECT(gr_time(sim, &x), GR_OK);
    CHECK(x == t + 0.01);
    EXPECT(gr_counters(sim, &u, &u2, &u3, &u4), GR_OK);
    EXPECT(gr_collisions(sim, &u2), GR_OK);
    CHECK(u == u2 && u >= 600);
    EXPECT(gr_set_restitution(sim, GR_LAW_ELASTIC, 0, 0), GR_OK);
    EXPECT(gr_kinetic_energy(sim, &x), GR_OK);
    EXPECT(gr_advance_collisions(sim, 100), GR_OK);
    EXPECT(gr_kinetic_energy(sim, &y), GR_OK);
    CHECK(fabs(x - y) <= 1e-12 * x); /* elastic now */

    /* A clone continues bit-identically. */
    EXPECT(gr_simulation_clone(sim, &copy), GR_OK);
    EXPECT(gr_advance_collisions(sim, 50), GR_OK);
    EXPECT(gr_advance_collisions(copy, 50), GR_OK);
    CHECK(hash_of(sim) == hash_of(copy));
    gr_simulation_destroy(copy);
    gr_simulation_destroy(sim);
}

static void checkpoints(void) {
    GrScene *scene = small_scene();
    GrSimulation *sim = NULL, *back = (GrSimulation *)&passed;
    uint8_t *bytes, *mutated;
    size_t size = 0, written = 0, i;
    uint64_t h;

    EXPECT(gr_simulation_new(scene, &sim), GR_OK);
    gr_scene_destroy(scene);
    EXPECT(gr_advance_collisions(sim, 300), GR_OK);
    h = hash_of(sim);

    EXPECT(gr_checkpoint(sim, NULL, 0, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_checkpoint(sim, NULL, 0, &size), GR_OK);
    CHECK(size > 64);
    bytes = malloc(size + 1);
    mutated = malloc(size + 1);
    memset(bytes, 0xAB, size + 1);
    EXPECT(gr_checkpoint(sim, NULL, size, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_checkpoint(sim, bytes, size - 1, &written), GR_ERR_BUFFER_TOO_SMALL);
    CHECK(written == size);
    for (i = 0; i < size && bytes[i] == 0xAB; i++) {
    }
    CHECK(i == size); /* nothing written */
    EXPECT(gr_checkpoint(sim, bytes, size, &written), GR_OK);
    CHECK(written == size);

    EXPECT(gr_restore(bytes, size, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_restore(NULL, size, &back), GR_ERR_NULL_POINTER);
    CHECK(back == NULL);
    EXPECT(gr_restore(NULL, 0, &back), GR_ERR_CHECKPOINT_TRUNCATED);
    EXPECT(gr_restore(bytes, 0, &back), GR_ERR_CHECKPOINT_TRUNCATED);
    EXPECT(gr_restore(bytes, 5, &back), GR_ERR_CHECKPOINT_TRUNCATED);
    EXPECT(gr_restore(bytes, 20, &back), GR_ERR_CHECKPOINT_TRUNCATED);
    EXPECT(gr_restore(bytes, size / 2, &back), GR_ERR_CHECKPOINT_TRUNCATED);
    EXPECT(gr_restore(bytes, size - 1, &back), GR_ERR_CHECKPOINT_TRUNCATED);
    CHECK(back == NULL);

    /* Bit flips: in the magic bytes, the header, the body and the final checksum. */
    {
        const size_t at[] = {0, 7, 13, 21, 40, size / 2, size - 9, size - 1};
        for (i = 0; i < sizeof at / sizeof at[0]; i++) {
            memcpy(mutated, bytes, size);
            mutated[at[i]] ^= (uint8_t)(1u << (i % 8));
            EXPECT(gr_restore(mutated, size, &back), GR_ERR_CHECKPOINT_CORRUPT);
            CHECK(back == NULL);
        }
    }
    /* Another format version. */
    memcpy(mutated, bytes, size);
    mutated[8] = 99;
    EXPECT(gr_restore(mutated, size, &back), GR_ERR_CHECKPOINT_VERSION);
    /* Random bytes and a trailing byte. */
    for (i = 0; i < size; i++) {
        mutated[i] = (uint8_t)(i * 2654435761u >> 13);
    }
    EXPECT(gr_restore(mutated, size, &back), GR_ERR_CHECKPOINT_CORRUPT);
    memcpy(mutated, bytes, size);
    mutated[size] = 0;
    EXPECT(gr_restore(mutated, size + 1, &back), GR_ERR_CHECKPOINT_CORRUPT);
    CHECK(back == NULL);

    /* The intact bytes restore the same state, and the original is still usable. */
    EXPECT(gr_restore(bytes, size, &back), GR_OK);
    CHECK(back != NULL && hash_of(back) == h);
    CHECK(hash_of(sim) == h);
    EXPECT(gr_advance_collisions(sim, 100), GR_OK);
    EXPECT(gr_advance_collisions(back, 100), GR_OK);
    CHECK(hash_of(sim) == hash_of(back));
    gr_simulation_destroy(back);
    gr_simulation_destroy(sim);
    free(bytes);
    free(mutated);
}

static void collapse(void) {
    GrScene *scene = NULL;
    GrSimulation *sim = NULL;
    int32_t detected = -1;
    double time = -1, stall = -1, t = 0;
    size_t a = 0, b = 0, size = 0;
    uint32_t burst = 0;

    EXPECT(gr_scene_new_lattice(400, 0.7, &scene), GR_OK);
    EXPECT(gr_scene_set_seed(scene, 1), GR_OK);
    EXPECT(gr_scene_set_thermalise(scene, 5.0), GR_OK);
    EXPECT(gr_scene_set_restitution(scene, GR_LAW_CONTACT_VELOCITY, 0.1), GR_OK);
    EXPECT(gr_simulation_new(scene, &sim), GR_OK);
    gr_scene_destroy(scene);
    EXPECT(gr_collapse_info(sim, &detected, &time, &a, &b, &burst, &stall), GR_OK);
    CHECK(detected == 0 && a == GR_NO_DISK && b == GR_NO_DISK && burst == 0);
    EXPECT(gr_advance_collisions_bounded(sim, 10000000, 20000000), GR_COLLAPSE);
    CHECK(strstr(message(), "collapse") != NULL);
    EXPECT(gr_collapse_info(sim, &detected, &time, &a, &b, &burst, &stall), GR_OK);
    EXPECT(gr_time(sim, &t), GR_OK);
    CHECK(detected == 1 && time == t && a < 400 && b < 400 && a != b && burst >= 1000);
    CHECK(stall > 0 && isfinite(stall));
    /* The state is consistent: observe it, checkpoint it, switch on TC, go on. */
    EXPECT(gr_checkpoint(sim, NULL, 0, &size), GR_OK);
    EXPECT(gr_set_restitution(sim, GR_LAW_CONTACT_VELOCITY, 0.1, 1e-5), GR_OK);
    EXPECT(gr_advance_collisions(sim, 1000), GR_OK);
    EXPECT(gr_collapse_info(sim, &detected, &time, &a, &b, &burst, &stall), GR_OK);
    CHECK(detected == 0);
    gr_simulation_destroy(sim);
}

/* The observables: NULL handles and arrays, NaN and infinite parameters, α with
 * R = ασ at half the box, buffers one element too small, bad host arrays. Every
 * refused call leaves the simulation's state unchanged. */
static void observables(void) {
    GrScene *scene = small_scene(); /* N = 100, rho* = 0.2: sigma = 0.04472, L = 1 */
    GrSimulation *sim = NULL;
    GrClusters *cl = (GrClusters *)&passed;
    GrClusterSummary sum;
    GrSample a, b;
    double x = 0, kt = 0, z = 0, fbuf[4096], p[3], se[3];
    const double sb[3] = {0.0, 0.02, 0.05}, bad_sb[1] = {NAN}, big_sb[1] = {0.5};
    const double pos[4] = {0.1, 0.2, 0.6, 0.7}, nanpos[4] = {0.1, NAN, 0.6, 0.7};
    const double outpos[4] = {0.1, 0.2, 1.6, 0.7}, bad_d[2] = {0.05, -0.05};
    uint64_t ubuf[4096], h0 = 0, outside = 0;
    uint32_t lbuf[4096];
    size_t written = 0, need = 0, j;

    EXPECT(gr_simulation_new(scene, &sim), GR_OK);
    gr_scene_destroy(scene);
    EXPECT(gr_advance_collisions(sim, 500), GR_OK);
    h0 = hash_of(sim);

    /* NULL handles and out-parameters. */
    EXPECT(gr_clusters_new(NULL, GR_DEFAULT_GAP, &cl), GR_ERR_NULL_POINTER);
    CHECK(cl == NULL);
    EXPECT(gr_clusters_new(sim, GR_DEFAULT_GAP, NULL), GR_ERR_NULL_POINTER);
    KEEPS_MESSAGE(gr_clusters_destroy(NULL));
    EXPECT(gr_clusters_summary(NULL, &sum), GR_ERR_NULL_POINTER);
    EXPECT(gr_clusters_moments(NULL, 3, fbuf, 3, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_clusters_size_distribution(NULL, ubuf, 10, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_clusters_sizes(NULL, lbuf, 10, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_clusters_labels(NULL, lbuf, 10, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_neighbourhood_counts(NULL, 4.0, GR_CENTRAL_DISK_COUNTED, ubuf, 4096,
                                           &written),
           GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_neighbourhood_histogram(NULL, 4.0, GR_CENTRAL_DISK_COUNTED, ubuf, 4096,
                                              &written),
           GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_neighbourhood_histogram(sim, 4.0, GR_CENTRAL_DISK_COUNTED, ubuf, 4096,
                                              NULL),
           GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_anti_percolation(NULL, sb, 3, p), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_anti_percolation(sim, NULL, 3, p), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_anti_percolation(sim, sb, 3, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_anti_percolation_mc(NULL, sb, 3, 100, 1, p, se), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_anti_percolation_mc(sim, sb, 3, 100, 1, p, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_radial_distribution(NULL, 0.0, 0.2, 10, fbuf, 10, &written),
           GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_structure_factor(NULL, 20.0, fbuf, 4096, &written), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_a2(NULL, &x), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_a2(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_speed_histogram(NULL, 2.0, 10, ubuf, 10, &written, &outside),
           GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_speed_histogram(sim, 2.0, 10, ubuf, 10, &written, NULL),
           GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_temperature(NULL, &x), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_collisions_per_particle(NULL, &x), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_tau(NULL, GR_TAU_INITIAL_ENERGY, &x), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_sample(NULL, &a), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_sample(sim, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_virial_pressure(NULL, &a, &x, &kt, &z), GR_ERR_NULL_POINTER);
    EXPECT(gr_observe_collision_rate(&a, NULL, &x, &kt), GR_ERR_NULL_POINTER);

    /* NaN, infinite, zero and negative parameters. */
    EXPECT(gr_clusters_new(sim, NAN, &cl), GR_ERR_INVALID_ARGUMENT);
    CHECK(cl == NULL);
    EXPECT(gr_clusters_new(sim, -0.1, &cl), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_clusters_new(sim, INFINITY, &cl), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_neighbourhood_histogram(sim, NAN, GR_CENTRAL_DISK_COUNTED, ubuf, 4096,
                                              &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_neighbourhood_histogram(sim, -4.0, GR_CENTRAL_DISK_COUNTED, ubuf, 4096,
                                              &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_neighbourhood_counts(sim, INFINITY, GR_CENTRAL_DISK_NOT_COUNTED, ubuf,
                                           4096, &written),
           GR_ERR_INVALID_ARGUMENT);
    /* R = ασ = 12 * 0.04472 > 0.5: periodic images would count twice. */
    EXPECT(gr_observe_neighbourhood_counts(sim, 12.0, GR_CENTRAL_DISK_COUNTED, ubuf, 4096,
                                           &written),
           GR_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message(), "half") != NULL);
    EXPECT(gr_observe_neighbourhood_counts(sim, 4.0, 5, ubuf, 4096, &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_anti_percolation(sim, bad_sb, 1, p), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_anti_percolation(sim, big_sb, 1, p), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_anti_percolation_mc(sim, sb, 3, 0, 1, p, se), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_anti_percolation_mc(sim, bad_sb, 1, 100, 1, p, se),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_radial_distribution(sim, NAN, 0.2, 10, fbuf, 10, &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_radial_distribution(sim, 0.0, 0.5, 10, fbuf, 10, &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_radial_distribution(sim, 0.0, 0.2, 0, fbuf, 10, &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_structure_factor(sim, -1.0, fbuf, 4096, &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_structure_factor(sim, INFINITY, fbuf, 4096, &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_speed_histogram(sim, NAN, 10, ubuf, 10, &written, &outside),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_speed_histogram(sim, 2.0, 0, ubuf, 10, &written, &outside),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_tau(sim, -1, &x), GR_ERR_INVALID_ARGUMENT);

    /* Buffers one element too small get nothing. */
    EXPECT(gr_observe_neighbourhood_counts(sim, 4.0, GR_CENTRAL_DISK_COUNTED, NULL, 0, &need),
           GR_OK);
    CHECK(need == 100);
    for (j = 0; j < 4096; j++) {
        ubuf[j] = 777;
    }
    EXPECT(gr_observe_neighbourhood_counts(sim, 4.0, GR_CENTRAL_DISK_COUNTED, ubuf, need - 1,
                                           &written),
           GR_ERR_BUFFER_TOO_SMALL);
    CHECK(written == need);
    EXPECT(gr_observe_neighbourhood_histogram(sim, 4.0, GR_CENTRAL_DISK_COUNTED, NULL, 0, &need),
           GR_OK);
    EXPECT(gr_observe_neighbourhood_histogram(sim, 4.0, GR_CENTRAL_DISK_COUNTED, ubuf,
                                              need - 1, &written),
           GR_ERR_BUFFER_TOO_SMALL);
    EXPECT(gr_observe_speed_histogram(sim, 2.0, 10, ubuf, 9, &written, &outside),
           GR_ERR_BUFFER_TOO_SMALL);
    CHECK(written == 10);
    for (j = 0; j < 4096; j++) {
        if (ubuf[j] != 777) {
            break;
        }
    }
    CHECK(j == 4096); /* nothing was written */
    for (j = 0; j < 4096; j++) {
        fbuf[j] = -1.0;
    }
    EXPECT(gr_observe_radial_distribution(sim, 0.05, 0.2, 10, fbuf, 9, &written),
           GR_ERR_BUFFER_TOO_SMALL);
    CHECK(written == 10 && fbuf[0] == -1.0);
    EXPECT(gr_observe_structure_factor(sim, 20.0, NULL, 0, &need), GR_OK);
    CHECK(need > 0 && need % 4 == 0);
    EXPECT(gr_observe_structure_factor(sim, 20.0, fbuf, need - 1, &written),
           GR_ERR_BUFFER_TOO_SMALL);
    CHECK(written == need && fbuf[0] == -1.0);
    EXPECT(gr_observe_radial_distribution(sim, 0.05, 0.2, 10, NULL, 10, &written),
           GR_ERR_NULL_POINTER);

    /* A clusters handle: a short buffer for each array, then the summary. */
    EXPECT(gr_clusters_new(sim, GR_DEFAULT_GAP, &cl), GR_OK);
    EXPECT(gr_clusters_moments(cl, 0, fbuf, 10, &written), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_clusters_moments(cl, 4, fbuf, 3, &written), GR_ERR_BUFFER_TOO_SMALL);
    CHECK(written == 4 && fbuf[0] == -1.0);
    EXPECT(gr_clusters_moments(cl, 4, fbuf, 4, &written), GR_OK);
    EXPECT(gr_clusters_summary(cl, &sum), GR_OK);
    CHECK(sum.disks == 100 && sum.count >= 1 && sum.largest >= 1 && sum.largest <= 100);
    CHECK(fabs(fbuf[0] - 100.0 / (double)sum.count) < 1e-12); /* M_1 = N / n_c */
    EXPECT(gr_clusters_summary(cl, NULL), GR_ERR_NULL_POINTER);
    EXPECT(gr_clusters_labels(cl, lbuf, 99, &written), GR_ERR_BUFFER_TOO_SMALL);
    CHECK(written == 100);
    EXPECT(gr_clusters_sizes(cl, NULL, 0, &need), GR_OK);
    CHECK(need == sum.count);
    EXPECT(gr_clusters_sizes(cl, lbuf, need - 1, &written), GR_ERR_BUFFER_TOO_SMALL);
    EXPECT(gr_clusters_size_distribution(cl, NULL, 0, &need), GR_OK);
    CHECK(need == sum.largest + 1);
    EXPECT(gr_clusters_size_distribution(cl, ubuf, need - 1, &written), GR_ERR_BUFFER_TOO_SMALL);
    EXPECT(gr_clusters_labels(cl, lbuf, 100, NULL), GR_ERR_NULL_POINTER);
    KEEPS_MESSAGE(gr_clusters_destroy(cl));

    /* Host arrays: N = 0, NULL, NaN, outside the box, bad box and diameters. */
    cl = (GrClusters *)&passed;
    EXPECT(gr_clusters_new_arrays(NULL, 0, 1.0, 1.0, NULL, 0.05, 0.1, &cl),
           GR_ERR_INVALID_ARGUMENT);
    CHECK(cl == NULL);
    EXPECT(gr_clusters_new_arrays(NULL, 2, 1.0, 1.0, NULL, 0.05, 0.1, &cl), GR_ERR_NULL_POINTER);
    EXPECT(gr_clusters_new_arrays(nanpos, 2, 1.0, 1.0, NULL, 0.05, 0.1, &cl),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_clusters_new_arrays(outpos, 2, 1.0, 1.0, NULL, 0.05, 0.1, &cl),
           GR_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message(), "outside") != NULL);
    EXPECT(gr_clusters_new_arrays(pos, 2, NAN, 1.0, NULL, 0.05, 0.1, &cl),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_clusters_new_arrays(pos, 2, 1.0, -1.0, NULL, 0.05, 0.1, &cl),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_clusters_new_arrays(pos, 2, 1.0, 1.0, NULL, 0.0, 0.1, &cl),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_clusters_new_arrays(pos, 2, 1.0, 1.0, bad_d, 0.0, 0.1, &cl),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_clusters_new_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, 0.1, &cl), GR_OK);
    EXPECT(gr_clusters_summary(cl, &sum), GR_OK);
    CHECK(sum.count == 2 && sum.largest == 1 && sum.percolates == 0);
    EXPECT(gr_clusters_destroy(cl), GR_OK);
    EXPECT(gr_observe_neighbourhood_histogram_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, NAN,
                                                     GR_CENTRAL_DISK_COUNTED, ubuf, 10,
                                                     &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_neighbourhood_histogram_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, 10.0,
                                                     GR_CENTRAL_DISK_COUNTED, ubuf, 10,
                                                     &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_neighbourhood_counts_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, 2.0,
                                                  GR_CENTRAL_DISK_COUNTED, ubuf, 1, &written),
           GR_ERR_BUFFER_TOO_SMALL);
    CHECK(written == 2);
    EXPECT(gr_observe_anti_percolation_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, big_sb, 1, p),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_anti_percolation_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, sb, 3, p), GR_OK);
    CHECK(p[0] > p[1] && p[1] > p[2] && p[2] > 0.0 && p[0] < 1.0);
    EXPECT(gr_observe_anti_percolation_mc_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, sb, 3, 0, 1, p,
                                                 se),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_anti_percolation_mc_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, sb, 3,
                                                 GR_PAPER_BULLETS, 1, p, se),
           GR_OK);
    EXPECT(gr_observe_radial_distribution_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, 0.0, 0.5, 10,
                                                 fbuf, 10, &written),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_structure_factor_arrays(pos, 2, 1.0, 1.0, NULL, 0.05, NAN, fbuf, 10,
                                              &written),
           GR_ERR_INVALID_ARGUMENT);

    /* Samples that do not bound a window. */
    EXPECT(gr_observe_sample(sim, &a), GR_OK);
    EXPECT(gr_observe_virial_pressure(&a, &a, &x, &kt, &z), GR_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message(), "window") != NULL);
    EXPECT(gr_observe_collision_rate(&a, &a, &x, &kt), GR_ERR_INVALID_ARGUMENT);

    /* The refused calls changed nothing; the handle is usable. */
    CHECK(hash_of(sim) == h0);
    EXPECT(gr_advance_collisions(sim, 200), GR_OK);
    EXPECT(gr_observe_sample(sim, &b), GR_OK);
    EXPECT(gr_observe_virial_pressure(&a, &b, &x, &kt, &z), GR_OK);
    CHECK(isfinite(x) && kt > 0 && z > 1.0);
    EXPECT(gr_observe_a2(sim, &x), GR_OK);
    CHECK(isfinite(x));
    gr_simulation_destroy(sim);
}

/* Sizes that would exhaust memory, unbounded thermalisation, undefined measurements:
 * each a status with a message, never an abort of this process. */
static void hardening(void) {
    GrScene *scene = small_scene();
    GrSimulation *sim = NULL;
    EXPECT(gr_simulation_new(scene, &sim), GR_OK);
    size_t w = 0;
    uint64_t outside = 0, ubuf[4];
    double fbuf[4], p[1], e[1], sb[1] = {0.01}, x = 0;
    size_t huge[] = {(size_t)1 << 32, (size_t)-1, GR_MAX_BINS + 1};
    for (int i = 0; i < 3; i++) {
        EXPECT(gr_observe_radial_distribution(sim, 0.0, 0.01, huge[i], NULL, 0, &w),
               GR_ERR_INVALID_ARGUMENT);
        EXPECT(gr_observe_radial_distribution(sim, 0.0, 0.01, huge[i], fbuf, 4, &w),
               GR_ERR_INVALID_ARGUMENT);
        EXPECT(gr_observe_speed_histogram(sim, 5.0, huge[i], ubuf, 4, &w, &outside),
               GR_ERR_INVALID_ARGUMENT);
    }
    EXPECT(gr_observe_anti_percolation_mc(sim, sb, 1, (uint64_t)1 << 31, 1, p, e),
           GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_anti_percolation_mc(sim, sb, 1, UINT64_MAX, 1, p, e), GR_ERR_INVALID_ARGUMENT);
    EXPECT(gr_observe_structure_factor(sim, 1e300, NULL, 0, &w), GR_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message(), "k_max") != NULL && strlen(message()) < 200);
    EXPECT(gr_scene_set_thermalise(scene, 1e300), GR_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message(), "1e300") != NULL && strlen(message()) < 200);
    EXPECT(gr_scene_set_thermalise(scene, GR_MAX_THERMALISE), GR_OK);
    /* A checkpoint's size is the size of the bytes. */
    EXPECT(gr_checkpoint(sim, NULL, 0, &w), GR_OK);
    unsigned char *bytes = malloc(w);
    size_t w2 = 0;
    EXPECT(gr_checkpoint(sim, bytes, w, &w2), GR_OK);
    CHECK(w2 == w);
    free(bytes);
    EXPECT(gr_simulation_destroy(sim), GR_OK);
    EXPECT(gr_scene_destroy(scene), GR_OK);
    /* One disk: a2 is undefined; a gas at rest: tau (current energy) is undefined. */
    double pos[2] = {0.5, 0.5}, vel[2] = {1.0, 0.0};
    EXPECT(gr_scene_new_given(1, pos, vel, &scene), GR_OK);
    EXPECT(gr_scene_set_diameter(scene, 0.1), GR_OK);
    EXPECT(gr_simulation_new(scene, &sim), GR_OK);
    EXPECT(gr_observe_a2(sim, &x), GR_ERR_INVALID_ARGUMENT);
    KEEPS_MESSAGE(gr_simulation_destroy(sim));
    KEEPS_MESSAGE(gr_scene_destroy(scene));
    vel[0] = 0.0;
    EXPECT(gr_scene_new_given(1, pos, vel, &scene), GR_OK);
    EXPECT(gr_scene_set_diameter(scene, 0.1), GR_OK);
    EXPECT(gr_simulation_new(scene, &sim), GR_OK);
    EXPECT(gr_observe_tau(sim, GR_TAU_CURRENT_ENERGY, &x), GR_ERR_INVALID_ARGUMENT);
    KEEPS_MESSAGE(gr_simulation_destroy(sim));
    KEEPS_MESSAGE(gr_scene_destroy(scene));
}

int main(void) {
    versions_and_messages();
    scene_builder();
    null_simulation();
    simulation_calls();
    checkpoints();
    collapse();
    observables();
    hardening();
    printf("bad_input: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
