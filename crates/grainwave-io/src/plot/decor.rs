//! Draws a panel's frame, ticks, labels, colour bar, legend and notes.
use super::PlotError;
use super::canvas::{Al, Canvas};
use super::geom::{Rect, clip_polyline};
use super::raster;
use super::style::{Color, Dash};
use plotters::prelude::DrawingBackend;

use super::look::Entry;
use super::panel::{LABEL_PX, LEGEND_PX, Layout, Metrics, PanelCtx, TEXT, TICK_PX, TITLE_PX};

/// A note's anchor, alignment, font size and background box.
pub(super) type NoteBox = ((f64, f64), Al, Al, f64, Rect);

impl PanelCtx<'_> {
    /// Pixel positions that a legend should avoid covering.
    pub(super) fn occupied(&self, plot: Rect) -> Vec<(f64, f64)> {
        let map = self.mapper(plot);
        let mut pts = Vec::new();
        for (s, (sp, _)) in self.ax.series.iter().zip(&self.prep.series) {
            let px: Vec<(f64, f64)> = sp.iter().map(|&p| map(p)).collect();
            if s.line {
                for l in clip_polyline(&px, &plot) {
                    for w in l.windows(2) {
                        let d = ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt();
                        let n = (d / 6.0).ceil().clamp(1.0, 200.0) as usize;
                        for k in 0..n {
                            let t = k as f64 / n as f64;
                            pts.push((w[0].0 + (w[1].0 - w[0].0) * t, w[0].1 + (w[1].1 - w[0].1) * t));
                        }
                    }
                }
            }
            pts.extend(px.into_iter().filter(|p| plot.contains(*p)));
            if pts.len() > 400_000 {
                break;
            }
        }
        for b in &self.prep.hists {
            for (k, &hgt) in b.heights.iter().enumerate() {
                let (a, c) = (
                    map((self.prep.x.t(b.edges[k]), f64::NAN)).0,
                    map((self.prep.x.t(b.edges[k + 1]), f64::NAN)).0,
                );
                let top = map((0.0, self.prep.y.t(hgt))).1;
                if !(a.is_finite() && c.is_finite() && top.is_finite()) {
                    continue;
                }
                let mut yy = top.max(plot.y0);
                while yy < plot.y1 {
                    let mut xx = a;
                    while xx <= c {
                        pts.push((xx, yy));
                        xx += 8.0;
                    }
                    yy += 8.0;
                }
            }
        }
        pts
    }

    /// Draws the frame, the axis ticks and labels, the title and the colour bar.
    pub(super) fn draw_axes<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        lay: &Layout,
        m: &Metrics,
    ) -> Result<(), PlotError> {
        let lw = 1.2;
        let yw = self.draw_ticks(cv, lay, m, lw)?;
        cv.stroke_rect(lay.plot, TEXT, lw)?;
        self.draw_labels(cv, lay, m, yw)?;
        self.draw_colorbar(cv, lay, m, lw)
    }

    /// Draws the x and y ticks (line width `lw`) and their labels; returns the width of the
    /// widest y tick label.
    fn draw_ticks<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        lay: &Layout,
        m: &Metrics,
        lw: f64,
    ) -> Result<f64, PlotError> {
        let (p, plot) = (self.prep, lay.plot);
        let map = self.mapper(plot);
        let f = m.f;
        let tl = m.tick_len;
        for (t, s) in &lay.xt.major {
            let x = map((*t, p.y.lo)).0;
            cv.polyline(&[(x, plot.y1), (x, plot.y1 + tl)], TEXT, 1.0, lw, Dash::Solid)?;
            cv.text(
                s,
                (x, plot.y1 + tl + m.pad * 0.5),
                TICK_PX * f,
                TEXT,
                Al::Mid,
                Al::Start,
                false,
                false,
            )?;
        }
        for t in &lay.xt.minor {
            let x = map((*t, p.y.lo)).0;
            cv.polyline(
                &[(x, plot.y1), (x, plot.y1 + tl * 0.55)],
                TEXT,
                1.0,
                lw * 0.8,
                Dash::Solid,
            )?;
        }
        let mut yw: f64 = 0.0;
        for (t, s) in &lay.yt.major {
            let y = map((p.x.lo, *t)).1;
            cv.polyline(&[(plot.x0 - tl, y), (plot.x0, y)], TEXT, 1.0, lw, Dash::Solid)?;
            cv.text(
                s,
                (plot.x0 - tl - m.pad * 0.5, y),
                TICK_PX * f,
                TEXT,
                Al::End,
                Al::Mid,
                false,
                false,
            )?;
            yw = yw.max(cv.text_size(s, TICK_PX * f, false).0);
        }
        for t in &lay.yt.minor {
            let y = map((p.x.lo, *t)).1;
            cv.polyline(
                &[(plot.x0 - tl * 0.55, y), (plot.x0, y)],
                TEXT,
                1.0,
                lw * 0.8,
                Dash::Solid,
            )?;
        }
        Ok(yw)
    }

    /// Draws the x and y axis labels and the panel title, each shrunk to fit the panel;
    /// `yw` is the width of the widest y tick label.
    fn draw_labels<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        lay: &Layout,
        m: &Metrics,
        yw: f64,
    ) -> Result<(), PlotError> {
        let (ax, plot) = (self.ax, lay.plot);
        let f = m.f;
        let tl = m.tick_len;
        let (_, tick_h) = cv.text_size("0", TICK_PX * f, false);
        let cx = (plot.x0 + plot.x1) / 2.0;
        let room_x = 2.0 * (cx - self.rect.x0).min(self.rect.x1 - cx) - m.pad;
        let cy = (plot.y0 + plot.y1) / 2.0;
        let room_y = 2.0 * (cy - self.rect.y0).min(self.rect.y1 - cy) - m.pad;
        if let Some(l) = &ax.x_label {
            let y = plot.y1 + tl + m.pad * 0.5 + tick_h + m.pad * 0.8;
            cv.text(
                l,
                ((plot.x0 + plot.x1) / 2.0, y),
                cv.fit(l, LABEL_PX * f, false, room_x),
                TEXT,
                Al::Mid,
                Al::Start,
                false,
                false,
            )?;
        }
        if let Some(l) = &ax.y_label {
            let x = plot.x0 - tl - m.pad * 0.6 - yw - m.pad;
            cv.text(
                l,
                (x, cy),
                cv.fit(l, LABEL_PX * f, false, room_y),
                TEXT,
                Al::Mid,
                Al::End,
                true,
                false,
            )?;
        }
        if let Some(t) = &ax.title {
            let y = plot.y0 - tick_h * 0.5 - m.pad * 0.6;
            cv.text(
                t,
                (cx, y),
                cv.fit(t, TITLE_PX * f, true, room_x),
                TEXT,
                Al::Mid,
                Al::End,
                false,
                true,
            )?;
        }
        Ok(())
    }

    /// Draws the heatmap's colour bar with its ticks (line width `lw`) and label, when the
    /// layout has one.
    fn draw_colorbar<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        lay: &Layout,
        m: &Metrics,
        lw: f64,
    ) -> Result<(), PlotError> {
        let (ax, p) = (self.ax, self.prep);
        let f = m.f;
        let tl = m.tick_len;
        if let (Some((r, t)), Some(h), Some(c)) = (&lay.cbar, &ax.heatmap, &p.color) {
            let (w, hh) = if cv.svg {
                (r.w() as u32, 256)
            } else {
                (r.w() as u32, r.h() as u32)
            };
            cv.image(*r, w, hh, raster::colorbar(h.cmap, w, hh), true)?;
            cv.stroke_rect(*r, TEXT, lw * 0.8)?;
            let mut lw_max: f64 = 0.0;
            for (v, s) in &t.major {
                let y = r.y1 - (v - c.lo) / (c.hi - c.lo) * r.h();
                cv.polyline(&[(r.x1, y), (r.x1 + tl, y)], TEXT, 1.0, lw, Dash::Solid)?;
                cv.text(
                    s,
                    (r.x1 + tl + m.pad * 0.5, y),
                    TICK_PX * f,
                    TEXT,
                    Al::Start,
                    Al::Mid,
                    false,
                    false,
                )?;
                lw_max = lw_max.max(cv.text_size(s, TICK_PX * f, false).0);
            }
            for v in &t.minor {
                let y = r.y1 - (v - c.lo) / (c.hi - c.lo) * r.h();
                cv.polyline(
                    &[(r.x1, y), (r.x1 + tl * 0.55, y)],
                    TEXT,
                    1.0,
                    lw * 0.8,
                    Dash::Solid,
                )?;
            }
            if let Some(l) = &h.label {
                let x = r.x1 + tl + m.pad * 1.1 + lw_max;
                cv.text(
                    l,
                    (x, (r.y0 + r.y1) / 2.0),
                    LABEL_PX * f,
                    TEXT,
                    Al::Mid,
                    Al::Start,
                    true,
                    false,
                )?;
            }
        }
        Ok(())
    }

    pub(super) fn draw_legend<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        b: Rect,
        ents: &[Entry],
        m: &Metrics,
        row_h: f64,
        sample_w: f64,
    ) -> Result<(), PlotError> {
        cv.fill(b, Color::WHITE, 0.88)?;
        cv.stroke_rect(b, Color::rgb(190, 190, 190), 1.0)?;
        for (k, e) in ents.iter().enumerate() {
            let yc = b.y0 + m.pad * 0.7 + row_h * (k as f64 + 0.5);
            let (x0, x1) = (b.x0 + m.pad * 1.1, b.x0 + m.pad * 1.1 + sample_w);
            if e.patch {
                let r = Rect {
                    x0,
                    x1,
                    y0: yc - row_h * 0.3,
                    y1: yc + row_h * 0.3,
                };
                cv.fill(r, e.color, 0.35)?;
                cv.stroke_rect(r, e.color, 1.3)?;
            }
            if let Some((d, w)) = e.line {
                cv.polyline(&[(x0, yc), (x1, yc)], e.color, e.alpha, w, d)?;
            }
            if let Some((mk, r)) = e.marker {
                cv.marker(
                    mk,
                    ((x0 + x1) / 2.0, yc),
                    r * m.f.sqrt(),
                    e.color,
                    e.alpha,
                    e.hollow,
                )?;
            }
            cv.text(
                &e.label,
                (x1 + m.pad, yc),
                LEGEND_PX * m.f,
                TEXT,
                Al::Start,
                Al::Mid,
                false,
                false,
            )?;
        }
        Ok(())
    }

    /// Each note: its text anchor, alignment, size and background box.
    pub(super) fn note_boxes<DB: DrawingBackend>(
        &self,
        cv: &Canvas<DB>,
        plot: Rect,
        m: &Metrics,
    ) -> Vec<NoteBox> {
        let map = self.mapper(plot);
        let mut out = Vec::new();
        for n in &self.ax.notes {
            let px = TICK_PX * m.f * n.size;
            let (w, h) = cv.text_size(&n.text, px, false);
            let (x, y, ha, va) = if n.in_data {
                let q = map((self.prep.x.t(n.at.0), self.prep.y.t(n.at.1)));
                (q.0 + 0.4 * m.pad, q.1 - 0.4 * m.pad, Al::Start, Al::End)
            } else {
                let (fx, fy) = n.at;
                let x = plot.x0 + fx * plot.w();
                let y = plot.y1 - fy * plot.h();
                let ha = if fx < 0.34 {
                    Al::Start
                } else if fx > 0.66 {
                    Al::End
                } else {
                    Al::Mid
                };
                let va = if fy > 0.5 { Al::Start } else { Al::End };
                (x, y, ha, va)
            };
            if !(x.is_finite() && y.is_finite()) {
                out.push((
                    (x, y),
                    ha,
                    va,
                    px,
                    Rect {
                        x0: f64::NAN,
                        y0: f64::NAN,
                        x1: f64::NAN,
                        y1: f64::NAN,
                    },
                ));
                continue;
            }
            let bx0 = match ha {
                Al::Start => x,
                Al::Mid => x - w / 2.0,
                Al::End => x - w,
            };
            let by0 = match va {
                Al::Start => y,
                Al::Mid => y - h / 2.0,
                Al::End => y - h,
            };
            let g = 0.35 * m.pad;
            out.push((
                (x, y),
                ha,
                va,
                px,
                Rect {
                    x0: bx0 - g,
                    y0: by0 - g,
                    x1: bx0 + w + g,
                    y1: by0 + h + g,
                },
            ));
        }
        out
    }

    pub(super) fn draw_notes<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        lay: &Layout,
        m: &Metrics,
    ) -> Result<(), PlotError> {
        for (n, (at, ha, va, px, bg)) in self.ax.notes.iter().zip(self.note_boxes(cv, lay.plot, m)) {
            if !bg.x0.is_finite() {
                continue;
            }
            cv.fill(bg, Color::WHITE, 0.75)?;
            cv.text(&n.text, at, px, n.color, ha, va, false, false)?;
        }
        Ok(())
    }
}
