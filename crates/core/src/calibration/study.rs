//! One calibration as a review or a command asks for it (docs/model.md §12.4): the fit with
//! the outlier rule, the prior (given, or chosen by cross-validation on the poses the rule
//! kept), the held-out validation and the correlated pairs — the pipeline the command line,
//! the app and the report share, so the three give the same figures.

use super::identify::{self, Calibration, Options, RobustFit, Validation};
use super::{CalibrationError, Measurement};
use crate::design::Design;
use std::cell::Cell;

/// The prior on the 60 primitives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Prior {
    /// No prior: the identifiable combinations only.
    #[default]
    None,
    /// A zero-mean Gaussian of σ = `[µm, µrad]` on every length and angle primitive.
    Given([f64; 2]),
    /// The scale chosen by 5-fold cross-validation ([`identify::choose_prior`]).
    Auto,
}

impl Prior {
    /// Parses `UM,URAD`, `auto` or `none`; the error says what to give.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.trim() {
            "none" => Ok(Self::None),
            "auto" => Ok(Self::Auto),
            t => {
                let v: Vec<f64> = t
                    .split(',')
                    .map(|x| x.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| format!("'{t}': give UM,URAD, auto or none"))?;
                match v[..] {
                    [um, urad] => Self::given(um, urad),
                    _ => Err(format!("'{t}': give two numbers UM,URAD, auto or none")),
                }
            }
        }
    }

    /// A given prior, both scales positive and finite.
    pub fn given(um: f64, urad: f64) -> Result<Self, String> {
        if [um, urad].iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(Self::Given([um, urad]))
        } else {
            Err(format!(
                "{um}, {urad}: the prior's µm and µrad must be positive numbers"
            ))
        }
    }

    /// The text [`Prior::parse`] reads back.
    pub fn arg(&self) -> String {
        match self {
            Self::None => "none".into(),
            Self::Auto => "auto".into(),
            Self::Given([um, urad]) => format!("{um},{urad}"),
        }
    }
}

/// How a calibration is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Identify the measuring frame's rigid transform too.
    pub register: bool,
    /// The outlier rule (docs/model.md §12.4 "Outliers").
    pub robust: bool,
    pub prior: Prior,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            register: false,
            robust: true,
            prior: Prior::None,
        }
    }
}

/// The largest |ρ| between two identified values that is not flagged as correlated.
pub const CORRELATED: f64 = 0.8;

/// A calibration study: the fit (of the poses kept), the prior used, the held-out
/// validation, and the correlated pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub fit: RobustFit,
    /// The prior's scales as used (`None`: no prior).
    pub prior: Option<[f64; 2]>,
    /// Whether they were chosen by cross-validation.
    pub prior_chosen: bool,
    pub validation: Option<Validation>,
    /// `(a, b, ρ)`, parameter indices, |ρ| > [`CORRELATED`], largest first.
    pub correlated: Vec<(usize, usize, f64)>,
}

impl Study {
    /// The calibration.
    pub fn cal(&self) -> &Calibration {
        &self.fit.cal
    }
}

/// Runs a study of measurements `m` (and held-out poses `held`, not fitted). `observe` is
/// told the stage (`"fit"`, `"prior"`, `"validation"`) and its fraction; when it returns
/// false the study stops with [`CalibrationError::Cancelled`]; a held-out row the model
/// cannot reach is [`CalibrationError::HeldOut`].
pub fn study(
    design: &Design,
    m: &[Measurement],
    settings: Settings,
    held: Option<&[Measurement]>,
    observe: &dyn Fn(&'static str, f64) -> bool,
) -> Result<Study, CalibrationError> {
    let options = Options {
        register: settings.register,
        prior: match settings.prior {
            Prior::Given(p) => Some(p),
            _ => None,
        },
    };
    // The fit's share of the progress: its iterations, each refit by the outlier rule
    // starting the count again.
    let iterations = identify::MAX_ITERATIONS as f64;
    let fit_stage = |it: usize| observe("fit", (it as f64 / iterations).min(1.0));
    let mut fit = identify::calibrate_robust(design, m, options, settings.robust, &fit_stage)?;
    let mut prior = options.prior;
    if settings.prior == Prior::Auto {
        let kept: Vec<Measurement> = fit.kept.iter().map(|&i| m[i]).collect();
        // The cross-validation's fits, counted where a fit's iteration count starts again.
        let fits = identify::PRIOR_GRID.len() * 5;
        let (done, last) = (Cell::new(0usize), Cell::new(usize::MAX));
        let prior_stage = |it: usize| {
            if it <= last.get() {
                done.set(done.get() + 1);
            }
            last.set(it);
            observe("prior", (done.get() as f64 / fits as f64).min(1.0))
        };
        let (p, _) = identify::choose_prior(design, &kept, options, &prior_stage)?;
        let o = Options {
            prior: Some(p),
            ..options
        };
        let cal = identify::calibrate_observed(design, &kept, o, &fit_stage)?;
        fit = RobustFit { cal, ..fit };
        prior = Some(p);
    }
    let validation = match held {
        Some(h) => {
            if !observe("validation", 0.0) {
                return Err(CalibrationError::Cancelled);
            }
            Some(
                identify::validate(design, &fit.cal, h).map_err(|e| match e {
                    CalibrationError::Row { row, message } => {
                        CalibrationError::HeldOut { row, message }
                    }
                    e => e,
                })?,
            )
        }
        None => None,
    };
    let correlated = identify::correlated(&fit.cal, CORRELATED);
    Ok(Study {
        fit,
        prior,
        prior_chosen: settings.prior == Prior::Auto,
        validation,
        correlated,
    })
}
