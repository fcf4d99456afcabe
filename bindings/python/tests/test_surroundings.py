"""Walls, gravity, the thermostat and Lees-Edwards shear from Python: the options
round-trip, change the trajectory as the physics says, keep the engine's
determinism (chunks, copies, checkpoints), and bad input or a refused observable
raises the typed exception with the library's message. The bits against the Rust
engine are test_hashes.py's golden scenes walls_gravity, thermal_thermostat and
lees_edwards."""

import copy
import math
import pickle

import numpy as np
import pytest

import granular
from granular import observe

Wall, WallPair, Thermostat = granular.Wall, granular.WallPair, granular.Thermostat
CV = granular.Restitution.contact_velocity


def one_disk(y, gravity=(0.0, -2.0), walls_y=None, diameter=0.1, mass=1.5):
    """One disk at rest at (0.5, y) in the unit box, walls on y."""
    scene = granular.Scene.given(
        np.array([[0.5, y]]), np.zeros((1, 2)), (1.0, 1.0), diameter=diameter, mass=mass,
        walls_y=walls_y if walls_y is not None else WallPair.hard(), gravity=gravity,
    )
    return granular.Simulation(scene)


def walled_driven(**kw):
    """Every surrounding that a box with walls takes at once: hard walls on x, a
    thermal floor and a hard lid on y, gravity along both, a thermostat."""
    options = dict(
        seed=3, thermalise=1.0, restitution=CV(0.9), walls_x=WallPair.hard(0.8),
        walls_y=(Wall.thermal(2.0), Wall.hard()), gravity=(0.2, -1.0),
        thermostat=Thermostat(0.5, 0.1), drive_seed=9,
    )
    options.update(kw)
    return granular.Scene.lattice(300, 0.25, **options)


def sheared(rate=2.0, **kw):
    return granular.Scene.lattice(400, 0.25, seed=1, thermalise=1.0, restitution=CV(0.9),
                                  shear_rate=rate, **kw)


def test_options_round_trip_through_scene_simulation_and_checkpoint():
    periodic = granular.Scene.lattice(100, 0.25)
    assert (periodic.walls_x, periodic.walls_y, periodic.gravity, periodic.thermostat,
            periodic.shear_rate, periodic.drive_seed) == (None, None, (0.0, 0.0), None, 0.0, 0)
    scene = walled_driven()
    assert scene.walls_x == WallPair.hard(0.8) == WallPair(Wall.hard(0.8), Wall.hard(0.8))
    assert scene.walls_y == WallPair(Wall.thermal(2.0), Wall.hard(1.0))  # the tuple's order
    assert scene.gravity == (0.2, -1.0) and scene.drive_seed == 9
    assert scene.thermostat == Thermostat(0.5, 0.1) and scene.shear_rate == 0.0
    lower, upper = scene.walls_y.lower, scene.walls_y.upper
    assert (lower.kind, lower.kt, lower.restitution) == ("thermal", 2.0, None)
    assert (upper.kind, upper.kt, upper.restitution) == ("hard", None, 1.0)
    assert (scene.thermostat.rate, scene.thermostat.strength) == (0.5, 0.1)
    assert "WallPair(Wall.thermal(2.0), Wall.hard(1.0))" in repr(scene)
    assert "Thermostat(rate=0.5, strength=0.1)" in repr(scene)
    sim = granular.Simulation(scene)
    assert sim.advance_collisions(500).reached
    for s in (sim, granular.Simulation.restore(sim.checkpoint()), pickle.loads(pickle.dumps(sim))):
        assert (s.walls_x, s.walls_y, s.gravity, s.thermostat, s.shear_rate) == (
            scene.walls_x, scene.walls_y, scene.gravity, scene.thermostat, 0.0)
    assert "walls_y WallPair(Wall.thermal(2.0), Wall.hard(1.0))" in repr(sim)
    s = granular.Simulation(sheared(3.0))
    assert s.shear_rate == 3.0 and s.walls_x is None and s.walls_y is None and s.gravity == (0.0, 0.0)
    plain = granular.Simulation(periodic)
    assert (plain.walls_x, plain.walls_y, plain.thermostat, plain.shear_rate, plain.shear_offset,
            plain.potential_energy, plain.energy_injected, plain.wall_impulse, plain.wall_heat,
            plain.collision_stress) == (None, None, None, 0.0, 0.0, 0.0, 0.0,
                                        ((0.0, 0.0), (0.0, 0.0)), ((0.0, 0.0), (0.0, 0.0)),
                                        (0.0, 0.0, 0.0))


