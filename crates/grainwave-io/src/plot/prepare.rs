//! Checks a panel's data, transforms it to plotting space and chooses the axis ranges.
use super::PlotError;
use super::axes::{Axes, Bins, Heatmap, Scale, Series};

/// One axis: its scale and its range in plotting space (log10 units on log axes).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axis {
    pub scale: Scale,
    pub lo: f64,
    pub hi: f64,
}

impl Axis {
    /// Data value → plotting space (NaN when not representable, e.g. ≤ 0 on a log axis).
    pub fn t(&self, v: f64) -> f64 {
        to_space(self.scale, v)
    }
    /// Plotting space → data value.
    pub fn inv(&self, t: f64) -> f64 {
        match self.scale {
            Scale::Linear => t,
            Scale::Log => 10f64.powf(t),
        }
    }
}

pub(crate) fn to_space(scale: Scale, v: f64) -> f64 {
    match scale {
        Scale::Linear if v.is_finite() => v,
        Scale::Log if v.is_finite() && v > 0.0 => v.log10(),
        _ => f64::NAN,
    }
}

/// A histogram after binning.
pub(crate) struct Binned {
    pub edges: Vec<f64>,
    pub heights: Vec<f64>,
}

/// Heatmap colour limits, in colour space (log10 when the colour scale is logarithmic).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ColorScale {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

impl ColorScale {
    /// Value → [0, 1] along the colormap (NaN when the value cannot be shown).
    pub fn t(&self, v: f64) -> f64 {
        let s = if self.log {
            to_space(Scale::Log, v)
        } else {
            to_space(Scale::Linear, v)
        };
        if self.hi > self.lo {
            (s - self.lo) / (self.hi - self.lo)
        } else {
            0.5 * s / s
        }
    }
}

/// A series' points in plotting space (NaN = gap) and its error-bar ends.
pub(crate) type SeriesPts = (Vec<(f64, f64)>, Option<Vec<(f64, f64)>>);

/// A panel ready to draw.
pub(crate) struct Prepared {
    pub x: Axis,
    pub y: Axis,
    /// per series: points in plotting space (NaN = gap) and error-bar ends
    pub series: Vec<SeriesPts>,
    pub hists: Vec<Binned>,
    pub color: Option<ColorScale>,
    pub empty: bool,
}

struct Bounds {
    lo: f64,
    hi: f64,
}

impl Bounds {
    fn new() -> Self {
        Bounds {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
    fn add(&mut self, t: f64) {
        if t.is_finite() {
            self.lo = self.lo.min(t);
            self.hi = self.hi.max(t);
        }
    }
    fn valid(&self) -> bool {
        self.lo <= self.hi
    }
}

fn finite_values(v: &[f64]) -> impl Iterator<Item = f64> + '_ {
    v.iter().copied().filter(|x| x.is_finite())
}

/// Most bins a histogram may have.
const MAX_BINS: usize = 100_000;

fn bin(
    values: &[f64],
    bins: &Bins,
    shared: (f64, f64),
    density: bool,
    which: &str,
) -> Result<Binned, PlotError> {
    let edges = match bins {
        Bins::Edges(e) => {
            if e.len() < 2
                || e.len() > MAX_BINS + 1
                || e.iter().any(|v| !v.is_finite())
                || e.windows(2).any(|w| w[1] <= w[0])
            {
                return Err(PlotError::invalid(
                    which,
                    format!(
                        "histogram edges must be 2 to {} finite, strictly increasing values",
                        MAX_BINS + 1
                    ),
                ));
            }
            e.clone()
        }
        Bins::Count(n) if *n == 0 || *n > MAX_BINS => {
            return Err(PlotError::invalid(
                which,
                format!("histogram bin count {n} must be between 1 and {MAX_BINS}"),
            ));
        }
        Bins::Count(n) => uniform_edges(shared, *n),
        Bins::Auto => {
            let mut v: Vec<f64> = finite_values(values).collect();
            v.sort_by(f64::total_cmp);
            let n = v.len();
            let count = if n < 4 {
                5
            } else {
                let iqr = v[(3 * n) / 4] - v[n / 4];
                let width = 2.0 * iqr / (n as f64).cbrt();
                if width > 0.0 {
                    ((shared.1 - shared.0) / width).ceil() as usize
                } else {
                    10
                }
            };
            uniform_edges(shared, count.clamp(5, 200))
        }
    };
    let nb = edges.len() - 1;
    let mut counts = vec![0.0; nb];
    let mut total = 0usize;
    for v in finite_values(values) {
        if v < edges[0] || v > edges[nb] {
            continue;
        }
        let k = edges.partition_point(|e| *e <= v).saturating_sub(1).min(nb - 1);
        counts[k] += 1.0;
        total += 1;
    }
    if density && total > 0 {
        for (k, c) in counts.iter_mut().enumerate() {
            *c /= total as f64 * (edges[k + 1] - edges[k]);
        }
    }
    Ok(Binned {
        edges,
        heights: counts,
    })
}

fn uniform_edges((lo, hi): (f64, f64), n: usize) -> Vec<f64> {
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, lo + 0.5) };
    (0..=n).map(|k| lo + (hi - lo) * k as f64 / n as f64).collect()
}

