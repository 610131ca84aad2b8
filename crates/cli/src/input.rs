//! Reading the user's input: a scenario file (or standard input), the linearization's `J` and `K`,
//! and the grasp they make. Every refusal names the file and field, or the flag.

use sfc_core::{Contact, Grasp, Linearization};
use sfc_scenarios::Scenario;
use std::io::Read;

/// A failure: the user's input (exit status 2, Python's `ValueError`) or ours (exit status 1,
/// Python's `RuntimeError`). The message names the field, the flag or the wrench.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Failure {
    /// The input is refused: a flag, a field of the file, the shape of an array.
    Input(String),
    /// A method failed on valid input.
    Internal(String),
}

impl Failure {
    /// The message, whichever kind.
    pub fn message(&self) -> &str {
        match self {
            Failure::Input(m) | Failure::Internal(m) => m,
        }
    }
}

pub(crate) fn input(msg: impl Into<String>) -> Failure {
    Failure::Input(msg.into())
}

/// Parses and validates the text of a scenario file; `file` names it in the message.
pub fn parse(file: &str, text: &str) -> Result<Scenario, Failure> {
    Scenario::from_json(text).map_err(|e| input(format!("{file}: {e}")))
}

/// The text of the scenario file `file`, or of standard input for `-`.
pub fn read(file: &str, stdin: &mut dyn Read) -> Result<String, Failure> {
    if file == "-" {
        let mut s = String::new();
        stdin
            .read_to_string(&mut s)
            .map_err(|e| input(format!("<stdin>: {e}")))?;
        Ok(s)
    } else {
        std::fs::read_to_string(file).map_err(|e| input(format!("{file}: {e}")))
    }
}

/// Reads the scenario file `file`, or standard input for `-`.
pub fn load(file: &str, stdin: &mut dyn Read) -> Result<Scenario, Failure> {
    parse(file, &read(file, stdin)?)
}

/// The linearization `(J, K)` (eq. 9-10), refused with the flag named (`--j`, `--k`).
pub fn linearization(j: usize, k: usize) -> Result<Linearization, Failure> {
    Linearization::new(j, k).map_err(|e| {
        let flag = match e {
            sfc_core::CoreError::InvalidJ(_) => "--j",
            sfc_core::CoreError::InvalidK(_) => "--k",
            _ => "--j, --k",
        };
        input(format!("{flag}: {e}"))
    })
}

/// The linearized grasp of `contacts`.
pub fn grasp(contacts: &[Contact], lin: Linearization) -> Result<Grasp, Failure> {
    Grasp::new(contacts.to_vec(), lin).map_err(|e| input(format!("contacts: {e}")))
}
