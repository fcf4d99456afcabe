//! What to simulate: the box, the disks, the collision law and the initial state.

use crate::law::Restitution;
use crate::real::Precision;
use crate::rough::Roughness;
use crate::world::{Thermostat, WallPair, Walls};
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// How the disks' sizes and masses are given for a lattice start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Sizes {
    /// All disks of diameter σ and mass m.
    Diameter {
        /// σ.
        sigma: f64,
        /// m.
        mass: f64,
    },
    /// All disks alike, σ from the reduced density ρ* = N σ² / A.
    Density {
        /// ρ*.
        rho: f64,
        /// m.
        mass: f64,
    },
    /// One diameter and one mass per disk (a polydisperse mixture).
    PerDisk {
        /// Diameters, N of them.
        diameters: Vec<f64>,
        /// Masses, N of them.
        masses: Vec<f64>,
    },
}

/// The regular array of a lattice start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Arrangement {
    /// Square array (the paper's). Holds area fractions up to π/4 ≈ 0.785.
    Square,
    /// Triangular (hexagonal) array, for dense starts up to ≈ 0.9.
    Triangular,
}

/// A state supplied by the host: positions and velocities, optionally sizes and masses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Disk centres, inside [0, Lx) × [0, Ly).
    pub positions: Vec<[f64; 2]>,
    /// Velocities.
    pub velocities: Vec<[f64; 2]>,
    /// Per-disk diameters; `None` with `diameter` for all alike.
    pub diameters: Option<Vec<f64>>,
    /// Per-disk masses; `None` for `mass` for all alike.
    pub masses: Option<Vec<f64>>,
    /// The common diameter when `diameters` is `None`.
    pub diameter: f64,
    /// The common mass when `masses` is `None`.
    pub mass: f64,
}

/// Where the disks start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Initial {
    /// The paper's start: a regular array, random velocities with zero total momentum
    /// rescaled to kT, then an elastic thermalisation run.
    Lattice {
        /// N.
        n: usize,
        /// Sizes and masses.
        sizes: Sizes,
        /// Square or triangular array.
        arrangement: Arrangement,
        /// Seed of the velocity stream.
        seed: u64,
        /// Initial temperature kT (with zero momentum, kT = Σ m v² / (2(N − 1))).
        kt: f64,
        /// Elastic collisions per particle (τ_c = 2 N_col / N) run before time zero.
        thermalise: f64,
    },
    /// A state given by the host, taken as it is.
    Given(State),
}

/// Engine settings that trade speed against other costs; the defaults suit the paper.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EngineOptions {
    /// Cell side in units of the largest diameter (≥ 1).
    pub cell_factor: f64,
    /// Most cells per disk. Bounds memory: the default 2.25 keeps a monodisperse scene
    /// under 100 bytes per disk (at ρ* = 0.25 it makes cells 1.33 σ wide, which is
    /// also the fastest measured; 4 lets them shrink to one diameter, 107 bytes).
    pub max_cells_per_disk: f64,
    /// A collision interval below `collapse_rel` × the gas's mean collision interval is a stall.
    pub collapse_rel: f64,
    /// Consecutive stalls of one disk that make an inelastic collapse.
    pub collapse_limit: u16,
    /// Floating-point format of the dynamical state. The initial state is built and
    /// thermalised in f64 and then rounded to it, so every precision starts from the
    /// same configuration.
    #[serde(default)]
    pub precision: Precision,
}

impl Default for EngineOptions {
    fn default() -> Self {
        EngineOptions {
            cell_factor: 1.0,
            max_cells_per_disk: 2.25,
            collapse_rel: 1e-10,
            collapse_limit: 1000,
            precision: Precision::F64,
        }
    }
}

/// A complete description of a simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Box sides (Lx, Ly).
    pub box_size: [f64; 2],
    /// Walls bounding either axis; an axis without them is periodic (the default:
    /// doubly periodic).
    #[serde(default)]
    pub walls: Walls,
    /// A constant acceleration (gravity) acting on every disk; only along axes
    /// bounded by walls. Zero by default.
    #[serde(default)]
    pub gravity: [f64; 2],
    /// White-noise driving; `None` by default.
    #[serde(default)]
    pub thermostat: Option<Thermostat>,
    /// Uniform shear flow at rate γ̇ (Lees–Edwards boundaries: the images above and
    /// below slide at ±γ̇ Ly along x); 0 (the default) for none. Needs both axes
    /// periodic. The start gets the flow's profile v_x += γ̇ (y − Ly/2).
    #[serde(default)]
    pub shear_rate: f64,
    /// Seed of the stream that thermal walls and the thermostat draw from (apart from
    /// the lattice's velocity seed, so adding a thermostat leaves the start alone).
    #[serde(default)]
    pub drive_seed: u64,
    /// Rough disks (tangential restitution and moment of inertia); `None` (the
    /// default), or β = −1, for smooth disks with no angular state.
    #[serde(default)]
    pub roughness: Option<Roughness>,
    /// Angular velocities of a given state's rough disks (`None`: all at rest).
    /// Lattice starts draw theirs; smooth disks have none.
    #[serde(default)]
    pub spins: Option<Vec<f64>>,
    /// The collision law (its normal part, for rough disks).
    pub restitution: Restitution,
    /// TC model duration t_c (0 = off).
    pub tc: f64,
    /// The initial state.
    pub initial: Initial,
    /// Engine settings.
    pub options: EngineOptions,
}