fn manual(scale: Scale, r: (f64, f64), which: &str) -> Result<(f64, f64), PlotError> {
    let (a, b) = (to_space(scale, r.0), to_space(scale, r.1));
    if !(a.is_finite() && b.is_finite() && a < b) {
        let need = if scale == Scale::Log {
            "positive, finite, lo < hi (log axis)"
        } else {
            "finite, lo < hi"
        };
        return Err(PlotError::invalid(
            which,
            format!("range {} .. {} is not valid: need {need}", r.0, r.1),
        ));
    }
    Ok((a, b))
}

fn pad(scale: Scale, b: &Bounds, frac: f64) -> (f64, f64) {
    if !b.valid() {
        return (0.0, 1.0);
    }
    let (lo, hi) = (b.lo, b.hi);
    if hi - lo <= 1e-12 * lo.abs().max(1e-300) {
        return match scale {
            Scale::Log => (lo - 0.5, hi + 0.5),
            Scale::Linear => {
                let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
                (lo - d, hi + d)
            }
        };
    }
    let d = (hi - lo) * frac;
    (lo - d, hi + d)
}

/// Prepares panel `ax` (`which` names it in errors, e.g. `panel (0, 1)`).
pub(crate) fn prepare(ax: &Axes, which: &str) -> Result<Prepared, PlotError> {
    let (xs, ys) = (ax.x_scale, ax.y_scale);
    let mut bx = Bounds::new();
    let mut by = Bounds::new();
    let mut series = Vec::with_capacity(ax.series.len());
    let xr_manual = ax
        .x_range
        .map(|r| manual(xs, r, &format!("{which}: x axis")))
        .transpose()?;
    let yr_manual = ax
        .y_range
        .map(|r| manual(ys, r, &format!("{which}: y axis")))
        .transpose()?;
    for (i, s) in ax.series.iter().enumerate() {
        let (pts, err) = series_points(s, &series_name(s, i, which), xs, ys)?;
        for (k, &(x, y)) in pts.iter().enumerate() {
            // With a manual x range, the y range follows only the visible points.
            let visible = xr_manual.is_none_or(|(a, b)| x >= a && x <= b);
            if x.is_finite() && y.is_finite() && visible {
                bx.add(x);
                by.add(y);
                if let Some(e) = &err {
                    by.add(e[k].0);
                    by.add(e[k].1);
                }
            }
        }
        series.push((pts, err));
    }
    for r in &ax.refs {
        if r.vertical {
            bx.add(to_space(xs, r.at))
        } else {
            by.add(to_space(ys, r.at))
        }
    }
    for s in &ax.spans {
        bx.add(to_space(xs, s.x0));
        bx.add(to_space(xs, s.x1));
    }
    let mut tight_x = false;
    let mut tight_y = false;
    let mut color = None;
    if let Some(h) = &ax.heatmap {
        color = Some(heatmap_scale(
            h,
            &format!("{which}: heatmap"),
            (xs, ys),
            &mut bx,
            &mut by,
        )?);
        tight_x = true;
        tight_y = true;
    }
    let hists = histograms(ax, which, &mut bx, &mut by)?;
    let empty = !bx.valid() && !by.valid();
    let x = xr_manual.unwrap_or_else(|| pad(xs, &bx, if tight_x { 0.0 } else { 0.03 }));
    let mut y = yr_manual.unwrap_or_else(|| pad(ys, &by, if tight_y { 0.0 } else { 0.05 }));
    if yr_manual.is_none() && !ax.hists.is_empty() && ys == Scale::Linear && by.valid() && by.lo >= 0.0 {
        y.0 = 0.0;
    }
    for (name, (lo, hi)) in [("x", x), ("y", y)] {
        if !(hi - lo).is_finite() || hi - lo <= 0.0 {
            return Err(PlotError::invalid(
                format!("{which}: {name} axis"),
                format!("the data range {lo:e} .. {hi:e} cannot be drawn (too wide or empty); set a range"),
            ));
        }
    }
    let (x, y) = (
        Axis {
            scale: xs,
            lo: x.0,
            hi: x.1,
        },
        Axis {
            scale: ys,
            lo: y.0,
            hi: y.1,
        },
    );
    Ok(Prepared {
        x,
        y,
        series,
        hists,
        color,
        empty,
    })
}

