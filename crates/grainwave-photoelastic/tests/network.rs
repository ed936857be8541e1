//! Force-network folders written by hand, read, and rendered.
use grainwave_photoelastic::image::Image;
use grainwave_photoelastic::movie::{
    FrameSink, MovieOptions, PngSequence, cine_sink, movie_timing, render_movie,
};
use grainwave_photoelastic::network::{Network, Partner, Shape, write::write_network};
use grainwave_photoelastic::render::{RenderOptions, render};
use grainwave_photoelastic::scene::{bounds, disks_of_frame, fit_grid, render_frame};
use grainwave_photoelastic::{FringeValue, Optics};
use grainwave_video::FrameSource;
use grainwave_video::cine::CineReader;
use std::f64::consts::PI;
use std::path::Path;

const R: f64 = 4e-3;
const L: f64 = 5e-3;
const F_SIGMA: f64 = 150.0;

fn optics() -> Optics {
    Optics::dark_field(FringeValue::new(F_SIGMA, 550e-9).unwrap())
}

/// A 3-disk chain along x between two walls, compressed by `f` N, plus one free disk above.
fn chain_folder(dir: &Path, forces: &[f64]) {
    std::fs::create_dir_all(dir).unwrap();
    let mut frames = String::from("frame,time_s\n");
    for (k, f) in forces.iter().enumerate() {
        frames.push_str(&format!("{k},{}\n", k as f64 * 25e-6));
        let r = R;
        let parts = format!(
            "id,x,y,z,radius,thickness,shape\n\
             10,{},0,0,{r},{L},disk\n\
             11,{},0,0,{r},{L},disk\n\
             12,{},0,0,{r},{L},disk\n\
             13,{},{},0,{r},{L},disk\n",
            r,
            3.0 * r,
            5.0 * r,
            3.0 * r,
            2.5 * r
        );
        std::fs::write(dir.join(format!("particles_{k:05}.csv")), parts).unwrap();
        let mut c = String::from("i,j,px,py,pz,nx,ny,nz,fn,ftx,fty,ftz,bx,by,bz,ri,rj,li,lj\n");
        c.push_str(&format!("0,-1,0,0,0,-1,0,0,{f},0,0,0,{},0,0,{r},0,{L},0\n", -r));
        c.push_str(&format!(
            "0,1,{},0,0,1,0,0,{f},0,0,0,{},0,0,{r},{r},{L},{L}\n",
            2.0 * r,
            2.0 * r
        ));
        c.push_str(&format!(
            "1,2,{},0,0,1,0,0,{f},0,0,0,{},0,0,{r},{r},{L},{L}\n",
            4.0 * r,
            2.0 * r
        ));
        c.push_str(&format!(
            "2,-2,{},0,0,1,0,0,{f},0,0,0,{},0,0,{r},0,{L},0\n",
            6.0 * r,
            r
        ));
        std::fs::write(dir.join(format!("contacts_{k:05}.csv")), c).unwrap();
    }
    std::fs::write(dir.join("frames.csv"), frames).unwrap();
}

fn order(f: f64) -> f64 {
    8.0 * f / (PI * 2.0 * R * F_SIGMA)
}

