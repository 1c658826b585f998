//! The field checks every sub-calibration's `validate(section)` is written with: the first failure
//! is returned, named by its dotted path. `check_fields!` names each field once, from its
//! identifier.

use crate::error::{CalibrationError, FieldPath};
use crate::table::strictly_increasing;

/// A calibration value: a scalar, a table row or a 2-D table; checked element by element.
pub trait Values {
    /// Runs `check` on every element, stopping at the first error.
    fn try_each(
        &self,
        check: impl FnMut(f64) -> Result<(), CalibrationError>,
    ) -> Result<(), CalibrationError>;
}

impl Values for f64 {
    fn try_each(
        &self,
        mut check: impl FnMut(f64) -> Result<(), CalibrationError>,
    ) -> Result<(), CalibrationError> {
        check(*self)
    }
}

impl<const N: usize> Values for [f64; N] {
    fn try_each(
        &self,
        check: impl FnMut(f64) -> Result<(), CalibrationError>,
    ) -> Result<(), CalibrationError> {
        self.iter().copied().try_for_each(check)
    }
}

impl<const N: usize, const M: usize> Values for [[f64; N]; M] {
    fn try_each(
        &self,
        mut check: impl FnMut(f64) -> Result<(), CalibrationError>,
    ) -> Result<(), CalibrationError> {
        self.iter().try_for_each(|row| row.try_each(&mut check))
    }
}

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

    /// Every value of `field` is finite and passes `ok`.
    fn each(
        &self,
        field: &'static str,
        values: &impl Values,
        ok: impl Fn(f64) -> bool,
    ) -> Result<(), CalibrationError> {
        values.try_each(|v| {
            if !v.is_finite() {
                Err(CalibrationError::NonFinite(self.path(field)))
            } else if !ok(v) {
                Err(self.out_of_range(field))
            } else {
                Ok(())
            }
        })
    }

    /// Every value is finite and in `[min, max]`.
    pub fn in_range(
        &self,
        field: &'static str,
        values: &impl Values,
        min: f64,
        max: f64,
    ) -> Result<(), CalibrationError> {
        self.each(field, values, |v| (min..=max).contains(&v))
    }

    /// Every value is finite and > 0.
    pub fn positive(
        &self,
        field: &'static str,
        values: &impl Values,
    ) -> Result<(), CalibrationError> {
        self.each(field, values, |v| v > 0.0)
    }

    /// Every value is finite and >= 0.
    pub fn non_negative(
        &self,
        field: &'static str,
        values: &impl Values,
    ) -> Result<(), CalibrationError> {
        self.each(field, values, |v| v >= 0.0)
    }

    /// Breakpoints: finite, >= 0 and strictly increasing.
    pub fn breakpoints(&self, field: &'static str, values: &[f64]) -> Result<(), CalibrationError> {
        values
            .iter()
            .try_for_each(|v| self.non_negative(field, v))?;
        if strictly_increasing(values) {
            Ok(())
        } else {
            Err(CalibrationError::NotIncreasing(self.path(field)))
        }
    }
}

/// Checks fields of a calibration by name, in order, returning the first failure:
/// `check_fields!(fields, self, positive: a, b; non_negative: c; breakpoints: d)` runs
/// `fields.positive("a", &self.a)?` and so on. Each check is a method of [`Fields`].
macro_rules! check_fields {
    ($fields:expr, $of:expr, $($check:ident: $($field:ident),+ $(,)?);+ $(;)?) => {
        $($( $fields.$check(stringify!($field), &$of.$field)?; )+)+
    };
}

pub(crate) use check_fields;
