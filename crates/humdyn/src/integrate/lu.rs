//! Dense LU factorisation with partial pivoting, in place, without
//! allocation after creation: the linear solver of the Newton iterations.
//!
//! The matrix is equilibrated first (rows, then columns, scaled to unit
//! largest entry, as LAPACK's `dgeequ`): the iteration matrices of
//! index-2 DAEs mix entries of size `c_j ~ 1/h` with entries of size 1,
//! and partial pivoting on the unscaled matrix loses the multipliers'
//! digits at small steps.

use nalgebra::DMatrix;

/// An n × n matrix and its LU factors (`P A = L U`, unit lower `L`).
#[derive(Clone, Debug)]
pub(crate) struct DenseLu {
    /// The matrix before [`DenseLu::factor`], its factors after.
    pub(crate) a: DMatrix<f64>,
    piv: Vec<usize>,
    row_scale: Vec<f64>,
    col_scale: Vec<f64>,
    /// After a failed [`DenseLu::factor`]: the row or column with no
    /// usable entry (a zero row or column, or the column of a zero pivot).
    pub(crate) degenerate: Option<usize>,
}

impl DenseLu {
    pub(crate) fn new(n: usize) -> Self {
        DenseLu {
            a: DMatrix::zeros(n, n),
            piv: vec![0; n],
            row_scale: vec![1.0; n],
            col_scale: vec![1.0; n],
            degenerate: None,
        }
    }

    /// Factors `a` in place; `false` when a pivot is zero (singular).
    pub(crate) fn factor(&mut self) -> bool {
        let n = self.a.nrows();
        let a = self.a.as_mut_slice(); // column-major
        self.degenerate = None;
        // equilibrate: rows, then columns
        self.row_scale.iter_mut().for_each(|r| *r = 0.0);
        for j in 0..n {
            for i in 0..n {
                self.row_scale[i] = self.row_scale[i].max(a[j * n + i].abs());
            }
        }
        for (i, r) in self.row_scale.iter_mut().enumerate() {
            if !(r.is_finite() && *r > 0.0) {
                self.degenerate = Some(i);
                return false;
            }
            *r = 1.0 / *r;
        }
        for j in 0..n {
            let col = &mut a[j * n..(j + 1) * n];
            let mut m: f64 = 0.0;
            for (x, r) in col.iter_mut().zip(&self.row_scale) {
                *x *= r;
                m = m.max(x.abs());
            }
            if m == 0.0 {
                self.degenerate = Some(j);
                return false;
            }
            self.col_scale[j] = 1.0 / m;
            col.iter_mut().for_each(|x| *x /= m);
        }
        for k in 0..n {
            // pivot: the largest entry of column k at or below the diagonal
            let col = &a[k * n..(k + 1) * n];
            let (mut p, mut best) = (k, col[k].abs());
            for (i, v) in col.iter().enumerate().skip(k + 1) {
                if v.abs() > best {
                    best = v.abs();
                    p = i;
                }
            }
            self.piv[k] = p;
            if best == 0.0 || !best.is_finite() {
                self.degenerate = Some(k);
                return false;
            }
            if p != k {
                for j in 0..n {
                    a.swap(j * n + k, j * n + p);
                }
            }
            let inv = 1.0 / a[k * n + k];
            for i in k + 1..n {
                a[k * n + i] *= inv;
            }
            // rank-one update of the trailing block, column by column
            let (left, right) = a.split_at_mut((k + 1) * n);
            let lk = &left[k * n + k + 1..k * n + n];
            for j in 0..n - k - 1 {
                let cj = &mut right[j * n..(j + 1) * n];
                let ukj = cj[k];
                if ukj != 0.0 {
                    for (c, l) in cj[k + 1..].iter_mut().zip(lk) {
                        *c -= l * ukj;
                    }
                }
            }
        }
        true
    }

    /// Solves `A x = b` in place with the factors.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let n = self.a.nrows();
        let a = self.a.as_slice();
        for (x, r) in b.iter_mut().zip(&self.row_scale) {
            *x *= r;
        }
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        // L y = P b (column-oriented forward substitution)
        for k in 0..n {
            let bk = b[k];
            if bk != 0.0 {
                for (bi, l) in b[k + 1..].iter_mut().zip(&a[k * n + k + 1..(k + 1) * n]) {
                    *bi -= l * bk;
                }
            }
        }
        // U x = y
        for k in (0..n).rev() {
            b[k] /= a[k * n + k];
            let bk = b[k];
            if bk != 0.0 {
                for (bi, u) in b[..k].iter_mut().zip(&a[k * n..k * n + k]) {
                    *bi -= u * bk;
                }
            }
        }
        for (x, c) in b.iter_mut().zip(&self.col_scale) {
            *x *= c;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_random_system() {
        let n = 7;
        let m = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == j { 0.5 } else { 0.0 });
        let x: Vec<f64> = (0..n).map(|i| i as f64 - 2.0).collect();
        let b = &m * nalgebra::DVector::from_column_slice(&x);
        let mut lu = DenseLu::new(n);
        lu.a.copy_from(&m);
        assert!(lu.factor());
        let mut y = b.as_slice().to_vec();
        lu.solve(&mut y);
        for i in 0..n {
            assert!((y[i] - x[i]).abs() < 1e-12, "{y:?}");
        }
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut lu = DenseLu::new(3);
        lu.a.copy_from(&DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0]));
        assert!(!lu.factor());
    }
}
