// granular.hpp: a header-only C++17 wrapper of the libgranular C ABI (granular.h).
//
// RAII handles (move-only), std::vector accessors, and errors as exceptions
// (granular::Error, carrying the status and the library's message). Advance calls
// return an Outcome instead of throwing when they stop early for a physical reason
// (inelastic collapse, budget, no collisions, stall): the state is consistent then.
//
//   granular::check_abi();
//   auto scene = granular::Scene::lattice(2500, 0.25);
//   scene.seed(42).thermalise(5.0).restitution(granular::Law::MomentumExchange, 0.9);
//   granular::Simulation sim(scene);
//   sim.advance_collisions(100000);
//   std::printf("%016llx\n", (unsigned long long)sim.state_hash());
//
// Link as a C host does: c++ -std=c++17 -I bindings/cpp host.cpp
//   $(pkg-config --cflags --libs granular)
#ifndef GRANULAR_HPP
#define GRANULAR_HPP

#include <granular.h>

#include <cstddef>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace granular {

/// An error status of the C ABI (>= GR_ERROR_BASE) with the library's message.
class Error : public std::runtime_error {
public:
    Error(std::int32_t status, const std::string &message)
        : std::runtime_error(message), status_(status) {}
    /// The GR_ERR_* status.
    std::int32_t status() const noexcept { return status_; }

private:
    std::int32_t status_;
};

namespace detail {

/// The calling thread's last error message.
inline std::string last_message() {
    std::size_t size = 0;
    if (gr_last_error_message(nullptr, 0, &size) != GR_OK || size == 0) {
        return std::string();
    }
    std::vector<char> buf(size);
    if (gr_last_error_message(buf.data(), buf.size(), &size) != GR_OK) {
        return std::string();
    }
    return std::string(buf.data());
}

/// Throws Error for an error status; returns the status otherwise (GR_OK or an outcome).
inline std::int32_t check(std::int32_t status, const char *what) {
    if (status >= GR_ERROR_BASE) {
        throw Error(status, std::string(what) + ": " + gr_status_string(status) + ": " +
                                last_message());
    }
    return status;
}

/// Reads one of the (buf, len, written) arrays of the ABI into a vector.
template <class T, class Handle, class F>
std::vector<T> read_array(Handle h, F f, const char *what) {
    std::size_t n = 0;
    check(f(h, nullptr, 0, &n), what);
    std::vector<T> out(n);
    check(f(h, out.data(), out.size(), &n), what);
    return out;
}

}  // namespace detail

/// Throws Error (GR_ERR_ABI_MISMATCH) unless the linked library provides the ABI
/// this header describes.
inline void check_abi() { detail::check(gr_check_abi(GR_ABI_VERSION), "gr_check_abi"); }

/// The library version, e.g. "0.2.0".
inline std::string version() { return gr_version(); }

/// Restitution models (GR_LAW_*).
enum class Law : std::int32_t {
    Elastic = GR_LAW_ELASTIC,
    ContactVelocity = GR_LAW_CONTACT_VELOCITY,
    MomentumExchange = GR_LAW_MOMENTUM_EXCHANGE,
    /// Two parameters: r for impacts at normal speed v_n >= v0, elastic below.
    Threshold = GR_LAW_THRESHOLD,
    /// One parameter: delta = A kappa^(2/5) (velocity^(-1/5)).
    Viscoelastic = GR_LAW_VISCOELASTIC,
};

/// A collision law in force (gr_restitution_law): its model, its parameters as
/// the *_restitution_law calls take them, and the TC duration.
struct LawInForce {
    Law model;
    double p1;
    double p2;
    double tc;
};

/// The coefficient of normal restitution the law gives an impact at normal speed
/// v_n >= 0, bit for bit as the engine applies it (gr_restitution_coefficient).
inline double restitution_coefficient(Law model, double p1, double p2, double v_n) {
    double eps = 0.0;
    detail::check(gr_restitution_coefficient(static_cast<std::int32_t>(model), p1, p2, v_n, &eps),
                  "gr_restitution_coefficient");
    return eps;
}

/// Floating-point format of the state (GR_PRECISION_*).
enum class Precision : std::int32_t {
    F32 = GR_PRECISION_F32,
    F64 = GR_PRECISION_F64,
    DoubleDouble = GR_PRECISION_DOUBLE_DOUBLE,
};

/// Regular arrays of a lattice start (GR_ARRAY_*).
enum class Arrangement : std::int32_t {
    Square = GR_ARRAY_SQUARE,
    Triangular = GR_ARRAY_TRIANGULAR,
};

/// Why an advance call stopped (the non-error statuses).
enum class Outcome : std::int32_t {
    Reached = GR_OK,
    Collapse = GR_COLLAPSE,
    BudgetExhausted = GR_BUDGET_EXHAUSTED,
    NoCollisions = GR_NO_COLLISIONS,
    Stalled = GR_STALLED,
};

/// Kinds of processed events (GR_EVENT_*).
enum class EventKind : std::int32_t {
    None = GR_EVENT_NONE,
    Collision = GR_EVENT_COLLISION,
    CellCrossing = GR_EVENT_CELL_CROSSING,
    Invalidated = GR_EVENT_INVALIDATED,
};

/// One processed event; b is GR_NO_DISK except for collisions.
struct Event {
    EventKind kind = EventKind::None;
    std::size_t a = GR_NO_DISK;
    std::size_t b = GR_NO_DISK;
};

