//! The linear solves of a linearly implicit method for a first-order form of a second-order
//! system, reduced to the velocities.

use super::OdeSystem;
use crate::banded::{Banded, Singular};

/// Solves `(αI − J) x = b` when the system is a first-order form of a
/// second-order one: states pair up as positions `q_a` and velocities `v_a`
/// with `dq_a/dt = v_a`, so `J = [[0, I], [K, C]]` in `(q, v)` order. The
/// positions are eliminated (Schur complement of the block `αI`):
///
/// ```text
/// α dq − dv = b_q,  −K dq + (αI − C) dv = b_v
/// ⇒ (α² I − α C − K) dv = α b_v + K b_q,  dq = (b_q + dv)/α
/// ```
///
/// The reduced matrix has half the dimension and, for chains, less than half
/// the band; its LU and solves cost a fraction of the full ones.
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrder {
    pos: Vec<usize>,
    vel: Vec<usize>,
    /// Lower band and row width `kl + ku + 1` of the reduced matrices.
    kl: usize,
    w: usize,
    /// Gather lists: `(k index, jac index)` of `K_ab = J[v_a, q_b]`,
    /// `(s index, jac index)` of `C_ab = J[v_a, v_b]`, `(s index, k index)`,
    /// and the s indices of the diagonal.
    k_from_jac: Vec<(usize, usize)>,
    s_from_jac: Vec<(usize, usize)>,
    s_from_k: Vec<(usize, usize)>,
    s_diag: Vec<usize>,
    /// `K` by diagonals: entry `(a, a − kl + t)` at `t · m + a`.
    k: Vec<f64>,
    /// `α² I − α C − K`, factorised.
    s: Banded,
    alpha: f64,
    /// `b_q` with `kl` zeros before and `ku` after; the reduced right-hand side.
    q: Vec<f64>,
    r: Vec<f64>,
}

impl SecondOrder {
    /// The solver for positions `pos[a]` with velocities `vel[a]` (together
    /// all states) and Jacobians stored like `jac`. The reduced band is the
    /// widest one the band of `jac` allows, or `band` where narrower
    /// ([`OdeSystem::reduced_bandwidth`]). Allocates here only.
    pub fn new(
        pos: Vec<usize>,
        vel: Vec<usize>,
        jac: &Banded,
        band: Option<(usize, usize)>,
    ) -> Self {
        let m = pos.len();
        assert!(vel.len() == m && 2 * m == jac.dim(), "every state is a position or its velocity");
        let (mut kl, mut ku) = (0, 0);
        for a in 0..m {
            for b in 0..m {
                if jac.in_band(vel[a], pos[b]) || jac.in_band(vel[a], vel[b]) {
                    kl = kl.max(a.saturating_sub(b));
                    ku = ku.max(b.saturating_sub(a));
                }
            }
        }
        if let Some((bl, bu)) = band {
            (kl, ku) = (kl.min(bl), ku.min(bu));
        }
        let s = Banded::new(m, kl, ku);
        let w = kl + ku + 1;
        let (mut k_from_jac, mut s_from_jac, mut s_from_k) = (Vec::new(), Vec::new(), Vec::new());
        for a in 0..m {
            for t in 0..w {
                let Some(b) = (a + t).checked_sub(kl).filter(|&b| b < m) else { continue };
                let (at, si) = (t * m + a, s.index(a, b));
                if jac.in_band(vel[a], pos[b]) {
                    k_from_jac.push((at, jac.index(vel[a], pos[b])));
                    s_from_k.push((si, at));
                }
                if jac.in_band(vel[a], vel[b]) {
                    s_from_jac.push((si, jac.index(vel[a], vel[b])));
                }
            }
        }
        let s_diag = (0..m).map(|a| s.index(a, a)).collect();
        Self {
            pos,
            vel,
            kl,
            w,
            k_from_jac,
            s_from_jac,
            s_from_k,
            s_diag,
            k: vec![0.0; m * w],
            s,
            alpha: 0.0,
            q: vec![0.0; m + w],
            r: vec![0.0; m],
        }
    }

