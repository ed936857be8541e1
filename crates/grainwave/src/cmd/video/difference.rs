//! `grainwave video diff`: difference frames |I(n) − I(n−k)| or |I(n) − I(ref)| as PNGs and
//! an animation (thesis Fig. 3.13).
use super::*;

#[derive(clap::Args, Debug)]
pub(super) struct DiffArgs {
    /// CINE file, TIFF, PNG, folder of images or glob pattern
    file: PathBuf,
    /// compare every frame with this reference frame instead of its predecessor
    #[arg(long, value_name = "N", value_parser = crate::cmd::flags::index)]
    reference: Option<usize>,
    /// consecutive differences |I(n) − I(n−STEP)|
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::count)]
    step: usize,
    /// frames to process, `START:END` (file indices, END exclusive)
    #[arg(long, value_name = "A:B")]
    frames: Option<String>,
    /// contrast stretch: none, global[:PCT], frame[:PCT], gain:G
    #[arg(long, default_value = "global:99.5")]
    stretch: String,
    /// write every K-th difference frame as PNG / animation frame
    #[arg(long, default_value_t = 1, value_parser = crate::cmd::flags::count)]
    every: usize,
    /// do not write the PNG sequence
    #[arg(long)]
    no_png: bool,
    /// do not write the animated GIF
    #[arg(long)]
    no_gif: bool,
    /// also write an animated PNG (APNG)
    #[arg(long)]
    apng: bool,
    /// animation playback rate [frames/s]
    #[arg(long, default_value_t = 10.0, value_parser = crate::cmd::flags::positive)]
    fps: f64,
    #[command(flatten)]
    open: OpenArgs,
    #[command(flatten)]
    out: OutArgs,
}

pub(super) fn diff_cmd(a: DiffArgs) -> Result<()> {
    let mut src = grainwave_video::open(&a.file, a.open.options())?;
    let meta = src.meta().clone();
    let range = parse_range(a.frames.as_deref(), meta.frame_count)?;
    let mode = match a.reference {
        Some(r) => DiffMode::Reference { frame: r },
        None => DiffMode::Consecutive { step: a.step },
    };
    let stretch = Stretch::parse(&a.stretch)?;
    if a.every == 0 {
        return Err(miette!("--every 0: it must be at least 1"));
    }
    let pairs = diff::pairs(mode, range.clone(), meta.frame_count)?;
    if pairs.is_empty() {
        return Err(miette!(
            "no difference frames: the range {}..{} has no frame {} frames after its start",
            range.start,
            range.end,
            a.step
        ));
    }
    let (w, h) = (meta.width, meta.height);
    let shown: Vec<usize> = (0..pairs.len()).step_by(a.every).collect();
    let path = in_outdir(&a.out, &a.file, "diff", |dir| {
        // pass 1 (global stretch): the histogram of all differences
        let shift = meta.significant_bits.saturating_sub(8);
        let top = if let Stretch::Global { percentile } = stretch {
            let mut hist = vec![0u64; 65536];
            let pb = progress(pairs.len(), "histogram");
            diff::for_each_diff(src.as_mut(), &pairs, &mut |d| {
                diff::histogram(&d.data, &mut hist);
                pb.inc(1);
                Ok(())
            })?;
            pb.finish_and_clear();
            Some(diff::hist_percentile(&hist, percentile).max(1) as f64)
        } else {
            None
        };
        let png_dir = dir.file("diff");
        if !a.no_png {
            std::fs::create_dir_all(&png_dir).into_diagnostic()?;
        }
        let mut gif = if a.no_gif {
            None
        } else {
            Some(grainwave_video::anim::GifAnimation::create(
                &dir.file("diff.gif"),
                w,
                h,
                a.fps,
            )?)
        };
        let mut apng = if a.apng {
            Some(grainwave_video::anim::ApngAnimation::create(
                &dir.file("diff.apng"),
                w,
                h,
                shown.len(),
                a.fps,
            )?)
        } else {
            None
        };
        let times: Vec<Option<f64>> = pairs.iter().map(|p| src.frame_time_s(p.0)).collect();
        let mut rows = Vec::with_capacity(pairs.len());
        let mut out8 = Vec::new();
        let mut k = 0usize;
        let mut hist = vec![0u64; 65536];
        let pb = progress(pairs.len(), "difference frames");
        diff::for_each_diff(src.as_mut(), &pairs, &mut |d| {
            rows.push((d.frame, d.against, times[k], d.sum, d.max));
            if k.is_multiple_of(a.every) {
                let t = match stretch {
                    Stretch::None => (1u32 << shift) as f64 * 255.0,
                    Stretch::Gain { gain } => 255.0 / gain,
                    Stretch::Global { .. } => top.unwrap_or(1.0),
                    Stretch::PerFrame { percentile } => {
                        hist.iter_mut().for_each(|v| *v = 0);
                        diff::histogram(&d.data, &mut hist);
                        diff::hist_percentile(&hist, percentile).max(1) as f64
                    }
                };
                diff::to_u8(&d.data, t, &mut out8);
                if !a.no_png {
                    grainwave_video::images::write_png_gray(
                        &png_dir.join(format!("diff_{:06}.png", d.frame)),
                        w,
                        h,
                        &out8,
                    )?;
                }
                if let Some(g) = gif.as_mut() {
                    g.add(&out8)?;
                }
                if let Some(p) = apng.as_mut() {
                    p.add(&out8)?;
                }
            }
            k += 1;
            pb.inc(1);
            Ok(())
        })?;
        pb.finish_and_clear();
        if let Some(g) = gif {
            g.finish()?;
        }
        if let Some(p) = apng {
            p.finish()?;
        }
        grainwave_video::report::diff_csv(&dir.file("diff.csv"), &rows)?;
        let timed = rows.iter().all(|r| r.2.is_some());
        let x: Vec<f64> = rows
            .iter()
            .map(|r| {
                if timed {
                    r.2.unwrap_or(0.0) * 1e3
                } else {
                    r.0 as f64
                }
            })
            .collect();
        let y: Vec<f64> = rows.iter().map(|r| r.3 as f64).collect();
        grainwave_video::plots::diff_sums(
            dir.path(),
            &x,
            if timed { "time from trigger [ms]" } else { "frame" },
            &y,
        )?;
        let summary = serde_json::json!({
            "command": "video diff",
            "input": a.file,
            "meta": meta,
            "mode": mode,
            "stretch": stretch,
            "stretch_top": top,
            "frames": [range.start, range.end],
            "difference_frames": pairs.len(),
            "written_frames": shown.len(),
            "png": !a.no_png, "gif": !a.no_gif, "apng": a.apng, "fps": a.fps,
            "provenance": Provenance::current(),
        });
        grainwave_io::json::write_pretty(&dir.file("summary.json"), &summary)?;
        Ok(())
    })?;
    println!("wrote {} ({} difference frames)", path.display(), pairs.len());
    Ok(())
}
