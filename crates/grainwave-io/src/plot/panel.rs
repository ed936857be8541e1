//! Lays out and draws one panel: frame, ticks, labels, data, colour bar, legend, notes.
use super::PlotError;
use super::axes::{Axes, LegendPos, Scale};
use super::canvas::Canvas;
use super::geom::Rect;
use super::look::{entries, looks};
use super::prepare::{Axis, Prepared};
use super::style::Color;
use super::ticks::{self, Ticks};
use plotters::prelude::DrawingBackend;

/// Logical font sizes (pixels at 1200×800), before the panel's font scale.
pub(super) const TICK_PX: f64 = 19.0;
pub(super) const LABEL_PX: f64 = 22.0;
pub(super) const TITLE_PX: f64 = 23.0;
pub(super) const LEGEND_PX: f64 = 18.0;
pub(super) const SPAN_PX: f64 = 18.0;

pub(super) const TEXT: Color = Color::rgb(25, 25, 25);

pub(super) struct Layout {
    pub(super) plot: Rect,
    pub(super) xt: Ticks,
    pub(super) yt: Ticks,
    pub(super) cbar: Option<(Rect, Ticks)>,
    pub(super) legend_outside: Option<Rect>,
}

/// Sizes in canvas pixels for this panel.
pub(super) struct Metrics {
    pub(super) f: f64,
    pub(super) pad: f64,
    pub(super) tick_len: f64,
}

fn axis_ticks(ax: &Axis, len_px: f64, per_tick_px: f64) -> Ticks {
    let target = ((len_px / per_tick_px).round() as usize).clamp(2, 10);
    let t = match ax.scale {
        Scale::Linear => ticks::linear(ax.lo, ax.hi, target),
        Scale::Log => ticks::log(ax.lo, ax.hi, target),
    };
    let eps = (ax.hi - ax.lo) * 1e-9;
    Ticks {
        major: t
            .major
            .into_iter()
            .filter(|(p, _)| *p >= ax.lo - eps && *p <= ax.hi + eps)
            .collect(),
        minor: t
            .minor
            .into_iter()
            .filter(|p| *p >= ax.lo - eps && *p <= ax.hi + eps)
            .collect(),
    }
}

pub(crate) struct PanelCtx<'a> {
    pub ax: &'a Axes,
    pub prep: &'a Prepared,
    pub rect: Rect,
    pub font_scale: f64,
}

