//! The analytic Jacobians of the accelerations, `K = ∂v̇/∂q` and
//! `C = ∂v̇/∂v`, and the time derivative `∂f/∂t` of [`Model::derivatives`],
//! for the stiff solver (the full `∂f/∂y = [[0, I], [K, C]]`: the rows
//! `q̇ = v` are the identity, [`Model::velocity_of`]).
//!
//! Derivation (notation of [`super::model`]). Segment `j` joins node
//! `p = j` to node `q = j + 1`; with `r = q − p`, `l = |r|`, `u = r/l`,
//! `w = q̇ − ṗ` and `l̇ = u·w`, eq. 2 gives on the taut branch
//! `T = k (l − l0) + b l̇`, and the segment pulls `p` with `F = T u` and `q`
//! with `−F`. From `∂l/∂r = uᵀ`, `∂u/∂r = P/l` with `P = I − u uᵀ`, and
//! `∂l̇/∂r = (P w)ᵀ/l`, `∂l̇/∂w = uᵀ`:
//!
//! ```text
//! G_r = ∂F/∂r = k u uᵀ + (b/l) u (P w)ᵀ + (T/l) P        (dT/dl u uᵀ + (T/l)(I − u uᵀ), plus damping)
//! G_w = ∂F/∂w = b u uᵀ
//! ∂F/∂q = G_r,  ∂F/∂p = −G_r,  ∂F/∂q̇ = G_w,  ∂F/∂ṗ = −G_w
//! ```
//!
//! The branches are those [`Model::derivatives`] holds fixed (`taut`, indexed
//! as [`Model::switches`]): on the slack branch, and where `clamp` cuts a
//! negative taut force to zero, `F = 0` and both blocks vanish.
//!
//! Rows: a mass `j` gets `(F_j − F_{j−1})/m_p`; the pendulum gets
//! `I_A φ̈ = M(D, F_0^(1)) + M(D, F_0^(2)) + m g (l/2) sin φ` with the linear
//! moment `M(a, F) = a_y F_x − a_x F_y` of [`super::pendulum`]. Node 0 is
//! `D = d (sin φ, cos φ)`, `Ḋ = d ω (cos φ, −sin φ)`, so with
//! `D' = ∂D/∂φ = d (cos φ, −sin φ)`: `∂Ḋ/∂φ = −ω D`, `∂Ḋ/∂ω = D'` and
//!
//! ```text
//! ∂F_0/∂φ = −G_r D' + ω G_w D,   ∂F_0/∂ω = −G_w D'
//! ∂(I_A φ̈)/∂φ = Σ_fibres [M(D', F_0) + M(D, ∂F_0/∂φ)] + m g (l/2) cos φ
//! ```
//!
//! and `∂(I_A φ̈)/∂y_c = M(D, ∂F_0/∂y_c)` for the other columns.
//!
//! Band: states run along the chains (fibre 1 masses n..1, `[φ, ω]`, fibre 2
//! masses 1..n, each `[x, y, ẋ, ẏ]`), and so do the pairs of `K` and `C`
//! (positions in state order, [`Layout::pair_of`](super::model::Layout::pair_of)):
//! a mass's `x`, `y` couple to its neighbours' (`x` of one to `y` of the
//! next: three pairs away), the pendulum's φ to the first masses (two away):
//! `(3, 3)` for `n >= 2`, `(2, 2)` for `n = 1`, `(0, 0)` for `n = 0`
//! ([`Model::reduced_bandwidth`]). The full `∂f/∂y` would have
//! `(kl, ku) = (7, 5)` for `n >= 2` ([`Model::jacobian_bandwidth`]).
//!
//! Time: only the anchor segments depend on `t` explicitly, through the anchor
//! `q(t)`: `∂F_n/∂t = G_r q̇ + G_w q̈`, with the anchor acceleration `q̈` from
//! a central difference of the anchor velocities of [`Excitation::anchors`].

use super::chain::sin_cos;
use super::excitation::Excitation;
use super::fibre::{Element, FibreLaw, Vec2};
use super::model::{Model, Node};
use super::pendulum::{attachment, attachment_at, moment};
use super::scalar::{Lanes, Real};
use crate::solver::Accelerations;

/// A 2×2 matrix, row-major.
type Mat2<S = f64> = [[S; 2]; 2];

