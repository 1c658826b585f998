//! What the FMU carries in `resources/steerfeel.toml`: its GUID, the start style and the complete
//! calibration the parameters start from.

use serde::{Deserialize, Serialize};
use steerfeel_core::{Calibration, Style};

/// The resource file's name inside `resources/`.
pub const RESOURCE_FILE: &str = "steerfeel.toml";

/// The contents of `resources/steerfeel.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuResources {
    /// The model description's GUID (checked by `fmi2Instantiate`).
    pub guid: String,
    /// The start style, by name (`aggressive`, `normal`, `conservative`).
    pub style: String,
    /// The calibration baked into the FMU.
    pub calibration: Calibration,
}

impl FmuResources {
    /// The resources for `calibration` and `style`, with the GUID derived from both and this
    /// library's version (the same inputs give the same GUID).
    pub fn new(calibration: &Calibration, style: Style) -> Self {
        let mut r = Self {
            guid: String::new(),
            style: style.name().to_string(),
            calibration: *calibration,
        };
        let text = toml::to_string(&r).unwrap_or_default();
        r.guid = guid_of(&text);
        r
    }

    /// The start style.
    pub fn start_style(&self) -> Option<Style> {
        Style::from_name(&self.style)
    }
}

/// A GUID-shaped 128-bit FNV-1a hash of the library version and `text`.
fn guid_of(text: &str) -> String {
    let hash = |seed: u64| {
        let mut h = seed;
        for b in env!("CARGO_PKG_VERSION").bytes().chain(text.bytes()) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        h
    };
    let (a, b) = (hash(0xcbf2_9ce4_8422_2325), hash(0x6c62_272e_07bb_0142));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guid_follows_the_calibration_and_style() {
        let cal = Calibration::default();
        let a = FmuResources::new(&cal, Style::Normal);
        assert_eq!(a, FmuResources::new(&cal, Style::Normal));
        assert_eq!(a.guid.len(), 38);
        assert_ne!(a.guid, FmuResources::new(&cal, Style::Aggressive).guid);
        let mut other = cal;
        other.limits.max_assist_nm *= 0.5;
        assert_ne!(a.guid, FmuResources::new(&other, Style::Normal).guid);
        let text = toml::to_string(&a).unwrap();
        assert_eq!(toml::from_str::<FmuResources>(&text).unwrap(), a);
    }
}