def test_a_disk_dropped_under_gravity_bounces_off_the_floor():
    """Free fall from rest: the floor is touched at t = sqrt(2 (y0 - r) / g) with
    speed g t, and takes the impulse (1 + e) m v; the lid and the x axis none."""
    g, y0, r, m, e = 2.0, 0.8, 0.05, 1.5, 0.5
    sim = one_disk(y0, gravity=(0.0, -g), walls_y=(Wall.hard(e), Wall.hard()), mass=m)
    assert sim.potential_energy == pytest.approx(m * g * y0, rel=1e-15)
    t_hit = math.sqrt(2 * (y0 - r) / g)
    assert sim.advance_to(0.5 * t_hit).reached
    assert sim.positions[0, 1] == pytest.approx(y0 - 0.5 * g * (0.5 * t_hit) ** 2, rel=1e-14)
    assert sim.velocities[0, 1] == pytest.approx(-g * 0.5 * t_hit, rel=1e-14)
    while True:
        step = sim.step()
        if step.event.kind == "wall":
            break
        assert step.event.kind == "cell_crossing"
    assert (step.event.a, step.event.b) == (0, None) and step.outcome.kind == "reached"
    v = g * t_hit
    assert sim.time == pytest.approx(t_hit, rel=1e-14)
    assert sim.velocities[0, 1] == pytest.approx(e * v, rel=1e-14)
    impulse = sim.wall_impulse
    assert impulse[1][0] == pytest.approx((1 + e) * m * v, rel=1e-14)
    assert impulse[1][1] == 0.0 and impulse[0] == (0.0, 0.0)
    assert sim.counters.walls == 1 and sim.collisions == 0
    # The energy the floor took: the share 1 - e^2 of the impact's kinetic energy.
    lost = m * g * y0 - (sim.kinetic_energy + sim.potential_energy)
    assert lost == pytest.approx((1 - e * e) * 0.5 * m * v * v, rel=1e-12)
    assert sim.energy_injected == 0.0 and sim.wall_heat == ((0.0, 0.0), (0.0, 0.0))


def test_energy_is_conserved_in_an_elastic_walled_box_under_gravity():
    """Kinetic + potential energy stays put to 1e-12 relative over 10^4 elastic
    collisions and about 10^3 wall contacts; every wall takes a push."""
    scene = granular.Scene.lattice(300, 0.3, seed=2, thermalise=1.0, walls_x=WallPair.hard(),
                                   walls_y=WallPair.hard(), gravity=(0.3, -5.0))
    sim = granular.Simulation(scene)
    e0 = sim.kinetic_energy + sim.potential_energy
    assert sim.potential_energy > 0
    for _ in range(10):
        assert sim.advance_collisions(1000).reached
        assert abs(sim.kinetic_energy + sim.potential_energy - e0) <= 1e-12 * e0
    assert sim.counters.walls > 500
    assert all(p > 0 for axis in sim.wall_impulse for p in axis)
    assert sim.energy_injected == 0.0 and sim.wall_heat == ((0.0, 0.0), (0.0, 0.0))


