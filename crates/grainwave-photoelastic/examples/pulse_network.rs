//! Writes a synthetic force network: a pressure pulse crossing a small hexagonal packing of
//! disks, in the layout of docs/formats.md ("Force network"), for trying
//! `grainwave photoelastic render` without a simulation.
//!
//! `cargo run -p grainwave-photoelastic --example pulse_network -- OUT_DIR [FRAMES]`
//!
//! The forces are prescribed, not simulated: every contact carries a static precompression
//! F_s plus a Gaussian pulse A·exp(−((x − c t)/w)²) travelling in +x at speed c, weighted by
//! how well the contact is aligned with x. Four walls close the packing.
use grainwave_photoelastic::network::write::write_network;
use grainwave_photoelastic::network::{Contact, Frame, Particle, Partner, Shape};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = args.next().unwrap_or_else(|| "pulse_network".into());
    let n_frames: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(12);
    let (r, l) = (5e-3, 3e-3); // radius, thickness [m]
    let (cols, rows) = (9usize, 5usize);
    let (f_static, amp, speed, width) = (0.3, 2.5, 300.0, 1.5 * 2.0 * r); // N, N, m/s, m
    let dt = 25e-6; // 40 kfps

    let mut particles = Vec::new();
    for j in 0..rows {
        let odd = j % 2 == 1;
        let n = if odd { cols - 1 } else { cols };
        for i in 0..n {
            let x = r + 2.0 * r * i as f64 + if odd { r } else { 0.0 };
            let y = r + 3f64.sqrt() * r * j as f64;
            particles.push(Particle {
                id: particles.len() as i64,
                position_m: [x, y, 0.0],
                radius_m: r,
                thickness_m: l,
                shape: Shape::Disk,
            });
        }
    }
    let x_right = 2.0 * r * cols as f64;
    let y_top = 2.0 * r + 3f64.sqrt() * r * (rows - 1) as f64;
    let mut frames = Vec::new();
    for k in 0..n_frames {
        let t = k as f64 * dt;
        let front = -3.0 * width + speed * t;
        let force = |x: f64, nx: f64| {
            f_static + amp * (-((x - front) / width).powi(2)).exp() * (0.4 + 0.6 * nx.abs())
        };
        let mut contacts = Vec::new();
        for a in 0..particles.len() {
            let pa = particles[a].position_m;
            for (b, pb) in particles.iter().enumerate().skip(a + 1) {
                let pb = pb.position_m;
                let d = [pb[0] - pa[0], pb[1] - pa[1]];
                let dist = d[0].hypot(d[1]);
                if dist < 2.0 * r * 1.001 {
                    let n = [d[0] / dist, d[1] / dist, 0.0];
                    let p = [pa[0] + r * n[0], pa[1] + r * n[1], 0.0];
                    contacts.push(Contact {
                        i: a,
                        j: Partner::Particle(b),
                        point_m: p,
                        normal: n,
                        fn_n: force(p[0], n[0]),
                        ft_n: [0.0; 3],
                        branch_m: [d[0], d[1], 0.0],
                        ri_m: r,
                        rj_m: r,
                        li_m: l,
                        lj_m: l,
                    });
                }
            }
            // walls: 0 at x = 0 (normal −x), 1 at x = x_right (+x), 2 at y = 0 (−y), 3 on top (+y)
            let walls = [
                (0usize, [-1.0, 0.0], pa[0]),
                (1, [1.0, 0.0], x_right - pa[0]),
                (2, [0.0, -1.0], pa[1]),
                (3, [0.0, 1.0], y_top - pa[1]),
            ];
            for (w, n, gap) in walls {
                if gap < r * 1.001 {
                    let p = [pa[0] + r * n[0], pa[1] + r * n[1], 0.0];
                    contacts.push(Contact {
                        i: a,
                        j: Partner::Wall(w),
                        point_m: p,
                        normal: [n[0], n[1], 0.0],
                        fn_n: force(p[0], n[0]),
                        ft_n: [0.0; 3],
                        branch_m: [r * n[0], r * n[1], 0.0],
                        ri_m: r,
                        rj_m: 0.0,
                        li_m: l,
                        lj_m: 0.0,
                    });
                }
            }
        }
        frames.push(Frame {
            index: k as u64,
            time_s: t,
            particles: particles.clone(),
            contacts,
        });
    }
    write_network(std::path::Path::new(&out), &frames)?;
    println!(
        "wrote {n_frames} frames of {} particles to {out}",
        particles.len()
    );
    Ok(())
}
