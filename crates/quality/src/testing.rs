//! Grasps the unit tests share.

use sfc_core::{Grasp, Linearization, Model};

/// The paper's flask at `t = 0`, soft-linear, linearized by `(j, k)`.
pub fn flask(j: usize, k: usize) -> Grasp {
    let s = sfc_scenarios::flask::scenario(1, Model::SoftLinear { mu: 0.2, mu_s: 0.4 })
        .expect("the flask");
    Grasp::new(s.contacts, Linearization::new(j, k).expect("valid")).expect("valid")
}
