//! Checks every FMU crate runs on its own table (one copy, not one per FMU).

use fmi_core::{table, Model};

use crate::model_description::attr;

/// The checked-in golden file at `path` is `generated`, what the code
/// generates (an FMI 2.0 or 3.0 modelDescription.xml, a
/// terminalsAndIcons.xml).
pub fn assert_golden(path: &str, generated: &str) {
    let golden =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path} is checked in: {e}"));
    assert!(
        golden == generated,
        "{path} differs from the code: run `cargo run --release -p build-fmu -- --bless`"
    );
}

/// The checked-in golden files of the FMU `name` under `dir` (FMI 2.0
/// `<name>.xml`; FMI 3.0 `fmi3/<name>.xml` and
/// `fmi3/<name>.terminalsAndIcons.xml`) are what the code generates.
pub fn assert_golden_files<M: Model>(dir: &str, name: &str) {
    assert_golden(
        &format!("{dir}/{name}.xml"),
        &fmi2::model_description::<M>(),
    );
    assert_golden(
        &format!("{dir}/fmi3/{name}.xml"),
        &fmi3::model_description::<M>(),
    );
    assert_golden(
        &format!("{dir}/fmi3/{name}.terminalsAndIcons.xml"),
        &fmi3::terminals_and_icons::<M>(),
    );
}

/// The table describes a valid interface; the GUID is stable and in both
/// versions' XML (FMI 3.0: as the instantiation token).
pub fn assert_table_valid<M: Model>() {
    assert_eq!(table::problems::<M>(), Vec::<String>::new());
    let guid = fmi_core::guid::<M>();
    assert_eq!(guid, fmi_core::guid::<M>());
    assert!(fmi2::model_description::<M>().contains(&format!("guid=\"{guid}\"")));
    assert!(fmi3::model_description::<M>().contains(&format!("instantiationToken=\"{guid}\"")));
    // The look-up the hot path uses finds every row, with its settable states.
    for v in M::INFO.variables {
        let row = table::lookup::<M>(v.value_reference).expect("every vr is found");
        assert!(std::ptr::eq(row.var, v), "{}: wrong row", v.name);
        for state in fmi_core::machine::ALL_STATES {
            let settable = fmi_core::machine::settable(v, state).is_ok();
            assert_eq!(
                row.settable_in & state.bit() != 0,
                settable,
                "{} in {state}",
                v.name
            );
        }
    }
}

/// An instance, fresh and after a reset, reports every start value of the
/// XML it describes itself with, through the C ABI of either version (read in
/// InitializationMode, where every variable can be read).
pub fn assert_instances_start_at_the_xml_starts(fmu: &crate::raw::RawFmu) {
    use crate::raw::{CS, OK};
    let inst = fmu.instantiate("starts", CS);
    for round in ["fresh", "after reset"] {
        assert_eq!(inst.setup_experiment(None, 0.0, None), OK);
        assert_eq!(inst.enter_initialization_mode(), OK);
        assert!(!fmu.starts.is_empty());
        for &(vr, start) in &fmu.starts {
            let value = if fmu.integers.contains(&vr) {
                let mut v = [0];
                assert_eq!(inst.get_integer_raw(Some(&[vr]), 1, Some(&mut v)), OK);
                v[0] as f64
            } else {
                inst.real(vr)
                    .unwrap_or_else(|s| panic!("vr {vr}: status {s}"))
            };
            assert_eq!(
                value, start,
                "vr {vr} {round}: instance {value}, XML start {start}"
            );
        }
        assert_eq!(inst.reset(), OK);
    }
}

