//! The linear solves of a linearly implicit method for a first-order form of a second-order
//! system, reduced to the velocities.

use super::OdeSystem;
use crate::banded::{Banded, Singular};
use crate::bordered::{BorderedPair, KL, LD};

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
    /// `K`, `C` and the reduced matrix in one of two layouts.
    matrices: Matrices,
    alpha: f64,
    /// A row of `K` and one of `C` for [`Self::gather`].
    window: Vec<f64>,
}

/// `K`, `C` and `α² I − α C − K` (factorised), with the solve's vectors.
#[derive(Clone, Debug, PartialEq)]
enum Matrices {
    /// One band matrix of all pairs.
    Band {
        /// The pairs as runs of the state vector ([`Run`]): the solve's
        /// gathers and scatters follow them instead of the index lists.
        runs: Vec<Run>,
        /// `K` and `C`, in the layout of `s` (their fill-in rows zero).
        k: Banded,
        c: Banded,
        s: Banded,
        /// `b_q` with `kl` zeros before and `ku` after; the reduced right-hand side.
        q: Vec<f64>,
        r: Vec<f64>,
    },
    /// Pairs `0..border` and `border + 1..` coupled only through pair
    /// `border`, each chain one run of blocks ([`Run::Blocks`]), the two in the
    /// lanes of a [`BorderedPair`]: chain row `j` is pair `j` in lane 0 and
    /// pair `2·border − j` in lane 1 (both chains run towards the border),
    /// row `border` the border.
    Bordered {
        border: usize,
        /// Where the two chains' blocks `[q_a, q_{a+1}, v_a, v_{a+1}]` start
        /// in the state vector.
        blocks: [usize; 2],
        k: BorderedPair,
        c: BorderedPair,
        s: BorderedPair,
        /// `b_q` in the lanes with `KL` zeros before and `KU` after; the
        /// reduced right-hand side.
        q: Vec<[f64; 2]>,
        r: Vec<[f64; 2]>,
    },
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
        let matrices = Matrices::Band { runs, k, c, s, q, r };
        Self { pos, vel, matrices, alpha: 0.0, window }
    }

    /// [`Self::new`] for pairs `0..border` and `border + 1..` that couple
    /// only through pair `border` ([`OdeSystem::reduced_border`]): the two
    /// chains factorised and solved side by side ([`BorderedPair`]) where
    /// the band is `(3, 3)` and the chains are runs of blocks
    /// `[q_a, q_{a+1}, v_a, v_{a+1}]` of one length (the fibre model's
    /// masses); `None` otherwise.
    pub fn bordered(
        pos: Vec<usize>,
        vel: Vec<usize>,
        band: (usize, usize),
        border: usize,
    ) -> Option<Self> {
        let (m, c) = (pos.len(), border);
        if band != (3, 3) || m != 2 * c + 1 || c == 0 || c % 2 != 0 {
            return None;
        }
        let blocks = match runs(&pos, &vel)[..] {
            [Run::Blocks { first: 0, at: one, count: n1 }, Run::Single(b), Run::Blocks { first, at: two, count: n2 }]
                if b == c && first == c + 1 && 2 * n1 == c && 2 * n2 == c && one + 2 * c <= two =>
            {
                [one, two]
            }
            _ => return None,
        };
        let mut so = Self::new(pos, vel, band);
        let pair = BorderedPair::new(c);
        let (q, r) = (vec![[0.0; 2]; c + 7], vec![[0.0; 2]; c + 1]);
        so.matrices = Matrices::Bordered {
            border: c,
            blocks,
            k: pair.clone(),
            c: pair.clone(),
            s: pair,
            q,
            r,
        };
        Some(so)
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
        if 2 * pos.len() != dim || pos.iter().any(|&p| is_vel[p]) {
            return None;
        }
        let border =
            sys.reduced_border().and_then(|c| Self::bordered(pos.clone(), vel.clone(), band, c));
        Some(border.unwrap_or_else(|| Self::new(pos, vel, band)))
    }

    /// `(kl, ku)` of the reduced matrix.
    pub fn bandwidth(&self) -> (usize, usize) {
        match &self.matrices {
            Matrices::Band { s, .. } => s.bandwidth(),
            Matrices::Bordered { .. } => (3, 3),
        }
    }

    /// Whether the chains are solved side by side ([`Self::bordered`]).
    pub fn is_bordered(&self) -> bool {
        matches!(self.matrices, Matrices::Bordered { .. })
    }

    /// `K` and `C` for the system to write ([`OdeSystem::accelerations`]).
    pub fn accelerations(&mut self) -> Accelerations<'_> {
        match &mut self.matrices {
            Matrices::Band { k, c, .. } => Accelerations { to: Target::Band { k, c } },
            Matrices::Bordered { border, k, c, .. } => {
                Accelerations { to: Target::Bordered { k, c, border: *border } }
            }
        }
    }

    /// `(K_ab, C_ab)` as last written.
    #[cfg(test)]
    pub(crate) fn entries(&self, a: usize, b: usize) -> (f64, f64) {
        match &self.matrices {
            Matrices::Band { k, c, .. } => (k.get(a, b), c.get(a, b)),
            Matrices::Bordered { border, k, c, .. } => match lane_entry(*border, a, b) {
                Some((i, j, l)) => (k.get(i, j, l), c.get(i, j, l)),
                None => (0.0, 0.0),
            },
        }
    }

    /// `K` and `C` from the full Jacobian `jac` of the system (entries
    /// outside the reduced band are dropped: the system declared them zero).
    pub fn gather(&mut self, jac: &Banded) {
        let (kl, ku) = self.bandwidth();
        // Taken out for the loop and put back (no allocation).
        let (pos, vel) = (std::mem::take(&mut self.pos), std::mem::take(&mut self.vel));
        let mut window = std::mem::take(&mut self.window);
        let (wk, wc) = window.split_at_mut(kl + ku + 1);
        let mut acc = self.accelerations();
        for (a, &va) in vel.iter().enumerate() {
            for (t, (wk, wc)) in wk.iter_mut().zip(wc.iter_mut()).enumerate() {
                let b = (a + t).wrapping_sub(kl);
                let inside = b < pos.len();
                *wk = if inside { jac.get(va, pos[b]) } else { 0.0 };
                *wc = if inside { jac.get(va, vel[b]) } else { 0.0 };
            }
            acc.write_row(a, kl, wk, wc);
        }
        (self.pos, self.vel, self.window) = (pos, vel, window);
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
    to: Target<'a>,
}