const ZERO: Mat2 = [[0.0; 2]; 2];

/// Segment forces and their derivatives: `(T, ∂F/∂r, ∂F/∂w)` (row-major
/// 2×2) on the branch `taut` ([`FibreLaw::branch_tension`]), `None` when the
/// segment carries no force.
#[inline]
fn segment_blocks(law: &FibreLaw, e: &Element, w: Vec2, taut: bool) -> Option<(f64, Mat2, Mat2)> {
    if !taut {
        return None;
    }
    let blocks = taut_blocks(law, e, w);
    (!(law.clamp && blocks.0 < 0.0)).then_some(blocks)
}

/// Fibre 1's `a` in lane 0, fibre 2's `b` with `x` and `y` exchanged in
/// lane 1.
#[inline(always)]
fn exchanged(a: Vec2, b: Vec2) -> Vec2<Lanes> {
    [Lanes([a[0], b[1]]), Lanes([a[1], b[0]])]
}

/// `(T, ∂F/∂r, ∂F/∂w)` of the taut law (unclamped), over `f64` or the two
/// fibres' [`Lanes`]: `P w = w − (u·w) u` with `u·w = l̇`.
#[inline(always)]
fn taut_blocks<S: Real>(law: &FibreLaw, e: &Element<S>, w: Vec2<S>) -> (S, Mat2<S>, Mat2<S>) {
    let tension = (e.length - law.rest) * law.k + e.rate * law.b;
    let u = e.unit;
    let inv_l = S::constant(1.0) / e.length;
    let pw = [w[0] - e.rate * u[0], w[1] - e.rate * u[1]];
    let (b_l, t_l) = (inv_l * law.b, tension * inv_l);
    let mut gr = [[S::constant(0.0); 2]; 2];
    let mut gw = gr;
    for a in 0..2 {
        for c in 0..2 {
            let uu = u[a] * u[c];
            let p = S::constant(if a == c { 1.0 } else { 0.0 }) - uu;
            gr[a][c] = uu * law.k + b_l * u[a] * pw[c] + t_l * p;
            gw[a][c] = uu * law.b;
        }
    }
    (tension, gr, gw)
}

#[inline]
fn mul(m: &Mat2, v: Vec2) -> Vec2 {
    [m[0][0] * v[0] + m[0][1] * v[1], m[1][0] * v[0] + m[1][1] * v[1]]
}

impl Model {
    /// `(kl, ku)` of the full `∂f/∂y` (see the module docs): the band of the
    /// stiff solver's fallback storage; the model supplies `K` and `C` instead.
    pub fn jacobian_bandwidth(&self) -> (usize, usize) {
        match self.layout.n {
            0 => (1, 1),
            1 => (5, 4),
            _ => (7, 5),
        }
    }

    /// The band of the accelerations in the `(position, velocity)` pairs of
    /// [`Self::velocity_of`], numbered by position index (fibre 1's masses
    /// `n..1` as `[x, y]`, φ, fibre 2's `1..n`): a mass's pairs couple to
    /// its neighbours' (`x` of one to `y` of the next: three pairs away), the
    /// pendulum's to the first masses (two away). `(3, 3)` for `n >= 2`,
    /// where [`Self::jacobian_bandwidth`]'s `(7, 5)` implies `(4, 4)`.
    pub fn reduced_bandwidth(&self) -> (usize, usize) {
        match self.layout.n {
            0 => (0, 0),
            1 => (2, 2),
            _ => (3, 3),
        }
    }

    /// The pendulum's pair: the fibres' masses couple to each other only
    /// through it (fibre 1's pairs lie before it, fibre 2's after).
    pub fn reduced_border(&self) -> usize {
        self.layout.pair_of(self.layout.pendulum())
    }

    /// The velocity state of position state `i` (`f_i = y_v`), `None` for
    /// velocities: `[x, y] → [ẋ, ẏ]` of each mass, `φ → ω`.
    pub fn velocity_of(&self, i: usize) -> Option<usize> {
        let pend = self.layout.pendulum();
        let block = match i.cmp(&pend) {
            std::cmp::Ordering::Less => i % 4,
            std::cmp::Ordering::Equal => return Some(pend + 1),
            std::cmp::Ordering::Greater if i == pend + 1 => return None,
            std::cmp::Ordering::Greater => (i - pend - 2) % 4,
        };
        (block < 2 && i < self.layout.len()).then_some(i + 2)
    }

