//! What a command runs with: the tolerance set (`--tolerances`, the review's, else the
//! certified optimum) and the correlation of the orientation sources (`--correlation`, the
//! tolerances file's, the review's, else none).

use anyhow::{Result, anyhow};
use fullcircle::analysis::allocation;
use fullcircle::analysis::correlation::Correlation;
use fullcircle::design::Design;
use fullcircle::review::Review;
use std::path::Path;

/// The tolerance set of `--tolerances` (read at `--cp` when given, else at its own cp), else
/// the review's, else `None` (the caller's default), with where it came from.
pub(super) fn tolerance_set(
    file: Option<&Path>,
    review: Option<&Review>,
    cp: Option<f64>,
) -> Result<(Option<allocation::ToleranceSet>, String)> {
    if let Some(c) = cp {
        allocation::check_cp(c).map_err(|m| anyhow!("--cp: {m}"))?;
    }
    if let Some(p) = file {
        let set =
            allocation::read_tolerance_set(p, cp).map_err(|e| anyhow!("--tolerances: {e}"))?;
        return Ok((Some(set), p.display().to_string()));
    }
    if let Some(r) = review
        && let Some(sigma) = r.sigma
    {
        // A [tolerance] table was read at the review's cp; --cp reads it at its own.
        let own = r.cp.unwrap_or(1.0);
        let sigma = r.sigma_at_cp(cp.unwrap_or(own)).unwrap_or(sigma);
        let set = allocation::ToleranceSet {
            sigma,
            cp: cp.unwrap_or(own),
            distribution: r.distribution,
            shift: r.shift,
        };
        return Ok((Some(set), "the review's tolerance set".into()));
    }
    Ok((None, "the certified optimum".into()))
}

/// The correlation of the orientation sources: `--correlation FILE`'s (which must hold a
/// `[correlation]` table), else the `--tolerances` file's, else the review's, else none.
pub fn correlation_for(
    file: Option<&Path>,
    tolerances: Option<&Path>,
    review: Option<&Review>,
) -> Result<Correlation> {
    if let Some(f) = file {
        return fullcircle::analysis::correlation::read_correlation(f)
            .map_err(|e| anyhow!("--correlation {e}"))?
            .ok_or_else(|| anyhow!("--correlation '{}': no [correlation] table", f.display()));
    }
    if let Some(t) = tolerances
        && let Some(c) = fullcircle::analysis::correlation::read_correlation(t)
            .map_err(|e| anyhow!("--tolerances {e}"))?
    {
        return Ok(c);
    }
    Ok(review.map(|r| r.correlation.clone()).unwrap_or_default())
}

/// The certified optimum under a correlation as a tolerance set, at `--cp` (default 1).
pub(super) fn default_set_with(
    design: &Design,
    cp: Option<f64>,
    correlation: &Correlation,
) -> Result<allocation::ToleranceSet> {
    if correlation.is_independent() {
        return default_set(design, cp);
    }
    let problem = allocation::Problem::compute_with(
        design,
        fullcircle::analysis::workspace::DEFAULT_GRID,
        correlation,
    );
    let sigma = fullcircle::analysis::allocation::optimum::solve(&problem)
        .map_err(|e| anyhow!("certified optimum: {e}"))?
        .evaluation
        .sigma;
    Ok(allocation::ToleranceSet {
        cp: cp.unwrap_or(1.0),
        ..allocation::ToleranceSet::of_sigma(sigma)
    })
}

/// The certified optimum as a tolerance set, at `--cp` (default 1).
fn default_set(design: &Design, cp: Option<f64>) -> Result<allocation::ToleranceSet> {
    let sigma = fullcircle::analysis::allocation::optimum::default_sigma(design)
        .map_err(|e| anyhow!("certified optimum: {e}"))?;
    Ok(allocation::ToleranceSet {
        cp: cp.unwrap_or(1.0),
        ..allocation::ToleranceSet::of_sigma(sigma)
    })
}
