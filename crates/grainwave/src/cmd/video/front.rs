//! `grainwave video front`: summed intensity in ROIs, arrival picks, time of flight and
//! speed (thesis Fig. 3.9).
use super::*;

#[derive(clap::Args, Debug)]
pub(super) struct FrontArgs {
    /// CINE file, TIFF, PNG, folder of images or glob pattern
    file: PathBuf,
    /// region of interest: `[NAME=]strip:ROW[:HEIGHT]`, `[NAME=]rect:X:Y:W:H` or `full`; repeat in wave order
    #[arg(long, value_name = "SPEC")]
    roi: Vec<String>,
    /// ROI file (TOML, `[[roi]]` tables)
    #[arg(long, value_name = "TOML")]
    roi_file: Option<PathBuf>,
    /// object-side scale [m/px] for speeds in m/s
    #[arg(long, value_name = "M_PER_PX", value_parser = crate::cmd::flags::positive)]
    pixel_scale: Option<f64>,
    /// distance [m] between consecutive ROIs (repeat once per pair); overrides --pixel-scale
    #[arg(long, value_name = "M", value_parser = crate::cmd::flags::positive)]
    distance: Vec<f64>,
    /// arrival time used for the time of flight: start, threshold, mid, end
    #[arg(long, default_value = "start")]
    pick: PickTime,
    /// detection threshold in baseline standard deviations
    #[arg(long, default_value_t = 5.0, value_parser = crate::cmd::flags::positive)]
    k_sigma: f64,
    /// frames the curve must stay above the threshold
    #[arg(long, default_value_t = 3, value_parser = crate::cmd::flags::count)]
    persist: usize,
    /// baseline = the first N frames (default: the pre-trigger frames, else the first 10 %)
    #[arg(long, value_name = "N", value_parser = crate::cmd::flags::count)]
    baseline_frames: Option<usize>,
    /// the intensity rises (default) or falls at the arrival
    #[arg(long, value_parser = ["rise", "fall"], default_value = "rise")]
    polarity: String,
    /// frames to analyse, `START:END` (file indices, END exclusive)
    #[arg(long, value_name = "A:B")]
    frames: Option<String>,
    /// skip the kymograph
    #[arg(long)]
    no_kymograph: bool,
    /// skip the plots
    #[arg(long)]
    no_plots: bool,
    #[command(flatten)]
    open: OpenArgs,
    #[command(flatten)]
    out: OutArgs,
}

pub(super) fn front(a: FrontArgs) -> Result<()> {
    let mut src = grainwave_video::open(&a.file, a.open.options())?;
    let meta = src.meta().clone();
    let mut rois: Vec<Roi> = a.roi.iter().map(|s| Roi::parse(s)).collect::<Result<_, _>>()?;
    let mut scale = a.pixel_scale;
    if let Some(f) = &a.roi_file {
        let rf = RoiFile::read(f)?;
        rois.extend(rf.rois);
        scale = scale.or(rf.pixel_scale_m_per_px);
    }
    if rois.is_empty() {
        return Err(miette!(
            help = "e.g. --roi upper=strip:100 --roi lower=strip:400, or --roi-file rois.toml",
            "no ROI given"
        ));
    }
    let range = parse_range(a.frames.as_deref(), meta.frame_count)?;
    let cfg = FrontConfig {
        picker: PickerConfig {
            k_sigma: a.k_sigma,
            persist: a.persist,
            polarity: if a.polarity == "fall" {
                Polarity::Fall
            } else {
                Polarity::Rise
            },
            ..Default::default()
        },
        baseline: a.baseline_frames.map(BaselineSpec::First).unwrap_or_default(),
        pick_time: a.pick,
        pixel_scale_m_per_px: scale,
        distances_m: a.distance.clone(),
    };
    cfg.picker.validate().map_err(|e| miette!("{e}"))?;
    let path = in_outdir(&a.out, &a.file, "front", |dir| {
        let pb = progress(range.len(), "ROI sums");
        let opts = SumOptions {
            range: Some(range.clone()),
            kymograph: !a.no_kymograph,
            ..Default::default()
        };
        let series = grainwave_video::roi::roi_sums(src.as_mut(), &rois, &opts, &mut |d, _| {
            pb.set_position(d as u64)
        })?;
        pb.finish_and_clear();
        let result = grainwave_video::front::analyse(&series, &cfg)?;
        grainwave_video::report::roi_csv(&dir.file("roi.csv"), &series, meta.first_image_no)?;
        grainwave_video::report::picks_csv(&dir.file("picks.csv"), &result)?;
        if !a.no_plots {
            grainwave_video::plots::roi_curves(dir.path(), &series, &result)?;
            if let Some(k) = &series.kymograph {
                grainwave_video::plots::kymograph(dir.path(), k, &series, &result)?;
            }
        }
        let summary = serde_json::json!({
            "command": "video front",
            "input": a.file,
            "meta": meta,
            "frames": [range.start, range.end],
            "rois": series.rois.iter().zip(&series.rects).map(|(r, p)| serde_json::json!({"name": r.name, "shape": r.shape, "pixels": p})).collect::<Vec<_>>(),
            "picker": cfg.picker,
            "result": result,
            "kymograph": series.kymograph.as_ref().map(|k| serde_json::json!({"rows": k.rows, "columns": k.columns, "frames_per_column": k.bin})),
            "provenance": Provenance::current(),
        });
        grainwave_io::json::write_pretty(&dir.file("summary.json"), &summary)?;
        for arr in &result.arrivals {
            match (&arr.pick, arr.start_s, arr.end_s) {
                (Some(p), Some(s), Some(e)) => println!(
                    "{:<14} start {:.3} µs  end {:.3} µs  (frames {:.2} → {:.2}, SNR {:.1})",
                    arr.roi,
                    s * 1e6,
                    e * 1e6,
                    arr.start_frame.unwrap_or(f64::NAN),
                    arr.end_frame.unwrap_or(f64::NAN),
                    p.snr
                ),
                (Some(p), _, _) => println!(
                    "{:<14} frames {:.2} → {:.2} (SNR {:.1}; no frame times)",
                    arr.roi,
                    arr.start_frame.unwrap_or(f64::NAN),
                    arr.end_frame.unwrap_or(f64::NAN),
                    p.snr
                ),
                _ => eprintln!(
                    "{:<14} no arrival: {}",
                    arr.roi,
                    arr.no_pick.as_deref().unwrap_or("")
                ),
            }
        }
        for l in &result.legs {
            let tof = l
                .tof_s
                .map(|t| format!("{:.3} µs", t * 1e6))
                .or(l.tof_frames.map(|f| format!("{f:.2} frames")))
                .unwrap_or_else(|| "—".into());
            let v = l
                .speed_m_per_s
                .map(|v| format!("{v:.3} m/s"))
                .or(l
                    .speed_px_per_s
                    .map(|v| format!("{v:.1} px/s (give --pixel-scale or --distance for m/s)")))
                .unwrap_or_else(|| "—".into());
            println!("{} → {}: TOF {tof}, speed {v}", l.from, l.to);
        }
        Ok(())
    })?;
    println!("wrote {}", path.display());
    Ok(())
}
