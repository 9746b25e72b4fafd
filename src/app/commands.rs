//! What a panel asks for that is more than an edit of the state in front of it: reading
//! and writing files. A panel pushes a [`Command`] into its context; the app applies it
//! after the panel is drawn ([`AppState::apply`]), so no panel touches a file.

use super::state::AppState;
use crate::design::Design;

/// A request from a panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Read the design file at the Design panel's path into the editor, and apply it.
    LoadDesignFile,
    /// Write the design in use at the Design panel's path.
    SaveDesignFile,
    /// Write this design (a search's result) at the Design panel's path.
    SaveDesignAs(Box<Design>),
    /// Write σ as a tolerance set at the Tolerances panel's path.
    SaveTolerances,
    /// Read σ from the tolerance set at the Tolerances panel's path.
    LoadTolerances,
    /// Write the global indices as `<stem>-indices.csv`.
    ExportIndicesCsv,
    /// Write the tolerances as `<stem>-tolerances.csv`.
    ExportTolerancesCsv,
}

impl AppState {
    /// Carries out a panel's command.
    pub fn apply(&mut self, command: Command) {
        match command {
            Command::LoadDesignFile => self.load_design_file(),
            Command::SaveDesignFile => self.save_design_file(),
            Command::SaveDesignAs(d) => {
                let draft = std::mem::replace(&mut self.controls.editor.draft, *d);
                self.save_draft_file();
                self.controls.editor.draft = draft;
            }
            Command::SaveTolerances => self.save_tolerances(),
            Command::LoadTolerances => self.load_tolerances(),
            Command::ExportIndicesCsv => self.export_indices_csv(),
            Command::ExportTolerancesCsv => self.export_tolerances_csv(),
        }
    }
}
