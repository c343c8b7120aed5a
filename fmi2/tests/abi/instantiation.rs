//! Instantiation and the logger: start values, rejected arguments, which
//! messages reach the master.

use super::*;

#[test]
fn instantiate_starts_at_the_xml_starts() {
    let f = Fmu::new(CS);
    let xml = model_description::<Toy>();
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2EnterInitializationMode(f.c), OK) };
    let mut checked = 0;
    for (v, start) in VARIABLES.iter().zip(fmi2::fmi_core::table::starts::<Toy>()) {
        if let (Some(s), fmi2::fmi_core::VarType::Real) = (start, v.var_type) {
            assert_eq!(
                f.get(v.value_reference).to_bits(),
                s.to_bits(),
                "{}",
                v.name
            );
            let row = &xml[xml
                .find(&format!("<ScalarVariable name=\"{}\"", v.name))
                .unwrap()..];
            let row = &row[..row.find("</ScalarVariable>").unwrap()];
            assert!(row.contains(&format!("start=\"{s:?}\"")), "{row}");
            checked += 1;
        }
    }
    assert_eq!(checked, 6, "k, c, u, x, v, m");
    assert_eq!(f.state(), State::InitializationMode);
}

#[test]
fn instantiate_rejections_are_logged() {
    let log = Log::default();
    let g = guid::<Toy>();
    for (ty, name, gd, expect) in [
        (CS, None, Some(g.as_str()), "instanceName is a null pointer"),
        (CS, Some(""), Some(g.as_str()), "instanceName is empty"),
        (CS, Some("a"), None, "fmuGUID is a null pointer"),
        (
            CS,
            Some("a"),
            Some("{00000000-0000-0000-0000-000000000000}"),
            "wrong GUID",
        ),
        (7, Some("a"), Some(g.as_str()), "fmuType 7"),
    ] {
        log.clear();
        assert!(try_instantiate(ty, name, gd, &log, false).is_null());
        let e = log.errors();
        assert_eq!(e.len(), 1, "{e:?}");
        assert!(e[0].contains(expect), "{e:?}");
    }
    // No callbacks / no logger: nobody to log to, just NULL.
    let gs = CString::new(g.clone()).unwrap();
    // SAFETY: valid strings; null functions.
    let c = unsafe {
        fmi2Instantiate(
            c"a".as_ptr(),
            CS,
            gs.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
    let mut cb = callbacks(&log);
    cb.logger = None;
    // SAFETY: valid strings and callbacks.
    let c = unsafe { fmi2Instantiate(c"a".as_ptr(), CS, gs.as_ptr(), ptr::null(), &cb, 0, 0) };
    assert!(c.is_null());
    // Both interface types are accepted.
    drop(Fmu::new(ME));
}

#[test]
fn errors_logged_with_logging_off_debug_only_when_on() {
    let f = Fmu::new(CS);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert!(
            f.log.all().is_empty(),
            "debug messages with logging off: {:?}",
            f.log.all()
        );
        assert_eq!(fmi2DoStep(f.c, 0.0, 0.1, 1), ERR);
    }
    let all = f.log.all();
    assert_eq!(all.len(), 1);
    assert_eq!(all[0].1, "logStatusError");
    assert!(
        all[0].2.contains("fmi2DoStep") && all[0].2.contains("InitializationMode"),
        "{all:?}"
    );

    // Switch logging on for logCalls only.
    f.log.clear();
    let cats = [c"logCalls".as_ptr()];
    // SAFETY: one valid category string.
    unsafe {
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    let all = f.log.all();
    assert!(
        all.iter()
            .any(|m| m.1 == "logCalls" && m.2.contains("fmi2ExitInitializationMode")),
        "{all:?}"
    );
    assert!(!all.iter().any(|m| m.1 == "logEvents"), "{all:?}");
    // nCategories = 0: all categories.
    f.log.clear();
    // SAFETY: no categories.
    unsafe { assert_eq!(fmi2SetDebugLogging(f.c, 1, 0, ptr::null()), OK) };
    assert_eq!(f.step(0.0, 1.0), OK);
    assert!(f
        .log
        .all()
        .iter()
        .any(|m| m.1 == "logCalls" && m.2 == "fmi2DoStep"));
    // An unknown category is an error; '%' is doubled for printf-style loggers.
    f.log.clear();
    let bad = [c"50%off".as_ptr()];
    // SAFETY: one valid category string.
    unsafe { assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, bad.as_ptr()), ERR) };
    assert!(
        f.log.last_error().contains("'50%%off'"),
        "{:?}",
        f.log.all()
    );
    // Off again: only errors.
    // SAFETY: no categories.
    unsafe { assert_eq!(fmi2SetDebugLogging(f.c, 0, 0, ptr::null()), OK) };
    f.log.clear();
    assert_eq!(f.step(1.0, 1.0), OK);
    assert!(f.log.all().is_empty());
}
