//! `sfc-scenarios`: the shared scenarios of the workspace.
//!
//! - [`Scenario`]: the scenario file (a contract), loaded with every error naming its
//!   field and index;
//! - [`flask`]: the paper's whirling flask (section 4), Newton-Euler differentiated exactly;
//! - [`generate`]: seeded random grasps on a sphere, cylinder or box, random wrenches, symmetric rings;
//! - [`scaling`]: the family behind the O(ml) claim, shared by the benches and the study;
//! - [`suite`]: the agreement suite, the one scenario set on which all methods are compared.
//!
//! Every method, bench and study draws its inputs from here, so they all solve the same problems.
//!
//! ```
//! use sfc_core::Model;
//! use sfc_scenarios::{Scenario, flask};
//!
//! // The paper's flask as a scenario file, and back.
//! let s = flask::scenario(3, Model::soft_linear(0.2, 0.4)?)?;
//! assert_eq!((s.contacts.len(), s.wrenches.len()), (3, 3));
//! let again = Scenario::from_json(&s.to_json())?;
//! assert_eq!(again.wrenches, s.wrenches);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod file;
pub mod flask;
pub mod generate;
pub mod hard;
mod numbers;
pub mod scaling;
mod stream;
pub mod suite;

pub use file::{MAX_MAGNITUDE, Scenario, ScenarioError, check_wrench};
pub use stream::StreamError;
