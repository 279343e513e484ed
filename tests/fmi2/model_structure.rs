//! The declared dependencies (`src/model_structure.rs` and the outputs'
//! declarations in `src/outputs/declaration.rs`, from which `build.rs`
//! writes `ModelStructure`) against the model itself, for n = 0, 2, 10 point
//! masses per fibre, at a pseudo-random state with every segment taut.
//!
//! Each state and input is perturbed on its own. An output (`Outputs::evaluate`,
//! what fmi2GetReal returns) or a state derivative (`Model::derivatives`)
//! not declared to depend on it must stay bit for bit the same: the code
//! reads the variable nowhere on its way, so no tolerance is involved. The
//! converse, that every declared dependency acts, is checked too (a declared
//! dependency that does not act would be allowed by FMI but is not expected
//! of this model, where every segment is taut and the declaration exact).
//!
//! The packaged XML (`model_description::XML`, the build's n) is checked
//! index for index as well: its initial unknowns against the instance's
//! initialization with each parameter and input moved, its outputs and
//! derivatives against each state and input moved.

use fibre_pendulum::model_description::{
    self, index_of, vr, Causality, Kind, CONTINUOUS_STATES, N_MASSES, VARIABLES,
};
use fibre_pendulum::model_structure::{Chains, Var};
use fibre_pendulum::outputs::{Output, Outputs};
use fibre_pendulum::physics::excitation::{Excitation, LinearInput};
use fibre_pendulum::physics::model::Model;
use fibre_pendulum::physics::parameters::Parameters;
use fibre_pendulum::simulation::{
    excitation, write_calculated_parameters, Method, Simulation, StateOrder,
};
use fibre_pendulum::values::Values;

/// The model at one point: its time, excitation and state.
struct Point {
    model: Model,
    exc: Excitation,
    t: f64,
    y: Vec<f64>,
}

impl Point {
    fn new(n: usize) -> Self {
        let p = Parameters { n_masses: n, f_pre: 300.0, phi_start: 0.05, ..Default::default() };
        let model = Model::new(&p);
        let input = |value, rate| LinearInput { value, rate, t_ref: 0.0 };
        let exc = Excitation { x0: 0.02, f: 5.0, x: input(0.01, 0.2), psi: input(0.3, 0.5) };
        let mut y = model.initial_state(&exc, 0.0);
        // Pseudo-random: positions off the straight lines by up to 1 mm,
        // velocities up to 1 mm/s (the preload keeps every segment taut).
        for (k, v) in y.iter_mut().enumerate() {
            *v += 1e-3 * ((k as f64 + 1.0) * 12.9898).sin();
        }
        Self { model, exc, t: 0.137, y }
    }

    /// The outputs (in the order of `VARIABLES`' outputs), then the state
    /// derivatives in the model description's order.
    fn unknowns(&self) -> Vec<f64> {
        let outputs = Outputs::default();
        let mut values = vec![0.0; VARIABLES.len()];
        let anchors = self.exc.anchors(self.t);
        outputs.evaluate(&self.model, &anchors, &self.y, |slot, v| values[slot] = v);
        let mut out: Vec<f64> =
            (output_slots().into_iter()).map(|(slot, _)| values[slot]).collect();
        let taut = vec![true; self.model.switch_count()];
        let mut dy = vec![0.0; self.y.len()];
        self.model.derivatives(&self.exc, self.t, &self.y, &taut, &mut dy);
        out.extend(self.model.layout().fmi_order().map(|i| dy[i]));
        out
    }

    /// This point with `var` (a state or input) changed by 1e-6 of its scale.
    fn perturbed(&self, var: Var) -> Point {
        let mut p = Point { y: self.y.clone(), ..*self };
        let bump = |v: &mut f64| *v += 1e-6 * (1.0 + v.abs());
        match var {
            Var::Named("x") => bump(&mut p.exc.x.value),
            Var::Named("psi") => bump(&mut p.exc.psi.value),
            state => {
                let chains = Chains { n: self.model.layout().len() / 8 };
                let k = chains.states().iter().position(|&s| s == state).expect("a state");
                let i = self.model.layout().fmi_order().nth(k).unwrap();
                bump(&mut p.y[i]);
            }
        }
        p
    }
}

/// The output slots of `VARIABLES` with their declarations, read from the names (not from the
/// table `build.rs` generates): a named output, or a fibre point `fibre<f>.<x|y>[i]`.
fn output_slots() -> Vec<(usize, Output)> {
    let point = |name: &str| {
        let (fibre, rest) = name.strip_prefix("fibre")?.split_once('.')?;
        let (axis, index) = rest.split_once('[')?;
        let axis = ["x", "y"].iter().position(|a| *a == axis)?;
        let i = index.strip_suffix(']')?.parse().ok()?;
        Some(Output::Point { fibre: fibre.parse::<usize>().ok()?.checked_sub(1)?, axis, i })
    };
    (VARIABLES.iter().enumerate())
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(slot, v)| {
            (slot, Output::named(v.name).or_else(|| point(v.name)).expect("an output"))
        })
        .collect()
}

