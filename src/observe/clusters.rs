//! Cluster analysis after Luding & Herrmann (the paper's Eq. 1): two disks are
//! bonded when the gap between their surfaces is below s times their diameter;
//! clusters are the connected components of the bonds on the torus (a cluster
//! across the periodic boundary is one cluster). Reports the size distribution
//! n_i, the number of clusters n_c, the moments M_k = (1/n_c) Σ_i i^k n_i, the
//! largest cluster, and whether a cluster wraps (percolates) the box.
//!
//! Wrapping is detected exactly with integer image offsets carried by the
//! union–find: each disk knows which periodic image of it sits in its cluster's
//! unwrapped frame; a bond closing a loop with a nonzero winding vector
//! (w_x, w_y) means the cluster, unrolled on the plane, is infinite along
//! (w_x Lx, w_y Ly). Up to two independent winding vectors are kept per cluster.
//!
//! Across a sliding (Lees–Edwards) boundary the images of a disk form the lattice
//! spanned by (Lx, 0) and (δ, Ly), δ the offset reduced into (−Lx/2, Lx/2]
//! ([`Disks::with_shear_offset`]), and the image offsets are integer coordinates in
//! that basis: the image (k_x, k_y) of disk j sits at r_j + (k_x Lx + k_y δ, k_y Ly).
//! They compose by addition as in the periodic box, so the same union–find finds the
//! windings: (w_x, w_y) means the cluster, unrolled on the plane, is infinite along
//! (w_x Lx + w_y δ, w_y Ly). A cluster bonded to its own image across the sliding
//! boundary (w_y ≠ 0) wraps in y whatever the x shift of that image; it wraps in x
//! when w_x ≠ 0 (a loop that also closes through the x boundary, counted with δ on
//! its reduced branch, so δ and δ + Lx give the same flags). A cluster finite in
//! the periodic box may wrap once the boundary slides (and the reverse): the
//! images it meets are others.

use super::disks::{Disks, PerDisk};
use super::error::{check, ObserveError};
use alloc::vec;
use alloc::vec::Vec;

/// The paper's (and Luding & Herrmann's) bond gap, s = 0.1.
pub const DEFAULT_GAP: f64 = 0.1;

/// How a cluster wraps around the periodic box (with a sliding boundary, see the
/// module's notes: the winding vectors are in the basis (Lx, 0), (δ, Ly)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Wrapping {
    /// Some loop of bonds in the cluster winds around the box along x.
    pub x: bool,
    /// Some loop winds along y (across a sliding boundary: the cluster is bonded to
    /// one of its own images shifted by a multiple of (δ, Ly)).
    pub y: bool,
    /// Number of independent winding vectors: 0 (finite cluster), 1 (a band, also
    /// a diagonal one, which wraps both x and y) or 2 (spans the box in two
    /// independent directions: a network).
    pub rank: u8,
}

impl Wrapping {
    /// Wraps the box in any direction (percolates).
    pub fn any(&self) -> bool {
        self.rank > 0
    }
}

/// The clusters of one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Clusters {
    /// The bond gap s used.
    pub gap: f64,
    /// Cluster label of each disk: labels are 0..n_c, numbered in order of each
    /// cluster's lowest disk index.
    pub labels: Vec<u32>,
    /// Size of each cluster, by label.
    pub sizes: Vec<u32>,
    /// How each cluster wraps, by label.
    pub wrapping: Vec<Wrapping>,
    /// Number of bonds.
    pub bonds: u64,
}

impl Clusters {
    /// Number of clusters n_c (isolated disks count as clusters of size 1).
    pub fn count(&self) -> usize {
        self.sizes.len()
    }

    /// The size distribution: entry i is n_i, the number of clusters of size i
    /// (entry 0 is always 0); its length is the largest size plus one.
    pub fn size_distribution(&self) -> Vec<u64> {
        let max = self.sizes.iter().copied().max().unwrap_or(0) as usize;
        let mut n = vec![0u64; max + 1];
        for &s in &self.sizes {
            n[s as usize] += 1;
        }
        n
    }

    /// The moment M_k = (1/n_c) Σ_i i^k n_i (Eq. 1), so M_0 = 1 and M_1 = N / n_c.
    pub fn moment(&self, k: u32) -> f64 {
        let nc = self.sizes.len() as f64;
        self.sizes
            .iter()
            .map(|&s| libm::pow(s as f64, k as f64))
            .sum::<f64>()
            / nc
    }

    /// M_1, …, M_kmax (callers bound `k_max`: the C ABI by
    /// [`MAX_MOMENT_ORDER`](super::MAX_MOMENT_ORDER)).
    pub fn moments(&self, k_max: u32) -> Vec<f64> {
        (1..=k_max).map(|k| self.moment(k)).collect()
    }

    /// The largest cluster: (label, size); the lowest label among equals.
    pub fn largest(&self) -> (u32, u32) {
        let mut best = (0u32, 0u32);
        for (l, &s) in self.sizes.iter().enumerate() {
            if s > best.1 {
                best = (l as u32, s);
            }
        }
        best
    }

    /// How the largest cluster wraps the box.
    pub fn largest_wrapping(&self) -> Wrapping {
        self.wrapping[self.largest().0 as usize]
    }

    /// Whether any cluster wraps the box.
    pub fn percolates(&self) -> bool {
        self.wrapping.iter().any(|w| w.any())
    }
}

/// Union–find over disks with the integer image offset of each disk relative to
/// its parent: image(i) = image(parent(i)) + off[i].
struct Forest {
    parent: Vec<u32>,
    off: Vec<[i32; 2]>,
    size: Vec<u32>,
    winding: Vec<[[i32; 2]; 2]>,
    rank: Vec<u8>,
    path: Vec<u32>,
}

