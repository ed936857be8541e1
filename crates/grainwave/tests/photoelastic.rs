//! `grainwave photoelastic …` end to end, through the built binary.
use std::path::Path;
use std::process::{Command, Output};

fn gw(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .arg("photoelastic")
        .args(args)
        .output()
        .expect("run grainwave")
}

fn ok(args: &[&str]) -> Output {
    let o = gw(args);
    assert!(
        o.status.success(),
        "{args:?}\nstderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn fails_with(args: &[&str], needles: &[&str]) {
    let o = gw(args);
    assert!(!o.status.success(), "{args:?} should fail");
    // miette wraps long lines: compare with the frame characters and line breaks removed
    let e = String::from_utf8_lossy(&o.stderr).replace('│', " ");
    let e = e.split_whitespace().collect::<Vec<_>>().join(" ");
    for n in needles {
        assert!(e.contains(n), "stderr lacks `{n}`:\n{e}");
    }
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn disk_writes_image_maps_and_summary() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("disk");
    let o = out.to_str().unwrap();
    ok(&[
        "disk",
        "--force",
        "10",
        "--radius",
        "1e-3",
        "--thickness",
        "1e-3",
        "--fringe-value",
        "2000",
        "--pixels",
        "64",
        "--out",
        o,
    ]);
    let s = summary(&out);
    let (p, d, l) = (10.0, 2e-3, 1e-3);
    let unit = p / (std::f64::consts::PI * d * l);
    let c = &s["centre"];
    assert!((c["sigma_xx_pa"].as_f64().unwrap() / unit - 2.0).abs() < 1e-9);
    assert!((c["sigma_yy_pa"].as_f64().unwrap() / unit + 6.0).abs() < 1e-9);
    assert!((c["difference_pa"].as_f64().unwrap() / unit - 8.0).abs() < 1e-9);
    assert!((c["fringe_order"].as_f64().unwrap() - 8.0 * unit * l / 2000.0).abs() < 1e-9);
    assert!(s["provenance"]["version"].is_string());
    assert!(out.join("disk.png").exists());
    let map = std::fs::read_to_string(out.join("stress_map.csv")).unwrap();
    assert!(map.starts_with("x_m,y_m,sigma1_pa,sigma2_pa,difference_pa,fringe_order\n"));
    assert!(map.lines().count() > 7000);
    // existing folder needs --overwrite
    fails_with(
        &[
            "disk",
            "--force",
            "10",
            "--radius",
            "1e-3",
            "--thickness",
            "1e-3",
            "--fringe-value",
            "2000",
            "--out",
            o,
        ],
        &["already exists", "--overwrite"],
    );
}

#[test]
fn strain_optic_coefficients_give_the_fringe_value() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("k");
    ok(&[
        "disk",
        "--contact",
        "90,1",
        "--contact",
        "270,1",
        "--radius",
        "5e-3",
        "--thickness",
        "3e-3",
        "--strain-optic",
        "0.15",
        "--young",
        "2.5e9",
        "--poisson",
        "0.38",
        "--wavelength",
        "576e-9",
        "--pixels",
        "32",
        "--light",
        "white-rgb",
        "--out",
        out.to_str().unwrap(),
    ]);
    let f = summary(&out)["fringe_value_n_per_m"].as_f64().unwrap();
    let expect = 576e-9 * 2.5e9 / (2.0 * 0.15 * 1.38);
    assert!((f - expect).abs() < 1e-9 * expect, "{f} vs {expect}");
}

