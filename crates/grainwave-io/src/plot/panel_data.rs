//! Draws a panel's data: heatmap, grid, spans, histograms, series, error bars, markers,
//! reference lines.
use super::PlotError;
use super::axes::{Scale, Series};
use super::canvas::{Al, Canvas};
use super::geom::{Rect, clip_polyline, decimate};
use super::raster;
use super::style::{Color, Dash, Marker, SPAN_PALETTE};
use plotters::prelude::DrawingBackend;

use super::look::Look;
use super::panel::{LABEL_PX, Layout, Metrics, PanelCtx, SPAN_PX, TEXT};
use super::prepare::SeriesPts;

impl PanelCtx<'_> {
    /// Draws the data of the panel in the plot area: background, heatmap or grid, spans,
    /// histograms, series, reference lines, and "no data" when there is none.
    pub(super) fn draw_data<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        lay: &Layout,
        m: &Metrics,
        lk: &[Look],
        hc: &[Color],
    ) -> Result<(), PlotError> {
        self.draw_background(cv, lay)?;
        self.draw_spans(cv, lay.plot, m)?;
        self.draw_hists(cv, lay.plot, hc)?;
        for ((s, l), sp) in self.ax.series.iter().zip(lk).zip(&self.prep.series) {
            self.draw_series(cv, lay.plot, m, s, l, sp)?;
        }
        self.draw_refs(cv, lay.plot)?;
        self.draw_no_data(cv, lay.plot, m)
    }

    /// Fills the plot area white, then draws the heatmap or else the grid (unless hidden).
    fn draw_background<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        lay: &Layout,
    ) -> Result<(), PlotError> {
        let (ax, p) = (self.ax, self.prep);
        let plot = lay.plot;
        let map = self.mapper(plot);
        cv.fill(plot, Color::WHITE, 1.0)?;
        if let (Some(h), Some(cs)) = (&ax.heatmap, &p.color) {
            if let Some((vis, w, hh, rgb)) = raster::heatmap(h, cs, &p.x, &p.y, plot) {
                cv.image(vis, w, hh, rgb, false)?;
            }
        } else if !ax.no_grid {
            for (t, _) in &lay.xt.major {
                let x = map((*t, p.y.lo)).0;
                cv.polyline(
                    &[(x, plot.y0), (x, plot.y1)],
                    Color::LIGHT_GREY,
                    1.0,
                    1.0,
                    Dash::Solid,
                )?;
            }
            for (t, _) in &lay.yt.major {
                let y = map((p.x.lo, *t)).1;
                cv.polyline(
                    &[(plot.x0, y), (plot.x1, y)],
                    Color::LIGHT_GREY,
                    1.0,
                    1.0,
                    Dash::Solid,
                )?;
            }
        }
        Ok(())
    }

    /// Draws the shaded x spans, clipped to the plot area, with their labels.
    fn draw_spans<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        plot: Rect,
        m: &Metrics,
    ) -> Result<(), PlotError> {
        let (ax, p) = (self.ax, self.prep);
        let map = self.mapper(plot);
        for (i, s) in ax.spans.iter().enumerate() {
            let (a, b) = (p.x.t(s.x0), p.x.t(s.x1));
            if !(a.is_finite() && b.is_finite()) {
                continue;
            }
            let (xa, xb) = (
                map((a.min(b), 0.0)).0.max(plot.x0),
                map((a.max(b), 0.0)).0.min(plot.x1),
            );
            if xb <= xa {
                continue;
            }
            let c = s.color.unwrap_or(SPAN_PALETTE[i % SPAN_PALETTE.len()]);
            cv.fill(
                Rect {
                    x0: xa,
                    x1: xb,
                    y0: plot.y0,
                    y1: plot.y1,
                },
                c,
                s.alpha,
            )?;
            if let Some(l) = &s.label {
                cv.text(
                    l,
                    ((xa + xb) / 2.0, plot.y0 + m.pad * 0.6),
                    SPAN_PX * m.f,
                    TEXT,
                    Al::Mid,
                    Al::Start,
                    false,
                    false,
                )?;
            }
        }
        Ok(())
    }

    /// Draws the histograms (colours `hc`): translucent bars and an outline.
    fn draw_hists<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        plot: Rect,
        hc: &[Color],
    ) -> Result<(), PlotError> {
        let p = self.prep;
        let map = self.mapper(plot);
        for (b, &c) in p.hists.iter().zip(hc) {
            let base = if p.y.scale == Scale::Log {
                p.y.lo
            } else {
                0.0f64.max(p.y.lo)
            };
            let mut outline = Vec::new();
            for (k, &hgt) in b.heights.iter().enumerate() {
                let (xa, xb) = (
                    map((p.x.t(b.edges[k]), base)).0,
                    map((p.x.t(b.edges[k + 1]), base)).0,
                );
                let top = p.y.t(hgt);
                let ytop = if top.is_finite() {
                    map((0.0, top.min(p.y.hi))).1
                } else {
                    map((0.0, base)).1
                };
                let ybase = map((0.0, base)).1;
                if xa.is_finite() && xb.is_finite() {
                    let (xa, xb) = (xa.max(plot.x0), xb.min(plot.x1));
                    if xb > xa && ytop < ybase {
                        cv.fill(
                            Rect {
                                x0: xa,
                                x1: xb,
                                y0: ytop.max(plot.y0),
                                y1: ybase,
                            },
                            c,
                            0.35,
                        )?;
                    }
                    outline.push((xa, ytop));
                    outline.push((xb, ytop));
                }
            }
            if let (Some(&first), Some(&last)) = (outline.first(), outline.last()) {
                let yb = map((0.0, base)).1;
                let mut path = vec![(first.0, yb)];
                path.extend(outline);
                path.push((last.0, yb));
                for l in clip_polyline(&path, &plot) {
                    cv.polyline(&l, c, 1.0, 1.6, Dash::Solid)?;
                }
            }
        }
        Ok(())
    }

    /// Draws one series (style `s`, colour and marker `l`, points and error bars `sp`): its
    /// line (reduced to the per-column envelope when dense), error bars and markers.
    fn draw_series<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        plot: Rect,
        m: &Metrics,
        s: &Series,
        l: &Look,
        sp: &SeriesPts,
    ) -> Result<(), PlotError> {
        let (pts, err) = sp;
        let map = self.mapper(plot);
        let mut px: Vec<(f64, f64)> = pts.iter().map(|&q| map(q)).collect();
        if s.line {
            let sorted = px
                .windows(2)
                .all(|w| w[1].0 >= w[0].0 || w[1].0.is_nan() || w[0].0.is_nan());
            let line_pts = if sorted && px.len() > 4 * plot.w() as usize {
                decimate(&px)
            } else {
                px.clone()
            };
            for seg in clip_polyline(&line_pts, &plot) {
                cv.polyline(&seg, l.color, s.alpha, s.width, s.dash)?;
            }
        }
        if let Some(e) = err {
            let cap = 4.0 * cv.s * m.f;
            for (q, &(lo, hi)) in px.iter().zip(e) {
                if !(q.0.is_finite() && q.0 >= plot.x0 && q.0 <= plot.x1) {
                    continue;
                }
                let lo = if lo.is_finite() { map((0.0, lo)).1 } else { plot.y1 };
                let hi = if hi.is_finite() {
                    map((0.0, hi)).1
                } else {
                    continue;
                };
                for seg in clip_polyline(&[(q.0, lo), (q.0, hi)], &plot) {
                    cv.polyline(&seg, l.color, s.alpha, 1.3, Dash::Solid)?;
                }
                for yy in [lo, hi] {
                    if yy >= plot.y0 && yy <= plot.y1 {
                        cv.polyline(
                            &[(q.0 - cap, yy), (q.0 + cap, yy)],
                            l.color,
                            s.alpha,
                            1.3,
                            Dash::Solid,
                        )?;
                    }
                }
            }
        }
        if l.marker != Marker::None {
            px.retain(|q| q.0.is_finite() && q.1.is_finite() && plot.contains(*q));
            // One marker per canvas pixel is enough (keeps huge scatter plots small in SVG).
            let mut seen = std::collections::HashSet::with_capacity(px.len().min(1 << 20));
            px.retain(|q| seen.insert((q.0.round() as i32, q.1.round() as i32)));
            for q in px {
                cv.marker(
                    l.marker,
                    q,
                    s.marker_size * m.f.sqrt(),
                    l.color,
                    s.alpha,
                    s.hollow,
                )?;
            }
        }
        Ok(())
    }

    /// Draws the horizontal and vertical reference lines, clipped to the plot area.
    fn draw_refs<DB: DrawingBackend>(&self, cv: &mut Canvas<DB>, plot: Rect) -> Result<(), PlotError> {
        let (ax, p) = (self.ax, self.prep);
        let map = self.mapper(plot);
        for r in &ax.refs {
            let line = if r.vertical {
                let x = map((p.x.t(r.at), 0.0)).0;
                [(x, plot.y0), (x, plot.y1)]
            } else {
                let y = map((0.0, p.y.t(r.at))).1;
                [(plot.x0, y), (plot.x1, y)]
            };
            for seg in clip_polyline(&line, &plot) {
                cv.polyline(&seg, r.color, 1.0, r.width, r.dash)?;
            }
        }
        Ok(())
    }

    /// Writes "no data" in the middle of the plot area when the panel has nothing to show.
    fn draw_no_data<DB: DrawingBackend>(
        &self,
        cv: &mut Canvas<DB>,
        plot: Rect,
        m: &Metrics,
    ) -> Result<(), PlotError> {
        let p = self.prep;
        if p.empty {
            let c = ((plot.x0 + plot.x1) / 2.0, (plot.y0 + plot.y1) / 2.0);
            cv.text(
                "no data",
                c,
                LABEL_PX * m.f,
                Color::GREY,
                Al::Mid,
                Al::Mid,
                false,
                false,
            )?;
        }
        Ok(())
    }
}
