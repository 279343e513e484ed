//! The linear solves of a linearly implicit method for a first-order form of a second-order
//! system, reduced to the velocities.

use super::OdeSystem;
use crate::banded::{Banded, Singular};

/// Solves `(αI − J) x = b` when the system is a first-order form of a
/// second-order one: states pair up as positions `q_a` and velocities `v_a`
/// with `dq_a/dt = v_a`, so `J = [[0, I], [K, C]]` in `(q, v)` order, with
/// the accelerations' Jacobians `K = ∂v̇/∂q` and `C = ∂v̇/∂v`. The positions
/// are eliminated (Schur complement of the block `αI`):
///
/// ```text
/// α dq − dv = b_q,  −K dq + (αI − C) dv = b_v
/// ⇒ (α² I − α C − K) dv = α b_v + K b_q,  dq = (b_q + dv)/α
/// ```
///
/// The reduced matrix has half the dimension and, for chains, less than half
/// the band; its LU and solves cost a fraction of the full ones. `K` and `C`
/// come from the system ([`OdeSystem::accelerations`]) or, failing that, from
/// its full Jacobian ([`Self::gather`]). Pairs are numbered in the order of
/// their positions among the states.
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrder {
    pos: Vec<usize>,
    vel: Vec<usize>,
    /// The pairs as runs of the state vector ([`Run`]): the solve's gathers
    /// and scatters follow them instead of the index lists.
    runs: Vec<Run>,
    /// `K` and `C`, in the layout of `s` (their fill-in rows zero).
    k: Banded,
    c: Banded,
    /// `α² I − α C − K`, factorised.
    s: Banded,
    alpha: f64,
    /// `b_q` with `kl` zeros before and `ku` after; the reduced right-hand side.
    q: Vec<f64>,
    r: Vec<f64>,
    /// A row of `K` and one of `C` for [`Self::gather`].
    window: Vec<f64>,
}

impl SecondOrder {
    /// The solver for positions `pos[a]` with velocities `vel[a]` (together
    /// all states) whose accelerations depend on the pairs within the band
    /// `(kl, ku)` (numbered by `a`). Allocates here only.
    pub fn new(pos: Vec<usize>, vel: Vec<usize>, (kl, ku): (usize, usize)) -> Self {
        let m = pos.len();
        assert_eq!(vel.len(), m, "every state is a position or its velocity");
        let s = Banded::new(m, kl, ku);
        let (kl, ku) = s.bandwidth();
        let (k, c, q, r) = (s.clone(), s.clone(), vec![0.0; m + kl + ku], vec![0.0; m]);
        let window = vec![0.0; 2 * (kl + ku + 1)];
        let runs = runs(&pos, &vel);
        Self { pos, vel, runs, k, c, s, alpha: 0.0, q, r, window }
    }

    /// The reduction for `sys` when every state is a position or the
    /// velocity of exactly one ([`OdeSystem::velocity_of`]) and the
    /// accelerations' band is known ([`OdeSystem::reduced_bandwidth`]);
    /// `None` otherwise.
    pub fn for_system<S: OdeSystem>(sys: &S, dim: usize) -> Option<Self> {
        let band = sys.reduced_bandwidth()?;
        let (mut pos, mut vel, mut is_vel) = (Vec::new(), Vec::new(), vec![false; dim]);
        for i in 0..dim {
            if let Some(v) = sys.velocity_of(i) {
                if v >= dim || v == i || is_vel[v] {
                    return None;
                }
                is_vel[v] = true;
                pos.push(i);
                vel.push(v);
            }
        }
        (2 * pos.len() == dim && pos.iter().all(|&p| !is_vel[p])).then(|| Self::new(pos, vel, band))
    }

    /// `(kl, ku)` of the reduced matrix.
    pub fn bandwidth(&self) -> (usize, usize) {
        self.s.bandwidth()
    }