/// The name of an unknown of [`Point::unknowns`], for messages.
fn unknown_name(chains: Chains, u: usize) -> String {
    let outputs = output_slots();
    match outputs.get(u) {
        Some(&(slot, _)) => VARIABLES[slot].name.to_string(),
        None => format!("der({:?})", chains.states()[u - outputs.len()]),
    }
}

#[test]
fn undeclared_dependencies_do_not_act_and_declared_ones_do() {
    for n in [0, 2, 10] {
        let chains = Chains { n };
        let declared: Vec<Vec<Var>> = (output_slots().into_iter())
            .map(|(_, o)| o.reads(chains))
            .chain((0..chains.states().len()).map(|k| chains.derivative(k)))
            .collect();
        let point = Point::new(n);
        let base = point.unknowns();
        assert_eq!(base.len(), declared.len());
        assert!(base.iter().all(|v| v.is_finite()), "n = {n}: {base:?}");
        let mut checked = 0;
        for var in chains.states().into_iter().chain([Var::Named("x"), Var::Named("psi")]) {
            let moved = point.perturbed(var).unknowns();
            for (u, deps) in declared.iter().enumerate() {
                let acts = moved[u].to_bits() != base[u].to_bits();
                let name = || unknown_name(chains, u);
                assert_eq!(
                    acts,
                    deps.contains(&var),
                    "n = {n}: {} {} {var:?} but is declared {}to depend on it",
                    name(),
                    if acts { "moves with" } else { "does not move with" },
                    if acts { "not " } else { "" },
                );
                checked += 1;
            }
        }
        println!("n = {n}: {checked} (unknown, variable) pairs agree with the declarations");
    }
}

// ------------------------------------------------ the packaged ModelStructure

/// `(unknown, Some(dependencies) | None: on everything)` of the section
/// `<name>` of the packaged model description (1-based indices).
fn section(name: &str) -> Vec<(usize, Option<Vec<usize>>)> {
    let xml = model_description::XML;
    let start = xml.find(&format!("<{name}>")).unwrap_or_else(|| panic!("no <{name}>"));
    let end = start + xml[start..].find(&format!("</{name}>")).expect("closed");
    let attribute = |unknown: &str, key: &str| {
        let from = unknown.find(&format!("{key}=\""))? + key.len() + 2;
        Some(unknown[from..from + unknown[from..].find('"')?].to_string())
    };
    (xml[start..end].split("<Unknown ").skip(1))
        .map(|u| {
            let index = attribute(u, "index").expect("index").parse().expect("an index");
            let deps = attribute(u, "dependencies")
                .map(|d| d.split_whitespace().map(|i| i.parse().expect("an index")).collect());
            (index, deps)
        })
        .collect()
}

/// The variable values an FMU instance has after initialization
/// (`fmi2::instance`'s rebuild) from `values` at the start time `t0`.
fn initialized(mut values: Values, t0: f64) -> Values {
    let p = Parameters::from_values(&values);
    p.check().unwrap_or_else(|e| panic!("{e}"));
    let input = |r| LinearInput { value: values.real(r), rate: 0.0, t_ref: t0 };
    let exc = excitation(&p, input(vr::X), input(vr::PSI));
    let sim = Simulation::new(&p, exc, 1e-6, t0, Method::Explicit);
    write_calculated_parameters(&p, &mut values);
    sim.write_outputs(&mut values);
    sim.write_states(&mut values);
    values
}

/// `values` with slot `slot` moved: a Real by 1e-6 of its scale, an Integer
/// by one, a Boolean negated.
fn moved(values: &Values, slot: usize) -> Values {
    let mut v = values.clone();
    let x = v.at(slot);
    v.set_at(
        slot,
        match VARIABLES[slot].kind {
            Kind::Real => x + 1e-6 * (1.0 + x.abs()),
            Kind::Integer => x + 1.0,
            _ => 1.0 - x,
        },
    );
    v
}

