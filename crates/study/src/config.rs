//! The study's size: the full grid, or a quick one for CI.

use crate::timing::Budget;
use std::time::Duration;

/// Everything that sets the study's size. Seeds are fixed in [`crate::sets`], so two runs with
/// the same config compute the same answers (only timings differ).
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// `J` values of the grid (every model).
    pub j_values: Vec<usize>,
    /// `K` values of the grid (soft-elliptic only; the other models use `K = 1`).
    pub k_values: Vec<usize>,
    /// Points of the flask trajectory.
    pub flask_points: usize,
    /// Contact counts of the random families.
    pub m_values: Vec<usize>,
    /// Grasps drawn per shape and `m`.
    pub grasps_per_shape_m: usize,
    /// Random wrenches per grasp.
    pub wrenches_per_grasp: usize,
    /// Grasps of each random family that are also timed (the first ones drawn).
    pub timing_grasps: usize,
    /// Flask points that are timed (evenly spaced along the trajectory, consecutive order kept).
    pub timing_flask_points: usize,
    /// Timing budget per method, grid cell and grasp.
    pub budget: Budget,
    /// The scaling study stops at this `ml`.
    pub scaling_max_ml: usize,
    /// Wrenches on the scaling path.
    pub scaling_wrenches: usize,
    /// Timing budget per method and scaling point.
    pub scaling_budget: Budget,
}

impl Config {
    /// The full grid: `J` from 3 to 64, `K` from 1 to 8; the flask at 301 points; random grasps
    /// with `m = 3..=20` on three shapes; scaling to `ml` of about 10^5.
    pub fn full() -> Self {
        Config {
            j_values: vec![3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 48, 64],
            k_values: (1..=8).collect(),
            flask_points: 301,
            m_values: (3..=20).collect(),
            grasps_per_shape_m: 2,
            wrenches_per_grasp: 8,
            timing_grasps: 4,
            timing_flask_points: 61,
            budget: Budget {
                time: Duration::from_millis(150),
                min_samples: 3,
                max_samples: 200,
            },
            scaling_max_ml: 110_000,
            scaling_wrenches: 64,
            scaling_budget: Budget {
                time: Duration::from_millis(1500),
                min_samples: 5,
                max_samples: 400,
            },
        }
    }

    /// A small grid for CI, well under a minute: the same code paths, fewer cells and points.
    pub fn quick() -> Self {
        Config {
            j_values: vec![3, 4, 8, 10],
            k_values: vec![1, 2],
            flask_points: 31,
            m_values: vec![3, 6, 12],
            grasps_per_shape_m: 1,
            wrenches_per_grasp: 4,
            timing_grasps: 2,
            timing_flask_points: 11,
            budget: Budget {
                time: Duration::from_millis(5),
                min_samples: 3,
                max_samples: 20,
            },
            scaling_max_ml: 4_000,
            scaling_wrenches: 8,
            scaling_budget: Budget {
                time: Duration::from_millis(20),
                min_samples: 3,
                max_samples: 50,
            },
        }
    }
}
