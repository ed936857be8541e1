//! Force-network frames of a 2-D/3-D run: the CSV layout `grainwave photoelastic render`
//! reads (`docs/formats.md`, "Force network") and VTK lines for ParaView.
use crate::RunError;
use crate::chain::outputs::num;
use grainwave_dem::measure::Contact;
use grainwave_dem::{Shape, System};
use grainwave_io::{IoError, atomic};
use std::io::Write;
use std::path::Path;

/// Writes one force-network frame: `particles_NNNNN.csv` and `contacts_NNNNN.csv` in the
/// layout of `docs/formats.md` ("Force network"), and `vtk/network_NNNNNN.vtp` lines.
pub fn write_network_frame<const D: usize>(
    sys: &System<D>,
    cs: &[Contact],
    dir: &Path,
    frame: usize,
) -> Result<(), RunError> {
    let p = &sys.particles;
    let g = |a: &[Vec<f64>; D], i: usize, c: usize| if c < D { a[c][i] } else { 0.0 };
    atomic::write_with(&dir.join(format!("particles_{frame:05}.csv")), |w| {
        writeln!(w, "id,x,y,z,radius,thickness,shape")?;
        for i in 0..p.len() {
            let (th, shape) = match sys.species[p.species[i] as usize].shape {
                Shape::Cylinder { length_m } => (length_m, if D == 2 { "disk" } else { "cylinder" }),
                Shape::Sphere => (0.0, "sphere"),
            };
            writeln!(
                w,
                "{},{},{},{},{},{},{}",
                p.tag[i],
                num(g(&p.pos, i, 0)),
                num(g(&p.pos, i, 1)),
                num(g(&p.pos, i, 2)),
                num(p.radius[i]),
                num(th),
                shape
            )?;
        }
        Ok(())
    })?;
    // the format indexes rows of the particle file, not ids
    let slot_of: std::collections::HashMap<u32, usize> =
        p.id.iter().enumerate().map(|(s, &i)| (i, s)).collect();
    let row = |id: i64| -> i64 { if id >= 0 { slot_of[&(id as u32)] as i64 } else { id } };
    atomic::write_with(&dir.join(format!("contacts_{frame:05}.csv")), |w| {
        writeln!(w, "i,j,px,py,pz,nx,ny,nz,fn,ftx,fty,ftz,bx,by,bz,ri,rj,li,lj")?;
        for c in cs {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                slot_of[&c.i],
                row(c.j),
                num(c.point[0]),
                num(c.point[1]),
                num(c.point[2]),
                num(c.normal[0]),
                num(c.normal[1]),
                num(c.normal[2]),
                num(c.fn_n),
                num(c.ft[0]),
                num(c.ft[1]),
                num(c.ft[2]),
                num(c.branch[0]),
                num(c.branch[1]),
                num(c.branch[2]),
                num(c.ri),
                num(c.rj),
                num(c.li),
                num(c.lj)
            )?;
        }
        Ok(())
    })?;
    // VTK: particle centres as points, particle–particle contacts as lines with their forces
    let pts: Vec<[f64; 3]> = (0..p.len())
        .map(|i| std::array::from_fn(|c| g(&p.pos, i, c)))
        .collect();
    let pairs: Vec<&Contact> = cs.iter().filter(|c| c.j >= 0).collect();
    let lines: Vec<[usize; 2]> = pairs
        .iter()
        .map(|c| [slot_of[&c.i], slot_of[&(c.j as u32)]])
        .collect();
    let fnv: Vec<f64> = pairs.iter().map(|c| c.fn_n).collect();
    let ftv: Vec<f64> = pairs
        .iter()
        .map(|c| c.ft.iter().map(|x| x * x).sum::<f64>().sqrt())
        .collect();
    let vdir = dir.join("vtk");
    std::fs::create_dir_all(&vdir).map_err(|e| IoError::write(&vdir, e))?;
    grainwave_io::vtk::PolyData::new(&pts)
        .point_scalar("radius", &p.radius)
        .lines(&lines)
        .cell_scalar("normal_force", &fnv)
        .cell_scalar("tangential_force", &ftv)
        .without_verts()
        .write(&vdir.join(format!("network_{frame:06}.vtp")))?;
    Ok(())
}