def test_thermostat_and_thermal_walls_inject_what_the_elastic_gas_gains():
    """Elastic collisions keep the energy, so the kinetic energy gained is the
    energy injected, by the kicks or by the thermal walls (their heat)."""
    kicked = granular.Simulation(granular.Scene.lattice(
        400, 0.25, seed=1, thermalise=1.0, kt=0.05, thermostat=Thermostat(1.0, 0.2), drive_seed=3))
    assert kicked.advance_to(1.0).reached
    gained = kicked.kinetic_energy - kicked.initial_energy
    assert kicked.energy_injected > 0
    assert gained == pytest.approx(kicked.energy_injected, rel=1e-12)
    kicks = kicked.counters.kicks
    assert abs(kicks - 400) < 5 * math.sqrt(400)  # Poisson, N x rate x t expected
    assert kicked.wall_heat == ((0.0, 0.0), (0.0, 0.0))
    heated = granular.Simulation(granular.Scene.lattice(
        400, 0.25, seed=1, thermalise=1.0, walls_y=(Wall.thermal(3.0), Wall.thermal(2.0)),
        drive_seed=3))
    assert heated.advance_to(1.0).reached
    heat = heated.wall_heat
    assert heat[0] == (0.0, 0.0) and heat[1][0] > 0 and heat[1][1] > 0
    assert heated.energy_injected == pytest.approx(heat[1][0] + heat[1][1], rel=1e-12)
    assert heated.kinetic_energy - heated.initial_energy == pytest.approx(
        heated.energy_injected, rel=1e-12)
    assert heated.counters.kicks == 0 and heated.counters.walls > 0


def test_shear_offset_follows_the_rate_and_the_flow_is_the_profile():
    rate, (lx, ly) = 2.0, (1.0, 1.0)
    sim = granular.Simulation(sheared(rate))
    assert sim.shear_offset == 0.0
    # The start carries the flow's profile: relative to it, the thermalised gas.
    p = observe.peculiar(sim)
    assert p.kt == pytest.approx(1.0, rel=0.1) and abs(p.mean_flow[0]) < 1e-12
    assert observe.temperature(sim) > p.kt  # the lab frame counts the flow
    w0, t0 = sim.collision_stress, sim.time
    for t in (0.1, 0.25, 0.3, 0.5):
        assert sim.advance_to(t).reached
        turns = (sim.shear_offset - rate * ly * t) / lx
        assert abs(turns - round(turns)) < 1e-12 and abs(sim.shear_offset) <= 0.5 * lx + 1e-12
    assert sim.counters.shear_windows > 0
    # The same as the plain-array function on the simulation's state.
    p = observe.peculiar(sim)
    q = observe.peculiar(sim.positions, sim.velocities, sim.masses, shear_rate=rate, ly=ly)
    assert (p.kinetic_stress, p.kt, p.mean_flow) == (q.kinetic_stress, q.kt, q.mean_flow)
    # The sheared gas carries momentum down the gradient: P_xy < 0 (viscosity > 0).
    w1 = sim.collision_stress
    assert p.kinetic_stress[1] < 0 and (w1[1] - w0[1]) / (sim.time - t0) < 0


def test_event_kinds_match_the_counters():
    """Every step's event is counted in its counter: the wall and kick events of a
    walled driven box, the shear windows of a sheared one (without a disk)."""
    fields = ("collisions", "crossings", "invalidated", "walls", "kicks", "shear_windows")
    kinds = {"collision": "collisions", "cell_crossing": "crossings", "invalidated": "invalidated",
             "wall": "walls", "kick": "kicks", "shear_window": "shear_windows"}
    for scene, wanted in ((walled_driven(), {"wall", "kick"}), (sheared(), {"shear_window"})):
        sim = granular.Simulation(scene)
        before = sim.counters
        seen = dict.fromkeys(fields, 0)
        for _ in range(3000):
            event = sim.step().event
            seen[kinds[event.kind]] += 1
            if event.kind == "shear_window":
                assert event.a is None and event.b is None and repr(event) == "<Event shear_window>"
            elif event.kind == "collision":
                assert event.b is not None
            else:
                assert 0 <= event.a < sim.n and event.b is None
        after = sim.counters
        assert {f: getattr(after, f) - getattr(before, f) for f in fields} == seen
        assert all(seen[kinds[k]] > 0 for k in wanted)
        # An event budget counts these events too.
        start = sim.counters
        assert sim.advance_collisions_bounded(10**6, 25).kind == "budget_exhausted"
        assert sum(getattr(sim.counters, f) - getattr(start, f) for f in fields) == 25


