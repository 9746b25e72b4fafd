//! The side bar's tabs.

/// Which panel the side bar shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tab {
    Configuration,
    Tolerances,
    Allocation,
    Sensitivity,
    Compare,
    Interference,
    Design,
    Calibration,
    Assembly,
    Notes,
    Export,
}

impl Tab {
    /// Its name on the tab strip.
    pub fn name(&self) -> &'static str {
        match self {
            Tab::Configuration => "Configuration",
            Tab::Tolerances => "Tolerances",
            Tab::Allocation => "Allocation",
            Tab::Sensitivity => "Sensitivity",
            Tab::Compare => "Compare",
            Tab::Interference => "Interference",
            Tab::Design => "Design",
            Tab::Calibration => "Calibration",
            Tab::Assembly => "Assembly",
            Tab::Notes => "Notes",
            Tab::Export => "Export",
        }
    }
}
