//! Banded matrices and their LU factorisation with partial pivoting.
//!
//! Storage follows LAPACK's band format for `dgbtrf` (E. Anderson et al.,
//! *LAPACK Users' Guide*, 3rd ed., sec. 5.3.3): column-major with leading
//! dimension `2 kl + ku + 1`, element `(i, j)` at row `kl + ku + i − j` of
//! column `j`. The top `kl` rows of each column hold the fill-in of partial
//! pivoting: row interchanges within the `kl + 1` candidates widen `U` to
//! `kl + ku` superdiagonals. The algorithm is the unblocked `dgbtf2`
//! (Golub & Van Loan, *Matrix Computations*, 4th ed., alg. 4.3.5 with
//! pivoting): column by column, pick the largest candidate in the column,
//! swap rows, scale the multipliers, update the trailing `kl × (kl + ku)`
//! block. No allocation after construction. The solve's updates are fused
//! multiply-adds ([`f64::mul_add`]: correctly rounded, one rounding fewer on
//! the chain from one row to the next; the dispatched AVX2+FMA and the
//! baseline versions of [`crate::simd`] give the same bits).

/// A square `n × n` matrix with `kl` sub- and `ku` superdiagonals, which can
/// be factorised in place.
#[derive(Clone, Debug, PartialEq)]
pub struct Banded {
    n: usize,
    kl: usize,
    ku: usize,
    /// Leading dimension `2 kl + ku + 1`.
    ld: usize,
    /// Column-major band storage, `n · ld` entries (element `(i, j)` at [`Self::index`]).
    pub(crate) data: Vec<f64>,
    /// Row interchanged with row `j` at step `j` of the factorisation.
    pivots: Vec<usize>,
    /// `1/U_jj` of the factorisation.
    inv_diag: Vec<f64>,
}

/// The factorisation met a zero pivot in this column: the matrix is singular.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Singular(pub usize);

impl Banded {
    /// A zero matrix. Allocates here only.
    pub fn new(n: usize, kl: usize, ku: usize) -> Self {
        let (kl, ku) = (kl.min(n.saturating_sub(1)), ku.min(n.saturating_sub(1)));
        let ld = 2 * kl + ku + 1;
        Self { n, kl, ku, ld, data: vec![0.0; n * ld], pivots: vec![0; n], inv_diag: vec![0.0; n] }
    }

    /// `(kl, ku)`, the band of the matrix before factorisation.
    pub fn bandwidth(&self) -> (usize, usize) {
        (self.kl, self.ku)
    }