/// No heap allocation on the doStep/get/set path of a linked FMU (and none on
/// fmi2GetDerivatives/SetContinuousStates/GetFMUstate into an existing
/// state). The test binary must install [`alloc::CountingAlloc`] as its
/// global allocator; link one FMU crate per test binary, they all export the
/// same C symbols.
pub fn assert_hot_path_does_not_allocate(fmu: crate::raw::RawFmu) {
    use crate::alloc::allocations;
    use crate::raw::{RawState, CS, ME, OK};
    // The counter sees allocations at all.
    let a0 = allocations();
    drop(std::hint::black_box(vec![1u8; 64]));
    assert_eq!(allocations(), a0 + 1);

    let inputs = fmu.vrs("input");
    let outputs = fmu.vrs("output");
    let u: Vec<f64> = inputs.iter().map(|&v| fmu.start(v).unwrap()).collect();
    let mut y = vec![0.0; outputs.len()];

    let cs = fmu.instantiate("noalloc", CS);
    assert_eq!(cs.setup_experiment(None, 0.0, None), OK);
    assert_eq!(cs.enter_initialization_mode(), OK);
    assert_eq!(cs.exit_initialization_mode(), OK);
    let mut s = RawState::null();
    assert_eq!(cs.get_fmu_state(Some(&mut s)), OK);
    // Warm up (lazy statics, first-call paths).
    for k in 0..10 {
        assert_eq!(cs.set_real(&inputs, &u), OK);
        assert_eq!(cs.do_step(k as f64 * 1e-3, 1e-3), OK);
        assert_eq!(cs.get_real(&outputs, &mut y), OK);
    }
    let before = allocations();
    for k in 10..2010 {
        assert_eq!(cs.set_real(&inputs, &u), OK);
        assert_eq!(cs.do_step(k as f64 * 1e-3, 1e-3), OK);
        assert_eq!(cs.get_real(&outputs, &mut y), OK);
        if k % 100 == 0 {
            assert_eq!(cs.get_fmu_state(Some(&mut s)), OK);
        }
    }
    let n = allocations() - before;
    assert_eq!(n, 0, "{n} heap allocations in 2000 Co-Simulation steps");
    assert_eq!(cs.free_fmu_state(Some(&mut s)), OK);

    let me = fmu.instantiate("noalloc-me", ME);
    assert_eq!(me.setup_experiment(None, 0.0, None), OK);
    assert_eq!(me.enter_initialization_mode(), OK);
    assert_eq!(me.exit_initialization_mode(), OK);
    assert_eq!(me.enter_continuous_time_mode(), OK);
    let nx = fmu.n_states;
    let (mut x, mut dx) = (vec![0.0; nx], vec![0.0; nx]);
    assert_eq!(me.get_derivatives(Some(&mut dx), nx), OK);
    let before = allocations();
    for k in 1..1000 {
        assert_eq!(me.get_continuous_states(Some(&mut x), nx), OK);
        assert_eq!(me.get_derivatives(Some(&mut dx), nx), OK);
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += 1e-4 * di;
        }
        assert_eq!(me.set_time(k as f64 * 1e-4), OK);
        assert_eq!(me.set_continuous_states(Some(&x), nx), OK);
        assert_eq!(me.set_real(&inputs, &u), OK);
        assert_eq!(me.get_real(&outputs, &mut y), OK);
    }
    let n = allocations() - before;
    assert_eq!(n, 0, "{n} heap allocations in 1000 Model Exchange steps");
}

/// ∂unknowns/∂knowns of a Model Exchange instance at its current states and
/// inputs by fmi2GetDirectionalDerivative, one call per known (seed 1):
/// `jacobian[j][i]` = ∂unknowns[i]/∂knowns[j].
pub fn directional_jacobian(
    inst: &crate::raw::RawInstance,
    unknowns: &[u32],
    knowns: &[u32],
) -> Vec<Vec<f64>> {
    knowns
        .iter()
        .map(|&known| {
            let mut column = vec![0.0; unknowns.len()];
            let status = inst.get_directional_derivative(
                Some(unknowns),
                unknowns.len(),
                Some(&[known]),
                1,
                Some(&[1.0]),
                Some(&mut column),
            );
            assert_eq!(
                status,
                crate::raw::OK,
                "known {known}: {:?}",
                inst.log.errors()
            );
            column
        })
        .collect()
}

