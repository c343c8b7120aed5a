//! Model Exchange: the calls of an ME instance.

use super::*;

#[test]
fn model_exchange_calls() {
    let f = Fmu::ready(ME);
    assert_eq!(f.state(), State::EventMode);
    let mut info = fmi2EventInfo {
        nextEventTimeDefined: 7,
        ..Default::default()
    };
    let mut x = [0.0; 2];
    let mut dx = [0.0; 2];
    let mut nom = [0.0; 2];
    // SAFETY: arrays of the stated lengths.
    unsafe {
        assert_eq!(fmi2NewDiscreteStates(f.c, &mut info), OK);
        assert_eq!(info.newDiscreteStatesNeeded, 0);
        assert_eq!(info.terminateSimulation, 0);
        assert_eq!(info.valuesOfContinuousStatesChanged, 0);
        assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (1, 1.0));
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(f.c, nom.as_mut_ptr(), 2),
            OK
        );
        assert_eq!(nom, [1.0, 1.0]);
        assert_eq!(fmi2EnterContinuousTimeMode(f.c), OK);
        assert_eq!(fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 2), OK);
        assert_eq!(x, [1.0, 1e-3]);
        assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 2), OK);
        assert_eq!(dx[0], 1e-3);
        assert_eq!(dx[1], (0.0 - 4.0 * 1.0 - 0.5 * 1e-3) / 80.442);
        // nx mismatch.
        assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 1), ERR);
        assert!(f.log.last_error().contains("nx is 1 but the model has 2"));
        assert_eq!(fmi2SetContinuousStates(f.c, x.as_ptr(), 3), ERR);
        assert_eq!(fmi2GetEventIndicators(f.c, ptr::null_mut(), 0), OK);
        assert_eq!(fmi2GetEventIndicators(f.c, x.as_mut_ptr(), 1), ERR);
        // Non-finite states rejected, nothing changed.
        assert_eq!(
            fmi2SetContinuousStates(f.c, [2.0, f64::NAN].as_ptr(), 2),
            ERR
        );
        assert_eq!(f.get(X), 1.0);
        // Integrate to the time event with explicit Euler.
        let h = 0.01;
        let mut t = 0.0;
        while t + h <= 1.0 + 1e-12 {
            assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 2), OK);
            x[0] += h * dx[0];
            x[1] += h * dx[1];
            t += h;
            assert_eq!(fmi2SetTime(f.c, t), OK);
            assert_eq!(fmi2SetContinuousStates(f.c, x.as_ptr(), 2), OK);
            let (mut e, mut term) = (1, 1);
            assert_eq!(fmi2CompletedIntegratorStep(f.c, 1, &mut e, &mut term), OK);
            assert_eq!((e, term), (0, 0));
        }
        assert_eq!(f.get(X), x[0]);
        assert_eq!(fmi2EnterEventMode(f.c), OK);
        assert_eq!(fmi2NewDiscreteStates(f.c, &mut info), OK);
        assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (1, 2.0));
        let mut n = 0;
        assert_eq!(fmi2GetInteger(f.c, &EVENTS, 1, &mut n), OK);
        assert_eq!(n, 1);
        assert_eq!(fmi2EnterContinuousTimeMode(f.c), OK);
        assert_eq!(fmi2Terminate(f.c), OK);
        assert_eq!(fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 2), OK);
    }
    // ME functions are not available to a CS instance, and vice versa.
    let cs = Fmu::new(CS);
    // SAFETY: array of two.
    unsafe {
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(cs.c, nom.as_mut_ptr(), 2),
            ERR
        )
    };
    assert!(cs.log.last_error().contains("CoSimulation"));
}
