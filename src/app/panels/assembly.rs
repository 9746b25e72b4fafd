//! The Assembly panel (docs/model.md §16): the review's measured struts paired into
//! machines — the pairing as a table and a chart of each pair's Δld against ±3σ*, each
//! machine's worst-node RMS tilt and spin and its Monte Carlo yield, pairing in file order
//! beside it — and the plan: how loose matched struts may be, as a loosening curve over the
//! batch size. Its settings are the review's `[assembly]` (undoable); the work runs on its
//! task while the panel is shown.

use super::super::assembly::AssemblyView;
use super::super::commands::Command;
use super::super::dialog::DialogPurpose;
use super::super::state::AppState;
use super::super::task::Status;
use super::panel::{AMBER, GREEN, PanelContext, RED};
use crate::assembly::plan::{TABLE_BATCHES, TABLE_SPARES};
use crate::assembly::{AssemblyResult, Machine, Objective, Plan, ReviewAssembly, StrutType};
use egui::{Color32, RichText};
use egui_plot::{Bar, BarChart, HLine, Legend, Line, Plot, PlotPoints, Points};

/// The panel and what only it holds: the struts file being typed, the Monte Carlo samples.
pub struct AssemblyPanel {
    file: String,
    samples: usize,
}

impl Default for AssemblyPanel {
    fn default() -> Self {
        Self {
            file: String::new(),
            samples: 2000,
        }
    }
}

impl super::panel::Panel for AssemblyPanel {
    fn tab(&self) -> crate::app::tab::Tab {
        crate::app::tab::Tab::Assembly
    }

    fn ui(&mut self, ui: &mut egui::Ui, s: &AppState, cx: &mut PanelContext) {
        assembly(ui, s, self, cx);
    }
}

/// σ* of a kind in the tolerance set.
fn sigma_star(s: &AppState, kind: &str) -> f64 {
    s.sigma()[crate::error_model::sources::kind_index(kind).expect("a kind")]
}

/// The review's `[assembly]` with one setting changed, as a command.
fn set(s: &AppState, f: impl FnOnce(&mut ReviewAssembly)) -> Command {
    let mut a = s.doc.assembly.clone().unwrap_or_default();
    f(&mut a);
    Command::SetAssembly(Some(Box::new(a)))
}

fn assembly(ui: &mut egui::Ui, s: &AppState, panel: &mut AssemblyPanel, cx: &mut PanelContext) {
    if s.assembly_view().is_none() && !s.tasks.assembly.running() {
        cx.push(Command::RequestAssembly);
    }
    let a = s.doc.assembly.clone().unwrap_or_default();
    ui.label(RichText::new("Measured struts").strong());
    ui.horizontal(|ui| {
        let label = ui.label("CSV");
        ui.text_edit_singleline(&mut panel.file)
            .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        if ui.button("load").clicked() && !panel.file.trim().is_empty() {
            cx.push(Command::LoadStruts(panel.file.trim().into()));
        }
        if ui.button("browse…").clicked() {
            cx.push(Command::Dialog(DialogPurpose::Struts));
        }
        if a.struts.is_some()
            && ui
                .button("clear")
                .on_hover_text("the review keeps no struts file")
                .clicked()
        {
            cx.push(Command::ClearStruts);
        }
    });
    let most = a
        .struts
        .as_ref()
        .map(|f| crate::assembly::struts::most_machines(&f.struts));
    match &a.struts {
        Some(f) => {
            let count = |k: StrutType| f.struts.iter().filter(|x| x.kind == k).count();
            let name = f.path.file_name().unwrap_or_default().to_string_lossy();
            ui.small(format!(
                "{} chain-12 and {} chain-3 struts from {name} (the review's [assembly]): {} at most",
                count(StrutType::Chain12),
                count(StrutType::Chain3),
                crate::assembly::struts::machines_text(most.unwrap_or(0))
            ))
            .on_hover_text(f.path.display().to_string());
        }
        None => {
            ui.small("no struts yet: id, chain (12 or 3), length_mm or deviation_um");
        }
    }
    ui.horizontal(|ui| {
        ui.label("pairs minimise");
        let mut objective = a.objective.unwrap_or_default();
        ui.radio_value(&mut objective, Objective::Rss, "Σ Δld² (rss)");
        ui.radio_value(&mut objective, Objective::Max, "max |Δld|");
        if objective != a.objective.unwrap_or_default() {
            cx.push(set(s, |a| a.objective = Some(objective)));
        }
    });
    if let Some(most) = most.filter(|m| *m > 0) {
        ui.horizontal(|ui| {
            let mut all = a.machines.is_none();
            if ui
                .checkbox(&mut all, "as many machines as the struts build")
                .changed()
            {
                cx.push(set(s, |a| a.machines = (!all).then_some(most)));
            }
            if let Some(m) = a.machines {
                let mut m = m.min(most);
                let label = ui.label("machines");
                let r = ui
                    .add(egui::DragValue::new(&mut m).range(1..=most))
                    .labelled_by(label.id);
                if r.changed() {
                    cx.push_from(set(s, |a| a.machines = Some(m)), &r);
                }
            }
        });
    }
    if !s.doc.correlation.is_independent() {
        ui.colored_label(
            AMBER,
            "the assembly treats the error sources as independent (the review's correlation is not modelled)",
        );
    }
    let view = s.assembly_view();
    status(ui, s);
    if let Some(v) = view {
        machines(ui, s, v, panel, cx);
    }
    ui.separator();
    plan_settings(ui, s, &a, cx);
    if let Some(v) = view {
        match &v.plan {
            Ok(p) => plan(ui, p),
            Err(e) => {
                ui.colored_label(RED, e);
            }
        }
    }
}

