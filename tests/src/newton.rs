//! A Newton-coupled Co-Simulation master, as iterating masters (MasterSim's
//! NEWTON) couple the pair: per communication step [t, t + h] the inputs
//! held over the step are solved for so that they equal the outputs at its
//! end, z = Y(z), where Y(z) steps both FMUs from their FMU states at t
//! with the inputs z and reads the plant's outputs and the controller's
//! (its direct feedthrough at t + h, on its inputs z). Newton's method on
//! F(z) = z - Y(z), the Jacobian I - ∂Y/∂z by forward differences of each
//! FMU's step from its saved state (every input of each perturbed in turn,
//! R's entries included), built once a step. A strict master: any status
//! other than OK ends the run with the FMU's message.

use fmi_master::raw::{RawInstance, RawState};
use nalgebra::{DMatrix, DVector};

use crate::closed_loop::{check, grid, CoSimulation, Pair};
use crate::trajectory::Trajectory;

/// Iterations a step may take before the run fails.
const MAX_ITERATIONS: usize = 20;
/// Converged when every |F_i| ≤ this (1 + |z_i|).
const RESIDUAL: f64 = 1e-10;
/// The difference quotients' step, relative to max(1, |z_i|).
const PERTURBATION: f64 = 1e-7;

/// How the iterations went.
#[derive(Clone, Copy, Debug, Default)]
pub struct Iterations {
    pub steps: u64,
    /// Residual evaluations (each steps both FMUs once).
    pub evaluations: u64,
    /// The most evaluations one step took.
    pub most: usize,
    /// The largest scaled residual a step converged with.
    pub largest_residual: f64,
}

/// Both instances, coupled by Newton's method.
pub struct Newton<'a> {
    /// The instances, their coupling and the grid.
    cs: CoSimulation<'a>,
    saved: [RawState; 2],
    pub iterations: Iterations,
}

impl<'a> Newton<'a> {
    /// Both instantiated (Co-Simulation) and initialised for [start, stop].
    pub fn new(pair: &'a Pair, start: f64, stop: f64, h: f64) -> Result<Self, String> {
        Ok(Newton {
            cs: CoSimulation::new(pair, start, stop, h)?,
            saved: [RawState::null(), RawState::null()],
            iterations: Iterations::default(),
        })
    }

    /// An empty trajectory of this loop's columns.
    pub fn trajectory(&self) -> Trajectory {
        self.cs.trajectory()
    }

    /// Fly to the communication point `k_end`, recording every point (the
    /// outputs at t after the exchange at t) and the last.
    pub fn run(&mut self, k_end: u64, record: &mut Trajectory) -> Result<(), String> {
        while self.cs.k < k_end {
            let t = grid(self.cs.start, self.cs.h, self.cs.k);
            let h = grid(self.cs.start, self.cs.h, self.cs.k + 1) - t;
            self.cs
                .coupling
                .exchange(&self.cs.controller, &self.cs.plant)?;
            record.push(self.cs.coupling.row(t));
            self.step(t, h)
                .map_err(|e| format!("the Newton step from t = {t} s: {e}"))?;
            self.cs.k += 1;
        }
        self.cs
            .coupling
            .exchange(&self.cs.controller, &self.cs.plant)?;
        record.push(
            self.cs
                .coupling
                .row(grid(self.cs.start, self.cs.h, self.cs.k)),
        );
        Ok(())
    }

