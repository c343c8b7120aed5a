//! What every plant is, to its Co-Simulation step and to an FMU: the
//! [`Physics`] of a rigid body ([`PlantState`]) with states, parameters and
//! inputs of its own, and the [`Coordinates`] an outside solver integrates.
//! The step (RK4 substeps split at the time events, R re-orthonormalised
//! after each, a failed step undone) is written once, here.

use std::ops::{Add, Mul};

use nalgebra::SVector;

use crate::error::HeliError;
use crate::integrator::{self, Finite, Stepper};
use crate::params::PlantParams;
use crate::plant::{PlantInputs, PlantState};
use crate::real::{Dual64, Real};
use crate::so3::{self, Quaternion};

/// A plant: its parameters, inputs and continuous states (each holding the
/// plant interface's, [`PlantParams`], [`PlantInputs`], [`PlantState`]), the
/// right-hand side over any [`Real`], and its time events.
pub trait Physics: Clone {
    /// The parameters, validated when a plant is made.
    type Params: Copy + Default + AsRef<PlantParams> + AsMut<PlantParams>;
    /// The inputs, over `f64` or a dual number.
    type Inputs<T: Real>: Copy + AsRef<PlantInputs<T>> + AsMut<PlantInputs<T>>;
    /// The continuous states in the layout the right-hand side reads; RK4
    /// adds and scales them field by field.
    type State<T: Real>: Copy
        + AsRef<PlantState<T>>
        + AsMut<PlantState<T>>
        + Add<Output = Self::State<T>>
        + Mul<f64, Output = Self::State<T>>
        + Finite;
    /// What the right-hand side takes of the inputs of a stage: computed
    /// once a step while they are held (the paper plant's rotor loads).
    type Held;
    /// The discrete states the time events change (the mass drop, the gust).
    type Discrete: Copy;

    /// A plant at its initial state, after validating `params`; events at
    /// `t0` are applied. States that follow the inputs start at `u`.
    fn start(params: Self::Params, t0: f64, u: &Self::Inputs<f64>) -> Result<Self, HeliError>;
    fn validate(params: &Self::Params) -> Result<(), HeliError>;
    fn params(&self) -> &Self::Params;
    fn state(&self) -> &Self::State<f64>;
    fn state_mut(&mut self) -> &mut Self::State<f64>;
    fn discrete(&self) -> Self::Discrete;
    fn set_discrete(&mut self, discrete: Self::Discrete);
    /// The current mass (after the mass drop, if it has happened).
    fn mass(&self) -> f64;

    /// The states' time derivative at `x` with inputs `u`.
    fn derivative<T: Real>(&self, x: &Self::State<T>, u: &Self::Inputs<T>) -> Self::State<T>;
    /// What [`Physics::rate`] takes of the inputs `u` (of a plant with the
    /// parameters `params`).
    fn hold(params: &Self::Params, u: &Self::Inputs<f64>) -> Self::Held;
    /// [`Physics::derivative`] at `x` of the inputs `held` was made of.
    fn rate(&self, x: &Self::State<f64>, held: &Self::Held) -> Self::State<f64>;

    /// The next pending time event, if any.
    fn next_event(&self) -> Option<f64>;
    /// Apply every pending event at or before `t`.
    fn handle_events(&mut self, t: f64);

    /// The inputs' start values.
    fn start_inputs() -> Self::Inputs<f64>;
    /// All zero: the direction of a directional derivative before its
    /// entries are written.
    fn zero_inputs() -> Self::Inputs<f64>;
    /// `u` moving along `direction`: each entry the dual number (value, rate).
    fn inputs_along(u: &Self::Inputs<f64>, direction: &Self::Inputs<f64>) -> Self::Inputs<Dual64>;

    /// Co-Simulation step from `t` over `h`, the inputs `u` held.
    /// On error the plant is left as it was before the call.
    fn do_step(&mut self, t: f64, h: f64, u: &Self::Inputs<f64>) -> Result<(), HeliError> {
        let held = Self::hold(self.params(), u);
        self.step(t, h, &mut Held(held))
    }

