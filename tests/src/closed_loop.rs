//! The closed loop of a packaged controller and plant as an FMI 2.0 master
//! couples them: each `.fmu` unpacked, the binary of the platform this
//! master runs on loaded with the archive's model description, every
//! controller input fed by the plant output of the same name and every plant
//! input by the controller output of the same name (the controller's
//! external reference inputs stay at their starts).
//!
//! Co-Simulation: exchange at t (plant outputs, then controller outputs,
//! which depend on its inputs), record, fmi2DoStep both, as `heli-cosim`
//! does. Model Exchange: the master integrates both FMUs' continuous states
//! with classical RK4 at the communication step, a step ending early at a
//! time event, the same code on every platform.

use std::path::Path;

use fmi_master::archive;
use fmi_master::raw::{InterfaceType, RawFmu, RawInstance, RawState, Status, Version, CS, ME, OK};
use fmi_master::sys2;

use crate::trajectory::Trajectory;

/// The plant inputs the controller must drive.
const ACTUATORS: [&str; 4] = ["T_m", "T_t", "a_s", "b_s"];
/// Bound on the rounds of one event iteration.
const MAX_EVENT_ITERATIONS: usize = 100;

/// A controller and a plant, loaded from their archives for one interface.
pub struct Pair {
    pub controller: RawFmu,
    pub plant: RawFmu,
}

impl Pair {
    /// From FMI 2.0 archives, or from FMI 3.0 ones (the only archives with
    /// an AArch64 Linux binary): their binary is flown through its FMI 2.0
    /// functions with the FMI 2.0 model description it carries (one binary
    /// serves both versions; build-fmu checks that description is the FMI
    /// 2.0 archive's).
    pub fn load(controller: &Path, plant: &Path, ty: InterfaceType) -> Result<Pair, String> {
        let load = |path: &Path| {
            let fmu = archive::unpack(path)?;
            if fmu.is_fmi3() {
                RawFmu::load(&fmu.binary(ty)?, Version::Fmi2)
            } else {
                fmu.load(ty)
            }
            .map_err(|e| format!("{}: {e}", path.display()))
        };
        Ok(Pair {
            controller: load(controller)?,
            plant: load(plant)?,
        })
    }
}

/// `Err` naming the call and the instance's logged errors unless `status`
/// is fmi2OK.
pub(crate) fn check(
    inst: &RawInstance<'_>,
    status: Status,
    who: &str,
    call: &str,
) -> Result<(), String> {
    if status == OK {
        Ok(())
    } else {
        Err(format!(
            "{who} {call} returned status {status}: {:?}",
            inst.log.errors()
        ))
    }
}

/// Value references and buffers of the exchange between the two.
pub(crate) struct Coupling {
    pub(crate) controller_outputs: Vec<u32>,
    pub(crate) plant_outputs: Vec<u32>,
    /// Controller inputs and the index in `plant_outputs` that feeds each.
    pub(crate) controller_inputs: Vec<u32>,
    pub(crate) from_plant: Vec<usize>,
    /// Plant inputs and the index in `controller_outputs` that feeds each.
    pub(crate) plant_inputs: Vec<u32>,
    pub(crate) from_controller: Vec<usize>,
    pub(crate) yc: Vec<f64>,
    pub(crate) yp: Vec<f64>,
    pub(crate) uc: Vec<f64>,
    pub(crate) up: Vec<f64>,
}

impl Coupling {
    pub(crate) fn new(pair: &Pair) -> Result<Coupling, String> {
        let (controller_inputs, from_plant, open) = pair.controller.connect_from(&pair.plant);
        let missing: Vec<&String> = open.iter().filter(|n| !n.contains("_ref_")).collect();
        if !missing.is_empty() {
            return Err(format!(
                "the plant has no output for the controller's {missing:?}"
            ));
        }
        let (plant_inputs, from_controller, open) = pair.plant.connect_from(&pair.controller);
        if let Some(a) = ACTUATORS.iter().find(|a| open.iter().any(|n| n == *a)) {
            return Err(format!("the controller has no output for the plant's {a}"));
        }
        let controller_outputs = pair.controller.vrs("output");
        let plant_outputs = pair.plant.vrs("output");
        Ok(Coupling {
            yc: vec![0.0; controller_outputs.len()],
            yp: vec![0.0; plant_outputs.len()],
            uc: vec![0.0; controller_inputs.len()],
            up: vec![0.0; plant_inputs.len()],
            controller_outputs,
            plant_outputs,
            controller_inputs,
            from_plant,
            plant_inputs,
            from_controller,
        })
    }

