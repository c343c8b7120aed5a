//! FMU state, reset, threads and allocations: rollback and serialized states
//! bit-exact, instances share nothing, the hot path does not allocate.

use super::*;

#[test]
fn fmu_state_rollback_is_bit_exact() {
    let f = Fmu::ready(CS);
    assert_eq!(f.set(&[U], &[0.3]), OK);
    f.run(0.0, 50, 0.01);
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: `s` is a slot for a state of this instance.
    unsafe { assert_eq!(fmi2GetFMUstate(f.c, &mut s), OK) };
    assert!(!s.is_null());
    let first = f.run(0.5, 150, 0.01);
    // Overwrite-in-place on a second get, then roll back twice.
    let mut s2 = s;
    // SAFETY: as above.
    unsafe {
        assert_eq!(fmi2SetFMUstate(f.c, s), OK);
        assert_eq!(fmi2GetFMUstate(f.c, &mut s2), OK);
    }
    assert_eq!(s2, s);
    assert_eq!(f.run(0.5, 150, 0.01), first);
    // Rollback from the Error state.
    assert_eq!(f.set(&[U], &[FAIL_INPUT]), OK);
    assert_eq!(f.step(2.0, 0.01), ERR);
    assert_eq!(f.state(), State::Error);
    // SAFETY: as above.
    unsafe { assert_eq!(fmi2SetFMUstate(f.c, s), OK) };
    assert_eq!(f.state(), State::StepComplete);
    assert_eq!(f.run(0.5, 150, 0.01), first);

    // Serialize, deserialize into another instance, same trajectory.
    let mut size = 0;
    // SAFETY: `s` is a live state; buffers sized as reported.
    let bytes = unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(f.c, s, &mut size), OK);
        let mut b = vec![0 as c_char; size];
        assert_eq!(fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr(), 3), ERR);
        assert_eq!(fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr(), size), OK);
        b
    };
    assert_eq!(
        &bytes.iter().map(|&b| b as u8).collect::<Vec<_>>()[..8],
        b"HELIFMU1"
    );
    let g = Fmu::new(CS);
    let mut t: fmi2FMUstate = ptr::null_mut();
    // SAFETY: valid buffer and slot.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, bytes.as_ptr(), bytes.len(), &mut t),
            OK,
            "{:?}",
            g.log.all()
        );
        assert_eq!(fmi2SetFMUstate(g.c, t), OK);
    }
    assert_eq!(g.state(), State::StepComplete);
    assert_eq!(g.run(0.5, 150, 0.01), first);
    // SAFETY: free each state once with its instance.
    unsafe {
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), OK);
        assert!(s.is_null());
        assert_eq!(fmi2FreeFMUstate(g.c, &mut t), OK);
    }
}

#[test]
fn bad_serialized_states_are_rejected() {
    let f = Fmu::ready(CS);
    f.run(0.0, 3, 0.1);
    let mut s: fmi2FMUstate = ptr::null_mut();
    let mut size = 0;
    // SAFETY: slot and buffers sized as reported.
    let good: Vec<c_char> = unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut s), OK);
        assert_eq!(fmi2SerializedFMUstateSize(f.c, s, &mut size), OK);
        let mut b = vec![0 as c_char; size];
        assert_eq!(fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr(), size), OK);
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), OK);
        b
    };
    let try_de = |b: &[c_char]| {
        let mut t: fmi2FMUstate = ptr::null_mut();
        // SAFETY: valid buffer and slot.
        let st = unsafe { fmi2DeSerializeFMUstate(f.c, b.as_ptr(), b.len(), &mut t) };
        assert!(t.is_null());
        (st, f.log.last_error())
    };
    let mut cases: Vec<(Vec<c_char>, &str)> = vec![
        (good[..good.len() - 1].to_vec(), "truncated"),
        (good[..10].to_vec(), "truncated"),
        (vec![], "truncated"),
    ];
    let mut corrupted = good.clone();
    corrupted[40] ^= 0x10;
    cases.push((corrupted, "checksum"));
    let mut magic = good.clone();
    magic[0] = b'X' as c_char;
    cases.push((magic, "magic"));
    let mut version = good.clone();
    version[8] = 9;
    cases.push((version, "version 9"));
    let mut other = good.clone();
    other[12] ^= 1;
    cases.push((other, "another model"));
    for (b, why) in cases {
        let (st, msg) = try_de(&b);
        assert_eq!(st, ERR, "{why}");
        assert!(msg.contains(why), "{why}: {msg}");
    }
    // Padding after the checksum (a larger buffer) is accepted.
    let mut padded = good.clone();
    padded.extend_from_slice(&[0; 16]);
    let mut t: fmi2FMUstate = ptr::null_mut();
    // SAFETY: valid buffer and slot; the state is freed with its instance.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(f.c, padded.as_ptr(), padded.len(), &mut t),
            OK
        );
        assert_eq!(fmi2FreeFMUstate(f.c, &mut t), OK);
    }
    // A CS state does not fit an ME instance.
    let me = Fmu::new(ME);
    let mut t: fmi2FMUstate = ptr::null_mut();
    // SAFETY: valid buffer and slot.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(me.c, good.as_ptr(), good.len(), &mut t),
            ERR
        )
    };
    assert_eq!(f.state(), State::StepComplete);
}

