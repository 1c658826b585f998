//! Colours callers may pin to their data, so one driving style keeps one colour in every chart,
//! and the default series palette: the one place these colours are written.

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Okabe-Ito blue, `#0072B2` (palette colour 0).
    pub const BLUE: Rgb = Rgb(0x00, 0x72, 0xB2);
    /// Okabe-Ito vermillion, `#D55E00` (palette colour 1).
    pub const VERMILLION: Rgb = Rgb(0xD5, 0x5E, 0x00);
    /// Okabe-Ito bluish green, `#009E73` (palette colour 2).
    pub const BLUISH_GREEN: Rgb = Rgb(0x00, 0x9E, 0x73);
    /// Okabe-Ito reddish purple, `#CC79A7` (palette colour 3).
    pub const REDDISH_PURPLE: Rgb = Rgb(0xCC, 0x79, 0xA7);
    /// Okabe-Ito orange, `#E69F00` (palette colour 4).
    pub const ORANGE: Rgb = Rgb(0xE6, 0x9F, 0x00);
    /// Okabe-Ito sky blue, `#56B4E9` (palette colour 5).
    pub const SKY_BLUE: Rgb = Rgb(0x56, 0xB4, 0xE9);
    /// Dark grey, `#444444` (palette colour 6).
    pub const DARK_GREY: Rgb = Rgb(0x44, 0x44, 0x44);

    /// Series colours in order of use: the Okabe-Ito palette, which stays distinguishable under
    /// the common forms of colour blindness and in greyscale print. Reordered so the first three
    /// (used for the three driving styles) are the most distinct.
    pub const PALETTE: [Rgb; 7] = [
        Rgb::BLUE,
        Rgb::VERMILLION,
        Rgb::BLUISH_GREEN,
        Rgb::REDDISH_PURPLE,
        Rgb::ORANGE,
        Rgb::SKY_BLUE,
        Rgb::DARK_GREY,
    ];

    /// Colour number `i` of [`Rgb::PALETTE`], the one charts use for series without a colour of
    /// their own. Wraps around after 7.
    pub fn palette(i: usize) -> Rgb {
        Self::PALETTE[i % Self::PALETTE.len()]
    }

    pub(crate) fn plotters(self) -> plotters::style::RGBColor {
        plotters::style::RGBColor(self.0, self.1, self.2)
    }
}