impl PanelCtx<'_> {
    /// Places the plot area (and the colour bar and an outside legend `legend_w` wide)
    /// in the panel and chooses the ticks that fit it.
    pub(super) fn layout<DB: DrawingBackend>(
        &self,
        cv: &Canvas<DB>,
        m: &Metrics,
        legend_w: Option<f64>,
    ) -> Layout {
        let (ax, p, r) = (self.ax, self.prep, self.rect);
        let f = m.f;
        let (_, lab_h) = cv.text_size("Ag", LABEL_PX * f, false);
        let (top, bottom) = self.top_bottom(cv, m, lab_h);
        let mut yt = axis_ticks(&p.y, bottom - top, 70.0 * cv.s * f);
        let mut plot_w = r.w() * 0.8;
        let mut xt = axis_ticks(&p.x, plot_w, 130.0 * cv.s * f);
        let mut cbar_ticks = self.color_ticks(cv, m, bottom - top);
        let mut plot = r;
        for _ in 0..3 {
            let yw = yt
                .major
                .iter()
                .map(|(_, s)| cv.text_size(s, TICK_PX * f, false).0)
                .fold(0.0, f64::max);
            let left = r.x0
                + m.pad
                + if ax.y_label.is_some() { lab_h + m.pad } else { 0.0 }
                + yw
                + m.pad * 0.6
                + m.tick_len;
            let last_w = xt
                .major
                .last()
                .map_or(0.0, |(_, s)| cv.text_size(s, TICK_PX * f, false).0);
            let mut right = r.x1 - m.pad - last_w * 0.5;
            if let Some(t) = &cbar_ticks {
                right = r.x1 - m.pad - self.cbar_width(cv, m, lab_h, t);
            }
            if let Some(w) = legend_w {
                right -= w + m.pad;
            }
            plot = Rect {
                x0: left.round(),
                y0: top.round(),
                x1: right.round().max(left + 10.0),
                y1: bottom.round().max(top + 10.0),
            };
            if (plot.w() - plot_w).abs() < 1.0 {
                break;
            }
            plot_w = plot.w();
            xt = self.x_ticks_that_fit(cv, m, plot_w);
            yt = axis_ticks(&p.y, plot.h(), 70.0 * cv.s * f);
            if p.color.is_some() {
                cbar_ticks = self.color_ticks(cv, m, plot.h());
            }
        }
        if ax.equal {
            plot = self.equal_aspect(plot);
            xt = axis_ticks(&p.x, plot.w(), 130.0 * cv.s * f);
            yt = axis_ticks(&p.y, plot.h(), 70.0 * cv.s * f);
        }
        let cbar = cbar_ticks.map(|t| {
            let x0 = plot.x1 + m.pad * 2.0 + legend_w.map_or(0.0, |w| w + m.pad);
            (
                Rect {
                    x0: x0.round(),
                    x1: (x0 + 22.0 * cv.s * f).round(),
                    y0: plot.y0,
                    y1: plot.y1,
                },
                t,
            )
        });
        let legend_outside = legend_w.map(|w| Rect {
            x0: plot.x1 + m.pad,
            x1: plot.x1 + m.pad + w,
            y0: plot.y0,
            y1: plot.y1,
        });
        Layout {
            plot,
            xt,
            yt,
            cbar,
            legend_outside,
        }
    }

    /// The top and bottom of the plot area: the panel less the title above and the x tick
    /// labels and x label (`lab_h` high) below.
    fn top_bottom<DB: DrawingBackend>(&self, cv: &Canvas<DB>, m: &Metrics, lab_h: f64) -> (f64, f64) {
        let (ax, r) = (self.ax, self.rect);
        let f = m.f;
        let (_, tick_h) = cv.text_size("0", TICK_PX * f, false);
        let top = r.y0
            + m.pad
            + tick_h * 0.5
            + if ax.title.is_some() {
                cv.text_size("Ag", TITLE_PX * f, true).1 + m.pad
            } else {
                0.0
            };
        let bottom = r.y1
            - m.pad
            - if ax.x_label.is_some() {
                lab_h + m.pad * 0.8
            } else {
                0.0
            }
            - tick_h
            - m.pad * 0.6
            - m.tick_len;
        (top, bottom)
    }

    /// The colour bar's ticks for a bar `len_px` high, when the panel has a heatmap.
    fn color_ticks<DB: DrawingBackend>(&self, cv: &Canvas<DB>, m: &Metrics, len_px: f64) -> Option<Ticks> {
        self.prep.color.map(|c| {
            let ax = Axis {
                scale: if c.log { Scale::Log } else { Scale::Linear },
                lo: c.lo,
                hi: c.hi,
            };
            axis_ticks(&ax, len_px, 70.0 * cv.s * m.f)
        })
    }

    /// The width the colour bar takes right of the plot with its ticks `t` and its label
    /// (`lab_h` high).
    fn cbar_width<DB: DrawingBackend>(&self, cv: &Canvas<DB>, m: &Metrics, lab_h: f64, t: &Ticks) -> f64 {
        let f = m.f;
        let lw = t
            .major
            .iter()
            .map(|(_, s)| cv.text_size(s, TICK_PX * f, false).0)
            .fold(0.0, f64::max);
        let lab = self
            .ax
            .heatmap
            .as_ref()
            .and_then(|h| h.label.as_ref())
            .map_or(0.0, |_| lab_h + m.pad);
        m.pad * 2.0 + 22.0 * cv.s * f + m.tick_len + m.pad * 0.6 + lw + lab
    }

    /// The x ticks for a plot `plot_w` wide: fewer while their labels would touch.
    fn x_ticks_that_fit<DB: DrawingBackend>(&self, cv: &Canvas<DB>, m: &Metrics, plot_w: f64) -> Ticks {
        let (p, f) = (self.prep, m.f);
        let mut xt = axis_ticks(&p.x, plot_w, 130.0 * cv.s * f);
        let mut per = 130.0;
        while per < 600.0 {
            let need: f64 = xt
                .major
                .iter()
                .map(|(_, s)| cv.text_size(s, TICK_PX * f, false).0 + 1.5 * m.pad)
                .sum();
            if need < plot_w {
                break;
            }
            per *= 1.4;
            xt = axis_ticks(&p.x, plot_w, per * cv.s * f);
        }
        xt
    }

    /// `plot` shrunk in width or height and centred so that x and y units are equally long.
    fn equal_aspect(&self, plot: Rect) -> Rect {
        let p = self.prep;
        let (ux, uy) = ((p.x.hi - p.x.lo) / plot.w(), (p.y.hi - p.y.lo) / plot.h());
        if ux > uy {
            let h = (p.y.hi - p.y.lo) / ux;
            let y0 = ((plot.y0 + plot.y1 - h) / 2.0).round();
            Rect {
                y0,
                y1: y0 + h.round(),
                ..plot
            }
        } else if uy > ux {
            let w = (p.x.hi - p.x.lo) / uy;
            let x0 = ((plot.x0 + plot.x1 - w) / 2.0).round();
            Rect {
                x0,
                x1: x0 + w.round(),
                ..plot
            }
        } else {
            plot
        }
    }

    /// Maps plotting-space coordinates to canvas pixels.
    pub(super) fn mapper(&self, plot: Rect) -> impl Fn((f64, f64)) -> (f64, f64) + '_ {
        let (x, y) = (self.prep.x, self.prep.y);
        move |(tx, ty)| {
            (
                plot.x0 + (tx - x.lo) / (x.hi - x.lo) * plot.w(),
                plot.y1 - (ty - y.lo) / (y.hi - y.lo) * plot.h(),
            )
        }
    }

    pub fn draw<DB: DrawingBackend>(&self, cv: &mut Canvas<DB>) -> Result<(), PlotError> {
        let f = self.font_scale;
        let m = Metrics {
            f,
            pad: 9.0 * cv.s * f,
            tick_len: 7.0 * cv.s * f,
        };
        let (lk, hc) = looks(self.ax);
        let ents = entries(self.ax, &lk, &hc);
        let row_h = cv.text_size("Ag", LEGEND_PX * f, false).1 * 1.45;
        let sample_w = 34.0 * cv.s * f;
        let text_w = ents
            .iter()
            .map(|e| cv.text_size(&e.label, LEGEND_PX * f, false).0)
            .fold(0.0, f64::max);
        let box_w = m.pad * 2.2 + sample_w + m.pad + text_w;
        let box_h = m.pad * 1.4 + row_h * ents.len() as f64;
        let mut lay = self.layout(
            cv,
            &m,
            (self.ax.legend == LegendPos::Outside && !ents.is_empty()).then_some(box_w),
        );
        let mut legend_box = None;
        if !ents.is_empty() && self.ax.legend != LegendPos::Hidden && self.ax.legend != LegendPos::Outside {
            let p = lay.plot;
            let g = m.pad;
            let corner = |pos: LegendPos| match pos {
                LegendPos::UpperLeft => Rect {
                    x0: p.x0 + g,
                    y0: p.y0 + g,
                    x1: p.x0 + g + box_w,
                    y1: p.y0 + g + box_h,
                },
                LegendPos::LowerLeft => Rect {
                    x0: p.x0 + g,
                    y0: p.y1 - g - box_h,
                    x1: p.x0 + g + box_w,
                    y1: p.y1 - g,
                },
                LegendPos::LowerRight => Rect {
                    x0: p.x1 - g - box_w,
                    y0: p.y1 - g - box_h,
                    x1: p.x1 - g,
                    y1: p.y1 - g,
                },
                _ => Rect {
                    x0: p.x1 - g - box_w,
                    y0: p.y0 + g,
                    x1: p.x1 - g,
                    y1: p.y0 + g + box_h,
                },
            };
            if self.ax.legend == LegendPos::Auto {
                let mut occ = self.occupied(p);
                // Notes are not to be covered either: weigh them like many data points.
                for (_, _, _, _, b) in self.note_boxes(cv, p, &m) {
                    let mut yy = b.y0;
                    while yy <= b.y1 {
                        let mut xx = b.x0;
                        while xx <= b.x1 {
                            occ.extend(std::iter::repeat_n((xx, yy), 20));
                            xx += 4.0;
                        }
                        yy += 4.0;
                    }
                }
                let mut best = (usize::MAX, LegendPos::UpperRight);
                for pos in [
                    LegendPos::UpperRight,
                    LegendPos::UpperLeft,
                    LegendPos::LowerRight,
                    LegendPos::LowerLeft,
                ] {
                    let r = corner(pos);
                    let n = occ.iter().filter(|q| r.contains(**q)).count();
                    if n < best.0 {
                        best = (n, pos);
                    }
                }
                let crowded = best.0 > 0 && (best.0 as f64) > 0.003 * occ.len() as f64;
                let too_big = box_w > 0.45 * p.w() || box_h > 0.6 * p.h();
                if (crowded || too_big) && self.ax.heatmap.is_none() {
                    lay = self.layout(cv, &m, Some(box_w));
                } else {
                    legend_box = Some(corner(best.1));
                }
            } else {
                legend_box = Some(corner(self.ax.legend));
            }
        }
        if let Some(r) = lay.legend_outside {
            legend_box = Some(Rect {
                x0: r.x0,
                y0: r.y0,
                x1: r.x0 + box_w,
                y1: r.y0 + box_h,
            });
        }
        self.draw_data(cv, &lay, &m, &lk, &hc)?;
        self.draw_axes(cv, &lay, &m)?;
        if let Some(b) = legend_box
            && self.ax.legend != LegendPos::Hidden
        {
            self.draw_legend(cv, b, &ents, &m, row_h, sample_w)?;
        }
        self.draw_notes(cv, &lay, &m)
    }
}
