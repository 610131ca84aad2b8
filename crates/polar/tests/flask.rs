//! The paper's example through the polar method, against the independent LP.

use sfc_core::{Distributor, Grasp, Linearization, Model};
use sfc_polar::Polar;
use sfc_scenarios::flask;

#[test]
fn least_s_at_t0_is_the_check_value_of_docs_equations() {
    let s = flask::scenario(301, Model::soft_linear(0.2, 0.4).expect("valid")).expect("valid");
    let g = Grasp::new(
        s.contacts.clone(),
        Linearization::new(10, 1).expect("valid"),
    )
    .expect("valid");
    let mut p = Polar::new(g);
    let d = p
        .distribute(&s.wrenches[0])
        .expect("the flask is force-closure");
    assert!((d.s - 15.693).abs() < 5e-4, "s = {}", d.s);
}