/// The layout [`Accelerations`] writes into.
enum Target<'a> {
    Band { k: &'a mut Banded, c: &'a mut Banded },
    Bordered { k: &'a mut BorderedPair, c: &'a mut BorderedPair, border: usize },
}

impl Accelerations<'_> {
    /// Writes row `a` of `K` and `C`: `k[t]`, `c[t]` are the entries of
    /// column `a − below + t`. The window covers the row's band (columns
    /// outside the matrix, which must be zero, are dropped, as are window
    /// entries beyond the band, which must be zero too). Every row is written
    /// once and whole: nothing clears the band first.
    #[inline(always)]
    pub fn write_row(&mut self, a: usize, below: usize, k: &[f64], c: &[f64]) {
        assert_eq!(k.len(), c.len(), "windows of K and C");
        match &mut self.to {
            Target::Band { k: kb, c: cb } => write_band_row(kb, cb, a, below, k, c),
            Target::Bordered { k: kp, c: cp, border } => {
                write_bordered_row(kp, cp, *border, a, below, k, c)
            }
        }
    }

    /// Writes rows `a` and `b` of `K` and `C` at once: lane 0 of `k[t]`,
    /// `c[t]` is row `a`'s entry of column `a − 3 + t` (the window of
    /// [`Self::write_row`], `below = 3`), lane 1 row `b`'s of column
    /// `b + 3 − t` (its window reversed). Two rows mirrored around the
    /// border (`a + b = 2·border`) are one chain row in the two lanes of a
    /// [`BorderedPair`]: away from the chains' ends (`3 <= a <= border − 3`)
    /// written there as one window of lane pairs, else row by row.
    #[inline(always)]
    pub fn write_row_pair(&mut self, a: usize, b: usize, k: &[[f64; 2]; 7], c: &[[f64; 2]; 7]) {
        if let Target::Bordered { k: kp, c: cp, border } = &mut self.to {
            let mid = *border;
            if a + b == 2 * mid && a >= 3 && a + 3 <= mid {
                const SPAN: usize = 6 * (LD - 1) + 1;
                let start = kp.index(a, a - 3);
                let ks: &mut [[f64; 2]; SPAN] =
                    (&mut kp.data[start..start + SPAN]).try_into().unwrap();
                let cs: &mut [[f64; 2]; SPAN] =
                    (&mut cp.data[start..start + SPAN]).try_into().unwrap();
                for t in 0..7 {
                    (ks[t * (LD - 1)], cs[t * (LD - 1)]) = (k[t], c[t]);
                }
                return;
            }
        }
        let lane = |w: &[[f64; 2]; 7], l: usize| -> [f64; 7] {
            std::array::from_fn(|t| if l == 0 { w[t][0] } else { w[6 - t][1] })
        };
        self.write_row(a, 3, &lane(k, 0), &lane(c, 0));
        self.write_row(b, 3, &lane(k, 1), &lane(c, 1));
    }
}

