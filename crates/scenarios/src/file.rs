//! The scenario file (a contract): JSON, object frame, mm / N / N mm.

use serde::{Deserialize, Serialize};
use sfc_core::{Contact, CoreError, Model, Vec3, Wrench};
use thiserror::Error;

/// A grasp and the external wrenches it must balance, as loaded from (or written to) a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// A name for reports.
    pub name: String,
    /// The contacts, validated.
    pub contacts: Vec<Contact>,
    /// The external wrenches `w_ext` (the fingers apply `-w_ext`).
    pub wrenches: Vec<Wrench>,
    /// One time per wrench, if the wrenches are a trajectory.
    pub times: Option<Vec<f64>>,
}

/// Why a scenario file was refused: always names the field, with the contact or wrench index.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// The text is not JSON, or does not have the scenario's shape (unknown field, wrong type,
    /// wrong length, number out of range).
    #[error("{path}: {message}")]
    Format {
        /// Where: `contacts[1].mu`, `wrenches[3]`, or `.` for the whole document.
        path: String,
        /// serde's description.
        message: String,
    },
    /// The JSON has the right shape but a value is invalid.
    #[error("{path}: {message}")]
    Invalid {
        /// Where, as above.
        path: String,
        /// What is wrong.
        message: String,
    },
}

impl ScenarioError {
    fn invalid(path: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError::Invalid {
            path: path.into(),
            message: message.into(),
        }
    }

