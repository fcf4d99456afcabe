/* The scenes beyond the periodic box from C: walls with gravity, thermal walls with
 * the thermostat, sliding thermal walls (Couette flow), Lees-Edwards shear, rough
 * disks (periodic, and between walls under gravity), the velocity-dependent laws
 * (the threshold law through gr_scene_set_restitution_law, the viscoelastic law),
 * and a vibrated bed (a floor vibrating through gr_scene_set_wall_vibration, under
 * gravity). Each is run in chunks with a checkpoint and restore in the middle; the
 * program prints one line per scene, "<name> <state hash> <collisions>", which
 * tests/abi_hosts.rs (and tests/cross_arch.rs, on AArch64) compares with the Rust
 * API's run of the same scene (tests/common/c_scenes.rs). Any failed call prints the
 * library's message and exits 1. */
#include <granular.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>

#define CHECK(call)                                                             \
    do {                                                                        \
        int32_t st_ = (call);                                                   \
        if (st_ != GR_OK) {                                                     \
            char msg_[512];                                                     \
            size_t n_ = 0;                                                      \
            gr_last_error_message(msg_, sizeof msg_, &n_);                      \
            fprintf(stderr, "%s failed (%d): %s\n", #call, (int)st_, msg_);     \
            exit(1);                                                            \
        }                                                                       \
    } while (0)

static const uint64_t COLLISIONS = 20000;

static GrSimulation *restored(GrSimulation *sim) {
    size_t n = 0;
    CHECK(gr_checkpoint(sim, NULL, 0, &n));
    uint8_t *buf = malloc(n);
    if (!buf) exit(1);
    CHECK(gr_checkpoint(sim, buf, n, &n));
    GrSimulation *back = NULL;
    CHECK(gr_restore(buf, n, &back));
    free(buf);
    gr_simulation_destroy(sim);
    return back;
}

static void run(const char *name, GrScene *scene) {
    GrSimulation *sim = NULL;
    CHECK(gr_simulation_new(scene, &sim));
    for (int k = 0; k < 4; k++) {
        CHECK(gr_advance_collisions(sim, COLLISIONS / 4));
        if (k == 1) sim = restored(sim);
    }
    uint64_t hash = 0, ncol = 0;
    CHECK(gr_state_hash(sim, &hash));
    CHECK(gr_collisions(sim, &ncol));
    printf("%s %016" PRIx64 " %" PRIu64 "\n", name, hash, ncol);
    gr_simulation_destroy(sim);
    gr_scene_destroy(scene);
}

int main(void) {
    GrScene *s = NULL;

    CHECK(gr_scene_new_lattice(1000, 0.25, &s));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_walls(s, GR_AXIS_X, GR_WALL_HARD, 0.9, GR_WALL_HARD, 0.9));
    CHECK(gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_HARD, 1.0, GR_WALL_HARD, 1.0));
    CHECK(gr_scene_set_gravity(s, 0.3, -2.0));
    CHECK(gr_scene_set_thermalise(s, 2.0));
    CHECK(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 0.9));
    run("walls_gravity", s);

    CHECK(gr_scene_new_lattice(1000, 0.25, &s));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_drive_seed(s, 2));
    CHECK(gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_THERMAL, 2.0, GR_WALL_THERMAL, 0.5));
    CHECK(gr_scene_set_thermostat(s, 1.0, 0.2));
    CHECK(gr_scene_set_thermalise(s, 2.0));
    CHECK(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 0.8));
    run("thermal_thermostat", s);

    CHECK(gr_scene_new_lattice(1000, 0.25, &s));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_drive_seed(s, 2));
    CHECK(gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_THERMAL, 1.0, GR_WALL_THERMAL, 0.5));
    CHECK(gr_scene_set_wall_speeds(s, GR_AXIS_Y, -1.5, 2.0));
    CHECK(gr_scene_set_thermalise(s, 2.0));
    CHECK(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 0.8));
    run("couette", s);

    CHECK(gr_scene_new_lattice(1000, 0.25, &s));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_shear_rate(s, 5.0));
    CHECK(gr_scene_set_thermalise(s, 2.0));
    CHECK(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 0.9));
    run("lees_edwards", s);

    CHECK(gr_scene_new_lattice(1000, 0.25, &s));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_roughness(s, 0.4, 0.5));
    CHECK(gr_scene_set_thermalise(s, 2.0));
    CHECK(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 0.9));
    run("rough", s);

    CHECK(gr_scene_new_lattice(1000, 0.25, &s));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_roughness(s, -0.3, 0.4));
    CHECK(gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_HARD, 0.8, GR_WALL_HARD, 0.8));
    CHECK(gr_scene_set_gravity(s, 0.0, -1.0));
    CHECK(gr_scene_set_thermalise(s, 2.0));
    CHECK(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 0.9));
    run("rough_walls_gravity", s);

    CHECK(gr_scene_new_lattice(1000, 0.25, &s));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_thermalise(s, 2.0));
    CHECK(gr_scene_set_restitution_law(s, GR_LAW_THRESHOLD, 0.5, 1.0));
    run("threshold", s);

    CHECK(gr_scene_new_lattice(1000, 0.25, &s));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_thermalise(s, 2.0));
    CHECK(gr_scene_set_restitution(s, GR_LAW_VISCOELASTIC, 0.1));
    run("viscoelastic", s);

    /* 200 unit disks in a 40 x 200 box over a floor vibrating with A = 0.5,
     * omega = 2.5 (peak speed 1.25, Gamma = A omega^2 / g = 3.125), elastic lid. */
    CHECK(gr_scene_new_lattice(200, 0.25, &s));
    CHECK(gr_scene_set_diameter(s, 1.0));
    CHECK(gr_scene_set_box(s, 40.0, 200.0));
    CHECK(gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_HARD, 1.0, GR_WALL_HARD, 1.0));
    CHECK(gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.5, 2.5, 0.0, 0.0));
    CHECK(gr_scene_set_gravity(s, 0.0, -1.0));
    CHECK(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 0.9));
    CHECK(gr_scene_set_seed(s, 1));
    CHECK(gr_scene_set_kt(s, 1.5625));
    CHECK(gr_scene_set_thermalise(s, 5.0));
    run("vibrated_bed", s);
    return 0;
}
