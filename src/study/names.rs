//! The one rule for every name a user gives (bodies, connectors, cases, outputs, load cases,
//! estimates, variables, constraints, robust parameters, layout variables, Pareto measures,
//! powertrain points, mounts and the powertrain itself).
//!
//! Names become file names (`frf_<output>.svg`), CSV headers and cells, and dotted keys in
//! messages (`variables.<name>.lower`), so one rule keeps all three safe: 1 to 64 ASCII
//! characters, letters, digits, `_` or `-`, the first a letter. No space, `/`, `.`, comma,
//! quote, control character or emoji can then reach a path, a column or a key.
//!
//! Neighbours: uses nothing else in the crate; used by `study::validator`,
//! `study::optimisation`, `study::powertrain`.

/// Longest name (characters): 64 is ample for a descriptive one.
pub const MAX_NAME_CHARS: usize = 64;

/// The rule in words, for messages and the reference.
pub const NAME_RULE: &str =
    "1 to 64 characters: ASCII letters, digits, `_` or `-`, starting with a letter";

/// `Err(message)` when `s` breaks the name rule; the message says the rule and shows `s`
/// escaped (a NUL or a newline is visible, not printed raw).
pub fn check_name(s: &str) -> Result<(), String> {
    let n = s.chars().count();
    let first_letter = s.chars().next().is_some_and(|c| c.is_ascii_alphabetic());
    let chars_ok = s
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if n == 0 || n > MAX_NAME_CHARS || !first_letter || !chars_ok {
        let shown: String = s.chars().take(MAX_NAME_CHARS + 8).collect();
        let more = if n > MAX_NAME_CHARS + 8 { "…" } else { "" };
        return Err(format!(
            "expected a name of {NAME_RULE}, found {shown:?}{more} ({n} characters)"
        ));
    }
    Ok(())
}
