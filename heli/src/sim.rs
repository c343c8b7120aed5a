//! The closed loop in-process, coupled exactly as a Co-Simulation master
//! couples the two FMUs: at each communication point t the plant outputs go
//! to the controller, the controller outputs at t go to the plant, then both
//! step over [t, t + h] with their inputs held.

use crate::controller::{ControlOutput, Controller, Measurement};
use crate::error::HeliError;
use crate::params::{ControllerParams, PlantParams};
use crate::plant::Physics;
use crate::plant::{Plant, PlantInputs};
use crate::trajectory::RefPoint;

/// One recorded communication point.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub t: f64,
    pub plant: PlantOutputs,
    pub control: ControlOutput,
}

/// The plant outputs recorded with a sample.
#[derive(Clone, Copy, Debug)]
pub struct PlantOutputs {
    pub meas: Measurement,
    pub mass: f64,
}

#[derive(Clone, Copy, Debug)]
pub struct SimConfig {
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    /// record every sample whose index is a multiple of this
    pub output_every: usize,
}

/// The paper's scenario (docs/model.md §5): its time span and communication step,
/// and the integration tolerance the FMUs suggest for it in Model Exchange.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    pub tolerance: f64,
}

/// 0–60 s at 1 ms.
pub const PAPER_SCENARIO: Scenario = Scenario {
    start_time: 0.0,
    stop_time: 60.0,
    step: 1e-3,
    tolerance: 1e-6,
};

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            start_time: PAPER_SCENARIO.start_time,
            stop_time: PAPER_SCENARIO.stop_time,
            step: PAPER_SCENARIO.step,
            output_every: 10,
        }
    }
}

/// The plant outputs as the controller's measurement.
pub fn measure(plant: &Plant) -> Measurement {
    Measurement {
        p: plant.state.p,
        v: plant.state.v,
        r: plant.state.r,
        omega: plant.state.omega,
    }
}

/// The controller outputs as the plant's inputs (external force/torque zero).
pub fn plant_inputs(out: &ControlOutput) -> PlantInputs {
    PlantInputs {
        t_m: out.t_m,
        t_t: out.t_t,
        a_s: out.a_s,
        b_s: out.b_s,
        ..PlantInputs::default()
    }
}

/// Fly the closed loop; `record` sees every `output_every`-th communication
/// point (and the last). Time points are `start + k h`, not accumulated.
pub fn run(
    plant_params: PlantParams,
    controller_params: ControllerParams,
    config: &SimConfig,
    mut record: impl FnMut(&Sample),
) -> Result<(), HeliError> {
    let t0 = config.start_time;
    let mut plant = Plant::new(plant_params, t0)?;
    let mut controller = Controller::new(controller_params, t0)?;
    let external = RefPoint::default();
    let n = ((config.stop_time - t0) / config.step).round() as usize;
    for k in 0..=n {
        let t = t0 + k as f64 * config.step;
        let meas = measure(&plant);
        let out = controller.evaluate(t, &meas, &external)?;
        if k % config.output_every.max(1) == 0 || k == n {
            record(&Sample {
                t,
                plant: PlantOutputs {
                    meas,
                    mass: plant.mass(),
                },
                control: out,
            });
        }
        if k == n {
            break;
        }
        let h = t0 + (k + 1) as f64 * config.step - t;
        let inputs = plant_inputs(&out);
        controller.do_step_from(t, h, &meas, &external, out.first_stage())?;
        plant.do_step(t, h, &inputs)?;
    }
    Ok(())
}

/// RMS and max of ‖p_e‖ over a time window.
#[derive(Clone, Copy, Debug, Default)]
pub struct ErrorStats {
    sum_sq: f64,
    count: usize,
    pub max: f64,
}

impl ErrorStats {
    fn add(&mut self, e: f64) {
        self.sum_sq += e * e;
        self.count += 1;
        self.max = self.max.max(e);
    }

    pub fn rms(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            (self.sum_sq / self.count as f64).sqrt()
        }
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// The figures `heli-sim` prints: peak ‖e_R‖, position error per phase,
/// σ̂ and flapping extremes.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    pub peak_e_r: f64,
    pub peak_e_r_after_1s: f64,
    pub peak_e_r_after_1s_time: f64,
    /// ‖p_e‖ over 15–30 s
    pub pos_15_30: ErrorStats,
    /// ‖p_e‖ over 45–60 s
    pub pos_45_60: ErrorStats,
    /// |p_e,z| over 45–60 s
    pub alt_45_60: ErrorStats,
    pub max_abs_sigma_hat: [f64; 3],
    pub max_abs_zeta_hat: [f64; 3],
    pub max_abs_a_s: f64,
    pub max_abs_b_s: f64,
    pub t_m_range: (f64, f64),
    pub samples: usize,
}

impl Summary {
    pub fn add(&mut self, s: &Sample) {
        let c = &s.control;
        let e_r = c.e_r.norm();
        self.peak_e_r = self.peak_e_r.max(e_r);
        if s.t >= 1.0 && e_r > self.peak_e_r_after_1s {
            self.peak_e_r_after_1s = e_r;
            self.peak_e_r_after_1s_time = s.t;
        }
        let pe = c.p_e.norm();
        if (15.0..=30.0).contains(&s.t) {
            self.pos_15_30.add(pe);
        }
        if (45.0..=60.0).contains(&s.t) {
            self.pos_45_60.add(pe);
            self.alt_45_60.add(c.p_e.z.abs());
        }
        for i in 0..3 {
            self.max_abs_sigma_hat[i] = self.max_abs_sigma_hat[i].max(c.sigma_hat[i].abs());
            self.max_abs_zeta_hat[i] = self.max_abs_zeta_hat[i].max(c.zeta_hat[i].abs());
        }
        self.max_abs_a_s = self.max_abs_a_s.max(c.a_s.abs());
        self.max_abs_b_s = self.max_abs_b_s.max(c.b_s.abs());
        if self.samples == 0 {
            self.t_m_range = (c.t_m, c.t_m);
        }
        self.t_m_range = (self.t_m_range.0.min(c.t_m), self.t_m_range.1.max(c.t_m));
        self.samples += 1;
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "peak ||e_R||            {:.4} (whole run)",
            self.peak_e_r
        )?;
        writeln!(
            f,
            "peak ||e_R|| after 1 s  {:.4} at t = {:.3} s",
            self.peak_e_r_after_1s, self.peak_e_r_after_1s_time
        )?;
        for (name, s) in [
            ("||p_e|| 15-30 s", &self.pos_15_30),
            ("||p_e|| 45-60 s", &self.pos_45_60),
            ("|p_e,z| 45-60 s", &self.alt_45_60),
        ] {
            if !s.is_empty() {
                writeln!(
                    f,
                    "{name}          RMS {:.4} m, max {:.4} m",
                    s.rms(),
                    s.max
                )?;
            }
        }
        let sg = self.max_abs_sigma_hat;
        let zt = self.max_abs_zeta_hat;
        writeln!(
            f,
            "max |sigma_hat|         {:.4} {:.4} {:.4}",
            sg[0], sg[1], sg[2]
        )?;
        writeln!(
            f,
            "max |zeta_hat|          {:.4} {:.4} {:.4}",
            zt[0], zt[1], zt[2]
        )?;
        writeln!(
            f,
            "max |a_s|, |b_s|        {:.5} rad, {:.5} rad",
            self.max_abs_a_s, self.max_abs_b_s
        )?;
        writeln!(
            f,
            "T_m range               {:.3} .. {:.3} N",
            self.t_m_range.0, self.t_m_range.1
        )
    }
}
