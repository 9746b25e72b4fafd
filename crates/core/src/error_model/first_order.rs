//! First-order error maps (docs/model.md §5, the article's vector-chain method).
//!
//! Everything is computed on the configuration's local components `(r̂, t̂, ẑ)`, which do
//! not depend on θ0, and returned in user units: rows are µrad (orientation) or µm
//! (position) of pose error; columns are per µm (length sources) or per µrad (angle
//! sources).

use super::sources::{N_ORIENTATION, N_POSITION, N_SOURCES};
use crate::design::Design;
use crate::kinematics::{ChainGeometry, Configuration, Vec3};
use nalgebra::{Matrix3, SMatrix};

/// `J_θ`: 3 × 15, orientation error per orientation source.
pub type OrientationMap = SMatrix<f64, 3, N_ORIENTATION>;
/// `J_rr`: 3 × 33, position error per position source at zero orientation error.
pub type PositionOnlyMap = SMatrix<f64, 3, N_POSITION>;
/// `J_r`: 3 × 48, position error per source (position sources then orientation sources).
pub type PositionMap = SMatrix<f64, 3, N_SOURCES>;

/// Condition number above which `A_θ` or `W` is singular (docs/model.md §5).
pub const SINGULAR_CONDITION: f64 = 1e8;

/// Why the maps do not exist.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FirstOrderError {
    /// `A_θ` or `W` is (nearly) singular.
    #[error(
        "singular configuration: the {matrix} matrix has condition number {condition:.3e} (> 1e8)"
    )]
    Singular {
        matrix: &'static str,
        condition: f64,
    },
}

/// The first-order error maps at one configuration, in user units.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorMaps {
    /// `J_θ` (3 × 15), rows `θ_r, θ_t, θ_z` in µrad.
    pub orientation: OrientationMap,
    /// `J_rr` (3 × 33), rows `Δr_r, Δr_t, Δr_z` in µm.
    pub position_only: PositionOnlyMap,
    /// `J_rθ` (3 × 3), µm of position per µrad of orientation error.
    pub position_from_orientation: Matrix3<f64>,
    /// `J_r = [J_rr, J_rθ J_θ]` (3 × 48), µm.
    pub position: PositionMap,
}

/// Frobenius-norm condition number `‖M‖_F ‖M⁻¹‖_F` (an upper bound on the 2-norm one
/// within a factor 3), or `None` if `M` is not invertible.
fn inverse_and_condition(m: &Matrix3<f64>) -> Option<(Matrix3<f64>, f64)> {
    let inv = m.try_inverse()?;
    let cond = m.norm() * inv.norm();
    cond.is_finite().then_some((inv, cond))
}

#[inline]
fn checked_inverse(
    m: &Matrix3<f64>,
    matrix: &'static str,
) -> Result<Matrix3<f64>, FirstOrderError> {
    match inverse_and_condition(m) {
        Some((inv, cond)) if cond <= SINGULAR_CONDITION => Ok(inv),
        Some((_, condition)) => Err(FirstOrderError::Singular { matrix, condition }),
        None => Err(FirstOrderError::Singular {
            matrix,
            condition: f64::INFINITY,
        }),
    }
}

/// Unit scale from internal (mm, rad) to user (µm, µrad) for an output row kind and a
/// source kind: `out_factor × in_unit`.
const ORIENT_PER_LENGTH: f64 = 1e3; // rad/mm -> µrad/µm
const ORIENT_PER_ANGLE: f64 = 1.0; // rad/rad -> µrad/µrad
const POS_PER_LENGTH: f64 = 1.0; // mm/mm -> µm/µm
const POS_PER_ANGLE: f64 = 1e-3; // mm/rad -> µm/µrad

/// The orientation part of the maps: `J_θ` and the position effect of the orientation
/// sources `J_rθ J_θ` (what the tolerance maps and the allocation need).
#[derive(Debug, Clone, PartialEq)]
pub struct OrientationMaps {
    /// `J_θ` (3 × 15), µrad.
    pub orientation: OrientationMap,
    /// `J_rθ J_θ` (3 × 15), µm.
    pub position: OrientationMap,
}

/// `W⁻¹` and `J_rθ` (µm per µrad), shared by both map computations.
struct PositionSolve {
    w_inv: Matrix3<f64>,
    position_from_orientation: Matrix3<f64>,
}

