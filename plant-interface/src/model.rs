//! The `Model` of every plant FMU, written once over a physics of `heli`:
//! the plant interface's parameters, inputs and outputs, the continuous
//! states and their derivatives, the events, and the exact directional and
//! output derivatives. A plant FMU is its [`PlantFmu`] (the physics, the
//! model's identity, the variable table) and, for variables of its own,
//! its [`Extras`]. The state derivatives are looked up in the table's
//! derivative rows, whose order is the states'.

use std::cell::OnceCell;

use fmi_core::{
    spread_seed, DefaultExperiment, InputSource, Model, ModelError, ModelInfo, ValueReference,
    Variable,
};
use heli::integrator::time_eps;
use heli::plant::{Coordinates, Physics, PlantState, StageInputs};
use heli::{Dual64, Real};
use nalgebra::SVector;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::{attitude, inputs, outputs, parameters, Attitude};

/// A plant FMU: its physics, with `N` continuous states, and its identity.
pub trait PlantFmu<const N: usize>: 'static {
    type Physics: Coordinates<N> + Send + Serialize + DeserializeOwned + 'static;
    /// What it has beyond the plant interface ([`NoExtras`]: nothing).
    type Extras: Extras<Self::Physics>;
    /// Its identity and variable table (the plant interface's rows first).
    const INFO: ModelInfo;
}

/// The parameters of the plant FMU `F`.
type Params<F, const N: usize> = <<F as PlantFmu<N>>::Physics as Physics>::Params;
/// The inputs of the plant FMU `F`, over `T`.
type Inputs<F, const N: usize, T = f64> = <<F as PlantFmu<N>>::Physics as Physics>::Inputs<T>;

/// What a plant FMU has beyond the plant interface: variables of its own
/// (in its physics' parameters and inputs, or here) and state that is not
/// the physics' (the hi-fi plant's sensors). Each method defaults to none.
pub trait Extras<P: Physics>: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// At its start values, beside the physics `plant`.
    fn new(plant: &P) -> Self;
    /// Whether its parameters are consistent.
    fn validate(&self) -> Result<(), heli::HeliError> {
        Ok(())
    }
    /// The physics has (re)started at `t0`.
    fn start(&mut self, t0: f64, plant: &P) {
        let _ = (t0, plant);
    }
    /// A Co-Simulation step has ended at `t`.
    fn stepped(&mut self, t: f64, plant: &P) {
        let _ = (t, plant);
    }
    /// The state the plant interface's outputs report.
    #[inline(always)]
    fn measured<'a>(&'a self, plant: &'a P) -> &'a PlantState {
        plant.state().as_ref()
    }
    /// Its Real parameter or input `vr`.
    fn get_real(
        &self,
        params: &P::Params,
        inputs: &P::Inputs<f64>,
        vr: ValueReference,
    ) -> Option<f64> {
        let _ = (params, inputs, vr);
        None
    }
    /// Set its Real parameter or input `vr`; false if it has none.
    #[inline(always)]
    fn set_real(
        &mut self,
        params: &mut P::Params,
        inputs: &mut P::Inputs<f64>,
        vr: ValueReference,
        value: f64,
    ) -> bool {
        let _ = (params, inputs, vr, value);
        false
    }
    /// Its Integer parameter `vr`.
    fn get_integer(&self, params: &P::Params, vr: ValueReference) -> Option<i32> {
        let _ = (params, vr);
        None
    }
    /// Set its Integer parameter `vr`; `None` if it has none.
    fn set_integer(
        &mut self,
        params: &mut P::Params,
        vr: ValueReference,
        value: i32,
    ) -> Option<()> {
        let _ = (params, vr, value);
        None
    }
    /// Where its input `vr` is stored in `u` (the seed of a directional
    /// derivative).
    fn input_slot(u: &mut P::Inputs<f64>, vr: ValueReference) -> Option<&mut f64> {
        let _ = (u, vr);
        None
    }
    /// Its local or output `vr` at the state `x` with inputs `u`, over `f64`
    /// or a dual number.
    fn value<T: Real>(
        plant: &P,
        x: &P::State<T>,
        u: &P::Inputs<T>,
        vr: ValueReference,
    ) -> Option<T> {
        let _ = (plant, x, u, vr);
        None
    }
}

/// Nothing beyond the plant interface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NoExtras;

impl<P: Physics> Extras<P> for NoExtras {
    fn new(_plant: &P) -> Self {
        NoExtras
    }
}