impl Scene {
    /// N disks at reduced density ρ* in the unit box, on a square array, kT = 1,
    /// seed 0, elastic, no thermalisation. Adjust with the builder methods.
    pub fn lattice(n: usize, rho: f64) -> Scene {
        Scene {
            box_size: [1.0, 1.0],
            walls: Walls::default(),
            gravity: [0.0; 2],
            thermostat: None,
            shear_rate: 0.0,
            drive_seed: 0,
            roughness: None,
            spins: None,
            restitution: Restitution::Elastic,
            tc: 0.0,
            initial: Initial::Lattice {
                n,
                sizes: Sizes::Density { rho, mass: 1.0 },
                arrangement: Arrangement::Square,
                seed: 0,
                kt: 1.0,
                thermalise: 0.0,
            },
            options: EngineOptions::default(),
        }
    }

    /// The paper's scene: N = 90000, ρ* = 0.25 in the unit box (σ = 1/600), kT = 1,
    /// thermalised for 20 collisions per particle, then r_M = 0.9.
    pub fn paper(seed: u64) -> Scene {
        Scene::lattice(90_000, 0.25)
            .restitution(Restitution::MomentumExchange(0.9))
            .seed(seed)
            .thermalise(20.0)
    }

    /// A state given by the host.
    pub fn given(box_size: [f64; 2], state: State) -> Scene {
        Scene {
            box_size,
            walls: Walls::default(),
            gravity: [0.0; 2],
            thermostat: None,
            shear_rate: 0.0,
            drive_seed: 0,
            roughness: None,
            spins: None,
            restitution: Restitution::Elastic,
            tc: 0.0,
            initial: Initial::Given(state),
            options: EngineOptions::default(),
        }
    }

    /// Sets the collision law.
    pub fn restitution(mut self, r: Restitution) -> Scene {
        self.restitution = r;
        self
    }
    /// Makes the disks rough (`None`: smooth). Lattice starts draw their angular
    /// velocities at the scene's kT (⟨I ω²⟩ = kT) from the velocity seed's own stream,
    /// so the translational start is unchanged; the elastic thermalisation is smooth.
    pub fn roughness(mut self, r: Option<Roughness>) -> Scene {
        self.roughness = r;
        self
    }
    /// Sets the angular velocities of a given state's rough disks.
    pub fn spins(mut self, w: Vec<f64>) -> Scene {
        self.spins = Some(w);
        self
    }
    /// Sets the TC model duration (0 = off).
    pub fn tc(mut self, tc: f64) -> Scene {
        self.tc = tc;
        self
    }
    /// Sets the box sides.
    pub fn box_size(mut self, lx: f64, ly: f64) -> Scene {
        self.box_size = [lx, ly];
        self
    }
    /// Bounds x by walls at x = 0 and x = Lx (`None`: periodic).
    pub fn walls_x(mut self, walls: Option<WallPair>) -> Scene {
        self.walls.x = walls;
        self
    }
    /// Bounds y by walls at y = 0 and y = Ly (`None`: periodic).
    pub fn walls_y(mut self, walls: Option<WallPair>) -> Scene {
        self.walls.y = walls;
        self
    }
    /// Sets the constant acceleration (gravity), e.g. `[0.0, -9.81]`.
    pub fn gravity(mut self, g: [f64; 2]) -> Scene {
        self.gravity = g;
        self
    }
    /// Drives the gas with random kicks.
    pub fn thermostat(mut self, t: Option<Thermostat>) -> Scene {
        self.thermostat = t;
        self
    }
    /// Shears the gas at rate γ̇ through Lees–Edwards boundaries (0: none).
    pub fn shear_rate(mut self, rate: f64) -> Scene {
        self.shear_rate = rate;
        self
    }
    /// Sets the seed of the thermal walls' and the thermostat's stream.
    pub fn drive_seed(mut self, s: u64) -> Scene {
        self.drive_seed = s;
        self
    }
    /// Sets the engine options.
    pub fn options(mut self, o: EngineOptions) -> Scene {
        self.options = o;
        self
    }
    /// Sets the floating-point format of the state (f64 by default).
    pub fn precision(mut self, p: Precision) -> Scene {
        self.options.precision = p;
        self
    }
    fn lattice_mut(
        &mut self,
    ) -> Option<(&mut u64, &mut f64, &mut f64, &mut Sizes, &mut Arrangement)> {
        match &mut self.initial {
            Initial::Lattice {
                seed,
                kt,
                thermalise,
                sizes,
                arrangement,
                ..
            } => Some((seed, kt, thermalise, sizes, arrangement)),
            Initial::Given(_) => None,
        }
    }
    /// Sets the seed (lattice starts only).
    pub fn seed(mut self, s: u64) -> Scene {
        if let Some(l) = self.lattice_mut() {
            *l.0 = s;
        }
        self
    }
    /// Sets the initial temperature (lattice starts only).
    pub fn kt(mut self, kt: f64) -> Scene {
        if let Some(l) = self.lattice_mut() {
            *l.1 = kt;
        }
        self
    }
    /// Sets the elastic thermalisation length in collisions per particle (lattice starts only).
    /// The thermalisation runs in the scene's box with its field, but elastic: walls
    /// are hard and elastic, and there is no thermostat and no shear (so nothing is
    /// drawn from the driving stream before time zero). Shear starts at time zero
    /// with the flow profile added to the velocities.
    pub fn thermalise(mut self, c: f64) -> Scene {
        if let Some(l) = self.lattice_mut() {
            *l.2 = c;
        }
        self
    }
    /// Sets the sizes (lattice starts only).
    pub fn sizes(mut self, s: Sizes) -> Scene {
        if let Some(l) = self.lattice_mut() {
            *l.3 = s;
        }
        self
    }
    /// Sets the array (lattice starts only).
    pub fn arrangement(mut self, a: Arrangement) -> Scene {
        if let Some(l) = self.lattice_mut() {
            *l.4 = a;
        }
        self
    }
}