    /// Writes the accelerations' Jacobians `K = ∂v̇/∂q` and `C = ∂v̇/∂v` of
    /// [`Self::derivatives`] at `(t, y)` on the branches `taut` into `acc`,
    /// every row once. Pairs are numbered as their positions lie in the state
    /// ([`Layout::pair_of`](super::model::Layout::pair_of)); the band is
    /// [`Self::reduced_bandwidth`]. Each segment's blocks are formed once: the
    /// segments at D per fibre (they enter the pendulum's row), then both
    /// fibres' segments `j` together in two [`Lanes`], walking the chains from
    /// D to the anchors: mass `j`'s rows follow from segments `j − 1` and `j`.
    ///
    /// Lane 1 holds fibre 2 with `x` and `y` exchanged. The blocks are
    /// covariant under that exchange `S` (`G(S u, S w) = S G(u, w) S`, each
    /// entry the same IEEE operations), so lane 1's row `r` is fibre 2's row
    /// `1 − r` with its columns exchanged, and mass `j`'s rows of the two
    /// fibres take one window, fibre 2's reversed
    /// ([`Accelerations::write_row_pair`]): fibre 1's pairs run from its anchor
    /// towards φ, fibre 2's away from φ.
    pub fn accelerations(
        &self,
        exc: &Excitation,
        t: f64,
        y: &[f64],
        taut: &[bool],
        acc: &mut Accelerations,
    ) {
        let (n, lay) = (self.layout.n, self.layout);
        let pend = lay.pendulum();
        let (phi, omega) = (y[pend], y[pend + 1]);
        // The kernel's sin/cos of φ (as D's in the right-hand side), once.
        let (s, c) = sin_cos(phi);
        let (d, dd) = attachment_at(self.p.d, (s, c), omega);
        let d_phi = [self.p.d * c, -self.p.d * s];
        let p0 = lay.pair_of(pend);
        let anchors = self.anchors(exc, t);
        let segments = n + 1;
        // The pendulum's row: (∂/∂φ, ∂/∂ω) of I_A φ̈, then per fibre the
        // columns of mass 1 (x, y) as (∂/∂x, ∂/∂ẋ).
        let mut pendulum = (self.p.m * self.p.g * 0.5 * self.p.l * c, 0.0);
        let mut first_mass = [[(0.0, 0.0); 2]; 2];
        // Segment 0 of each fibre (D to mass 1), and ∂F_0/∂φ, ∂F_0/∂ω.
        let mut at_d = [([0.0; 2], [0.0; 2]); 2];
        let mut first = [(ZERO, ZERO); 2];
        for f in 0..2 {
            let to = if n > 0 { self.mass_node(f, 1, y) } else { anchors[f] };
            let e = Element::between(d, dd, to.0, to.1);
            let w = [to.1[0] - dd[0], to.1[1] - dd[1]];
            let (tension, gr, gw) = segment_blocks(&self.segment, &e, w, taut[f * segments])
                .unwrap_or((0.0, ZERO, ZERO));
            let (dp, dv, dw) = (mul(&gr, d_phi), mul(&gw, d), mul(&gw, d_phi));
            at_d[f] = ([omega * dv[0] - dp[0], omega * dv[1] - dp[1]], [-dw[0], -dw[1]]);
            let force = [tension * e.unit[0], tension * e.unit[1]];
            pendulum.0 += moment(d_phi, force) + moment(d, at_d[f].0);
            pendulum.1 += moment(d, at_d[f].1);
            for (a, col) in first_mass[f].iter_mut().enumerate() {
                *col = (moment(d, [gr[0][a], gr[1][a]]), moment(d, [gw[0][a], gw[1][a]]));
            }
            first[f] = (gr, gw);
        }
        if n > 0 {
            self.mass_rows(y, &anchors, taut, first, at_d, acc);
        }
        let inv_i = 1.0 / self.p.i_a;
        let mut row = RowWindow::new(p0);
        row.add(p0, pendulum.0 * inv_i, pendulum.1 * inv_i);
        if n > 0 {
            for (f, cols) in first_mass.iter().enumerate() {
                let first = lay.pair_of(lay.mass(f, 1));
                for (a, (k, c)) in cols.iter().enumerate() {
                    row.add(first + a, k * inv_i, c * inv_i);
                }
            }
        }
        row.write(acc);
    }