    /// `K` and `C` for the system to write ([`OdeSystem::accelerations`]).
    pub fn accelerations(&mut self) -> Accelerations<'_> {
        Accelerations { k: &mut self.k, c: &mut self.c }
    }

    /// `(K_ab, C_ab)` as last written.
    #[cfg(test)]
    pub(crate) fn entries(&self, a: usize, b: usize) -> (f64, f64) {
        (self.k.get(a, b), self.c.get(a, b))
    }

    /// `K` and `C` from the full Jacobian `jac` of the system (entries
    /// outside the reduced band are dropped: the system declared them zero).
    pub fn gather(&mut self, jac: &Banded) {
        let (kl, ku) = self.s.bandwidth();
        let Self { pos, vel, k, c, window, .. } = self;
        let (wk, wc) = window.split_at_mut(kl + ku + 1);
        let mut acc = Accelerations { k, c };
        for (a, &va) in vel.iter().enumerate() {
            for (t, (wk, wc)) in wk.iter_mut().zip(wc.iter_mut()).enumerate() {
                let b = (a + t).wrapping_sub(kl);
                let inside = b < pos.len();
                *wk = if inside { jac.get(va, pos[b]) } else { 0.0 };
                *wc = if inside { jac.get(va, vel[b]) } else { 0.0 };
            }
            acc.write_row(a, kl, wk, wc);
        }
    }

    /// Forms and factorises `α² I − α C − K` (`α > 0`), the reduced matrix of
    /// `αI − J`.
    pub fn factor(&mut self, alpha: f64) -> Result<(), Singular> {
        reduced_factor(self, alpha)
    }

    /// Solves `(αI − J) x = b` in place with the factors of [`Self::factor`].
    pub fn solve(&mut self, b: &mut [f64]) {
        reduced_solve(self, b)
    }
}

/// Consecutive pairs whose states lie together in the state vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Run {
    /// Pairs `first ..` in `count` blocks `[q_a, q_{a+1}, v_a, v_{a+1}]` of
    /// the states from `at` on (the model's masses, `[x, y, ẋ, ẏ]`).
    Blocks { first: usize, at: usize, count: usize },
    /// Pair `a` alone, through the index lists.
    Single(usize),
}

/// The pairs of `pos`, `vel` as [`Run`]s, in order.
fn runs(pos: &[usize], vel: &[usize]) -> Vec<Run> {
    let is_block = |a: usize| {
        a + 1 < pos.len()
            && pos[a + 1] == pos[a] + 1
            && vel[a] == pos[a] + 2
            && vel[a + 1] == pos[a] + 3
    };
    let mut out = Vec::new();
    let mut a = 0;
    while a < pos.len() {
        if !is_block(a) {
            out.push(Run::Single(a));
            a += 1;
            continue;
        }
        let (first, at) = (a, pos[a]);
        while is_block(a) && pos[a] == at + 2 * (a - first) {
            a += 2;
        }
        out.push(Run::Blocks { first, at, count: (a - first) / 2 });
    }
    out
}

/// The accelerations' Jacobians `K = ∂v̇/∂q` and `C = ∂v̇/∂v` of a
/// [`SecondOrder`] system, written row by row: row `a` is the acceleration
/// of pair `a`, column `b` the position (for `K`) or velocity (for `C`) of
/// pair `b`.
pub struct Accelerations<'a> {
    k: &'a mut Banded,
    c: &'a mut Banded,
}

impl Accelerations<'_> {
    /// Writes row `a` of `K` and `C`: `k[t]`, `c[t]` are the entries of
    /// column `a − below + t`. The window covers the row's band (columns
    /// outside the matrix, which must be zero, are dropped, as are window
    /// entries beyond the band, which must be zero too). Every row is written
    /// once and whole: nothing clears the band first.
    #[inline(always)]
    pub fn write_row(&mut self, a: usize, below: usize, k: &[f64], c: &[f64]) {
        let ((kl, ku), m) = (self.k.bandwidth(), self.k.dim());
        let (first, last) = (a.saturating_sub(kl), (a + ku).min(m - 1));
        assert!(a < m && a <= first + below && last + below < a + k.len(), "row {a} of {m}");
        assert_eq!(k.len(), c.len(), "windows of K and C");
        // Row a's entries lie a column apart: ld − 1 apart in the storage.
        let (start, stride, columns) = (self.k.index(a, first), 2 * kl + ku, last - first + 1);
        let from = first + below - a;
        let (k, c) = (&k[from..from + columns], &c[from..from + columns]);
        let end = start + (columns - 1) * stride + 1;
        let (ks, cs) = (&mut self.k.data[start..end], &mut self.c.data[start..end]);
        for t in 0..columns {
            (ks[t * stride], cs[t * stride]) = (k[t], c[t]);
        }
    }
}

crate::simd::multiversion! {
/// [`SecondOrder::factor`] in the versions of [`crate::simd`].
fn reduced_factor(so: &mut SecondOrder, alpha: f64) -> Result<(), Singular> {
    so.alpha = alpha;
    let m = so.pos.len();
    let a2 = alpha * alpha;
    // K, C and the matrix share one layout: entry by entry, the fill-in rows
    // of the LU zero in K and C and so in it.
    for ((s, k), c) in so.s.data.iter_mut().zip(&so.k.data).zip(&so.c.data) {
        *s = -alpha * c - k;
    }
    for a in 0..m {
        let i = so.s.index(a, a);
        so.s.data[i] += a2;
    }
    so.s.lu_factor()
}
}

