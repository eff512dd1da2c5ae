//! A measured damper characteristic (figs 4.12–4.14): peak resistance on the extension
//! (rebound) and compression (bump) strokes against peak piston velocity, as a carding
//! machine gives it (§4.1.2). Forces are magnitudes on both strokes.
//!
//! Neighbours: uses nothing else in the crate.

/// What is wrong with a characteristic, by row (1-based, counting the first data row as 1)
/// and column name, so a caller can name the file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// Fewer rows than any area rule needs.
    #[error("{rows} data row(s); a characteristic needs at least 2 (velocity 0 and one more)")]
    TooFewRows {
        /// Rows found.
        rows: usize,
    },
    /// A value that is not a finite number.
    #[error("row {row}, column `{column}`: {value} is not a finite number")]
    NotFinite {
        /// 1-based data row.
        row: usize,
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// A negative velocity or force (both are magnitudes).
    #[error("row {row}, column `{column}`: {value} is negative; velocities and forces are magnitudes (≥ 0) on both strokes")]
    Negative {
        /// 1-based data row.
        row: usize,
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// The velocities do not rise strictly.
    #[error("row {row}, column `velocity`: {value} does not exceed the previous row's {previous}; velocities must increase strictly")]
    NotIncreasing {
        /// 1-based data row.
        row: usize,
        /// The value.
        value: f64,
        /// The previous row's velocity.
        previous: f64,
    },
    /// The table does not start at zero piston velocity, where the stroke areas start.
    #[error("row 1, column `velocity`: {value}; the first row must be at velocity 0, where the areas under the characteristic start (eq. 3.2.1(3))")]
    DoesNotStartAtZero {
        /// The first velocity.
        value: f64,
    },
}

/// A damper characteristic: K (velocity) against extension and compression resistance.
#[derive(Clone, Debug, PartialEq)]
pub struct DamperCurve {
    velocity: Vec<f64>,
    extension: Vec<f64>,
    compression: Vec<f64>,
}

impl DamperCurve {
    /// Check and build a characteristic from its three columns (equal lengths).
    pub fn new(
        velocity: Vec<f64>,
        extension: Vec<f64>,
        compression: Vec<f64>,
    ) -> Result<DamperCurve, CurveError> {
        debug_assert!(velocity.len() == extension.len() && velocity.len() == compression.len());
        for (i, ((&v, &e), &c)) in velocity
            .iter()
            .zip(&extension)
            .zip(&compression)
            .enumerate()
        {
            let row = i + 1;
            for (column, value) in [
                ("velocity", v),
                ("extension_force", e),
                ("compression_force", c),
            ] {
                if !value.is_finite() {
                    return Err(CurveError::NotFinite { row, column, value });
                }
                if value < 0.0 {
                    return Err(CurveError::Negative { row, column, value });
                }
            }
            if i > 0 && v <= velocity[i - 1] {
                return Err(CurveError::NotIncreasing {
                    row,
                    value: v,
                    previous: velocity[i - 1],
                });
            }
        }
        if velocity.len() < 2 {
            return Err(CurveError::TooFewRows {
                rows: velocity.len(),
            });
        }
        if velocity[0] != 0.0 {
            return Err(CurveError::DoesNotStartAtZero { value: velocity[0] });
        }
        Ok(DamperCurve {
            velocity,
            extension,
            compression,
        })
    }

    /// A linear damper of rate `rate` tabulated at 0 and `max_velocity` (for dampers the
    /// thesis gives as a rate, A.2.1 1.(i) and 2.(i)).
    pub fn linear(rate: f64, max_velocity: f64) -> DamperCurve {
        DamperCurve {
            velocity: vec![0.0, max_velocity],
            extension: vec![0.0, rate * max_velocity],
            compression: vec![0.0, rate * max_velocity],
        }
    }

    /// Tabulated piston velocities.
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }

    /// Extension (rebound) resistance at each velocity.
    pub fn extension(&self) -> &[f64] {
        &self.extension
    }

    /// Compression (bump) resistance at each velocity.
    pub fn compression(&self) -> &[f64] {
        &self.compression
    }

    /// The highest tabulated velocity (the default velocity limit K).
    pub fn max_velocity(&self) -> f64 {
        self.velocity[self.velocity.len() - 1]
    }

    /// The table cut at velocity `k` (0 < k ≤ max), the end ordinates interpolated linearly.
    pub(crate) fn truncated(&self, k: f64) -> DamperCurve {
        let mut out = DamperCurve {
            velocity: Vec::new(),
            extension: Vec::new(),
            compression: Vec::new(),
        };
        for i in 0..self.velocity.len() {
            if self.velocity[i] < k {
                out.velocity.push(self.velocity[i]);
                out.extension.push(self.extension[i]);
                out.compression.push(self.compression[i]);
            }
        }
        out.velocity.push(k);
        out.extension
            .push(interpolate(&self.velocity, &self.extension, k));
        out.compression
            .push(interpolate(&self.velocity, &self.compression, k));
        out
    }
}

/// Piecewise-linear interpolation of (xs, ys) at x inside [xs[0], xs[last]].
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let j = xs.partition_point(|&v| v < x).clamp(1, xs.len() - 1);
    let t = (x - xs[j - 1]) / (xs[j] - xs[j - 1]);
    ys[j - 1] + t * (ys[j] - ys[j - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_each_kind_of_bad_row() {
        let ok = || vec![0.0, 1.0, 2.0];
        assert_eq!(
            DamperCurve::new(vec![0.0], vec![0.0], vec![0.0]),
            Err(CurveError::TooFewRows { rows: 1 })
        );
        assert!(matches!(
            DamperCurve::new(vec![0.0, 2.0, 1.0], ok(), ok()),
            Err(CurveError::NotIncreasing { row: 3, .. })
        ));
        assert!(matches!(
            DamperCurve::new(ok(), vec![0.0, f64::NAN, 1.0], ok()),
            Err(CurveError::NotFinite {
                row: 2,
                column: "extension_force",
                ..
            })
        ));
        assert!(matches!(
            DamperCurve::new(ok(), ok(), vec![0.0, -1.0, 1.0]),
            Err(CurveError::Negative {
                row: 2,
                column: "compression_force",
                ..
            })
        ));
        assert!(matches!(
            DamperCurve::new(vec![1.0, 2.0, 3.0], ok(), ok()),
            Err(CurveError::DoesNotStartAtZero { .. })
        ));
    }

    #[test]
    fn truncation_interpolates_the_end_ordinate() {
        let c = DamperCurve::new(
            vec![0.0, 4.0, 8.0],
            vec![0.0, 40.0, 60.0],
            vec![0.0, 20.0, 40.0],
        )
        .unwrap();
        let t = c.truncated(6.0);
        assert_eq!(t.velocity(), &[0.0, 4.0, 6.0]);
        assert_eq!(t.extension(), &[0.0, 40.0, 50.0]);
        assert_eq!(t.compression(), &[0.0, 20.0, 30.0]);
    }
}
