//! Two banded systems coupled only through one shared unknown, factorised
//! side by side: the two lanes of every entry.
//!
//! The matrix, in block form, with `A` and `B` both `m × m` of the band
//! `(3, 3)` and the border `a, b, c_A, c_B` non-zero only in their last three
//! entries:
//!
//! ```text
//! [ A     0     a ] [x_A]   [r_A]
//! [ 0     B     b ] [x_B] = [r_B]
//! [ c_Aᵀ  c_Bᵀ  d ] [x_d]   [r_d]
//! ```
//!
//! Each lane holds one chain bordered by the shared unknown: the
//! `(m + 1) × (m + 1)` band matrix `[[A, a], [c_Aᵀ, d_A]]` in lane 0 and
//! `[[B, b], [c_Bᵀ, d_B]]` in lane 1, with `d = d_A + d_B`. Both are
//! factorised by the band LU with partial pivoting of [`crate::banded`]
//! (LAPACK `dgbtf2`'s storage and steps, lane by lane, `kl = ku = 3`) over
//! their first `m` columns, the border row eliminated but never a pivot
//! candidate. With `P_A A = L_A U_A` from those steps, lane 0 becomes
//!
//! ```text
//! [[A, a], [c_Aᵀ, d_A]] = [[P_Aᵀ L_A, 0], [g_Aᵀ, 1]] · [[U_A, f_A], [0, d_A − g_Aᵀ f_A]]
//! f_A = L_A⁻¹ P_A a   (the border column, carried through the row operations)
//! g_Aᵀ = c_Aᵀ U_A⁻¹   (the border row's multipliers)
//! ```
//!
//! and lane 1 likewise. Eliminating `x_A` and `x_B` from the border's equation,
//! with `c_Aᵀ A⁻¹ a = g_Aᵀ f_A` and `c_Aᵀ A⁻¹ r_A = g_Aᵀ y_A`, `y_A = L_A⁻¹ P_A
//! r_A` (and so for B):
//!
//! ```text
//! s x_d = y_d,   s = (d_A − g_Aᵀ f_A) + (d_B − g_Bᵀ f_B),
//!               y_d = (r_dA − g_Aᵀ y_A) + (r_dB − g_Bᵀ y_B),   r_d = r_dA + r_dB
//! U_A x_A = y_A − f_A x_d,   U_B x_B = y_B − f_B x_d
//! ```
//!
//! `s` (the Schur complement `d − c_Aᵀ A⁻¹ a − c_Bᵀ B⁻¹ b`) is the last pivot,
//! the sum of what the two lanes leave of the border's diagonal; `y_d` the sum of
//! what their forward passes leave of the border's row. `a` and `c_A` being
//! non-zero in their last three rows only, `f_A` is within the last six (an
//! interchange at column `j` reaches row `j + 3`) and `g_A` within the last
//! three (`U_Aᵀ` is lower triangular): no dense vector appears.
//! The solve runs the two chains' forward and back passes in the two lanes of
//! one vector and meets at the border.
//!
//! The fibre model is of this form (the pendulum angle is the border, each
//! fibre a chain from its anchor to D): half the rows of the one band
//! matrix of both chains, each pass's chain from row to row half as long.

use crate::banded::Singular;

#[cfg(target_arch = "x86_64")]
mod avx2;

/// Sub- and superdiagonals of each chain.
pub const KL: usize = 3;
const KU: usize = 3;
/// Leading dimension `2 kl + ku + 1` and the diagonal's row `kl + ku`.
pub const LD: usize = 2 * KL + KU + 1;
const KV: usize = KL + KU;

/// Two chains of `m` rows, bordered by row and column `m`, in band storage
/// with two lanes an entry (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct BorderedPair {
    m: usize,
    /// Column-major band storage, element `(i, j)` at [`Self::index`]: LAPACK's
    /// layout of [`crate::banded::Banded`], each entry the two lanes.
    pub(crate) data: Vec<[f64; 2]>,
    /// Per column and lane, the offset `p` of the row interchanged with row `j`.
    pivots: Vec<[u8; 2]>,
    /// `1/U_jj` per lane (the shared `1/s` in both lanes of the border).
    inv_diag: Vec<[f64; 2]>,
}