#[test]
fn a_chain_renders_as_diametrically_loaded_disks() {
    let dir = tempfile::tempdir().unwrap();
    let net_dir = dir.path().join("network");
    chain_folder(&net_dir, &[0.0, 1.1, 2.3]);
    let net = Network::open(&net_dir).unwrap();
    assert_eq!(net.frames.len(), 3);
    assert!((net.frames[1].time_s - 25e-6).abs() < 1e-18);
    let frame = net.load(2).unwrap();
    assert_eq!(frame.particles.len(), 4);
    assert_eq!(frame.particles[3].id, 13);
    assert_eq!(frame.contacts[0].j, Partner::Wall(0));
    assert_eq!(frame.contacts[3].j, Partner::Wall(1));
    let (disks, stats) = disks_of_frame(&frame).unwrap();
    assert_eq!(stats.contact_forces, 6);
    assert_eq!(stats.unloaded_particles, 1);
    // each chain disk carries F at β = 0 and β = π
    for d in &disks[..3] {
        assert_eq!(d.disk.contacts.len(), 2);
        for c in &d.disk.contacts {
            assert!((c.normal_n - 2.3).abs() < 1e-12 && c.tangential_n.abs() < 1e-12);
        }
        assert!(d.disk.imbalance().relative(R) < 1e-12);
    }
    // camera: 1 px = R/25, so disk centres fall on pixel centres
    let b = bounds(&frame.particles).unwrap();
    let g = fit_grid(b, 0.0, 150, None).unwrap();
    assert!((g.pixel_m - R / 25.0).abs() < 1e-15);
    let img = render(&disks, &optics(), &g, &RenderOptions::default()).unwrap();
    let (same, same_stats) = render_frame(&frame, &optics(), &g, &RenderOptions::default()).unwrap();
    assert_eq!(same, img);
    assert_eq!(same_stats, stats);
    let expect = (PI * order(2.3)).sin().powi(2);
    #[allow(clippy::needless_range_loop)]
    for k in 0..3 {
        // the pixel nearest the disk centre ((2k+1)R, 0)
        let col = (((2 * k + 1) as f64 * R - g.x_left_m) / g.pixel_m) as usize;
        let row = ((g.y_top_m - 0.0) / g.pixel_m) as usize;
        let (xc, yc) = g.centre(col as f64, row as f64);
        assert!((xc - (2 * k + 1) as f64 * R).abs() <= 0.51 * g.pixel_m && yc.abs() <= 0.51 * g.pixel_m);
        let v = img.get(col, row, 0);
        let ds = disks[k]
            .disk
            .stress_at(xc - disks[k].centre_m[0], yc)
            .difference();
        assert!((v - (PI * ds * L / F_SIGMA).sin().powi(2)).abs() < 1e-12);
        assert!((v - expect).abs() < 0.05, "{v} vs {expect}");
    }
    // the free disk (and the unloaded frame 0) are dark
    let (xc, yc) = (3.0 * R, 2.5 * R);
    let col = ((xc - g.x_left_m) / g.pixel_m) as usize;
    let row = ((g.y_top_m - yc) / g.pixel_m) as usize;
    assert_eq!(img.get(col, row, 0), 0.0);
    let f0 = net.load(0).unwrap();
    let (d0, _) = disks_of_frame(&f0).unwrap();
    let img0 = render(&d0, &optics(), &g, &RenderOptions::default()).unwrap();
    assert!(img0.data.iter().all(|&v| v == 0.0));
}

#[test]
fn spheres_render_like_disks_whatever_the_thickness() {
    let dir = tempfile::tempdir().unwrap();
    let net_dir = dir.path().join("network");
    chain_folder(&net_dir, &[1.7]);
    let net = Network::open(&net_dir).unwrap();
    let frame = net.load(0).unwrap();
    let mut spheres = frame.clone();
    for p in &mut spheres.particles {
        p.shape = Shape::Sphere;
        p.thickness_m = 0.0;
    }
    let g = fit_grid(bounds(&frame.particles).unwrap(), 0.05, 90, None).unwrap();
    let a = render(
        &disks_of_frame(&frame).unwrap().0,
        &optics(),
        &g,
        &RenderOptions::default(),
    )
    .unwrap();
    let (ds, _) = disks_of_frame(&spheres).unwrap();
    assert!((ds[0].disk.thickness_m - 2.0 * R).abs() < 1e-15);
    let b = render(&ds, &optics(), &g, &RenderOptions::default()).unwrap();
    for (x, y) in a.data.iter().zip(&b.data) {
        assert!((x - y).abs() < 1e-12);
    }
    // round trip through the writer
    let again = dir.path().join("again");
    write_network(&again, &[spheres.clone()]).unwrap();
    let back = Network::open(&again).unwrap().load(0).unwrap();
    assert_eq!(back, spheres);
}