fn cross(a: [i32; 2], b: [i32; 2]) -> i64 {
    a[0] as i64 * b[1] as i64 - a[1] as i64 * b[0] as i64
}

impl Forest {
    fn new(n: usize) -> Forest {
        Forest {
            parent: (0..n as u32).collect(),
            off: vec![[0, 0]; n],
            size: vec![1; n],
            winding: vec![[[0; 2]; 2]; n],
            rank: vec![0; n],
            path: Vec::new(),
        }
    }

    /// (root, image of i relative to the root), compressing the path.
    fn find(&mut self, i: u32) -> (u32, [i32; 2]) {
        let mut r = i;
        self.path.clear();
        while self.parent[r as usize] != r {
            self.path.push(r);
            r = self.parent[r as usize];
        }
        // Walk back from the node nearest the root, accumulating offsets.
        let mut acc = [0i32; 2];
        for k in (0..self.path.len()).rev() {
            let v = self.path[k] as usize;
            acc[0] += self.off[v][0];
            acc[1] += self.off[v][1];
            self.off[v] = acc;
            self.parent[v] = r;
        }
        let o = if i == r { [0, 0] } else { self.off[i as usize] };
        (r, o)
    }

    fn add_winding(&mut self, root: usize, w: [i32; 2]) {
        if w == [0, 0] {
            return;
        }
        match self.rank[root] {
            0 => {
                self.winding[root][0] = w;
                self.rank[root] = 1;
            }
            // A vector parallel to the first adds nothing: parallel nonzero vectors
            // have the same zero components.
            1 if cross(self.winding[root][0], w) != 0 => {
                self.winding[root][1] = w;
                self.rank[root] = 2;
            }
            _ => {}
        }
    }

    /// A bond with image(b) − image(a) = s.
    fn bond(&mut self, a: u32, b: u32, s: [i32; 2]) {
        let (ra, oa) = self.find(a);
        let (rb, ob) = self.find(b);
        if ra == rb {
            let w = [s[0] - (ob[0] - oa[0]), s[1] - (ob[1] - oa[1])];
            self.add_winding(ra as usize, w);
            return;
        }
        // image(rb) − image(ra) = oa + s − ob
        let mut d = [oa[0] + s[0] - ob[0], oa[1] + s[1] - ob[1]];
        let (big, small) = if self.size[ra as usize] >= self.size[rb as usize] {
            (ra, rb)
        } else {
            d = [-d[0], -d[1]];
            (rb, ra)
        };
        self.parent[small as usize] = big;
        self.off[small as usize] = d;
        self.size[big as usize] += self.size[small as usize];
        let (ws, rs) = (self.winding[small as usize], self.rank[small as usize]);
        for &w in ws.iter().take(rs as usize) {
            self.add_winding(big as usize, w);
        }
    }
}

/// The clusters for bond gap `gap` (s ≥ 0, finite; [`DEFAULT_GAP`] = 0.1).
///
/// Disks i and j are bonded iff `d² < c·c` with c = (1 + s)(σ_i + σ_j)/2 (computed
/// as `(1.0 + s) * sigma` for a common diameter) and
/// d² = dx·dx + dy·dy the minimum-image squared distance (across a sliding boundary
/// that of [`Disks::displacement`]): the surface gap
/// d − (σ_i + σ_j)/2 is *strictly* below s times the pair's mean diameter (s·σ for
/// equal disks). A pair exactly at the cutoff is not bonded. The largest cutoff
/// must be below half the smaller box side. O(N) with a cell list.
pub fn clusters(disks: &Disks<'_>, gap: f64) -> Result<Clusters, ObserveError> {
    check("gap", gap, gap >= 0.0, "finite, >= 0")?;
    let cut_max = (1.0 + gap) * disks.max_diameter();
    disks.check_range("bond cutoff (1 + s)*sigma", cut_max)?;
    let n = disks.n();
    let cells = disks.cells(cut_max, 1)?;
    let mut forest = Forest::new(n);
    let mut bonds = 0u64;
    let d = disks.diameters();
    let f = 0.5 * (1.0 + gap);
    let mono = match d {
        PerDisk::All(s) => Some((1.0 + gap) * s),
        PerDisk::Each(_) => None,
    };
    // Union–find runs on slots (cell order: better locality); shifts are of b
    // relative to a.
    cells.for_each_pair(|a, b, dx, dy, kx, ky| {
        let d2 = dx * dx + dy * dy;
        let c = match mono {
            Some(c) => c,
            None => f * (d.get(cells.index(a)) + d.get(cells.index(b))),
        };
        if d2 < c * c {
            bonds += 1;
            forest.bond(a as u32, b as u32, [kx, ky]);
        }
    });
    // Labels in order of the lowest disk index of each cluster.
    let mut slot_of = vec![0u32; n];
    for s in 0..n {
        slot_of[cells.index(s)] = s as u32;
    }
    let mut label_of_root = vec![u32::MAX; n];
    let mut labels = vec![0u32; n];
    let mut sizes = Vec::new();
    let mut wrapping = Vec::new();
    for i in 0..n {
        let (root, _) = forest.find(slot_of[i]);
        let r = root as usize;
        if label_of_root[r] == u32::MAX {
            label_of_root[r] = sizes.len() as u32;
            sizes.push(forest.size[r]);
            let rank = forest.rank[r];
            let ws = &forest.winding[r][..rank as usize];
            wrapping.push(Wrapping {
                x: ws.iter().any(|w| w[0] != 0),
                y: ws.iter().any(|w| w[1] != 0),
                rank,
            });
        }
        labels[i] = label_of_root[r];
    }
    Ok(Clusters {
        gap,
        labels,
        sizes,
        wrapping,
        bonds,
    })
}