/// [`Accelerations::write_row`] into one band matrix.
#[inline(always)]
fn write_band_row(kb: &mut Banded, cb: &mut Banded, a: usize, below: usize, k: &[f64], c: &[f64]) {
    let ((kl, ku), m) = (kb.bandwidth(), kb.dim());
    let (first, last) = (a.saturating_sub(kl), (a + ku).min(m - 1));
    assert!(a < m && a <= first + below && last + below < a + k.len(), "row {a} of {m}");
    // Row a's entries lie a column apart: ld − 1 apart in the storage.
    let (start, stride, columns) = (kb.index(a, first), 2 * kl + ku, last - first + 1);
    let from = first + below - a;
    let (k, c) = (&k[from..from + columns], &c[from..from + columns]);
    let end = start + (columns - 1) * stride + 1;
    let (ks, cs) = (&mut kb.data[start..end], &mut cb.data[start..end]);
    for t in 0..columns {
        (ks[t * stride], cs[t * stride]) = (k[t], c[t]);
    }
}

/// Where pair `a`'s row and pair `b`'s column meet in a [`BorderedPair`]
/// with border `border`: `(row, column, lane)`, `None` where the chains do
/// not couple (no storage).
#[cfg(test)]
fn lane_entry(border: usize, a: usize, b: usize) -> Option<(usize, usize, usize)> {
    let c = border;
    // Lane 0 holds pairs 0..=c in order, lane 1 pairs 2c..=c reversed; the
    // border's diagonal is lane 0's.
    if a <= c && b <= c {
        Some((a, b, 0))
    } else if a >= c && b >= c {
        Some((2 * c - a, 2 * c - b, 1))
    } else {
        None
    }
}