/// Event counts since time zero.
struct Counters {
    std::uint64_t collisions = 0, crossings = 0, invalidated = 0, rebases = 0;
};

/// Diagnostics of the collapse reported by the last advance call.
struct CollapseInfo {
    bool detected = false;
    double time = 0.0;
    std::size_t a = GR_NO_DISK, b = GR_NO_DISK;
    std::uint32_t burst = 0;
    double stall_dt = 0.0;
};

class Simulation;

/// A scene being built (owns a GrScene). Setters return *this for chaining.
class Scene {
public:
    /// n disks at reduced density rho on a regular array (gr_scene_new_lattice).
    static Scene lattice(std::size_t n, double rho) {
        GrScene *p = nullptr;
        detail::check(gr_scene_new_lattice(n, rho, &p), "gr_scene_new_lattice");
        return Scene(p);
    }
    /// Host-given disks: positions and velocities as 2N doubles each.
    static Scene given(const std::vector<double> &positions, const std::vector<double> &velocities) {
        if (positions.size() % 2 != 0 || velocities.size() != positions.size()) {
            throw Error(GR_ERR_INVALID_ARGUMENT,
                        "Scene::given: positions and velocities must both hold 2N doubles");
        }
        GrScene *p = nullptr;
        detail::check(gr_scene_new_given(positions.size() / 2, positions.data(),
                                         velocities.data(), &p),
                      "gr_scene_new_given");
        return Scene(p);
    }
    /// The current state of a simulation as a scene of given disks.
    static Scene from(const Simulation &sim);

    Scene(Scene &&o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
    Scene &operator=(Scene &&o) noexcept {
        if (this != &o) {
            gr_scene_destroy(p_);
            p_ = std::exchange(o.p_, nullptr);
        }
        return *this;
    }
    Scene(const Scene &) = delete;
    Scene &operator=(const Scene &) = delete;
    ~Scene() { gr_scene_destroy(p_); }

    Scene &box(double lx, double ly) {
        detail::check(gr_scene_set_box(p_, lx, ly), "gr_scene_set_box");
        return *this;
    }
    Scene &restitution(Law model, double value = 1.0) {
        detail::check(gr_scene_set_restitution(p_, static_cast<std::int32_t>(model), value),
                      "gr_scene_set_restitution");
        return *this;
    }
    /// A law with two parameters (the threshold law: r, v0), or any law with p2 unused.
    Scene &restitution(Law model, double p1, double p2) {
        detail::check(
            gr_scene_set_restitution_law(p_, static_cast<std::int32_t>(model), p1, p2),
            "gr_scene_set_restitution_law");
        return *this;
    }
    Scene &tc(double t) {
        detail::check(gr_scene_set_tc(p_, t), "gr_scene_set_tc");
        return *this;
    }
    /// Walls on `axis` (GR_AXIS_X or GR_AXIS_Y): kinds GR_WALL_HARD (value: the
    /// restitution) or GR_WALL_THERMAL (value: kT); GR_WALL_NONE for both: periodic.
    Scene &walls(std::int32_t axis, std::int32_t lower_kind, double lower_value,
                 std::int32_t upper_kind, double upper_value) {
        detail::check(gr_scene_set_walls(p_, axis, lower_kind, lower_value, upper_kind, upper_value),
                      "gr_scene_set_walls");
        return *this;
    }
    /// Makes the thermal walls of `axis` slide along themselves at these speeds
    /// (plane Couette flow); after walls(), which makes them stationary again.
    Scene &wall_speeds(std::int32_t axis, double lower_speed, double upper_speed) {
        detail::check(gr_scene_set_wall_speeds(p_, axis, lower_speed, upper_speed),
                      "gr_scene_set_wall_speeds");
        return *this;
    }
    /// Makes the hard walls of `axis` vibrate along their normal, each displaced into
    /// the box by A (1 - cos ωt) (amplitude A, angular frequency ω; A = 0: still); after
    /// walls(), which makes them still again. Their work is in energy_injected().
    Scene &wall_vibration(std::int32_t axis, double lower_amplitude, double lower_frequency,
                          double upper_amplitude, double upper_frequency) {
        detail::check(gr_scene_set_wall_vibration(p_, axis, lower_amplitude, lower_frequency,
                                                  upper_amplitude, upper_frequency),
                      "gr_scene_set_wall_vibration");
        return *this;
    }
    Scene &gravity(double gx, double gy) {
        detail::check(gr_scene_set_gravity(p_, gx, gy), "gr_scene_set_gravity");
        return *this;
    }
    /// White-noise kicks at `rate` per disk per unit time, components of deviation `strength`.
    Scene &thermostat(double rate, double strength) {
        detail::check(gr_scene_set_thermostat(p_, rate, strength), "gr_scene_set_thermostat");
        return *this;
    }
    /// Lees–Edwards shear at rate γ̇ (0: none).
    Scene &shear_rate(double rate) {
        detail::check(gr_scene_set_shear_rate(p_, rate), "gr_scene_set_shear_rate");
        return *this;
    }
    /// Rough disks: tangential restitution beta in [-1, 1] (-1 smooth), inertia factor q.
    Scene &roughness(double beta, double q = 0.5) {
        detail::check(gr_scene_set_roughness(p_, beta, q), "gr_scene_set_roughness");
        return *this;
    }
    /// Angular velocities of a given state's rough disks.
    Scene &spins(const std::vector<double> &w) {
        detail::check(gr_scene_set_spins(p_, w.data(), w.size()), "gr_scene_set_spins");
        return *this;
    }
    Scene &drive_seed(std::uint64_t seed) {
        detail::check(gr_scene_set_drive_seed(p_, seed), "gr_scene_set_drive_seed");
        return *this;
    }
    Scene &precision(Precision p) {
        detail::check(gr_scene_set_precision(p_, static_cast<std::int32_t>(p)),
                      "gr_scene_set_precision");
        return *this;
    }
    Scene &diameter(double sigma) {
        detail::check(gr_scene_set_diameter(p_, sigma), "gr_scene_set_diameter");
        return *this;
    }
    Scene &density(double rho) {
        detail::check(gr_scene_set_density(p_, rho), "gr_scene_set_density");
        return *this;
    }
    Scene &mass(double m) {
        detail::check(gr_scene_set_mass(p_, m), "gr_scene_set_mass");
        return *this;
    }
    /// Per-disk diameters and/or masses; an empty vector keeps the common value.
    Scene &per_disk(const std::vector<double> &diameters, const std::vector<double> &masses) {
        std::size_t n = diameters.empty() ? masses.size() : diameters.size();
        detail::check(gr_scene_set_per_disk(p_, diameters.empty() ? nullptr : diameters.data(),
                                            masses.empty() ? nullptr : masses.data(), n),
                      "gr_scene_set_per_disk");
        return *this;
    }
    Scene &seed(std::uint64_t s) {
        detail::check(gr_scene_set_seed(p_, s), "gr_scene_set_seed");
        return *this;
    }
    Scene &kt(double t) {
        detail::check(gr_scene_set_kt(p_, t), "gr_scene_set_kt");
        return *this;
    }
    Scene &thermalise(double collisions_per_particle) {
        detail::check(gr_scene_set_thermalise(p_, collisions_per_particle),
                      "gr_scene_set_thermalise");
        return *this;
    }
    Scene &arrangement(Arrangement a) {
        detail::check(gr_scene_set_arrangement(p_, static_cast<std::int32_t>(a)),
                      "gr_scene_set_arrangement");
        return *this;
    }
    Scene &engine_options(double cell_factor, double max_cells_per_disk, double collapse_rel,
                          std::uint32_t collapse_limit) {
        detail::check(gr_scene_set_engine_options(p_, cell_factor, max_cells_per_disk,
                                                  collapse_rel, collapse_limit),
                      "gr_scene_set_engine_options");
        return *this;
    }
    std::size_t n() const {
        std::size_t v = 0;
        detail::check(gr_scene_n(p_, &v), "gr_scene_n");
        return v;
    }
    /// The underlying handle (still owned by this object).
    const GrScene *get() const noexcept { return p_; }

private:
    explicit Scene(GrScene *p) noexcept : p_(p) {}
    GrScene *p_;
};

/// A running simulation (owns a GrSimulation).
class Simulation {
public:
    /// Builds and thermalises the scene (gr_simulation_new).
    explicit Simulation(const Scene &scene) : p_(nullptr) {
        detail::check(gr_simulation_new(scene.get(), &p_), "gr_simulation_new");
    }
    /// Restores a simulation from checkpoint bytes (gr_restore).
    static Simulation restore(const std::vector<std::uint8_t> &bytes) {
        GrSimulation *p = nullptr;
        detail::check(gr_restore(bytes.data(), bytes.size(), &p), "gr_restore");
        return Simulation(p);
    }
    /// Restores a simulation from a checkpoint file, streamed (gr_restore_from_file).
    static Simulation restore_from_file(const std::string &path) {
        GrSimulation *p = nullptr;
        detail::check(gr_restore_from_file(path.c_str(), &p), "gr_restore_from_file");
        return Simulation(p);
    }

