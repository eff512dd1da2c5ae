//! `band_hz = [lo, hi]`: a frequency band written as exactly two numbers. serde's `[f64; 2]`
//! reads the first two entries and drops the rest, so `[0.1, 20, "x", true, [1]]` passed as
//! 0.1–20 Hz; this type counts the entries and names every one it found when they are not
//! two numbers. Order and range (0 ≤ lo < hi, the frequency limit) are checked by the
//! validators, which know the key.
//!
//! Neighbours: uses nothing else in the crate; used by `study::optimisation::schema`,
//! `study::schema_shake`.

use serde::{de, Deserialize, Deserializer};

/// A band `[lo, hi]` in Hz as written (not yet checked for order or range).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandHz {
    /// Lower edge, Hz.
    pub lo: f64,
    /// Upper edge, Hz.
    pub hi: f64,
}

/// How a TOML value reads in a message: numbers and strings as written, others by kind.
fn describe(v: &toml::Value) -> String {
    match v {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(x) => x.to_string(),
        toml::Value::String(s) => format!("{s:?} (a string)"),
        toml::Value::Boolean(b) => format!("{b} (a boolean)"),
        toml::Value::Datetime(d) => format!("{d} (a date)"),
        toml::Value::Array(a) => format!("an array of {}", a.len()),
        toml::Value::Table(_) => "a table".to_string(),
    }
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(x) => Some(*x),
        _ => None,
    }
}

impl<'de> Deserialize<'de> for BandHz {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let expected = "expected two numbers [lo, hi] in Hz";
        let value = toml::Value::deserialize(d)?;
        let toml::Value::Array(entries) = &value else {
            return Err(de::Error::custom(format!(
                "{expected}, found {}",
                describe(&value)
            )));
        };
        match entries.iter().map(number).collect::<Vec<_>>().as_slice() {
            [Some(lo), Some(hi)] => Ok(BandHz { lo: *lo, hi: *hi }),
            _ => {
                let found: Vec<String> = entries.iter().map(describe).collect();
                let n = entries.len();
                let noun = if n == 1 { "entry" } else { "entries" };
                Err(de::Error::custom(format!(
                    "{expected}, found {n} {noun}: [{}]",
                    found.join(", ")
                )))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct Holder {
        band_hz: BandHz,
    }

    fn read(text: &str) -> Result<BandHz, String> {
        toml::from_str::<Holder>(text)
            .map(|h| h.band_hz)
            .map_err(|e| e.message().to_string())
    }

    #[test]
    fn two_numbers_are_a_band() {
        assert_eq!(
            read("band_hz = [10, 20.5]"),
            Ok(BandHz { lo: 10.0, hi: 20.5 })
        );
    }

    #[test]
    fn every_other_shape_is_refused_naming_what_was_found() {
        let e = read(r#"band_hz = [0.1, 20, "x", true, [1]]"#).unwrap_err();
        assert!(e.contains("expected two numbers [lo, hi] in Hz"), "{e}");
        assert!(e.contains("found 5 entries"), "{e}");
        assert!(
            e.contains("\"x\" (a string)") && e.contains("true (a boolean)"),
            "{e}"
        );
        for bad in [
            "band_hz = [1]",
            "band_hz = [1, 2, 3]",
            "band_hz = 5",
            r#"band_hz = [1, "2"]"#,
        ] {
            assert!(read(bad).is_err(), "{bad} was accepted");
        }
    }
}
