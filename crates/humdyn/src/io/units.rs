//! The units of length motion files are written in.

/// A unit of length of a motion file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LengthUnit {
    /// Millimetres (0.001 m).
    Millimetres,
    /// Centimetres (0.01 m).
    Centimetres,
    /// Metres.
    Metres,
    /// Inches (0.0254 m).
    Inches,
}

impl LengthUnit {
    /// The unit's length in metres.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::Millimetres => 0.001,
            LengthUnit::Centimetres => 0.01,
            LengthUnit::Metres => 1.0,
            LengthUnit::Inches => 0.0254,
        }
    }

    /// The unit's symbol: `mm`, `cm`, `m` or `in`.
    pub fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Millimetres => "mm",
            LengthUnit::Centimetres => "cm",
            LengthUnit::Metres => "m",
            LengthUnit::Inches => "in",
        }
    }
}