def test_driven_runs_are_deterministic_across_chunks_copies_and_checkpoints():
    """The thermostat and the thermal walls draw from the drive_seed stream, whose
    position the checkpoint holds: a restored, copied or pickled run and one
    advanced in many small steps end in the bits of one call."""
    one = granular.Simulation(walled_driven())
    assert one.advance_to(0.4).reached
    many = granular.Simulation(walled_driven())
    for k in range(1, 41):
        assert many.advance_to(0.4 * k / 40).reached
        if k == 20:
            many = granular.Simulation.restore(many.checkpoint())
            twin, pickled = copy.deepcopy(many), pickle.loads(pickle.dumps(many))
    assert many.time == one.time == 0.4 and many.state_hash == one.state_hash
    assert np.array_equal(many.positions, one.positions)
    assert np.array_equal(many.velocities, one.velocities)
    assert many.energy_injected == one.energy_injected and many.wall_heat == one.wall_heat
    for other in (twin, pickled):
        assert other.advance_to(0.4).reached and other.state_hash == one.state_hash
    assert granular.Simulation(walled_driven()).state_hash == granular.Simulation(walled_driven()).state_hash
    # drive_seed moves only the driving: the same start, another run.
    other = granular.Simulation(walled_driven(drive_seed=10))
    first = granular.Simulation(walled_driven())
    assert np.array_equal(other.positions, first.positions)
    assert np.array_equal(other.velocities, first.velocities)
    assert other.advance_to(0.4).reached and other.state_hash != one.state_hash
    assert one.counters.kicks > 0 and one.counters.walls > 0


BAD_SCENES = [
    (dict(walls_y=WallPair.hard(-0.1)),
     r"^parameter `walls\.y\.lower` = -0\.1 is invalid: allowed in \[0, 1\] \(a hard wall's normal restitution\)$"),
    (dict(walls_x=(Wall.hard(), Wall.hard(1.5))),
     r"^parameter `walls\.x\.upper` = 1\.5 is invalid: allowed in \[0, 1\] \(a hard wall's normal restitution\)$"),
    (dict(walls_x=(Wall.thermal(0.0), Wall.hard())),
     r"^parameter `walls\.x\.lower` = 0 is invalid: allowed finite, > 0 \(a thermal wall's kT\)$"),
    (dict(walls_y=(Wall.hard(), Wall.thermal(-2.0))),
     r"^parameter `walls\.y\.upper` = -2 is invalid: allowed finite, > 0 \(a thermal wall's kT\)$"),
    (dict(walls_y=WallPair.hard(float("nan"))), r"^parameter `walls\.y\.lower` = NaN is invalid"),
    (dict(gravity=(0.0, -1.0)),
     r"^parameter `gravity\[1\]` = -1 is invalid: allowed 0 unless y is bounded by walls"),
    (dict(gravity=(1.0, -1.0), walls_y=WallPair.hard()),
     r"^parameter `gravity\[0\]` = 1 is invalid: allowed 0 unless x is bounded by walls"),
    (dict(gravity=(0.0, float("inf")), walls_y=WallPair.hard()),
     r"^parameter `gravity\[1\]` = inf is invalid: allowed finite$"),
    (dict(thermostat=Thermostat(0.0, 1.0)),
     r"^parameter `thermostat\.rate` = 0 is invalid: allowed finite, > 0 kicks per disk per unit time$"),
    (dict(thermostat=Thermostat(1.0, -0.5)),
     r"^parameter `thermostat\.strength` = -0\.5 is invalid: allowed finite, > 0$"),
    (dict(shear_rate=1.0, walls_y=WallPair.hard()),
     r"^parameter `shear_rate` = 1 is invalid: allowed 0 unless both axes are periodic"),
    (dict(shear_rate=float("nan")), r"^parameter `shear_rate` = NaN is invalid: allowed finite$"),
    (dict(walls_y=WallPair.hard(), precision="f32"),
     r"^parameter `precision` = 24 is invalid: allowed f64 \(53 bits\) for scenes with walls"),
    (dict(thermostat=Thermostat(1.0, 1.0), precision="double_double"),
     r"^parameter `precision` = 106 is invalid: allowed f64"),
]


