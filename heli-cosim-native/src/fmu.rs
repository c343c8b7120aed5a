//! One FMU instance as the runner's fmpy instance holds it: its component
//! (instance handle) and the C functions fmpy loaded from its binary, typed
//! by the FMI headers (`fmi-sys`). Each call is checked as fmpy checks it: a
//! status above Warning fails, naming the function.

use std::collections::HashMap;
use std::ffi::c_void;

use fmi_sys::{fmi2, fmi3};

/// A call that returned a status above Warning: the FMI function and the
/// status (the runner raises fmpy's `FMICallException(function, status)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CallFailed {
    pub function: &'static str,
    pub status: i32,
}

pub type Call<T = ()> = Result<T, CallFailed>;

/// fmpy's check: OK and Warning pass (the codes are the same in both versions).
fn checked(function: &'static str, status: i32) -> Call {
    if status > 1 {
        Err(CallFailed { function, status })
    } else {
        Ok(())
    }
}

/// How an FMI 3.0 doStep ended besides its status (FMI 2.0: never stopped).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepEnd {
    pub terminate: bool,
    pub early_return: bool,
    pub last_time: f64,
}

macro_rules! functions {
    ($(#[$meta:meta])* $table:ident, $sys:ident { $($field:ident: $symbol:ident $ty:ident,)* }) => {
        $(#[$meta])*
        #[derive(Clone, Copy)]
        struct $table {
            $($field: $sys::$ty,)*
        }

        impl $table {
            /// The C functions' names, as the FMU's binary exports them.
            const SYMBOLS: &'static [&'static str] = &[$(stringify!($symbol),)*];

            /// The functions of `addresses` (symbol -> address); a missing
            /// one is None and fails when called.
            ///
            /// # Safety
            /// Each address must be the FMU's function of that name, alive
            /// while the table is used.
            unsafe fn from_addresses(addresses: &HashMap<String, usize>) -> $table {
                $table {
                    $(
                        // SAFETY: the header's type is an `Option` of an
                        // `extern "C"` function pointer, which has the layout
                        // of a nullable pointer; the caller vouches for the
                        // address (0 or absent: None).
                        $field: unsafe {
                            std::mem::transmute::<usize, $sys::$ty>(
                                addresses.get(stringify!($symbol)).copied().unwrap_or(0),
                            )
                        },
                    )*
                }
            }
        }
    };
}

functions!(
    /// The FMI 2.0 functions the native master calls.
    Fns2, fmi2 {
        get_real: fmi2GetReal fmi2GetRealTYPE,
        set_real: fmi2SetReal fmi2SetRealTYPE,
        do_step: fmi2DoStep fmi2DoStepTYPE,
        get_output_derivatives: fmi2GetRealOutputDerivatives fmi2GetRealOutputDerivativesTYPE,
        set_input_derivatives: fmi2SetRealInputDerivatives fmi2SetRealInputDerivativesTYPE,
        get_directional_derivative: fmi2GetDirectionalDerivative fmi2GetDirectionalDerivativeTYPE,
        set_time: fmi2SetTime fmi2SetTimeTYPE,
        set_continuous_states: fmi2SetContinuousStates fmi2SetContinuousStatesTYPE,
        get_derivatives: fmi2GetDerivatives fmi2GetDerivativesTYPE,
    }
);

functions!(
    /// The FMI 3.0 functions the native master calls.
    Fns3, fmi3 {
        get_float64: fmi3GetFloat64 fmi3GetFloat64TYPE,
        set_float64: fmi3SetFloat64 fmi3SetFloat64TYPE,
        do_step: fmi3DoStep fmi3DoStepTYPE,
        get_output_derivatives: fmi3GetOutputDerivatives fmi3GetOutputDerivativesTYPE,
        get_directional_derivative: fmi3GetDirectionalDerivative fmi3GetDirectionalDerivativeTYPE,
        set_time: fmi3SetTime fmi3SetTimeTYPE,
        set_continuous_states: fmi3SetContinuousStates fmi3SetContinuousStatesTYPE,
        get_derivatives: fmi3GetContinuousStateDerivatives fmi3GetContinuousStateDerivativesTYPE,
    }
);

#[derive(Clone, Copy)]
enum Table {
    Fmi2(Fns2),
    Fmi3(Fns3),
}

/// One instance: its handle and its version's functions.
pub struct Fmu {
    component: *mut c_void,
    table: Table,
}

/// A function fmpy did not load (or the runner did not pass): the call fails
/// as an FMU's Error would, never a null call.
const MISSING: i32 = 3;

/// Calls the function `$f` of the table with `$args`, or reports it missing.
macro_rules! call {
    ($name:expr, $f:expr, $($args:expr),*) => {
        match $f {
            // SAFETY: the function is the FMU's (`Fmu::new`), called with its
            // own component and arguments that hold what the header's
            // signature asks for (each caller below: value references and
            // values of the lengths passed).
            Some(f) => checked($name, unsafe { f($($args),*) } as i32),
            None => Err(CallFailed { function: $name, status: MISSING }),
        }
    };
}

/// The names of the C functions the native master calls on an instance of
/// FMI version `version` (2 or 3; None: another), for the runner to pass
/// their addresses.
pub fn symbols(version: u8) -> Option<&'static [&'static str]> {
    match version {
        2 => Some(Fns2::SYMBOLS),
        3 => Some(Fns3::SYMBOLS),
        _ => None,
    }
}