/// Checks `unknowns` (slots 0-based, declared dependencies 1-based) of the
/// values `base` against those after moving each of the slots `inputs`
/// (`after(slot)`): a value that moves must be declared to depend on the
/// slot; with `exact`, a declared dependency must act, too. `None` (on
/// everything) and values not computed after the move (NaN) are not compared.
fn compare(
    what: &str,
    unknowns: &[(usize, Option<Vec<usize>>)],
    base: &Values,
    inputs: &[usize],
    after: impl Fn(usize) -> Values,
    exact: bool,
) -> usize {
    let mut checked = 0;
    for &slot in inputs {
        let after = after(slot);
        for (u, deps) in unknowns {
            let (Some(deps), false) = (deps, after.at(u - 1).is_nan()) else { continue };
            let acts = after.at(u - 1).to_bits() != base.at(u - 1).to_bits();
            let declared = deps.contains(&(slot + 1));
            assert!(
                acts == declared || (declared && !exact),
                "{what}: {} {} {} but is declared {}to depend on it",
                VARIABLES[u - 1].name,
                if acts { "moves with" } else { "does not move with" },
                VARIABLES[slot].name,
                if acts { "not " } else { "" },
            );
            checked += 1;
        }
    }
    checked
}

#[test]
fn packaged_initial_unknowns_are_exact() {
    // A start point where each parameter acts on what it is declared to: a
    // start time that is not a zero of the excitation, both preloads, a
    // start angle and rate.
    let mut values = Values::start();
    for (r, v) in [(vr::F_PRE, 300.0), (vr::F_PRE_PAPER, 5.0), (vr::PHI_START, 0.05)] {
        values.set_real(r, v);
    }
    values.set_real(vr::OMEGA_START, 0.1);
    let t0 = 0.137;
    let base = initialized(values.clone(), t0);
    let inputs: Vec<usize> = (VARIABLES.iter().enumerate())
        .filter(|(_, v)| matches!(v.causality, Causality::Parameter | Causality::Input))
        .map(|(slot, _)| slot)
        .collect();
    let unknowns = section("InitialUnknowns");
    let checked = compare(
        "InitialUnknowns",
        &unknowns,
        &base,
        &inputs,
        |slot| initialized(moved(&values, slot), t0),
        true,
    );
    // Every unknown with declared dependencies is compared for every
    // parameter and input but n_masses, whose change leaves the described
    // layout's mass variables uncomputed (NaN, not compared).
    let declared = unknowns.iter().filter(|(_, deps)| deps.is_some()).count();
    assert!(declared > 0 && checked >= declared * (inputs.len() - 1), "{checked} comparisons");
    println!("{checked} (initial unknown, parameter or input) pairs agree with the XML");
}

#[test]
fn packaged_outputs_and_derivatives_declare_every_dependency() {
    // The packaged XML, index for index, against the instance's computation
    // at the state of `Point::new` (n = N_MASSES): what moves with a state
    // or an input is declared. The converse is the first test's: the XML
    // also declares the inputs an output reads with n = 0 (build.rs).
    let point = Point::new(N_MASSES);
    let mut values = Values::start();
    values.set_real(vr::X, point.exc.x.value);
    values.set_real(vr::PSI, point.exc.psi.value);
    let p = Parameters { n_masses: N_MASSES, f_pre: 300.0, phi_start: 0.05, ..Default::default() };
    let at = |values: &Values, y: &[f64]| {
        let input = |r| LinearInput { value: values.real(r), rate: 0.0, t_ref: point.t };
        let mut sim = Simulation::new(
            &p,
            excitation(&p, input(vr::X), input(vr::PSI)),
            1e-6,
            point.t,
            Method::Explicit,
        );
        sim.set_continuous_states(StateOrder::PerMass, y);
        let mut out = values.clone();
        sim.write_outputs(&mut out);
        sim.write_states(&mut out);
        out
    };
    let y: Vec<f64> = point.model.layout().fmi_order().map(|i| point.y[i]).collect();
    let base = at(&values, &y);
    let states: Vec<usize> =
        CONTINUOUS_STATES.iter().map(|s| index_of(Kind::Real, s.vr).expect("a state")).collect();
    let inputs: Vec<usize> = (VARIABLES.iter().enumerate())
        .filter(|(_, v)| v.causality == Causality::Input)
        .map(|(slot, _)| slot)
        .collect();
    let after = |slot: usize| match states.iter().position(|&s| s == slot) {
        Some(k) => {
            let mut y = y.clone();
            y[k] += 1e-6 * (1.0 + y[k].abs());
            at(&values, &y)
        }
        None => at(&moved(&values, slot), &y),
    };
    let unknowns = [section("Outputs"), section("Derivatives")].concat();
    let moving: Vec<usize> = states.iter().chain(&inputs).copied().collect();
    let checked = compare("Outputs, Derivatives", &unknowns, &base, &moving, after, false);
    assert_eq!(checked, unknowns.len() * moving.len(), "every unknown has dependencies");
    println!("{checked} (output or derivative, state or input) pairs agree with the XML");
}
