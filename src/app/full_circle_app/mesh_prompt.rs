//! The prompt a dropped mesh file opens: which part it is (the `impl` of [`FullCircleApp`]
//! moved from frame.rs).

use crate::app::full_circle_app::FullCircleApp;

impl FullCircleApp {
    /// A mesh file dropped on the window: which part it belongs to (its mesh then read on
    /// the mesh task), or cancel.
    pub(super) fn mesh_prompt(&mut self, ctx: &egui::Context) {
        let Some((path, mut part)) = self.state.controls.mesh_drop.first().cloned() else {
            return;
        };
        let mut answer = None;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        egui::Modal::new(egui::Id::unique("mesh drop prompt")).show(ctx, |ui| {
            ui.heading(format!("Which part is '{name}'?"));
            ui.label("Its mesh is drawn and checked in place of the part's primitive, in the part's frame (docs/model.md §15).");
            // (A list, not a combo box: a combo's popup does not take clicks over a modal.)
            egui::ScrollArea::vertical().max_height(260.0).show(ui, |ui| {
                for solid in crate::clearance::Solid::ALL {
                    let taken = self.state.design().meshes.parts.contains_key(&solid);
                    let text = if taken {
                        format!("{} (replaces its mesh)", solid.name())
                    } else {
                        solid.name()
                    };
                    ui.selectable_value(&mut part, solid, text);
                }
            });
            ui.horizontal(|ui| {
                if ui.button("use it for this part").clicked() {
                    answer = Some(true);
                }
                if ui.button("cancel").clicked() {
                    answer = Some(false);
                }
            });
        });
        match answer {
            Some(true) => {
                self.state.controls.mesh_drop.remove(0);
                let entry = crate::mesh::spec::MeshEntry {
                    file: path.display().to_string(),
                    unit: None,
                    rotate_deg: [0.0; 3],
                    translate_mm: [0.0; 3],
                };
                self.apply(crate::app::commands::Command::SetMesh(
                    part,
                    Some(Box::new(entry)),
                ));
            }
            Some(false) => {
                self.state.controls.mesh_drop.remove(0);
            }
            None => self.state.controls.mesh_drop[0].1 = part,
        }
    }
}
