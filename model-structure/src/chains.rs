//! What the unknowns of `ModelStructure` depend on, for `n` point masses per
//! fibre: the chain structure of the equations of motion
//! (`src/physics/model.rs`) in terms of variables.
//!
//! The dependencies are declared next to what they describe and resolved
//! here, not matched by variable name in the build script:
//!
//! - an output declares which nodes of the chains its formula reads
//!   ([`crate::outputs::Output::reads`], beside its formula in
//!   `src/outputs.rs`);
//! - a calculated parameter declares the parameters its formula reads
//!   ([`crate::calculated`], beside the formulas of `src/physics/parameters.rs`);
//! - what a node, a segment, a state derivative and an initial state depend
//!   on is the physics' structure, the code of this module.
//!
//! `build.rs` writes `ModelStructure` from them (`build/interface.rs`), and the library
//! re-exports them as `fibre_pendulum::model_structure`.

use crate::fibre_grid;

/// A variable an unknown depends on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Var {
    /// A scalar variable of `modelDescription/modelDescription.xml` by name: the
    /// states `phi`, `omega`, the inputs `x`, `psi`, a parameter.
    Named(&'static str),
    /// State `k` of `[x, y, v_x, v_y]` of mass `j` (1..=n) of fibre `fibre`
    /// (0, 1): `fibre<fibre+1>.mass[j].<x|y|v_x|v_y>`.
    Mass { fibre: usize, j: usize, k: usize },
}

const PHI: Var = Var::Named("phi");
const OMEGA: Var = Var::Named("omega");
const X: Var = Var::Named("x");
const PSI: Var = Var::Named("psi");

/// The two fibre chains with `n` masses each. The nodes of fibre `f` (0, 1)
/// are `0..=n+1`: D on the pendulum, the masses, the anchor (B, C); segment
/// `j` joins nodes `j` and `j + 1`, and its tension (eq. 2) depends on the
/// positions and velocities of both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Chains {
    pub n: usize,
}

impl Chains {
    /// What coordinate `axis` (0 x, 1 y) of node `j` of fibre `f` depends on.
    pub fn position_axis(self, f: usize, j: usize, axis: usize) -> Vec<Var> {
        if j == 0 {
            vec![PHI] // D = d (sin phi, cos phi)
        } else if j <= self.n {
            vec![Var::Mass { fibre: f, j, k: axis }]
        } else if axis == 1 {
            vec![] // the anchors stay on the horizontal axis
        } else if f == 0 {
            vec![X] // x_B = x + x0 sin(2 pi f t)
        } else {
            vec![X, PSI] // x_C = x + x0 sin(2 pi f t + psi)
        }
    }

    /// What the position of node `j` of fibre `f` depends on.
    pub fn position(self, f: usize, j: usize) -> Vec<Var> {
        [self.position_axis(f, j, 0), self.position_axis(f, j, 1)].concat()
    }

    /// What the velocity of node `j` of fibre `f` depends on.
    pub fn velocity(self, f: usize, j: usize) -> Vec<Var> {
        if j == 0 {
            vec![PHI, OMEGA]
        } else if j <= self.n {
            vec![Var::Mass { fibre: f, j, k: 2 }, Var::Mass { fibre: f, j, k: 3 }]
        } else if f == 0 {
            vec![]
        } else {
            vec![PSI] // the phase enters the anchor's velocity
        }
    }

    /// What the tension of segment `j` of fibre `f` depends on.
    pub fn segment(self, f: usize, j: usize) -> Vec<Var> {
        [self.position(f, j), self.velocity(f, j), self.position(f, j + 1), self.velocity(f, j + 1)]
            .concat()
    }

    /// The positions of every node of fibre `f`.
    pub fn chain_positions(self, f: usize) -> Vec<Var> {
        (0..=self.n + 1).flat_map(|j| self.position(f, j)).collect()
    }

    /// The states in the order of the model description's continuous states:
    /// phi, omega, then each mass of fibre 1, then of fibre 2, as
    /// `[x, y, v_x, v_y]` (`physics::model::Layout::fmi_order`).
    pub fn states(self) -> Vec<Var> {
        let masses = (0..2).flat_map(|fibre| {
            (1..=self.n).flat_map(move |j| (0..4).map(move |k| Var::Mass { fibre, j, k }))
        });
        [PHI, OMEGA].into_iter().chain(masses).collect()
    }

    /// What the derivative of state number `k` of [`Self::states`] depends on.
    pub fn derivative(self, k: usize) -> Vec<Var> {
        match self.states()[k] {
            v if v == PHI => vec![OMEGA],
            // Gravity and the first segment of each fibre, at D.
            v if v == OMEGA => [vec![PHI], self.segment(0, 0), self.segment(1, 0)].concat(),
            Var::Mass { fibre, j, k } if k < 2 => vec![Var::Mass { fibre, j, k: k + 2 }],
            // The accelerations: the segments on either side of the mass.
            Var::Mass { fibre, j, .. } => {
                [self.segment(fibre, j - 1), self.segment(fibre, j)].concat()
            }
            Var::Named(name) => unreachable!("{name} is not a state"),
        }
    }

    /// What the start value of `state` depends on among parameters and
    /// inputs (`Model::initial_state_at`); `None`: on (nearly) all of them.
    pub fn initial_state(self, state: Var) -> Option<Vec<Var>> {
        match state {
            v if v == PHI => Some(vec![Var::Named("phi_start")]),
            v if v == OMEGA => Some(vec![Var::Named("omega_start")]),
            // The masses start at rest, whatever the parameters ...
            Var::Mass { k, .. } if k >= 2 => Some(vec![]),
            // ... on the straight lines from D to the anchors.
            _ => None,
        }
    }

    /// What the initial value of the derivative of state number `k` depends
    /// on: a derivative that is a state (`der(phi) = omega`, `der(x) = v_x`)
    /// that state's start value, else (nearly) everything.
    pub fn initial_derivative(self, k: usize) -> Option<Vec<Var>> {
        match self.derivative(k)[..] {
            [state] => self.initial_state(state),
            _ => None,
        }
    }

    /// The nodes point `i` of a fibre's grid lies on or between
    /// (`Model::fibre_point`).
    pub fn point_nodes(self, i: usize) -> Vec<usize> {
        match fibre_grid::point(self.n, i) {
            (j, 0) => vec![j],
            (j, _) => vec![j, j + 1],
        }
    }
}
