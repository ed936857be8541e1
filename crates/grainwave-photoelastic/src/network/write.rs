//! Writing frames in the force-network layout (atomic files).

use super::read::{CONTACT_COLUMNS, FRAME_COLUMNS, PARTICLE_COLUMNS, contacts_file, particles_file};
use super::types::Frame;
use crate::error::Result;
use std::io::Write;
use std::path::Path;

/// Writes `particles_NNNNN.csv` and `contacts_NNNNN.csv` of `frame` into `dir`.
pub fn write_frame(dir: &Path, frame: &Frame) -> Result<()> {
    grainwave_io::atomic::write_with(&dir.join(particles_file(frame.index)), |w| {
        writeln!(w, "{}", PARTICLE_COLUMNS.join(","))?;
        for p in &frame.particles {
            let [x, y, z] = p.position_m;
            writeln!(
                w,
                "{},{x:e},{y:e},{z:e},{:e},{:e},{}",
                p.id,
                p.radius_m,
                p.thickness_m,
                p.shape.name()
            )?;
        }
        Ok(())
    })?;
    grainwave_io::atomic::write_with(&dir.join(contacts_file(frame.index)), |w| {
        writeln!(w, "{}", CONTACT_COLUMNS.join(","))?;
        for c in &frame.contacts {
            let v = [
                c.point_m[0],
                c.point_m[1],
                c.point_m[2],
                c.normal[0],
                c.normal[1],
                c.normal[2],
                c.fn_n,
                c.ft_n[0],
                c.ft_n[1],
                c.ft_n[2],
                c.branch_m[0],
                c.branch_m[1],
                c.branch_m[2],
                c.ri_m,
                c.rj_m,
                c.li_m,
                c.lj_m,
            ];
            write!(w, "{},{}", c.i, c.j.to_j())?;
            for x in v {
                write!(w, ",{x:e}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Writes `frames.csv` listing (index, time [s]) pairs.
pub fn write_frames_csv(dir: &Path, frames: &[(u64, f64)]) -> Result<()> {
    grainwave_io::atomic::write_with(&dir.join("frames.csv"), |w| {
        writeln!(w, "{}", FRAME_COLUMNS.join(","))?;
        for (i, t) in frames {
            writeln!(w, "{i},{t:e}")?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Writes a whole network folder (creating `dir`): every frame and `frames.csv`.
pub fn write_network(dir: &Path, frames: &[Frame]) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| grainwave_io::IoError::write(dir, e))?;
    for f in frames {
        write_frame(dir, f)?;
    }
    let list: Vec<(u64, f64)> = frames.iter().map(|f| (f.index, f.time_s)).collect();
    write_frames_csv(dir, &list)
}
