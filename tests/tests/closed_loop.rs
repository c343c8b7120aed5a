//! Fly the default experiment with both FMUs through the `fmi` crate's
//! importer, coupled exactly as `heli::sim::run` couples the in-process
//! models, and compare the tracked outputs at every communication point.

mod support;

use fmi::fmi2::instance::{CoSimulation, Common};
use heli::sim::{run, SimConfig};
use heli::{ControllerParams, PlantParams};
use support::importer::{controller as ctl, import, plant};

/// p_x, p_y, p_z, T_m, T_t, a_s, b_s, e_R_norm, sigma_hat_x/y/z
const NAMES: [&str; 11] = [
    "p_x",
    "p_y",
    "p_z",
    "T_m",
    "T_t",
    "a_s",
    "b_s",
    "e_R_norm",
    "sigma_hat_x",
    "sigma_hat_y",
    "sigma_hat_z",
];

type Row = [f64; 11];

fn reference(config: &SimConfig) -> Vec<(f64, Row)> {
    let mut rows = Vec::new();
    run(
        PlantParams::default(),
        ControllerParams::default(),
        config,
        |s| {
            let c = &s.control;
            let p = s.plant.meas.p;
            rows.push((
                s.t,
                [
                    p[0],
                    p[1],
                    p[2],
                    c.t_m,
                    c.t_t,
                    c.a_s,
                    c.b_s,
                    c.e_r.norm(),
                    c.sigma_hat[0],
                    c.sigma_hat[1],
                    c.sigma_hat[2],
                ],
            ))
        },
    )
    .expect("heli::sim::run");
    rows
}

fn fmus(config: &SimConfig) -> Vec<(f64, Row)> {
    let plant_imp = import("HeliPlant");
    let ctl_imp = import("HeliController");
    let mut pl = plant_imp
        .instantiate_cs("plant", false, false)
        .expect("instantiate plant");
    let mut co = ctl_imp
        .instantiate_cs("controller", false, false)
        .expect("instantiate controller");
    let t0 = config.start_time;
    for fmu in [&mut pl, &mut co] {
        fmu.setup_experiment(None, t0, Some(config.stop_time))
            .expect("setup_experiment");
        fmu.enter_initialization_mode()
            .expect("enter_initialization_mode");
        fmu.exit_initialization_mode()
            .expect("exit_initialization_mode");
    }

    let n = ((config.stop_time - t0) / config.step).round() as usize;
    let mut rows = Vec::with_capacity(n + 1);
    let mut meas = [0.0; 18];
    let mut u = [0.0; 4];
    let mut extra = [0.0; 4];
    for k in 0..=n {
        let t = t0 + k as f64 * config.step;
        // plant outputs -> controller inputs
        pl.get_real(&plant::MEAS, &mut meas)
            .expect("plant get_real");
        co.set_real(&ctl::MEAS, &meas).expect("controller set_real");
        // controller outputs at t -> plant inputs
        co.get_real(&ctl::OUTPUTS, &mut u)
            .expect("controller get_real");
        co.get_real(
            &[
                ctl::E_R_NORM,
                ctl::SIGMA_HAT[0],
                ctl::SIGMA_HAT[1],
                ctl::SIGMA_HAT[2],
            ],
            &mut extra,
        )
        .expect("controller get_real");
        pl.set_real(&plant::INPUTS, &u).expect("plant set_real");
        rows.push((
            t,
            [
                meas[0], meas[1], meas[2], u[0], u[1], u[2], u[3], extra[0], extra[1], extra[2],
                extra[3],
            ],
        ));
        if k == n {
            break;
        }
        let h = t0 + (k + 1) as f64 * config.step - t;
        co.do_step(t, h, true).expect("controller do_step");
        pl.do_step(t, h, true).expect("plant do_step");
    }
    co.terminate().expect("controller terminate");
    pl.terminate().expect("plant terminate");
    rows
}

#[test]
fn fmus_match_in_process_simulation() {
    let config = SimConfig {
        output_every: 1,
        ..SimConfig::default()
    };
    assert_eq!(config.stop_time, 60.0);
    assert_eq!(config.step, 1e-3);

    let started = std::time::Instant::now();
    let expected = reference(&config);
    let t_ref = started.elapsed();
    let started = std::time::Instant::now();
    let got = fmus(&config);
    let t_fmu = started.elapsed();
    eprintln!(
        "in-process: {} samples in {t_ref:?}; FMUs: {} samples in {t_fmu:?}",
        expected.len(),
        got.len()
    );
    assert_eq!(expected.len(), 60_001);
    assert_eq!(got.len(), expected.len());

    let mut max_diff = [0.0f64; 11];
    let mut not_identical = [0usize; 11];
    for ((te, e), (tg, g)) in expected.iter().zip(&got) {
        assert_eq!(te.to_bits(), tg.to_bits(), "time grid");
        for i in 0..11 {
            assert!(g[i].is_finite(), "{} at t = {tg} not finite", NAMES[i]);
            max_diff[i] = max_diff[i].max((e[i] - g[i]).abs());
            if e[i].to_bits() != g[i].to_bits() {
                not_identical[i] += 1;
            }
        }
    }
    for i in 0..11 {
        eprintln!(
            "{:12} max |diff| = {:.3e}, samples not bit-identical: {}",
            NAMES[i], max_diff[i], not_identical[i]
        );
    }
    let (last_t, last) = got.last().unwrap();
    eprintln!("final t = {last_t}: {last:?}");
    for i in 0..11 {
        assert!(
            max_diff[i] <= 1e-9,
            "{}: max |diff| = {:e}",
            NAMES[i],
            max_diff[i]
        );
    }
}
