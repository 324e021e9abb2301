//! The legend strip under a panel: entries flowed left to right into rows, outside the axes.

use plotters::style::RGBColor;

use super::chart::Style;

/// Height of one legend row, px.
pub const LEGEND_ROW: i32 = 18;
/// Space left of the first entry and between entries, px.
const GAP: i32 = 16;
/// The sample (line, cross or swatch) and the space after it, px.
const SAMPLE: i32 = 26;
/// Width of one character of the 12 px legend font, px (DejaVu Sans averages under 7 px).
const CHAR: i32 = 7;

/// One legend entry.
pub struct LegendEntry {
    /// Its text.
    pub label: String,
    /// Its colour.
    pub color: RGBColor,
    /// A series' line style, or `None` for a filled region.
    pub kind: Option<Style>,
}

impl LegendEntry {
    /// The entry of a series.
    pub fn series(label: &str, color: RGBColor, style: Style) -> Self {
        LegendEntry { label: label.into(), color, kind: Some(style) }
    }

    /// The entry of a filled region.
    pub fn region(label: &str, color: RGBColor) -> Self {
        LegendEntry { label: label.into(), color, kind: None }
    }

    fn width(&self) -> i32 {
        SAMPLE + CHAR * i32::try_from(self.label.chars().count()).unwrap_or(i32::MAX / CHAR - SAMPLE)
    }
}

/// Top-left corners of the entries in a strip `width` px wide, relative to the strip.
pub fn layout_legend(entries: &[LegendEntry], width: u32) -> Vec<(i32, i32)> {
    let width = i32::try_from(width).unwrap_or(i32::MAX);
    let mut corners = Vec::with_capacity(entries.len());
    let (mut x, mut y) = (GAP, 4);
    for entry in entries {
        if x > GAP && x + entry.width() > width {
            (x, y) = (GAP, y + LEGEND_ROW);
        }
        corners.push((x, y));
        x += entry.width() + GAP;
    }
    corners
}

/// Height of the strip that holds `entries` at `width` px, px.
pub fn legend_height(entries: &[LegendEntry], width: u32) -> u32 {
    layout_legend(entries, width).last().map_or(0, |&(_, y)| u32::try_from(y + LEGEND_ROW + 4).unwrap_or(0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Entries never overlap one another, stay inside the strip's height, and stay inside its
        /// width unless one label alone is wider than the strip.
        #[test]
        fn entries_do_not_overlap(labels in prop::collection::vec("[a-z ]{1,40}", 1..12), width in 200u32..2000) {
            let entries: Vec<LegendEntry> =
                labels.iter().map(|l| LegendEntry::series(l, RGBColor(0, 0, 0), Style::Solid)).collect();
            let corners = layout_legend(&entries, width);
            let height = legend_height(&entries, width);
            let (width, height) = (i32::try_from(width).unwrap(), i32::try_from(height).unwrap());
            let boxes: Vec<(i32, i32, i32)> =
                corners.iter().zip(&entries).map(|(&(x, y), e)| (x, x + e.width(), y)).collect();
            for (i, a) in boxes.iter().enumerate() {
                prop_assert!(a.2 + LEGEND_ROW <= height);
                prop_assert!(a.1 <= width || a.0 == GAP);
                for b in &boxes[i + 1..] {
                    prop_assert!(a.2 != b.2 || a.1 <= b.0 || b.1 <= a.0);
                }
            }
        }
    }
}
