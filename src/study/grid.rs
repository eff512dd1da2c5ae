//! Frequency grids.
//!
//! Neighbours: uses nothing else in the crate; used by `study::optimisation`, `study::validate`.

/// Highest frequency a grid or band may reach, Hz. Vehicle vibration ends well below 1 kHz
/// (the thesis stops at 100 Hz); the limit keeps plot axes and `ω²` terms finite.
pub const MAX_FREQUENCY_HZ: f64 = 1.0e5;

/// Most points a grid may have: a dense sweep of a 40-DOF model at this size takes seconds and
/// a few MB; `points = 1e9` would allocate ~100 GB before failing.
pub const MAX_GRID_POINTS: usize = 100_000;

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

    /// Parse the CLI's `START:STOP:POINTS[:linear|:log]` (linear unless `:log`).
    pub fn parse_linear(text: &str) -> Result<FrequencyGrid, String> {
        let parts: Vec<&str> = text.split(':').collect();
        let log = match parts.get(3).map(|s| s.trim()) {
            None | Some("linear") if parts.len() <= 4 => false,
            Some("log") if parts.len() == 4 => true,
            _ => {
                return Err(format!(
                    "expected START:STOP:POINTS[:log] (e.g. 0.5:30:300 or 0.5:30:300:log), found `{text}`"
                ))
            }
        };
        if parts.len() < 3 {
            return Err(format!(
                "expected START:STOP:POINTS[:log] (e.g. 0.5:30:300 or 0.5:30:300:log), found `{text}`"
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
        check_points(points)?;
        if log {
            if start <= 0.0 {
                return Err(format!("a log grid needs START > 0, found {start}"));
            }
            return Ok(FrequencyGrid::Log {
                start_hz: start,
                stop_hz: stop,
                points,
            });
        }
        Ok(FrequencyGrid::Linear {
            start_hz: start,
            stop_hz: stop,
            points,
        })
    }
}

/// A grid has 2 to [`MAX_GRID_POINTS`] points.
pub fn check_points(points: usize) -> Result<(), String> {
    if points < 2 {
        return Err(format!("expected at least 2 points, found {points}"));
    }
    if points > MAX_GRID_POINTS {
        return Err(format!(
            "expected at most {MAX_GRID_POINTS} points (the documented limit), found {points}"
        ));
    }
    Ok(())
}

/// A frequency band must be finite, non-negative, at most [`MAX_FREQUENCY_HZ`] and have
/// stop > start.
pub fn check_band(start_hz: f64, stop_hz: f64) -> Result<(), String> {
    if !start_hz.is_finite() || !stop_hz.is_finite() {
        return Err(format!(
            "band limits must be finite, found {start_hz}..{stop_hz}"
        ));
    }
    if stop_hz > MAX_FREQUENCY_HZ {
        return Err(format!(
            "out of range: expected frequencies up to {MAX_FREQUENCY_HZ} Hz (the documented limit), found {stop_hz:e} Hz"
        ));
    }
    if start_hz < 0.0 {
        return Err(format!("start must be ≥ 0 Hz, found {start_hz}"));
    }
    // A log grid from 1e-300 Hz spans 300 decades: 15 s and 1.6 GB to draw its axis.
    let lowest = super::magnitude::MAGNITUDE_RANGE.0;
    if start_hz > 0.0 && start_hz < lowest {
        return Err(format!(
            "out of range: expected a start of 0 or from {lowest:e} Hz, found {start_hz:e} Hz"
        ));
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
        assert!(FrequencyGrid::parse_linear("1:2:1000000000")
            .unwrap_err()
            .contains("at most 100000 points"));
        assert!(FrequencyGrid::parse_linear("1:1e300:10")
            .unwrap_err()
            .contains("out of range"));
        assert!(FrequencyGrid::parse_linear("1:5:5:cubic").is_err());
        assert!(FrequencyGrid::parse_linear("0:5:5:log").is_err());
        assert_eq!(
            FrequencyGrid::parse_linear("1:100:3:log")
                .unwrap()
                .frequencies()[1],
            10.000000000000002
        );
        assert_eq!(
            FrequencyGrid::parse_linear("0:10:11")
                .unwrap()
                .frequencies()[3],
            3.0
        );
    }
}