@pytest.mark.parametrize("options,message", BAD_SCENES)
def test_bad_surroundings_raise_scene_errors_with_the_library_message(options, message):
    scene = granular.Scene.lattice(100, 0.25, **options)  # nothing checked yet
    with pytest.raises(granular.SceneError, match=message):
        granular.Simulation(scene)


def test_bad_surroundings_beyond_the_checks_of_each_option():
    # Lees-Edwards boundaries need a box of 5 x 3 cells.
    with pytest.raises(granular.SceneError, match=r"allowed a box of at least 5 x 3 cells"):
        granular.Simulation(granular.Scene.lattice(10, 0.25, shear_rate=1.0))
    # A given centre closer to a wall than its radius.
    with pytest.raises(granular.SceneError,
                       match=r"^disk 0: centre at y = 0\.02 is closer than its radius 0\.05 to a wall$"):
        one_disk(0.02)
    with pytest.raises(TypeError, match=r"`walls_x` must be a WallPair, a \(lower, upper\) tuple of Walls"):
        granular.Scene.lattice(10, 0.25, walls_x=1.0)
    with pytest.raises(TypeError, match="`walls_y` must be"):
        granular.Scene.lattice(10, 0.25, walls_y=(Wall.hard(),))
    with pytest.raises(TypeError, match="`walls_y` must be"):
        granular.Scene.given(np.array([[0.5, 0.5]]), np.zeros((1, 2)), (1.0, 1.0),
                             walls_y=(Wall.hard(), 1.0))
    with pytest.raises(TypeError, match="thermostat"):
        granular.Scene.lattice(10, 0.25, thermostat=(1.0, 1.0))
    with pytest.raises(OverflowError):
        granular.Scene.lattice(10, 0.25, drive_seed=-1)