fn status(ui: &mut egui::Ui, s: &AppState) {
    match &s.tasks.assembly.status {
        Status::Running((done, total)) if *total > 0 => {
            ui.add(
                egui::ProgressBar::new(*done as f32 / *total as f32)
                    .text(format!("Monte Carlo: {done} / {total} machines")),
            );
        }
        Status::Running(_) => {
            ui.small("assembling…");
        }
        Status::Cancelled(_) => {
            ui.colored_label(AMBER, "the machines' Monte Carlo was cancelled");
        }
        Status::Failed(e) => {
            ui.colored_label(RED, e.clone());
        }
        Status::Idle | Status::Done | Status::Stale => {}
    }
}

fn machines(
    ui: &mut egui::Ui,
    s: &AppState,
    v: &AssemblyView,
    panel: &mut AssemblyPanel,
    cx: &mut PanelContext,
) {
    let Some(result) = &v.machines else {
        return;
    };
    let r = match result {
        Ok(r) => r,
        Err(e) => {
            ui.colored_label(RED, e);
            return;
        }
    };
    let Some(file) = s.doc.assembly.as_ref().and_then(|a| a.struts.as_ref()) else {
        return;
    };
    let id = |i: usize| file.struts[i].id.as_str();
    let bound_a = 3.0 * s.design().allocation.sigma_alpha_max_urad;
    let bound_p = 3.0 * s.design().allocation.sigma_phi_max_urad;
    ui.label(
        RichText::new(crate::assembly::struts::machines_text(
            r.matched.machines.len(),
        ))
        .strong(),
    );
    egui::ScrollArea::horizontal()
        .id_salt("assembly table")
        .show(ui, |ui| {
            egui::Grid::new("assembly machines")
                .striped(true)
                .num_columns(8)
                .show(ui, |ui| {
                    for h in [
                        "machine",
                        "chain 1",
                        "chain 2",
                        "chain 3",
                        "RMS δα",
                        "RMS δφ",
                        "yield",
                        "file order δα",
                    ] {
                        ui.label(RichText::new(h).small().strong());
                    }
                    ui.end_row();
                    for (k, (m, f)) in r
                        .matched
                        .machines
                        .iter()
                        .zip(&r.file_order.machines)
                        .enumerate()
                    {
                        ui.label(format!("{}", k + 1));
                        for p in &m.pairs {
                            ui.label(format!("{} / {}", id(p.struts[0]), id(p.struts[1])))
                                .on_hover_text(format!(
                                    "Δld {:.3} µm, Δla {:.3} µm ({} at position 1)",
                                    p.dld_um,
                                    p.dla_um,
                                    id(p.struts[0])
                                ));
                        }
                        let colour =
                            |x: f64, bound: f64| if x <= bound / 3.0 { GREEN } else { RED };
                        ui.colored_label(
                            colour(m.rms_alpha_worst_urad, bound_a),
                            format!("{:.2} µrad", m.rms_alpha_worst_urad),
                        );
                        ui.colored_label(
                            colour(m.rms_phi_worst_urad, bound_p),
                            format!("{:.2} µrad", m.rms_phi_worst_urad),
                        );
                        ui.label(yield_text(m));
                        ui.label(format!(
                            "{:.2} µrad ({})",
                            f.rms_alpha_worst_urad,
                            yield_text(f)
                        ));
                        ui.end_row();
                    }
                });
        });
    summary(ui, r);
    dld_chart(ui, s, r);
    ui.horizontal(|ui| {
        let label = ui.label("Monte Carlo samples a machine");
        ui.add(
            egui::DragValue::new(&mut panel.samples)
                .range(2..=100_000)
                .speed(50),
        )
        .labelled_by(label.id);
        if ui
            .add_enabled(!s.tasks.assembly.running(), egui::Button::new("run"))
            .on_hover_text(
                "each machine's Δld fixed, every other source drawn at the tolerance set",
            )
            .clicked()
        {
            cx.push(Command::StartAssemblyMonteCarlo(panel.samples));
        }
        if ui
            .add_enabled(s.tasks.assembly.running(), egui::Button::new("cancel"))
            .clicked()
        {
            cx.push(Command::CancelAssembly);
        }
    });
}

