//! ISO 2631-1:1997 Annex C (informative), C.2.3: the likely reactions of passengers of public
//! transport to a weighted r.m.s. acceleration, in m/s². The standard's bands overlap on
//! purpose (reactions vary between people), so a value can carry two names; all that apply
//! are given.
//!
//! Neighbours: uses nothing else in the crate; used by `commands::comfort`.

/// One band of Annex C: the reaction and its range in m/s² (`None`: open-ended).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReactionBand {
    /// The standard's words.
    pub reaction: &'static str,
    /// Lower edge, m/s² (inclusive), if any.
    pub from: Option<f64>,
    /// Upper edge, m/s² (inclusive, or exclusive for the open first band), if any.
    pub to: Option<f64>,
}

/// Annex C's bands, in the standard's order.
pub const ANNEX_C: [ReactionBand; 6] = [
    ReactionBand {
        reaction: "not uncomfortable",
        from: None,
        to: Some(0.315),
    },
    ReactionBand {
        reaction: "a little uncomfortable",
        from: Some(0.315),
        to: Some(0.63),
    },
    ReactionBand {
        reaction: "fairly uncomfortable",
        from: Some(0.5),
        to: Some(1.0),
    },
    ReactionBand {
        reaction: "uncomfortable",
        from: Some(0.8),
        to: Some(1.6),
    },
    ReactionBand {
        reaction: "very uncomfortable",
        from: Some(1.25),
        to: Some(2.5),
    },
    ReactionBand {
        reaction: "extremely uncomfortable",
        from: Some(2.0),
        to: None,
    },
];

impl ReactionBand {
    /// Whether a_w (m/s²) lies in the band: "less than 0.315", "0.315 to 0.63" …, "greater
    /// than 2".
    pub fn contains(&self, aw: f64) -> bool {
        match (self.from, self.to) {
            (None, Some(to)) => aw < to,
            (Some(from), Some(to)) => (from..=to).contains(&aw),
            (Some(from), None) => aw > from,
            (None, None) => true,
        }
    }

    /// The band as the standard prints it (`0.315 m/s² to 0.63 m/s²`).
    pub fn range_text(&self) -> String {
        match (self.from, self.to) {
            (None, Some(to)) => format!("< {to} m/s²"),
            (Some(from), Some(to)) => format!("{from}–{to} m/s²"),
            (Some(from), None) => format!("> {from} m/s²"),
            (None, None) => String::new(),
        }
    }
}

/// Every Annex C band holding a_w (m/s²); empty only for a non-finite or negative value.
pub fn comfort_reactions(aw: f64) -> Vec<ReactionBand> {
    if !(aw.is_finite() && aw >= 0.0) {
        return Vec::new();
    }
    ANNEX_C.iter().copied().filter(|b| b.contains(aw)).collect()
}

/// The reactions of a_w as one phrase: `fairly uncomfortable (0.5–1 m/s²); uncomfortable
/// (0.8–1.6 m/s²)`.
pub fn comfort_reaction_text(aw: f64) -> String {
    comfort_reactions(aw)
        .iter()
        .map(|b| format!("{} ({})", b.reaction, b.range_text()))
        .collect::<Vec<_>>()
        .join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(aw: f64) -> Vec<&'static str> {
        comfort_reactions(aw).iter().map(|b| b.reaction).collect()
    }

    #[test]
    fn bands_of_annex_c_overlap_as_printed() {
        assert_eq!(names(0.2), ["not uncomfortable"]);
        assert_eq!(names(0.315), ["a little uncomfortable"]);
        assert_eq!(
            names(0.55),
            ["a little uncomfortable", "fairly uncomfortable"]
        );
        assert_eq!(names(0.7), ["fairly uncomfortable"]);
        assert_eq!(names(0.9), ["fairly uncomfortable", "uncomfortable"]);
        assert_eq!(names(1.3), ["uncomfortable", "very uncomfortable"]);
        assert_eq!(
            names(2.2),
            ["very uncomfortable", "extremely uncomfortable"]
        );
        assert_eq!(names(3.0), ["extremely uncomfortable"]);
        assert!(names(f64::NAN).is_empty());
        assert_eq!(
            comfort_reaction_text(0.9),
            "fairly uncomfortable (0.5–1 m/s²); uncomfortable (0.8–1.6 m/s²)"
        );
    }
}