/// How errors name series `i` of panel `which`: with its label when it has one.
fn series_name(s: &Series, i: usize, which: &str) -> String {
    match &s.label {
        Some(l) => format!("{which}: series {i} (`{l}`)"),
        None => format!("{which}: series {i}"),
    }
}

/// A series' points (sampled from its function, or its x and y) and error-bar ends in
/// plotting space (axis scales `xs`, `ys`); `name` names it in errors.
fn series_points(s: &Series, name: &str, xs: Scale, ys: Scale) -> Result<SeriesPts, PlotError> {
    let pts: Vec<(f64, f64)> = if let Some(c) = &s.func {
        let (a, b) = (to_space(xs, c.x0), to_space(xs, c.x1));
        if !(a.is_finite() && b.is_finite() && a != b) {
            return Err(PlotError::invalid(
                name,
                format!("curve range {} .. {} is not valid on this x axis", c.x0, c.x1),
            ));
        }
        (0..c.n)
            .map(|k| {
                let t = a + (b - a) * k as f64 / (c.n - 1) as f64;
                let x = if xs == Scale::Log { 10f64.powf(t) } else { t };
                (t, to_space(ys, (c.f)(x)))
            })
            .collect()
    } else {
        if s.x.len() != s.y.len() {
            return Err(PlotError::invalid(
                name,
                format!("x has {} values but y has {}", s.x.len(), s.y.len()),
            ));
        }
        s.x.iter()
            .zip(&s.y)
            .map(|(&x, &y)| (to_space(xs, x), to_space(ys, y)))
            .collect()
    };
    let err = match &s.y_err {
        None => None,
        Some(e) if e.len() != s.y.len() => {
            return Err(PlotError::invalid(
                name,
                format!("y_err has {} values but y has {}", e.len(), s.y.len()),
            ));
        }
        Some(e) => Some(
            s.y.iter()
                .zip(e)
                .map(|(&y, &d)| {
                    let d = d.abs();
                    (to_space(ys, y - d), to_space(ys, y + d))
                })
                .collect::<Vec<_>>(),
        ),
    };
    Ok((pts, err))
}

