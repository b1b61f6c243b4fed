//! Presets: named starting points for a case. `paper` is the paper's scale (the defaults of
//! every field, and the paper's mesh); `quick` shrinks the study so that `dispmix run` finishes end to end in minutes
//! on a laptop while keeping the paper's qualitative results. A case file given with a preset
//! overrides the preset field by field.

use super::{Case, InputError};

/// A named starting point for a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Preset {
    /// Minutes on two cores: coarse mesh, fewer rotor positions, tracers and DEM runs.
    Quick,
    /// The paper's scale: every field at its default, the mesh at the paper's ~180k cells.
    Paper,
}

impl Preset {
    /// The preset's fields, as a TOML overlay on the defaults.
    pub fn overlay(self) -> &'static str {
        match self {
            Preset::Quick => QUICK,
            Preset::Paper => PAPER,
        }
    }

    /// The preset's name.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Quick => "quick",
            Preset::Paper => "paper",
        }
    }

    /// The preset's case, overridden by the case file `text` (named `origin` in errors) if given.
    pub fn case(self, file: Option<(&str, &str)>) -> Result<Case, InputError> {
        let user = match file {
            Some((origin, text)) => {
                // Parse the file on its own first, for errors with its line and column.
                Case::from_toml(text, origin)?;
                Some(toml::from_str(text).expect("checked above"))
            }
            None => None,
        };
        self.overridden_by(user)
    }

    /// The preset's case, overridden by a case given as JSON text (the Python API's dicts).
    pub fn case_from_json(self, text: &str) -> Result<Case, InputError> {
        Case::from_json(text)?;
        let value: serde_json::Value = serde_json::from_str(text).expect("checked above");
        let user = <toml::Table as serde::Deserialize>::deserialize(value)
            .map_err(|e| InputError::new(format!("case: {e}")))?;
        self.overridden_by(Some(user))
    }

    fn overridden_by(self, user: Option<toml::Table>) -> Result<Case, InputError> {
        let mut table: toml::Table = toml::from_str(self.overlay()).expect("presets parse");
        if let Some(user) = user {
            merge(&mut table, user);
        }
        let text = toml::to_string(&table).expect("tables serialise");
        Case::from_toml(&text, &format!("preset {}", self.name()))
    }
}

/// Overwrites `base` with `over`, recursing into tables so a file's `[pbe] rtol` keeps the
/// preset's other `[pbe]` fields.
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

/// The quick preset. Fields not listed keep their defaults (the paper's values).
const QUICK: &str = r#"
[flow]
dt = 0.02                 # 3.6 degrees of rotor turn between positions: 50 per half-turn

[flow.mixer]
resolution = 1.0          # ~20k cells

[track]
tracers = 1900
periods = 2.0

[dem]
sizes = [12, 24]
structures = 2
orientations = 1

[dem.ramp]
stress_rate = 4e6         # Pa/s
hold_steps = 2000
"#;

/// The paper preset: the paper's mesh (183,680 cells in the paper; resolution 3 gives ~180k).
/// Every other field's default is already the paper's value.
const PAPER: &str = r#"
[flow.mixer]
resolution = 3.0
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_fields_override_and_keep_the_rest() {
        let mut base: toml::Table = toml::from_str("[pbe]\nclasses = 50\nrtol = 1e-6\n").unwrap();
        merge(&mut base, toml::from_str("[pbe]\nrtol = 1e-8\n").unwrap());
        assert_eq!(base["pbe"]["classes"].as_integer(), Some(50));
        assert_eq!(base["pbe"]["rtol"].as_float(), Some(1e-8));
    }

    #[test]
    fn presets_resolve_and_paper_is_the_defaults() {
        let mut paper = Case::default();
        paper.flow.mixer.resolution = 3.0;
        assert_eq!(Preset::Paper.case(None).unwrap(), paper);
        Preset::Quick.case(None).unwrap();
        let c = Preset::Paper
            .case(Some((
                "case.toml",
                "[pbe]\nclasses = 30\ninitial_size = 30\n",
            )))
            .unwrap();
        assert_eq!(c.pbe.classes, 30);
        let err = Preset::Quick
            .case(Some(("case.toml", "[pbe]\nclases = 30\n")))
            .unwrap_err();
        assert!(err.to_string().contains("case.toml"), "{err}");
    }
}