impl BorderedPair {
    /// A zero matrix of chains with `m` rows. Allocates here only.
    pub fn new(m: usize) -> Self {
        let n = m + 1;
        Self {
            m,
            data: vec![[0.0; 2]; n * LD],
            pivots: vec![[0; 2]; n],
            inv_diag: vec![[0.0; 2]; n],
        }
    }

    /// The rows of each chain; the border is row and column `m`.
    pub fn chain_len(&self) -> usize {
        self.m
    }

    /// Whether `(i, j)` lies in the band of the matrix before factorisation.
    #[inline]
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i <= self.m && j <= self.m && i <= j + KL && j <= i + KU
    }

    /// Where element `(i, j)` is stored in `data`.
    #[inline]
    pub(crate) fn index(&self, i: usize, j: usize) -> usize {
        j * LD + KV + i - j
    }

    /// Element `(i, j)` of lane `l`: zero outside the band.
    pub fn get(&self, i: usize, j: usize, l: usize) -> f64 {
        if self.in_band(i, j) {
            self.data[self.index(i, j)][l]
        } else {
            0.0
        }
    }

    /// `r = M q` lane by lane for the matrix before factorisation, `q` with
    /// `KL` zeros before and `KU` after (`q[KL + j]` for column `j`): row `j`
    /// of each lane is the sum over its band in column order, by fused
    /// multiply-adds. The border's row is `r[m][0] + r[m][1]`.
    #[inline(always)]
    pub fn times(&self, q: &[[f64; 2]], r: &mut [[f64; 2]]) {
        let (m, a) = (self.m, &self.data[..]);
        // Row j's entries lie LD − 1 apart in the storage; the rows at the
        // ends of the chains clip their windows.
        let interior = KL..(m + 1).saturating_sub(KU).max(KL);
        for j in (0..KL.min(m + 1)).chain(interior.end.max(KL.min(m + 1))..=m) {
            let (first, last) = (j.saturating_sub(KL), (j + KU).min(m));
            let start = self.index(j, first);
            let mut sum = [0.0; 2];
            for t in 0..=last - first {
                let (k, q) = (a[start + t * (LD - 1)], q[KL + first + t]);
                sum = [k[0].mul_add(q[0], sum[0]), k[1].mul_add(q[1], sum[1])];
            }
            r[j] = sum;
        }
        const SPAN: usize = (KL + KU) * (LD - 1) + 1;
        for j in interior {
            let start = j * LD + KV - KL * (LD - 1);
            let k: &[[f64; 2]; SPAN] = a[start..start + SPAN].try_into().unwrap();
            let q: &[[f64; 2]; KL + KU + 1] = q[j..=j + KL + KU].try_into().unwrap();
            let mut sum = [0.0; 2];
            for t in 0..=KL + KU {
                let k = k[t * (LD - 1)];
                sum = [k[0].mul_add(q[t][0], sum[0]), k[1].mul_add(q[t][1], sum[1])];
            }
            r[j] = sum;
        }
    }

    /// Factorises both lanes in place; on a zero pivot the contents are
    /// unusable and the error names the column (`m`: the Schur complement).
    /// Inlined, it takes the instruction set of its caller.
    #[inline(always)]
    pub fn factor(&mut self) -> Result<(), Singular> {
        let m = self.m;
        // Away from the end, column j's candidates and the 3 × 6 block it
        // updates lie in one fixed window of the storage (element (j + r, j +
        // t) at 10j + 6 + 9t + r), and every column updates all six columns to
        // its right and swaps across all seven: where a lane's pivot rows do
        // not reach, its row j is zero there (the general
        // loop's `ju`), and x − m·0 and swapping zeros change nothing.
        let interior = m.saturating_sub(5);
        for j in 0..interior {
            let col = j * LD + KV;
            let w: &mut [[f64; 2]; 58] = (&mut self.data[col..col + 58]).try_into().unwrap();
            let mut inv = [0.0; 2];
            for l in 0..2 {
                let (mut p, mut max) = (0, w[0][l].abs());
                for (r, v) in w[..4].iter().enumerate().skip(1) {
                    if v[l].abs() > max {
                        (p, max) = (r, v[l].abs());
                    }
                }
                if max == 0.0 || !max.is_finite() {
                    return Err(Singular(j));
                }
                self.pivots[j][l] = p as u8;
                if p != 0 {
                    for t in 0..7 {
                        let x = w[9 * t][l];
                        w[9 * t][l] = w[9 * t + p][l];
                        w[9 * t + p][l] = x;
                    }
                }
                inv[l] = 1.0 / w[0][l];
            }
            self.inv_diag[j] = inv;
            let scale = |v: [f64; 2]| [v[0] * inv[0], v[1] * inv[1]];
            let mult = [scale(w[1]), scale(w[2]), scale(w[3])];
            w[1..4].copy_from_slice(&mult);
            for t in 1..7 {
                let u = w[9 * t];
                for (r, mult) in mult.iter().enumerate() {
                    let x = &mut w[9 * t + 1 + r];
                    *x = [x[0] - mult[0] * u[0], x[1] - mult[1] * u[1]];
                }
            }
        }
        let a = &mut self.data[..];
        // Per lane, the last column the pivot rows so far reach (at most
        // interior − 1 + 6; none when no column was taken above).
        let mut ju = [if interior == 0 { 0 } else { (interior + 5).min(m) }; 2];
        for j in interior..m {
            // Pivot candidates below j (the border row is none), and the rows
            // the column eliminates (the border's among them near the end).
            let (candidates, below) = (KL.min(m - 1 - j), KL.min(m - j));
            let col = j * LD + KV;
            let mut inv = [0.0; 2];
            for l in 0..2 {
                let (mut p, mut max) = (0, a[col][l].abs());
                for r in 1..=candidates {
                    if a[col + r][l].abs() > max {
                        (p, max) = (r, a[col + r][l].abs());
                    }
                }
                if max == 0.0 || !max.is_finite() {
                    return Err(Singular(j));
                }
                self.pivots[j][l] = p as u8;
                ju[l] = ju[l].max((j + KU + p).min(m));
                if p != 0 {
                    for c in j..=ju[l] {
                        let (x, y) = (c * (LD - 1) + KV + j, c * (LD - 1) + KV + j + p);
                        let t = a[x][l];
                        a[x][l] = a[y][l];
                        a[y][l] = t;
                    }
                }
                inv[l] = 1.0 / a[col][l];
            }
            self.inv_diag[j] = inv;
            let mut mult = [[0.0; 2]; KL];
            for (r, mult) in mult.iter_mut().enumerate().take(below) {
                let v = &mut a[col + 1 + r];
                *v = [v[0] * inv[0], v[1] * inv[1]];
                *mult = *v;
            }
            // Both lanes up to the further reach: where a lane's pivot rows
            // do not reach, its row j is zero, and x − m·0 changes nothing.
            for c in j + 1..=ju[0].max(ju[1]) {
                let at = c * (LD - 1) + KV + j;
                let u = a[at];
                for (r, mult) in mult.iter().enumerate().take(below) {
                    let x = &mut a[at + 1 + r];
                    *x = [x[0] - mult[0] * u[0], x[1] - mult[1] * u[1]];
                }
            }
        }
        // The border's pivot: the two lanes' remainders of d together.
        let last = a[m * LD + KV];
        let s = last[0] + last[1];
        if s == 0.0 || !s.is_finite() {
            return Err(Singular(m));
        }
        self.inv_diag[m] = [1.0 / s; 2];
        // U's off-diagonal columns scaled by 1/U_jj for the solve.
        for j in 1..=m {
            let (col, inv) = (j * LD + KV, self.inv_diag[j]);
            for u in &mut a[col - j.min(KV)..col] {
                *u = [u[0] * inv[0], u[1] * inv[1]];
            }
        }
        Ok(())
    }

    /// Solves in place with the factors of [`Self::factor`]: `b[j]` holds row
    /// `j` of chain A in lane 0 and of chain B in lane 1; the border's
    /// right-hand side is `b[m][0] + b[m][1]` (either split), and both lanes
    /// of `b[m]` hold its solution on return. Away from the ends the rows the
    /// next columns update are carried in registers (as
    /// [`crate::banded::Banded::solve`]'s `(3, 3)` case does), a row loaded and
    /// stored once; with AVX2 in intrinsics ([`avx2`]), the same operations.
    #[inline(always)]
    pub fn solve(&self, b: &mut [[f64; 2]]) {
        let (m, a) = (self.m, &self.data[..]);
        let b = &mut b[..=m];
        let mut j = if m >= 4 { self.forward_window(b) } else { 0 };
        for j in j..m {
            let below = KL.min(m - j);
            swap_lanes(&mut b[j..], self.pivots[j]);
            let (cur, col) = (b[j], j * LD + KV);
            for (x, mult) in b[j + 1..=j + below].iter_mut().zip(&a[col + 1..=col + below]) {
                *x = [(-mult[0]).mul_add(cur[0], x[0]), (-mult[1]).mul_add(cur[1], x[1])];
            }
        }
        let y = b[m][0] + b[m][1];
        b[m] = [y; 2];
        j = if m > KV { self.back_window(b) } else { m };
        for j in (0..=j).rev() {
            let col = j * LD + KV;
            let bj = b[j];
            b[j] = [bj[0] * self.inv_diag[j][0], bj[1] * self.inv_diag[j][1]];
            let lo = j.saturating_sub(KV);
            for (x, u) in b[lo..j].iter_mut().zip(&a[col - (j - lo)..col]) {
                *x = [(-u[0]).mul_add(bj[0], x[0]), (-u[1]).mul_add(bj[1], x[1])];
            }
        }
    }

    /// The forward pass over rows `j` while `j + 3 < m` (`m >= 4`): `cur` is
    /// row `j`, `x0..x2` rows `j + 1 ..= j + 3`. Returns the first row left.
    #[inline(always)]
    fn forward_window(&self, b: &mut [[f64; 2]]) -> usize {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2() {
            // SAFETY: the CPU has AVX2 and FMA (simd::avx2).
            return unsafe { avx2::forward_window(self, b) };
        }
        let (m, a) = (self.m, &self.data[..]);
        let mut j = 0;
        let (mut cur, mut x0, mut x1, mut x2) = (b[0], b[1], b[2], b[3]);
        while j + 3 < m {
            interchange(self.pivots[j], &mut cur, [&mut x0, &mut x1, &mut x2], |a, b, l| {
                std::mem::swap(&mut a[l], &mut b[l])
            });
            b[j] = cur;
            let col = j * LD + KV;
            let mult: &[[f64; 2]; 3] = a[col + 1..col + 4].try_into().unwrap();
            let update = |mult: [f64; 2], x: [f64; 2]| {
                [(-mult[0]).mul_add(cur[0], x[0]), (-mult[1]).mul_add(cur[1], x[1])]
            };
            (cur, x0, x1, x2) =
                (update(mult[0], x0), update(mult[1], x1), update(mult[2], x2), b[j + 4]);
            j += 1;
        }
        b[j..j + 4].copy_from_slice(&[cur, x0, x1, x2]);
        j
    }

    /// The back substitution over rows `j` from `m` while `j > 6` (`m > 6`):
    /// `cur` is row `j`, `x0..x5` rows `j − 6 ..= j − 1` (U's columns are
    /// scaled by 1/U_jj: the update takes row `j` before it is). Returns the
    /// row left in `b[j]` unscaled.
    #[inline(always)]
    fn back_window(&self, b: &mut [[f64; 2]]) -> usize {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2() {
            // SAFETY: the CPU has AVX2 and FMA (simd::avx2).
            return unsafe { avx2::back_window(self, b) };
        }
        let (m, a) = (self.m, &self.data[..]);
        let mut j = m;
        let mut cur = b[j];
        let [mut x0, mut x1, mut x2, mut x3, mut x4, mut x5]: [[f64; 2]; 6] =
            b[j - 6..j].try_into().unwrap();
        while j > KV {
            let inv = self.inv_diag[j];
            b[j] = [cur[0] * inv[0], cur[1] * inv[1]];
            let col = j * LD + KV;
            let u: &[[f64; 2]; 6] = a[col - 6..col].try_into().unwrap();
            let update = |u: [f64; 2], x: [f64; 2]| {
                [(-u[0]).mul_add(cur[0], x[0]), (-u[1]).mul_add(cur[1], x[1])]
            };
            let y = [
                update(u[0], x0),
                update(u[1], x1),
                update(u[2], x2),
                update(u[3], x3),
                update(u[4], x4),
                update(u[5], x5),
            ];
            (cur, x5, x4, x3, x2, x1, x0) = (y[5], y[4], y[3], y[2], y[1], y[0], b[j - 7]);
            j -= 1;
        }
        b[j] = cur;
        b[j - 6..j].copy_from_slice(&[x0, x1, x2, x3, x4, x5]);
        j
    }
}

