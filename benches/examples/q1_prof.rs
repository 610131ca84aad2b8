//! scratch: profile
use sfc_core::{Grasp, Linearization, Model};
fn main() {
    let s =
        sfc_scenarios::flask::scenario(1, Model::SoftLinear { mu: 0.2, mu_s: 0.4 }).expect("flask");
    let j: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let g = Grasp::new(s.contacts.clone(), Linearization::new(j, 1).expect("lin")).expect("g");
    let mut t = 0.0;
    for _ in 0..200 {
        t += sfc_quality::linearized(&g, None).expect("q1").q1;
    }
    println!("{t}");
}