/// The same Jacobian by central differences of fmi2GetReal (outputs and
/// state derivatives), each known moved by ±h, h = 1e-5 max(1, |x|): a
/// state through fmi2SetContinuousStates (`states` are the state value
/// references in state order; none in Co-Simulation), an input through
/// fmi2SetReal. The test's reference only; the FMU never differences.
pub fn finite_difference_jacobian(
    inst: &crate::raw::RawInstance,
    states: &[u32],
    unknowns: &[u32],
    knowns: &[u32],
) -> Vec<Vec<f64>> {
    use crate::raw::OK;
    let n = states.len();
    let mut x = vec![0.0; n];
    if n > 0 {
        assert_eq!(inst.get_continuous_states(Some(&mut x), n), OK);
    }
    let read = || {
        let mut y = vec![0.0; unknowns.len()];
        assert_eq!(
            inst.get_real(unknowns, &mut y),
            OK,
            "{:?}",
            inst.log.errors()
        );
        y
    };
    knowns
        .iter()
        .map(|&known| {
            let state = states.iter().position(|&s| s == known);
            let set = |value: f64| match state {
                Some(k) => {
                    let mut xs = x.clone();
                    xs[k] = value;
                    assert_eq!(inst.set_continuous_states(Some(&xs), n), OK);
                }
                None => assert_eq!(inst.set_real(&[known], &[value]), OK),
            };
            let value = match state {
                Some(k) => x[k],
                None => inst.real(known).expect("an input reads"),
            };
            let h = 1e-5 * value.abs().max(1.0);
            set(value + h);
            let up = read();
            set(value - h);
            let down = read();
            set(value);
            up.iter()
                .zip(&down)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect()
        })
        .collect()
}

/// A point of a Model Exchange instance: its continuous states and the
/// values of some inputs.
pub struct Point {
    pub states: Vec<f64>,
    pub inputs: Vec<(u32, f64)>,
}

/// Every output and state derivative of `M` (value references, table order).
pub fn unknowns<M: Model>() -> Vec<u32> {
    M::INFO
        .variables
        .iter()
        .filter(|v| v.causality == fmi_core::Causality::Output || v.derivative_of.is_some())
        .map(|v| v.value_reference)
        .collect()
}

/// At the instance's current point, every unknown of `M` ([`unknowns`])
/// over `knowns`: fmi2GetDirectionalDerivative (or fmi3's) equals the
/// central difference to `|dd − fd| ≤ 1e-6 |dd| + floor` (relative 1e-6;
/// `floor` is the differences' own error on entries that are 0), and what
/// ModelStructure does not list is exactly 0; of an FMI 3.0 instance, its
/// adjoint derivatives too ([`assert_adjoint_transposes`]). `states` as in
/// [`finite_difference_jacobian`]. Returns the directional Jacobian
/// (`[j][i]` = ∂unknowns[i]/∂knowns[j]) and the largest `|dd − fd| / |dd|`
/// over the entries with `|dd| ≥ 1e-3`.
pub fn assert_jacobian_matches<M: Model>(
    inst: &crate::raw::RawInstance,
    states: &[u32],
    knowns: &[u32],
    floor: f64,
    what: &str,
) -> (Vec<Vec<f64>>, f64) {
    let vars = M::INFO.variables;
    let unknown_vrs = unknowns::<M>();
    let row = |vr: u32| table::find::<M>(vr).expect("a row");
    let listed: Vec<Vec<u32>> = unknown_vrs
        .iter()
        .map(|&vr| {
            let rows = table::dependencies(vars, row(vr)).expect("resolved dependencies");
            rows.iter().map(|&i| vars[i].value_reference).collect()
        })
        .collect();
    let dd = directional_jacobian(inst, &unknown_vrs, knowns);
    let fd = finite_difference_jacobian(inst, states, &unknown_vrs, knowns);
    let mut worst = 0.0f64;
    for (j, &known) in knowns.iter().enumerate() {
        for (i, &unknown) in unknown_vrs.iter().enumerate() {
            let (d, f) = (dd[j][i], fd[j][i]);
            let name = row(unknown).name;
            let here = format!("{what}: d {name} / d vr {known}");
            assert!(
                (d - f).abs() <= 1e-6 * d.abs() + floor,
                "{here}: directional {d}, central difference {f}"
            );
            if !listed[i].contains(&known) {
                assert_eq!(d, 0.0, "{here}: not in ModelStructure but {d}");
            }
            if d.abs() >= 1e-3 {
                worst = worst.max((d - f).abs() / d.abs());
            }
        }
    }
    if inst.version() == crate::raw::Version::Fmi3 {
        assert_adjoint_transposes::<M>(inst, knowns, &dd);
    }
    (dd, worst)
}