    /// The coupling over [t, t + h], starting from the exchange at t.
    fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let (nc, np) = (self.cs.coupling.uc.len(), self.cs.coupling.up.len());
        let mut z = DVector::from_iterator(
            nc + np,
            self.cs
                .coupling
                .uc
                .iter()
                .chain(&self.cs.coupling.up)
                .copied(),
        );
        for (inst, slot, name) in self.instances_and_states() {
            check(
                inst,
                inst.get_fmu_state(Some(slot)),
                name,
                "fmi2GetFMUstate",
            )?;
        }
        let mut jacobian: Option<DMatrix<f64>> = None;
        for iteration in 0..MAX_ITERATIONS {
            if iteration > 0 {
                self.restore(true, true)?;
            }
            let y = self.evaluate(t, h, &z, true, true)?;
            let f = &z - &y;
            let residual = f
                .iter()
                .zip(z.iter())
                .map(|(fi, zi)| fi.abs() / (1.0 + zi.abs()))
                .fold(0.0, f64::max);
            if residual <= RESIDUAL {
                let it = &mut self.iterations;
                it.steps += 1;
                it.evaluations += iteration as u64 + 1;
                it.most = it.most.max(iteration + 1);
                it.largest_residual = it.largest_residual.max(residual);
                return Ok(());
            }
            if jacobian.is_none() {
                jacobian = Some(self.jacobian(t, h, &z, &y)?);
            }
            let j = jacobian.as_ref().expect("just built");
            let dz = j
                .clone()
                .lu()
                .solve(&(-f))
                .ok_or("the coupling's Jacobian is singular")?;
            z += dz;
        }
        Err(format!(
            "no convergence to {RESIDUAL:e} in {MAX_ITERATIONS} iterations"
        ))
    }

    fn instances_and_states(&mut self) -> [(&RawInstance<'a>, &mut RawState, &'static str); 2] {
        let [sc, sp] = &mut self.saved;
        [
            (&self.cs.controller, sc, "controller"),
            (&self.cs.plant, sp, "plant"),
        ]
    }

    /// Back to the FMU states saved at t.
    fn restore(&self, controller: bool, plant: bool) -> Result<(), String> {
        let [sc, sp] = &self.saved;
        for (on, inst, state, name) in [
            (controller, &self.cs.controller, sc, "controller"),
            (plant, &self.cs.plant, sp, "plant"),
        ] {
            if on {
                check(
                    inst,
                    inst.set_fmu_state(Some(state)),
                    name,
                    "fmi2SetFMUstate",
                )?;
            }
        }
        Ok(())
    }

    /// Y(z): the controller and/or the plant stepped over [t, t + h] with
    /// the inputs z held, then the plant's outputs and the controller's
    /// outputs at t + h (the entries of the one not stepped are 0).
    fn evaluate(
        &mut self,
        t: f64,
        h: f64,
        z: &DVector<f64>,
        controller: bool,
        plant: bool,
    ) -> Result<DVector<f64>, String> {
        let cp = &mut self.cs.coupling;
        let (nc, np) = (cp.uc.len(), cp.up.len());
        let mut y = DVector::zeros(nc + np);
        let (c, p) = (&self.cs.controller, &self.cs.plant);
        if controller {
            cp.uc.copy_from_slice(z.rows(0, nc).as_slice());
            check(
                c,
                c.set_real(&cp.controller_inputs, &cp.uc),
                "controller",
                "fmi2SetReal",
            )?;
            check(c, c.do_step(t, h), "controller", "fmi2DoStep")?;
            let status = c.get_real(&cp.controller_outputs, &mut cp.yc);
            check(c, status, "controller", "fmi2GetReal")?;
            for (k, &i) in cp.from_controller.iter().enumerate() {
                y[nc + k] = cp.yc[i];
            }
        }
        if plant {
            cp.up.copy_from_slice(z.rows(nc, np).as_slice());
            check(
                p,
                p.set_real(&cp.plant_inputs, &cp.up),
                "plant",
                "fmi2SetReal",
            )?;
            check(p, p.do_step(t, h), "plant", "fmi2DoStep")?;
            let status = p.get_real(&cp.plant_outputs, &mut cp.yp);
            check(p, status, "plant", "fmi2GetReal")?;
            for (k, &i) in cp.from_plant.iter().enumerate() {
                y[k] = cp.yp[i];
            }
        }
        Ok(y)
    }

    /// I - ∂Y/∂z at z (where Y(z) = `y`): each input perturbed in turn and
    /// only its FMU stepped again from the saved state (the controller's
    /// inputs move the controller's outputs only, the plant's the plant's).
    fn jacobian(
        &mut self,
        t: f64,
        h: f64,
        z: &DVector<f64>,
        y: &DVector<f64>,
    ) -> Result<DMatrix<f64>, String> {
        let (nc, n) = (self.cs.coupling.uc.len(), z.len());
        let mut jacobian = DMatrix::identity(n, n);
        for i in 0..n {
            let on_controller = i < nc;
            let delta = PERTURBATION * z[i].abs().max(1.0);
            let mut moved = z.clone();
            moved[i] += delta;
            self.restore(on_controller, !on_controller)?;
            let y_moved = self.evaluate(t, h, &moved, on_controller, !on_controller)?;
            let rows = if on_controller { nc..n } else { 0..nc };
            for r in rows {
                jacobian[(r, i)] -= (y_moved[r] - y[r]) / delta;
            }
        }
        Ok(jacobian)
    }
}

impl Drop for Newton<'_> {
    fn drop(&mut self) {
        for (inst, slot, _) in self.instances_and_states() {
            if !slot.is_null() {
                inst.free_fmu_state(Some(slot));
            }
        }
    }
}
