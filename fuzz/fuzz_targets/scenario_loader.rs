//! The scenario loader on arbitrary bytes: never a panic; an accepted file round-trips through
//! `to_json`, and the polar method on it returns a verified answer or a typed error, never NaN.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sfc_core::{Distributor, Grasp, Linearization, Tolerance, verify};
use sfc_polar::Polar;
use sfc_scenarios::Scenario;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(s) = Scenario::from_json(text) else {
        return;
    };
    let back = Scenario::from_json(&s.to_json()).expect("a loaded scenario round-trips");
    assert_eq!(back.contacts.len(), s.contacts.len());
    assert_eq!(back.wrenches, s.wrenches);
    if s.contacts.len() > 64 {
        return;
    }
    let Ok(lin) = Linearization::new(4, 1) else {
        return;
    };
    let Ok(g) = Grasp::new(s.contacts.clone(), lin) else {
        return;
    };
    let mut polar = Polar::new(g);
    for w in s.wrenches.iter().take(8) {
        if let Ok(d) = polar.distribute(w) {
            assert!(d.s.is_finite(), "s = {}", d.s);
            verify(&s.contacts, w, &d, Tolerance::uniform(1e-6)).expect("an answer verifies");
        }
    }
});