/// The instance data of the plant FMU `F`: parameters, held inputs, the
/// physics, the extras.
#[derive(Serialize, Deserialize)]
#[serde(bound(
    serialize = "Params<F, N>: Serialize, Inputs<F, N>: Serialize",
    deserialize = "Params<F, N>: DeserializeOwned, Inputs<F, N>: DeserializeOwned"
))]
pub struct PlantModel<F: PlantFmu<N>, const N: usize> {
    params: Params<F, N>,
    inputs: Inputs<F, N>,
    plant: F::Physics,
    extras: F::Extras,
    /// The attitude quaternion of the continuous states.
    attitude: Attitude,
    /// Model Exchange time (Co-Simulation time is the layer's).
    time: f64,
    initialized: bool,
    /// The inputs' time derivatives of orders 1 and 2 at the current
    /// communication point (FMI 2.0 input derivatives), for the next step.
    input_rates: [Inputs<F, N>; 2],
    /// Some input derivative is not zero: the next step extrapolates.
    extrapolating: bool,
}

impl<F: PlantFmu<N>, const N: usize> Clone for PlantModel<F, N> {
    fn clone(&self) -> Self {
        PlantModel {
            params: self.params,
            inputs: self.inputs,
            plant: self.plant.clone(),
            extras: self.extras.clone(),
            attitude: self.attitude,
            time: self.time,
            initialized: self.initialized,
            input_rates: self.input_rates,
            extrapolating: self.extrapolating,
        }
    }

    /// Field by field, so that the extras reuse their buffers: saving an FMU
    /// state into an existing one does not allocate.
    fn clone_from(&mut self, source: &Self) {
        self.params = source.params;
        self.inputs = source.inputs;
        self.plant.clone_from(&source.plant);
        self.extras.clone_from(&source.extras);
        self.attitude = source.attitude;
        self.time = source.time;
        self.initialized = source.initialized;
        self.input_rates = source.input_rates;
        self.extrapolating = source.extrapolating;
    }
}

impl<F: PlantFmu<N>, const N: usize> PlantModel<F, N> {
    /// The value references of the continuous states, in state order.
    pub const STATES: [ValueReference; N] =
        fmi_core::table::state_value_references(F::INFO.variables);

    /// The value references of the Real inputs (those the extrapolation
    /// moves), resolved once at compile time.
    const REAL_INPUTS: ([ValueReference; 16], usize) =
        fmi_core::table::real_input_value_references(F::INFO.variables);

    /// Whether the parameters are consistent.
    fn validate_params(&self) -> Result<(), ModelError> {
        F::Physics::validate(&self.params).map_err(ModelError::from_display)?;
        self.extras.validate().map_err(ModelError::from_display)
    }

    /// The physics (re)started at `t0` from the parameters and inputs.
    fn start(&mut self, t0: f64) -> Result<(), ModelError> {
        self.validate_params()?;
        self.plant =
            F::Physics::start(self.params, t0, &self.inputs).map_err(ModelError::from_display)?;
        self.extras.start(t0, &self.plant);
        self.attitude.follow_r();
        Ok(())
    }

    /// Before initialisation the states follow the parameters and inputs.
    fn sync_initial_state(&mut self) -> Result<(), ModelError> {
        if !self.initialized {
            self.start(self.time)?;
        }
        Ok(())
    }

    /// The coordinates' rate at the current state and inputs.
    fn coordinate_rate(&self) -> SVector<f64, N> {
        let s = self.plant.state();
        let q = self.attitude.quaternion(&s.as_ref().r);
        F::Physics::coordinate_rate(s, &q, &self.plant.derivative(s, &self.inputs))
    }

    /// The value references of the state derivatives, in state order.
    const DERIVATIVES: [ValueReference; N] =
        fmi_core::table::derivative_value_references(F::INFO.variables);

    /// The state derivative `vr` of the coordinates' rate `rate`.
    fn derivative<T: Real>(rate: &SVector<T, N>, vr: ValueReference) -> Option<T> {
        let k = Self::DERIVATIVES.iter().position(|&d| d == vr)?;
        Some(rate[k])
    }

    /// Where the input `vr` is stored in `u`.
    fn input_slot(u: &mut Inputs<F, N>, vr: ValueReference) -> Option<&mut f64> {
        if inputs::contains(vr) {
            inputs::slot(u.as_mut(), vr)
        } else {
            F::Extras::input_slot(u, vr)
        }
    }