    /// Plant outputs to the controller, then controller outputs to the plant.
    pub(crate) fn exchange(
        &mut self,
        c: &RawInstance<'_>,
        p: &RawInstance<'_>,
    ) -> Result<(), String> {
        let status = p.get_real(&self.plant_outputs, &mut self.yp);
        check(p, status, "plant", "fmi2GetReal")?;
        for (u, &i) in self.uc.iter_mut().zip(&self.from_plant) {
            *u = self.yp[i];
        }
        let status = c.set_real(&self.controller_inputs, &self.uc);
        check(c, status, "controller", "fmi2SetReal")?;
        let status = c.get_real(&self.controller_outputs, &mut self.yc);
        check(c, status, "controller", "fmi2GetReal")?;
        for (u, &i) in self.up.iter_mut().zip(&self.from_controller) {
            *u = self.yc[i];
        }
        let status = p.set_real(&self.plant_inputs, &self.up);
        check(p, status, "plant", "fmi2SetReal")
    }

    /// t, every controller output, every plant output (after an exchange).
    pub(crate) fn row(&self, t: f64) -> Vec<f64> {
        std::iter::once(t)
            .chain(self.yc.iter().copied())
            .chain(self.yp.iter().copied())
            .collect()
    }
}

/// fmi2SetupExperiment for [start, stop] and initialisation mode for both,
/// with one exchange in it (the controller starts its filter from its
/// inputs).
pub(crate) fn initialise(
    c: &RawInstance<'_>,
    p: &RawInstance<'_>,
    coupling: &mut Coupling,
    start: f64,
    stop: f64,
) -> Result<(), String> {
    for (inst, name) in [(c, "controller"), (p, "plant")] {
        let status = inst.setup_experiment(None, start, Some(stop));
        check(inst, status, name, "fmi2SetupExperiment")?;
        let status = inst.enter_initialization_mode();
        check(inst, status, name, "fmi2EnterInitializationMode")?;
    }
    coupling.exchange(c, p)?;
    for (inst, name) in [(c, "controller"), (p, "plant")] {
        let status = inst.exit_initialization_mode();
        check(inst, status, name, "fmi2ExitInitializationMode")?;
    }
    Ok(())
}

/// The column names of a trajectory of `pair`: t, the controller's
/// outputs, the plant's outputs.
pub(crate) fn columns(pair: &Pair) -> Vec<String> {
    let outputs = |fmu: &RawFmu, prefix: &str| -> Vec<String> {
        fmu.variables
            .iter()
            .filter(|v| v.causality == "output")
            .map(|v| format!("{prefix}.{}", v.name))
            .collect()
    };
    std::iter::once("t".to_string())
        .chain(outputs(&pair.controller, "controller"))
        .chain(outputs(&pair.plant, "plant"))
        .collect()
}

/// Communication point `k` of the grid from `start` with step `h`
/// (computed from the index, so that both platforms meet the same times).
pub fn grid(start: f64, h: f64, k: u64) -> f64 {
    start + k as f64 * h
}

/// Both instances of a running Co-Simulation closed loop.
pub struct CoSimulation<'a> {
    pub(crate) controller: RawInstance<'a>,
    pub(crate) plant: RawInstance<'a>,
    pub(crate) coupling: Coupling,
    columns: Vec<String>,
    pub(crate) start: f64,
    pub(crate) h: f64,
    /// The next communication point's index.
    pub k: u64,
}

impl<'a> CoSimulation<'a> {
    /// Both instantiated and initialised for [start, stop].
    pub fn new(pair: &'a Pair, start: f64, stop: f64, h: f64) -> Result<Self, String> {
        let (c, p) = CoSimulation::instances(pair);
        let mut coupling = Coupling::new(pair)?;
        initialise(&c, &p, &mut coupling, start, stop)?;
        Ok(CoSimulation {
            controller: c,
            plant: p,
            coupling,
            columns: columns(pair),
            start,
            h,
            k: 0,
        })
    }

    fn instances(pair: &'a Pair) -> (RawInstance<'a>, RawInstance<'a>) {
        (
            pair.controller.instantiate("controller", CS),
            pair.plant.instantiate("plant", CS),
        )
    }