#[test]
fn tangential_forces_and_3d_projections() {
    // a disk pressed obliquely by a wall: the in-plane force keeps its tangential part
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("frames.csv"), "frame,time_s\n7,0.5\n").unwrap();
    std::fs::write(
        d.join("particles_00007.csv"),
        "id,x,y,z,radius,thickness,shape\n0,0,0,0,1e-3,0,sphere\n1,0,0,2e-3,1e-3,0,sphere\n",
    )
    .unwrap();
    // contact 0: sphere 0 with wall 0 below, tangential force +x on 0
    // contact 1: along z only (out of the image plane): skipped
    std::fs::write(
        d.join("contacts_00007.csv"),
        "i,j,px,py,pz,nx,ny,nz,fn,ftx,fty,ftz,bx,by,bz,ri,rj,li,lj\n\
         0,-1,0,-1e-3,0,0,-1,0,2.0,0.5,0,0,0,-1e-3,0,1e-3,0,0,0\n\
         0,1,0,0,1e-3,0,0,1,1.0,0,0,0,0,0,2e-3,1e-3,1e-3,0,0\n",
    )
    .unwrap();
    let net = Network::open(d).unwrap();
    assert_eq!(net.frames[0].index, 7);
    let frame = net.load(0).unwrap();
    let (disks, stats) = disks_of_frame(&frame).unwrap();
    assert_eq!(stats.skipped_out_of_plane, 1);
    let c = disks[0].disk.contacts[0];
    // normal n = −ŷ ⇒ β = −90°, t̂ = ẑ × n̂ = (1, 0): F_t = +0.5
    assert!((c.angle_rad + 0.5 * PI).abs() < 1e-12);
    assert!((c.normal_n - 2.0).abs() < 1e-12 && (c.tangential_n - 0.5).abs() < 1e-12);
    let f = c.force();
    assert!((f[0] - 0.5).abs() < 1e-12 && (f[1] - 2.0).abs() < 1e-12);
}

fn expect_err(dir: &Path, file: &str, content: &str, needles: &[&str]) {
    std::fs::write(dir.join(file), content).unwrap();
    let e = Network::open(dir)
        .and_then(|n| n.load(0))
        .unwrap_err()
        .to_string();
    for n in needles {
        assert!(e.contains(n), "`{e}` lacks `{n}`");
    }
}

