//! The state's commands carried out ([`AppState::apply`]; the window's own are the app's).

use super::app_state::AppState;
use crate::analysis::distributions::Distribution;
use crate::analysis::sensitivity::N_KINDS;
use crate::app::commands::Command;
use crate::notes::Anchor;

impl AppState {
    /// Carries out a command of the state's own (the window's are the app's). Called by
    /// [`FullCircleApp::apply`], which records the undo step.
    pub fn apply(&mut self, command: Command) {
        match command {
            Command::SetName(name) => self.doc.name = name,
            Command::SetSigma(sigma) => self.set_sigma(sigma),
            Command::SetField(field) => self.set_field(field),
            Command::SetCp(cp) => self.set_cp(cp),
            Command::SetDistribution(k, d) => {
                if k < N_KINDS {
                    self.doc.distribution[k] = d.filter(|d| *d != Distribution::Normal);
                }
            }
            Command::SetCorrelation(c) => self.set_correlation(c),
            Command::SetMesh(solid, Some(entry)) => {
                let mut entry = *entry;
                entry.file = crate::paths::absolute(std::path::Path::new(&entry.file))
                    .display()
                    .to_string();
                self.load_meshes_with(move |t| {
                    t.parts.insert(solid, entry);
                });
            }
            Command::SetMesh(solid, None) => self.clear_meshes(Some(solid)),
            Command::ClearMeshes => self.clear_meshes(None),
            Command::ReloadMeshes => self.load_meshes_with(|_| {}),
            Command::CancelMeshes => {
                self.tasks.meshes.cancel();
            }
            Command::SetSection(s) => {
                // Checked as a review's is (a finite plane that meets the ring).
                // (One that does not check is refused: the section stays as it is.)
                let rho_max = self.design().task.rho_max;
                if s.is_none_or(|s| s.check(rho_max).is_ok()) {
                    self.doc.section = s;
                }
            }
            Command::SetAssembly(a) => {
                // The struts stay what was read (only a read or ClearStruts changes them).
                let struts = self.doc.assembly.as_ref().and_then(|a| a.struts.clone());
                self.doc.assembly = a.map(|a| crate::assembly::ReviewAssembly { struts, ..*a });
            }
            Command::ClearStruts => {
                if let Some(a) = &mut self.doc.assembly {
                    a.struts = None;
                }
            }
            Command::AddNote(solid, at_mm) => {
                self.add_note_at(Anchor::Part { solid, at_mm });
            }
            Command::EditNote { id, text, author } => {
                if let Some(n) = self.doc.notes.iter_mut().find(|n| n.id == id) {
                    n.text = text;
                    n.author = author;
                }
            }
            Command::SetNoteStatus(id, status) => {
                if let Some(n) = self.doc.notes.iter_mut().find(|n| n.id == id) {
                    n.status = status;
                }
            }
            Command::DeleteNote(id) => self.doc.notes.retain(|n| n.id != id),
            Command::AddPointNote(at, text) => {
                let i = self.add_note_at(Anchor::Point { point_mm: at });
                self.doc.notes[i].text = text;
            }
            Command::GotoNote(id) => self.goto_note(&id),
            Command::LoadStruts(path) => self.tasks.files.read(&path, crate::app::io::Read::Struts),
            Command::RequestAssembly => self.request_assembly(),
            Command::StartAssemblyMonteCarlo(samples) => self.start_assembly_mc(samples),
            Command::CancelAssembly => {
                self.tasks.assembly.cancel();
            }
            Command::ApplyDraft(draft) => {
                self.controls.editor.draft = *draft;
                self.apply_draft();
            }
            // A move lets go of the bookmark shown when it leaves it (in the command, so a
            // drag is one step).
            Command::SetMotors(deg) => {
                self.config.set_motors(self.doc.design.as_design(), deg);
                self.follow_configuration();
            }
            Command::SetPose(pose) => {
                self.config.set_pose(self.doc.design.as_design(), pose);
                self.follow_configuration();
            }
            Command::SetPath(t) => {
                self.config.set_path(self.doc.design.as_design(), t);
                self.follow_configuration();
            }
            Command::AddConfiguration(name) => {
                self.add_configuration(&name);
            }
            Command::RenameConfiguration(i, name) => {
                self.rename_configuration(i, &name);
            }
            Command::DeleteConfiguration(i) => self.delete_configuration(i),
            Command::MoveConfiguration(i, up) => self.move_configuration(i, up),
            Command::GotoConfiguration(i) => {
                self.goto_configuration(i);
            }
            Command::SetCompare(spec) => self.set_compare(spec.map(|b| *b)),
            Command::SwapCompare => self.swap_compare(),
            Command::ApplyCompare => self.apply_compare(),
            Command::ApplySearchResult(best) => {
                self.set_compare(Some(crate::app::compare::with(*best, None)));
                self.apply_compare();
            }
            Command::SetCompareView { ghost, ratio } => self.set_compare_view(ghost, ratio),
            Command::SetCalSettings(set) => self.set_cal_settings(set),
            Command::ClearHeldOut => self.clear_held_out(),
            Command::ApplyGaResult => {
                self.apply_ga_result();
            }
            Command::SetDriveMode(mode) => self.config.mode = mode,
            Command::TogglePlay => self.config.playing = !self.config.playing,
            Command::SetClearance(mm) => self.set_clearance(mm),
            Command::SweepCollisions => self.sweep_collisions(),
            Command::StartGa(seed) => {
                let notify = self.notify();
                self.start_ga(seed, move || {
                    if let Some(n) = &notify {
                        n();
                    }
                });
            }
            Command::CancelGa => {
                self.tasks.ga.cancel();
            }
            Command::SetMonteCarlo { samples, seed } => {
                self.controls.mc_samples = samples;
                self.controls.mc_seed = seed;
            }
            Command::StartMonteCarlo => {
                let notify = self.notify();
                self.start_montecarlo(move || {
                    if let Some(n) = &notify {
                        n();
                    }
                });
            }
            Command::CancelMonteCarlo => {
                self.tasks.mc.cancel();
            }
            Command::SetGlyphs(g) => self.controls.glyphs = g,
            Command::SetMarkWorst(on) => self.controls.mark_worst = on,
            Command::StartCalibration(simulate) => self.start_calibration(simulate),
            Command::CancelCalibration => {
                self.tasks.calibrate.cancel();
            }
            Command::SetSimulation(sim) => self.calib.sim = sim,
            Command::SetCommandThrough(on) => self.calib.command_through = on,
            Command::RemapMeasurements => self.remap_measurements(),
            Command::SetMapping(layout) => {
                if let Some(m) = &mut self.calib.mapping {
                    m.layout = layout;
                }
            }
            Command::CloseMapping => self.calib.mapping = None,
            Command::SetOptSettings(settings) => self.controls.opt_settings = *settings,
            Command::StartOptimise => self.start_optimise(),
            Command::CancelOptimise => {
                self.tasks.opt.cancel();
            }
            Command::CancelReport => {
                self.tasks.report.cancel();
            }
            Command::DismissError(i) => {
                if i < self.review.errors.len() {
                    self.review.errors.remove(i);
                }
            }
            Command::LoadDesignFile(path) => self.load_design_file(&path),
            Command::SaveDesignFile(path) => {
                let design = self.design().clone();
                self.save_design_file(&design, &path);
            }
            Command::SaveDesignAs(d, path) => self.save_design_file(&d, &path),
            Command::SaveTolerances(path) => self.save_tolerances(&path),
            Command::LoadTolerances(path) => self.load_tolerances(&path),
            Command::ExportIndicesCsv(stem) => self.export_indices_csv(&stem),
            Command::ExportTolerancesCsv(stem) => self.export_tolerances_csv(&stem),
            Command::LoadMeasurements(path) => self.load_measurements(&path),
            Command::LoadMeasurementsAs(path, layout) => self.load_measurements_as(&path, layout),
            Command::LoadHeldOut(path) => self.load_held_out(&path),
            Command::SaveCalibration(path) => self.save_calibration(&path),
            // The window's (the app carries them out).
            Command::OpenReview
            | Command::SaveReview
            | Command::CompareWith(_)
            | Command::Dialog(_)
            | Command::ExportPng(_) => {}
        }
        // What follows from the change follows by content.
        self.derive();
    }
}
