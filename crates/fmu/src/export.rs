//! The `.fmu` archive: `modelDescription.xml`, `binaries/linux64/steerfeel_controller.so` and
//! `resources/steerfeel.toml` (the calibration and start style), zipped.

use crate::model_description::{model_description, MODEL_IDENTIFIER};
use crate::resources::{FmuResources, RESOURCE_FILE};
use std::io::Write as _;
use steerfeel_core::{Calibration, CalibrationError, Style};

/// Why an FMU could not be built.
#[derive(Debug)]
pub enum ExportError {
    /// The calibration failed validation (names the field).
    Calibration(CalibrationError),
    /// The resource file could not be written as TOML.
    Resources(String),
    /// The archive could not be written.
    Zip(String),
}

impl std::fmt::Display for ExportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Calibration(e) => write!(f, "{e}"),
            Self::Resources(e) => write!(f, "resources: {e}"),
            Self::Zip(e) => write!(f, "archive: {e}"),
        }
    }
}

impl std::error::Error for ExportError {}

/// The path of the shared library inside the archive.
pub fn binary_path() -> String {
    format!("binaries/linux64/{MODEL_IDENTIFIER}.so")
}

/// The bytes of an FMU with `calibration` baked in, starting on `style`, around `library` (the
/// bytes of `libsteerfeel_controller.so`). The calibration is validated first.
pub fn build_fmu(
    library: &[u8],
    calibration: &Calibration,
    style: Style,
) -> Result<Vec<u8>, ExportError> {
    calibration.validate().map_err(ExportError::Calibration)?;
    let resources = FmuResources::new(calibration, style);
    let resource_text =
        toml::to_string(&resources).map_err(|e| ExportError::Resources(e.to_string()))?;
    let description = model_description(calibration, style, &resources.guid);
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let files: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), description.as_bytes()),
        (binary_path(), library),
        (
            format!("resources/{RESOURCE_FILE}"),
            resource_text.as_bytes(),
        ),
    ];
    for (name, bytes) in files {
        zip.start_file(name, options)
            .map_err(|e| ExportError::Zip(e.to_string()))?;
        zip.write_all(bytes)
            .map_err(|e| ExportError::Zip(e.to_string()))?;
    }
    let cursor = zip.finish().map_err(|e| ExportError::Zip(e.to_string()))?;
    Ok(cursor.into_inner())
}