    /// The reduction for `sys` when every state is a position or the
    /// velocity of exactly one ([`OdeSystem::velocity_of`]), Jacobians
    /// stored like `jac`; `None` otherwise.
    pub fn for_system<S: OdeSystem>(sys: &S, jac: &Banded) -> Option<Self> {
        let n = jac.dim();
        // The reduced band is found in O(n²), once.
        if n > 8192 {
            return None;
        }
        let (mut pos, mut vel, mut is_vel) = (Vec::new(), Vec::new(), vec![false; n]);
        for i in 0..n {
            if let Some(v) = sys.velocity_of(i) {
                if v >= n || v == i || is_vel[v] {
                    return None;
                }
                is_vel[v] = true;
                pos.push(i);
                vel.push(v);
            }
        }
        let band = sys.reduced_bandwidth();
        (2 * pos.len() == n && pos.iter().all(|&p| !is_vel[p]))
            .then(|| Self::new(pos, vel, jac, band))
    }

    /// `(kl, ku)` of the reduced matrix.
    pub fn bandwidth(&self) -> (usize, usize) {
        self.s.bandwidth()
    }

    /// Forms and factorises the reduced matrix of `αI − jac` (`α > 0`).
    pub fn factor(&mut self, jac: &Banded, alpha: f64) -> Result<(), Singular> {
        reduced_factor(self, jac, alpha)
    }

    /// Solves `(αI − J) x = b` in place with the factors of [`Self::factor`].
    pub fn solve(&mut self, b: &mut [f64]) {
        reduced_solve(self, b)
    }
}

crate::simd::multiversion! {
/// [`SecondOrder::factor`] in the versions of [`crate::simd`].
fn reduced_factor(so: &mut SecondOrder, jac: &Banded, alpha: f64) -> Result<(), Singular> {
    so.alpha = alpha;
    let (s, k, j) = (&mut so.s.data, &mut so.k, &jac.data);
    for &(at, ji) in &so.k_from_jac {
        k[at] = j[ji];
    }
    s.fill(0.0);
    for &(si, ji) in &so.s_from_jac {
        s[si] = -alpha * j[ji];
    }
    for &(si, at) in &so.s_from_k {
        s[si] -= k[at];
    }
    for &si in &so.s_diag {
        s[si] += alpha * alpha;
    }
    so.s.lu_factor()
}
}

crate::simd::multiversion! {
/// [`SecondOrder::solve`] in the versions of [`crate::simd`].
fn reduced_solve(so: &mut SecondOrder, b: &mut [f64]) {
    let (m, w, kl, alpha) = (so.pos.len(), so.w, so.kl, so.alpha);
    for (q, &p) in so.q[kl..kl + m].iter_mut().zip(&so.pos) {
        *q = b[p];
    }
    for (r, &v) in so.r.iter_mut().zip(&so.vel) {
        *r = alpha * b[v];
    }
    // K b_q diagonal by diagonal: independent rows, no long sum chains.
    for t in 0..w {
        let (k, q) = (&so.k[t * m..(t + 1) * m], &so.q[t..t + m]);
        for ((r, k), q) in so.r.iter_mut().zip(k).zip(q) {
            *r += k * q;
        }
    }
    so.s.solve(&mut so.r);
    let inv = 1.0 / alpha;
    for ((&p, &v), &dv) in so.pos.iter().zip(&so.vel).zip(&so.r) {
        b[p] = (b[p] + dv) * inv;
        b[v] = dv;
    }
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
            let (pos, vel) = pairs.iter().copied().unzip();
            let mut so = SecondOrder::new(pos, vel, &jac, None);
            for alpha in [1e-2, 1.0, 4e4] {
                let mut full = Banded::new(n, kl, ku);
                full.assign_shifted(&jac, -1.0, alpha);
                full.lu_factor().unwrap();
                so.factor(&jac, alpha).unwrap();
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