/// The dependencies ModelStructure declares of another kind than
/// "dependent" hold the same value at every point of `jacobians` (each as
/// [`assert_jacobian_matches`] returns it over `knowns`): a constant or
/// fixed-parameter factor does not move.
pub fn assert_linear_kinds_hold<M: Model>(knowns: &[u32], jacobians: &[Vec<Vec<f64>>]) {
    use fmi_core::DependencyKind;
    let vars = M::INFO.variables;
    for (i, &vr) in unknowns::<M>().iter().enumerate() {
        let v = table::find::<M>(vr).expect("a row");
        for k in table::dependencies(vars, v).expect("resolved dependencies") {
            if table::dependency_kind(vars, v, k) == DependencyKind::Dependent {
                continue;
            }
            let Some(j) = knowns.iter().position(|&x| x == vars[k].value_reference) else {
                continue;
            };
            let first = jacobians[0][j][i];
            for (p, jac) in jacobians.iter().enumerate() {
                assert_eq!(
                    jac[j][i],
                    first,
                    "point {p}: d {} / d {} is declared {:?} but moves",
                    v.name,
                    vars[k].name,
                    table::dependency_kind(vars, v, k)
                );
            }
        }
    }
}

/// fmi3GetAdjointDerivative of an FMI 3.0 instance at its current point is
/// the transposed Jacobian `dd` ([`assert_jacobian_matches`], over
/// `knowns`) times the seed, for three seeds over every unknown of `M`, to
/// the rounding of the sum (2 ulp of the sum of the terms' magnitudes).
pub fn assert_adjoint_transposes<M: Model>(
    inst: &crate::raw::RawInstance,
    knowns: &[u32],
    dd: &[Vec<f64>],
) {
    let unknown_vrs = unknowns::<M>();
    for s in 0..3 {
        let seed: Vec<f64> = (0..unknown_vrs.len())
            .map(|i| ((i * 7 + s * 13) % 11) as f64 / 5.0 - 1.0)
            .collect();
        let mut adjoint = vec![f64::NAN; knowns.len()];
        let status = inst.get_adjoint_derivative(&unknown_vrs, knowns, &seed, &mut adjoint);
        assert_eq!(status, crate::raw::OK, "{:?}", inst.log.errors());
        for (j, column) in dd.iter().enumerate() {
            let terms = seed.iter().zip(column).map(|(w, d)| w * d);
            let (sum, magnitude) = terms.fold((0.0, 0.0), |(s, m), x: f64| (s + x, m + x.abs()));
            assert!(
                (adjoint[j] - sum).abs() <= 2.0 * f64::EPSILON * magnitude,
                "known vr {}: adjoint {} against the transposed directional {sum}",
                knowns[j],
                adjoint[j]
            );
        }
    }
}

