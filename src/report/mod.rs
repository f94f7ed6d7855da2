//! The report in three forms: text for a terminal, JSON, and the derivations/ records.
pub mod derivations;
pub mod json;
pub mod text;
pub mod view;

/// Two significant digits: enough to read a residual, and stable across builds.
pub fn sci(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if !x.is_finite() {
        // Never printed as a number: no residual was formed.
        "-".into()
    } else {
        format!("{x:.1e}")
    }
}
