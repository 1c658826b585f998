//! The field checks every sub-calibration's `validate(section)` is written with: the first failure
//! is returned, named by its dotted path.

use crate::error::{CalibrationError, FieldPath};
use crate::table::strictly_increasing;

/// Checks the fields of one calibration section.
#[derive(Debug, Clone, Copy)]
pub struct Fields {
    section: &'static str,
    subsection: &'static str,
}

impl Fields {
    /// Checks of the section `section` (a top-level TOML table).
    pub fn new(section: &'static str) -> Self {
        Self {
            section,
            subsection: "",
        }
    }

    /// Checks of the sub-section `subsection` of this section.
    pub fn sub(self, subsection: &'static str) -> Self {
        Self { subsection, ..self }
    }

    /// The path of `field` in this section.
    pub fn path(&self, field: &'static str) -> FieldPath {
        FieldPath {
            section: self.section,
            subsection: self.subsection,
            field,
        }
    }

    /// The error for a value of `field` that breaks a relation with another field.
    pub fn out_of_range(&self, field: &'static str) -> CalibrationError {
        CalibrationError::OutOfRange(self.path(field))
    }

    /// `value` is finite and in `[min, max]`.
    pub fn in_range(
        &self,
        field: &'static str,
        value: f64,
        min: f64,
        max: f64,
    ) -> Result<(), CalibrationError> {
        if !value.is_finite() {
            Err(CalibrationError::NonFinite(self.path(field)))
        } else if value < min || value > max {
            Err(self.out_of_range(field))
        } else {
            Ok(())
        }
    }

    /// `value` is finite and > 0.
    pub fn positive(&self, field: &'static str, value: f64) -> Result<(), CalibrationError> {
        if !value.is_finite() {
            Err(CalibrationError::NonFinite(self.path(field)))
        } else if value <= 0.0 {
            Err(self.out_of_range(field))
        } else {
            Ok(())
        }
    }

    /// `value` is finite and >= 0.
    pub fn non_negative(&self, field: &'static str, value: f64) -> Result<(), CalibrationError> {
        self.in_range(field, value, 0.0, f64::MAX)
    }

    /// Every value is finite and > 0.
    pub fn all_positive(
        &self,
        field: &'static str,
        values: &[f64],
    ) -> Result<(), CalibrationError> {
        values.iter().try_for_each(|v| self.positive(field, *v))
    }

    /// Every value is finite and >= 0.
    pub fn all_non_negative(
        &self,
        field: &'static str,
        values: &[f64],
    ) -> Result<(), CalibrationError> {
        values.iter().try_for_each(|v| self.non_negative(field, *v))
    }

    /// Breakpoints: finite, >= 0 and strictly increasing.
    pub fn breakpoints(&self, field: &'static str, values: &[f64]) -> Result<(), CalibrationError> {
        self.all_non_negative(field, values)?;
        if strictly_increasing(values) {
            Ok(())
        } else {
            Err(CalibrationError::NotIncreasing(self.path(field)))
        }
    }
}
