"""Bad input raises the documented exceptions with the library's messages
(granular's src/error.rs and src/observe/error.rs); nothing crashes."""

import os
import subprocess
import sys

import numpy as np
import pytest

import granular
from granular import observe

BOX = (1.0, 1.0)
TWO = np.array([[0.1, 0.1], [0.5, 0.5]])
STILL = np.zeros((2, 2))


def given(positions=TWO, velocities=STILL, **kw):
    return granular.Simulation(granular.Scene.given(positions, velocities, BOX, diameter=0.1, **kw))


def test_scene_errors_are_value_errors_with_the_library_message():
    assert issubclass(granular.SceneError, ValueError)
    nan = TWO.copy()
    nan[1, 0] = np.nan
    with pytest.raises(granular.SceneError, match=r"^disk 1: position = NaN is invalid \(must be finite\)$"):
        given(nan)
    with pytest.raises(granular.SceneError, match=r"^disks 0 and 1 overlap: centre distance 0\.0499"):
        given(np.array([[0.1, 0.1], [0.15, 0.1]]))
    with pytest.raises(granular.SceneError, match=r"^disk 1: centre \(1\.5, 0\.1\) lies outside the box$"):
        given(np.array([[0.1, 0.1], [1.5, 0.1]]))
    with pytest.raises(granular.SceneError, match=r"^array `velocities` has length 3, expected 2$"):
        given(velocities=np.zeros((3, 2)))
    with pytest.raises(granular.SceneError, match=r"^a scene needs at least one disk \(N >= 1\)$"):
        granular.Simulation(granular.Scene.lattice(0, 0.25))
    with pytest.raises(granular.SceneError, match=r"^parameter `momentum exchange r_M` = 0\.4 is invalid"):
        granular.Simulation(
            granular.Scene.lattice(100, 0.25, restitution=granular.Restitution.momentum_exchange(0.4))
        )
    with pytest.raises(granular.SceneError, match="disk 0: diameter = -0.1 is invalid"):
        given(diameters=np.array([-0.1, 0.1]))


def test_array_checks_wrong_shape_dtype_layout_and_type():
    with pytest.raises(ValueError, match=r"^array `positions` has shape \[2, 3\], expected \(N, 2\)$"):
        granular.Scene.given(np.zeros((2, 3)), STILL, BOX)
    with pytest.raises(ValueError, match=r"^array `velocities` has shape \[4\], expected \(N, 2\)$"):
        granular.Scene.given(TWO, np.zeros(4), BOX)
    with pytest.raises(ValueError, match="is not C-contiguous"):
        granular.Scene.given(np.zeros((4, 2))[::2], STILL, BOX)
    with pytest.raises(ValueError, match="is not C-contiguous"):
        granular.Scene.given(np.asfortranarray(np.zeros((3, 2))), STILL, BOX)
    with pytest.raises(TypeError, match=r"has dtype float32, expected float64"):
        granular.Scene.given(TWO.astype(np.float32), STILL, BOX)
    with pytest.raises(TypeError, match=r"has dtype int64, expected float64"):
        granular.Scene.given(TWO.astype(np.int64), STILL, BOX)
    with pytest.raises(TypeError, match="must be a numpy.ndarray of float64 with shape \\(N, 2\\), got list"):
        granular.Scene.given(TWO.tolist(), STILL, BOX)
    with pytest.raises(ValueError, match=r"has shape \[2, 1\], expected \(N,\)"):
        given(diameters=np.ones((2, 1)))


def test_negative_and_oversized_counts():
    with pytest.raises(ValueError, match=r"^parameter `n` = -1 is invalid"):
        granular.Scene.lattice(-1, 0.25)
    sim = granular.Simulation(granular.Scene.lattice(100, 0.25, seed=1))
    with pytest.raises(ValueError, match=r"^parameter `n` = -5 is invalid"):
        sim.advance_collisions(-5)
    with pytest.raises(ValueError, match=r"^parameter `max_events` = -1 is invalid"):
        sim.advance_collisions_bounded(5, -1)
    with pytest.raises(ValueError, match=r"^parameter `bins` = -3 is invalid"):
        observe.radial_distribution(sim, 0.0, 0.1, -3)
    with pytest.raises(granular.ObserveError,
                       match=r"^parameter `bins` = 2097152 is too large: at most 1048576 allowed$"):
        observe.radial_distribution(sim, 0.0, 0.1, 2**21)
    with pytest.raises(granular.ObserveError, match=r"^parameter `k_max` = 5000 is too large"):
        observe.clusters(sim).moments(5000)
    with pytest.raises(ValueError, match=r"^parameter `bullets` = -2 is invalid"):
        observe.anti_percolation_mc(sim, np.array([0.01]), bullets=-2)
    with pytest.raises(granular.ObserveError, match=r"^bullets must not be empty$"):
        observe.anti_percolation_mc(sim, np.array([0.01]), bullets=0)
    assert sim.collisions == 0  # nothing ran