    Simulation(Simulation &&o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
    Simulation &operator=(Simulation &&o) noexcept {
        if (this != &o) {
            gr_simulation_destroy(p_);
            p_ = std::exchange(o.p_, nullptr);
        }
        return *this;
    }
    Simulation(const Simulation &) = delete;
    Simulation &operator=(const Simulation &) = delete;
    ~Simulation() { gr_simulation_destroy(p_); }

    /// An independent copy that continues bit-identically.
    Simulation clone() const {
        GrSimulation *p = nullptr;
        detail::check(gr_simulation_clone(p_, &p), "gr_simulation_clone");
        return Simulation(p);
    }

    /// Processes one event; `event`, if given, receives what it was.
    Outcome step(Event *event = nullptr) {
        Event e;
        std::int32_t kind = GR_EVENT_NONE;
        std::int32_t st = detail::check(gr_step(p_, &kind, &e.a, &e.b), "gr_step");
        e.kind = static_cast<EventKind>(kind);
        if (event != nullptr) {
            *event = e;
        }
        return static_cast<Outcome>(st);
    }
    Outcome advance_to(double t, std::uint64_t max_events = UINT64_MAX) {
        return static_cast<Outcome>(
            detail::check(gr_advance_to_bounded(p_, t, max_events), "gr_advance_to"));
    }
    Outcome advance_collisions(std::uint64_t n, std::uint64_t max_events = UINT64_MAX) {
        return static_cast<Outcome>(detail::check(
            gr_advance_collisions_bounded(p_, n, max_events), "gr_advance_collisions"));
    }
    /// The law and the TC duration together (gr_set_restitution; tc defaults to off).
    void set_restitution(Law model, double value, double tc = 0.0) {
        detail::check(gr_set_restitution(p_, static_cast<std::int32_t>(model), value, tc),
                      "gr_set_restitution");
    }
    /// The collision law from now on; the TC duration stays (gr_simulation_set_restitution).
    void set_law(Law model, double value) {
        detail::check(
            gr_simulation_set_restitution(p_, static_cast<std::int32_t>(model), value),
            "gr_simulation_set_restitution");
    }
    /// The collision law from now on with two parameters (the threshold law: r, v0);
    /// the TC duration stays (gr_simulation_set_restitution_law).
    void set_law(Law model, double p1, double p2) {
        detail::check(
            gr_simulation_set_restitution_law(p_, static_cast<std::int32_t>(model), p1, p2),
            "gr_simulation_set_restitution_law");
    }
    /// The TC duration from now on; the law stays (gr_simulation_set_tc).
    void set_tc(double tc) { detail::check(gr_simulation_set_tc(p_, tc), "gr_simulation_set_tc"); }
    /// The collision law in force, with both parameters and t_c (gr_restitution_law).
    LawInForce law() const {
        std::int32_t m = 0;
        LawInForce out{Law::Elastic, 0.0, 0.0, 0.0};
        detail::check(gr_restitution_law(p_, &m, &out.p1, &out.p2, &out.tc),
                      "gr_restitution_law");
        out.model = static_cast<Law>(m);
        return out;
    }

    std::size_t n() const { return scalar<std::size_t>(gr_n, "gr_n"); }
    double time() const { return scalar<double>(gr_time, "gr_time"); }
    std::uint64_t collisions() const { return scalar<std::uint64_t>(gr_collisions, "gr_collisions"); }
    double kinetic_energy() const { return scalar<double>(gr_kinetic_energy, "gr_kinetic_energy"); }
    double rotational_energy() const {
        return scalar<double>(gr_rotational_energy, "gr_rotational_energy");
    }
    double angular_momentum() const {
        return scalar<double>(gr_angular_momentum, "gr_angular_momentum");
    }
    double initial_energy() const { return scalar<double>(gr_initial_energy, "gr_initial_energy"); }
    double potential_energy() const {
        return scalar<double>(gr_potential_energy, "gr_potential_energy");
    }
    double energy_injected() const { return scalar<double>(gr_energy_injected, "gr_energy_injected"); }
    /// The collision stress Σ r ⊗ Δp since time zero: xx, xy, yy.
    std::array<double, 3> collision_stress() const {
        std::array<double, 3> out{};
        double offset = 0.0;
        detail::check(gr_collision_stress(p_, out.data(), &offset), "gr_collision_stress");
        return out;
    }
    /// The Lees–Edwards offset δ now (0 without shear).
    double shear_offset() const {
        std::array<double, 3> out{};
        double offset = 0.0;
        detail::check(gr_collision_stress(p_, out.data(), &offset), "gr_collision_stress");
        return offset;
    }
    /// Normal momentum given to each wall since time zero: x lower, x upper, y lower, y upper.
    std::array<double, 4> wall_impulse() const {
        std::array<double, 4> out{};
        detail::check(gr_wall_impulse(p_, out.data()), "gr_wall_impulse");
        return out;
    }
    /// Energy each thermal wall has given the gas since time zero: x lower, x upper,
    /// y lower, y upper.
    std::array<double, 4> wall_heat() const {
        std::array<double, 4> out{};
        detail::check(gr_wall_heat(p_, out.data()), "gr_wall_heat");
        return out;
    }
    /// Tangential momentum the disks gave each wall since time zero (zeros unless
    /// a wall slides): x lower, x upper, y lower, y upper.
    std::array<double, 4> wall_traction() const {
        std::array<double, 4> out{};
        detail::check(gr_wall_traction(p_, out.data()), "gr_wall_traction");
        return out;
    }
    /// Lees–Edwards window events processed since time zero.
    std::uint64_t shear_window_count() const {
        return scalar<std::uint64_t>(gr_shear_window_count, "gr_shear_window_count");
    }
    double collision_virial() const {
        return scalar<double>(gr_collision_virial, "gr_collision_virial");
    }
    std::uint64_t state_hash() const { return scalar<std::uint64_t>(gr_state_hash, "gr_state_hash"); }
    bool is_polydisperse() const {
        return scalar<std::int32_t>(gr_is_polydisperse, "gr_is_polydisperse") != 0;
    }
    Precision precision() const {
        return static_cast<Precision>(scalar<std::int32_t>(gr_precision, "gr_precision"));
    }
    Counters counters() const {
        Counters c;
        detail::check(gr_counters(p_, &c.collisions, &c.crossings, &c.invalidated, &c.rebases),
                      "gr_counters");
        return c;
    }
    std::pair<double, double> momentum() const {
        std::pair<double, double> m;
        detail::check(gr_momentum(p_, &m.first, &m.second), "gr_momentum");
        return m;
    }
    std::pair<double, double> box_size() const {
        std::pair<double, double> b;
        detail::check(gr_box_size(p_, &b.first, &b.second), "gr_box_size");
        return b;
    }
    CollapseInfo collapse_info() const {
        CollapseInfo c;
        std::int32_t detected = 0;
        detail::check(gr_collapse_info(p_, &detected, &c.time, &c.a, &c.b, &c.burst, &c.stall_dt),
                      "gr_collapse_info");
        c.detected = detected != 0;
        return c;
    }

    /// Positions as 2N doubles x0, y0, x1, y1, ...
    std::vector<double> positions() const {
        return detail::read_array<double>(p_, gr_positions, "gr_positions");
    }
    /// Velocities as 2N doubles.
    std::vector<double> velocities() const {
        return detail::read_array<double>(p_, gr_velocities, "gr_velocities");
    }
    std::vector<double> diameters() const {
        return detail::read_array<double>(p_, gr_diameters, "gr_diameters");
    }
    /// Angular velocities of rough disks (empty for smooth ones).
    std::vector<double> spins() const {
        return detail::read_array<double>(p_, gr_spins, "gr_spins");
    }
    std::vector<double> masses() const {
        return detail::read_array<double>(p_, gr_masses, "gr_masses");
    }
    /// The whole state as checkpoint bytes (see restore()).
    std::vector<std::uint8_t> checkpoint() const {
        return detail::read_array<std::uint8_t>(p_, gr_checkpoint, "gr_checkpoint");
    }
    /// Streams the checkpoint to a file, with no copy in memory (gr_checkpoint_to_file).
    void checkpoint_to_file(const std::string &path) const {
        detail::check(gr_checkpoint_to_file(p_, path.c_str()), "gr_checkpoint_to_file");
    }

    /// The underlying handle (still owned by this object).
    const GrSimulation *get() const noexcept { return p_; }
    GrSimulation *get() noexcept { return p_; }

private:
    friend class TraceRecorder;
    explicit Simulation(GrSimulation *p) noexcept : p_(p) {}
    template <class T, class F>
    T scalar(F f, const char *what) const {
        T v{};
        detail::check(f(p_, &v), what);
        return v;
    }
    GrSimulation *p_;
};

// ---------------------------------------------------------------------------
// Observables (gr_observe_*, gr_clusters_*): every metric on a Simulation (its
// current configuration; the trajectory is untouched) and, for the configuration
// metrics, on a host Configuration from any code.

/// Whether a disk counts itself in its neighbourhood box (GR_CENTRAL_DISK_*).
enum class Central : std::int32_t {
    Counted = GR_CENTRAL_DISK_COUNTED,
    NotCounted = GR_CENTRAL_DISK_NOT_COUNTED,
};

/// Which kinetic energy sets the time unit of tau (GR_TAU_*).
enum class TauConvention : std::int32_t {
    InitialEnergy = GR_TAU_INITIAL_ENERGY,
    CurrentEnergy = GR_TAU_CURRENT_ENERGY,
};

/// A configuration of disks from a host: positions 2N doubles inside
/// [0, lx) x [0, ly), and per-disk diameters (N doubles) or, if `diameters` is
/// empty, one `diameter` for every disk.
struct Configuration {
    std::vector<double> positions;
    double lx = 1.0, ly = 1.0;
    std::vector<double> diameters;
    double diameter = 0.0;

