//! Typed calibration errors. Each names the field that is wrong, as a dotted TOML path.

use core::fmt;

/// The dotted TOML path of a calibration field, e.g. `feel.normal.gradient_nm_per_mps2`: the
/// section, an optional sub-section (one feel map) and the field. Built without allocation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldPath {
    /// Top-level section, e.g. `feel`.
    pub section: &'static str,
    /// Sub-section, e.g. `normal`, or empty.
    pub subsection: &'static str,
    /// Field name, e.g. `gradient_nm_per_mps2`.
    pub field: &'static str,
}

impl FieldPath {
    /// Whether this is the field at the dotted path `dotted`.
    pub fn is(&self, dotted: &str) -> bool {
        let mut rest = dotted;
        for part in [self.section, self.subsection] {
            if part.is_empty() {
                continue;
            }
            match rest.strip_prefix(part).and_then(|r| r.strip_prefix('.')) {
                Some(r) => rest = r,
                None => return false,
            }
        }
        rest == self.field
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for part in [self.section, self.subsection] {
            if !part.is_empty() {
                write!(f, "{part}.")?;
            }
        }
        f.write_str(self.field)
    }
}

/// Why a [`crate::Calibration`] was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum CalibrationError {
    /// A value is NaN or infinite.
    #[error("calibration field `{0}` is not finite")]
    NonFinite(FieldPath),
    /// A value is outside its physically meaningful range.
    #[error("calibration field `{0}` is out of range")]
    OutOfRange(FieldPath),
    /// Breakpoints are not strictly increasing.
    #[error("calibration field `{0}` must be strictly increasing")]
    NotIncreasing(FieldPath),
    /// The controller time step is not finite and positive (or absurdly large).
    #[error("controller time step `dt_s` must be finite and in (0, 0.1] s")]
    TimeStep,
}

impl CalibrationError {
    /// The field at fault, if the error is about one.
    pub fn field(&self) -> Option<FieldPath> {
        match self {
            Self::NonFinite(p) | Self::OutOfRange(p) | Self::NotIncreasing(p) => Some(*p),
            Self::TimeStep => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::string::ToString;

    #[test]
    fn dotted_paths_print_and_compare() {
        let p = FieldPath {
            section: "feel",
            subsection: "normal",
            field: "deadband_nm",
        };
        assert_eq!(p.to_string(), "feel.normal.deadband_nm");
        assert!(p.is("feel.normal.deadband_nm"));
        assert!(!p.is("feel.deadband_nm") && !p.is("feel.normal.deadband") && !p.is("feel"));
        let q = FieldPath {
            section: "limits",
            subsection: "",
            field: "max_assist_nm",
        };
        assert_eq!(q.to_string(), "limits.max_assist_nm");
        assert!(q.is("limits.max_assist_nm") && !q.is("limits..max_assist_nm"));
    }
}
