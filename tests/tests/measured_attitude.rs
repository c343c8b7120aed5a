//! The controller takes a measured R as it comes, through its C ABI
//! (`target/release/libheli_controller.so`): off SO(3) it uses the nearest
//! rotation, silently up to 1e-2 (a note in logInputs) and with a warning
//! once a run above; far from any rotation it returns fmi2Error with a
//! message naming the defect.

mod support;

use support::abi::*;

const R_VRS: [u32; 9] = [106, 107, 108, 109, 110, 111, 112, 113, 114];
/// T_m, T_t, a_s, b_s, e_R_norm, U.
const OUTPUTS: [u32; 8] = [200, 201, 202, 203, 213, 220, 221, 222];

type M3 = [[f64; 3]; 3];

fn mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn flat(r: &M3) -> Vec<f64> {
    r.iter().flatten().copied().collect()
}

fn outputs_at(inst: &RawInstance<'_>, r: &M3) -> (Status, [f64; 8]) {
    assert_eq!(inst.set_real(&R_VRS, &flat(r)), OK);
    let mut y = [f64::NAN; 8];
    let status = inst.get_real(&OUTPUTS, &mut y);
    (status, y)
}

/// A rotation: Rz(0.7) Ry(-0.15) Rx(0.2).
fn rotation() -> M3 {
    let (a, b, c) = (0.2f64, -0.15f64, 0.7f64);
    let rx = [
        [1.0, 0.0, 0.0],
        [0.0, a.cos(), -a.sin()],
        [0.0, a.sin(), a.cos()],
    ];
    let ry = [
        [b.cos(), 0.0, b.sin()],
        [0.0, 1.0, 0.0],
        [-b.sin(), 0.0, b.cos()],
    ];
    let rz = [
        [c.cos(), -c.sin(), 0.0],
        [c.sin(), c.cos(), 0.0],
        [0.0, 0.0, 1.0],
    ];
    mul(&rz, &mul(&ry, &rx))
}

#[test]
fn a_measured_r_near_a_rotation_gives_the_outputs_of_that_rotation() {
    for version in Version::ALL {
        let fmu = controller(version);
        let inst = hovering(&fmu);
        let r = rotation();
        let (status, reference) = outputs_at(&inst, &r);
        assert_eq!(status, OK);
        let s = [[0.3, -0.7, 0.2], [-0.7, 1.1, 0.5], [0.2, 0.5, -0.4]];
        for eps in [1e-8, 1e-6, 1e-4, 1e-3, 1e-2] {
            // R (I + εS), S symmetric: its polar factor, the nearest rotation, is R.
            let mut p = s;
            for (i, row) in p.iter_mut().enumerate() {
                for (j, x) in row.iter_mut().enumerate() {
                    *x = eps * *x + if i == j { 1.0 } else { 0.0 };
                }
            }
            let (status, y) = outputs_at(&inst, &mul(&r, &p));
            assert!(status == OK || status == WARNING, "{eps}: status {status}");
            for (a, b) in y.iter().zip(&reference) {
                assert!(
                    (a - b).abs() <= 1e-11 * b.abs().max(1.0),
                    "{eps}: {y:?} vs {reference:?}"
                );
            }
        }
    }
}

#[test]
fn a_projection_is_warned_about_once_and_what_is_near_no_rotation_refused() {
    for version in Version::ALL {
        let fmu = controller(version);
        let inst = hovering(&fmu);
        let r = rotation();
        assert_eq!(outputs_at(&inst, &r).0, OK);
        let mut tilted = r;
        // A master's difference quotient: silent.
        tilted[0][1] += 2e-4;
        assert_eq!(outputs_at(&inst, &tilted).0, OK);
        assert!(inst.log.all().is_empty(), "{:?}", inst.log.all());
        // Off by more than 1e-2: a warning.
        tilted[0][1] += 2e-2;
        assert_eq!(outputs_at(&inst, &tilted).0, WARNING);
        let all = inst.log.all();
        let warning = all.last().expect("a message");
        assert_eq!(warning.status, WARNING);
        assert_eq!(warning.category, "logStatusWarning");
        assert!(
            warning.text.contains("off SO(3) by max |R^T R - I| = ")
                && warning.text.contains("nearest rotation"),
            "{}",
            warning.text
        );
        // Once a run: the next projections are silent, a step is fine.
        tilted[1][0] -= 2e-2;
        assert_eq!(outputs_at(&inst, &tilted).0, OK);
        assert_eq!(inst.do_step(0.0, 1e-3), OK);
        assert_eq!(inst.log.all().len(), all.len());
        // Far from any rotation: an error naming the defect, the instance usable.
        let eye = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let twice = [[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]];
        let reflection = [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
        let singular = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]];
        for (m, named) in [
            (twice, "max |R^T R - I| = 3 > 1e-1"),
            ([[0.0; 3]; 3], "max |R^T R - I| = 1 > 1e-1"),
            (singular, "max |R^T R - I| = 1 > 1e-1"),
            (reflection, "det R = -1"),
        ] {
            assert_eq!(outputs_at(&inst, &m).0, ERROR, "{m:?}");
            let e = inst.log.errors().pop().unwrap_or_default();
            assert!(
                e.contains("the measured R is not a rotation") && e.contains(named),
                "{m:?}: {e}"
            );
        }
        assert_eq!(outputs_at(&inst, &eye).0, OK, "usable again");
    }
}