    /// The inputs `s` after the communication point: u + u' s + u'' s²/2
    /// of the inputs `u0` and their derivatives `rates`, into `u`.
    fn extrapolated(u0: &Inputs<F, N>, rates: &[Inputs<F, N>; 2], s: f64, u: &mut Inputs<F, N>) {
        let half_s2 = 0.5 * s * s;
        let (mut x0, [mut d1, mut d2]) = (*u0, *rates);
        let (real_inputs, n) = &Self::REAL_INPUTS;
        for &vr in &real_inputs[..*n] {
            let slots = (
                Self::input_slot(&mut x0, vr),
                Self::input_slot(&mut d1, vr),
                Self::input_slot(&mut d2, vr),
                Self::input_slot(u, vr),
            );
            if let (Some(x), Some(d1), Some(d2), Some(out)) = slots {
                *out = *x + *d1 * s + *d2 * half_s2;
            }
        }
    }

    /// After a step from `t` over `h` (or one failed: nothing changes).
    fn stepped(
        &mut self,
        t: f64,
        h: f64,
        result: Result<(), heli::HeliError>,
    ) -> Result<(), ModelError> {
        result.map_err(ModelError::from_display)?;
        self.extras.stepped(t + h, &self.plant);
        self.time = t + h;
        self.attitude.follow_r();
        Ok(())
    }

    fn unknown(vr: ValueReference) -> ModelError {
        ModelError::unknown(F::INFO.model_identifier, vr)
    }

    /// Parameters, inputs, derivatives, and outputs before initialisation.
    #[inline(never)]
    fn get_other_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        let (p, u) = (&self.params, &self.inputs);
        let set = parameters::get(p.as_ref(), vr)
            .or_else(|| inputs::get(u.as_ref(), vr))
            .or_else(|| self.extras.get_real(p, u, vr));
        if let Some(v) = set {
            return Ok(v);
        }
        self.sync_initial_state()?;
        let measured = self.extras.measured(&self.plant);
        if let Some(y) = outputs::get(measured, || self.plant.mass(), vr) {
            return Ok(y);
        }
        let s = self.plant.state();
        F::Extras::value(&self.plant, s, &self.inputs, vr)
            .or_else(|| attitude::get(&self.attitude.quaternion(&s.as_ref().r), vr))
            .or_else(|| Self::derivative(&self.coordinate_rate(), vr))
            .ok_or_else(|| Self::unknown(vr))
    }
}

