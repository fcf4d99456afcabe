"""Long calls release the GIL, Ctrl-C stops an advance between chunks with a
consistent state, and the progress callback reports between chunks."""

import os
import signal
import threading

import pytest

import granular

ME = granular.Restitution.momentum_exchange


def scene(seed=1):
    return granular.Scene.lattice(2000, 0.25, seed=seed, thermalise=1.0, restitution=ME(0.95))


def test_another_thread_runs_python_during_an_advance():
    """While a worker thread is inside advance_collisions, the main thread runs
    Python code: it finds the simulation busy (its access raises RuntimeError),
    which it can only see if the worker let go of the GIL inside the call."""
    sim = granular.Simulation(scene())
    done = threading.Event()
    outcome = []

    def work():
        outcome.append(sim.advance_collisions(1_000_000))
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    busy = 0
    while not done.is_set():
        try:
            sim.time
        except RuntimeError:
            busy += 1
    worker.join()
    assert outcome[0].reached and sim.collisions == 1_000_000
    assert busy > 0


def test_threads_run_independent_simulations_with_the_same_bits():
    seeds = [1, 2, 3, 4]
    sims = {s: granular.Simulation(scene(s)) for s in seeds}
    threads = [threading.Thread(target=sims[s].advance_collisions, args=(200_000,)) for s in seeds]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in seeds:
        alone = granular.Simulation(scene(s))
        assert alone.advance_collisions(200_000).reached
        assert sims[s].state_hash == alone.state_hash


def test_ctrl_c_interrupts_between_chunks_leaving_a_consistent_state():
    """A SIGINT that arrives while the library runs (another thread sends it once
    it finds the simulation busy) raises KeyboardInterrupt after that chunk; the
    state is that of an uninterrupted run to the same collision count."""
    assert threading.current_thread() is threading.main_thread()  # signals go there
    sim = granular.Simulation(scene())

    def interrupt_when_busy():
        while True:
            try:
                sim.time
            except RuntimeError:
                os.kill(os.getpid(), signal.SIGINT)
                return

    sender = threading.Thread(target=interrupt_when_busy)
    sender.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance_collisions(10**9)
    sender.join()
    assert 0 < sim.collisions < 10**9
    assert sim.collisions % (1 << 16) == 0  # stopped at the end of a chunk
    again = granular.Simulation(scene())
    assert again.advance_collisions(sim.collisions).reached
    assert sim.state_hash == again.state_hash
    # The interrupted simulation continues like the uninterrupted one.
    assert sim.advance_collisions(1000).reached and again.advance_collisions(1000).reached
    assert sim.state_hash == again.state_hash


def test_interrupt_in_the_progress_callback():
    """A KeyboardInterrupt raised in the progress callback ends the advance too."""
    sim = granular.Simulation(scene())
    calls = []

    def progress(done, total):
        calls.append(done)
        os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        sim.advance_collisions(10**9, progress=progress)
    assert calls == [sim.collisions] == [1 << 16]
    again = granular.Simulation(scene())
    assert again.advance_collisions(sim.collisions).reached
    assert sim.state_hash == again.state_hash


def test_progress_callback_and_its_exceptions():
    sim = granular.Simulation(scene())
    seen = []
    assert sim.advance_collisions(300_000, progress=lambda d, n: seen.append((d, n))).reached
    assert seen[-1] == (300_000, 300_000) and len(seen) > 1
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
    # An elastic gas runs about 3e5 events per unit time: more than one chunk.
    hot = granular.Simulation(granular.Scene.lattice(2000, 0.25, seed=1, thermalise=1.0))
    times = []
    assert hot.advance_to(2.0, progress=lambda now, target: times.append((now, target))).reached
    assert times[-1] == (2.0, 2.0) and len(times) > 1 and times[0][0] < 2.0

    def stop(done, total):
        raise RuntimeError("enough")

    before = sim.collisions
    with pytest.raises(RuntimeError, match="enough"):
        sim.advance_collisions(10**9, progress=stop)
    again = granular.Simulation.restore(sim.checkpoint())
    assert sim.collisions > before and again.state_hash == sim.state_hash