def test_observables_take_sliding_boundaries_and_torus_metrics_refuse_walls():
    """The library's ObserveError, never a crash: clusters, neighbourhoods, g(r) and
    the Monte Carlo P(sigma_B) measure through a sliding boundary's offset images,
    while S(k) and the exact P(sigma_B) refuse it; g(r), S(k) and the exact
    P(sigma_B) refuse walls, which clusters, neighbourhoods and the Monte Carlo
    P(sigma_B) take."""
    sim = granular.Simulation(sheared())
    walled = granular.Simulation(granular.Scene.lattice(
        400, 0.25, seed=1, thermalise=1.0, walls_x=WallPair.hard(), walls_y=WallPair.hard()))
    sizes, bullets = np.array([0.01]), np.array([[0.5, 0.5]])
    structural = {
        "clusters": lambda s: observe.clusters(s),
        "neighbourhood": lambda s: observe.neighbourhood(s, 2.0),
        "anti_percolation_mc": lambda s: observe.anti_percolation_mc(s, sizes, bullets=100),
        "count_passing": lambda s: observe.count_passing(s, sizes, bullets),
        "anti_percolation": lambda s: observe.anti_percolation(s, 0.01),
        "radial_distribution": lambda s: observe.radial_distribution(s, 0.0, 0.1, 10),
        "structure_factor": lambda s: observe.structure_factor(s, 30.0),
        "RadialDistribution.add": lambda s: observe.RadialDistribution(0.0, 0.1, 10).add(s),
    }
    sliding = r"is not available in a box with a sliding Lees-Edwards boundary"
    for name in ("anti_percolation", "structure_factor"):
        with pytest.raises(granular.ObserveError, match=sliding):
            structural[name](sim)
    n = len(sim.positions)
    assert sum(observe.clusters(sim).sizes) == n
    assert observe.neighbourhood(sim, 2.0).mean_count() > 0
    assert 0 < observe.anti_percolation_mc(sim, sizes, bullets=1000).p[0] < 1
    structural["count_passing"](sim)
    structural["radial_distribution"](sim)
    structural["RadialDistribution.add"](sim)
    for name in ("anti_percolation", "radial_distribution", "structure_factor", "RadialDistribution.add"):
        with pytest.raises(granular.ObserveError, match=r"and this box has walls \("):
            structural[name](walled)
    assert sum(observe.clusters(walled).sizes) == 400
    assert observe.neighbourhood(walled, 2.0).mean_count() > 0
    assert 0 < observe.anti_percolation_mc(walled, sizes, bullets=1000).p[0] < 1
    # What takes velocities or scalars still measures, the peculiar motion included.
    assert observe.peculiar(sim).kt > 0 and observe.a2(sim) == observe.a2(sim.velocities)
    assert observe.temperature(sim) > 0 and observe.peculiar(walled).kt > 0


def test_peculiar_of_arrays():
    pos = np.array([[0.1, 0.2], [0.5, 0.7], [0.9, 0.4]])
    vel = np.column_stack([2.0 * (pos[:, 1] - 0.5) + 0.3, np.full(3, -0.1)])
    p = observe.peculiar(pos, vel, 1.0, shear_rate=2.0, ly=1.0)
    assert p.kt < 1e-30 and max(abs(x) for x in p.kinetic_stress) < 1e-30
    assert p.mean_flow == pytest.approx((0.3, -0.1), abs=1e-15)
    diag = np.array([[1.0, 1.0], [-1.0, -1.0], [1.0, 1.0], [-1.0, -1.0]])
    q = observe.peculiar(np.full((4, 2), 0.5), diag, np.ones(4), ly=1.0)
    assert q.kinetic_stress == (4.0, 4.0, 4.0) and q.kt == 8.0 / 6.0
    assert "Peculiar(kinetic_stress=(4.0, 4.0, 4.0)" in repr(q)
    with pytest.raises(granular.ObserveError, match="^peculiar motion \\(it needs at least two disks\\) must not be empty$"):
        observe.peculiar(pos[:1], vel[:1], 1.0, ly=1.0)
    with pytest.raises(granular.ObserveError, match="^array `masses` has length 2, expected 3"):
        observe.peculiar(pos, vel, np.ones(2), ly=1.0)
    with pytest.raises(granular.ObserveError, match="^parameter `shear_rate` = 1 is invalid: allowed finite, with a finite box height > 0$"):
        observe.peculiar(pos, vel, 1.0, shear_rate=1.0, ly=0.0)
    with pytest.raises(TypeError, match="needs velocities, masses"):
        observe.peculiar(pos, vel, 1.0)
    sim = granular.Simulation(granular.Scene.lattice(50, 0.25, seed=1))
    with pytest.raises(TypeError, match="come from the simulation"):
        observe.peculiar(sim, ly=1.0)


