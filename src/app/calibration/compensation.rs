//! What commanding through a calibrated machine does at the pose shown.

/// What commanding through a calibrated machine does at the pose shown.
#[derive(Debug, Clone, PartialEq)]
pub struct Compensation {
    pub target: [f64; 3],
    pub nominal_deg: [f64; 3],
    pub compensated_deg: [f64; 3],
    /// The calibrated machine's P at the nominal angles and at the compensated ones.
    pub p_nominal: [f64; 3],
    pub p_compensated: [f64; 3],
}
