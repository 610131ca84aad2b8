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
pub(crate) struct ContactFile {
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

/// The file's fields: read fast (see [`crate::numbers`]) where the file is plain, else the
/// reference way (serde with the path tracked), whose error names the field.
fn read(text: &str) -> Result<ScenarioFile, ScenarioError> {
    if let Some(file) = read_fast(text) {
        return Ok(file);
    }
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| ScenarioError::Format {
        path: e.path().to_string(),
        message: e.inner().to_string(),
    })
}

/// A plain file's frame: the name and contacts read, the text of the number arrays found.
struct Frame<'a> {
    name: String,
    contacts: Vec<ContactFile>,
    wrenches: &'a str,
    times: Option<&'a str>,
}

/// Whether a file's keys are all known and none is given twice (what the fast readings take).
pub(crate) fn plain<'a>(keys: impl Iterator<Item = &'a str> + Clone) -> bool {
    let known = ["name", "contacts", "wrenches", "times"];
    keys.clone().all(|k| known.contains(&k))
        && known
            .iter()
            .all(|k| keys.clone().filter(|m| m == k).count() <= 1)
}

/// The frame of a file whose members are all known and given once, `contacts` and `wrenches`
/// present; `None` for anything else (the reference reading takes it).
fn frame(text: &str) -> Option<Frame<'_>> {
    let members = crate::numbers::members(text)?;
    if !plain(members.iter().map(|(k, _)| *k)) {
        return None;
    }
    let value = |key: &str| members.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
    let (name, contacts) = name_and_contacts(value)?;
    Some(Frame {
        name,
        contacts,
        wrenches: value("wrenches")?,
        times: value("times").filter(|t| *t != "null"),
    })
}

/// The name (empty if not given) and the contacts, read by serde from their members' text
/// (`value` gives a member's text by key); `None` where either does not parse.
pub(crate) fn name_and_contacts<'a>(
    value: impl Fn(&str) -> Option<&'a str>,
) -> Option<(String, Vec<ContactFile>)> {
    let name = match value("name") {
        Some(v) => serde_json::from_str::<String>(v).ok()?,
        None => String::new(),
    };
    let contacts = serde_json::from_str::<Vec<ContactFile>>(value("contacts")?).ok()?;
    Some((name, contacts))
}

/// The fast reading of a plain file ([`frame`]). The two number arrays are read at once (and a
/// long `wrenches` in two halves besides).
fn read_fast(text: &str) -> Option<ScenarioFile> {
    let Frame {
        name,
        contacts,
        wrenches,
        times,
    } = frame(text)?;
    let read_times = || match times {
        None => Some(None),
        Some(v) => crate::numbers::list(v).map(Some),
    };
    let read_wrenches = || crate::numbers::rows::<6>(wrenches);
    // A thread costs tens of microseconds: only for a long trajectory (a grasp database's lines
    // are read one after another, in parallel over lines).
    let (wrenches, times) = if times.is_some_and(|t| t.len() > 1 << 16) {
        std::thread::scope(|s| {
            let t = s.spawn(read_times);
            (read_wrenches(), t.join().ok().flatten())
        })
    } else {
        (read_wrenches(), read_times())
    };
    Some(ScenarioFile {
        name,
        contacts,
        wrenches: wrenches?,
        times: times?,
    })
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

/// The contacts of a file, validated; errors name `contacts[i].<field>`.
pub(crate) fn contacts_of(file: &[ContactFile]) -> Result<Vec<Contact>, ScenarioError> {
    if file.is_empty() {
        return Err(ScenarioError::invalid(
            "contacts",
            "a grasp needs at least one contact",
        ));
    }
    file.iter()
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
        .collect()
}

/// The times, each in range and one per wrench.
pub(crate) fn check_times(times: &[f64], wrenches: usize) -> Result<(), ScenarioError> {
    for (k, t) in times.iter().enumerate() {
        in_range(|| format!("times[{k}]"), &[*t])?;
    }
    if times.len() != wrenches {
        return Err(ScenarioError::invalid(
            "times",
            format!(
                "{} times for {wrenches} wrenches; give one per wrench",
                times.len(),
            ),
        ));
    }
    Ok(())
}

impl Scenario {
    /// Parses and validates a scenario file. Unknown fields are errors; every error names the
    /// field, with the contact or wrench index.
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        let file = read(text)?;
        let contacts = contacts_of(&file.contacts)?;
        for (k, w) in file.wrenches.iter().enumerate() {
            check_wrench(k, w)?;
        }
        let wrenches = file.wrenches.iter().map(|w| Wrench::from(*w)).collect();
        if let Some(times) = &file.times {
            check_times(times, file.wrenches.len())?;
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

    /// The reference reading alone.
    fn reference(text: &str) -> Option<ScenarioFile> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).ok()
    }

    fn same(a: &ScenarioFile, b: &ScenarioFile) -> bool {
        let bits =
            |w: &[[f64; 6]]| -> Vec<u64> { w.iter().flatten().map(|x| x.to_bits()).collect() };
        a.name == b.name
            && format!("{:?}", a.contacts) == format!("{:?}", b.contacts)
            && bits(&a.wrenches) == bits(&b.wrenches)
            && a.times
                .as_ref()
                .map(|t| t.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                == b.times
                    .as_ref()
                    .map(|t| t.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
    }

    /// Bit for bit: both readings round correctly (serde_json with `float_roundtrip`).
    #[test]
    fn the_fast_reading_equals_the_reference_on_every_suite_file() {
        let mut files = crate::suite::files(30);
        files.push(GOOD.to_string());
        files.push(GOOD.replace('\n', " "));
        files.push(
            crate::flask::scenario(20_000, Model::SoftLinear { mu: 0.2, mu_s: 0.4 })
                .map(|s| s.to_json())
                .unwrap_or_default(),
        );
        for text in &files {
            let (fast, slow) = (read_fast(text), reference(text));
            match (fast, slow) {
                (Some(fast), Some(slow)) => assert!(same(&fast, &slow)),
                _ => panic!("a plain file refused by one reading"),
            }
        }
    }

    #[test]
    fn what_the_fast_reading_refuses_the_reference_names() {
        for (text, path) in [
            (
                GOOD.replace("\"times\": [0.0]", "\"times\": [0.0], \"times\": [1.0]"),
                ".",
            ),
            (
                GOOD.replace("[[-0.3185, 0,", "[[-0.3185, \"0\","),
                "wrenches[0][1]",
            ),
            (GOOD.replace("[[-0.3185, 0,", "[[-0.3185,"), "wrenches[0]"),
            (GOOD.replace("\"times\"", "\"timez\""), "timez"),
            (
                GOOD.replace("[[-0.3185, 0,", "[[-0.3185, 1e999,"),
                "wrenches[0][1]",
            ),
            (
                GOOD.replace(
                    "\"wrenches\": [[-0.3185, 0, 0.9328, 0, 0.2884, 0]],",
                    "\"wrenches\": null,",
                ),
                "wrenches",
            ),
        ] {
            assert!(read_fast(&text).is_none(), "{text}");
            match Scenario::from_json(&text) {
                Err(e) => assert!(e.path().starts_with(path), "{path}: {e}"),
                Ok(_) => panic!("accepted: {text}"),
            }
        }
    }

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
