//! fmi2GetDirectionalDerivative of HeliPlantHiFi (default effects: flapping,
//! thrust lags and limits, drag): every state derivative and output over
//! every state and input equals a central difference of the FMU's own
//! derivatives and outputs, at hover and at 20 random points.

use fmi_master::raw::RawFmu;
use fmi_master::testkit::{self, Point};
use heli::hifi::Rng;
use heli_plant_hifi::{PlantHiFiModel, STATES};

/// Hover at the input starts (no air speed: the drag's |v| v at 0), then 20
/// random states and inputs inside the limits (the limits' kinks are not
/// differentiable).
fn points(fmu: &RawFmu) -> Vec<Point> {
    let mut hover = vec![
        5.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    hover.extend([0.0, 0.0, 80.442, 6.921]);
    let mut rng = Rng::new(29, 0);
    let ranges: Vec<(u32, f64, f64)> = [
        ("T_m", 60.0, 100.0),
        ("T_t", 4.0, 10.0),
        ("a_s", -0.2, 0.2),
        ("b_s", -0.2, 0.2),
        ("F_ext_x", -5.0, 5.0),
        ("F_ext_y", -5.0, 5.0),
        ("F_ext_z", -5.0, 5.0),
        ("tau_ext_x", -0.5, 0.5),
        ("tau_ext_y", -0.5, 0.5),
        ("tau_ext_z", -0.5, 0.5),
        ("wind_x", -8.0, 8.0),
        ("wind_y", -8.0, 8.0),
        ("wind_z", -3.0, 3.0),
    ]
    .iter()
    .map(|&(name, lo, hi)| (fmu.vr(name), lo, hi))
    .collect();
    assert_eq!(ranges.len(), fmu.vrs("input").len(), "every input");
    let random = (0..20).map(|_| {
        let mut states: Vec<f64> = (0..13).map(|_| rng.uniform_in(-3.0, 3.0)).collect();
        for q in &mut states[6..10] {
            *q = rng.uniform_in(-1.0, 1.0);
        }
        states.extend([
            rng.uniform_in(-0.3, 0.3),
            rng.uniform_in(-0.3, 0.3),
            rng.uniform_in(60.0, 100.0),
            rng.uniform_in(4.0, 10.0),
        ]);
        Point {
            states,
            inputs: ranges
                .iter()
                .map(|&(vr, lo, hi)| (vr, rng.uniform_in(lo, hi)))
                .collect(),
        }
    });
    std::iter::once(Point {
        states: hover,
        inputs: vec![],
    })
    .chain(random)
    .collect()
}

/// FMI 2.0 and 3.0 (which checks the adjoint too).
#[test]
fn directional_derivatives_equal_central_differences() {
    for fmu in [
        RawFmu::linked2(fmi_master::linked_fns2!(heli_plant_hifi)),
        RawFmu::linked3(fmi_master::linked_fns3!(heli_plant_hifi)),
    ] {
        let worst = testkit::assert_directional_derivatives_match::<PlantHiFiModel>(
            &fmu,
            &STATES,
            &points(&fmu),
            // At hover the air speed is 0, where the drag -½ρS|v|v is C¹ but
            // not C²: the exact derivative is 0, the central difference
            // up to ½ρS_y h/m = 1.6e-7.
            2e-7,
        );
        eprintln!("{:?}: largest relative difference {worst:e}", fmu.version());
    }
}
