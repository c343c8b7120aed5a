//! `pil-params VR=VALUE ...`: the parameter block the board takes (heli's
//! `ControllerParams`, postcard as its serde derive lays it out), printed in
//! hex: the controller FMU's start values with each given parameter set by
//! value reference through the FMU's own table, so the board flies what the
//! FMU flies with the same assignments. Exit 2 with the reason for an
//! unknown value reference, a value that is no number or parameters the
//! controller refuses.

use std::process::ExitCode;

use fmi_core::ValueReference;
use heli::{ControllerParams, ReferenceKind};
use heli_controller::{parameters, reference};

/// The longest block (the parameters are some fifty f64).
const MAX_BLOCK: usize = 1024;

fn block(args: impl Iterator<Item = String>) -> Result<Vec<u8>, String> {
    let mut params = ControllerParams::default();
    for arg in args {
        let (vr, value) = arg
            .split_once('=')
            .ok_or_else(|| format!("{arg:?} is not VR=VALUE"))?;
        let vr: ValueReference = vr
            .parse()
            .map_err(|_| format!("{arg}: {vr:?} is not a value reference"))?;
        let number = || {
            value
                .parse::<f64>()
                .map_err(|_| format!("{arg}: {value:?} is not a number"))
        };
        if let Some(slot) = parameters::slot(&mut params, vr) {
            *slot = number()?;
        } else if reference::ROWS.iter().any(|row| row.value_reference == vr) {
            let code = value
                .parse::<i32>()
                .map_err(|_| format!("{arg}: {value:?} is not an integer"))?;
            params.reference = ReferenceKind::from_code(code).map_err(|e| e.to_string())?;
        } else {
            return Err(format!(
                "{arg}: value reference {vr} is no parameter of HeliController"
            ));
        }
    }
    params.validate().map_err(|e| e.to_string())?;
    let mut buffer = [0u8; MAX_BLOCK];
    let used = postcard::to_slice(&params, &mut buffer).map_err(|e| e.to_string())?;
    Ok(used.to_vec())
}

fn main() -> ExitCode {
    match block(std::env::args().skip(1)) {
        Ok(bytes) => {
            let hex: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
            println!("{hex}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("pil-params: {e}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decoded(bytes: &[u8]) -> ControllerParams {
        postcard::from_bytes(bytes).expect("a block pil-params wrote")
    }

    #[test]
    fn no_assignment_is_the_fmus_start_values() {
        assert_eq!(
            decoded(&block(std::iter::empty()).unwrap()),
            ControllerParams::default()
        );
    }

    #[test]
    fn each_value_reference_sets_its_parameter() {
        // gamma_f (6), kappa_f_z (13), m (20), reference (50) = hover.
        let args = ["6=0.2", "13=5", "20=9.5", "50=2"].map(String::from);
        let p = decoded(&block(args.into_iter()).unwrap());
        assert_eq!(p.gains.gamma_f, 0.2);
        assert_eq!(p.gains.kappa_f.z, 5.0);
        assert_eq!(p.body.m, 9.5);
        assert_eq!(p.reference, ReferenceKind::Hover);
        assert_eq!(p.gains.k_p, ControllerParams::default().gains.k_p);
    }

    #[test]
    fn bad_assignments_are_refused_with_the_reason() {
        for (arg, says) in [
            ("200=1", "no parameter"),
            ("x=1", "not a value reference"),
            ("6=fast", "not a number"),
            ("50=7", "reference"),
            ("20=-1", "m"),
            ("6", "not VR=VALUE"),
        ] {
            let err = block([arg.to_string()].into_iter()).unwrap_err();
            assert!(err.contains(says), "{arg}: {err}");
        }
    }
}