#[test]
fn malformed_files_give_errors_naming_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    assert!(
        Network::open(&d.join("missing"))
            .unwrap_err()
            .to_string()
            .contains("not a folder")
    );
    chain_folder(d, &[1.0]);
    let good_p = std::fs::read_to_string(d.join("particles_00000.csv")).unwrap();
    let good_c = std::fs::read_to_string(d.join("contacts_00000.csv")).unwrap();
    expect_err(
        d,
        "frames.csv",
        "frame,time\n0,0\n",
        &["frames.csv", "missing column `time_s`"],
    );
    expect_err(
        d,
        "frames.csv",
        "frame,time_s\n0,0\n0,1\n",
        &["line 3", "follows"],
    );
    expect_err(d, "frames.csv", "frame,time_s\n", &["lists no frames"]);
    std::fs::write(d.join("frames.csv"), "frame,time_s\n0,0\n").unwrap();
    expect_err(
        d,
        "particles_00000.csv",
        &good_p.replace("disk\n13", "cube\n13"),
        &["particles_00000.csv", "line 4", "unknown shape `cube`"],
    );
    expect_err(
        d,
        "particles_00000.csv",
        &good_p.replace(",radius,", ",r,"),
        &["missing column `radius`"],
    );
    expect_err(
        d,
        "particles_00000.csv",
        &good_p.replacen(&format!(",{L},disk"), ",0,disk", 1),
        &["line 2", "thickness"],
    );
    std::fs::write(d.join("particles_00000.csv"), &good_p).unwrap();
    let bad_fn = good_c.replacen(",1,0,0,1,", ",1,0,0,-1,", 1);
    assert_ne!(bad_fn, good_c);
    expect_err(
        d,
        "contacts_00000.csv",
        &bad_fn,
        &["contacts_00000.csv", "line 3", "`fn`", "< 0"],
    );
    expect_err(
        d,
        "contacts_00000.csv",
        &good_c.replacen("1,2,", "1,9,", 1),
        &["line 4", "`j`", "particle 9"],
    );
    expect_err(
        d,
        "contacts_00000.csv",
        &good_c.replacen("2,-2,", "5,-2,", 1),
        &["line 5", "`i`"],
    );
    expect_err(
        d,
        "contacts_00000.csv",
        &good_c.replacen("0,-1,0,0,0,-1,0,0,", "0,-1,0,0,0,-0.5,0,0,", 1),
        &["line 2", "unit vector"],
    );
    expect_err(
        d,
        "contacts_00000.csv",
        &good_c.replacen("0,-1,0,0,0,-1,0,0,", "0,-1,0,0,0,abc,0,0,", 1),
        &["line 2", "`nx`", "`abc`"],
    );
    expect_err(
        d,
        "contacts_00000.csv",
        &good_c.replacen("0,-1,0,0,0,", "0,-1,0.002,0,0,", 1),
        &["line 2", "px,py,pz", "not on its rim"],
    );
    std::fs::remove_file(d.join("contacts_00000.csv")).unwrap();
    let e = Network::open(d).unwrap().load(0).unwrap_err().to_string();
    assert!(
        e.contains("contacts_00000.csv") && e.contains("cannot open"),
        "{e}"
    );
}

struct Collect(Vec<(u64, f64, Image)>);
impl FrameSink for Collect {
    fn push(&mut self, image: &Image, index: u64, time_s: f64) -> grainwave_photoelastic::Result<()> {
        self.0.push((index, time_s, image.clone()));
        Ok(())
    }
    fn finish(self: Box<Self>) -> grainwave_photoelastic::Result<Vec<std::path::PathBuf>> {
        Ok(vec![])
    }
}