#[test]
fn bad_disk_input_names_the_argument() {
    let t = tempfile::tempdir().unwrap();
    let o = t.path().join("x");
    let o = o.to_str().unwrap();
    let base = ["--radius", "1e-3", "--thickness", "1e-3", "--out", o];
    let with =
        |extra: &[&'static str]| -> Vec<&str> { extra.iter().copied().chain(base.iter().copied()).collect() };
    fails_with(
        &with(&["disk", "--force", "-1", "--fringe-value", "200"]),
        &["--force", "-1"],
    );
    fails_with(
        &with(&["disk", "--force", "1", "--fringe-value", "0"]),
        &["--fringe-value", "0"],
    );
    fails_with(&with(&["disk", "--force", "1"]), &["--fringe-value"]);
    fails_with(
        &with(&["disk", "--contact", "90,1,120", "--fringe-value", "200"]),
        &["alpha"],
    );
    fails_with(
        &with(&["disk", "--contact", "90;1", "--fringe-value", "200"]),
        &["--contact"],
    );
    fails_with(
        &with(&["disk", "--force", "1", "--fringe-value", "200", "--pixels", "0"]),
        &["--pixels"],
    );
    fails_with(
        &with(&[
            "disk",
            "--force",
            "1",
            "--strain-optic",
            "0.1",
            "--young",
            "1e9",
            "--poisson",
            "0.7",
        ]),
        &["poisson"],
    );
    assert!(!Path::new(o).exists());
}

fn chain(dir: &Path, forces: &[f64]) {
    std::fs::create_dir_all(dir).unwrap();
    let r = 2e-3;
    let mut frames = String::from("frame,time_s\n");
    for (k, f) in forces.iter().enumerate() {
        frames.push_str(&format!("{k},{}\n", k as f64 * 25e-6));
        std::fs::write(
            dir.join(format!("particles_{k:05}.csv")),
            format!(
                "id,x,y,z,radius,thickness,shape\n0,{r},0,0,{r},3e-3,disk\n1,{},0,0,{r},3e-3,disk\n2,{},0,0,{r},3e-3,disk\n",
                3.0 * r,
                5.0 * r
            ),
        )
        .unwrap();
        std::fs::write(
            dir.join(format!("contacts_{k:05}.csv")),
            format!(
                "i,j,px,py,pz,nx,ny,nz,fn,ftx,fty,ftz,bx,by,bz,ri,rj,li,lj\n\
                 0,-1,0,0,0,-1,0,0,{f},0,0,0,{},0,0,{r},0,3e-3,0\n\
                 0,1,{},0,0,1,0,0,{f},0,0,0,{},0,0,{r},{r},3e-3,3e-3\n\
                 1,2,{},0,0,1,0,0,{f},0,0,0,{},0,0,{r},{r},3e-3,3e-3\n",
                -r,
                2.0 * r,
                2.0 * r,
                4.0 * r,
                2.0 * r
            ),
        )
        .unwrap();
    }
    std::fs::write(dir.join("frames.csv"), frames).unwrap();
}

#[test]
fn render_writes_a_png_sequence_and_g2() {
    let t = tempfile::tempdir().unwrap();
    let net = t.path().join("network");
    chain(&net, &[0.0, 0.2, 0.4]);
    let out = t.path().join("movie");
    ok(&[
        "render",
        "--network",
        net.to_str().unwrap(),
        "--fringe-value",
        "200",
        "--width",
        "96",
        "--g2",
        "--out",
        out.to_str().unwrap(),
    ]);
    for k in 0..3 {
        assert!(out.join(format!("frames/frame_{k:05}.png")).exists());
    }
    let s = summary(&out);
    assert_eq!(s["frames_rendered"], 3);
    assert!((s["frame_rate_hz"].as_f64().unwrap() - 40_000.0).abs() < 1e-6);
    let g2 = std::fs::read_to_string(out.join("g2.csv")).unwrap();
    let rows: Vec<&str> = g2.lines().collect();
    assert_eq!(rows[0], "frame,time_s,particle_id,g2,g2_pixels,force_sum_n");
    assert_eq!(rows.len(), 1 + 3 * 3);
    // G² of particle 1 grows with the load; zero when unloaded
    let g = |row: &str| row.split(',').nth(3).unwrap().parse::<f64>().unwrap();
    assert_eq!(g(rows[2]), 0.0);
    assert!(g(rows[5]) > 0.0 && g(rows[8]) > g(rows[5]));
    // a subset of frames, and a bad range
    let out2 = t.path().join("m2");
    ok(&[
        "render",
        "--network",
        net.to_str().unwrap(),
        "--fringe-value",
        "200",
        "--width",
        "32",
        "--frames",
        "1..",
        "--out",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(summary(&out2)["frames_rendered"], 2);
    fails_with(
        &[
            "render",
            "--network",
            net.to_str().unwrap(),
            "--fringe-value",
            "200",
            "--frames",
            "7..9",
            "--out",
            t.path().join("m3").to_str().unwrap(),
        ],
        &["frames", "selects no frame"],
    );
    // an 8-bit CINE movie, readable by grainwave-video
    let out4 = t.path().join("m4");
    ok(&[
        "render",
        "--network",
        net.to_str().unwrap(),
        "--fringe-value",
        "200",
        "--width",
        "40",
        "--format",
        "cine",
        "--out",
        out4.to_str().unwrap(),
    ]);
    let cine = grainwave_video::cine::CineReader::open(out4.join("movie.cine")).unwrap();
    use grainwave_video::FrameSource;
    assert_eq!(cine.meta().frame_count, 3);
    assert_eq!(cine.meta().width, 40);
    assert!((cine.meta().frame_rate_hz.unwrap() - 40_000.0).abs() < 1e-6);
    assert_eq!(summary(&out4)["trigger_frame"], 0);
    // one frame has no frame rate: CINE needs --frame-rate
    fails_with(
        &[
            "render",
            "--network",
            net.to_str().unwrap(),
            "--fringe-value",
            "200",
            "--format",
            "cine",
            "--frames",
            "1..2",
            "--out",
            t.path().join("m6").to_str().unwrap(),
        ],
        &["--frame-rate"],
    );
    ok(&[
        "render",
        "--network",
        net.to_str().unwrap(),
        "--fringe-value",
        "200",
        "--width",
        "32",
        "--format",
        "cine",
        "--frames",
        "1..2",
        "--frame-rate",
        "1000",
        "--out",
        t.path().join("m7").to_str().unwrap(),
    ]);
    // a malformed network names the file and line
    std::fs::write(
        net.join("particles_00001.csv"),
        "id,x,y,z,radius,thickness,shape\n0,0,0,0,-1,1,disk\n",
    )
    .unwrap();
    fails_with(
        &[
            "render",
            "--network",
            net.to_str().unwrap(),
            "--fringe-value",
            "200",
            "--out",
            t.path().join("m5").to_str().unwrap(),
        ],
        &["particles_00001.csv", "line 2", "radius"],
    );
}

#[test]
fn invert_recovers_the_force_of_a_rendered_disk() {
    let t = tempfile::tempdir().unwrap();
    let disk = t.path().join("disk");
    // R = 5 mm on 0.1 mm pixels: 120 px image, centre at (60, 60) px, radius 50 px
    ok(&[
        "disk",
        "--force",
        "2.5",
        "--radius",
        "5e-3",
        "--thickness",
        "3e-3",
        "--fringe-value",
        "200",
        "--pixels",
        "120",
        "--pixel-size",
        "1e-4",
        "--supersample",
        "1",
        "--noise",
        "0.05",
        "--seed",
        "3",
        "--bit-depth",
        "16",
        "--out",
        disk.to_str().unwrap(),
    ]);
    let png = disk.join("disk.png");
    let out = t.path().join("inv");
    ok(&[
        "invert",
        "--image",
        png.to_str().unwrap(),
        "--centre-px",
        "60,60",
        "--radius-px",
        "50",
        "--pixel-size",
        "1e-4",
        "--thickness",
        "3e-3",
        "--contacts",
        "90,270",
        "--fringe-value",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]);
    let s = summary(&out);
    let c = &s["result"]["contacts"];
    for k in 0..2 {
        let f = c[k]["magnitude_n"].as_f64().unwrap();
        assert!((f - 2.5).abs() < 0.03 * 2.5, "contact {k}: {f}");
        assert!(c[k]["sigma_magnitude_n"].as_f64().unwrap() > 0.0);
    }
    assert_eq!(s["result"]["converged"], true);
    for f in ["forces.csv", "fit.png", "residual.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // the same with contact points in pixels (top and bottom of the rim)
    let out2 = t.path().join("inv2");
    ok(&[
        "invert",
        "--image",
        png.to_str().unwrap(),
        "--centre-px",
        "60,60",
        "--radius-px",
        "50",
        "--pixel-size",
        "1e-4",
        "--thickness",
        "3e-3",
        "--contact-points-px",
        "60,10,60,110",
        "--fringe-value",
        "200",
        "--out",
        out2.to_str().unwrap(),
    ]);
    let f = summary(&out2)["result"]["contacts"][0]["magnitude_n"]
        .as_f64()
        .unwrap();
    assert!((f - 2.5).abs() < 0.03 * 2.5);
    // bad input
    let o3 = t.path().join("inv3");
    let o3 = o3.to_str().unwrap();
    let args = |pts: &'static str| {
        vec![
            "invert",
            "--image",
            png.to_str().unwrap(),
            "--centre-px",
            "60,60",
            "--radius-px",
            "50",
            "--pixel-size",
            "1e-4",
            "--thickness",
            "3e-3",
            "--contact-points-px",
            pts,
            "--fringe-value",
            "200",
            "--out",
            o3,
        ]
    };
    fails_with(&args("60,10,60,80"), &["contact 1", "not on the rim"]);
    fails_with(&args("60,10,60"), &["--contact-points-px", "pairs"]);
    let mut a = args("60,10,60,110");
    a[6] = "500"; // radius larger than the image
    fails_with(&a, &["--centre-px", "does not lie inside"]);
    let mut a = args("60,10,60,110");
    a[2] = "/nonexistent/x.png";
    fails_with(&a, &["/nonexistent/x.png"]);
    // a 1 × 1 image has no pixels to fit
    let tiny = t.path().join("tiny.png");
    {
        let f = std::fs::File::create(&tiny).unwrap();
        let mut e = png::Encoder::new(f, 1, 1);
        e.set_color(png::ColorType::Grayscale);
        e.set_depth(png::BitDepth::Eight);
        e.write_header().unwrap().write_image_data(&[0]).unwrap();
    }
    fails_with(
        &[
            "invert",
            "--image",
            tiny.to_str().unwrap(),
            "--centre-px",
            "0.5,0.5",
            "--radius-px",
            "0.5",
            "--pixel-size",
            "1e-4",
            "--thickness",
            "3e-3",
            "--contacts",
            "90,270",
            "--fringe-value",
            "200",
            "--out",
            o3,
        ],
        &["empty image"],
    );
}

#[test]
fn g2cal_writes_the_curve_and_the_linear_range() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("cal");
    ok(&[
        "g2cal",
        "--radius",
        "5e-3",
        "--thickness",
        "3e-3",
        "--fringe-value",
        "200",
        "--pixel-size",
        "2.5e-4",
        "--force-min",
        "0.02",
        "--force-max",
        "3",
        "--points",
        "16",
        "--out",
        out.to_str().unwrap(),
    ]);
    let s = summary(&out);
    assert!(s["linear_range"]["slope_per_n"].as_f64().unwrap() > 0.0);
    let curve = std::fs::read_to_string(out.join("g2_curve.csv")).unwrap();
    assert_eq!(curve.lines().count(), 17);
    fails_with(
        &[
            "g2cal",
            "--radius",
            "5e-3",
            "--thickness",
            "3e-3",
            "--fringe-value",
            "200",
            "--pixel-size",
            "2.5e-4",
            "--force-min",
            "0",
            "--force-max",
            "3",
            "--out",
            t.path().join("c2").to_str().unwrap(),
        ],
        &["--force-min"],
    );
}

/// A pulse travelling at 300 m/s through a chain of disks, rendered as a CINE movie, is timed
/// by `grainwave video front`: the video pipeline on a simulated experiment recovers the
/// wave speed.
#[test]
fn video_front_recovers_the_speed_of_a_rendered_pulse() {
    use grainwave_photoelastic::network::write::write_network;
    use grainwave_photoelastic::network::{Contact, Frame, Particle, Partner, Shape};
    let t = tempfile::tempdir().unwrap();
    let (r, l, n) = (2e-3, 3e-3, 16usize);
    let (speed, width, dt) = (300.0, 6e-3, 12.5e-6);
    let particles: Vec<Particle> = (0..n)
        .map(|k| Particle {
            id: k as i64,
            position_m: [r + 2.0 * r * k as f64, 0.0, 0.0],
            radius_m: r,
            thickness_m: l,
            shape: Shape::Disk,
        })
        .collect();
    let frames: Vec<Frame> = (0..32)
        .map(|k| {
            let time_s = k as f64 * dt;
            let front = -3.0 * width + speed * time_s;
            let force = |x: f64| 0.05 + 0.4 * (-((x - front) / width).powi(2)).exp();
            let mut contacts = Vec::new();
            for i in 0..=n {
                let x = 2.0 * r * i as f64; // contact points, walls at both ends
                let (a, b, nx) = match i {
                    0 => (0, Partner::Wall(0), -1.0),
                    i if i == n => (n - 1, Partner::Wall(1), 1.0),
                    i => (i - 1, Partner::Particle(i), 1.0),
                };
                contacts.push(Contact {
                    i: a,
                    j: b,
                    point_m: [x, 0.0, 0.0],
                    normal: [nx, 0.0, 0.0],
                    fn_n: force(x),
                    ft_n: [0.0; 3],
                    branch_m: [2.0 * r * nx, 0.0, 0.0],
                    ri_m: r,
                    rj_m: r,
                    li_m: l,
                    lj_m: l,
                });
            }
            Frame {
                index: k,
                time_s,
                particles: particles.clone(),
                contacts,
            }
        })
        .collect();
    let net = t.path().join("network");
    write_network(&net, &frames).unwrap();
    let movie = t.path().join("movie");
    ok(&[
        "render",
        "--network",
        net.to_str().unwrap(),
        "--fringe-value",
        "200",
        "--width",
        "256",
        "--format",
        "cine",
        "--noise",
        "0.02",
        "--out",
        movie.to_str().unwrap(),
    ]);
    let s = summary(&movie);
    let pixel = s["camera"]["pixel_m"].as_f64().unwrap();
    let x_left = s["camera"]["x_left_m"].as_f64().unwrap();
    let h = s["camera"]["height"].as_u64().unwrap();
    // ROIs covering disks 3–4 and 11–12 (same phase along the chain, 8 diameters apart), so
    // both see the same pattern when the pulse passes
    let col = |x: f64| ((x - x_left) / pixel).round() as i64;
    let (a0, w) = (col(6.0 * r), col(10.0 * r) - col(6.0 * r));
    let b0 = col(22.0 * r);
    let front = t.path().join("front");
    let o = Command::new(env!("CARGO_BIN_EXE_grainwave"))
        .args(["video", "front", movie.join("movie.cine").to_str().unwrap()])
        .args([
            "--roi",
            &format!("a=rect:{a0}:0:{w}:{h}"),
            "--roi",
            &format!("b=rect:{b0}:0:{w}:{h}"),
        ])
        .args([
            "--pixel-scale",
            &pixel.to_string(),
            "--pick",
            "mid",
            "--baseline-frames",
            "3",
        ])
        .args(["--no-plots", "--no-kymograph", "--out", front.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = summary(&front)["result"]["speed_m_per_s"].as_f64().unwrap();
    assert!(
        (v - speed).abs() < 0.03 * speed,
        "video front speed {v} m/s vs {speed} m/s"
    );
}