def test_sliding_walls_drag_the_gas_and_keep_the_momentum_ledger():
    """Thermal walls sliding at -2 and +2 (plane Couette flow): the option
    round-trips, the gas drags each wall against its motion (traction, the
    momentum the wall takes, > 0 on the lower wall moving at -2, < 0 on the
    upper), the gas's x momentum changes by exactly minus what the walls took, and a
    checkpoint carries the traction. A still thermal wall tracks none."""
    lower, upper = Wall.thermal(1.0, speed=-2.0), Wall.thermal(1.0, speed=2.0)
    assert (lower.kind, lower.kt, lower.speed) == ("thermal", 1.0, -2.0)
    assert repr(upper) == "Wall.thermal(1.0, speed=2.0)"
    assert Wall.thermal(1.0).speed is None
    sim = granular.Simulation(granular.Scene.lattice(
        400, 0.25, seed=1, thermalise=1.0, walls_y=(lower, upper), drive_seed=3))
    p0 = sim.velocities[:, 0].sum()
    assert sim.wall_traction == ((0.0, 0.0), (0.0, 0.0))
    assert sim.advance_to(5.0).reached
    traction = sim.wall_traction
    assert traction[0] == (0.0, 0.0)
    assert traction[1][0] > 0 > traction[1][1]
    gained = sim.velocities[:, 0].sum() - p0
    assert gained == pytest.approx(-(traction[1][0] + traction[1][1]), abs=1e-9 * 400)
    back = granular.Simulation.restore(sim.checkpoint())
    assert back.wall_traction == traction and back.state_hash == sim.state_hash
    still = granular.Simulation(granular.Scene.lattice(
        100, 0.25, walls_y=(Wall.thermal(1.0), Wall.hard())))
    assert still.wall_traction is None
    with pytest.raises(granular.SceneError, match="walls.y.upper"):
        granular.Simulation(granular.Scene.lattice(
            100, 0.25, walls_y=(Wall.hard(), Wall.thermal(1.0, speed=math.inf))))


def test_a_vibrating_wall_round_trips_through_scene_simulation_and_checkpoint():
    """Wall.vibrating: its kind, parameters and repr; the other kinds have no
    amplitude or frequency; the wall round-trips through the scene, the
    simulation, its checkpoint and pickle."""
    w = Wall.vibrating(1.0, 0.1, 20.0)
    assert (w.kind, w.restitution, w.amplitude, w.frequency, w.kt, w.speed) == (
        "vibrating", 1.0, 0.1, 20.0, None, None)
    assert repr(w) == "Wall.vibrating(1.0, 0.1, 20.0)"
    assert w == Wall.vibrating(1.0, 0.1, 20.0) != Wall.vibrating(0.9, 0.1, 20.0)
    for other in (Wall.hard(0.5), Wall.thermal(2.0), Wall.thermal(1.0, speed=3.0)):
        assert other.amplitude is None and other.frequency is None
    assert Wall.thermal(1.0, speed=3.0).kind == "thermal"  # a sliding wall is thermal
    pair = WallPair(w, Wall.hard())
    assert repr(pair) == "WallPair(Wall.vibrating(1.0, 0.1, 20.0), Wall.hard(1.0))"
    scene = granular.Scene.lattice(100, 0.1, seed=2, thermalise=1.0, walls_y=pair,
                                   gravity=(0.0, -1.0))
    assert scene.walls_y == pair and "WallPair(Wall.vibrating(1.0, 0.1, 20.0)" in repr(scene)
    sim = granular.Simulation(scene)
    assert sim.advance_collisions(500).reached
    for s in (sim, granular.Simulation.restore(sim.checkpoint()), pickle.loads(pickle.dumps(sim))):
        assert s.walls_y == pair and s.walls_y.lower.kind == "vibrating"


def vibrated_bed(floor, r, seed=1):
    """200 unit disks in a box 40 wide and 100 tall under g = 1 over `floor`, under
    an elastic lid, colliding with r (contact velocity)."""
    return granular.Scene.lattice(
        200, sigma=1.0, box=(40.0, 100.0), seed=seed, kt=4.0, thermalise=5.0,
        walls_y=(floor, Wall.hard()), gravity=(0.0, -1.0), restitution=CV(r))


# Peak floor speed V = A omega = 2 at Gamma = A omega^2 / g = 3.
FLOOR = Wall.vibrating(1.0, 4.0 / 3.0, 1.5)


