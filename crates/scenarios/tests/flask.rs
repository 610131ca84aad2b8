//! The paper's example: grasp matrices as printed, 36 primitive wrenches, and the Newton-Euler
//! wrench checked against finite differences of an independent pose computation.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use sfc_core::{Grasp, Linearization, Model};
use sfc_scenarios::flask;
use std::f64::consts::PI;

/// The matrices docs/equations.md prints (two decimals).
const PRINTED: [[[f64; 4]; 6]; 3] = [
    [
        [-1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, -105.0, -1.0],
        [-105.0, -16.0, 0.0, 0.0],
        [0.0, 0.0, 16.0, 0.0],
    ],
    [
        [0.50, 0.0, 0.87, 0.0],
        [0.87, 0.0, -0.50, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [-90.93, -13.86, 52.50, 0.50],
        [52.50, 8.0, 90.93, 0.87],
        [0.0, 0.0, 16.0, 0.0],
    ],
    [
        [0.50, 0.0, -0.87, 0.0],
        [-0.87, 0.0, -0.50, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [90.93, 13.86, 52.50, 0.50],
        [52.50, 8.0, -90.93, -0.87],
        [0.0, 0.0, 16.0, 0.0],
    ],
];

fn paper_model() -> Model {
    Model::soft_linear(0.2, 0.4).expect("valid")
}

#[test]
fn grasp_matrices_match_the_paper_to_its_printed_digits() {
    let contacts = flask::contacts(paper_model()).expect("valid");
    for (c, printed) in contacts.iter().zip(&PRINTED) {
        let g = c.grasp_matrix();
        for (r, row) in printed.iter().enumerate() {
            for (k, &p) in row.iter().enumerate() {
                assert!(
                    (g[(r, k)] - p).abs() <= 0.005 + 1e-12,
                    "G[{r},{k}] = {} printed {p}",
                    g[(r, k)]
                );
            }
        }
    }
}

#[test]
fn paper_linearization_gives_36_primitive_wrenches() {
    let contacts = flask::contacts(paper_model()).expect("valid");
    let g = Grasp::new(contacts, Linearization::new(10, 1).expect("valid")).expect("valid");
    assert_eq!(g.len(), 36);
}

/// The pose from nalgebra's axis-angle rotations, independent of the jets in `flask`.
fn pose_direct(t: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let phi = PI / 12.0;
    let (th1, th2) = (2.0 * PI * t, 2.0 * PI / 3.0 * t);
    let rot = |w: Vector3<f64>, th: f64| {
        Rotation3::from_axis_angle(&Unit::new_normalize(w), th).into_inner()
    };
    let w2 = Vector3::new(phi.sin() * th1.cos(), phi.sin() * th1.sin(), -phi.cos());
    let e2 = rot(w2, th2);
    let r = e2 * rot(Vector3::z(), th1) * rot(Vector3::y(), phi);
    let q = Vector3::new(0.0, 0.0, 0.12 * phi.cos());
    (r, (Matrix3::identity() - e2) * q)
}

fn wrench_by_finite_differences(t: f64) -> [f64; 6] {
    let h = 1e-4;
    let (r0, p0) = pose_direct(t);
    let (rp, pp) = pose_direct(t + h);
    let (rm, pm) = pose_direct(t - h);
    let r_dot = (rp - rm) / (2.0 * h);
    let r_ddot = (rp - 2.0 * r0 + rm) / (h * h);
    let p_ddot = (pp - 2.0 * p0 + pm) / (h * h);
    let rt = r0.transpose();
    let force = rt * (p_ddot + Vector3::new(0.0, 0.0, 9.8)) * 0.1;
    let om = rt * r_dot;
    let omega = Vector3::new(om[(2, 1)], om[(0, 2)], om[(1, 0)]);
    let od = rt * r_ddot;
    let omega_dot = Vector3::new(
        (od[(2, 1)] - od[(1, 2)]) / 2.0,
        (od[(0, 2)] - od[(2, 0)]) / 2.0,
        (od[(1, 0)] - od[(0, 1)]) / 2.0,
    );
    let inertia = Matrix3::from_diagonal(&Vector3::new(1.1e-4, 1.1e-4, 7.5e-5));
    let moment = (inertia * omega_dot + omega.cross(&(inertia * omega))) * 1000.0;
    [
        force[0], force[1], force[2], moment[0], moment[1], moment[2],
    ]
}

#[test]
fn newton_euler_matches_finite_differences_along_the_trajectory() {
    let s = flask::scenario(301, paper_model()).expect("valid");
    let times = s.times.as_ref().expect("a trajectory has times");
    assert_eq!(times.len(), 301);
    assert_eq!(times[0], 0.0);
    assert_eq!(times[300], 3.0);
    let mut worst = 0.0_f64;
    for (t, w_ext) in times.iter().zip(&s.wrenches) {
        let fd = wrench_by_finite_differences(*t);
        for i in 0..6 {
            // w_ext = -w; central differences with h = 1e-4 s are good to about 1e-6 here.
            let err = (-w_ext[i] - fd[i]).abs();
            worst = worst.max(err);
            assert!(
                err < 1e-5,
                "t = {t}: component {i}: {} vs {}",
                -w_ext[i],
                fd[i]
            );
        }
    }
    // Not vacuous: the wrench varies along the trajectory by much more than the tolerance.
    let spread = s
        .wrenches
        .iter()
        .map(|w| w[4])
        .fold(f64::NEG_INFINITY, f64::max)
        - s.wrenches
            .iter()
            .map(|w| w[4])
            .fold(f64::INFINITY, f64::min);
    assert!(spread > 0.1, "spread {spread}");
    assert!(worst < 1e-5);
}

#[test]
fn check_value_at_t0() {
    let s = flask::scenario(301, paper_model()).expect("valid");
    let w = -s.wrenches[0];
    let expect = [-0.3185, 0.0, 0.9328, 0.0, 0.2884, 0.0];
    for i in 0..6 {
        assert!((w[i] - expect[i]).abs() < 5e-5, "w = {w:?}");
    }
}