    /// The rows of the masses ([`Self::accelerations`]): segments `1..=n`
    /// of both fibres in the lanes (fibre 2 exchanged), from the blocks of
    /// segment 0 (`first`) and `∂F_0/∂φ`, `∂F_0/∂ω` (`at_d`) per fibre.
    fn mass_rows(
        &self,
        y: &[f64],
        anchors: &[Node; 2],
        taut: &[bool],
        first: [(Mat2, Mat2); 2],
        at_d: [(Vec2, Vec2); 2],
        acc: &mut Accelerations,
    ) {
        let (n, lay, inv_m, law) = (self.layout.n, self.layout, self.inv_mass, &self.segment);
        let (segments, p0) = (n + 1, lay.pair_of(lay.pendulum()));
        let lanes = |a: Mat2, b: Mat2| -> Mat2<Lanes> {
            std::array::from_fn(|r| exchanged(a[r], b[1 - r]))
        };
        let node = |a: Node, b: Node| (exchanged(a.0, b.0), exchanged(a.1, b.1));
        let mass = |j: usize| node(self.mass_node(0, j, y), self.mass_node(1, j, y));
        let mut prev = (lanes(first[0].0, first[1].0), lanes(first[0].1, first[1].1));
        let at_d = (exchanged(at_d[0].0, at_d[1].0), exchanged(at_d[0].1, at_d[1].1));
        let mut from = mass(1);
        for j in 1..=n {
            let to = if j < n { mass(j + 1) } else { node(anchors[0], anchors[1]) };
            let e = Element::between(from.0, from.1, to.0, to.1);
            let w = [to.1[0] - from.1[0], to.1[1] - from.1[1]];
            let (tension, mut gr, mut gw) = taut_blocks(law, &e, w);
            // As segment_blocks: no force off the taut branch or when clamped.
            for l in 0..2 {
                if !taut[l * segments + j] || law.clamp && tension.0[l] < 0.0 {
                    for (gr, gw) in gr.iter_mut().flatten().zip(gw.iter_mut().flatten()) {
                        (gr.0[l], gw.0[l]) = (0.0, 0.0);
                    }
                }
            }
            // Mass j's rows: fibre 1's in pair order (the next mass two pairs
            // before, the one behind two after), fibre 2's mirrored.
            let own = lay.pair_of(lay.mass(0, j));
            let mirrored = lay.pair_of(lay.mass(1, j)) + 1;
            debug_assert_eq!(own + mirrored, 2 * p0, "the fibres' pairs mirror around φ");
            debug_assert!(j == 1 || lay.pair_of(lay.mass(0, j - 1)) == own + 2);
            for r in 0..2 {
                let (mut k, mut c) = ([Lanes::default(); 7], [Lanes::default(); 7]);
                for col in 0..2 {
                    let t = 3 + col - r;
                    k[t] = -(prev.0[r][col] + gr[r][col]) * inv_m;
                    c[t] = -(prev.1[r][col] + gw[r][col]) * inv_m;
                    if j < n {
                        k[t - 2] = gr[r][col] * inv_m;
                        c[t - 2] = gw[r][col] * inv_m;
                    }
                    if j > 1 {
                        k[t + 2] = prev.0[r][col] * inv_m;
                        c[t + 2] = prev.1[r][col] * inv_m;
                    }
                }
                if j == 1 {
                    // φ's column, two pairs after mass 1's x.
                    k[5 - r] = -at_d.0[r] * inv_m;
                    c[5 - r] = -at_d.1[r] * inv_m;
                }
                acc.write_row_pair(own + r, mirrored - r, &k.map(|k| k.0), &c.map(|c| c.0));
            }
            (prev, from) = ((gr, gw), to);
        }
    }