/// Checks heatmap `h` (`name` names it in errors), adds its extent to the bounds `bx`, `by`
/// (axis scales `(xs, ys)`) and chooses its colour limits.
fn heatmap_scale(
    h: &Heatmap,
    name: &str,
    (xs, ys): (Scale, Scale),
    bx: &mut Bounds,
    by: &mut Bounds,
) -> Result<ColorScale, PlotError> {
    if h.rows == 0 || h.cols == 0 || h.data.len() != h.rows * h.cols {
        return Err(PlotError::invalid(
            name,
            format!(
                "data has {} values but rows × cols = {} × {} (need ≥ 1 each)",
                h.data.len(),
                h.rows,
                h.cols
            ),
        ));
    }
    let [x0, x1, y0, y1] = h.extent.unwrap_or([0.0, h.cols as f64, 0.0, h.rows as f64]);
    for (v, s, is_x) in [(x0, xs, true), (x1, xs, true), (y0, ys, false), (y1, ys, false)] {
        let t = to_space(s, v);
        if !t.is_finite() {
            return Err(PlotError::invalid(
                name,
                format!("extent value {v} cannot be shown on this axis"),
            ));
        }
        if is_x { bx.add(t) } else { by.add(t) }
    }
    if !(x1 > x0 && y1 > y0) {
        return Err(PlotError::invalid(name, "extent needs x0 < x1 and y0 < y1"));
    }
    let cs = if h.log { Scale::Log } else { Scale::Linear };
    let (lo, hi) = match h.limits {
        Some((a, b)) => {
            let (a, b) = (to_space(cs, a), to_space(cs, b));
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(PlotError::invalid(
                    name,
                    "colour limits need lo < hi, finite (and positive on a log scale)",
                ));
            }
            (a, b)
        }
        None => {
            let mut b = Bounds::new();
            h.data.iter().for_each(|&v| b.add(to_space(cs, v)));
            if !b.valid() {
                (0.0, 1.0)
            } else if h.cmap.is_diverging() && !h.log {
                let m = b.lo.abs().max(b.hi.abs());
                if m > 0.0 { (-m, m) } else { (-1.0, 1.0) }
            } else if b.hi > b.lo {
                (b.lo, b.hi)
            } else {
                (b.lo - 0.5, b.hi + 0.5)
            }
        }
    };
    Ok(ColorScale { lo, hi, log: h.log })
}

/// Bins the histograms of panel `ax` (`which` names it in errors) over their shared value
/// range and adds their bins and heights to the bounds `bx`, `by`.
fn histograms(ax: &Axes, which: &str, bx: &mut Bounds, by: &mut Bounds) -> Result<Vec<Binned>, PlotError> {
    let (xs, ys) = (ax.x_scale, ax.y_scale);
    let mut hists = Vec::new();
    if !ax.hists.is_empty() {
        let mut all = Bounds::new();
        let mut shared_edges: Option<(f64, f64)> = None;
        for h in &ax.hists {
            finite_values(&h.values).for_each(|v| all.add(v));
            if let Bins::Edges(e) = &h.bins
                && let (Some(a), Some(b)) = (e.first(), e.last())
            {
                shared_edges = Some(shared_edges.map_or((*a, *b), |(p, q)| (p.min(*a), q.max(*b))));
            }
        }
        let shared = if all.valid() {
            (all.lo, all.hi)
        } else {
            shared_edges.unwrap_or((0.0, 1.0))
        };
        for (i, h) in ax.hists.iter().enumerate() {
            let b = bin(
                &h.values,
                &h.bins,
                shared,
                h.density,
                &format!("{which}: histogram {i}"),
            )?;
            bx.add(to_space(xs, b.edges[0]));
            bx.add(to_space(xs, *b.edges.last().expect("≥ 2 edges")));
            for &c in &b.heights {
                by.add(to_space(ys, c));
            }
            hists.push(b);
        }
        if ys == Scale::Linear {
            by.add(0.0);
        }
    }
    Ok(hists)
}