#[test]
fn movie_renders_every_frame_with_a_fixed_camera() {
    let dir = tempfile::tempdir().unwrap();
    let net_dir = dir.path().join("network");
    chain_folder(&net_dir, &[0.0, 0.1, 0.2, 0.3]);
    let net = Network::open(&net_dir).unwrap();
    let first = net.load(0).unwrap();
    let g = fit_grid(bounds(&first.particles).unwrap(), 0.02, 64, None).unwrap();
    let opts = MovieOptions {
        render: RenderOptions::default(),
        noise: 0.0,
        seed: 1,
        frames: (1, 4),
    };
    let mut sink = Collect(vec![]);
    let rep = render_movie(&net, &optics(), &g, &opts, &mut sink, &mut |_, _| {}).unwrap();
    assert_eq!(rep.len(), 3);
    assert_eq!(sink.0.len(), 3);
    assert_eq!(sink.0[0].0, 1);
    // brightness grows with load below the first fringe
    assert!(order(0.3) < 1.0);
    assert!(rep[0].mean_intensity < rep[1].mean_intensity && rep[1].mean_intensity < rep[2].mean_intensity);

    let out = dir.path().join("png");
    let mut png = PngSequence::new(&out, 8, 1.0).unwrap();
    render_movie(&net, &optics(), &g, &opts, &mut png, &mut |_, _| {}).unwrap();
    let files = Box::new(png).finish().unwrap();
    assert_eq!(files.len(), 4);
    assert!(out.join("frame_00003.png").exists());
    let list = std::fs::read_to_string(out.join("frames.csv")).unwrap();
    assert!(list.starts_with("frame,time_s,file\n1,"), "{list}");
    let back = Image::read_png(&out.join("frame_00002.png")).unwrap();
    assert_eq!((back.width, back.height), (g.width, g.height));
    let bad = MovieOptions {
        frames: (5, 9),
        ..opts
    };
    assert!(render_movie(&net, &optics(), &g, &bad, &mut Collect(vec![]), &mut |_, _| {}).is_err());

    // the same frames as an 8-bit CINE file: read back with grainwave-video, equal to the PNGs
    let (rate, trigger, uniform) = movie_timing(&net, (1, 4)).unwrap();
    assert!((rate - 40_000.0).abs() < 1e-6 && uniform);
    assert_eq!(trigger, -1); // frame 1 is at 25 µs: t = 0 lies one frame before the movie
    let cine = dir.path().join("movie.cine");
    let mut sink = cine_sink(&cine, &g, rate, trigger, 1.0, Some(3)).unwrap();
    render_movie(&net, &optics(), &g, &opts, sink.as_mut(), &mut |_, _| {}).unwrap();
    assert_eq!(sink.finish().unwrap(), vec![cine.clone()]);
    let mut reader = CineReader::open(&cine).unwrap();
    let meta = reader.meta().clone();
    assert_eq!(
        (meta.width, meta.height, meta.frame_count),
        (g.width, g.height, 3)
    );
    assert!((meta.frame_rate_hz.unwrap() - 40_000.0).abs() < 1e-6);
    let png = Image::read_png(&out.join("frame_00002.png")).unwrap();
    let f = reader.frame(1).unwrap();
    for row in 0..g.height {
        for col in 0..g.width {
            let want = (png.get(col, row, 0) * 255.0).round() as u16;
            assert_eq!(f.get(col, row), want, "pixel ({col}, {row})");
        }
    }
    // a CINE file needs a positive frame rate
    assert!(cine_sink(&dir.path().join("b.cine"), &g, 0.0, 0, 1.0, None).is_err());
}

/// A contact across a periodic boundary: j's listed centre is a box length away, the contact
/// point lies on the rim of its image at x_i + b. Accepted; without a consistent branch vector
/// the point is off j's rim (the help adds that i and j are rows, not ids).
#[test]
fn periodic_contacts_are_checked_against_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let r = 2e-3;
    let (xa, xb) = (r, 10.0 * r - r); // box [0, 10 r), periodic in x: b's image is at −r
    std::fs::write(d.join("frames.csv"), "frame,time_s\n0,0\n").unwrap();
    std::fs::write(
        d.join("particles_00000.csv"),
        format!("id,x,y,z,radius,thickness,shape\n7,{xa},0,0,{r},3e-3,disk\n9,{xb},0,0,{r},3e-3,disk\n"),
    )
    .unwrap();
    let header = "i,j,px,py,pz,nx,ny,nz,fn,ftx,fty,ftz,bx,by,bz,ri,rj,li,lj\n";
    let row = |bx: f64| format!("0,1,0,0,0,-1,0,0,0.5,0,0,0,{bx},0,0,{r},{r},3e-3,3e-3\n");
    std::fs::write(d.join("contacts_00000.csv"), format!("{header}{}", row(-2.0 * r))).unwrap();
    let f = Network::open(d).unwrap().load(0).unwrap();
    assert_eq!(f.contacts.len(), 1);
    let grid = fit_grid(bounds(&f.particles).unwrap(), 0.02, 64, None).unwrap();
    let (img, stats) = render_frame(&f, &optics(), &grid, &RenderOptions::default()).unwrap();
    // both disks carry the contact (one force each), none is drawn unloaded
    assert_eq!((stats.contact_forces, stats.unloaded_particles), (2, 0));
    assert!(img.data.iter().all(|v| v.is_finite()) && img.data.iter().any(|&v| v > 0.01));
    expect_err(
        d,
        "contacts_00000.csv",
        &format!("{header}{}", row(0.0)),
        &["line 2", "particle 1", "not on its rim"],
    );
}