    /// Writes `∂f/∂t` of [`Self::derivatives`] at `(t, y)` on the branches
    /// `taut` into `ft`: only the rows of the nodes next to the anchors are
    /// non-zero.
    pub fn time_derivative(
        &self,
        exc: &Excitation,
        t: f64,
        y: &[f64],
        taut: &[bool],
        ft: &mut [f64],
    ) {
        ft.fill(0.0);
        let (n, lay) = (self.layout.n, self.layout);
        let pend = lay.pendulum();
        let d = attachment(self.p.d, y[pend], y[pend + 1]);
        // Central difference of the anchor velocities: step ~1e-4 of a radian
        // of the excitation, error ~1e-9 relative.
        let dt = 1e-4 / (std::f64::consts::TAU * exc.f).max(1.0);
        let (ahead, behind) = (self.anchors(exc, t + dt), self.anchors(exc, t - dt));
        for (f, &anchor) in self.anchors(exc, t).iter().enumerate() {
            let (from, row, scale) = if n == 0 {
                (d, pend + 1, None)
            } else {
                (self.mass_node(f, n, y), lay.mass(f, n) + 2, Some(self.inv_mass))
            };
            let e = Element::between(from.0, from.1, anchor.0, anchor.1);
            let w = [anchor.1[0] - from.1[0], anchor.1[1] - from.1[1]];
            let branch = taut[f * (n + 1) + n];
            let Some((_, gr, gw)) = segment_blocks(&self.segment, &e, w, branch) else {
                continue;
            };
            let acc = [
                (ahead[f].1[0] - behind[f].1[0]) / (2.0 * dt),
                (ahead[f].1[1] - behind[f].1[1]) / (2.0 * dt),
            ];
            let (a, b) = (mul(&gr, anchor.1), mul(&gw, acc));
            let df = [a[0] + b[0], a[1] + b[1]];
            match scale {
                None => ft[row] += moment(d.0, df) / self.p.i_a,
                Some(inv_m) => {
                    ft[row] += df[0] * inv_m;
                    ft[row + 1] += df[1] * inv_m;
                }
            }
        }
    }
}

/// A row `a` of `K` and `C` as it is formed: the columns `a − 3 ..= a + 3`
/// of the reduced band (at most `(3, 3)`), each the sum of its terms.
struct RowWindow {
    a: usize,
    k: [f64; 7],
    c: [f64; 7],
}

impl RowWindow {
    fn new(a: usize) -> Self {
        Self { a, k: [0.0; 7], c: [0.0; 7] }
    }

    /// Adds `dk` to `K_ab` and `dc` to `C_ab`.
    #[inline(always)]
    fn add(&mut self, b: usize, dk: f64, dc: f64) {
        let t = b + 3 - self.a;
        self.k[t] += dk;
        self.c[t] += dc;
    }

