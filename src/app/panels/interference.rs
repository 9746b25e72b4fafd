//! The Interference panel: colliding pairs now and over a sweep of the task section.

use super::super::commands::Command;
use super::super::state::AppState;
use super::panel::{GREEN, RED};

/// Colliding pairs now, and over a sweep of the task section.
pub fn interference(ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
    ui.horizontal(|ui| {
        let label = ui.label("clearance");
        let mut c = s.controls.clearance_mm;
        let r = ui
            .add(
                egui::DragValue::new(&mut c)
                    .range(0.0..=200.0)
                    .speed(0.5)
                    .update_while_editing(false)
                    .suffix(" mm"),
            )
            .labelled_by(label.id);
        if r.changed() {
            cx.push_from(Command::SetClearance(c), &r);
        }
        ui.small("parts closer than this interfere");
    });
    let (meshes, primitives) = crate::clearance::solids_of(s.design());
    if meshes.is_empty() {
        ui.small("checked as capsules: the Z axis, the links and the struts");
    } else {
        ui.small(format!(
            "checked as CAD meshes: {}; as capsules: {}",
            meshes.join(", "),
            if primitives.is_empty() {
                "none".to_string()
            } else {
                primitives.join(", ")
            }
        ));
    }
    let r = crate::clearance::Radii::of(s.design());
    ui.small(format!(
        "radii: link {:.2} mm, strut {:.2} mm, Z axis {:.2} mm (the design's [clearance] table, else its formulas)",
        r.link_radius_mm,
        r.strut_radius_mm,
        r.axis_radius_mm()
    ));
    if s.derived.collisions.is_empty() {
        ui.colored_label(
            GREEN,
            if meshes.is_empty() {
                "no interference between links and struts here"
            } else {
                "no interference between the parts here"
            },
        );
    } else {
        for c in &s.derived.collisions {
            ui.colored_label(
                RED,
                format!("{} <-> {}: {:.1} mm", c.a.name(), c.b.name(), c.distance_mm),
            );
        }
    }
    if ui.button("sweep the task section").clicked() {
        cx.push(Command::SweepCollisions);
    }
    if s.tasks.sweep.running() {
        ui.label("sweeping the task section…");
    }
    if let Some(hits) = s.sweep() {
        if hits.is_empty() {
            ui.colored_label(GREEN, "sweep: no interference anywhere on the task section");
        } else {
            ui.colored_label(RED, format!("sweep: {} colliding nodes", hits.len()));
            egui::ScrollArea::vertical()
                .max_height(120.0)
                .show(ui, |ui| {
                    for h in hits.iter().take(200) {
                        ui.small(format!(
                            "ρ {:.1}, z {:.1}: {}",
                            h.rho,
                            h.z,
                            h.pairs
                                .iter()
                                .map(|(a, b)| format!("{a} <-> {b}"))
                                .collect::<Vec<_>>()
                                .join("; ")
                        ));
                    }
                });
        }
    }
}

/// The Interference tab.
pub struct InterferencePanel;

impl super::panel::Panel for InterferencePanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Interference
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut super::panel::PanelContext) {
        interference(ui, s, cx);
    }
}
