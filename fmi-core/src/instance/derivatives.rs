//! Co-Simulation at longer communication steps: the output derivatives a
//! model gives (FMI 2.0 fmi2GetRealOutputDerivatives, FMI 3.0
//! fmi3GetOutputDerivatives) and the input derivatives it takes (FMI 2.0
//! fmi2SetRealInputDerivatives), checked once here for both versions.

use super::Instance;
use crate::model::Model;
use crate::status::{Status, OK};
use crate::table;
use crate::variable::{Causality, ValueReference, VarType};

impl<M: Model> Instance<M> {
    /// Each of `vrs` a Real variable of `causality`, each of `orders` in
    /// `1..=max` (`limit` says where the limit comes from, for the messages).
    fn check_derivative_request(
        &self,
        f: &str,
        vrs: &[ValueReference],
        orders: &[i32],
        causality: Causality,
        max: i32,
        limit: &str,
    ) -> Result<(), Status> {
        for (&vr, &order) in vrs.iter().zip(orders) {
            let v = match table::lookup::<M>(vr) {
                Some(row) if row.var.var_type == VarType::Real => row.var,
                Some(row) => {
                    return Err(self.error(format_args!(
                        "{f}: value reference {vr} ('{}') is not a Real variable",
                        row.var.name
                    )))
                }
                None => return Err(self.error(format_args!("{f}: unknown value reference {vr}"))),
            };
            if v.causality != causality {
                return Err(self.error(format_args!(
                    "{f}: '{}' (vr {vr}) is not an {}",
                    v.name,
                    if causality == Causality::Input {
                        "input"
                    } else {
                        "output"
                    }
                )));
            }
            if !(1..=max).contains(&order) {
                return Err(self.error(format_args!(
                    "{f}: order {order} for '{}' (vr {vr}) is outside 1..={max} ({limit})",
                    v.name
                )));
            }
        }
        Ok(())
    }

    /// The `orders[i]`-th derivative of each output `vrs[i]` at the current
    /// time into `values`.
    pub fn get_output_derivatives(
        &mut self,
        f: &str,
        vrs: &[ValueReference],
        orders: &[i32],
        values: &mut [f64],
    ) -> Status {
        const ATTRIBUTE: &str = "maxOutputDerivativeOrder";
        if vrs.is_empty() {
            return OK;
        }
        let max = M::MAX_OUTPUT_DERIVATIVE_ORDER;
        if max == 0 {
            return self.error(format_args!("{f}: not supported ({ATTRIBUTE}=\"0\")"));
        }
        if let Err(s) = self.checked_once(
            |i| &mut i.checked_output_derivatives,
            vrs,
            orders,
            |i| i.check_derivative_request(f, vrs, orders, Causality::Output, max, ATTRIBUTE),
        ) {
            return s;
        }
        if let Err(e) = self.model.output_derivatives(vrs, orders, values) {
            return self.error(format_args!("{f}: {e}"));
        }
        match values.iter().position(|x| !x.is_finite()) {
            Some(i) => self.error(format_args!(
                "{f}: the derivative of order {} of vr {} is not finite ({})",
                orders[i], vrs[i], values[i]
            )),
            None => OK,
        }
    }

    /// The `orders[i]`-th derivative of each input `vrs[i]` at the current
    /// communication point, for the next step; the whole call is checked
    /// first, so a rejected one changes nothing.
    pub fn set_input_derivatives(
        &mut self,
        f: &str,
        vrs: &[ValueReference],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        const ATTRIBUTE: &str = "canInterpolateInputs";
        if vrs.is_empty() {
            return OK;
        }
        let max = M::MAX_INPUT_DERIVATIVE_ORDER;
        if max == 0 {
            return self.error(format_args!("{f}: not supported ({ATTRIBUTE}=\"false\")"));
        }
        let limit = "the input derivative orders this FMU extrapolates with";
        if let Err(s) = self.checked_once(
            |i| &mut i.checked_input_derivatives,
            vrs,
            orders,
            |i| i.check_derivative_request(f, vrs, orders, Causality::Input, max, limit),
        ) {
            return s;
        }
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            return self.error(format_args!(
                "{f}: the derivative of order {} of vr {} is not finite ({})",
                orders[i], vrs[i], values[i]
            ));
        }
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            if let Err(e) = self.model.set_input_derivative(vr, order, value) {
                return self.error(format_args!("{f}: {e}"));
            }
        }
        OK
    }
}