    #[inline(always)]
    fn write(&self, acc: &mut Accelerations) {
        acc.write_row(self.a, 3, &self.k, &self.c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::chain::ChainBuffers;
    use crate::physics::parameters::Parameters;
    use crate::simulation::Rhs;
    use crate::solver::test_systems::Rng;
    use crate::solver::{Dopri5, Outcome, Rodas4, SecondOrder, SolverError, Tolerance};

    /// The branches eq. 2 selects at `(t, y)`.
    fn branches(m: &Model, exc: &Excitation, t: f64, y: &[f64]) -> Vec<bool> {
        let (mut b, mut g) = (vec![false; m.switch_count()], vec![0.0; m.switch_count()]);
        m.branches(exc, t, y, &mut b, &mut g);
        b
    }

    /// Smallest distance of a clamped taut segment from zero force, relative
    /// to `k l0` (infinite without clamping): the one non-smoothness left on
    /// fixed branches.
    fn clamp_margin(m: &Model, exc: &Excitation, t: f64, y: &[f64], taut: &[bool]) -> f64 {
        let (law, n) = (m.segment, m.layout.n);
        if !law.clamp {
            return f64::INFINITY;
        }
        let pend = m.layout.pendulum();
        let d = attachment(m.p.d, y[pend], y[pend + 1]);
        let mut margin = f64::INFINITY;
        for (f, &anchor) in m.anchors(exc, t).iter().enumerate() {
            for j in 0..=n {
                let (p, q) = (m.node(f, j, y, d, anchor), m.node(f, j + 1, y, d, anchor));
                let e = Element::between(p.0, p.1, q.0, q.1);
                if taut[f * (n + 1) + j] {
                    let force = law.k * (e.length - law.rest) + law.b * e.rate;
                    margin = margin.min(force.abs() / (law.k * law.rest));
                }
            }
        }
        margin
    }

    /// A random state near the straight chains, with random velocities.
    fn random_state(m: &Model, exc: &Excitation, t: f64, rng: &mut Rng, spread: f64) -> Vec<f64> {
        let mut y = m.initial_state(exc, t);
        let pend = m.layout.pendulum();
        y[pend] = 0.02 * rng.next();
        y[pend + 1] = 0.5 * rng.next();
        // Re-place the masses on the lines from the moved D, then perturb.
        let (d, _) = attachment(m.p.d, y[pend], 0.0);
        let n = m.layout.n;
        for (f, (anchor, _)) in m.anchors(exc, t).iter().enumerate() {
            for j in 1..=n {
                let s = j as f64 / (n + 1) as f64;
                let o = m.layout.mass(f, j);
                let seg = m.segment.rest;
                y[o] = d[0] + s * (anchor[0] - d[0]) + spread * seg * rng.next();
                y[o + 1] = d[1] + s * (anchor[1] - d[1]) + spread * seg * rng.next();
                y[o + 2] = 0.3 * rng.next();
                y[o + 3] = 0.3 * rng.next();
            }
        }
        y
    }

    /// Central differences of `derivatives` on fixed branches (dense, row-major).
    fn fd_jacobian(m: &Model, exc: &Excitation, t: f64, y: &[f64], taut: &[bool]) -> Vec<Vec<f64>> {
        let len = y.len();
        let h = 1e-7;
        let (mut plus, mut minus) = (vec![0.0; len], vec![0.0; len]);
        let mut cols = vec![vec![0.0; len]; len];
        for (k, col) in cols.iter_mut().enumerate() {
            let mut yk = y.to_vec();
            yk[k] = y[k] + h;
            m.derivatives(exc, t, &yk, taut, &mut plus);
            yk[k] = y[k] - h;
            m.derivatives(exc, t, &yk, taut, &mut minus);
            for i in 0..len {
                col[i] = (plus[i] - minus[i]) / (2.0 * h);
            }
        }
        (0..len).map(|i| (0..len).map(|k| cols[k][i]).collect()).collect()
    }

    /// The full Jacobian (dense, row-major) from [`Model::accelerations`]:
    /// `∂q̇/∂v = I`, `∂v̇/∂q = K`, `∂v̇/∂v = C`.
    fn analytic(m: &Model, exc: &Excitation, t: f64, y: &[f64], taut: &[bool]) -> Vec<Vec<f64>> {
        let len = y.len();
        let (pos, vel): (Vec<_>, Vec<_>) =
            (0..len).filter_map(|i| Some((i, m.velocity_of(i)?))).unzip();
        let band = m.reduced_bandwidth();
        let mut so = SecondOrder::new(pos.clone(), vel.clone(), band);
        // The two fibres' chains in lanes, where the layout allows (n >= 2).
        let mut lanes = SecondOrder::bordered(pos.clone(), vel.clone(), band, m.reduced_border());
        assert_eq!(lanes.is_some(), m.layout.n >= 2, "the bordered layout from two masses on");
        // Written first at another state, on other branches: every row must
        // be written again, nothing left over from the first.
        let other: Vec<f64> = y.iter().map(|v| 1.1 * v + 0.01).collect();
        let flipped: Vec<bool> = taut.iter().map(|b| !b).collect();
        for so in std::iter::once(&mut so).chain(lanes.as_mut()) {
            m.accelerations(exc, t, &other, &flipped, &mut so.accelerations());
            m.accelerations(exc, t, y, taut, &mut so.accelerations());
        }
        let mut full = vec![vec![0.0; len]; len];
        for (a, (&qa, &va)) in pos.iter().zip(&vel).enumerate() {
            full[qa][va] = 1.0;
            for (b, (&qb, &vb)) in pos.iter().zip(&vel).enumerate() {
                (full[va][qb], full[va][vb]) = so.entries(a, b);
                if let Some(lanes) = &lanes {
                    assert_eq!(
                        lanes.entries(a, b),
                        so.entries(a, b),
                        "K, C ({a}, {b}) in the lanes"
                    );
                }
            }
        }
        full
    }

    /// Checks the analytic Jacobian against central differences on random
    /// states, on the branches of the state or (`scramble`) random ones.
    /// Returns the number of slack segments seen.
    fn check_model(p: &Parameters, spread: f64, scramble: bool, seed: u64) -> usize {
        let m = Model::new(p);
        let exc = Excitation { x0: 0.02, f: 5.0, ..Default::default() };
        let mut rng = Rng(seed);
        let (mut checked, mut slack) = (0, 0);
        while checked < 5 {
            let t = 0.05 + rng.next().abs();
            let y = random_state(&m, &exc, t, &mut rng, spread);
            let mut taut = branches(&m, &exc, t, &y);
            if scramble {
                taut.iter_mut().for_each(|b| *b = rng.next() > -0.5);
            }
            if clamp_margin(&m, &exc, t, &y, &taut) < 1e-4 {
                continue;
            }
            checked += 1;
            slack += taut.iter().filter(|b| !**b).count();
            let jac = analytic(&m, &exc, t, &y, &taut);
            let fd = fd_jacobian(&m, &exc, t, &y, &taut);
            for (i, row) in fd.iter().enumerate() {
                let scale = row.iter().fold(1.0f64, |s, v| s.max(v.abs()));
                for (k, &v) in row.iter().enumerate() {
                    let a = jac[i][k];
                    assert!(
                        (a - v).abs() <= 1e-6 * scale,
                        "n {} ({i}, {k}): analytic {a:e}, central difference {v:e}, row {scale:e}",
                        p.n_masses
                    );
                }
            }
        }
        slack
    }

    #[test]
    fn matches_central_differences_on_taut_chains() {
        // A preload keeps every segment of the straight chain stretched.
        for n in [0, 1, 2, 3, 10] {
            let p = Parameters { n_masses: n, f_pre: 300.0, ..Parameters::default() };
            assert_eq!(check_model(&p, 1e-3, false, 11 + n as u64), 0);
        }
    }

    #[test]
    fn matches_central_differences_with_slack_and_clamped_segments() {
        // No preload and scattered masses: segments on both branches, and
        // branches held against the state (as between solver switches).
        for n in [0, 1, 2, 3, 10] {
            for (clamp, scramble) in [(false, false), (true, false), (false, true), (true, true)] {
                let p = Parameters { n_masses: n, clamp_force: clamp, ..Parameters::default() };
                let slack = check_model(&p, 2e-2, scramble, 5 + n as u64);
                assert!(slack > 0, "n {n}: both branches are exercised");
            }
        }
    }

    #[test]
    fn band_is_as_the_layout_implies() {
        // Central differences of entries the state does not reach are exactly zero.
        for (n, band) in [(0, (1, 1)), (1, (5, 4)), (2, (7, 5)), (3, (7, 5)), (10, (7, 5))] {
            let p = Parameters { n_masses: n, f_pre: 300.0, ..Parameters::default() };
            let m = Model::new(&p);
            assert_eq!(m.jacobian_bandwidth(), band);
            let exc = Excitation { x0: 0.02, f: 5.0, ..Default::default() };
            let y = random_state(&m, &exc, 0.1, &mut Rng(99), 1e-3);
            let taut = vec![true; m.switch_count()];
            let full = fd_jacobian(&m, &exc, 0.1, &y, &taut);
            let len = y.len();
            let (mut kl, mut ku) = (0, 0);
            for (i, row) in full.iter().enumerate() {
                for (j, _) in row.iter().enumerate().filter(|(_, v)| **v != 0.0) {
                    kl = kl.max(i.saturating_sub(j));
                    ku = ku.max(j.saturating_sub(i));
                }
            }
            assert_eq!((kl, ku), band, "n = {n}: the band is tight");
            // The pairs' band, in position order, numbered as Layout::pair_of.
            let pairs: Vec<_> = (0..len).filter_map(|i| Some((i, m.velocity_of(i)?))).collect();
            let (mut rl, mut ru) = (0, 0);
            for (a, &(qa, va)) in pairs.iter().enumerate() {
                assert_eq!(m.layout.pair_of(qa), a, "n = {n}: state {qa}");
                for (b, &(qb, vb)) in pairs.iter().enumerate() {
                    if full[va][qb] != 0.0 || full[va][vb] != 0.0 {
                        rl = rl.max(a.saturating_sub(b));
                        ru = ru.max(b.saturating_sub(a));
                    }
                }
            }
            assert_eq!((rl, ru), m.reduced_bandwidth(), "n = {n}: the pairs' band is tight");
        }
    }

    #[test]
    fn time_derivative_matches_central_differences() {
        for n in [0, 1, 3, 10] {
            let p = Parameters { n_masses: n, f_pre: 300.0, ..Parameters::default() };
            let m = Model::new(&p);
            let exc = Excitation { x0: 0.02, f: 5.0, ..Default::default() };
            let t = 0.137;
            let y = random_state(&m, &exc, t, &mut Rng(3 + n as u64), 1e-3);
            let taut = branches(&m, &exc, t, &y);
            let len = y.len();
            let (mut ft, mut plus, mut minus) = (vec![1.0; len], vec![0.0; len], vec![0.0; len]);
            m.time_derivative(&exc, t, &y, &taut, &mut ft);
            let h = 1e-7;
            m.derivatives(&exc, t + h, &y, &taut, &mut plus);
            m.derivatives(&exc, t - h, &y, &taut, &mut minus);
            let scale = ft.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            for i in 0..len {
                let fd = (plus[i] - minus[i]) / (2.0 * h);
                assert!((ft[i] - fd).abs() <= 1e-6 * scale, "n {n} row {i}: {} vs {fd}", ft[i]);
            }
            assert!(scale > 1.0, "the anchors drive the chain ends");
        }
    }

    #[test]
    fn velocity_of_names_the_states_whose_derivative_they_are() {
        for n in [0, 1, 3] {
            let p = Parameters { n_masses: n, ..Parameters::default() };
            let m = Model::new(&p);
            let exc = Excitation { x0: 0.02, f: 5.0, ..Default::default() };
            let y = random_state(&m, &exc, 0.3, &mut Rng(8), 1e-2);
            let mut dy = vec![0.0; y.len()];
            m.derivatives(&exc, 0.3, &y, &branches(&m, &exc, 0.3, &y), &mut dy);
            let positions: Vec<_> =
                (0..y.len()).filter_map(|i| Some((i, m.velocity_of(i)?))).collect();
            assert_eq!(positions.len(), y.len() / 2);
            for (i, v) in positions {
                assert_eq!(dy[i], y[v], "n {n}: state {i}");
            }
        }
    }

    /// Integrates to `t_end` like the simulation: branches from the state
    /// at every start and after every switch.
    fn advance(
        m: &Model,
        exc: &Excitation,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        mut step: impl FnMut(&Rhs, &mut f64, &mut [f64]) -> Result<Outcome, SolverError>,
    ) {
        loop {
            let taut = branches(m, exc, *t, y);
            let buffers = std::cell::RefCell::new(ChainBuffers::new(m.layout.n, &taut));
            let sys = Rhs::new(m, exc, &taut, &buffers);
            if step(&sys, t, y).unwrap() == Outcome::Reached {
                assert_eq!(*t, t_end);
                return;
            }
        }
    }

    #[test]
    fn rodas4_with_the_analytic_jacobian_follows_dopri5() {
        let p = Parameters { n_masses: 3, ..Parameters::default() };
        let m = Model::new(&p);
        let exc = Excitation { x0: 0.02, f: 5.0, ..Default::default() };
        let y0 = m.initial_state(&exc, 0.0);
        let pend = m.layout.pendulum();
        let mut rodas = Rodas4::new(y0.len(), Tolerance::uniform(1e-7), m.jacobian_bandwidth());
        let mut dopri = Dopri5::new(y0.len(), Tolerance::uniform(1e-9));
        let (mut tr, mut yr, mut td, mut yd) = (0.0, y0.clone(), 0.0, y0);
        for i in 1..=100 {
            let t_end = i as f64 * 2e-3;
            advance(&m, &exc, &mut tr, &mut yr, t_end, |s, t, y| {
                rodas.integrate(s, t, y, t_end, 100_000)
            });
            advance(&m, &exc, &mut td, &mut yd, t_end, |s, t, y| {
                dopri.integrate(s, t, y, t_end, 1_000_000)
            });
            assert!((yr[pend] - yd[pend]).abs() < 1e-6, "t {t_end}: {} vs {}", yr[pend], yd[pend]);
        }
        assert!(yr[pend].abs() > 1e-4, "the pendulum moved: {}", yr[pend]);
    }
}