crate::simd::multiversion! {
/// [`SecondOrder::solve`] in the versions of [`crate::simd`].
fn reduced_solve(so: &mut SecondOrder, b: &mut [f64]) {
    let (m, alpha) = (so.pos.len(), so.alpha);
    let (kl, ku) = so.k.bandwidth();
    for run in &so.runs {
        match *run {
            Run::Blocks { first, at, count } => {
                let q = so.q[kl + first..kl + first + 2 * count].chunks_exact_mut(2);
                for (q, b) in q.zip(b[at..at + 4 * count].chunks_exact(4)) {
                    (q[0], q[1]) = (b[0], b[1]);
                }
            }
            Run::Single(a) => so.q[kl + a] = b[so.pos[a]],
        }
    }
    // K b_q row by row (independent sums), entries from K's band storage.
    let r = &mut so.r[..m];
    match (kl, ku) {
        (3, 3) => rows_times::<3, 3, 7, 10, 55>(&so.k, &so.q, r),
        _ => r.iter_mut().enumerate().for_each(|(a, r)| *r = row_times(&so.k, &so.q, a)),
    }
    for run in &so.runs {
        match *run {
            Run::Blocks { first, at, count } => {
                let r = r[first..first + 2 * count].chunks_exact_mut(2);
                for (r, b) in r.zip(b[at..at + 4 * count].chunks_exact(4)) {
                    (r[0], r[1]) = (alpha.mul_add(b[2], r[0]), alpha.mul_add(b[3], r[1]));
                }
            }
            Run::Single(a) => r[a] = alpha.mul_add(b[so.vel[a]], r[a]),
        }
    }
    so.s.solve(r);
    let inv = 1.0 / alpha;
    for run in &so.runs {
        match *run {
            Run::Blocks { first, at, count } => {
                let dv = r[first..first + 2 * count].chunks_exact(2);
                for (dv, b) in dv.zip(b[at..at + 4 * count].chunks_exact_mut(4)) {
                    (b[0], b[1]) = ((b[0] + dv[0]) * inv, (b[1] + dv[1]) * inv);
                    (b[2], b[3]) = (dv[0], dv[1]);
                }
            }
            Run::Single(a) => {
                let (p, v, dv) = (so.pos[a], so.vel[a], r[a]);
                b[p] = (b[p] + dv) * inv;
                b[v] = dv;
            }
        }
    }
}
}

/// Row `a` of `K q`, `q` with `kl` zeros before: any band, any row. Row
/// `a`'s entries lie `ld − 1` apart in the storage.
#[inline(always)]
fn row_times(k: &Banded, q: &[f64], a: usize) -> f64 {
    let ((kl, ku), m) = (k.bandwidth(), k.dim());
    let (first, last) = (a.saturating_sub(kl), (a + ku).min(m - 1));
    let (start, stride) = (k.index(a, first), 2 * kl + ku);
    let q = &q[first + kl..=last + kl];
    (0..q.len()).fold(0.0, |sum, t| k.data[start + t * stride].mul_add(q[t], sum))
}

/// `r = K q` for `K` of band `(KL, KU)` (width `W`, leading dimension `LD`)
/// and `q` with `KL` zeros before and `KU` after. Row `a`'s entries lie
/// `LD − 1` apart in the storage from `a·LD + KL + KU − KL·(LD − 1)`, `SPAN`
/// entries in all: the rows clear of the matrix's corners read them as one
/// fixed window, no bounds checks per entry.
#[inline(always)]
fn rows_times<
    const KL: usize,
    const KU: usize,
    const W: usize,
    const LD: usize,
    const SPAN: usize,