    /// The path of the offending field.
    pub fn path(&self) -> &str {
        match self {
            ScenarioError::Format { path, .. } | ScenarioError::Invalid { path, .. } => path,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum ModelName {
    Frictionless,
    Point,
    SoftLinear,
    SoftElliptic,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactFile {
    position: [f64; 3],
    normal: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tangent: Option<[f64; 3]>,
    model: ModelName,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mu: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mu_s: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    #[serde(default)]
    name: String,
    contacts: Vec<ContactFile>,
    #[serde(default)]
    wrenches: Vec<[f64; 6]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    times: Option<Vec<f64>>,
}

fn field_of(e: &CoreError) -> &'static str {
    match e {
        CoreError::NonFinite { field, .. }
        | CoreError::NonPositive { field, .. }
        | CoreError::ZeroVector { field } => field,
        CoreError::ParallelTangent => "tangent",
        _ => "",
    }
}

fn model_of(i: usize, c: &ContactFile) -> Result<Model, ScenarioError> {
    let at = |f: &str| format!("contacts[{i}].{f}");
    let need = |v: Option<f64>, f: &str, name: &str| {
        v.ok_or_else(|| ScenarioError::invalid(at(f), format!("required for model `{name}`")))
    };
    let refuse = |v: Option<f64>, f: &str, name: &str| match v {
        Some(_) => Err(ScenarioError::invalid(
            at(f),
            format!("not used by model `{name}`; remove it"),
        )),
        None => Ok(()),
    };
    let built = match c.model {
        ModelName::Frictionless => {
            refuse(c.mu, "mu", "frictionless")?;
            refuse(c.mu_s, "mu_s", "frictionless")?;
            Ok(Model::Frictionless)
        }
        ModelName::Point => {
            refuse(c.mu_s, "mu_s", "point")?;
            Model::point(need(c.mu, "mu", "point")?)
        }
        ModelName::SoftLinear => Model::soft_linear(
            need(c.mu, "mu", "soft-linear")?,
            need(c.mu_s, "mu_s", "soft-linear")?,
        ),
        ModelName::SoftElliptic => Model::soft_elliptic(
            need(c.mu, "mu", "soft-elliptic")?,
            need(c.mu_s, "mu_s", "soft-elliptic")?,
        ),
    };
    built.map_err(|e| ScenarioError::invalid(at(field_of(&e)), e.to_string()))
}

/// The largest magnitude of any number in a scenario file. Beyond it squares and products of
/// positions and wrenches (the grasp matrix, norms, the LP's scaling) could overflow to infinity,
/// so such a file is refused with the field named rather than answered with a number that means
/// nothing. Real grasps sit many orders of magnitude inside (mm and N).
pub const MAX_MAGNITUDE: f64 = 1e100;

fn in_range(path: impl Fn() -> String, values: &[f64]) -> Result<(), ScenarioError> {
    for v in values {
        if !v.is_finite() || v.abs() > MAX_MAGNITUDE {
            return Err(ScenarioError::invalid(
                path(),
                format!(
                    "{v:e} is outside the accepted range (finite, magnitude at most {MAX_MAGNITUDE:e})"
                ),
            ));
        }
    }
    Ok(())
}

/// Checks wrench `index` of a scenario the way the file's loader does (every component finite and
/// of magnitude at most [`MAX_MAGNITUDE`]), for wrenches that arrive another way (an array).
pub fn check_wrench(index: usize, w: &[f64; 6]) -> Result<(), ScenarioError> {
    for (c, x) in w.iter().enumerate() {
        in_range(|| format!("wrenches[{index}][{c}]"), &[*x])?;
    }
    Ok(())
}

impl Scenario {
    /// Parses and validates a scenario file. Unknown fields are errors; every error names the
    /// field, with the contact or wrench index.
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        // The plain parse is the fast one; only a refused file is parsed again with the path
        // tracked (serde_path_to_error costs about as much as the parse), to name the field.
        let file: ScenarioFile = match serde_json::from_str(text) {
            Ok(file) => file,
            Err(_) => {
                let de = &mut serde_json::Deserializer::from_str(text);
                let e = match serde_path_to_error::deserialize::<_, ScenarioFile>(de) {
                    Err(e) => e,
                    Ok(_) => {
                        return Err(ScenarioError::invalid(
                            ".",
                            "refused by the parser, accepted on the second reading",
                        ));
                    }
                };
                return Err(ScenarioError::Format {
                    path: e.path().to_string(),
                    message: e.inner().to_string(),
                });
            }
        };
        if file.contacts.is_empty() {
            return Err(ScenarioError::invalid(
                "contacts",
                "a grasp needs at least one contact",
            ));
        }
        let contacts = file
            .contacts
            .iter()
            .enumerate()
            .map(|(i, c)| {
                in_range(|| format!("contacts[{i}].position"), &c.position)?;
                in_range(|| format!("contacts[{i}].normal"), &c.normal)?;
                if let Some(t) = &c.tangent {
                    in_range(|| format!("contacts[{i}].tangent"), t)?;
                }
                in_range(|| format!("contacts[{i}].mu"), c.mu.as_slice())?;
                in_range(|| format!("contacts[{i}].mu_s"), c.mu_s.as_slice())?;
                let model = model_of(i, c)?;
                Contact::new(
                    Vec3::from(c.position),
                    Vec3::from(c.normal),
                    c.tangent.map(Vec3::from),
                    model,
                )
                .map_err(|e| {
                    ScenarioError::invalid(format!("contacts[{i}].{}", field_of(&e)), e.to_string())
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (k, w) in file.wrenches.iter().enumerate() {
            check_wrench(k, w)?;
        }
        let wrenches = file.wrenches.iter().map(|w| Wrench::from(*w)).collect();
        if let Some(times) = &file.times {
            for (k, t) in times.iter().enumerate() {
                in_range(|| format!("times[{k}]"), &[*t])?;
            }
            if times.len() != file.wrenches.len() {
                return Err(ScenarioError::invalid(
                    "times",
                    format!(
                        "{} times for {} wrenches; give one per wrench",
                        times.len(),
                        file.wrenches.len()
                    ),
                ));
            }
        }
        Ok(Scenario {
            name: file.name,
            contacts,
            wrenches,
            times: file.times,
        })
    }

    /// The scenario as a file (pretty JSON), which [`Scenario::from_json`] reads back.
    pub fn to_json(&self) -> String {
        let contacts = self
            .contacts
            .iter()
            .map(|c| {
                let model = *c.model();
                ContactFile {
                    position: (*c.position()).into(),
                    normal: (*c.normal()).into(),
                    tangent: Some((*c.o()).into()),
                    model: match model {
                        Model::Frictionless => ModelName::Frictionless,
                        Model::Point { .. } => ModelName::Point,
                        Model::SoftLinear { .. } => ModelName::SoftLinear,
                        Model::SoftElliptic { .. } => ModelName::SoftElliptic,
                    },
                    mu: model.mu(),
                    mu_s: model.mu_s(),
                }
            })
            .collect();
        let file = ScenarioFile {
            name: self.name.clone(),
            contacts,
            wrenches: self.wrenches.iter().map(|w| (*w).into()).collect(),
            times: self.times.clone(),
        };
        // Serializing plain structs of finite numbers cannot fail.
        serde_json::to_string_pretty(&file).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"{
      "name": "two",
      "contacts": [
        { "position": [16, 0, 105], "normal": [-1, 0, 0], "tangent": [0, 0, 1],
          "model": "soft-linear", "mu": 0.2, "mu_s": 0.4 },
        { "position": [-16, 0, 105], "normal": [2, 0, 0], "model": "frictionless" }
      ],
      "wrenches": [[-0.3185, 0, 0.9328, 0, 0.2884, 0]],
      "times": [0.0]
    }"#;

    fn err(text: &str) -> ScenarioError {
        match Scenario::from_json(text) {
            Err(e) => e,
            Ok(s) => panic!("accepted a bad file: {s:?}"),
        }
    }

    #[test]
    fn loads_the_contract_example_and_round_trips() {
        let s = Scenario::from_json(GOOD).expect("valid file");
        assert_eq!(s.contacts.len(), 2);
        assert_eq!(s.contacts[1].normal(), &Vec3::x());
        let back = Scenario::from_json(&s.to_json()).expect("round trip");
        assert_eq!(back, s);
    }

    #[test]
    fn unknown_field_names_contact_and_field() {
        let e = err(&GOOD.replace("\"mu_s\": 0.4", "\"mu_z\": 0.4"));
        assert_eq!(e.path(), "contacts[0].mu_z");
        assert!(e.to_string().contains("unknown field"), "{e}");
    }

    #[test]
    fn missing_mu_is_named() {
        let e = err(&GOOD.replace("\"mu\": 0.2, ", ""));
        assert_eq!(
            e.to_string(),
            "contacts[0].mu: required for model `soft-linear`"
        );
    }

    #[test]
    fn short_wrench_is_named() {
        let e = err(&GOOD.replace("0.2884, 0]", "0.2884]"));
        assert_eq!(e.path(), "wrenches[0]");
        assert!(e.to_string().contains("length"), "{e}");
    }

    #[test]
    fn invalid_json_and_values() {
        assert!(err("{").to_string().contains("EOF"));
        let e = err(&GOOD.replace("[-1, 0, 0]", "[0, 0, 0]"));
        assert_eq!(e.path(), "contacts[0].normal");
        let e = err(&GOOD.replace("\"mu\": 0.2", "\"mu\": -0.2"));
        assert_eq!(e.path(), "contacts[0].mu");
        let e = err(&GOOD.replace("[0, 0, 1]", "[-3, 0, 0]"));
        assert_eq!(e.path(), "contacts[0].tangent");
        let e = err(&GOOD.replace("[0.0]", "[0.0, 1.0]"));
        assert_eq!(e.path(), "times");
        let e = err(&GOOD.replace("105]", "1e400]"));
        assert!(e.path().starts_with("contacts[0]"), "{e}");
    }
}