/// [`Accelerations::write_row`] into the lanes of a [`BorderedPair`]: a
/// chain's row into its lane; the border's row split, its columns of chain A
/// and its diagonal into lane 0, those of chain B into lane 1 (whose
/// diagonal is zero: the lanes' rows sum to the border's).
#[inline(always)]
fn write_bordered_row(
    kp: &mut BorderedPair,
    cp: &mut BorderedPair,
    border: usize,
    a: usize,
    below: usize,
    k: &[f64],
    c: &[f64],
) {
    let (m, mid) = (2 * border + 1, border);
    let (first, last) = (a.saturating_sub(3), (a + 3).min(m - 1));
    assert!(a < m && a <= first + below && last + below < a + k.len(), "row {a} of {m}");
    // A chain's row into its lane, its entries LD − 1 apart in the storage
    // (lane 1 reversed: the window's columns run backwards there); the
    // border's into both.
    let stride = LD - 1;
    if a <= mid {
        let (start, from) = (kp.index(a, first), first + below - a);
        for t in 0..=last.min(mid) - first {
            let at = start + t * stride;
            (kp.data[at][0], cp.data[at][0]) = (k[from + t], c[from + t]);
        }
    }
    if a >= mid {
        let lo = first.max(mid);
        let (start, from) = (kp.index(2 * mid - a, 2 * mid - last), last + below - a);
        for t in 0..=last - lo {
            let at = start + t * stride;
            (kp.data[at][1], cp.data[at][1]) = (k[from - t], c[from - t]);
        }
    }
    if a == mid {
        let at = kp.index(mid, mid);
        (kp.data[at][1], cp.data[at][1]) = (0.0, 0.0);
    }
}

crate::simd::multiversion! {
/// [`SecondOrder::factor`] in the versions of [`crate::simd`].
fn reduced_factor(so: &mut SecondOrder, alpha: f64) -> Result<(), Singular> {
    so.alpha = alpha;
    let a2 = alpha * alpha;
    // K, C and the matrix share one layout: entry by entry, the fill-in rows
    // of the LU zero in K and C and so in it.
    match &mut so.matrices {
        Matrices::Band { k, c, s, .. } => {
            for ((s, k), c) in s.data.iter_mut().zip(&k.data).zip(&c.data) {
                *s = -alpha * c - k;
            }
            for a in 0..s.dim() {
                let i = s.index(a, a);
                s.data[i] += a2;
            }
            s.lu_factor()
        }
        Matrices::Bordered { border, k, c, s, .. } => {
            for ((s, k), c) in s.data.iter_mut().zip(&k.data).zip(&c.data) {
                *s = [-alpha * c[0] - k[0], -alpha * c[1] - k[1]];
            }
            for j in 0..*border {
                let i = s.index(j, j);
                s.data[i] = [s.data[i][0] + a2, s.data[i][1] + a2];
            }
            // The border's α² once, in lane 0 (the lanes' rows sum to it).
            let i = s.index(*border, *border);
            s.data[i][0] += a2;
            s.factor()
        }
    }
}
}

crate::simd::multiversion! {
/// [`SecondOrder::solve`] in the versions of [`crate::simd`].
fn reduced_solve(so: &mut SecondOrder, b: &mut [f64]) {
    let SecondOrder { pos, vel, alpha, matrices, .. } = so;
    let (pos, vel, alpha) = (&pos[..], &vel[..], *alpha);
    match matrices {
        Matrices::Band { runs, k, s, q, r, .. } => band_solve(runs, k, s, q, r, pos, vel, alpha, b),
        Matrices::Bordered { border, blocks, k, s, q, r, .. } => {
            let c = *border;
            bordered_solve(c, *blocks, k, s, q, r, (pos[c], vel[c]), alpha, b)
        }
    }
}
}