#[test]
fn reset_gives_a_bit_identical_second_run() {
    let f = Fmu::ready(CS);
    assert_eq!(f.set(&[U, C], &[0.7, 0.2]), OK);
    let first = f.run(0.0, 300, 0.01);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2Terminate(f.c), OK);
        assert_eq!(fmi2Reset(f.c), OK);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.set(&[U, C], &[0.7, 0.2]), OK);
    assert_eq!(f.run(0.0, 300, 0.01), first);
    let mut n = 0;
    // SAFETY: one element each.
    unsafe { assert_eq!(fmi2GetInteger(f.c, &EVENTS, 1, &mut n), OK) };
    assert_eq!(n, 3);
}

#[test]
fn many_instances_in_threads_share_nothing() {
    let reference = {
        let f = Fmu::ready(CS);
        f.run(0.0, 500, 0.01)
    };
    let handles: Vec<_> = (0..8)
        .map(|i| {
            std::thread::spawn(move || {
                let f = Fmu::ready(CS);
                let other = Fmu::ready(CS);
                assert_eq!(other.set(&[U], &[i as f64]), OK);
                other.run(0.0, 10, 0.01);
                f.run(0.0, 500, 0.01)
            })
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), reference);
    }
}

#[test]
fn hot_path_does_not_allocate() {
    let f = Fmu::ready(CS);
    let vrs = [X, V, A, U, C];
    let mut out = [0.0; 5];
    let before = allocs();
    for i in 0..1000 {
        let t = i as f64 * 0.001;
        // SAFETY: arrays of the given lengths.
        unsafe {
            assert_eq!(
                fmi2SetReal(f.c, [U, C].as_ptr(), 2, [0.1, 0.3].as_ptr()),
                OK
            );
            assert_eq!(fmi2DoStep(f.c, t, 0.001, 1), OK);
            assert_eq!(fmi2GetReal(f.c, vrs.as_ptr(), 5, out.as_mut_ptr()), OK);
        }
    }
    let cs_allocs = allocs() - before;
    let me = in_state(ME, State::ContinuousTimeMode);
    let mut x = [0.0; 2];
    let mut dx = [0.0; 2];
    let before_me = allocs();
    for i in 0..1000 {
        // SAFETY: arrays of two elements.
        unsafe {
            assert_eq!(fmi2SetTime(me.c, i as f64 * 1e-3), OK);
            assert_eq!(fmi2GetContinuousStates(me.c, x.as_mut_ptr(), 2), OK);
            assert_eq!(fmi2SetContinuousStates(me.c, x.as_ptr(), 2), OK);
            assert_eq!(fmi2GetDerivatives(me.c, dx.as_mut_ptr(), 2), OK);
        }
    }
    let after = allocs();
    assert_eq!(cs_allocs, 0, "CS get/set/doStep allocated");
    assert_eq!(after - before_me, 0, "ME calls allocated");
}