/// `A_θ⁻¹` and `B_θ`'s one entry per (chain, source) of the orientation map: the column of
/// chain `i`'s source `m` is `J_θ[:, 5i + m] = A_θ⁻¹[:, i] b[i][m]`.
#[inline]
fn orientation_factors(
    design: &Design,
    g: &ChainGeometry,
) -> Result<(Matrix3<f64>, [[f64; 5]; 3]), FirstOrderError> {
    let e = design.e();
    let nxw: [Vec3; 3] = std::array::from_fn(|i| g.n[i].cross(&g.w[i]));
    // Orientation: A_θ θ = B_θ e_θ, A_θ = e [n_i × w_i]ᵀ.
    let a_theta = Matrix3::from_rows(&[
        (e * nxw[0]).transpose(),
        (e * nxw[1]).transpose(),
        (e * nxw[2]).transpose(),
    ]);
    let a_inv = checked_inverse(&a_theta, "orientation (A_theta)")?;
    // Column of B_θ for chain i's sources has its only entry in row i, so
    // J_θ[:, k] = A_θ⁻¹[:, i] × B_θ[i, k].
    let b = std::array::from_fn(|i| {
        [
            ORIENT_PER_LENGTH,                       // Δld
            ORIENT_PER_LENGTH * g.w[i].dot(&g.n[i]), // Δg (w·n)
            ORIENT_PER_ANGLE * e * nxw[i].x,         // c_r
            ORIENT_PER_ANGLE * e * nxw[i].y,         // c_t
            ORIENT_PER_ANGLE * e * nxw[i].z,         // c_z
        ]
    });
    Ok((a_inv, b))
}

fn orientation_map(design: &Design, g: &ChainGeometry) -> Result<OrientationMap, FirstOrderError> {
    let (a_inv, b) = orientation_factors(design, g)?;
    let mut orientation = OrientationMap::zeros();
    for (i, row) in b.iter().enumerate() {
        let col = a_inv.column(i);
        for (m, b) in row.iter().enumerate() {
            orientation.set_column(5 * i + m, &(col * *b));
        }
    }
    Ok(orientation)
}

/// `J'_rr`'s one entry per (chain, source) of the position-only map: the column of chain
/// `i`'s source `m` is `J_rr[:, 11i + m] = W⁻¹[:, i] e[i][m]`.
#[inline]
fn position_entries(g: &ChainGeometry) -> [[f64; 11]; 3] {
    std::array::from_fn(|i| {
        let wi = g.w[i];
        let arm = (g.c[i] - g.b[i]).cross(&wi);
        [
            POS_PER_LENGTH,                   // Δla
            POS_PER_LENGTH * wi.x,            // Δb_r
            POS_PER_LENGTH * wi.y,            // Δb_t
            POS_PER_LENGTH * wi.z,            // Δb_z
            -POS_PER_LENGTH * wi.x,           // Δa_r
            -POS_PER_LENGTH * wi.y,           // Δa_t
            -POS_PER_LENGTH * wi.z,           // Δa_z
            POS_PER_LENGTH * wi.dot(&g.u[i]), // Δl1
            POS_PER_ANGLE * arm.x,            // u_B,r
            POS_PER_ANGLE * arm.y,            // u_B,t
            POS_PER_ANGLE * arm.z,            // u_B,z
        ]
    })
}

/// The maps in factored form (docs/model.md §5): every column of `J_θ`, `J_rr` and
/// `J_rθ J_θ` is a column of a 3 × 3 matrix times one scalar, which is all the column
/// norms of the sensitivity indices need (no 3 × 48 matrix is formed).
#[derive(Debug, Clone, PartialEq)]
pub struct MapFactors {
    /// `A_θ⁻¹`: `J_θ[:, 5i + m] = A_θ⁻¹[:, i] b[i][m]`.
    pub a_inv: Matrix3<f64>,
    pub b: [[f64; 5]; 3],
    /// `W⁻¹`: `J_rr[:, 11i + m] = W⁻¹[:, i] e[i][m]`.
    pub w_inv: Matrix3<f64>,
    pub e: [[f64; 11]; 3],
    /// `J_rθ A_θ⁻¹`: `(J_rθ J_θ)[:, 5i + m] = (J_rθ A_θ⁻¹)[:, i] b[i][m]`.
    pub jr_a_inv: Matrix3<f64>,
}

impl MapFactors {
    /// At the local geometry of a configuration; the same singularity checks as
    /// [`ErrorMaps::new`]. (Inlined: the grid loop builds it in place.)
    #[inline(always)]
    pub fn of_local(design: &Design, g: &ChainGeometry) -> Result<Self, FirstOrderError> {
        let (a_inv, b) = orientation_factors(design, g)?;
        let ps = position_solve(g)?;
        Ok(Self {
            a_inv,
            b,
            w_inv: ps.w_inv,
            e: position_entries(g),
            jr_a_inv: ps.position_from_orientation * a_inv,
        })
    }
}