    /// Whether `(i, j)` lies in the band `j − ku <= i <= j + kl`.
    #[inline]
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && i <= j + self.kl && j <= i + self.ku
    }

    /// The dimension `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Where element `(i, j)` of the band is stored in `data`.
    #[inline]
    pub(crate) fn index(&self, i: usize, j: usize) -> usize {
        j * self.ld + self.kl + self.ku + i - j
    }

    /// Sets all entries (and the fill-in area) to zero.
    pub fn fill_zero(&mut self) {
        self.data.fill(0.0);
    }

    /// Element `(i, j)`: zero outside the band.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if self.in_band(i, j) {
            self.data[self.index(i, j)]
        } else {
            0.0
        }
    }

    /// Sets element `(i, j)`, which must lie in the band.
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        assert!(self.in_band(i, j), "({i}, {j}) outside the band {:?}", (self.kl, self.ku));
        let k = self.index(i, j);
        self.data[k] = v;
    }

    /// Adds `v` to element `(i, j)`, which must lie in the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        assert!(self.in_band(i, j), "({i}, {j}) outside the band {:?}", (self.kl, self.ku));
        let k = self.index(i, j);
        self.data[k] += v;
    }

    /// `self = diag · I + scale · src`, with `src` of the same dimension and band;
    /// clears the fill-in area for [`Self::lu_factor`].
    pub fn assign_shifted(&mut self, src: &Banded, scale: f64, diag: f64) {
        assert!((src.n, src.kl, src.ku) == (self.n, self.kl, self.ku), "another layout");
        let (kl, ku, ld) = (self.kl, self.ku, self.ld);
        for (d, s) in self.data.chunks_exact_mut(ld).zip(src.data.chunks_exact(ld)) {
            d[..kl].fill(0.0);
            for (d, s) in d[kl..].iter_mut().zip(&s[kl..]) {
                *d = scale * s;
            }
            d[kl + ku] += diag;
        }
    }

    /// Factorises `P A = L U` in place (LAPACK `dgbtf2`). On a zero pivot the
    /// contents are unusable and the error names the column.
    /// Inlined, it takes the instruction set of its caller (the AVX2 version
    /// of `solver::SecondOrder::factor`).
    #[inline(always)]
    pub fn lu_factor(&mut self) -> Result<(), Singular> {
        // Fixed-length inner loops for the common lower bandwidths let the
        // compiler unroll and vectorise them (5x fewer instructions at kl = 7).
        match (self.kl, self.ku) {
            (1, _) => self.factor::<1>(true),
            (2, _) => self.factor::<2>(true),
            (3, _) => self.factor::<3>(true),
            (4, _) => self.factor::<4>(true),
            (5, _) => self.factor::<5>(true),
            (6, _) => self.factor::<6>(true),
            (7, _) => self.factor::<7>(true),
            (8, _) => self.factor::<8>(true),
            _ => self.factor::<1>(false),
        }
    }

    /// [`Self::lu_factor`] with `kl = KL` when `fixed`, any `kl` otherwise,
    /// then U's columns scaled for the solve.
    #[inline(always)]
    fn factor<const KL: usize>(&mut self, fixed: bool) -> Result<(), Singular> {
        let (n, kl, ku, ld) = (self.n, self.kl, self.ku, self.ld);
        // Row `kv` of the storage is the diagonal: U's superdiagonals lie
        // above; element (i, c) sits at c·(ld − 1) + kv + i.
        let kv = kl + ku;
        let a = &mut self.data[..];
        // `ju`: the last column the pivot rows so far reach.
        let mut ju = 0;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let full = fixed && km == KL;
            let col = j * ld + kv;
            // Largest candidate in rows j..=j+km of column j.
            let (mut p, mut max) = (0, a[col].abs());
            for (r, v) in a[col + 1..=col + km].iter().enumerate() {
                if v.abs() > max {
                    (p, max) = (r + 1, v.abs());
                }
            }
            self.pivots[j] = j + p;
            if max == 0.0 || !max.is_finite() {
                return Err(Singular(j));
            }
            ju = ju.max((j + ku + p).min(n - 1));
            if p != 0 {
                for c in j..=ju {
                    a.swap(c * (ld - 1) + kv + j, c * (ld - 1) + kv + j + p);
                }
            }
            let inv = 1.0 / a[col];
            self.inv_diag[j] = inv;
            if km == 0 {
                continue;
            }
            // Multipliers, then the rank-1 update of the trailing block column
            // by column: column c holds rows j..=j+km contiguously.
            let (_, tail) = a.split_at_mut(col + 1);
            let (mult, tail) = tail.split_at_mut(km);
            mult.iter_mut().for_each(|m| *m *= inv);
            // Column c's rows j..=j+km start at c·(ld − 1) + kv + j (`tail`
            // at col + 1 + km): one chunk of ld − 1 entries per column after j.
            let first = (j + 1) * (ld - 1) + kv + j - (col + 1 + km);
            let columns = tail[first..].chunks_mut(ld - 1).take(ju - j);
            if full {
                let mult: [f64; KL] = (&*mult).try_into().unwrap();
                for chunk in columns {
                    let (u, x) = (chunk[0], &mut chunk[1..=KL]);
                    for r in 0..KL {
                        x[r] -= mult[r] * u;
                    }
                }
            } else {
                for chunk in columns {
                    let (u, x) = (chunk[0], &mut chunk[1..=km]);
                    for (x, m) in x.iter_mut().zip(&*mult) {
                        *x -= m * u;
                    }
                }
            }
        }
        // Scale U's off-diagonal columns by 1/U_jj for the solve.
        for j in 1..n {
            let (col, inv) = (j * ld + kv, self.inv_diag[j]);
            a[col - j.min(kv)..col].iter_mut().for_each(|u| *u *= inv);
        }
        Ok(())
    }

    /// Solves `A x = b` in place with the factors of [`Self::lu_factor`]
    /// (LAPACK `dgbtrs`, no transpose).
    /// Inlined like [`Self::lu_factor`].
    #[inline(always)]
    pub fn solve(&self, b: &mut [f64]) {
        match (self.kl, self.kl + self.ku) {
            (1, 2) => self.solve_with::<1, 2>(b),
            (2, 4) => self.solve_with::<2, 4>(b),
            (3, 6) => self.solve_with::<3, 6>(b),
            (4, 8) => self.solve_with::<4, 8>(b),
            (5, 9) => self.solve_with::<5, 9>(b),
            (7, 12) => self.solve_with::<7, 12>(b),
            _ if self.n == 0 => {}
            _ => {
                self.forward_from(b, 0);
                self.back_from(b, self.n - 1);
            }
        }
    }

    /// The forward pass of the solve from column `j0` on, for any band.
    fn forward_from(&self, b: &mut [f64], j0: usize) {
        let (n, kl, ld) = (self.n, self.kl, self.ld);
        let kv = kl + self.ku;
        for j in j0..n.saturating_sub(1) {
            let km = kl.min(n - 1 - j);
            b.swap(j, self.pivots[j]);
            let (cur, col) = (b[j], j * ld + kv);
            for (x, m) in b[j + 1..=j + km].iter_mut().zip(&self.data[col + 1..=col + km]) {
                *x = (-m).mul_add(cur, *x);
            }
        }
    }

    /// The back substitution of the solve from column `j0` down, for any band.
    fn back_from(&self, b: &mut [f64], j0: usize) {
        let (kv, ld) = (self.kl + self.ku, self.ld);
        for j in (0..=j0).rev() {
            let col = j * ld + kv;
            let bj = b[j];
            b[j] = bj * self.inv_diag[j];
            let lo = j.saturating_sub(kv);
            for (x, u) in b[lo..j].iter_mut().zip(&self.data[col - (j - lo)..col]) {
                *x = (-u).mul_add(bj, *x);
            }
        }
    }

    /// [`Self::solve`] with `kl = KL`, `kl + ku = KV`: fixed-length updates
    /// wherever a column's band is whole (all but the last `KL` columns of the
    /// forward pass and the first `KV` of the back substitution), the general
    /// ones at the ends ([`Self::forward_from`], [`Self::back_from`]). U's
    /// columns are pre-scaled by `1/U_jj` ([`Self::lu_factor`]), which takes
    /// the division off the chain from one column to the next.
    #[inline(always)]
    fn solve_with<const KL: usize, const KV: usize>(&self, b: &mut [f64]) {
        let (n, ld) = (self.n, self.ld);
        let a = &self.data[..];
        let b = &mut b[..n];
        // L: the interchanges and multipliers, column by column. `cur`
        // carries the row the next column needs in a register (no
        // interchange: the common case), off the store-and-reload chain.
        let mut j = 0;
        let mut cur = b.first().copied().unwrap_or(0.0);
        while j + KL < n {
            if self.pivots[j] != j {
                b.swap(j, self.pivots[j]);
                cur = b[j];
            }
            let col = j * ld + KV;
            let x: &mut [f64; KL] = (&mut b[j + 1..j + 1 + KL]).try_into().unwrap();
            let m: &[f64; KL] = a[col + 1..col + 1 + KL].try_into().unwrap();
            for r in 0..KL {
                x[r] = (-m[r]).mul_add(cur, x[r]);
            }
            cur = x[0];
            j += 1;
        }
        self.forward_from(b, j);
        // U: back substitution, column-oriented, `cur` as above.
        let Some(mut j) = n.checked_sub(1) else { return };
        let mut cur = b[j];
        while j >= KV {
            let col = j * ld + KV;
            b[j] = cur * self.inv_diag[j];
            let x: &mut [f64; KV] = (&mut b[j - KV..j]).try_into().unwrap();
            let u: &[f64; KV] = a[col - KV..col].try_into().unwrap();
            for r in 0..KV {
                x[r] = (-u[r]).mul_add(cur, x[r]);
            }
            cur = x[KV - 1];
            j -= 1;
        }
        self.back_from(b, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::test_systems::Rng;

    fn random_banded(rng: &mut Rng, n: usize, kl: usize, ku: usize, dominance: f64) -> Banded {
        let mut a = Banded::new(n, kl, ku);
        for i in 0..n {
            for j in i.saturating_sub(kl)..=(i + ku).min(n - 1) {
                a.set(i, j, rng.next());
            }
            a.add(i, i, dominance * (kl + ku + 1) as f64);
        }
        a
    }

    /// Dense Gaussian elimination with partial pivoting (row-major).
    fn dense_solve(a: &Banded, b: &[f64]) -> Vec<f64> {
        let n = a.n;
        let mut m: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| a.get(i, j)).collect()).collect();
        let mut x = b.to_vec();
        for k in 0..n {
            let p = (k..n).max_by(|&r, &s| m[r][k].abs().total_cmp(&m[s][k].abs())).unwrap();
            m.swap(k, p);
            x.swap(k, p);
            let (top, rest) = m.split_at_mut(k + 1);
            let pivot = &top[k];
            for (r, row) in rest.iter_mut().enumerate() {
                let f = row[k] / pivot[k];
                for (v, p) in row[k..].iter_mut().zip(&pivot[k..]) {
                    *v -= f * p;
                }
                x[k + 1 + r] -= f * x[k];
            }
        }
        for k in (0..n).rev() {
            let s: f64 = (k + 1..n).map(|c| m[k][c] * x[c]).sum();
            x[k] = (x[k] - s) / m[k][k];
        }
        x
    }

    fn check(n: usize, kl: usize, ku: usize, dominance: f64, seed: u64) {
        let mut rng = Rng(seed);
        let a = random_banded(&mut rng, n, kl, ku, dominance);
        let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();
        let expected = dense_solve(&a, &b);
        let mut lu = a.clone();
        lu.lu_factor().unwrap();
        let mut x = b.clone();
        lu.solve(&mut x);
        let scale = expected.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (i, (x, e)) in x.iter().zip(&expected).enumerate() {
            assert!((x - e).abs() < 1e-10 * scale, "n {n} ({kl}, {ku}) d {dominance}: x[{i}]");
        }
        // The residual of the original matrix is small too.
        for (i, bi) in b.iter().enumerate() {
            let ri: f64 = (0..n).map(|j| a.get(i, j) * x[j]).sum();
            assert!((ri - bi).abs() < 1e-10 * scale * (kl + ku + 1) as f64);
        }
    }

    #[test]
    fn matches_dense_solve_on_dominant_matrices() {
        for (n, kl, ku) in [
            (1, 0, 0),
            (5, 1, 1),
            (40, 7, 5),
            (82, 7, 5),
            (30, 0, 3),
            (30, 4, 0),
            (42, 5, 4),
            (201, 3, 3),
            (7, 3, 3),
            (8, 3, 3),
            (9, 2, 2),
            (30, 2, 2),
        ] {
            check(n, kl, ku, 1.0, 7 + n as u64);
        }
    }

    #[test]
    fn matches_dense_solve_with_pivoting() {
        // Without a dominant diagonal the pivots move rows and U fills in up
        // to kl + ku superdiagonals.
        for (n, kl, ku) in [
            (2, 1, 1),
            (10, 3, 2),
            (82, 7, 5),
            (402, 7, 5),
            (20, 19, 19),
            (9, 2, 6),
            (42, 5, 4),
            (17, 1, 1),
            (3, 9, 9),
            (201, 3, 3),
            (8, 3, 3),
            (30, 2, 2),
        ] {
            for seed in 1..5 {
                check(n, kl, ku, 0.0, seed * 1000 + n as u64);
            }
        }
    }

    #[test]
    fn pivoting_is_needed_and_done() {
        // [[0, 1], [1, 0]] has a zero leading entry.
        let mut a = Banded::new(2, 1, 1);
        a.set(0, 1, 1.0);
        a.set(1, 0, 1.0);
        a.lu_factor().unwrap();
        let mut b = [2.0, 3.0];
        a.solve(&mut b);
        assert_eq!(b, [3.0, 2.0]);
    }

    #[test]
    fn singular_matrix_is_reported() {
        let mut a = Banded::new(3, 1, 1);
        a.set(0, 0, 1.0);
        a.set(1, 1, 1.0);
        assert_eq!(a.lu_factor(), Err(Singular(2)));
    }

    #[test]
    fn assign_shifted_forms_diag_minus_jacobian() {
        let mut rng = Rng(3);
        let j = random_banded(&mut rng, 12, 2, 3, 0.0);
        let mut e = random_banded(&mut rng, 12, 2, 3, 0.0);
        e.assign_shifted(&j, -1.0, 5.0);
        for r in 0..12 {
            for c in 0..12 {
                let want = if r == c { 5.0 } else { 0.0 } - j.get(r, c);
                assert_eq!(e.get(r, c), want);
            }
        }
    }
}
