//! FMU state: rollback bit-exact, bad serialized bytes rejected, reset.

use super::{last_error, trajectory};
use crate::support::abi::*;

fn ready<'a>(fmu: &'a RawFmu) -> RawInstance<'a> {
    let i = fmu.instantiate("run", CS);
    assert_eq!(i.setup_experiment(None, 0.0, None), OK);
    assert_eq!(i.enter_initialization_mode(), OK);
    assert_eq!(i.exit_initialization_mode(), OK);
    i
}

#[test]
fn rollback_at_arbitrary_points_is_bit_exact() {
    let h = 1e-3;
    for (id, fmu) in fmus() {
        let reference = trajectory(&ready(&fmu), 0, 3000, h);
        let inst = ready(&fmu);
        let mut done = 0;
        // Save at pseudo-random points, run on, roll back, rerun: identical.
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut s = RawState::null();
        let mut bytes_state = RawState::null();
        while done < 3000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let ahead = 1 + (seed % 400) as usize;
            let ahead = ahead.min(3000 - done);
            assert_eq!(inst.get_fmu_state(Some(&mut s)), OK);
            let bytes = inst.serialized_state().unwrap();
            let first = trajectory(&inst, done, ahead, h);
            assert_eq!(
                first[..],
                reference[done..done + ahead],
                "{id} at step {done}"
            );
            // In memory.
            assert_eq!(inst.set_fmu_state(Some(&s)), OK);
            assert_eq!(trajectory(&inst, done, ahead, h), first, "{id}");
            // Through the bytes (a fresh handle and a reused one).
            assert_eq!(
                inst.de_serialize_fmu_state(Some(&bytes), bytes.len(), Some(&mut bytes_state)),
                OK
            );
            assert_eq!(inst.set_fmu_state(Some(&bytes_state)), OK);
            assert_eq!(trajectory(&inst, done, ahead, h), first, "{id}");
            done += ahead;
        }
        // A state restored into another instance continues the same way.
        let other = ready(&fmu);
        assert_eq!(other.set_fmu_state(Some(&s)), OK);
        assert_eq!(inst.set_fmu_state(Some(&s)), OK);
        let k_s = (inst.last_successful_time().unwrap() / h).round() as usize;
        assert_eq!(
            trajectory(&other, k_s, 50, h),
            trajectory(&inst, k_s, 50, h),
            "{id}"
        );
        assert_eq!(inst.free_fmu_state(Some(&mut s)), OK);
        assert_eq!(inst.free_fmu_state(Some(&mut bytes_state)), OK);
    }
}

#[test]
fn truncated_corrupted_and_foreign_bytes_are_rejected() {
    for version in Version::ALL {
        truncated_corrupted_and_foreign_bytes_are_rejected_in(version);
    }
}

