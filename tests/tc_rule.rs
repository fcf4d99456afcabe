//! The TC model's rule itself (Luding & McNamara 1998): a collision is elastic when
//! *either* disk collided *less* than t_c before, in the engine's clock, across
//! clock rebases. Three disks in a row make the times known: A hits B, then B hits
//! C, which never collided. The second collision is elastic exactly when
//! t₂ − t₁ < t_c, through B alone. With r = 0.5 (α = ¾) B carries ¾ of A's speed,
//! and C leaves with all of it (elastic) or with ¾ of that (not): the two outcomes
//! differ by 25 %, far beyond rounding (docs/validation.md, "TC model").

use granular::{EngineOptions, Event, Outcome, Restitution, Scene, Simulation, State};

/// What the three-disk run showed: the two collision times, C's velocity after the
/// second collision, and how many clock rebases happened between the collisions.
struct Run {
    t1: f64,
    t2: f64,
    vc: f64,
    rebases_between: u64,
}

/// A at x = 10 moving at +1, B at rest one gap of 1 ahead, C at rest `gap` beyond B,
/// all on y = 2 in a box `lx` × 4 (σ = 1, m = 1), r = 0.5, TC at `tc`.
fn three_in_a_row(gap: f64, lx: f64, tc: f64) -> Run {
    let scene = Scene::given(
        [lx, 4.0],
        State {
            positions: vec![[10.0, 2.0], [12.0, 2.0], [13.0 + gap, 2.0]],
            velocities: vec![[1.0, 0.0], [0.0, 0.0], [0.0, 0.0]],
            diameters: None,
            masses: None,
            diameter: 1.0,
            mass: 1.0,
        },
    )
    .restitution(Restitution::ContactVelocity(0.5))
    .tc(tc)
    // Cells about a diameter wide, so that B's flight to C crosses many of them
    // (each crossing an event): a long flight then spans clock rebases.
    .options(EngineOptions {
        max_cells_per_disk: 1e5,
        ..EngineOptions::default()
    });
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let mut times = Vec::new();
    let mut rebases = Vec::new();
    while times.len() < 2 {
        let step = sim.step();
        assert_eq!(step.outcome, Outcome::Reached);
        if let Some(Event::Collision { a, b }) = step.event {
            let pair = (a.min(b), a.max(b));
            assert_eq!(pair, if times.is_empty() { (0, 1) } else { (1, 2) });
            times.push(sim.time());
            rebases.push(sim.counters().rebases);
        }
    }
    Run {
        t1: times[0],
        t2: times[1],
        vc: sim.velocities()[2][0],
        rebases_between: rebases[1] - rebases[0],
    }
}

const ELASTIC: f64 = 0.75;
const INELASTIC: f64 = 0.75 * 0.75;

fn assert_vc(run: &Run, want: f64, what: &str) {
    assert!(
        (run.vc - want).abs() <= 1e-12,
        "{what}: C leaves at {} (elastic {ELASTIC}, inelastic {INELASTIC})",
        run.vc
    );
}

#[test]
fn the_rule_is_strict_and_either_disk_suffices() {
    let probe = three_in_a_row(3.0, 64.0, 0.0);
    assert_vc(&probe, INELASTIC, "TC off");
    assert_eq!(probe.rebases_between, 0);
    let dt = probe.t2 - probe.t1;
    assert!((dt - 4.0).abs() < 1e-12, "B flies 3 at 3/4: dt = {dt}");
    // t₂ − t₁ = t_c exactly: not less, so the collision dissipates (`<`, not `<=`).
    let at = three_in_a_row(3.0, 64.0, dt);
    assert_eq!((at.t1, at.t2), (probe.t1, probe.t2));
    assert_vc(&at, INELASTIC, "t_c = t2 - t1");
    // One ulp more and it is elastic, through B alone (C never collided): the
    // rule asks for either disk, not both.
    let above = three_in_a_row(3.0, 64.0, dt.next_up());
    assert_vc(&above, ELASTIC, "t_c = next_up(t2 - t1)");
    // Any t_c: the second collision is elastic, and the first is not (neither disk
    // had collided), or B would not carry ¾ of A's speed to C.
    let huge = three_in_a_row(3.0, 64.0, 1e9);
    assert_vc(&huge, ELASTIC, "t_c = 1e9");
}

#[test]
fn the_rule_holds_across_clock_rebases() {
    // B flies 30000 diameters through about as many cells: several rebases of the
    // clock (each shifts every stored time, the last collisions too) fall between
    // the two collisions.
    let (gap, lx) = (30_000.0, 40_000.0);
    let probe = three_in_a_row(gap, lx, 0.0);
    assert!(
        probe.rebases_between >= 2,
        "only {} rebases between the collisions",
        probe.rebases_between
    );
    assert_vc(&probe, INELASTIC, "TC off");
    let dt = probe.t2 - probe.t1;
    assert!((dt / 40_000.0 - 1.0).abs() < 1e-12, "dt = {dt}");
    let below = three_in_a_row(gap, lx, dt * (1.0 - 1e-9));
    assert_eq!(below.rebases_between, probe.rebases_between);
    assert_vc(&below, INELASTIC, "t_c just below t2 - t1, across rebases");
    let above = three_in_a_row(gap, lx, dt * (1.0 + 1e-9));
    assert_vc(&above, ELASTIC, "t_c just above t2 - t1, across rebases");
}
