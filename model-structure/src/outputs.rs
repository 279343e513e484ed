//! What each output is and what it depends on: the declaration beside the
//! formulas of `src/outputs.rs`, which evaluate each [`Output`] (a match the
//! compiler checks for exhaustiveness, so a new kind of output needs both).
//! `build.rs` writes `ModelStructure` from it (see [`crate::chains`]).

use crate::chains::{Chains, Var};

/// What an output is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    Phi,
    Omega,
    /// `F_v1`, `F_v2`: tension of the segment at D.
    Force(usize),
    /// `l_v1`, `l_v2`: length along the chain.
    Length(usize),
    /// `x_B`, `x_C`.
    AnchorX(usize),
    /// `fibre<f>.<x|y>[i]`: point `i` of the fibre's grid ([`crate::fibre_grid`]).
    Point {
        fibre: usize,
        axis: usize,
        i: usize,
    },
}

impl Output {
    /// The scalar output `name` of the interface source, if it is one this module declares
    /// (the build script takes the fibre points from the source's grids, [`Output::Point`]).
    pub fn named(name: &str) -> Option<Self> {
        Some(match name {
            "phi" => Output::Phi,
            "omega" => Output::Omega,
            "F_v1" => Output::Force(0),
            "F_v2" => Output::Force(1),
            "l_v1" => Output::Length(0),
            "l_v2" => Output::Length(1),
            "x_B" => Output::AnchorX(0),
            "x_C" => Output::AnchorX(1),
            _ => return None,
        })
    }

    /// The states and inputs the output's formula reads, with `chains`.
    pub fn reads(self, chains: Chains) -> Vec<Var> {
        match self {
            Output::Phi => vec![Var::Named("phi")],
            Output::Omega => vec![Var::Named("omega")],
            Output::Force(f) => chains.segment(f, 0),
            Output::Length(f) => chains.chain_positions(f),
            Output::AnchorX(f) => chains.position_axis(f, chains.n + 1, 0),
            Output::Point { fibre, axis, i } => {
                let nodes = chains.point_nodes(i).into_iter();
                nodes.flat_map(|j| chains.position_axis(fibre, j, axis)).collect()
            }
        }
    }

    /// The parameters and inputs its initial value depends on; `None`: on
    /// (nearly) all of them.
    pub fn initial(self, chains: Chains) -> Option<Vec<Var>> {
        let named = |names: &[&'static str]| Some(names.iter().map(|&n| Var::Named(n)).collect());
        match self {
            Output::Phi => chains.initial_state(Var::Named("phi")),
            Output::Omega => chains.initial_state(Var::Named("omega")),
            Output::AnchorX(0) => named(&["x", "x0", "f"]),
            Output::AnchorX(_) => named(&["x", "psi", "x0", "f"]),
            Output::Force(_) | Output::Length(_) | Output::Point { .. } => None,
        }
    }
}