def test_a_vibrated_bed_gains_exactly_the_energy_its_floor_injects():
    """Elastic disks over an elastic vibrating floor: what they gain, kinetic plus
    potential, is the floor's work (energy_injected) to 1e-9. Inelastic disks: the
    floor keeps the bed hot (a hard floor lets it cool), and its work grows; the
    run gives the same bits chunked and restored."""
    sim = granular.Simulation(vibrated_bed(FLOOR, 1.0))
    e0 = sim.kinetic_energy + sim.potential_energy
    assert sim.energy_injected == 0.0
    for _ in range(4):
        assert sim.advance_collisions(5000).reached
        e = sim.kinetic_energy + sim.potential_energy
        assert e - e0 == pytest.approx(sim.energy_injected, abs=1e-9 * e)
    assert sim.energy_injected > 0.1 * e0 and sim.counters.walls > 1000

    hot = granular.Simulation(vibrated_bed(FLOOR, 0.9))
    cold = granular.Simulation(vibrated_bed(Wall.hard(), 0.9))
    assert hot.advance_collisions(10000).reached
    half = hot.energy_injected
    assert hot.advance_collisions(10000).reached and cold.advance_collisions(20000).reached
    assert 0.0 < half < 0.8 * hot.energy_injected
    assert hot.kinetic_energy > 5.0 * cold.kinetic_energy, (hot.kinetic_energy, cold.kinetic_energy)
    assert cold.energy_injected == 0.0

    chunked = granular.Simulation(vibrated_bed(FLOOR, 0.9))
    assert chunked.advance_collisions(7000).reached
    chunked = granular.Simulation.restore(chunked.checkpoint())
    assert chunked.advance_collisions(13000).reached
    assert chunked.state_hash == hot.state_hash
    assert chunked.energy_injected == hot.energy_injected


@pytest.mark.parametrize("args,message", [
    ((1.0, -1.0, 20.0),
     r"^Wall\.vibrating: amplitude = -1: must be finite, > 0 \(a vibrating wall's amplitude A\)$"),
    ((1.0, 0.1, 0.0),
     r"^Wall\.vibrating: frequency = 0: must be finite, > 0 \(a vibrating wall's angular frequency\)$"),
    ((1.5, 0.1, 20.0), r"^Wall\.vibrating: restitution = 1\.5: must be in \[0, 1\]"),
    ((-0.1, 0.1, 20.0), r"^Wall\.vibrating: restitution = -0\.1: must be in \[0, 1\]"),
    ((1.0, float("nan"), 20.0), r"^Wall\.vibrating: amplitude = NaN: must be finite"),
    ((1.0, 0.1, math.inf), r"^Wall\.vibrating: frequency = inf: must be finite"),
])
def test_bad_vibrating_walls_raise_value_errors_naming_the_parameter(args, message):
    with pytest.raises(ValueError, match=message) as raised:
        Wall.vibrating(*args)
    assert isinstance(raised.value, granular.SceneError)


def test_a_vibrating_wall_needs_its_parameters_and_room_for_its_stroke():
    with pytest.raises(TypeError):
        Wall.vibrating(1.0, 0.1)  # no frequency
    with pytest.raises(TypeError):
        Wall.vibrating(1.0, "0.1", 20.0)
    # A stroke 2A = 10 leaves no disk room in a box 10 tall: refused as the
    # simulation is built, naming the wall's amplitude.
    scene = granular.Scene.lattice(50, sigma=1.0, box=(20.0, 10.0), gravity=(0.0, -1.0),
                                   walls_y=(Wall.vibrating(1.0, 5.0, 1.0), Wall.hard()))
    with pytest.raises(granular.SceneError,
                       match=r"^parameter `walls\.y\.lower\.amplitude` = 5 is invalid: allowed an amplitude "
                             r"that leaves room for a disk between the walls"):
        granular.Simulation(scene)
