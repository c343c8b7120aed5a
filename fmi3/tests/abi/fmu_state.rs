//! FMU states: rollback and serialization.

use super::*;

#[test]
fn fmu_state_rollback_and_serialization_are_bit_exact() {
    let f = Fmu::stepping();
    assert_eq!(f.set(toy::U, 2.0), OK);
    assert_eq!(f.step(0.0, 0.3).0, OK);
    let mut state: fmi3FMUState = ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: every pointer is a live local of the size given.
    unsafe {
        assert_eq!(fmi3GetFMUState(f.c, &mut state), OK);
        assert_eq!(fmi3SerializedFMUStateSize(f.c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3SerializeFMUState(f.c, state, bytes.as_mut_ptr(), size),
            OK
        );
        let x = f.get(toy::X).1;
        assert_eq!(f.step(0.3, 0.3).0, OK);
        let x_later = f.get(toy::X).1;
        assert_eq!(fmi3SetFMUState(f.c, state), OK);
        assert_eq!(f.get(toy::X).1.to_bits(), x.to_bits());
        assert_eq!(f.step(0.3, 0.3).0, OK);
        assert_eq!(
            f.get(toy::X).1.to_bits(),
            x_later.to_bits(),
            "the same future"
        );
        // The bytes restore the same state into a second instance.
        let g = Fmu::stepping();
        let mut restored: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(fmi3SetFMUState(g.c, restored), OK);
        assert_eq!(g.get(toy::X).1.to_bits(), x.to_bits());
        bytes[size - 1] ^= 1;
        let mut bad: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size, &mut bad),
            ERR
        );
        assert!(g.log.last_error().contains("checksum"));
        assert_eq!(fmi3FreeFMUState(g.c, &mut restored), OK);
        assert_eq!(fmi3FreeFMUState(f.c, &mut state), OK);
        assert!(state.is_null());
    }
}