>(
    k: &Banded,
    q: &[f64],
    r: &mut [f64],
) {
    debug_assert!(W == KL + KU + 1 && LD == 2 * KL + KU + 1 && SPAN == (W - 1) * (LD - 1) + 1);
    let m = r.len();
    let edge = |a| row_times(k, q, a);
    if m < W {
        r.iter_mut().enumerate().for_each(|(a, r)| *r = edge(a));
        return;
    }
    for a in (0..KL).chain(m - KU..m) {
        r[a] = edge(a);
    }
    for a in KL..m - KU {
        let start = a * LD + KL + KU - KL * (LD - 1);
        let row: &[f64; SPAN] = k.data[start..start + SPAN].try_into().unwrap();
        let q: &[f64; W] = q[a..a + W].try_into().unwrap();
        let mut sum = 0.0;
        for t in 0..W {
            sum = row[t * (LD - 1)].mul_add(q[t], sum);
        }
        r[a] = sum;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::test_systems::Rng;

    /// A random Jacobian of a second-order system: position rows select
    /// their velocity, velocity rows are random within the band.
    fn second_order_jacobian(
        rng: &mut Rng,
        pairs: &[(usize, usize)],
        kl: usize,
        ku: usize,
    ) -> Banded {
        let n = 2 * pairs.len();
        let mut j = Banded::new(n, kl, ku);
        for &(q, v) in pairs {
            j.set(q, v, 1.0);
            for c in v.saturating_sub(kl)..=(v + ku).min(n - 1) {
                j.set(v, c, 1e3 * rng.next());
            }
        }
        j
    }

    #[test]
    fn the_model_layout_is_two_runs_of_blocks_around_the_pendulum() {
        // Masses [x, y, ẋ, ẏ] × 3, [φ, ω], masses × 2; then pairs interleaved.
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        for m in 0..3 {
            pairs.extend([(4 * m, 4 * m + 2), (4 * m + 1, 4 * m + 3)]);
        }
        pairs.push((12, 13));
        for m in 0..2 {
            pairs.extend([(14 + 4 * m, 16 + 4 * m), (15 + 4 * m, 17 + 4 * m)]);
        }
        let (pos, vel): (Vec<_>, Vec<_>) = pairs.into_iter().unzip();
        let want = [
            Run::Blocks { first: 0, at: 0, count: 3 },
            Run::Single(6),
            Run::Blocks { first: 7, at: 14, count: 2 },
        ];
        assert_eq!(runs(&pos, &vel), want);
        assert_eq!(runs(&[0, 2, 4], &[1, 3, 5]), [Run::Single(0), Run::Single(1), Run::Single(2)]);
        // Blocks that do not follow each other in the states are runs of their own.
        assert_eq!(
            runs(&[0, 1, 8, 9], &[2, 3, 10, 11]),
            [Run::Blocks { first: 0, at: 0, count: 1 }, Run::Blocks { first: 2, at: 8, count: 1 }]
        );
    }

    #[test]
    fn second_order_reduction_matches_the_full_solve() {
        let mut rng = Rng(42);
        // The model's layout: blocks [x, y, ẋ, ẏ], a [φ, ω] pair in the middle.
        let mut chain = Vec::new();
        for m in 0..5 {
            chain.extend([(4 * m, 4 * m + 2), (4 * m + 1, 4 * m + 3)]);
        }
        chain.push((20, 21));
        for m in 0..5 {
            chain.extend([(22 + 4 * m, 24 + 4 * m), (23 + 4 * m, 25 + 4 * m)]);
        }
        let interleaved: Vec<_> = (0..15).map(|a| (2 * a, 2 * a + 1)).collect();
        for (pairs, kl, ku) in [(chain, 7, 5), (interleaved, 3, 3)] {
            let jac = second_order_jacobian(&mut rng, &pairs, kl, ku);
            let n = jac.dim();
            // The pairs' band the full band implies.
            let (mut rl, mut ru) = (0, 0);
            for (a, &(_, va)) in pairs.iter().enumerate() {
                for (b, &(qb, vb)) in pairs.iter().enumerate() {
                    if jac.in_band(va, qb) || jac.in_band(va, vb) {
                        (rl, ru) = (rl.max(a.saturating_sub(b)), ru.max(b.saturating_sub(a)));
                    }
                }
            }
            let (pos, vel) = pairs.iter().copied().unzip();
            let mut so = SecondOrder::new(pos, vel, (rl, ru));
            so.gather(&jac);
            for alpha in [1e-2, 1.0, 4e4] {
                let mut full = Banded::new(n, kl, ku);
                full.assign_shifted(&jac, -1.0, alpha);
                full.lu_factor().unwrap();
                so.factor(alpha).unwrap();
                let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();
                let (mut x, mut y) = (b.clone(), b.clone());
                full.solve(&mut x);
                so.solve(&mut y);
                let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for i in 0..n {
                    assert!(
                        (x[i] - y[i]).abs() < 1e-9 * scale,
                        "α {alpha}: x[{i}] {} vs {}",
                        x[i],
                        y[i]
                    );
                }
            }
        }
    }
}
