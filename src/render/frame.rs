//! One frame of the scene: [`Renderer::prepare`] uploads what the frame needs (globals,
//! instances, changed meshes, the field texture) and [`Renderer::draw`] records the draws
//! into any render pass of the renderer's format; the overlay's content for a view.

use super::camera::OrbitCamera;
use super::mesh::{self, Instance};
use super::overlay::{self, Overlay};
use super::pipelines::Globals;
use super::resources::{PerUnit, Unit};
use super::{BACKGROUND, RenderOptions, Renderer};
use crate::scene::ring::Reach;
use crate::scene::{FieldKind, GlyphShape, Scene, Shape, colormap, linear_rgba, palette};
use egui_wgpu::wgpu;
use glam::Vec3;

impl Renderer {
    /// Height of the ground plane for a scene (just under the base).
    pub fn ground_z(scene: &Scene) -> f32 {
        scene
            .parts
            .first()
            .map(|p| match p.shape {
                Shape::Cylinder { a, b, .. } => a.z.min(b.z),
                _ => 0.0,
            })
            .unwrap_or(0.0)
    }

    /// The overlay for a scene: legend of its field, axis labels at the triad's tips.
    pub fn overlay_for(
        scene: &Scene,
        camera: &OrbitCamera,
        width: u32,
        height: u32,
        caption: Vec<String>,
    ) -> Overlay {
        let legend = scene.ring.as_ref().map(|f| {
            let srgb = |c: [f32; 3]| {
                let [r, g, b] = c.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8);
                egui::Color32::from_rgb(r, g, b)
            };
            let mut notes = Vec::new();
            if f.reach.contains(&Reach::OnlyA) {
                notes.push((srgb(colormap::ONLY_A), "only A reaches".to_string()));
            }
            if f.reach.contains(&Reach::OnlyB) {
                notes.push((srgb(colormap::ONLY_B), "only B reaches".to_string()));
            }
            for (c, text) in &scene.glyph_notes {
                let [r, g, b] = [c[0], c[1], c[2]].map(|x| {
                    (crate::scene::linear_to_srgb(x).clamp(0.0, 1.0) * 255.0).round() as u8
                });
                notes.push((egui::Color32::from_rgb(r, g, b), text.clone()));
            }
            if let Some(name) = &scene.ghost_name {
                let c = srgb(palette::GHOST);
                let ghost = egui::Color32::from_rgba_unmultiplied(c.r(), c.g(), c.b(), 150);
                notes.push((ghost, format!("ghost: design B '{name}'")));
            }
            overlay::Legend {
                label: f.kind.label(),
                unit: f.kind.unit(),
                min: f.min,
                max: f.max,
                ratio_span: matches!(f.kind, FieldKind::Ratio(_)).then(|| f.ratio_span()),
                notes,
            }
        });
        let (origin, len) = Self::triad(scene);
        let mut labels = Vec::new();
        for (axis, name, color) in [
            (Vec3::X, "X", egui::Color32::from_rgb(200, 40, 40)),
            (Vec3::Y, "Y", egui::Color32::from_rgb(30, 150, 40)),
            (Vec3::Z, "Z", egui::Color32::from_rgb(40, 70, 210)),
        ] {
            if let Some((x, y)) = camera.project(origin + axis * len * 1.25, width, height) {
                labels.push((egui::pos2(x, y), name.to_string(), color));
            }
        }
        let pins = (scene.pins.iter())
            .filter_map(|p| {
                camera
                    .project(p.position, width, height)
                    .map(|(x, y)| overlay::OverlayPin {
                        at: egui::pos2(x, y),
                        number: p.number,
                        open: p.open,
                        highlighted: p.highlighted,
                        text: p.text.clone(),
                    })
            })
            .collect();
        Overlay {
            legend,
            caption,
            labels,
            pins,
        }
    }

    /// Where the axis triad stands and how long its arms are.
    fn triad(scene: &Scene) -> (Vec3, f32) {
        let r = scene.task[1];
        (
            Vec3::new(-0.9 * r, -0.9 * r, Self::ground_z(scene)),
            0.12 * r,
        )
    }

    /// Uploads what a frame of `scene` needs (globals, instances, changed meshes) for a
    /// view of `width × height` pixels; [`Self::draw`] then records the draws into any
    /// render pass of this renderer's format (its own target, or the app's egui pass).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &OrbitCamera,
        (width, height): (u32, u32),
        options: &RenderOptions,
    ) {
        let aspect = width as f32 / height as f32;
        let eye = camera.eye();
        let light = (eye - camera.target).normalize() + Vec3::new(0.3, -0.2, 1.2);
        let g = Globals {
            view_proj: camera.view_proj(aspect).to_cols_array_2d(),
            eye: eye.extend(1.0).into(),
            light_dir: light.normalize().extend(0.0).into(),
            params: [0.0, 0.32, 0.0, 0.0],
            clip: options.section.unwrap_or([0.0, 0.0, 0.0, 1.0]),
            background: if self.srgb_target {
                linear_rgba(BACKGROUND)
            } else {
                [BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1.0]
            },
        };
        queue.write_buffer(&self.pipelines.globals, 0, bytemuck::bytes_of(&g));

        // Instances, each drawn with the coarse or the fine unit mesh by its size on screen.
        let pixels_per_mm_at_unit_distance = 0.5 * height as f32 / (0.5 * camera.fov_y).tan();
        let bucket = |groups: &mut PerUnit<Vec<Instance>>, shape: &Shape, color: [f32; 4]| {
            let (solid, instance) = mesh::instance(shape, color);
            groups[Unit::for_shape(solid, shape, eye, pixels_per_mm_at_unit_distance)]
                .push(instance);
        };
        let mut groups: PerUnit<Vec<Instance>> = PerUnit::new(|_| Vec::new());
        let (mut mesh_opaque, mut mesh_translucent) = (Vec::new(), Vec::new());
        fn placed(p: &crate::scene::Part, primitives: bool) -> Option<&crate::scene::PlacedMesh> {
            p.mesh.as_ref().filter(|_| !primitives)
        }
        let mesh_of = |p| placed(p, options.primitives);
        if options.mechanism {
            for (i, p) in scene.parts.iter().enumerate() {
                let color = if options.flat_ids {
                    mesh::id_color(i)
                } else if i < 64 && options.warn_mask & (1 << i) != 0 {
                    linear_rgba(palette::WARNING)
                } else if options.highlight == Some(i) {
                    let c = p.color;
                    [c[0] * 0.5 + 0.5, c[1] * 0.5 + 0.5, c[2] * 0.5 + 0.45, 1.0]
                } else {
                    p.color
                };
                match mesh_of(p) {
                    Some(m) => {
                        mesh_opaque.push((m.mesh.clone(), mesh::placed_instance(m.model, color)))
                    }
                    None => bucket(&mut groups, &p.shape, color),
                }
            }
        }
        let mut push = |shape: &Shape, color: [f32; 4]| bucket(&mut groups, shape, color);
        if options.grid && !options.flat_ids {
            let (o, len) = Self::triad(scene);
            for (axis, c) in [
                (Vec3::X, [0.8, 0.1, 0.1]),
                (Vec3::Y, [0.1, 0.6, 0.15]),
                (Vec3::Z, [0.15, 0.25, 0.85]),
            ] {
                let shape = Shape::Cylinder {
                    a: o,
                    b: o + axis * len,
                    radius: 0.04 * len,
                };
                push(&shape, linear_rgba(c));
            }
        }
        self.solids.upload(device, queue, &groups);
        // A compared design's ghost and the glyphs (never in the identification colours).
        let mut ghost: PerUnit<Vec<Instance>> = PerUnit::new(|_| Vec::new());
        if options.mechanism && !options.flat_ids {
            for p in &scene.ghost {
                match mesh_of(p) {
                    Some(m) => mesh_translucent
                        .push((m.mesh.clone(), mesh::placed_instance(m.model, p.color))),
                    None => bucket(&mut ghost, &p.shape, p.color),
                }
            }
        }
        if !options.flat_ids {
            for g in &scene.glyphs {
                match g.shape {
                    GlyphShape::Ellipsoid { center, axes } => {
                        ghost[Unit::SphereFine].push(mesh::linear_instance(axes, center, g.color))
                    }
                    GlyphShape::Cone { apex, axis, radius } => {
                        let len = axis.length().max(1e-6);
                        let z = axis / len;
                        let x = z.any_orthonormal_vector();
                        let y = z.cross(x);
                        let m = glam::Mat3::from_cols(x * radius, y * radius, axis);
                        ghost[Unit::Cone].push(mesh::linear_instance(m, apex, g.color));
                    }
                }
            }
        }
        self.translucent.upload(device, queue, &ghost);
        self.meshes
            .upload(device, queue, mesh_opaque, mesh_translucent);

        // The grid and the ring's geometry are rebuilt only when their inputs change; the
        // field (what a tolerance slider changes) is only a texture upload.
        let ground = Self::ground_z(scene);
        let grid_key = [scene.task[1].to_bits(), ground.to_bits()];
        if self.grid.key != Some(grid_key) {
            let extent = (scene.task[1] * 1.15 / 100.0).ceil() * 100.0;
            // Lines every 100 mm, every fifth (500 mm) darker: each line spans the view, and
            // a software rasteriser pays for every one.
            let grid = mesh::ground_grid(extent, 100.0, ground);
            self.grid
                .vertices
                .write(device, queue, bytemuck::cast_slice(&grid.vertices));
            self.grid
                .indices
                .write(device, queue, bytemuck::cast_slice(&grid.indices));
            self.grid.count = grid.indices.len() as u32;
            self.grid.key = Some(grid_key);
        }
        let cut = options.section.unwrap_or([0.0; 4]).map(f32::to_bits);
        let ring_key = [
            scene.task[0].to_bits(),
            scene.task[1].to_bits(),
            scene.task[2].to_bits(),
            scene.task[3].to_bits(),
            scene.theta0.to_bits(),
            cut[0],
            cut[1],
            cut[2],
            cut[3],
        ];
        if self.ring.key != Some(ring_key) {
            let (mut ring, walls) = mesh::ring_mesh(scene);
            // With a section cut, the ring's cut faces (drawn as its section plane is).
            if let Some(plane) = options.section {
                let cap = mesh::ring_cap(scene, plane);
                let base = ring.vertices.len() as u32;
                ring.vertices.extend(cap.vertices);
                ring.indices.extend(cap.indices.iter().map(|i| i + base));
            }
            self.ring
                .vertices
                .write(device, queue, bytemuck::cast_slice(&ring.vertices));
            self.ring
                .indices
                .write(device, queue, bytemuck::cast_slice(&ring.indices));
            self.ring_walls = walls as u32;
            self.ring.count = ring.indices.len() as u32;
            self.ring.key = Some(ring_key);
        }
        // Before the ring only the ground grid writes depth, in the plane z = ground. Seen
        // from above that plane, a ring wholly above it is never behind it (the segment from
        // the eye to any point of the ring stays above the plane), so its depth test cannot
        // fail and is skipped: the same pixels, no depth read per ring pixel.
        self.ring_unoccluded = !options.ring_depth_test
            && (!options.grid || (eye.z > ground && scene.task[2].min(scene.task[3]) >= ground));
        match scene.ring.as_ref().filter(|_| options.ring) {
            Some(field) => self.field.upload(device, queue, field),
            None => self.field.clear(),
        }

        self.prepared = *options;
    }

    /// Records the prepared frame's draws: ground grid, ring and section (translucent),
    /// then the mechanism and the triad, then a compared design's ghost (translucent).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        let options = &self.prepared;
        let p = &self.pipelines;
        pass.set_bind_group(0, &p.bind_group, &[]);
        if options.background {
            pass.set_pipeline(&p.background);
            pass.draw(0..3, 0..1);
        }
        // 1. Ground grid (opaque).
        if options.grid && !options.flat_ids && self.grid.count > 0 {
            pass.set_pipeline(&p.grid);
            pass.set_vertex_buffer(0, self.grid.vertices.buffer.slice(..));
            pass.set_index_buffer(
                self.grid.indices.buffer.slice(..),
                wgpu::IndexFormat::Uint32,
            );
            pass.draw_indexed(0..self.grid.count, 0, 0..1);
        }
        // 2. The ring and section plane: translucent, not writing depth, drawn before the
        //    mechanism so the mechanism is never veiled by the map (its pixels do not
        //    depend on the field shown).
        if let Some(field) = self.field.bind_group().filter(|_| !options.flat_ids) {
            pass.set_bind_group(1, field, &[]);
            pass.set_vertex_buffer(0, self.ring.vertices.buffer.slice(..));
            pass.set_index_buffer(
                self.ring.indices.buffer.slice(..),
                wgpu::IndexFormat::Uint32,
            );
            let (walls, section) = if options.section.is_some() {
                // The walls cut; the field's own section plane (at θ0) and the cut faces
                // kept where they lie in the cut.
                (&p.ring_walls_section, &p.ring_section_cut)
            } else if self.ring_unoccluded {
                (&p.ring_walls_untested, &p.ring_section_untested)
            } else {
                (&p.ring_walls, &p.ring_section)
            };
            pass.set_pipeline(walls);
            pass.draw_indexed(0..self.ring_walls, 0, 0..1);
            pass.set_pipeline(section);
            pass.draw_indexed(self.ring_walls..self.ring.count, 0, 0..1);
        }
        // 3. The mechanism and the triad.
        // With a section cut no face is culled (a back face seen through the cut is the
        // cap), the closed meshes and the open alike.
        let cut = options.section.is_some();
        let (solid, closed, open) = match (options.flat_ids, cut) {
            (true, false) => (&p.solid_flat, &p.solid_flat, &p.solid_flat_open),
            (true, true) => (
                &p.solid_flat_section,
                &p.solid_flat_section,
                &p.solid_flat_section,
            ),
            (false, false) => (&p.solid, &p.solid, &p.solid_open),
            (false, true) => (&p.solid_section, &p.solid_section, &p.solid_section_open),
        };
        pass.set_pipeline(solid);
        self.solids.draw(pass, &self.units);
        self.meshes.draw(pass, false, closed, open);
        // 4. The ghost: after every opaque solid, tested against their depth, not
        //    writing its own (so it veils what lies behind it and hides behind A's parts).
        //    The error glyphs go the same way.
        let (ghost, ghost_open) = if cut {
            (&p.solid_ghost_section, &p.solid_ghost_section)
        } else {
            (&p.solid_ghost, &p.solid_ghost_open)
        };
        if !self.translucent.is_empty() {
            pass.set_pipeline(ghost);
            self.translucent.draw(pass, &self.units);
        }
        if self.meshes.has_translucent() {
            self.meshes.draw(pass, true, ghost, ghost_open);
        }
    }
}
