//! `[study]`: how `dispmix run` chains the stages.

use serde::{Deserialize, Serialize};

/// `[study]`: which stages `dispmix run` runs and how it feeds one into the next.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StudySection {
    /// Stages to run, in pipeline order, a subset of "flow", "track", "fpt", "dem", "pbe"
    /// (default all). A stage left out is neither run nor fed downstream: without "fpt" the PBE
    /// uses the case's `[pbe.rates]` table, without "dem" its critical-stress law.
    pub stages: Vec<String>,
    /// Power-law indices n for which the flow, tracking and breakup-frequency stages run, each
    /// in (0, 1.5] (default the paper's 0.2, 0.4, 0.8); each overrides `[flow] power_law_index`.
    pub power_law_indices: Vec<f64>,
    /// The index whose breakup frequencies F(sigma) feed the PBE (default 0.2, the paper's Fig.
    /// 11 case); one of `power_law_indices`.
    pub pbe_power_law_index: f64,
}

impl Default for StudySection {
    fn default() -> Self {
        Self {
            stages: STAGES.iter().map(|s| s.to_string()).collect(),
            power_law_indices: vec![0.2, 0.4, 0.8],
            pbe_power_law_index: 0.2,
        }
    }
}

/// Every stage, in pipeline order.
pub const STAGES: [&str; 5] = ["flow", "track", "fpt", "dem", "pbe"];

/// The commented `[study]` part of the default case.
pub fn study_case_toml() -> String {
    r#"[study]
# How `dispmix run` chains the stages.
stages = ["flow", "track", "fpt", "dem", "pbe"]   # which stages run, in this order
power_law_indices = [0.2, 0.4, 0.8]   # flow -> track -> fpt once per power-law index n
pbe_power_law_index = 0.2             # the n whose breakup frequencies feed the PBE
"#
    .to_string()
}