    /// Co-Simulation step from `t` over `h`, each RK4 stage reading its
    /// inputs from `inputs`: RK4 substeps of at most `solver_step`, split at
    /// the time events, R re-orthonormalised after each.
    /// On error the plant is left as it was before the call.
    fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &mut impl StageInputs<Self::Held>,
    ) -> Result<(), HeliError> {
        let before = (*self.state(), self.discrete());
        let max_step = self.params().as_ref().solver_step;
        let mut stepper = PhysicsStepper {
            plant: &mut *self,
            inputs,
        };
        let mut result = integrator::advance(&mut stepper, t, h, max_step);
        if result.is_ok() && !self.state().is_finite() {
            result = Err(HeliError::NonFinite {
                what: "plant state",
            });
        }
        if result.is_err() {
            *self.state_mut() = before.0;
            self.set_discrete(before.1);
        }
        result
    }
}

/// The continuous states as an outside solver (Model Exchange) integrates
/// them: `N` coordinates, p, v, the attitude quaternion q (w, x, y, z) and ω
/// first (`crate::plant::PLANT_COORDINATES`), then the plant's own. R =
/// R(q/|q|) stays a rotation whatever the solver does to q, which R's nine
/// entries would not.
pub trait Coordinates<const N: usize>: Physics {
    /// The coordinates of `x`, its attitude given as the quaternion `q` (of
    /// its R).
    fn coordinates(x: &Self::State<f64>, q: &Quaternion) -> SVector<f64, N>;
    /// The state and its attitude quaternion at the coordinates `x`.
    fn from_coordinates<T: Real>(x: &SVector<T, N>) -> (Self::State<T>, Quaternion<T>);
    /// The rate of the coordinates at the state `x` with attitude `q`, from
    /// the state's derivative `rate`.
    fn coordinate_rate<T: Real>(
        x: &Self::State<T>,
        q: &Quaternion<T>,
        rate: &Self::State<T>,
    ) -> SVector<T, N>;
}

/// Where the RK4 stages of a step read their inputs, as [`Physics::rate`]
/// takes them: held over the step ([`Held`]), or given at each stage time
/// (extrapolated from input derivatives, or asked of a master).
pub trait StageInputs<H> {
    /// The inputs at the stage time `t`.
    fn at(&mut self, t: f64) -> &H;
}

/// Inputs held over a step: every stage reads the same.
pub struct Held<H>(pub H);

impl<H> StageInputs<H> for Held<H> {
    #[inline(always)]
    fn at(&mut self, _t: f64) -> &H {
        &self.0
    }
}

/// The substeps of [`Physics::step`].
struct PhysicsStepper<'a, P, S> {
    plant: &'a mut P,
    inputs: &'a mut S,
}

impl<P: Physics, S: StageInputs<P::Held>> Stepper for PhysicsStepper<'_, P, S> {
    type Error = HeliError;

    fn substep(&mut self, t: f64, dt: f64) -> Result<(), HeliError> {
        let plant = &*self.plant;
        let inputs = &mut *self.inputs;
        let mut next = integrator::rk4_step(t, dt, plant.state(), |ts, y| {
            Ok::<_, HeliError>(plant.rate(y, inputs.at(ts)))
        })?;
        let body = next.as_mut();
        body.r = so3::reorthonormalize(&body.r);
        *self.plant.state_mut() = next;
        Ok(())
    }

    fn next_event(&self) -> Option<f64> {
        self.plant.next_event()
    }

    fn handle_events(&mut self, t: f64) {
        self.plant.handle_events(t);
    }
}