    std::size_t n() const noexcept { return positions.size() / 2; }
    const double *diameters_ptr() const noexcept {
        return diameters.empty() ? nullptr : diameters.data();
    }
    void validate(const char *what) const {
        if (positions.size() % 2 != 0 ||
            (!diameters.empty() && diameters.size() != positions.size() / 2)) {
            throw Error(GR_ERR_INVALID_ARGUMENT,
                        std::string(what) +
                            ": positions must hold 2N doubles and diameters N (or none)");
        }
    }
};

/// Monte Carlo estimates of P(sigma_B), one entry per bullet size.
struct McEstimate {
    std::vector<double> p, std_error;
};

/// One wave vector of S(k).
struct SkPoint {
    double kx = 0.0, ky = 0.0, k = 0.0, s = 0.0;
};

/// A speed histogram: counts per bin over [0, v_max) and the speeds beyond.
struct SpeedHistogram {
    std::vector<std::uint64_t> counts;
    std::uint64_t outside = 0;
};

/// The virial pressure over a window.
struct Pressure {
    double pressure = 0.0, kt = 0.0, z = 0.0;
};

/// The collision rate over a window: whole system and per particle.
struct CollisionRate {
    double rate = 0.0, per_particle = 0.0;
};

/// The clusters of one configuration (owns a GrClusters; move-only).
class Clusters {
public:
    /// Clusters of the simulation's configuration for bond gap s (strict cutoff).
    explicit Clusters(const Simulation &sim, double gap = GR_DEFAULT_GAP) : p_(nullptr) {
        detail::check(gr_clusters_new(sim.get(), gap, &p_), "gr_clusters_new");
    }
    /// Clusters of a host configuration.
    explicit Clusters(const Configuration &c, double gap = GR_DEFAULT_GAP) : p_(nullptr) {
        c.validate("gr_clusters_new_arrays");
        detail::check(gr_clusters_new_arrays(c.positions.data(), c.n(), c.lx, c.ly,
                                             c.diameters_ptr(), c.diameter, gap, &p_),
                      "gr_clusters_new_arrays");
    }
    Clusters(Clusters &&o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
    Clusters &operator=(Clusters &&o) noexcept {
        std::swap(p_, o.p_);
        return *this;
    }
    Clusters(const Clusters &) = delete;
    Clusters &operator=(const Clusters &) = delete;
    ~Clusters() { gr_clusters_destroy(p_); }

    /// n_c, the largest cluster and how it wraps, bonds, percolation.
    GrClusterSummary summary() const {
        GrClusterSummary s{};
        detail::check(gr_clusters_summary(p_, &s), "gr_clusters_summary");
        return s;
    }
    /// M_1, ..., M_kmax (Eq. 1).
    std::vector<double> moments(std::uint32_t k_max) const {
        return detail::read_array<double>(
            p_,
            [k_max](const GrClusters *c, double *b, std::size_t l, std::size_t *w) {
                return gr_clusters_moments(c, k_max, b, l, w);
            },
            "gr_clusters_moments");
    }
    /// n_i for i = 0..largest.
    std::vector<std::uint64_t> size_distribution() const {
        return detail::read_array<std::uint64_t>(p_, gr_clusters_size_distribution,
                                                 "gr_clusters_size_distribution");
    }
    /// Size of each cluster, by label.
    std::vector<std::uint32_t> sizes() const {
        return detail::read_array<std::uint32_t>(p_, gr_clusters_sizes, "gr_clusters_sizes");
    }
    /// Cluster label of each disk.
    std::vector<std::uint32_t> labels() const {
        return detail::read_array<std::uint32_t>(p_, gr_clusters_labels, "gr_clusters_labels");
    }

private:
    GrClusters *p_;
};

namespace observe {

/// Neighbourhood count of every disk within R = alpha sigma.
inline std::vector<std::uint64_t> neighbourhood_counts(const Simulation &sim, double alpha,
                                                       Central central = Central::Counted) {
    return detail::read_array<std::uint64_t>(
        sim.get(),
        [alpha, central](const GrSimulation *s, std::uint64_t *b, std::size_t l,
                         std::size_t *w) {
            return gr_observe_neighbourhood_counts(s, alpha, static_cast<std::int32_t>(central),
                                                   b, l, w);
        },
        "gr_observe_neighbourhood_counts");
}

/// Histogram of the neighbourhood counts (entry k: boxes holding k disks).
inline std::vector<std::uint64_t> neighbourhood_histogram(const Simulation &sim, double alpha,
                                                          Central central = Central::Counted) {
    return detail::read_array<std::uint64_t>(
        sim.get(),
        [alpha, central](const GrSimulation *s, std::uint64_t *b, std::size_t l,
                         std::size_t *w) {
            return gr_observe_neighbourhood_histogram(
                s, alpha, static_cast<std::int32_t>(central), b, l, w);
        },
        "gr_observe_neighbourhood_histogram");
}

/// Neighbourhood counts of a host configuration.
inline std::vector<std::uint64_t> neighbourhood_counts(const Configuration &c, double alpha,
                                                       Central central = Central::Counted) {
    c.validate("gr_observe_neighbourhood_counts_arrays");
    return detail::read_array<std::uint64_t>(
        &c,
        [alpha, central](const Configuration *h, std::uint64_t *b, std::size_t l,
                         std::size_t *w) {
            return gr_observe_neighbourhood_counts_arrays(
                h->positions.data(), h->n(), h->lx, h->ly, h->diameters_ptr(), h->diameter,
                alpha, static_cast<std::int32_t>(central), b, l, w);
        },
        "gr_observe_neighbourhood_counts_arrays");
}

/// Neighbourhood histogram of a host configuration.
inline std::vector<std::uint64_t> neighbourhood_histogram(const Configuration &c, double alpha,
                                                          Central central = Central::Counted) {
    c.validate("gr_observe_neighbourhood_histogram_arrays");
    return detail::read_array<std::uint64_t>(
        &c,
        [alpha, central](const Configuration *h, std::uint64_t *b, std::size_t l,
                         std::size_t *w) {
            return gr_observe_neighbourhood_histogram_arrays(
                h->positions.data(), h->n(), h->lx, h->ly, h->diameters_ptr(), h->diameter,
                alpha, static_cast<std::int32_t>(central), b, l, w);
        },
        "gr_observe_neighbourhood_histogram_arrays");
}

/// Exact P(sigma_B) for each bullet diameter.
inline std::vector<double> anti_percolation(const Simulation &sim,
                                            const std::vector<double> &sigma_b) {
    std::vector<double> p(sigma_b.size());
    detail::check(gr_observe_anti_percolation(sim.get(), sigma_b.data(), sigma_b.size(), p.data()),
                  "gr_observe_anti_percolation");
    return p;
}

/// Exact P(sigma_B) of a host configuration.
inline std::vector<double> anti_percolation(const Configuration &c,
                                            const std::vector<double> &sigma_b) {
    c.validate("gr_observe_anti_percolation_arrays");
    std::vector<double> p(sigma_b.size());
    detail::check(gr_observe_anti_percolation_arrays(c.positions.data(), c.n(), c.lx, c.ly,
                                                     c.diameters_ptr(), c.diameter,
                                                     sigma_b.data(), sigma_b.size(), p.data()),
                  "gr_observe_anti_percolation_arrays");
    return p;
}

/// The paper's Monte Carlo P(sigma_B) with its standard error.
inline McEstimate anti_percolation_mc(const Simulation &sim, const std::vector<double> &sigma_b,
                                      std::uint64_t bullets = GR_PAPER_BULLETS,
                                      std::uint64_t seed = 0) {
    McEstimate e;
    e.p.resize(sigma_b.size());
    e.std_error.resize(sigma_b.size());
    detail::check(gr_observe_anti_percolation_mc(sim.get(), sigma_b.data(), sigma_b.size(),
                                                 bullets, seed, e.p.data(), e.std_error.data()),
                  "gr_observe_anti_percolation_mc");
    return e;
}

/// The Monte Carlo P(sigma_B) of a host configuration.
inline McEstimate anti_percolation_mc(const Configuration &c, const std::vector<double> &sigma_b,
                                      std::uint64_t bullets = GR_PAPER_BULLETS,
                                      std::uint64_t seed = 0) {
    c.validate("gr_observe_anti_percolation_mc_arrays");
    McEstimate e;
    e.p.resize(sigma_b.size());
    e.std_error.resize(sigma_b.size());
    detail::check(gr_observe_anti_percolation_mc_arrays(
                      c.positions.data(), c.n(), c.lx, c.ly, c.diameters_ptr(), c.diameter,
                      sigma_b.data(), sigma_b.size(), bullets, seed, e.p.data(),
                      e.std_error.data()),
                  "gr_observe_anti_percolation_mc_arrays");
    return e;
}

/// g(r) over `bins` equal bins of [r_min, r_max).
inline std::vector<double> radial_distribution(const Simulation &sim, double r_min, double r_max,
                                               std::size_t bins) {
    return detail::read_array<double>(
        sim.get(),
        [=](const GrSimulation *s, double *b, std::size_t l, std::size_t *w) {
            return gr_observe_radial_distribution(s, r_min, r_max, bins, b, l, w);
        },
        "gr_observe_radial_distribution");
}

/// g(r) of a host configuration.
inline std::vector<double> radial_distribution(const Configuration &c, double r_min,
                                               double r_max, std::size_t bins) {
    c.validate("gr_observe_radial_distribution_arrays");
    return detail::read_array<double>(
        &c,
        [=](const Configuration *h, double *b, std::size_t l, std::size_t *w) {
            return gr_observe_radial_distribution_arrays(h->positions.data(), h->n(), h->lx,
                                                         h->ly, h->diameters_ptr(), h->diameter,
                                                         r_min, r_max, bins, b, l, w);
        },
        "gr_observe_radial_distribution_arrays");
}

namespace detail_sk {
inline std::vector<SkPoint> points(const std::vector<double> &raw) {
    std::vector<SkPoint> out(raw.size() / 4);
    for (std::size_t i = 0; i < out.size(); i++) {
        out[i] = SkPoint{raw[4 * i], raw[4 * i + 1], raw[4 * i + 2], raw[4 * i + 3]};
    }
    return out;
}
}  // namespace detail_sk

/// S(k) at every reciprocal-lattice vector with 0 < |k| <= k_max, sorted by |k|.
inline std::vector<SkPoint> structure_factor(const Simulation &sim, double k_max) {
    return detail_sk::points(detail::read_array<double>(
        sim.get(),
        [k_max](const GrSimulation *s, double *b, std::size_t l, std::size_t *w) {
            return gr_observe_structure_factor(s, k_max, b, l, w);
        },
        "gr_observe_structure_factor"));
}

/// S(k) of a host configuration.
inline std::vector<SkPoint> structure_factor(const Configuration &c, double k_max) {
    c.validate("gr_observe_structure_factor_arrays");
    return detail_sk::points(detail::read_array<double>(
        &c,
        [k_max](const Configuration *h, double *b, std::size_t l, std::size_t *w) {
            return gr_observe_structure_factor_arrays(h->positions.data(), h->n(), h->lx,
                                                      h->ly, h->diameters_ptr(), h->diameter,
                                                      k_max, b, l, w);
        },
        "gr_observe_structure_factor_arrays"));
}

/// The fourth cumulant a2 of the peculiar velocities.
inline double a2(const Simulation &sim) {
    double v = 0.0;
    detail::check(gr_observe_a2(sim.get(), &v), "gr_observe_a2");
    return v;
}

/// The histogram of peculiar speeds over [0, v_max).
inline SpeedHistogram speed_histogram(const Simulation &sim, double v_max, std::size_t bins) {
    SpeedHistogram h;
    std::size_t n = 0;
    detail::check(gr_observe_speed_histogram(sim.get(), v_max, bins, nullptr, 0, &n, &h.outside),
                  "gr_observe_speed_histogram");
    h.counts.resize(n);
    detail::check(gr_observe_speed_histogram(sim.get(), v_max, bins, h.counts.data(),
                                             h.counts.size(), &n, &h.outside),
                  "gr_observe_speed_histogram");
    return h;
}

/// Granular temperature kT in the centre-of-mass frame.
inline double temperature(const Simulation &sim) {
    double v = 0.0;
    detail::check(gr_observe_temperature(sim.get(), &v), "gr_observe_temperature");
    return v;
}

/// Collisions per particle 2 N_col / N.
inline double collisions_per_particle(const Simulation &sim) {
    double v = 0.0;
    detail::check(gr_observe_collisions_per_particle(sim.get(), &v),
                  "gr_observe_collisions_per_particle");
    return v;
}

/// The paper's dimensionless time tau (Eqs. 14-15).
inline double tau(const Simulation &sim,
                  TauConvention convention = TauConvention::InitialEnergy) {
    double v = 0.0;
    detail::check(gr_observe_tau(sim.get(), static_cast<std::int32_t>(convention), &v),
                  "gr_observe_tau");
    return v;
}

/// The simulation's scalar state now (one end of a window).
inline GrSample sample(const Simulation &sim) {
    GrSample s{};
    detail::check(gr_observe_sample(sim.get(), &s), "gr_observe_sample");
    return s;
}

/// The virial pressure over the window from a to b.
inline Pressure virial_pressure(const GrSample &a, const GrSample &b) {
    Pressure p;
    detail::check(gr_observe_virial_pressure(&a, &b, &p.pressure, &p.kt, &p.z),
                  "gr_observe_virial_pressure");
    return p;
}

/// The collision rate over the window from a to b.
inline CollisionRate collision_rate(const GrSample &a, const GrSample &b) {
    CollisionRate r;
    detail::check(gr_observe_collision_rate(&a, &b, &r.rate, &r.per_particle),
                  "gr_observe_collision_rate");
    return r;
}

}  // namespace observe

/// What a trace records per event (GR_TRACE_*).
enum class TraceDetail : std::int32_t {
    Hashes = GR_TRACE_HASHES,
    Collisions = GR_TRACE_COLLISIONS,
    Events = GR_TRACE_EVENTS,
};

/// Records a copy of a simulation's run into a trace file (owns a GrTraceRecorder).
class TraceRecorder {
public:
    /// Starts the trace file `path` from `sim`'s present state (gr_trace_record_start).
    TraceRecorder(const Simulation &sim, const std::string &path,
                  TraceDetail detail = TraceDetail::Hashes, std::uint64_t hash_every = 1000,
                  std::uint64_t checkpoint_every = 1000000, const std::string &scene = "")
        : p_(nullptr) {
        detail::check(gr_trace_record_start(sim.get(), path.c_str(),
                                            static_cast<std::int32_t>(detail), hash_every,
                                            checkpoint_every, scene.c_str(), &p_),
                      "gr_trace_record_start");
    }
    TraceRecorder(const TraceRecorder &) = delete;
    TraceRecorder &operator=(const TraceRecorder &) = delete;
    ~TraceRecorder() { gr_trace_recorder_destroy(p_); }

