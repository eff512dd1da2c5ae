//! The data files `[simulation]` names (force history, road profile, damper curves): read
//! with both places in an error (the study's line and key, the file's line and column), and
//! a damper curve too steep for the integrator refused at its key.
//!
//! Neighbours: uses `model::nonlinear`, `record`, `study::error`; used by `study::simulation`.

use toml::Spanned;

use super::{Context, Result};
use crate::model::nonlinear::DamperCurve;
use crate::model::Attachment;
use crate::record::{read_columns, Columns};

/// Largest damper-curve rate per mass, 1/s, that `simulate` integrates (c/m of the steepest
/// segment on the lightest body it moves). The shipped struts give about 40 per s; 1e7 keeps
/// the explicit step above about 3e-7 s.
pub const MAX_CURVE_RATE_PER_MASS: f64 = 1.0e7;

impl Context<'_> {
    /// The columns of the data file named at `key`, the first ascending; an error names the
    /// study's line and key as well as the data file's line and column.
    pub(super) fn data_columns(
        &self,
        file: &Spanned<String>,
        key: &str,
        names: &[&str],
    ) -> Result<Columns> {
        read_columns(&self.data_path(file), names, 2)
            .and_then(|cols| cols.ascending(0).map(|_| cols))
            .map_err(|e| self.loc.data_file(file.span(), key, e))
    }

    /// A damper curve whose steepest segment c over the lightest body it moves m gives
    /// c/m > [`MAX_CURVE_RATE_PER_MASS`] is refused: the explicit integrator's stable step is
    /// about 3.3·m/c, so a curve with 1e-12 in/s velocity steps asked for ~1e14 steps per
    /// second and ran for minutes before giving up.
    pub(super) fn curve_within_step_limit(
        &self,
        curve: &DamperCurve,
        connector: usize,
        file: &Spanned<String>,
        key: &str,
    ) -> Result<()> {
        let c = &self.network.connectors[connector];
        let lightest = [c.a, c.b]
            .iter()
            .filter_map(|end| match end {
                Attachment::Body { body, .. } => Some(self.network.bodies[*body].mass()),
                Attachment::Ground => None,
            })
            .fold(f64::INFINITY, f64::min);
        let (rate, v0, v1) = curve.steepest_rate();
        if lightest.is_finite() && rate / lightest > MAX_CURVE_RATE_PER_MASS {
            return self.err(
                file.span(),
                key,
                format!(
                    "{}: the segment from {v0} to {v1} (velocity) has a rate of {rate:.4e} {} on \
                     a body of mass {lightest} {}: c/m = {:.3e} per s, past the limit of \
                     {MAX_CURVE_RATE_PER_MASS:e} per s (the time step would be under 3e-7 s; see \
                     docs/limits.md); expected velocity steps in the study's units (a \
                     velocity column in m/s for an imperial study is 39× too steep, 1e-12 steps \
                     are a unit slip)",
                    file.get_ref(),
                    self.units.damping(),
                    self.units.mass(),
                    rate / lightest
                ),
            );
        }
        Ok(())
    }
}
