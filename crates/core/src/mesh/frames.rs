//! Each part's frame in the world at a configuration (docs/model.md §15): its origin and
//! its axes x, y, z as unit vectors, the pose a mesh given in that frame is placed by.

use crate::clearance::Solid;
use crate::design::Design;
use crate::kinematics::{Configuration, Vec3};

/// A part's frame: origin and axes (world, mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub origin: Vec3,
    pub x: Vec3,
    pub y: Vec3,
    pub z: Vec3,
}

impl Frame {
    /// A frame from its origin, a z axis and a direction its x axis leans to (made
    /// orthogonal to z); y = z × x.
    fn of(origin: Vec3, z: Vec3, towards_x: Vec3) -> Self {
        let z = z.normalize();
        let x = (towards_x - towards_x.dot(&z) * z).normalize();
        Self {
            origin,
            x,
            y: z.cross(&x),
            z,
        }
    }

    /// A point given in the frame, in the world: `origin + x q.x + y q.y + z q.z`.
    pub fn to_world(&self, q: &Vec3) -> Vec3 {
        self.origin + self.x * q.x + self.y * q.y + self.z * q.z
    }

    /// A world point in the frame: its components along x, y, z from the origin (the
    /// inverse of [`Self::to_world`]; the axes are orthonormal).
    pub fn to_local(&self, p: &Vec3) -> Vec3 {
        let d = p - self.origin;
        Vec3::new(d.dot(&self.x), d.dot(&self.y), d.dot(&self.z))
    }

    /// As parry's pose (rotation by the axes as columns, then the origin).
    pub fn pose(&self) -> parry3d_f64::math::Pose {
        use parry3d_f64::math::{Mat3, Pose, Rot3, Vector};
        let v = |p: &Vec3| Vector::new(p.x, p.y, p.z);
        let m = Mat3::from_cols(v(&self.x), v(&self.y), v(&self.z));
        Pose::from_parts(v(&self.origin), Rot3::from_mat3(&m).normalize())
    }
}

/// The frame of `solid` at `config` (docs/model.md §15's table).
pub fn frame(design: &Design, config: &Configuration, solid: Solid) -> Frame {
    let g = config.world();
    let f = &config.frame;
    let origin = Vec3::zeros();
    let local = |o: Vec3| Frame {
        origin: o,
        x: f.r,
        y: f.t,
        z: f.z,
    };
    // The link frame of chain i: û towards C_i, ŵ = ẑ (chains 1, 2) or −t̂ (chain 3).
    let link = |i: usize, o: Vec3| {
        let w = if i < 2 { f.z } else { -f.t };
        Frame::of(o, w, g.u[i])
    };
    let joints = |i: usize| g.struts(i, design.e());
    match solid {
        Solid::Base | Solid::Axis => Frame {
            origin,
            x: Vec3::x(),
            y: Vec3::y(),
            z: Vec3::z(),
        },
        Solid::Carrier => local(origin),
        Solid::Pivot(i) | Solid::ActiveLink(i) | Solid::JointPair(i) => link(i, g.b[i]),
        Solid::JointC(i, j) => link(i, joints(i).c[j]),
        Solid::JointA(i, j) => local(joints(i).a[j]),
        Solid::Strut(i, j) => Frame::of(joints(i).c[j], g.w[i], g.n[i]),
        Solid::Platform | Solid::Bracket | Solid::Spindle => local(g.p),
    }
}
