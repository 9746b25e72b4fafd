//! The orbit camera and its presets.

use glam::{Mat4, Vec3};

pub use fullcircle_core::view::{CameraSpec, View, ViewPreset};

/// An orbit camera around a target: azimuth `yaw` about Z, elevation `pitch`, distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub distance: f32,
    /// Azimuth of the eye about Z, rad.
    pub yaw: f32,
    /// Elevation of the eye, rad (±89°).
    pub pitch: f32,
    /// Vertical field of view, rad.
    pub fov_y: f32,
}

impl OrbitCamera {
    /// A preset framing a sphere of `radius` around `center`, for an aspect ratio.
    pub fn preset(preset: ViewPreset, center: Vec3, radius: f32, aspect: f32) -> Self {
        let (yaw, pitch) = match preset {
            ViewPreset::Iso => ((-15f32).to_radians(), 30f32.to_radians()),
            ViewPreset::Top => ((-90f32).to_radians(), 89.5f32.to_radians()),
            ViewPreset::Front => ((-90f32).to_radians(), 0.0),
            ViewPreset::Side => (0.0, 0.0),
        };
        let mut cam = Self {
            target: center,
            distance: 1.0,
            yaw,
            pitch,
            fov_y: 30f32.to_radians(),
        };
        cam.frame(center, radius, aspect);
        cam
    }

    /// Moves the eye back so a sphere of `radius` at `center` fits the view.
    pub fn frame(&mut self, center: Vec3, radius: f32, aspect: f32) {
        self.target = center;
        let half_v = 0.5 * self.fov_y;
        let half_h = (half_v.tan() * aspect.max(0.1)).atan();
        let half = half_v.min(half_h);
        self.distance = radius / half.sin() * 1.02;
    }

    /// Eye position.
    pub fn eye(&self) -> Vec3 {
        let (sp, cp) = self.pitch.sin_cos();
        let (sy, cy) = self.yaw.sin_cos();
        self.target + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    /// View-projection matrix (wgpu depth range 0..1).
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let eye = self.eye();
        let up = if self.pitch.abs() > 89f32.to_radians() {
            Vec3::new(-self.yaw.cos(), -self.yaw.sin(), 0.0) * self.pitch.signum()
        } else {
            Vec3::Z
        };
        let near = (self.distance * 0.02).max(1.0);
        let far = self.distance * 4.0 + 1000.0;
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect.max(1e-3), near, far)
            * glam::camera::rh::view::look_at_mat4(eye, self.target, up)
    }

    /// Orbits by screen-space deltas (rad).
    pub fn orbit(&mut self, dyaw: f32, dpitch: f32) {
        self.yaw += dyaw;
        self.pitch = (self.pitch + dpitch).clamp((-89.5f32).to_radians(), 89.5f32.to_radians());
    }

    /// Zooms by a factor (< 1 moves closer).
    pub fn zoom(&mut self, factor: f32) {
        self.distance = (self.distance * factor).clamp(10.0, 1e6);
    }

    /// Pans the target in the view plane by fractions of the view height.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let eye = self.eye();
        let fwd = (self.target - eye).normalize();
        let right = fwd.cross(Vec3::Z).try_normalize().unwrap_or(Vec3::X);
        let up = right.cross(fwd);
        let scale = 2.0 * self.distance * (0.5 * self.fov_y).tan();
        self.target += (-dx * right + dy * up) * scale;
    }

    /// Projects a world point to pixel coordinates `(x, y)` (y down) for a viewport size.
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<(f32, f32)> {
        let clip = self.view_proj(width as f32 / height as f32) * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some((
            (ndc.x * 0.5 + 0.5) * width as f32,
            (0.5 - ndc.y * 0.5) * height as f32,
        ))
    }

    /// The world-space ray through pixel `(x, y)`: origin and unit direction.
    pub fn ray(&self, x: f32, y: f32, width: u32, height: u32) -> (Vec3, Vec3) {
        let inv = self.view_proj(width as f32 / height as f32).inverse();
        let ndc_x = 2.0 * x / width as f32 - 1.0;
        let ndc_y = 1.0 - 2.0 * y / height as f32;
        let near = inv.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = inv.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        (near, (far - near).normalize())
    }
}

impl OrbitCamera {
    /// The camera of a plain-data spec (the renderer's field of view).
    pub fn from_spec(spec: &CameraSpec) -> Self {
        let mut cam = Self::preset(ViewPreset::Iso, Vec3::ZERO, 1.0, 1.0);
        cam.yaw = spec.yaw_deg.to_radians() as f32;
        cam.pitch = spec.pitch_deg.to_radians() as f32;
        cam.distance = spec.distance_mm as f32;
        cam.target = Vec3::from_array(spec.target_mm.map(|v| v as f32));
        cam
    }

    /// The plain-data spec of this camera (what the app saves).
    pub fn spec(&self) -> CameraSpec {
        CameraSpec {
            yaw_deg: f64::from(self.yaw).to_degrees(),
            pitch_deg: f64::from(self.pitch).to_degrees(),
            distance_mm: f64::from(self.distance),
            target_mm: self.target.to_array().map(f64::from),
        }
    }

    /// The camera for a view of a scene framed by a sphere (`center`, `radius`) at `aspect`.
    pub fn of_view(view: &View, center: Vec3, radius: f32, aspect: f32) -> Self {
        match view {
            View::Preset(p) => Self::preset(*p, center, radius, aspect),
            View::Camera(c) => Self::from_spec(c),
        }
    }
}
