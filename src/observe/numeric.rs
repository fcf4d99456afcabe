//! Small numerical helpers shared by the metrics.

/// Compensated (Neumaier) summation: the error stays at a few ulps of the result
/// however many terms of mixed sign are added.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Sum {
    s: f64,
    c: f64,
}

impl Sum {
    #[inline(always)]
    pub fn add(&mut self, x: f64) {
        let t = self.s + x;
        if libm::fabs(self.s) >= libm::fabs(x) {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }

    #[inline(always)]
    pub fn get(&self) -> f64 {
        self.s + self.c
    }
}

/// Least-squares polynomial of degree `deg` (≤ 3) through (x, y) points, evaluated
/// at `at`. Solved on x − at (so the value is the constant coefficient) by
/// Gaussian elimination with partial pivoting. `None` if singular.
pub(crate) fn polyfit_at(xs: &[f64], ys: &[f64], deg: usize, at: f64) -> Option<f64> {
    let k = deg + 1;
    if deg > 3 || xs.len() < k {
        return None;
    }
    let mut a = [[0.0f64; 5]; 4];
    for (&x, &y) in xs.iter().zip(ys) {
        let u = x - at;
        let mut p = [1.0f64; 7];
        for i in 1..7 {
            p[i] = p[i - 1] * u;
        }
        for r in 0..k {
            for c in 0..k {
                a[r][c] += p[r + c];
            }
            a[r][k] += p[r] * y;
        }
    }
    for col in 0..k {
        let piv =
            (col..k).max_by(|&i, &j| libm::fabs(a[i][col]).total_cmp(&libm::fabs(a[j][col])))?;
        if a[piv][col] == 0.0 {
            return None;
        }
        a.swap(col, piv);
        for r in 0..k {
            if r != col {
                let f = a[r][col] / a[col][col];
                let pivot_row = a[col];
                for (x, p) in a[r][col..=k].iter_mut().zip(&pivot_row[col..=k]) {
                    *x -= f * p;
                }
            }
        }
    }
    Some(a[0][k] / a[0][0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compensated_sum_is_exact_on_cancellation() {
        let mut s = Sum::default();
        for x in [1e16, 1.0, -1e16, 1.0] {
            s.add(x);
        }
        assert_eq!(s.get(), 2.0);
    }

    #[test]
    fn polyfit_recovers_a_quadratic() {
        let xs: [f64; 6] = [1.0, 1.1, 1.2, 1.3, 1.4, 1.5];
        let ys: alloc::vec::Vec<f64> = xs.iter().map(|x| 3.0 - 2.0 * x + 0.5 * x * x).collect();
        let v = polyfit_at(&xs, &ys, 2, 1.0).unwrap();
        assert!((v - 1.5).abs() < 1e-12, "{v}");
    }
}