impl Fmu {
    /// The instance `component` of FMI version `version` (2 or 3) with the
    /// functions of `addresses` (symbol -> address).
    ///
    /// # Safety
    /// `component` must be a live instance of that FMU, and each address its
    /// function of that name, both alive while the `Fmu` is used.
    pub unsafe fn new(
        version: u8,
        component: usize,
        addresses: &HashMap<String, usize>,
    ) -> Option<Fmu> {
        let table = match version {
            // SAFETY: forwarded from the caller.
            2 => Table::Fmi2(unsafe { Fns2::from_addresses(addresses) }),
            // SAFETY: forwarded from the caller.
            3 => Table::Fmi3(unsafe { Fns3::from_addresses(addresses) }),
            _ => return None,
        };
        Some(Fmu {
            component: component as *mut c_void,
            table,
        })
    }

    pub fn is_fmi3(&self) -> bool {
        matches!(self.table, Table::Fmi3(_))
    }

    /// fmi2GetReal / fmi3GetFloat64 of `vrs` into `values` (as long).
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Call {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n, v, x) = (self.component, vrs.len(), vrs.as_ptr(), values.as_mut_ptr());
        match self.table {
            Table::Fmi2(f) => call!("fmi2GetReal", f.get_real, c, v, n, x),
            Table::Fmi3(f) => call!("fmi3GetFloat64", f.get_float64, c, v, n, x, n),
        }
    }

    /// fmi2SetReal / fmi3SetFloat64 of `vrs` from `values` (as long).
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Call {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n, v, x) = (self.component, vrs.len(), vrs.as_ptr(), values.as_ptr());
        match self.table {
            Table::Fmi2(f) => call!("fmi2SetReal", f.set_real, c, v, n, x),
            Table::Fmi3(f) => call!("fmi3SetFloat64", f.set_float64, c, v, n, x, n),
        }
    }

    /// The derivative of order `orders[i]` of output `vrs[i]` into `values[i]`
    /// (fmi2GetRealOutputDerivatives / fmi3GetOutputDerivatives).
    pub fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> Call {
        let (c, v, n, o) = self.with_orders(vrs, orders, values.len());
        let x = values.as_mut_ptr();
        match self.table {
            Table::Fmi2(f) => call!(
                "fmi2GetRealOutputDerivatives",
                f.get_output_derivatives,
                c,
                v,
                n,
                o,
                x
            ),
            Table::Fmi3(f) => call!(
                "fmi3GetOutputDerivatives",
                f.get_output_derivatives,
                c,
                v,
                n,
                o,
                x,
                n
            ),
        }
    }

    /// `values[i]` as the derivative of order `orders[i]` of input `vrs[i]`
    /// (fmi2SetRealInputDerivatives; FMI 3.0 has none: the plan never asks).
    pub fn set_input_derivatives(&self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Call {
        let (c, v, n, o) = self.with_orders(vrs, orders, values.len());
        let x = values.as_ptr();
        match self.table {
            Table::Fmi2(f) => call!(
                "fmi2SetRealInputDerivatives",
                f.set_input_derivatives,
                c,
                v,
                n,
                o,
                x
            ),
            Table::Fmi3(_) => Err(CallFailed {
                function: "fmi3SetInputDerivatives",
                status: MISSING,
            }),
        }
    }

    /// The directional derivative of the outputs `unknowns` along `seed`
    /// over the inputs `knowns`, into `values` (one per unknown).
    pub fn get_directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        values: &mut [f64],
    ) -> Call {
        debug_assert!(knowns.len() == seed.len() && unknowns.len() == values.len());
        let c = self.component;
        let (u, nu, k, nk) = (
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
        );
        let (s, x) = (seed.as_ptr(), values.as_mut_ptr());
        match self.table {
            Table::Fmi2(f) => call!(
                "fmi2GetDirectionalDerivative",
                f.get_directional_derivative,
                c,
                u,
                nu,
                k,
                nk,
                s,
                x
            ),
            Table::Fmi3(f) => call!(
                "fmi3GetDirectionalDerivative",
                f.get_directional_derivative,
                c,
                u,
                nu,
                k,
                nk,
                s,
                nk,
                x,
                nu
            ),
        }
    }

    /// The component, value references, count and orders of a derivative call.
    fn with_orders(
        &self,
        vrs: &[u32],
        orders: &[i32],
        n_values: usize,
    ) -> (*mut c_void, *const u32, usize, *const i32) {
        debug_assert!(vrs.len() == orders.len() && vrs.len() == n_values);
        (self.component, vrs.as_ptr(), vrs.len(), orders.as_ptr())
    }

    /// doStep from `t` by `h`, noSetFMUStatePriorToCurrentPoint = true (as fmpy calls it).
    pub fn do_step(&self, t: f64, h: f64) -> Call<StepEnd> {
        let c = self.component;
        match self.table {
            Table::Fmi2(f) => {
                call!("fmi2DoStep", f.do_step, c, t, h, 1).map(|()| StepEnd::default())
            }
            Table::Fmi3(f) => {
                let (mut event, mut end) = (false, StepEnd::default());
                let (e, te, er, lt) = (
                    &mut event as *mut bool,
                    &mut end.terminate as *mut bool,
                    &mut end.early_return as *mut bool,
                    &mut end.last_time as *mut f64,
                );
                call!("fmi3DoStep", f.do_step, c, t, h, true, e, te, er, lt).map(|()| end)
            }
        }
    }

    pub fn set_time(&self, t: f64) -> Call {
        let c = self.component;
        match self.table {
            Table::Fmi2(f) => call!("fmi2SetTime", f.set_time, c, t),
            Table::Fmi3(f) => call!("fmi3SetTime", f.set_time, c, t),
        }
    }

    pub fn set_continuous_states(&self, x: &[f64]) -> Call {
        let (c, p, n) = (self.component, x.as_ptr(), x.len());
        match self.table {
            Table::Fmi2(f) => call!("fmi2SetContinuousStates", f.set_continuous_states, c, p, n),
            Table::Fmi3(f) => call!("fmi3SetContinuousStates", f.set_continuous_states, c, p, n),
        }
    }

    /// fmi2GetDerivatives / fmi3GetContinuousStateDerivatives into `dx`.
    pub fn get_derivatives(&self, dx: &mut [f64]) -> Call {
        let (c, p, n) = (self.component, dx.as_mut_ptr(), dx.len());
        match self.table {
            Table::Fmi2(f) => call!("fmi2GetDerivatives", f.get_derivatives, c, p, n),
            Table::Fmi3(f) => call!(
                "fmi3GetContinuousStateDerivatives",
                f.get_derivatives,
                c,
                p,
                n
            ),
        }
    }
}