impl<F: PlantFmu<N>, const N: usize> Model for PlantModel<F, N>
where
    Self: Send + Serialize + DeserializeOwned,
{
    const INFO: ModelInfo = F::INFO;
    const NUMBER_OF_STATES: usize = N;
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;
    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 1;
    const MAX_INPUT_DERIVATIVE_ORDER: i32 = 2;
    const INTERMEDIATE_INPUTS: bool = true;

    fn new() -> Self {
        let params = Params::<F, N>::default();
        let inputs = F::Physics::start_inputs();
        let plant = F::Physics::start(params, 0.0, &inputs).expect("default parameters are valid");
        PlantModel {
            params,
            inputs,
            extras: F::Extras::new(&plant),
            plant,
            attitude: Attitude::default(),
            time: 0.0,
            initialized: false,
            input_rates: [F::Physics::zero_inputs(); 2],
            extrapolating: false,
        }
    }

    // Inlined into the get loop: one jump table per output read.
    #[inline(always)]
    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        // The outputs, read every step, first and without the rest inlined.
        if self.initialized {
            let measured = self.extras.measured(&self.plant);
            if let Some(y) = outputs::get(measured, || self.plant.mass(), vr) {
                return Ok(y);
            }
        }
        self.get_other_real(vr)
    }

    // Inlined into the set loop: an input is one store.
    #[inline(always)]
    fn set_real(&mut self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        let (p, u) = (&mut self.params, &mut self.inputs);
        if crate::set(p.as_mut(), u.as_mut(), vr, value) || self.extras.set_real(p, u, vr, value) {
            Ok(())
        } else {
            Err(Self::unknown(vr))
        }
    }

    fn validate(&self) -> Result<(), ModelError> {
        self.validate_params()
    }

    fn get_integer(&mut self, vr: ValueReference) -> Result<i32, ModelError> {
        self.extras
            .get_integer(&self.params, vr)
            .ok_or_else(|| Self::unknown(vr))
    }

    fn set_integer(&mut self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        self.extras
            .set_integer(&mut self.params, vr, value)
            .ok_or_else(|| Self::unknown(vr))
    }

    fn exit_initialization(&mut self, t0: f64) -> Result<(), ModelError> {
        self.time = t0;
        self.start(t0)?;
        self.initialized = true;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        // A failed step leaves the plant as it was (the core's contract).
        if !self.extrapolating {
            let result = self.plant.do_step(t, h, &self.inputs);
            return self.stepped(t, h, result);
        }
        // The inputs over the step from their derivatives at t, which hold
        // for this step only: a master sets them anew.
        let (u0, rates) = (self.inputs, self.input_rates);
        let mut stages = Stages::<F::Physics, _>::new(*self.plant.params(), u0, t, |ts, u| {
            Self::extrapolated(&u0, &rates, ts - t, u)
        });
        let result = self.plant.step(t, h, &mut stages);
        self.input_rates = [F::Physics::zero_inputs(); 2];
        self.extrapolating = false;
        self.stepped(t, h, result)
    }

    fn do_step_intermediate(
        &mut self,
        t: f64,
        h: f64,
        source: &mut dyn InputSource,
    ) -> Result<(), ModelError> {
        // The master's inputs at the RK4 stage times after t (FMI 3.0
        // Intermediate Update Mode), asked once per time, in increasing
        // order; the values set last remain the inputs.
        let mut stages =
            Stages::<F::Physics, _>::new(*self.plant.params(), self.inputs, t, |ts, u| {
                source.inputs_at(ts, &mut |vrs, given| {
                    for (&vr, &x) in vrs.iter().zip(given) {
                        if let Some(slot) = Self::input_slot(u, vr) {
                            *slot = x;
                        }
                    }
                })
            });
        let result = self.plant.step(t, h, &mut stages);
        let last = stages.inputs;
        self.stepped(t, h, result)?;
        self.inputs = last;
        Ok(())
    }

    fn set_input_derivative(
        &mut self,
        vr: ValueReference,
        order: i32,
        value: f64,
    ) -> Result<(), ModelError> {
        let slot = Self::input_slot(&mut self.input_rates[order as usize - 1], vr)
            .ok_or_else(|| Self::unknown(vr))?;
        *slot = value;
        self.extrapolating |= value != 0.0;
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        let s = self.plant.state();
        let q = self.attitude.quaternion(&s.as_ref().r);
        x.copy_from_slice(F::Physics::coordinates(s, &q).as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let (state, q) = F::Physics::from_coordinates(&SVector::from_column_slice(x));
        self.attitude.set(q)?;
        *self.plant.state_mut() = state;
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        dx.copy_from_slice(self.coordinate_rate().as_slice());
        Ok(())
    }

    fn handle_events(&mut self, t: f64) {
        self.plant.handle_events(t);
    }

    fn next_time_event(&self) -> Option<f64> {
        self.plant.next_event()
    }

    /// The outputs' first time derivatives at the current state, inputs
    /// held: the directional derivative of the outputs along the states'
    /// own rate, exact (the true state's, as the directional derivatives'
    /// outputs are).
    fn output_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        debug_assert!(orders.iter().all(|&k| k == 1));
        let rate = self.coordinate_rate();
        self.directional_derivative(vrs, &Self::STATES, rate.as_slice(), out)
    }

    /// The outputs and state derivatives `unknowns` at the current state and
    /// inputs moving along `seed` over `knowns`: the physics evaluated once
    /// in dual numbers, whose derivative parts are the directional
    /// derivative (forward-mode automatic differentiation, exact). The
    /// outputs are the true state's (Model Exchange has no sensors; in
    /// Co-Simulation the knowns are inputs, on which no output depends).
    fn directional_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        self.sync_initial_state()?;
        let s = self.plant.state();
        let x = F::Physics::coordinates(s, &self.attitude.quaternion(&s.as_ref().r));
        let mut dx = SVector::<f64, N>::zeros();
        let mut du = F::Physics::zero_inputs();
        spread_seed::<Self, _>(
            knowns,
            seed,
            &Self::STATES,
            dx.as_mut_slice(),
            &mut du,
            Self::input_slot,
        )?;
        let (state, q) = F::Physics::from_coordinates(&x.zip_map(&dx, Dual64::new));
        let u = F::Physics::inputs_along(&self.inputs, &du);
        // The physics' rate only if a state derivative is asked for (the
        // outputs, all an output derivative asks for, are the state's).
        let rate = OnceCell::new();
        let rate = || {
            rate.get_or_init(|| {
                F::Physics::coordinate_rate(&state, &q, &self.plant.derivative(&state, &u))
            })
        };
        let mass = Dual64::from_re(self.plant.mass());
        for (&vr, o) in unknowns.iter().zip(out.iter_mut()) {
            let y = outputs::get(state.as_ref(), || mass, vr)
                .or_else(|| Self::derivative(rate(), vr))
                .or_else(|| F::Extras::value(&self.plant, &state, &u, vr))
                .ok_or_else(|| Self::unknown(vr))?;
            *o = y.eps;
        }
        Ok(())
    }
}

