"""Every observable equals the Rust API's bit for bit on the pinned configuration
(examples/python_reference.rs), measured on the simulation and on the same data
as plain arrays."""

import functools
import math
import operator

import numpy as np
import pytest

import granular
from granular import observe
from conftest import all_bits, bits


@pytest.fixture(scope="module")
def pinned(reference):
    """The pinned configuration and the two samples around its last window."""
    scene = granular.Scene.lattice(
        600, 0.25, seed=7, thermalise=2.0,
        restitution=granular.Restitution.momentum_exchange(0.9),
    )
    sim = granular.Simulation(scene)
    assert sim.advance_collisions(reference["pinned"]["collisions"]).reached
    a = observe.Sample.of(sim)
    extra = float(as_floats([reference["pinned"]["extra_time"]])[0])
    assert sim.advance_to(sim.time + extra).reached
    b = observe.Sample.of(sim)
    return sim, a, b


def sources(sim):
    """The simulation itself, and its configuration as plain arrays."""
    d = sim.diameters
    return [
        ("simulation", sim, {}),
        ("arrays", np.array(sim.positions), {"box": sim.box, "diameters": float(d[0])}),
        ("per-disk arrays", np.array(sim.positions), {"box": sim.box, "diameters": np.array(d)}),
    ]


@pytest.fixture(scope="module")
def want(reference):
    return reference["pinned"]["observables"]


def test_state_hash(pinned, want):
    assert f"{pinned[0].state_hash:016x}" == want["state_hash"]


@pytest.mark.parametrize("how", [0, 1, 2])
def test_clusters(pinned, want, how):
    _, src, kw = sources(pinned[0])[how]
    c = observe.clusters(src, observe.DEFAULT_GAP, **kw)
    w = want["clusters"]
    assert c.labels.dtype == np.uint32 and c.labels.tolist() == w["labels"]
    assert c.sizes.tolist() == w["sizes"]
    assert c.bonds == w["bonds"]
    assert c.wraps_x.tolist() == w["wraps_x"] and c.wraps_y.tolist() == w["wraps_y"]
    assert c.wrap_rank.tolist() == w["wrap_rank"]
    assert all_bits(c.moments(4)) == w["moments"]
    assert c.size_distribution().tolist() == w["size_distribution"]
    assert c.count == len(w["sizes"]) and c.largest()[1] == max(w["sizes"])


@pytest.mark.parametrize("how", [0, 1, 2])
def test_neighbourhood(pinned, want, how):
    _, src, kw = sources(pinned[0])[how]
    n4 = observe.neighbourhood(src, 4.0, central="counted", **kw)
    assert n4.counts.tolist() == want["neighbourhood_4_counted"]["counts"]
    assert n4.histogram().tolist() == want["neighbourhood_4_counted"]["histogram"]
    assert bits(n4.mean_density()) == want["neighbourhood_4_counted"]["mean_density"]
    assert bits(n4.count_variance()) == want["neighbourhood_4_counted"]["count_variance"]
    n2 = observe.neighbourhood(src, 2.0, central="not_counted", **kw)
    assert n2.histogram().tolist() == want["neighbourhood_2_not_counted"]["histogram"]
    assert bits(n2.mean_density()) == want["neighbourhood_2_not_counted"]["mean_density"]
    rho, boxes = n4.density_histogram()
    assert boxes.tolist() == want["neighbourhood_4_counted"]["histogram"]
    assert rho[3] == n4.density(3) == 3 / (math.pi * 16.0)


def as_floats(hexes):
    return np.array([int(h, 16) for h in hexes], dtype=np.uint64).view(np.float64)


@pytest.mark.parametrize("how", [0, 1, 2])
def test_anti_percolation_exact_and_monte_carlo(pinned, want, how):
    _, src, kw = sources(pinned[0])[how]
    sb = as_floats(want["anti_percolation"]["sigma_b"])
    assert all_bits(observe.anti_percolation(src, sb, **kw)) == want["anti_percolation"]["p"]
    assert bits(observe.anti_percolation(src, float(sb[2]), **kw)) == want["anti_percolation"]["p"][2]
    mc = observe.anti_percolation_mc(src, sb[1:], bullets=5000, seed=3, **kw)
    assert mc.bullets == 5000
    assert mc.passed.tolist() == want["anti_percolation_mc"]["passed"]
    assert all_bits(mc.p) == want["anti_percolation_mc"]["p"]
    assert all_bits(mc.std_error) == want["anti_percolation_mc"]["std_error"]
    # The same bullets through count_passing.
    bullets = observe.uniform_points(pinned[0].box, 5000, 3)
    assert observe.count_passing(src, sb[1:], bullets, **kw).tolist() == mc.passed.tolist()