/// At each point, every state derivative and output of `M` over every
/// continuous state and input of a Model Exchange instance:
/// [`assert_jacobian_matches`] (with FMI 3.0's adjoints) and
/// [`assert_linear_kinds_hold`]. `states`
/// are the state value references in state order. Returns the largest
/// relative difference.
pub fn assert_directional_derivatives_match<M: Model>(
    fmu: &crate::raw::RawFmu,
    states: &[u32],
    points: &[Point],
    floor: f64,
) -> f64 {
    use crate::raw::{ME, OK};
    let mut knowns = states.to_vec();
    knowns.extend(fmu.vrs("input"));
    let inst = fmu.instantiate("jacobian", ME);
    assert_eq!(inst.setup_experiment(None, 0.0, None), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), OK);
    assert_eq!(inst.enter_continuous_time_mode(), OK);
    let mut worst = 0.0f64;
    let mut jacobians = Vec::new();
    for (p, point) in points.iter().enumerate() {
        assert_eq!(
            inst.set_continuous_states(Some(&point.states), states.len()),
            OK
        );
        for &(vr, value) in &point.inputs {
            assert_eq!(inst.set_real(&[vr], &[value]), OK);
        }
        let (dd, w) =
            assert_jacobian_matches::<M>(&inst, states, &knowns, floor, &format!("point {p}"));
        worst = worst.max(w);
        jacobians.push(dd);
    }
    assert_linear_kinds_hold::<M>(&knowns, &jacobians);
    worst
}

/// The initial unknowns (value reference) of an XML with the value
/// references of the knowns its `dependencies` attribute lists, `None`
/// where it has none: FMI 2.0 `<InitialUnknowns>` (indices into
/// `ModelVariables`) or FMI 3.0 `<InitialUnknown>` (value references).
fn xml_initial_dependencies(xml: &str) -> Vec<(u32, Option<Vec<u32>>)> {
    let tags = |open: &str| -> Vec<&str> {
        xml.split('<')
            .filter(|t| t.starts_with(open))
            .collect::<Vec<_>>()
    };
    let vr = |t: &str| -> u32 { attr(t, "valueReference").unwrap().parse().unwrap() };
    if xml.contains("fmiVersion=\"2.0\"") {
        let vrs: Vec<u32> = tags("ScalarVariable ").into_iter().map(vr).collect();
        let section = xml
            .split("<InitialUnknowns>")
            .nth(1)
            .and_then(|s| s.split("</InitialUnknowns>").next())
            .unwrap_or("");
        let of_index = |i: &str| vrs[i.parse::<usize>().unwrap() - 1];
        section
            .split('<')
            .filter(|t| t.starts_with("Unknown "))
            .map(|t| {
                let deps = attr(t, "dependencies")
                    .map(|d| d.split_whitespace().map(of_index).collect::<Vec<_>>());
                (of_index(attr(t, "index").unwrap()), deps)
            })
            .collect()
    } else {
        tags("InitialUnknown ")
            .into_iter()
            .map(|t| {
                let deps = attr(t, "dependencies")
                    .map(|d| d.split_whitespace().map(|v| v.parse().unwrap()).collect());
                (vr(t), deps)
            })
            .collect()
    }
}

/// Both versions' XML of `M` state, for each initial unknown, the
/// dependencies its row declares (`initial_depends_on`, resolved to the
/// parameters and inputs they name), as value references in table order,
/// and no attribute where it declares none.
pub fn assert_initial_dependencies_in_xml<M: Model>() {
    let vars = M::INFO.variables;
    let expected: Vec<(u32, Option<Vec<u32>>)> = fmi_core::table::initial_unknowns(vars)
        .into_iter()
        .map(|i| {
            let deps = table::initial_dependencies(vars, &vars[i]).map(|d| {
                let mut rows = d.unwrap();
                rows.sort_unstable();
                rows.dedup();
                rows.iter().map(|&k| vars[k].value_reference).collect()
            });
            (vars[i].value_reference, deps)
        })
        .collect();
    assert!(
        expected.iter().any(|(_, d)| d.is_some()),
        "nothing declared"
    );
    for (version, xml) in [
        ("FMI 2.0", fmi2::model_description::<M>()),
        ("FMI 3.0", fmi3::model_description::<M>()),
    ] {
        // In table order: FMI 2.0's indices ordered by size, as the
        // standard wants, and FMI 3.0's value references alike.
        let got = xml_initial_dependencies(&xml);
        assert_eq!(
            got,
            expected,
            "{version} InitialUnknowns of {}",
            M::INFO.model_name
        );
    }
}

