//! The panels in tab order: the one place a panel is registered.

use super::panel::Panel;
use super::{
    allocation, assembly, calibration, compare, configuration, design, export, interference, notes,
    sensitivity, tolerances,
};

/// Every panel, in tab order: the one place a panel is registered.
pub fn all() -> Vec<Box<dyn Panel>> {
    vec![
        Box::new(configuration::ConfigurationPanel::default()),
        Box::new(tolerances::TolerancesPanel::default()),
        Box::new(allocation::AllocationPanel::default()),
        Box::new(sensitivity::SensitivityPanel),
        Box::new(compare::ComparePanel::default()),
        Box::new(interference::InterferencePanel),
        Box::new(design::DesignPanel::default()),
        Box::new(calibration::CalibrationPanel::default()),
        Box::new(assembly::AssemblyPanel::default()),
        Box::new(notes::NotesPanel::default()),
        Box::new(export::ExportPanel::default()),
    ]
}
