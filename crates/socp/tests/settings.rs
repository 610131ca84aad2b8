//! The native solver's settings: validated once at construction, naming the field; and wired
//! through, so that a tighter gap still agrees with clarabel and a starved iteration limit is
//! reported as such, never as an answer.

use sfc_core::{DistributeError, Distributor, Model};
use sfc_socp::native::{Settings, SettingsError};
use sfc_socp::{Clarabel, Native};

fn flask() -> sfc_scenarios::Scenario {
    let model = Model::soft_elliptic(0.2, 0.4).expect("valid");
    sfc_scenarios::flask::scenario(40, model).expect("the flask")
}

#[test]
fn a_bad_setting_is_refused_at_construction_and_named() {
    let contacts = flask().contacts;
    let spoilt = [
        (
            "gap_tol",
            Settings {
                gap_tol: -1e-9,
                ..Settings::default()
            },
        ),
        (
            "working_start",
            Settings {
                working_start: 0,
                ..Settings::default()
            },
        ),
        (
            "box_reach",
            Settings {
                box_reach: f64::INFINITY,
                ..Settings::default()
            },
        ),
    ];
    for (field, settings) in spoilt {
        match Native::with_settings(contacts.clone(), settings) {
            Err(SettingsError { field: f, .. }) => assert_eq!(f, field),
            Ok(_) => panic!("{field}: accepted"),
        }
    }
    assert!(Native::with_settings(contacts, Settings::default()).is_ok());
}

#[test]
fn a_tighter_gap_agrees_with_clarabel_and_a_starved_limit_is_not_an_answer() {
    let s = flask();
    let tight = Settings {
        gap_tol: 1e-11,
        ..Settings::default()
    };
    let mut native = Native::with_settings(s.contacts.clone(), tight).expect("valid");
    let mut clarabel = Clarabel::with_tolerance(s.contacts.clone(), 1e-12).expect("builds");
    for w in &s.wrenches {
        let a = native.distribute(w).expect("force closure");
        let b = clarabel.distribute(w).expect("force closure");
        assert!((a.s - b.s).abs() <= 1e-7 * b.s, "{} against {}", a.s, b.s);
        let (lower, upper) = native.bounds().expect("certified");
        assert!(upper - lower <= 1e-11 * upper + 1e-300, "{lower} {upper}");
    }
    let starved = Settings {
        max_iter: 1,
        ..Settings::default()
    };
    let mut ipm = Native::with_settings(s.contacts.clone(), starved)
        .expect("valid")
        .interior_point_only();
    for w in &s.wrenches {
        match ipm.distribute(w) {
            Err(DistributeError::NotConverged { detail, .. }) => {
                assert!(detail.contains("1 interior-point iterations"), "{detail}")
            }
            other => panic!("one iteration answered: {other:?}"),
        }
    }
}