    /// Both freshly instantiated and set to the serialized FMU states
    /// `controller` and `plant` (as fmi2SerializeFMUstate wrote them), the
    /// next communication point the one the states were taken at.
    pub fn restore(
        pair: &'a Pair,
        start: f64,
        h: f64,
        controller: &[u8],
        plant: &[u8],
    ) -> Result<Self, String> {
        let (c, p) = CoSimulation::instances(pair);
        for (inst, bytes, name) in [(&c, controller, "controller"), (&p, plant, "plant")] {
            let mut state = RawState::null();
            let status = inst.de_serialize_fmu_state(Some(bytes), bytes.len(), Some(&mut state));
            check(inst, status, name, "fmi2DeSerializeFMUstate")?;
            check(
                inst,
                inst.set_fmu_state(Some(&state)),
                name,
                "fmi2SetFMUstate",
            )?;
            check(
                inst,
                inst.free_fmu_state(Some(&mut state)),
                name,
                "fmi2FreeFMUstate",
            )?;
        }
        let t = c
            .last_successful_time()
            .ok_or("the restored controller reports no last successful time")?;
        if p.last_successful_time() != Some(t) {
            return Err(format!(
                "the restored plant is at {:?}, the controller at {t}",
                p.last_successful_time()
            ));
        }
        let k = ((t - start) / h).round() as u64;
        if grid(start, h, k).to_bits() != t.to_bits() {
            return Err(format!(
                "the restored time {t} is no communication point of step {h}"
            ));
        }
        Ok(CoSimulation {
            controller: c,
            plant: p,
            coupling: Coupling::new(pair)?,
            columns: columns(pair),
            start,
            h,
            k,
        })
    }

    pub fn time(&self) -> f64 {
        grid(self.start, self.h, self.k)
    }

    /// fmi2SerializeFMUstate of the controller and of the plant now.
    pub fn serialize(&self) -> Result<(Vec<u8>, Vec<u8>), String> {
        let bytes = |inst: &RawInstance<'_>, name: &str| {
            inst.serialized_state().map_err(|status| {
                format!(
                    "{name}: serializing the FMU state returned status {status}: {:?}",
                    inst.log.errors()
                )
            })
        };
        Ok((
            bytes(&self.controller, "controller")?,
            bytes(&self.plant, "plant")?,
        ))
    }

    /// Fly up to the communication point `k_end`, recording every point
    /// from the current one to `k_end` (both included) if `record` is given.
    pub fn run(&mut self, k_end: u64, mut record: Option<&mut Trajectory>) -> Result<(), String> {
        let (c, p) = (&self.controller, &self.plant);
        while self.k < k_end {
            let t = grid(self.start, self.h, self.k);
            let h = grid(self.start, self.h, self.k + 1) - t;
            self.coupling.exchange(c, p)?;
            if let Some(r) = record.as_deref_mut() {
                r.push(self.coupling.row(t));
            }
            check(c, c.do_step(t, h), "controller", "fmi2DoStep")?;
            check(p, p.do_step(t, h), "plant", "fmi2DoStep")?;
            self.k += 1;
        }
        if let Some(r) = record {
            self.coupling.exchange(c, p)?;
            r.push(self.coupling.row(grid(self.start, self.h, self.k)));
        }
        Ok(())
    }

    /// An empty trajectory of this loop's columns.
    pub fn trajectory(&self) -> Trajectory {
        Trajectory::new(self.columns.clone())
    }
}

/// The continuous states of one Model Exchange instance.
struct States<'i, 'a> {
    inst: &'i RawInstance<'a>,
    name: &'static str,
    n: usize,
}

impl States<'_, '_> {
    fn set(&self, t: f64, x: &[f64]) -> Result<(), String> {
        check(self.inst, self.inst.set_time(t), self.name, "fmi2SetTime")?;
        let status = self.inst.set_continuous_states(Some(x), self.n);
        check(self.inst, status, self.name, "fmi2SetContinuousStates")
    }
    fn get(&self, x: &mut [f64]) -> Result<(), String> {
        let status = self.inst.get_continuous_states(Some(x), self.n);
        check(self.inst, status, self.name, "fmi2GetContinuousStates")
    }
    fn derivatives(&self, dx: &mut [f64]) -> Result<(), String> {
        let status = self.inst.get_derivatives(Some(dx), self.n);
        check(self.inst, status, self.name, "fmi2GetDerivatives")
    }
}

