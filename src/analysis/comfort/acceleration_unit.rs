//! The unit of a recorded acceleration. ISO 2631-1 states its measures and its comfort bands
//! in m/s², so a record is converted once, at the edge, from the unit its user states.
//!
//! Neighbours: uses nothing else in the crate; used by `commands::comfort`.

use std::fmt;

/// Standard acceleration of gravity g_n = 9.806 65 m/s² (ISO 80000-3; CGPM 1901).
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// A unit of acceleration a record may be written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AccelerationUnit {
    /// m/s² (the standard's unit).
    MetrePerSecondSquared,
    /// mm/s².
    MillimetrePerSecondSquared,
    /// Multiples of standard gravity g_n.
    StandardGravity,
    /// in/s² (the thesis's unit; 1 in = 0.0254 m exactly).
    InchPerSecondSquared,
    /// ft/s² (1 ft = 0.3048 m exactly).
    FootPerSecondSquared,
}

/// Every unit with its command-line spelling, its column-name suffix and its label.
const UNITS: [(AccelerationUnit, &str, &str, &str); 5] = [
    (
        AccelerationUnit::MetrePerSecondSquared,
        "m/s2",
        "_m_s2",
        "m/s²",
    ),
    (
        AccelerationUnit::MillimetrePerSecondSquared,
        "mm/s2",
        "_mm_s2",
        "mm/s²",
    ),
    (AccelerationUnit::StandardGravity, "g", "_g", "g"),
    (
        AccelerationUnit::InchPerSecondSquared,
        "in/s2",
        "_in_s2",
        "in/s²",
    ),
    (
        AccelerationUnit::FootPerSecondSquared,
        "ft/s2",
        "_ft_s2",
        "ft/s²",
    ),
];

impl AccelerationUnit {
    /// The command-line spellings, for messages.
    pub const SPELLINGS: &'static str = "m/s2, mm/s2, g, in/s2, ft/s2";

    /// From a spelling: `m/s2`, `m/s^2` or `m/s²` (likewise mm, in, ft), or `g`; case-blind.
    pub fn parse(s: &str) -> Option<AccelerationUnit> {
        let s = s.trim().to_ascii_lowercase().replace("s^2", "s2");
        let s = s.replace("s²", "s2");
        UNITS.iter().find(|u| u.1 == s).map(|u| u.0)
    }

    /// The unit a column name states, by the rule the README documents: a bracketed or
    /// parenthesised unit at its end (`a [in/s²]`, `seat_z (g)`), or one of the suffixes
    /// `_m_s2`, `_mm_s2`, `_g`, `_in_s2`, `_ft_s2` (`accel_in_s2`). `None` when it states none.
    pub fn from_column_name(name: &str) -> Option<AccelerationUnit> {
        let name = name.trim();
        for (open, close) in [('[', ']'), ('(', ')')] {
            if let Some(inner) = name
                .strip_suffix(close)
                .and_then(|rest| rest.rfind(open).map(|i| &rest[i + 1..]))
            {
                return AccelerationUnit::parse(inner);
            }
        }
        let lower = name.to_ascii_lowercase();
        // Longest suffix first: `_mm_s2` also ends in `_m_s2`'s letters only after `m`.
        let mut by_length: Vec<_> = UNITS.iter().collect();
        by_length.sort_by_key(|u| std::cmp::Reverse(u.2.len()));
        by_length
            .into_iter()
            .find(|u| lower.ends_with(u.2) && lower.len() > u.2.len())
            .map(|u| u.0)
    }

    /// Metres per second squared in one of this unit.
    pub fn to_metres_per_second_squared(self) -> f64 {
        match self {
            AccelerationUnit::MetrePerSecondSquared => 1.0,
            AccelerationUnit::MillimetrePerSecondSquared => 1e-3,
            AccelerationUnit::StandardGravity => STANDARD_GRAVITY,
            AccelerationUnit::InchPerSecondSquared => 0.0254,
            AccelerationUnit::FootPerSecondSquared => 0.3048,
        }
    }

    /// The label written beside values (`in/s²`).
    pub fn label(self) -> &'static str {
        UNITS.iter().find(|u| u.0 == self).map_or("", |u| u.3)
    }

    /// The unit of VDV, this unit times s^0.25 (`in/s^1.75`).
    pub fn vdv_label(self) -> String {
        match self {
            AccelerationUnit::StandardGravity => "g·s^0.25".into(),
            u => format!("{}^1.75", u.label().trim_end_matches('²')),
        }
    }
}

impl fmt::Display for AccelerationUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use AccelerationUnit::*;

    #[test]
    fn spellings_and_column_names() {
        assert_eq!(AccelerationUnit::parse("in/s2"), Some(InchPerSecondSquared));
        assert_eq!(AccelerationUnit::parse("M/S²"), Some(MetrePerSecondSquared));
        assert_eq!(
            AccelerationUnit::parse("ft/s^2"),
            Some(FootPerSecondSquared)
        );
        assert_eq!(AccelerationUnit::parse("m/s"), None);
        let col = AccelerationUnit::from_column_name;
        assert_eq!(col("accel_in_s2"), Some(InchPerSecondSquared));
        assert_eq!(col("seat_mm_s2"), Some(MillimetrePerSecondSquared));
        assert_eq!(col("floor_m_s2"), Some(MetrePerSecondSquared));
        assert_eq!(col("a [in/s²]"), Some(InchPerSecondSquared));
        assert_eq!(col("seat_z (g)"), Some(StandardGravity));
        assert_eq!(col("seat_z_g"), Some(StandardGravity));
        assert_eq!(col("seat_z"), None);
        assert_eq!(col("_g"), None);
        // A bracket that names no acceleration unit states none (the command then asks).
        assert_eq!(col("a [mph]"), None);
    }

    #[test]
    fn exact_factors() {
        assert_eq!(InchPerSecondSquared.to_metres_per_second_squared(), 0.0254);
        assert_eq!(StandardGravity.to_metres_per_second_squared(), 9.80665);
        assert_eq!(InchPerSecondSquared.vdv_label(), "in/s^1.75");
    }
}