/// The orientation map in factored form, `J_θ[:, 5i + m] = A_θ⁻¹[:, i] b[i][m]`, with the
/// singularity checks of [`OrientationMaps::new`] (`A_θ` and `W`): what the allocation's
/// rows `M^α`, `M^φ` are made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientationFactors {
    pub a_inv: Matrix3<f64>,
    pub b: [[f64; 5]; 3],
}

impl OrientationFactors {
    #[inline]
    pub fn of_local(design: &Design, g: &ChainGeometry) -> Result<Self, FirstOrderError> {
        let (a_inv, b) = orientation_factors(design, g)?;
        let w = Matrix3::from_rows(&[g.w[0].transpose(), g.w[1].transpose(), g.w[2].transpose()]);
        checked_inverse(&w, "position (W)")?;
        Ok(Self { a_inv, b })
    }
}

#[inline]
fn position_solve(g: &ChainGeometry) -> Result<PositionSolve, FirstOrderError> {
    // Position: W Δr = J'_rr e_r − K θ.
    let w = Matrix3::from_rows(&[g.w[0].transpose(), g.w[1].transpose(), g.w[2].transpose()]);
    let w_inv = checked_inverse(&w, "position (W)")?;
    let k = Matrix3::from_rows(&[
        (g.a[0] - g.p).cross(&g.w[0]).transpose(),
        (g.a[1] - g.p).cross(&g.w[1]).transpose(),
        (g.a[2] - g.p).cross(&g.w[2]).transpose(),
    ]);
    Ok(PositionSolve {
        w_inv,
        position_from_orientation: -(w_inv * k) * POS_PER_ANGLE,
    })
}

impl OrientationMaps {
    /// `J_θ` and `J_rθ J_θ` at a configuration (docs/model.md §5), without the 33
    /// position-only columns.
    pub fn new(design: &Design, config: &Configuration) -> Result<Self, FirstOrderError> {
        Self::of_local(design, &config.local)
    }

    /// The same from the local geometry alone (what the grid analyses evaluate).
    pub fn of_local(design: &Design, g: &ChainGeometry) -> Result<Self, FirstOrderError> {
        let orientation = orientation_map(design, g)?;
        let ps = position_solve(g)?;
        Ok(Self {
            position: ps.position_from_orientation * orientation,
            orientation,
        })
    }
}

impl ErrorMaps {
    /// Computes `J_θ`, `J_rr`, `J_rθ` and `J_r` at a configuration (docs/model.md §5).
    pub fn new(design: &Design, config: &Configuration) -> Result<Self, FirstOrderError> {
        Self::of_local(design, &config.local)
    }

    /// The same from the local geometry alone.
    pub fn of_local(design: &Design, g: &ChainGeometry) -> Result<Self, FirstOrderError> {
        let orientation = orientation_map(design, g)?;
        let PositionSolve {
            w_inv,
            position_from_orientation,
        } = position_solve(g)?;
        let mut position_only = PositionOnlyMap::zeros();
        for (i, row) in position_entries(g).iter().enumerate() {
            let col = w_inv.column(i);
            for (m, v) in row.iter().enumerate() {
                position_only.set_column(11 * i + m, &(col * *v));
            }
        }
        let mut position = PositionMap::zeros();
        position
            .fixed_view_mut::<3, N_POSITION>(0, 0)
            .copy_from(&position_only);
        position
            .fixed_view_mut::<3, N_ORIENTATION>(0, N_POSITION)
            .copy_from(&(position_from_orientation * orientation));
        Ok(Self {
            orientation,
            position_only,
            position_from_orientation,
            position,
        })
    }

    /// First-order pose error `(Δr µm, θ µrad)` for a vector of the 48 source values in
    /// user units (position sources first, then orientation sources).
    pub fn apply(&self, sources: &[f64; N_SOURCES]) -> (Vec3, Vec3) {
        let all = SMatrix::<f64, N_SOURCES, 1>::from_column_slice(sources);
        let orient = SMatrix::<f64, N_ORIENTATION, 1>::from_column_slice(&sources[N_POSITION..]);
        (self.position * all, self.orientation * orient)
    }

    /// Indices (into the 48-column order) of sources whose column is zero at this
    /// configuration: every entry `≤ 1e-12 ×` the map's largest entry (docs/model.md §5). A
    /// position source is judged on `J_r`, an orientation source on both `J_θ` and `J_r`.
    pub fn zero_columns(&self) -> [bool; N_SOURCES] {
        let tol_r = 1e-12 * self.position.amax();
        let tol_t = 1e-12 * self.orientation.amax();
        std::array::from_fn(|k| {
            let pos_zero = self.position.column(k).amax() <= tol_r;
            if k < N_POSITION {
                pos_zero
            } else {
                pos_zero && self.orientation.column(k - N_POSITION).amax() <= tol_t
            }
        })
    }
}