fn yield_text(m: &Machine) -> String {
    m.monte_carlo.as_ref().map_or("—".into(), |mc| {
        format!("{:.1} %", 100.0 * mc.yield_worst)
    })
}

fn summary(ui: &mut egui::Ui, r: &AssemblyResult) {
    let unit = match r.objective {
        Objective::Max => "µm",
        Objective::Rss => "µm²",
    };
    ui.small(format!(
        "{} of Δld: chain 12 {:.4}, chain 3 {:.4} {unit} (in file order {:.4}, {:.4}); {} struts unused",
        r.objective.name(),
        r.matched.objective_value[0],
        r.matched.objective_value[1],
        r.file_order.objective_value[0],
        r.file_order.objective_value[1],
        r.matched.unused.len()
    ));
}

/// Each chosen pair's Δld (chains 1, 2 and 3 of every machine) against ±3σ* of its kind.
fn dld_chart(ui: &mut egui::Ui, s: &AppState, r: &AssemblyResult) {
    let (s12, s3) = (3.0 * sigma_star(s, "dld12"), 3.0 * sigma_star(s, "dld3"));
    let mut bars12 = Vec::new();
    let mut bars3 = Vec::new();
    for (k, m) in r.matched.machines.iter().enumerate() {
        for p in &m.pairs {
            let x = (3 * k + p.chain - 1) as f64;
            let bar = Bar::new(x, p.dld_um).width(0.8);
            if p.chain == 3 {
                bars3.push(bar.fill(Color32::from_rgb(200, 120, 40)));
            } else {
                bars12.push(bar.fill(Color32::from_rgb(60, 110, 200)));
            }
        }
    }
    Plot::new("assembly dld")
        .height(150.0)
        .allow_scroll(false)
        .allow_drag(false)
        .legend(Legend::default().position(egui_plot::Corner::LeftTop))
        .x_axis_label("pair (machine 1: chains 1, 2, 3; then machine 2 …)")
        .y_axis_label("Δld (µm)")
        .show(ui, |p| {
            p.bar_chart(
                BarChart::new("Δld, chains 1 and 2", bars12).color(Color32::from_rgb(60, 110, 200)),
            );
            p.bar_chart(
                BarChart::new("Δld, chain 3", bars3).color(Color32::from_rgb(200, 120, 40)),
            );
            for (name, v, c) in [
                ("±3σ*(dld12)", s12, Color32::from_rgb(30, 140, 60)),
                ("±3σ*(dld3)", s3, Color32::from_rgb(160, 100, 20)),
            ] {
                p.hline(HLine::new(name, v).color(c).width(1.5));
                p.hline(HLine::new(name, -v).color(c).width(1.5));
            }
        });
}