/// [`reduced_solve`] with [`Matrices::Band`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn band_solve(
    runs: &[Run],
    k: &Banded,
    s: &Banded,
    q: &mut [f64],
    r: &mut [f64],
    pos: &[usize],
    vel: &[usize],
    alpha: f64,
    b: &mut [f64],
) {
    let m = pos.len();
    let kl = k.bandwidth().0;
    for run in runs {
        match *run {
            Run::Blocks { first, at, count } => {
                let q = q[kl + first..kl + first + 2 * count].chunks_exact_mut(2);
                for (q, b) in q.zip(b[at..at + 4 * count].chunks_exact(4)) {
                    (q[0], q[1]) = (b[0], b[1]);
                }
            }
            Run::Single(a) => q[kl + a] = b[pos[a]],
        }
    }
    // K b_q row by row (independent sums), entries from K's band storage.
    let r = &mut r[..m];
    r.iter_mut().enumerate().for_each(|(a, r)| *r = row_times(k, q, a));
    for run in runs {
        match *run {
            Run::Blocks { first, at, count } => {
                let r = r[first..first + 2 * count].chunks_exact_mut(2);
                for (r, b) in r.zip(b[at..at + 4 * count].chunks_exact(4)) {
                    (r[0], r[1]) = (alpha.mul_add(b[2], r[0]), alpha.mul_add(b[3], r[1]));
                }
            }
            Run::Single(a) => r[a] = alpha.mul_add(b[vel[a]], r[a]),
        }
    }
    s.solve(r);
    let inv = 1.0 / alpha;
    for run in runs {
        match *run {
            Run::Blocks { first, at, count } => {
                let dv = r[first..first + 2 * count].chunks_exact(2);
                for (dv, b) in dv.zip(b[at..at + 4 * count].chunks_exact_mut(4)) {
                    (b[0], b[1]) = ((b[0] + dv[0]) * inv, (b[1] + dv[1]) * inv);
                    (b[2], b[3]) = (dv[0], dv[1]);
                }
            }
            Run::Single(a) => {
                let (p, v, dv) = (pos[a], vel[a], r[a]);
                b[p] = (b[p] + dv) * inv;
                b[v] = dv;
            }
        }
    }
}