@pytest.mark.parametrize("how", [0, 1, 2])
def test_radial_distribution_and_structure_factor(pinned, want, how):
    sim = pinned[0]
    _, src, kw = sources(sim)[how]
    sigma = float(sim.diameters[0])
    g = observe.radial_distribution(src, 0.0, 5.0 * sigma, 50, **kw)
    assert g.pair_counts.tolist() == want["radial_distribution"]["pair_counts"]
    assert all_bits(g.g()) == want["radial_distribution"]["g"]
    assert bits(g.contact_value(sigma, sigma)) == want["radial_distribution"]["contact_value"]
    sk = observe.structure_factor(src, 2.0 * math.pi * 8.0, **kw)
    assert sk.n.tolist() == want["structure_factor"]["n"]
    assert all_bits(sk.k_abs) == want["structure_factor"]["k_abs"]
    assert all_bits(sk.s) == want["structure_factor"]["s"]
    k, s, _ = sk.radial_average(2.0 * math.pi)
    assert all_bits(k) == want["structure_factor"]["radial_k"]
    assert all_bits(s) == want["structure_factor"]["radial_s"]


def test_velocity_observables_tau_and_pressure(pinned, want):
    sim, a, b = pinned
    v = np.array(sim.velocities)
    for src in (sim, v):
        assert bits(observe.a2(src)) == want["a2"]
        h = observe.speed_distribution(src, 4.0, 20)
        assert h.counts.tolist() == want["speed_distribution"]["counts"]
        assert all_bits(h.density()) == want["speed_distribution"]["density"]
    assert bits(observe.temperature(sim)) == want["temperature"]
    assert bits(observe.temperature(v, masses=1.0)) == want["granular_temperature"]
    assert bits(observe.temperature(v, masses=np.ones(sim.n))) == want["granular_temperature"]
    assert bits(observe.tau(sim)) == want["tau_initial"]
    assert bits(observe.tau(sim, convention="current_energy")) == want["tau_current"]
    p = observe.virial_pressure(a, b)
    w = want["pressure"]
    assert (bits(p.pressure), bits(p.kt), bits(p.z)) == (w["pressure"], w["kt"], w["z"])
    assert bits(observe.collision_rate(a, b)) == w["collision_rate"]


def test_plain_number_forms_match_the_simulation_forms(pinned):
    """tau of numbers and collisions per particle of counts are the same functions."""
    sim = pinned[0]
    e = sim.initial_energy / sim.n
    # Sequential sums, as the Rust code adds (numpy's are pairwise, and Python
    # 3.12's sum() compensated).
    sigma = functools.reduce(operator.add, sim.diameters.tolist(), 0.0) / sim.n
    mass = functools.reduce(operator.add, sim.masses.tolist(), 0.0) / sim.n
    assert observe.tau(sim.time, sigma=sigma, energy_per_particle=e, mass=mass) == observe.tau(sim)
    assert observe.collisions_per_particle(sim) == observe.collisions_per_particle(
        sim.collisions, n=sim.n
    ) == 2 * sim.collisions / sim.n


def test_mixture_per_disk_path(reference):
    n = 500
    sigma = (0.3 / n) ** 0.5
    d = np.where(np.arange(n) % 3 == 0, 1.3 * sigma, sigma)
    sim = granular.Simulation(
        granular.Scene.lattice(n, seed=3, thermalise=1.0, diameters=d, masses=d * d / (sigma * sigma))
    )
    assert sim.advance_collisions(20_000).reached
    w = reference["mixture"]
    for src, kw in ((sim, {}), (np.array(sim.positions), {"box": sim.box, "diameters": d})):
        assert observe.clusters(src, **kw).sizes.tolist() == w["cluster_sizes"]
        assert observe.neighbourhood(src, 3.0, **kw).counts.tolist() == w["neighbourhood_counts"]
        assert bits(observe.anti_percolation(src, sigma, **kw)) == w["anti_percolation_sigma"]


def test_observing_changes_nothing(pinned):
    sim = pinned[0]
    before = sim.state_hash
    observe.clusters(sim)
    observe.structure_factor(sim, 50.0)
    observe.anti_percolation_mc(sim, np.array([0.01]))
    assert sim.state_hash == before


def test_results_are_read_only_copies(pinned):
    sim = pinned[0]
    p = sim.positions
    with pytest.raises(ValueError):
        p[0, 0] = 0.5
    c = observe.clusters(sim)
    with pytest.raises(ValueError):
        c.labels[0] = 7
    assert p is not sim.positions and np.array_equal(p, sim.positions)