    /// Processes and records one event.
    Outcome step(EventKind *kind = nullptr) {
        std::int32_t k = GR_EVENT_NONE;
        std::int32_t st = detail::check(gr_trace_record_step(p_, &k), "gr_trace_record_step");
        if (kind != nullptr) {
            *kind = static_cast<EventKind>(k);
        }
        return static_cast<Outcome>(st);
    }
    /// Processes and records events until n more collisions have happened.
    Outcome advance_collisions(std::uint64_t n) {
        return static_cast<Outcome>(detail::check(gr_trace_record_advance_collisions(p_, n),
                                                  "gr_trace_record_advance_collisions"));
    }
    /// As set_restitution with two parameters (the threshold law: r, v0).
    void set_restitution(Law model, double p1, double p2, double tc) {
        detail::check(gr_trace_record_set_restitution_law(p_, static_cast<std::int32_t>(model),
                                                          p1, p2, tc),
                      "gr_trace_record_set_restitution_law");
    }
    /// Changes the collision law from now on, and records the change.
    void set_restitution(Law model, double value, double tc) {
        detail::check(gr_trace_record_set_restitution(p_, static_cast<std::int32_t>(model),
                                                      value, tc),
                      "gr_trace_record_set_restitution");
    }
    /// Events recorded so far.
    std::uint64_t events() const {
        std::uint64_t n = 0;
        detail::check(gr_trace_record_events(p_, &n), "gr_trace_record_events");
        return n;
    }
    /// Writes the end record and closes the file; returns the run's final state.
    Simulation finish() {
        GrSimulation *p = nullptr;
        detail::check(gr_trace_record_finish(p_, &p), "gr_trace_record_finish");
        return Simulation(p);
    }

private:
    GrTraceRecorder *p_;
};

/// The result of comparing two runs: agreement, or the first divergence.
struct TraceComparison {
    /// Whether the runs agree.
    bool agree = true;
    /// The first divergence (field GR_FIELD_NONE when they agree).
    GrDivergence divergence{};
    /// The library's description of the divergence (empty when they agree).
    std::string message;
};

namespace detail {
inline TraceComparison compared(std::int32_t st, const GrDivergence &d, const char *what) {
    TraceComparison c;
    c.divergence = d;
    if (st == GR_DIVERGED) {
        c.agree = false;
        c.message = last_message();
    } else {
        check(st, what);
    }
    return c;
}
}  // namespace detail

/// Replays the trace file with this library and compares everything it recorded
/// (gr_trace_verify_file). Throws Error for a file that cannot be read or is damaged.
inline TraceComparison verify_trace(const std::string &path) {
    GrDivergence d{};
    std::int32_t st = gr_trace_verify_file(path.c_str(), &d);
    return detail::compared(st, d, "gr_trace_verify_file");
}

/// Compares two trace files (gr_trace_diff_files).
inline TraceComparison diff_traces(const std::string &a, const std::string &b) {
    GrDivergence d{};
    std::int32_t st = gr_trace_diff_files(a.c_str(), b.c_str(), &d);
    return detail::compared(st, d, "gr_trace_diff_files");
}

inline Scene Scene::from(const Simulation &sim) {
    GrScene *p = nullptr;
    detail::check(gr_scene_from_simulation(sim.get(), &p), "gr_scene_from_simulation");
    return Scene(p);
}

}  // namespace granular

#endif  // GRANULAR_HPP