/// [`reduced_solve`] with [`Matrices::Bordered`]: the gathers, `K b_q` and
/// the scatters in the lanes of the two chains (chain row `2i` and `2i + 1`
/// are `x`, `y` of lane 0's block `i` and `y`, `x` of lane 1's block `c/2 −
/// 1 − i`, the chain reversed), the border's row the sum of its two lanes.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn bordered_solve(
    border: usize,
    blocks: [usize; 2],
    k: &BorderedPair,
    s: &BorderedPair,
    q: &mut [[f64; 2]],
    r: &mut [[f64; 2]],
    (p, v): (usize, usize),
    alpha: f64,
    b: &mut [f64],
) {
    let c = border;
    let (one, two) = (&b[blocks[0]..blocks[0] + 2 * c], &b[blocks[1]..blocks[1] + 2 * c]);
    let chains = || one.chunks_exact(4).zip(two.chunks_exact(4).rev());
    for (q, (a, b)) in q[KL..KL + c].chunks_exact_mut(2).zip(chains()) {
        (q[0], q[1]) = ([a[0], b[1]], [a[1], b[0]]);
    }
    q[KL + c] = [b[p]; 2];
    let r = &mut r[..=c];
    k.times(q, r);
    for (r, (a, b)) in r[..c].chunks_exact_mut(2).zip(chains()) {
        r[0] = [alpha.mul_add(a[2], r[0][0]), alpha.mul_add(b[3], r[0][1])];
        r[1] = [alpha.mul_add(a[3], r[1][0]), alpha.mul_add(b[2], r[1][1])];
    }
    r[c] = [alpha.mul_add(b[v], r[c][0] + r[c][1]), 0.0];
    s.solve(r);
    let inv = 1.0 / alpha;
    let dv_border = r[c][0];
    let (lo, hi) = b.split_at_mut(blocks[1]);
    let (one, two) = (&mut lo[blocks[0]..blocks[0] + 2 * c], &mut hi[..2 * c]);
    for (dv, (a, b)) in
        r[..c].chunks_exact(2).zip(one.chunks_exact_mut(4).zip(two.chunks_exact_mut(4).rev()))
    {
        (a[0], a[1]) = ((a[0] + dv[0][0]) * inv, (a[1] + dv[1][0]) * inv);
        (a[2], a[3]) = (dv[0][0], dv[1][0]);
        (b[1], b[0]) = ((b[1] + dv[0][1]) * inv, (b[0] + dv[1][1]) * inv);
        (b[3], b[2]) = (dv[0][1], dv[1][1]);
    }
    b[p] = (b[p] + dv_border) * inv;
    b[v] = dv_border;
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

    /// `so`'s solves of `(αI − J) x = b` (after [`SecondOrder::gather`] of
    /// `jac`) against the band LU of the whole matrix, for random `b`: equal
    /// to 1e-9 of the largest component (the two eliminations' rounding).
    fn solves_as_the_full_matrix(
        so: &mut SecondOrder,
        jac: &Banded,
        alphas: &[f64],
        rng: &mut Rng,
        case: &str,
    ) {
        let (n, (kl, ku)) = (jac.dim(), jac.bandwidth());
        for &alpha in alphas {
            let mut full = Banded::new(n, kl, ku);
            full.assign_shifted(jac, -1.0, alpha);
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
                    "{case}, α {alpha}: x[{i}] {} vs {}",
                    x[i],
                    y[i]
                );
            }
        }
    }

    /// The model's layout with `masses` masses a side: blocks `[x, y, ẋ, ẏ]`,
    /// `[φ, ω]` in the middle; the pairs `(q, v)` in order.
    fn model_pairs(masses: usize) -> Vec<(usize, usize)> {
        let mut pairs = Vec::new();
        for m in 0..masses {
            pairs.extend([(4 * m, 4 * m + 2), (4 * m + 1, 4 * m + 3)]);
        }
        let pend = 4 * masses;
        pairs.push((pend, pend + 1));
        for m in 0..masses {
            let at = pend + 2 + 4 * m;
            pairs.extend([(at, at + 2), (at + 1, at + 3)]);
        }
        pairs
    }

    #[test]
    fn bordered_chains_solve_as_the_full_matrix() {
        let mut rng = Rng(11);
        for masses in [2, 3, 10] {
            let pairs = model_pairs(masses);
            let (m, c) = (pairs.len(), 2 * masses);
            let n = 2 * m;
            // Random K and C within the (3, 3) band of the pairs, none
            // across the border; the full Jacobian in a band that holds them.
            let mut jac = Banded::new(n, 9, 9);
            for (a, &(qa, va)) in pairs.iter().enumerate() {
                jac.set(qa, va, 1.0);
                for (b, &(qb, vb)) in pairs.iter().enumerate() {
                    let across = (a < c && b > c) || (a > c && b < c);
                    if a.abs_diff(b) <= 3 && !across {
                        jac.set(va, qb, 1e3 * (rng.next() - 0.5));
                        jac.set(va, vb, 1e3 * (rng.next() - 0.5));
                    }
                }
            }
            let (pos, vel): (Vec<_>, Vec<_>) = pairs.iter().copied().unzip();
            let mut so = SecondOrder::bordered(pos, vel, (3, 3), c).expect("the model's layout");
            assert!(so.is_bordered());
            so.gather(&jac);
            let case = format!("{masses} masses");
            solves_as_the_full_matrix(&mut so, &jac, &[1e-2, 1.0, 30.0, 4e4], &mut rng, &case);
        }
        // Not of the form: chains of unequal length, another band.
        let (pos, vel): (Vec<_>, Vec<_>) = model_pairs(3).into_iter().unzip();
        assert!(SecondOrder::bordered(pos.clone(), vel.clone(), (3, 3), 5).is_none());
        assert!(SecondOrder::bordered(pos.clone(), vel.clone(), (3, 3), 4).is_none());
        assert!(SecondOrder::bordered(pos, vel, (4, 4), 6).is_none());
    }

    #[test]
    fn second_order_reduction_matches_the_full_solve() {
        let mut rng = Rng(42);
        // The model's layout: blocks [x, y, ẋ, ẏ], a [φ, ω] pair in the middle.
        let chain = model_pairs(5);
        let interleaved: Vec<_> = (0..15).map(|a| (2 * a, 2 * a + 1)).collect();
        for (pairs, kl, ku) in [(chain, 7, 5), (interleaved, 3, 3)] {
            let jac = second_order_jacobian(&mut rng, &pairs, kl, ku);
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
            solves_as_the_full_matrix(
                &mut so,
                &jac,
                &[1e-2, 1.0, 4e4],
                &mut rng,
                &format!("band {kl}, {ku}"),
            );
        }
    }
}