/// The Model Exchange closed loop over [start, stop] with RK4 steps of `h`,
/// recorded at every communication point (after the events there).
pub fn model_exchange(pair: &Pair, start: f64, stop: f64, h: f64) -> Result<Trajectory, String> {
    let c = pair.controller.instantiate("controller", ME);
    let p = pair.plant.instantiate("plant", ME);
    let mut coupling = Coupling::new(pair)?;
    initialise(&c, &p, &mut coupling, start, stop)?;
    let both = [(&c, "controller"), (&p, "plant")];
    let sc = States {
        inst: &c,
        name: "controller",
        n: pair.controller.n_states,
    };
    let sp = States {
        inst: &p,
        name: "plant",
        n: pair.plant.n_states,
    };
    let (nc, n) = (sc.n, sc.n + sp.n);

    // Event mode (after initialisation or an event) until both are settled;
    // the earliest next time event. Then back to continuous time, the
    // states as the events left them.
    let settle = |coupling: &mut Coupling, x: &mut [f64]| -> Result<f64, String> {
        let mut next = f64::INFINITY;
        for round in 0.. {
            if round == MAX_EVENT_ITERATIONS {
                return Err(format!(
                    "the event iteration did not settle in {MAX_EVENT_ITERATIONS} rounds"
                ));
            }
            let mut needed = false;
            next = f64::INFINITY;
            for (inst, name) in both {
                let mut info = sys2::fmi2EventInfo::default();
                check(
                    inst,
                    inst.new_discrete_states(Some(&mut info)),
                    name,
                    "fmi2NewDiscreteStates",
                )?;
                if info.terminateSimulation != 0 {
                    return Err(format!("{name} asked to terminate the simulation"));
                }
                needed |= info.newDiscreteStatesNeeded != 0;
                if info.nextEventTimeDefined != 0 {
                    next = next.min(info.nextEventTime);
                }
            }
            // Discrete changes of one may change the other's inputs.
            coupling.exchange(&c, &p)?;
            if !needed {
                break;
            }
        }
        for (inst, name) in both {
            check(
                inst,
                inst.enter_continuous_time_mode(),
                name,
                "fmi2EnterContinuousTimeMode",
            )?;
        }
        sc.get(&mut x[..nc])?;
        sp.get(&mut x[nc..])?;
        Ok(next)
    };
    // Time and states of both, then the exchange.
    let set_point = |coupling: &mut Coupling, t: f64, x: &[f64]| -> Result<(), String> {
        sc.set(t, &x[..nc])?;
        sp.set(t, &x[nc..])?;
        coupling.exchange(&c, &p)
    };
    let derivatives = |coupling: &mut Coupling, t: f64, x: &[f64], dx: &mut [f64]| {
        set_point(coupling, t, x)?;
        sc.derivatives(&mut dx[..nc])?;
        sp.derivatives(&mut dx[nc..])
    };

    let mut x = vec![0.0; n];
    let mut next_event = settle(&mut coupling, &mut x)?;
    let mut t = start;
    set_point(&mut coupling, t, &x)?;
    let mut trajectory = Trajectory::new(columns(pair));
    trajectory.push(coupling.row(t));
    let steps = ((stop - start) / h).round() as u64;
    // The stages of classical RK4 and the point each is taken at.
    let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut y = vec![0.0; n];
    let mut step = 0;
    while step < steps {
        let t_grid = grid(start, h, step + 1);
        // A time event this close to a communication point is at it.
        let eps = 1e-9 * t_grid.abs().max(1.0);
        let t_end = if next_event < t_grid - eps {
            next_event
        } else {
            t_grid
        };
        let dt = t_end - t;
        derivatives(&mut coupling, t, &x, &mut k1)?;
        for i in 0..n {
            y[i] = x[i] + 0.5 * dt * k1[i];
        }
        derivatives(&mut coupling, t + 0.5 * dt, &y, &mut k2)?;
        for i in 0..n {
            y[i] = x[i] + 0.5 * dt * k2[i];
        }
        derivatives(&mut coupling, t + 0.5 * dt, &y, &mut k3)?;
        for i in 0..n {
            y[i] = x[i] + dt * k3[i];
        }
        derivatives(&mut coupling, t_end, &y, &mut k4)?;
        for i in 0..n {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t = t_end;
        set_point(&mut coupling, t, &x)?;
        let mut step_event = false;
        for (inst, name) in both {
            let (mut enter, mut terminate) = (0, 0);
            let status = inst.completed_integrator_step(Some(&mut enter), Some(&mut terminate));
            check(inst, status, name, "fmi2CompletedIntegratorStep")?;
            if terminate != 0 {
                return Err(format!(
                    "{name} asked to terminate the simulation at t = {t}"
                ));
            }
            step_event |= enter != 0;
        }
        if step_event || next_event <= t + eps {
            for (inst, name) in both {
                check(inst, inst.enter_event_mode(), name, "fmi2EnterEventMode")?;
            }
            next_event = settle(&mut coupling, &mut x)?;
            if next_event <= t + eps {
                return Err(format!(
                    "an FMU asks for a time event at {next_event} again after handling it at {t}"
                ));
            }
            set_point(&mut coupling, t, &x)?;
        }
        if t_end == t_grid {
            step += 1;
            trajectory.push(coupling.row(t));
        }
    }
    Ok(trajectory)
}
