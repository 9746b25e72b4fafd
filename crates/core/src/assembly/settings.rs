//! A review's `[assembly]` table (docs/cli.md "assemble"): the struts file, the
//! machines to build, the objective and the plan's batch, spares and uncertainty. What was
//! written is kept as written (an absent key stays absent), so the file round-trips.

use super::machines::AssembleSettings;
use super::pairing::Objective;
use super::plan::PlanSettings;
use super::struts::StrutsFile;
use serde::{Deserialize, Serialize};

/// The `[assembly]` table as TOML has it.
#[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AssemblyFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub struts: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub machines: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub batch: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spares: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_um: Option<f64>,
}

/// A review's assembly, checked: each setting as the file gives it (`None`: the default).
#[derive(Debug, Default, Clone, PartialEq)]
pub struct ReviewAssembly {
    /// The measured struts, read when the review is read (its path absolute).
    pub struts: Option<StrutsFile>,
    pub machines: Option<usize>,
    pub objective: Option<Objective>,
    pub batch: Option<usize>,
    pub spares: Option<f64>,
    pub u_um: Option<f64>,
}

impl ReviewAssembly {
    /// The table's settings checked one by one (`key`, message) — the struts file is read by
    /// the caller ([`StrutsFile::read`]).
    pub fn from_file(
        raw: &AssemblyFile,
        struts: Option<StrutsFile>,
    ) -> Result<Self, (String, String)> {
        let objective = match raw.objective.as_deref() {
            None => None,
            Some(o) => Some(Objective::parse(o).ok_or_else(|| {
                (
                    "assembly.objective".to_string(),
                    format!("'{o}': expected max or rss"),
                )
            })?),
        };
        if raw.machines == Some(0) {
            return Err((
                "assembly.machines".into(),
                "0: build at least one machine".into(),
            ));
        }
        let out = Self {
            struts,
            machines: raw.machines.map(|m| m as usize),
            objective,
            batch: raw.batch.map(|b| b as usize),
            spares: raw.spares,
            u_um: raw.u_um,
        };
        out.plan_settings()
            .check_values()
            .map_err(|(key, m)| (format!("assembly.{key}"), m))?;
        Ok(out)
    }

    /// The table it is written as.
    pub fn to_file(&self) -> AssemblyFile {
        AssemblyFile {
            struts: self.struts.as_ref().map(|s| s.path.display().to_string()),
            machines: self.machines.map(|m| m as u64),
            objective: self.objective.map(|o| o.name().to_string()),
            batch: self.batch.map(|b| b as u64),
            spares: self.spares,
            u_um: self.u_um,
        }
    }

    /// The plan's settings: the table's, else the defaults.
    pub fn plan_settings(&self) -> PlanSettings {
        let d = PlanSettings::default();
        PlanSettings {
            batch: self.batch.unwrap_or(d.batch),
            spares: self.spares.unwrap_or(d.spares),
            u_um: self.u_um.unwrap_or(d.u_um),
            ..d
        }
    }

    /// The assembly's settings: the table's objective and machines, else the defaults.
    pub fn assemble_settings(&self) -> AssembleSettings {
        AssembleSettings {
            objective: self.objective.unwrap_or_default(),
            machines: self.machines,
            ..AssembleSettings::default()
        }
    }
}
