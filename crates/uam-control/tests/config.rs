//! Controller settings: defaults are valid and follow the stated design; TOML errors name the
//! field and the line; bad numbers are rejected with the field's name.

use uam_control::config::{DEFAULT_DESIGN, FuzzyGains};
use uam_control::{ControllerConfig, ControllerKind, fuzzy};

#[test]
fn defaults_are_valid_and_realise_the_design() {
    let c = ControllerConfig::new(ControllerKind::DobFlc);
    c.validate().unwrap();
    let pd = c.pd_gains();
    for (i, d) in DEFAULT_DESIGN.iter().enumerate() {
        assert!((pd.kp[i] - d.omega * d.omega).abs() < 1e-9);
        assert!((pd.kd[i] - 2.0 * d.zeta * d.omega).abs() < 1e-9);
        let max = c.fuzzy.k_u[i] * fuzzy::evaluate(1.0, 1.0);
        assert!((max - d.max_acceleration).abs() < 1e-9);
    }
    assert_eq!(FuzzyGains::default(), FuzzyGains::design(&DEFAULT_DESIGN));
}

#[test]
fn a_minimal_section_parses_with_defaults() {
    let c: ControllerConfig = toml::from_str("type = \"dob-pd\"").unwrap();
    assert_eq!(c.kind, ControllerKind::DobPd);
    assert_eq!(c, ControllerConfig::new(ControllerKind::DobPd));
}

#[test]
fn toml_errors_name_the_field_and_line() {
    let text = "type = \"dob-flc\"\n[observer]\nbandwidth = [1, 2, 3]\n";
    let e = toml::from_str::<ControllerConfig>(text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 3") && e.contains("bandwidth"), "{e}");
    let e = toml::from_str::<ControllerConfig>("type = \"dob-fuzzy\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("dob-fuzzy"), "{e}");
    let e = toml::from_str::<ControllerConfig>("type = \"dob-pd\"\ngain = 3\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("gain") && e.contains("line 2"), "{e}");
}

#[test]
fn invalid_numbers_are_rejected_with_the_field() {
    let mut c = ControllerConfig::new(ControllerKind::DobFlc);
    c.observer.bandwidth[3] = -1.0;
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("observer.bandwidth[3] (psi)"), "{e}");
    let mut c = ControllerConfig::new(ControllerKind::DobFlc);
    c.fuzzy.k_u[0] = f64::NAN;
    assert!(
        c.validate()
            .unwrap_err()
            .to_string()
            .contains("fuzzy.k_u[0]")
    );
}
