//! modelDescription.xml: what the layer generates from the variable table,
//! and fmpy's schema validation.

use super::*;

/// A minimal well-formedness check: balanced tags, quoted attributes.
fn check_well_formed(xml: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("unclosed tag") + i;
        let tag = &rest[i + 1..j];
        rest = &rest[j + 1..];
        if tag.starts_with('?') || tag.starts_with("!--") {
            continue;
        }
        assert_eq!(
            tag.matches('"').count() % 2,
            0,
            "unbalanced quotes in <{tag}>"
        );
        assert!(!tag.contains('<'), "'<' inside <{tag}>");
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name));
        } else if !tag.ends_with('/') {
            stack.push(tag.split_whitespace().next().unwrap().to_string());
        }
    }
    assert!(stack.is_empty(), "unclosed {stack:?}");
}

#[test]
fn model_description_xml() {
    let xml = model_description::<Toy>();
    check_well_formed(&xml);
    let g = guid::<Toy>();
    assert_eq!(g, guid::<Toy>());
    assert_eq!(g.len(), 38);
    assert!(xml.contains(&format!(r#"guid="{g}""#)));
    for s in [
        r#"fmiVersion="2.0""#,
        r#"generationTool="HeliFMU fmi2-layer""#,
        r#"numberOfEventIndicators="0""#,
        r#"<ModelExchange modelIdentifier="toy" canGetAndSetFMUstate="true" canSerializeFMUstate="true" completedIntegratorStepNotNeeded="true" providesDirectionalDerivative="false"/>"#,
        r#"<CoSimulation modelIdentifier="toy" canHandleVariableCommunicationStepSize="true""#,
        r#"<Unit name="N.s/m">"#,
        r#"<BaseUnit kg="1" s="-1"/>"#,
        r#"<Category name="logStatusError""#,
        r#"<Category name="logCalls""#,
        r#"<DefaultExperiment startTime="0.0" stopTime="10.0" tolerance="1e-6" stepSize="0.01"/>"#,
        r#"<Real unit="kg" start="80.442"/>"#,
        r#"<Real unit="m/s" start="0.001"/>"#,
        r#"<Real unit="m/s" derivative="5"/>"#,
        r#"<Real unit="m/s2" derivative="6"/>"#,
        r#"<Integer/>"#,
        "<Outputs>\n      <Unknown index=\"5\" dependencies=\"5\" dependenciesKind=\"constant\"/>\n      <Unknown index=\"6\" dependencies=\"6\" dependenciesKind=\"constant\"/>\n      <Unknown index=\"9\" dependencies=\"4 5 6\"/>\n      <Unknown index=\"10\" dependencies=\"\"/>\n    </Outputs>",
        "<Derivatives>\n      <Unknown index=\"7\" dependencies=\"6\"/>\n      <Unknown index=\"8\" dependencies=\"4 5 6\"/>\n    </Derivatives>",
        "<InitialUnknowns>\n      <Unknown index=\"7\"/>\n      <Unknown index=\"8\"/>\n      <Unknown index=\"9\" dependencies=\"2 3 4 5 6 11\"/>\n      <Unknown index=\"10\" dependencies=\"\"/>\n    </InitialUnknowns>",
    ] {
        assert!(xml.contains(s), "missing {s}\n{xml}");
    }
    // Units used are declared, and only those.
    assert!(!xml.contains(r#"<Unit name="W">"#));
    assert!(fmi2::fmi_core::table::problems::<Toy>().is_empty());
    // The exported symbol returns the same text.
    // SAFETY: the symbol returns a NUL-terminated string owned by the library.
    let exported = unsafe { CStr::from_ptr(heli_fmi2_model_description()) };
    assert_eq!(exported.to_str().unwrap(), xml);
}

#[test]
fn unknown_unit_is_rejected_at_generation() {
    let r = std::panic::catch_unwind(model_description::<BadUnit>);
    let msg = *r.unwrap_err().downcast::<String>().unwrap();
    assert!(msg.contains("furlong"), "{msg}");
    assert!(export::model_description_cstring::<BadUnit>().is_none());
    assert_ne!(guid::<BadUnit>(), guid::<Toy>());
}

#[test]
fn initial_dependency_on_no_known_is_a_table_problem() {
    let problems = fmi2::fmi_core::table::problems::<BadInitialDependency>();
    assert_eq!(
        problems,
        ["variable 'y' (vr 1): initial_depends_on 'x' names no input, parameter or independent variable"]
    );
    assert!(std::panic::catch_unwind(model_description::<BadInitialDependency>).is_err());
}

/// Schema validation with fmpy (the workspace's `.venv`, which
/// `scripts/setup.sh` installs).
#[test]
fn fmpy_validates_the_xml() {
    let py = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python");
    assert!(
        py.exists(),
        "{} not found: run scripts/setup.sh",
        py.display()
    );
    let dir = std::env::temp_dir().join(format!("fmi2-xml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("modelDescription.xml");
    std::fs::write(&path, model_description::<Toy>()).unwrap();
    let script = "import sys\nfrom fmpy import read_model_description\nfrom fmpy.validation import validate_model_description\nmd = read_model_description(sys.argv[1], validate=True)\nprobs = validate_model_description(md, validate_variable_names=True, validate_model_structure=True)\nprint('\\n'.join(probs))\nsys.exit(1 if probs else 0)\n";
    let out = std::process::Command::new(py)
        .arg("-c")
        .arg(script)
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "fmpy: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