/// The values a known `v` (a parameter or an input) is moved to: ×1.1 +
/// 0.01 and +2 (a Real; e.g. across a branch such as |theta0| = pi/2), ±1
/// within its range (an Integer).
fn perturbations(v: &fmi_core::Variable, x: f64) -> Vec<f64> {
    match v.var_type {
        fmi_core::VarType::Real => vec![x * 1.1 + 0.01, x + 2.0],
        fmi_core::VarType::Integer => {
            let up = x + 1.0;
            vec![if v.max.is_some_and(|hi| up > hi) {
                x - 1.0
            } else {
                up
            }]
        }
    }
}

/// The declared InitialUnknowns dependencies of `M` are true, as
/// Initialization Mode sees them (a fresh model with the Real parameters
/// `starts` set by name, at start time `t0`, read before
/// `exit_initialization`): moved one at a time to each of its
/// [`perturbations`] (those `validate` accepts), every parameter and input
/// leaves each declared initial unknown bit for bit unchanged unless it is
/// among its dependencies, and each dependency changes it by at least one
/// of its moves; each known has a valid move.
pub fn assert_initial_dependencies_hold<M: Model>(starts: &[(&str, f64)], t0: f64) {
    use fmi_core::{Causality, VarType};
    let vars = M::INFO.variables;
    let declared: Vec<(usize, Vec<usize>)> = fmi_core::table::initial_unknowns(vars)
        .into_iter()
        .filter_map(|i| Some((i, table::initial_dependencies(vars, &vars[i])?.unwrap())))
        .collect();
    assert!(!declared.is_empty(), "nothing declared");
    let name = M::INFO.model_name;
    let fresh = || {
        let mut m = M::new();
        for &(start, x) in starts {
            let v = vars.iter().find(|v| v.name == start).expect("a variable");
            m.set_real(v.value_reference, x).unwrap();
        }
        m.set_time(t0);
        m
    };
    let read = |m: &mut M| -> Vec<f64> {
        declared
            .iter()
            .map(|&(i, _)| {
                m.get_real(vars[i].value_reference)
                    .unwrap_or_else(|e| panic!("{name}: {}: {e}", vars[i].name))
            })
            .collect()
    };
    let base = read(&mut fresh());
    for (k, known) in vars.iter().enumerate() {
        if !matches!(known.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let vr = known.value_reference;
        let x = {
            let mut m = fresh();
            match known.var_type {
                VarType::Real => m.get_real(vr).unwrap(),
                VarType::Integer => m.get_integer(vr).unwrap() as f64,
            }
        };
        let mut shown = vec![false; declared.len()];
        let mut valid = 0;
        for moved in perturbations(known, x) {
            let mut m = fresh();
            match known.var_type {
                VarType::Real => m.set_real(vr, moved).unwrap(),
                VarType::Integer => m.set_integer(vr, moved as i32).unwrap(),
            }
            if m.validate().is_err() {
                continue;
            }
            valid += 1;
            for (j, y) in read(&mut m).into_iter().enumerate() {
                let (i, deps) = &declared[j];
                let changed = y.to_bits() != base[j].to_bits();
                assert!(
                    !changed || deps.contains(&k),
                    "{name}: {} moved {x} -> {moved} changes {} ({} -> {y}), which does not declare it",
                    known.name,
                    vars[*i].name,
                    base[j]
                );
                shown[j] |= changed;
            }
        }
        assert!(
            valid > 0,
            "{name}: no valid move of {} from {x}",
            known.name
        );
        for (j, (i, deps)) in declared.iter().enumerate() {
            assert!(
                !deps.contains(&k) || shown[j],
                "{name}: {} declares {} but no move of it changes it",
                vars[*i].name,
                known.name
            );
        }
    }
}
