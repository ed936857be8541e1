//! Per-series styles and legend entries of a panel, shared by the panel layout
//! (`panel.rs`), the data drawing (`panel_data.rs`) and the legend (`decor.rs`).
use super::axes::Axes;
use super::style::{Color, Dash, Marker};

/// One row of a panel's legend: its label and how its sample is drawn.
pub(super) struct Entry {
    pub(super) label: String,
    pub(super) color: Color,
    pub(super) alpha: f64,
    pub(super) line: Option<(Dash, f64)>,
    pub(super) marker: Option<(Marker, f64)>,
    pub(super) patch: bool,
    pub(super) hollow: bool,
}

/// Resolved per-series style: colour, marker.
pub(super) struct Look {
    pub(super) color: Color,
    pub(super) marker: Marker,
}

/// The colour and marker of each series, and the colour of each histogram: given ones,
/// else the next of the colour and marker cycles (histograms first).
pub(super) fn looks(ax: &Axes) -> (Vec<Look>, Vec<Color>) {
    let mut ci = 0usize;
    let mut mi = 0usize;
    let mut next_color = |c: Option<Color>| {
        c.unwrap_or_else(|| {
            let c = Color::cycle(ci);
            ci += 1;
            c
        })
    };
    let hist: Vec<Color> = ax.hists.iter().map(|h| next_color(h.color)).collect();
    let series = ax
        .series
        .iter()
        .map(|s| {
            let color = next_color(s.color);
            let marker = s.marker.unwrap_or_else(|| {
                let m = Marker::cycle(mi);
                mi += 1;
                m
            });
            Look { color, marker }
        })
        .collect();
    (series, hist)
}

/// The legend rows of a panel: its labelled histograms, series and reference lines, in
/// that order.
pub(super) fn entries(ax: &Axes, lk: &[Look], hc: &[Color]) -> Vec<Entry> {
    let mut out = Vec::new();
    for (h, &c) in ax.hists.iter().zip(hc) {
        if let Some(l) = &h.label {
            out.push(Entry {
                label: l.clone(),
                color: c,
                alpha: 1.0,
                line: None,
                marker: None,
                patch: true,
                hollow: false,
            });
        }
    }
    for (s, l) in ax.series.iter().zip(lk) {
        if let Some(lab) = &s.label {
            out.push(Entry {
                label: lab.clone(),
                color: l.color,
                alpha: s.alpha,
                line: s.line.then_some((s.dash, s.width)),
                marker: (l.marker != Marker::None).then_some((l.marker, s.marker_size)),
                patch: false,
                hollow: s.hollow,
            });
        }
    }
    for r in &ax.refs {
        if let Some(lab) = &r.label {
            out.push(Entry {
                label: lab.clone(),
                color: r.color,
                alpha: 1.0,
                line: Some((r.dash, r.width)),
                marker: None,
                patch: false,
                hollow: false,
            });
        }
    }
    out
}