/// `AsRef` and `AsMut` of the plant interface's part of a plant's type:
/// the field `$field` (`HiFiState<T> => PlantState<T>, body`), or the type
/// itself (`PlantState<T>`). `[generics]` first, `[]` for none.
macro_rules! interface_part {
    ([$($g:tt)*] $ty:ty) => {
        impl<$($g)*> AsRef<$ty> for $ty {
            #[inline(always)]
            fn as_ref(&self) -> &$ty {
                self
            }
        }
        impl<$($g)*> AsMut<$ty> for $ty {
            #[inline(always)]
            fn as_mut(&mut self) -> &mut $ty {
                self
            }
        }
    };
    ([$($g:tt)*] $ty:ty => $part:ty, $field:ident) => {
        impl<$($g)*> AsRef<$part> for $ty {
            #[inline(always)]
            fn as_ref(&self) -> &$part {
                &self.$field
            }
        }
        impl<$($g)*> AsMut<$part> for $ty {
            #[inline(always)]
            fn as_mut(&mut self) -> &mut $part {
                &mut self.$field
            }
        }
    };
}
pub(crate) use interface_part;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hifi::{HiFiInputs, HiFiParams, HiFiPlant};
    use crate::plant::Plant;

    /// Stage times a step asks its inputs for, and the held inputs it answers.
    struct Recorded<H> {
        held: H,
        times: Vec<f64>,
    }

    impl<H> StageInputs<H> for Recorded<H> {
        fn at(&mut self, t: f64) -> &H {
            self.times.push(t);
            &self.held
        }
    }

    /// Each RK4 substep reads its inputs at t, t + dt/2 (twice) and t + dt;
    /// with held inputs `step` is `do_step`, to the bit.
    fn stages_and_held<P: Physics>(plant: P, u: &P::Inputs<f64>)
    where
        P::State<f64>: PartialEq + std::fmt::Debug,
    {
        let (mut held, mut recorded) = (plant.clone(), plant);
        held.do_step(0.0, 2e-3, u).unwrap();
        let mut inputs = Recorded {
            held: P::hold(recorded.params(), u),
            times: vec![],
        };
        recorded.step(0.0, 2e-3, &mut inputs).unwrap();
        assert_eq!(held.state(), recorded.state());
        let dt = recorded.params().as_ref().solver_step;
        assert_eq!(dt, 1e-3);
        let expect: Vec<f64> = [0.0, dt]
            .iter()
            .flat_map(|&t| [t, t + 0.5 * dt, t + 0.5 * dt, t + dt])
            .collect();
        assert_eq!(inputs.times, expect);
    }

    /// A step that ends in a non-finite state is an error and leaves the
    /// plant, its discrete states too, as it was.
    fn failed_step_changes_nothing<P: Physics>(mut plant: P, mut u: P::Inputs<f64>)
    where
        P::State<f64>: PartialEq + std::fmt::Debug,
    {
        let before = *plant.state();
        u.as_mut().t_m = f64::NAN;
        let err = plant.do_step(0.0, 1.0, &u).unwrap_err();
        assert!(matches!(
            err,
            HeliError::NonFinite {
                what: "plant state"
            }
        ));
        assert_eq!(*plant.state(), before);
    }

    #[test]
    fn both_plants_step_through_the_one_stepper() {
        let params = PlantParams {
            mass_drop_time: 0.5,
            ..PlantParams::default()
        };
        let plant = Plant::new(params, 0.0).unwrap();
        stages_and_held(plant, &PlantInputs::default());
        failed_step_changes_nothing(plant, PlantInputs::default());
        let u = HiFiInputs::default();
        let hifi = HiFiPlant::new(HiFiParams::default(), 0.0, &u).unwrap();
        stages_and_held(hifi.clone(), &u);
        let mut dropped = hifi.clone();
        failed_step_changes_nothing(hifi, u);
        // The mass drop inside a failed step is undone with the state.
        dropped.params.plant.mass_drop_time = 0.5;
        let mut bad = u;
        bad.plant.t_m = f64::NAN;
        assert!(dropped.do_step(0.0, 1.0, &bad).is_err());
        assert!(!dropped.mass_dropped);
    }
}
