//! The FMU-state codec: what a serialized FMU state holds of a simulation,
//! and its checks on the way back in.

use super::integrator::Integrator;
use super::{Method, Simulation};
use crate::physics::excitation::{Excitation, LinearInput};
use crate::physics::model::Model;
use crate::physics::parameters::Parameters;
use crate::solver::Stats;
use fmi_export::state_codec::{Reader, Writer};

impl Simulation {
    /// Appends what determines the run from here on: time, state,
    /// excitation, method and the solver's step-size memory. The model itself
    /// follows from the parameters, which the caller stores.
    pub fn encode(&self, w: &mut Writer) {
        w.f64(self.t);
        w.f64s(&self.y);
        let e = &self.excitation;
        for v in [e.x0, e.f, e.x.value, e.x.rate, e.x.t_ref, e.psi.value, e.psi.rate, e.psi.t_ref] {
            w.f64(v);
        }
        w.u8(self.method.parameter());
        w.u8(self.branches_held as u8);
        self.taut.iter().for_each(|&b| w.u8(b as u8));
        w.f64s(&self.solver.get().memory());
        let s = self.solver.get().stats();
        [s.accepted, s.rejected, s.rhs_evals].into_iter().for_each(|v| w.u64(v));
    }

    /// The simulation [`Self::encode`] wrote, for `params` and `tolerance`.
    pub fn decode(r: &mut Reader, params: &Parameters, tolerance: f64) -> Result<Self, String> {
        let t = r.f64()?;
        let len = Model::new(params).layout().len();
        let y = r.f64s(len, "state vector")?;
        let mut v = [0.0; 8];
        for x in &mut v {
            *x = r.f64()?;
        }
        let input = |value, rate, t_ref| LinearInput { value, rate, t_ref };
        let excitation = Excitation {
            x0: v[0],
            f: v[1],
            x: input(v[2], v[3], v[4]),
            psi: input(v[5], v[6], v[7]),
        };
        let method = match r.u8()? {
            m @ 1..=2 => Method::from_parameter(m.into()),
            m @ 3..=4 => {
                return Err(format!(
                "the FMU state was saved with integration method {m} ({}), which this FMU does \
                 not contain (it ships solver 0-2; the work-precision study's candidates are \
                 documented in docs/work_precision.md): restore it with the FMU that saved it, \
                 or start the run afresh with solver 0, 1 or 2",
                if m == 3 { "RKC" } else { "ROS2 W-method" }
            ))
            }
            m => return Err(format!("unknown integration method {m}")),
        };
        let branches_held = r.u8()? != 0;
        let taut = (0..Model::new(params).switch_count())
            .map(|_| r.u8().map(|b| b != 0))
            .collect::<Result<Vec<_>, _>>()?;
        let memory = r.f64s(Integrator::memory_len(method), "solver memory")?;
        let stats = Stats { accepted: r.u64()?, rejected: r.u64()?, rhs_evals: r.u64()? };
        if !(t.is_finite() && y.iter().chain(&v).chain(&memory).all(|x| x.is_finite())) {
            return Err("non-finite time, state, excitation or step size".into());
        }
        let mut sim = Simulation::new(params, excitation, tolerance, t, method);
        sim.y = y;
        (sim.branches_held, sim.taut) = (branches_held, taut);
        sim.solver.get_mut().set_memory(&memory, stats);
        Ok(sim)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_of_a_method_this_fmu_lacks_is_refused_with_the_reason() {
        let p = Parameters { n_masses: 2, ..Parameters::default() };
        let exc = Excitation { x0: p.x0, f: p.f, ..Default::default() };
        let sim = Simulation::new(&p, exc, 1e-4, 0.0, Method::Stiff);
        let mut w = Writer { bytes: Vec::new() };
        sim.encode(&mut w);
        // t, the length-prefixed state, 8 excitation values, then the method.
        let at = 8 + 8 + 8 * sim.state_count() + 8 * 8;
        assert_eq!(w.bytes[at], 2);
        assert!(Simulation::decode(&mut Reader::new(&w.bytes), &p, 1e-4).is_ok());
        for (m, name) in [(3, "RKC"), (4, "ROS2 W-method")] {
            w.bytes[at] = m;
            let err = Simulation::decode(&mut Reader::new(&w.bytes), &p, 1e-4).unwrap_err();
            assert!(err.contains(name) && err.contains("solver 0, 1 or 2"), "{err}");
        }
        w.bytes[at] = 5;
        let err = Simulation::decode(&mut Reader::new(&w.bytes), &p, 1e-4).unwrap_err();
        assert!(err.contains("unknown integration method 5"), "{err}");
    }
}