fn plan_settings(ui: &mut egui::Ui, s: &AppState, a: &ReviewAssembly, cx: &mut PanelContext) {
    ui.label(RichText::new("How loose may matched struts be").strong());
    let p = a.plan_settings();
    ui.horizontal(|ui| {
        let label = ui.label("batch");
        let mut batch = p.batch;
        let r = ui
            .add(egui::DragValue::new(&mut batch).range(2..=1000))
            .labelled_by(label.id);
        if r.changed() {
            cx.push_from(set(s, |a| a.batch = Some(batch)), &r);
        }
        let label = ui.label("spares");
        let mut spares = 100.0 * p.spares;
        let r = ui
            .add(
                egui::DragValue::new(&mut spares)
                    .range(0.0..=90.0)
                    .speed(0.5)
                    .suffix(" %"),
            )
            .labelled_by(label.id);
        if r.changed() {
            cx.push_from(set(s, |a| a.spares = Some(spares / 100.0)), &r);
        }
        let label = ui.label("u");
        let mut u = p.u_um;
        let r = ui
            .add(
                egui::DragValue::new(&mut u)
                    .range(0.0..=100.0)
                    .speed(0.01)
                    .suffix(" µm"),
            )
            .labelled_by(label.id)
            .on_hover_text("the length measurement's standard uncertainty");
        if r.changed() {
            cx.push_from(set(s, |a| a.u_um = Some(u)), &r);
        }
    });
}

fn plan(ui: &mut egui::Ui, p: &Plan) {
    ui.small(format!(
        "{} pairs from each batch of {}; {} batches simulated",
        p.settings.pairs(),
        p.settings.batch,
        p.settings.batches
    ));
    egui::Grid::new("assembly plan")
        .striped(true)
        .num_columns(4)
        .show(ui, |ui| {
            for h in ["type", "σ*(Δld)", "strut σ: random to matched", "loosening"] {
                ui.label(RichText::new(h).small().strong());
            }
            ui.end_row();
            for (name, k) in [("chains 1, 2", &p.dld12), ("chain 3", &p.dld3)] {
                ui.label(name);
                ui.label(format!("{:.3} µm", k.sigma_star_um));
                ui.label(format!(
                    "{:.3} to {:.3} µm",
                    k.strut_sigma_random_um, k.strut_sigma_matched_um
                ));
                ui.label(RichText::new(format!("{:.2}×", k.loosening)).strong());
                ui.end_row();
            }
        });
    ui.small(format!(
        "σ(Δr) of Δla at the worst node: {:.3} µm with random struts, {:.3} µm with matched ones (a position error: calibration compensates it)",
        p.rms_r_worst_um_random, p.rms_r_worst_um_matched
    ));
    let colours = [
        Color32::from_rgb(120, 120, 120),
        Color32::from_rgb(60, 110, 200),
        Color32::from_rgb(200, 80, 40),
    ];
    Plot::new("assembly loosening")
        .height(160.0)
        .allow_scroll(false)
        .allow_drag(false)
        .legend(Legend::default().position(egui_plot::Corner::LeftTop))
        .x_axis_label("batch (struts measured)")
        .y_axis_label("loosening, chains 1, 2")
        .show(ui, |plot| {
            for (f, (spares, colour)) in TABLE_SPARES.iter().zip(colours).enumerate() {
                let points: Vec<[f64; 2]> = TABLE_BATCHES
                    .iter()
                    .enumerate()
                    .filter_map(|(b, batch)| {
                        p.table
                            .get(b * TABLE_SPARES.len() + f)
                            .map(|c| [*batch as f64, c.loosening12])
                    })
                    .collect();
                let name = format!("spares {:.0} %", 100.0 * spares);
                plot.line(Line::new(name.clone(), PlotPoints::from(points.clone())).color(colour));
                plot.points(
                    Points::new(name, PlotPoints::from(points))
                        .color(colour)
                        .radius(3.0),
                );
            }
            plot.points(
                Points::new(
                    "this plan",
                    PlotPoints::from(vec![[p.settings.batch as f64, p.dld12.loosening]]),
                )
                .color(Color32::BLACK)
                .radius(5.0),
            );
        });
}
