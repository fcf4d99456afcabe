//! What bounds the box of a configuration: periodic axes, walls, or the sliding
//! Lees-Edwards images of a sheared gas. Pictures, local densities, peculiar
//! speeds and XYZ files use it to treat the edges as the scene does.

use granular::{Simulation, Wall, WallPair, Walls};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    pub box_size: [f64; 2],
    pub walls: Walls,
    /// γ̇ (0 without shear).
    pub shear_rate: f64,
    /// The image one box up sits this much further along x.
    pub shear_offset: f64,
}

impl Boundary {
    pub fn of(sim: &Simulation) -> Boundary {
        Boundary {
            box_size: sim.box_size(),
            walls: sim.walls(),
            shear_rate: sim.shear_rate(),
            shear_offset: sim.shear_offset(),
        }
    }

    /// Both axes plainly periodic (the paper's box).
    pub fn plain(&self) -> bool {
        self.walls == Walls::default() && self.shear_rate == 0.0
    }

    pub fn walls_of(&self, axis: usize) -> Option<WallPair> {
        if axis == 0 {
            self.walls.x
        } else {
            self.walls.y
        }
    }

    pub fn periodic(&self, axis: usize) -> bool {
        self.walls_of(axis).is_none()
    }

    /// The speeds of the y walls (lower, upper) if either slides: plane Couette
    /// flow, whose frame the walls fix.
    pub fn sliding(&self) -> Option<(f64, f64)> {
        sliding(&self.walls)
    }

    /// The imposed flow's x velocity at height y: γ̇ (y − Ly/2).
    pub fn flow(&self, y: f64) -> f64 {
        self.shear_rate * (y - 0.5 * self.box_size[1])
    }

    /// The separation from a to b through the nearest image along periodic axes;
    /// across a sliding boundary the image is shifted along x by the offset.
    pub fn separation(&self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        let [lx, ly] = self.box_size;
        let (mut dx, mut dy) = (b[0] - a[0], b[1] - a[1]);
        if self.periodic(1) {
            if dy > 0.5 * ly {
                dy -= ly;
                dx -= self.shear_offset;
            } else if dy < -0.5 * ly {
                dy += ly;
                dx += self.shear_offset;
            }
        }
        if self.periodic(0) {
            dx -= lx * (dx / lx).round();
        }
        [dx, dy]
    }

    /// What the box edges are, for captions and file headers.
    pub fn describe(&self) -> String {
        let side = |w: Wall| w.to_string();
        let mut parts = Vec::new();
        for (axis, p) in [("x", self.walls.x), ("y", self.walls.y)] {
            if let Some(p) = p {
                parts.push(format!(
                    "{axis} walls {} / {}",
                    side(p.lower),
                    side(p.upper)
                ));
            }
        }
        if self.shear_rate != 0.0 {
            parts.push(format!("Lees-Edwards γ̇ = {}", self.shear_rate));
        }
        parts.join(", ")
    }
}

/// The speeds of the y walls (lower, upper) if either slides ([`Boundary::sliding`]).
pub fn sliding(walls: &Walls) -> Option<(f64, f64)> {
    let p = walls.y?;
    let speed = |w: Wall| w.speed();
    match (speed(p.lower), speed(p.upper)) {
        (None, None) => None,
        (l, u) => Some((l.unwrap_or(0.0), u.unwrap_or(0.0))),
    }
}
