//! Frequency grids.
//!
//! Neighbours: uses nothing else in the crate; used by `study::optimisation`, `study::validate`.

/// Where a frequency response is sampled.
#[derive(Clone, Debug, PartialEq)]
pub enum FrequencyGrid {
    /// The grid of programme DAMP14 (A.1.3): 0.25–4 Hz by 0.25, 5–30 Hz by 1, then 40, 60,
    /// 80 and 100 Hz (46 points).
    Thesis,
    /// `points` evenly spaced from `start_hz` to `stop_hz` inclusive.
    Linear {
        /// First frequency, Hz.
        start_hz: f64,
        /// Last frequency, Hz.
        stop_hz: f64,
        /// Number of points (≥ 2).
        points: usize,
    },
    /// `points` logarithmically spaced from `start_hz` (> 0) to `stop_hz` inclusive.
    Log {
        /// First frequency, Hz.
        start_hz: f64,
        /// Last frequency, Hz.
        stop_hz: f64,
        /// Number of points (≥ 2).
        points: usize,
    },
    /// Listed frequencies, ascending.
    Values(Vec<f64>),
}

impl FrequencyGrid {
    /// The frequencies, Hz, ascending.
    pub fn frequencies(&self) -> Vec<f64> {
        match self {
            FrequencyGrid::Thesis => {
                // Integer steps, so the grid is exact rather than accumulated in floating point.
                let mut f: Vec<f64> = (1..=16).map(|i| i as f64 * 0.25).collect();
                f.extend((5..=30).map(|i| i as f64));
                f.extend([40.0, 60.0, 80.0, 100.0]);
                f
            }
            FrequencyGrid::Linear {
                start_hz,
                stop_hz,
                points,
            } => (0..*points)
                .map(|i| start_hz + (stop_hz - start_hz) * i as f64 / (*points - 1) as f64)
                .collect(),
            FrequencyGrid::Log {
                start_hz,
                stop_hz,
                points,
            } => {
                let ratio = (stop_hz / start_hz).ln();
                (0..*points)
                    .map(|i| start_hz * (ratio * i as f64 / (*points - 1) as f64).exp())
                    .collect()
            }
            FrequencyGrid::Values(v) => v.clone(),
        }
    }

    /// Parse the CLI's `START:STOP:POINTS` (linear).
    pub fn parse_linear(text: &str) -> Result<FrequencyGrid, String> {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(format!(
                "expected START:STOP:POINTS (e.g. 0.5:30:300), found `{text}`"
            ));
        }
        let start: f64 = parts[0]
            .trim()
            .parse()
            .map_err(|_| format!("START `{}` is not a number", parts[0]))?;
        let stop: f64 = parts[1]
            .trim()
            .parse()
            .map_err(|_| format!("STOP `{}` is not a number", parts[1]))?;
        let points: usize = parts[2]
            .trim()
            .parse()
            .map_err(|_| format!("POINTS `{}` is not a whole number", parts[2]))?;
        check_band(start, stop)?;
        if points < 2 {
            return Err(format!("POINTS must be at least 2, found {points}"));
        }
        Ok(FrequencyGrid::Linear {
            start_hz: start,
            stop_hz: stop,
            points,
        })
    }
}

/// A frequency band must be finite, non-negative and have stop > start.
pub fn check_band(start_hz: f64, stop_hz: f64) -> Result<(), String> {
    if !start_hz.is_finite() || !stop_hz.is_finite() {
        return Err(format!(
            "band limits must be finite, found {start_hz}..{stop_hz}"
        ));
    }
    if start_hz < 0.0 {
        return Err(format!("start must be ≥ 0 Hz, found {start_hz}"));
    }
    if stop_hz < start_hz {
        return Err(format!(
            "inverted band: start {start_hz} Hz is above stop {stop_hz} Hz"
        ));
    }
    if stop_hz == start_hz {
        return Err(format!("empty band: start and stop are both {start_hz} Hz"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_grid_has_46_points() {
        let f = FrequencyGrid::Thesis.frequencies();
        assert_eq!(f.len(), 46);
        assert_eq!(f[0], 0.25);
        assert_eq!(f[15], 4.0);
        assert_eq!(f[16], 5.0);
        assert_eq!(*f.last().unwrap(), 100.0);
    }

    #[test]
    fn cli_grid_rejects_inverted_and_empty() {
        assert!(FrequencyGrid::parse_linear("20:10:5")
            .unwrap_err()
            .contains("inverted"));
        assert!(FrequencyGrid::parse_linear("5:5:5")
            .unwrap_err()
            .contains("empty"));
        assert!(FrequencyGrid::parse_linear("1:5:1").is_err());
        assert!(FrequencyGrid::parse_linear("1:5").is_err());
        assert_eq!(
            FrequencyGrid::parse_linear("0:10:11")
                .unwrap()
                .frequencies()[3],
            3.0
        );
    }
}