def test_observe_errors_carry_the_library_message():
    assert issubclass(granular.ObserveError, ValueError)
    nan = TWO.copy()
    nan[0, 1] = np.nan
    with pytest.raises(granular.ObserveError, match=r"^disk 0: position = NaN is invalid$"):
        observe.clusters(nan, box=BOX, diameters=0.1)
    with pytest.raises(granular.ObserveError, match=r"must be below half the smaller box side \(0\.5\)$"):
        observe.clusters(TWO, box=BOX, diameters=0.6)
    with pytest.raises(granular.ObserveError, match=r"^box sides \(-1, 1\) are invalid"):
        observe.neighbourhood(TWO, 2.0, box=(-1.0, 1.0), diameters=0.1)
    with pytest.raises(granular.ObserveError, match="^array `diameter` has length 3, expected 2 \\(one per disk\\)$"):
        observe.anti_percolation(TWO, 0.0, box=BOX, diameters=np.full(3, 0.1))
    with pytest.raises(TypeError, match="needs box="):
        observe.clusters(TWO)
    with pytest.raises(TypeError, match="come from the simulation"):
        observe.clusters(given(), box=BOX, diameters=0.1)


def test_checkpoint_errors():
    assert issubclass(granular.CheckpointError, ValueError)
    sim = granular.Simulation(granular.Scene.lattice(100, 0.25, seed=1, thermalise=1.0))
    b = sim.checkpoint()
    assert len(b) == sim.checkpoint_size
    with pytest.raises(granular.CheckpointError, match=r"^checkpoint is truncated$"):
        granular.Simulation.restore(b[:-1])
    flipped = bytearray(b)
    flipped[len(b) // 2] ^= 1
    with pytest.raises(granular.CheckpointError, match=r"^checkpoint checksum mismatch: the data is corrupt$"):
        granular.Simulation.restore(bytes(flipped))
    with pytest.raises(granular.CheckpointError, match=r"^not a libgranular checkpoint \(bad magic bytes\)$"):
        granular.Simulation.restore(b"not a checkpoint at all, but long enough to hold a header")
    with pytest.raises(granular.CheckpointError, match="trailing bytes after the checkpoint"):
        granular.Simulation.restore(b + b"x")
    with pytest.raises(TypeError):
        granular.Simulation.restore("text, not bytes")


def test_advance_errors_and_statuses():
    sim = granular.Simulation(granular.Scene.lattice(100, 0.25, seed=1, thermalise=1.0))
    with pytest.raises(granular.AdvanceError, match=r"^target time -1 is invalid: it must be a number not earlier than the current time 0$"):
        sim.advance_to(-1.0)
    with pytest.raises(granular.AdvanceError, match="^target time NaN is invalid"):
        sim.advance_to(float("nan"))
    # A status is returned, not raised.
    before = sim.counters
    out = sim.advance_collisions_bounded(10**6, 10)
    assert out.kind == "budget_exhausted" and not out.reached and out.collapse is None
    after = sim.counters
    events = lambda c: c.collisions + c.crossings + c.invalidated
    assert events(after) - events(before) == 10
    with pytest.raises(ValueError, match="precision"):
        granular.Scene.lattice(10, 0.25, precision="f16")


def test_collapse_is_an_outcome_with_its_diagnostics():
    """src/lib.rs's dense, perfectly inelastic gas: a collapse, then the TC model."""
    dense = granular.Scene.lattice(
        400, 0.7, seed=1, thermalise=5.0, restitution=granular.Restitution.contact_velocity(0.0)
    )
    sim = granular.Simulation(dense)
    out = sim.advance_collisions_bounded(1_000_000, 10_000_000)
    assert out.kind == "collapse"
    c = out.collapse
    assert c.time == sim.time and c.burst >= 1000 and c.stall_dt > 0
    assert 0 <= c.disks[0] < 400 and 0 <= c.disks[1] < 400
    sim.set_restitution(granular.Restitution.contact_velocity(0.0), 1e-6)
    assert sim.advance_collisions(10_000).reached


def test_no_collisions_outcome():
    """Disks at rest: nothing is ever scheduled."""
    sim = given()
    out = sim.advance_collisions(5)
    assert out.kind == "no_collisions" and out.events == 0
    step = sim.step()
    assert step.event is None and step.outcome.kind == "no_collisions"


def test_impossible_laws_and_geometry_raise_instead_of_answering():
    # Each of these returned a number (2.0, NaN, negative sizes, 2.0, -1.65, NaN).
    R = granular.Restitution
    with pytest.raises(granular.SceneError, match=r"^parameter `restitution r` = 2 is invalid"):
        R.contact_velocity(2.0).coefficient(1.0)
    with pytest.raises(granular.SceneError, match="momentum exchange r_M"):
        R.momentum_exchange(0.4)
    with pytest.raises(granular.SceneError, match="threshold law r"):
        R.threshold(1.5, 0.1)
    with pytest.raises(granular.SceneError, match="viscoelastic delta"):
        R.viscoelastic(-1.0)
    assert R.contact_velocity(1.0).coefficient(1.0) == 1.0
    for sigma in (float("nan"), -1.0):
        with pytest.raises(granular.ObserveError, match=r"^parameter `sigma` ="):
            observe.paper_bullet_sizes(sigma)
    with pytest.raises(granular.ObserveError, match=r"^box sides \(0, 0\) are invalid"):
        observe.wrap_into_box(TWO, (0.0, 0.0))
    with pytest.raises(granular.ObserveError, match=r"^parameter `side` = -1 is invalid"):
        observe.minimum_image(1.0, -1.0)
    with pytest.raises(granular.ObserveError, match=r"^parameter `d` = 3 is invalid"):
        observe.minimum_image(3.0, 1.0)
    with pytest.raises(granular.ObserveError, match=r"^parameter `kt` = -1 is invalid"):
        observe.maxwell_speed_density(1.0, -1.0, 1.0)
    with pytest.raises(granular.ObserveError, match=r"^parameter `kt` = 0 is invalid"):
        observe.maxwell_speed_density(1.0, 0.0, 1.0)
    with pytest.raises(granular.ObserveError, match=r"^parameter `mass` = -1 is invalid"):
        observe.maxwell_speed_density(1.0, 1.0, -1.0)
    assert observe.minimum_image(0.75, 1.0) == -0.25
    assert observe.maxwell_speed_density(1.0, 1.0, 1.0) == pytest.approx(np.exp(-0.5))


# A child interpreter that limits its own address space (ulimit -v) just above what
# it holds, then asks for more disks than fit: it must get MemoryError and go on
# (Scene.given with 3e7 disks under 4 GB killed the interpreter).
_OUT_OF_MEMORY_CHILD = r"""
import resource, sys
import numpy as np
import granular

n = 10_000_000
side = int(np.ceil(np.sqrt(n)))
k = np.arange(n)
positions = np.column_stack(((k % side + 0.5) / side, (k // side + 0.5) / side))
velocities = np.zeros((n, 2))
vm = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmSize:"))
limit = (vm + 400_000) * 1024
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
for what, make in [
    ("given", lambda: granular.Simulation(
        granular.Scene.given(positions, velocities, (1.0, 1.0), diameter=0.1 / side))),
    ("lattice", lambda: granular.Simulation(granular.Scene.lattice(2 * n, 0.25, thermalise=0.0))),
]:
    try:
        make()
        print(what, "built")
    except MemoryError as e:
        print(what, "MemoryError", e)
print("alive")
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="needs /proc and RLIMIT_AS")
def test_running_out_of_memory_is_a_memory_error_not_a_crash():
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    r = subprocess.run([sys.executable, "-c", _OUT_OF_MEMORY_CHILD], capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 0, f"the interpreter died ({r.returncode}): {r.stdout}{r.stderr}"
    lines = r.stdout.splitlines()
    assert lines[-1] == "alive", r.stdout
    for what in ("given", "lattice"):
        line = next(l for l in lines if l.startswith(what + " "))
        assert line.startswith(what + " MemoryError out of memory"), r.stdout