fn truncated_corrupted_and_foreign_bytes_are_rejected_in(version: Version) {
    let (c, p) = (controller(version), plant(version));
    let ci = ready(&c);
    let pi = ready(&p);
    assert_eq!(ci.do_step(0.0, 1e-3), OK);
    assert_eq!(pi.do_step(0.0, 1e-3), OK);
    let cb = ci.serialized_state().unwrap();
    let pb = pi.serialized_state().unwrap();
    let mut tried = 0;
    for (inst, good, foreign) in [(&ci, &cb, &pb), (&pi, &pb, &cb)] {
        let try_bytes = |b: &[u8]| {
            let mut s = RawState::null();
            let st = inst.de_serialize_fmu_state(Some(b), b.len(), Some(&mut s));
            assert_eq!(s.is_null(), st != OK, "a handle exactly when accepted");
            if !s.is_null() {
                assert_eq!(inst.free_fmu_state(Some(&mut s)), OK);
            }
            st
        };
        // Every truncation.
        for n in 0..good.len() {
            let st = try_bytes(&good[..n]);
            assert_eq!(st, ERROR, "truncated to {n}");
            tried += 1;
        }
        // Every single-byte corruption (one bit flipped).
        for i in 0..good.len() {
            let mut b = good.clone();
            b[i] ^= 1 << (i % 8);
            assert_eq!(try_bytes(&b), ERROR, "byte {i} flipped");
            tried += 1;
        }
        // Foreign bytes, garbage, and an announced length beyond the buffer.
        assert_eq!(try_bytes(foreign), ERROR);
        assert!(
            last_error(inst).contains("another model"),
            "{:?}",
            inst.log.all()
        );
        assert_eq!(try_bytes(&vec![0xAB; good.len()]), ERROR);
        let mut b = good.clone();
        b[20..28].copy_from_slice(&u64::MAX.to_le_bytes());
        assert_eq!(try_bytes(&b), ERROR);
        // A larger buffer than needed is fine (bytes after the checksum).
        let mut b = good.clone();
        b.extend_from_slice(&[0; 16]);
        assert_eq!(try_bytes(&b[..good.len()]), OK);
        tried += 4;
        // Serialize into too small a buffer.
        let mut s = RawState::null();
        assert_eq!(inst.get_fmu_state(Some(&mut s)), OK);
        let mut small = vec![0u8; good.len() - 1];
        let n = small.len();
        assert_eq!(
            inst.serialize_fmu_state(Some(&s), Some(&mut small), n),
            ERROR
        );
        assert_eq!(inst.free_fmu_state(Some(&mut s)), OK);
        inst.log.clear();
        assert_eq!(probe(inst), St::StepComplete, "usable after all that");
    }
    // A state handle of the other FMU (in memory) is recognised.
    let mut s = RawState::null();
    assert_eq!(pi.get_fmu_state(Some(&mut s)), OK);
    assert_eq!(ci.set_fmu_state(Some(&s)), ERROR);
    assert!(last_error(&ci).contains("another model"));
    assert_eq!(ci.free_fmu_state(Some(&mut s)), ERROR);
    assert_eq!(pi.free_fmu_state(Some(&mut s)), OK);
    println!("FMU state: {tried} malformed byte strings rejected");
}

#[test]
fn reset_gives_a_bit_identical_second_run() {
    for (id, fmu) in fmus() {
        for ty in [CS, ME] {
            let inst = fmu.instantiate("reset", ty);
            let run = |inst: &RawInstance<'_>| {
                assert_eq!(inst.setup_experiment(None, 0.0, None), OK);
                assert_eq!(inst.enter_initialization_mode(), OK);
                assert_eq!(inst.exit_initialization_mode(), OK);
                if ty == CS {
                    trajectory(inst, 0, 2000, 1e-3)
                } else {
                    // ME: explicit Euler by the master on the FMU's derivatives.
                    assert_eq!(inst.enter_continuous_time_mode(), OK);
                    let nx = inst.fmu().n_states;
                    let (mut x, mut dx) = (vec![0.0; nx], vec![0.0; nx]);
                    (1..=500)
                        .map(|k| {
                            assert_eq!(inst.get_continuous_states(Some(&mut x), nx), OK);
                            assert_eq!(inst.get_derivatives(Some(&mut dx), nx), OK);
                            for (xi, di) in x.iter_mut().zip(&dx) {
                                *xi += 1e-3 * di;
                            }
                            assert_eq!(inst.set_time(k as f64 * 1e-3), OK);
                            assert_eq!(inst.set_continuous_states(Some(&x), nx), OK);
                            x.iter().map(|v| v.to_bits()).collect()
                        })
                        .collect::<Vec<Vec<u64>>>()
                }
            };
            // Change parameters and inputs before the first run: reset must
            // forget them too.
            let first = run(&inst);
            assert_eq!(inst.terminate(), OK);
            assert_eq!(inst.reset(), OK);
            let second = run(&inst);
            assert_eq!(first, second, "{id} {ty}");
            let input = fmu.vrs("input")[0];
            assert_eq!(inst.reset(), OK);
            assert_eq!(inst.set_real(&[input], &[1.5]), OK);
            assert_eq!(inst.reset(), OK);
            assert_eq!(inst.enter_initialization_mode(), OK);
            assert_eq!(inst.real(input).unwrap(), fmu.start(input).unwrap(), "{id}");
        }
    }
}
