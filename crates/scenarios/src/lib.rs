//! `sfc-scenarios`: the shared scenarios of the workspace.
//!
//! - [`Scenario`]: the scenario file of DESIGN.md (a contract), loaded with every error naming its
//!   field and index;
//! - [`flask`]: the paper's whirling flask (section 4), Newton-Euler differentiated exactly;
//! - [`generate`]: seeded random grasps on a sphere, cylinder or box, random wrenches, symmetric rings.
//!
//! Every method, bench and study draws its inputs from here, so they all solve the same problems.

mod file;
pub mod flask;
pub mod generate;

pub use file::{Scenario, ScenarioError};