/// Row `j`'s interchanges in the forward window: lane `l` of `cur` with that
/// of row `j + p[l]` among the three `below` it; `swap(a, b, l)` exchanges
/// lane `l` of two rows (of the portable or the AVX2 representation).
#[inline(always)]
fn interchange<R>(
    p: [u8; 2],
    cur: &mut R,
    below: [&mut R; 3],
    swap: impl Fn(&mut R, &mut R, usize),
) {
    if p == [0, 0] {
        return;
    }
    let [x0, x1, x2] = below;
    for (l, p) in p.into_iter().enumerate() {
        match p {
            0 => {}
            1 => swap(cur, &mut *x0, l),
            2 => swap(cur, &mut *x1, l),
            _ => swap(cur, &mut *x2, l),
        }
    }
}

/// Row 0 of `rows` interchanged with row `p[l]` in lane `l`.
#[inline(always)]
fn swap_lanes(rows: &mut [[f64; 2]], p: [u8; 2]) {
    for (l, p) in p.into_iter().enumerate() {
        if p != 0 {
            let t = rows[0][l];
            rows[0][l] = rows[p as usize][l];
            rows[p as usize][l] = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::banded::Banded;
    use crate::solver::test_systems::Rng;

    /// The whole matrix in one band of `2m + 1` rows: chain A in order, the
    /// border, chain B reversed (its row `j` at `2m − j`).
    fn whole(pair: &BorderedPair) -> Banded {
        let m = pair.chain_len();
        let at = |j: usize, l: usize| {
            if j == m {
                m
            } else if l == 0 {
                j
            } else {
                2 * m - j
            }
        };
        let mut full = Banded::new(2 * m + 1, KL, KU);
        for l in 0..2 {
            for i in 0..=m {
                for j in i.saturating_sub(KL)..=(i + KU).min(m) {
                    let v = pair.get(i, j, l);
                    if v != 0.0 {
                        full.add(at(i, l), at(j, l), v);
                    }
                }
            }
        }
        full
    }

    /// A random pair; `strong`: diagonally dominant (no interchanges).
    fn random(rng: &mut Rng, m: usize, strong: bool) -> BorderedPair {
        let mut pair = BorderedPair::new(m);
        for l in 0..2 {
            for i in 0..=m {
                for j in i.saturating_sub(KL)..=(i + KU).min(m) {
                    // The border's diagonal: d split between the lanes.
                    let v = if i == j && strong { 20.0 } else { rng.next() - 0.5 };
                    let k = pair.index(i, j);
                    pair.data[k][l] = v;
                }
            }
        }
        pair
    }

    #[test]
    fn solves_as_the_one_band_matrix_does() {
        let mut rng = Rng(7);
        for (m, strong) in [(1, false), (3, true), (4, false), (12, false), (40, false), (40, true)]
        {
            let mut pair = random(&mut rng, m, strong);
            let mut full = whole(&pair);
            pair.factor().unwrap();
            full.lu_factor().unwrap();
            let rhs: Vec<f64> = (0..2 * m + 1).map(|_| rng.next() - 0.5).collect();
            let mut x = rhs.clone();
            full.solve(&mut x);
            // The border's right-hand side split between the lanes.
            let split = 0.3 * rhs[m];
            let mut y: Vec<[f64; 2]> = (0..m).map(|j| [rhs[j], rhs[2 * m - j]]).collect();
            y.push([rhs[m] - split, split]);
            pair.solve(&mut y);
            let scale = x.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            for (j, y) in y[..m].iter().enumerate() {
                for (l, i) in [(0, j), (1, 2 * m - j)] {
                    assert!(
                        (y[l] - x[i]).abs() < 1e-11 * scale,
                        "m {m}: x[{i}] {} vs {}",
                        y[l],
                        x[i]
                    );
                }
            }
            assert_eq!(y[m][0], y[m][1], "both lanes of the border");
            assert!(
                (y[m][0] - x[m]).abs() < 1e-11 * scale,
                "m {m}: border {} vs {}",
                y[m][0],
                x[m]
            );
        }
    }

    /// The windows of the forward and back passes give the same bits in the
    /// portable and the AVX2 version, with and without interchanges.
    #[test]
    fn both_versions_solve_alike() {
        let mut rng = Rng(3);
        for (m, strong) in [(4, false), (7, true), (8, false), (40, false), (100, false)] {
            let mut pair = random(&mut rng, m, strong);
            pair.factor().unwrap();
            assert_eq!(pair.pivots.iter().any(|p| *p != [0, 0]), !strong, "m {m}: interchanges");
            let rhs: Vec<[f64; 2]> = (0..=m).map(|_| [rng.next(), rng.next()]).collect();
            let mut solutions = Vec::new();
            crate::simd::with_each_version(|| {
                let mut x = rhs.clone();
                pair.solve(&mut x);
                solutions.push(x);
            });
            for x in &solutions[1..] {
                let bits =
                    |x: &[[f64; 2]]| x.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(x), bits(&solutions[0]), "m {m}");
            }
        }
    }

    /// `times` against the whole matrix's product (entries below 1: sums of
    /// seven products, rounding near 1e-16).
    #[test]
    fn multiplies_as_the_one_band_matrix_does() {
        let mut rng = Rng(5);
        for m in [1, 2, 3, 4, 7, 12] {
            let pair = random(&mut rng, m, false);
            let full = whole(&pair);
            let x: Vec<f64> = (0..2 * m + 1).map(|_| rng.next() - 0.5).collect();
            // In the lanes, with KL zeros before and KU after; the border's in both.
            let mut q = vec![[0.0; 2]; m + 1 + KL + KU];
            for j in 0..m {
                q[KL + j] = [x[j], x[2 * m - j]];
            }
            q[KL + m] = [x[m]; 2];
            let mut r = vec![[0.0; 2]; m + 1];
            pair.times(&q, &mut r);
            let row = |i: usize| (0..2 * m + 1).map(|j| full.get(i, j) * x[j]).sum::<f64>();
            for (j, r) in r[..m].iter().enumerate() {
                assert!((r[0] - row(j)).abs() < 1e-14 && (r[1] - row(2 * m - j)).abs() < 1e-14);
            }
            assert!((r[m][0] + r[m][1] - row(m)).abs() < 1e-14, "m {m}: the border's row");
        }
    }

    #[test]
    fn pivots_within_each_chain() {
        // Zero diagonals: interchanges in both lanes.
        let mut rng = Rng(3);
        let m = 9;
        let mut pair = random(&mut rng, m, false);
        // (The last chain column has no candidate below: its diagonal stays.)
        for j in 0..m - 1 {
            let k = pair.index(j, j);
            pair.data[k] = [0.0, 0.0];
        }
        let mut full = whole(&pair);
        pair.factor().unwrap();
        full.lu_factor().unwrap();
        assert!((0..2).all(|l| pair.pivots[..m].iter().filter(|p| p[l] != 0).count() >= m / 2));
        let mut x: Vec<f64> = (0..2 * m + 1).map(|i| i as f64).collect();
        let mut y: Vec<[f64; 2]> = (0..m).map(|j| [x[j], x[2 * m - j]]).collect();
        y.push([x[m], 0.0]);
        full.solve(&mut x);
        pair.solve(&mut y);
        let scale = x.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for j in 0..m {
            assert!(
                (y[j][0] - x[j]).abs() < 1e-10 * scale
                    && (y[j][1] - x[2 * m - j]).abs() < 1e-10 * scale
            );
        }
    }

    #[test]
    fn a_singular_border_is_reported() {
        let mut pair = BorderedPair::new(2);
        for l in 0..2 {
            for j in 0..2 {
                let k = pair.index(j, j);
                pair.data[k][l] = 1.0;
            }
        }
        // No border entries at all: the Schur complement is zero.
        assert_eq!(pair.factor(), Err(Singular(2)));
        let mut zero = BorderedPair::new(3);
        assert_eq!(zero.factor(), Err(Singular(0)));
    }
}