/// The inputs at the RK4 stage times of a step, for a plant with the
/// parameters `params`: `give` writes the inputs at a time into the ones it
/// is given (their extrapolation from the input derivatives, or the
/// master's intermediate update). Each time's are held once for the
/// physics and kept: a substep's two middle stages, and its end and the
/// next substep's start, share them.
struct Stages<P: Physics, G> {
    params: P::Params,
    inputs: P::Inputs<f64>,
    held: P::Held,
    time: f64,
    give: G,
}

impl<P: Physics, G: FnMut(f64, &mut P::Inputs<f64>)> Stages<P, G> {
    /// At the step's start `t`, where the inputs are `inputs`.
    fn new(params: P::Params, inputs: P::Inputs<f64>, t: f64, give: G) -> Self {
        Stages {
            held: P::hold(&params, &inputs),
            params,
            inputs,
            time: t,
            give,
        }
    }
}

impl<P: Physics, G: FnMut(f64, &mut P::Inputs<f64>)> StageInputs<P::Held> for Stages<P, G> {
    fn at(&mut self, t: f64) -> &P::Held {
        if (t - self.time).abs() > time_eps(t) {
            (self.give)(t, &mut self.inputs);
            self.held = P::hold(&self.params, &self.inputs);
            self.time = t;
        }
        &self.held
    }
}

/// The identity of a plant FMU named `model_name` (`model_identifier`)
/// with the table `variables`: HeliFMU's, flying the paper's scenario, the
/// ends of the plant's buses (the rows are checked against the bus contract
/// here, at compile time).
pub const fn plant_info(
    model_name: &'static str,
    model_identifier: &'static str,
    description: &'static str,
    variables: &'static [Variable],
) -> ModelInfo {
    heli_bus::check(variables, heli_bus::Side::Plant);
    let s = heli::sim::PAPER_SCENARIO;
    ModelInfo {
        model_name,
        model_identifier,
        description,
        author: "HeliFMU",
        version: env!("CARGO_PKG_VERSION"),
        variables,
        default_experiment: DefaultExperiment::new(s.start_time, s.stop_time, s.step, s.tolerance),
        terminals: &heli_bus::PLANT_TERMINALS,
    }
}

/// A plant FMU in one line: `Name(Physics, Extras; N) = Model(model name,
/// modelIdentifier, description, variable table)` declares the
/// [`PlantFmu`] `Name`, its model `Model` (a [`PlantModel`]) and the value
/// references `STATES` of its `N` continuous states, and exports `Model`
/// as FMI 2.0 and FMI 3.0 (the crate depends on `fmi2` and `fmi3`).
#[macro_export]
macro_rules! plant_fmu {
    (
        $(#[$meta:meta])*
        $fmu:ident($physics:ty, $extras:ty; $n:expr) =
            $model:ident($name:literal, $id:literal, $description:expr, $variables:expr $(,)?)
    ) => {
        $(#[$meta])*
        pub enum $fmu {}

        impl $crate::PlantFmu<{ $n }> for $fmu {
            type Physics = $physics;
            type Extras = $extras;
            const INFO: $crate::fmi_core::ModelInfo =
                $crate::plant_info($name, $id, $description, $variables);
        }

        /// The FMU's instance data: parameters, held inputs, the physics and
        /// its extras.
        pub type $model = $crate::PlantModel<$fmu, { $n }>;

        /// The value references of the continuous states, in state order.
        pub const STATES: [$crate::fmi_core::ValueReference; $n] = $model::STATES;

        ::fmi2::export_fmu!($model);
        ::fmi3::export_fmu!($model);
    };
}
