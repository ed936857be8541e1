//! `[box]` and `[gravity]` of a 2-D/3-D scenario: the space the particles move in
//! (called by [`super::packing::to_packing`]).
use super::packing::{table_d, vec_d};
use super::{Loaded, ScenarioError, dem_error};
use grainwave_dem::{Gravity, SimBox, SystemBuilder, Wall, WallMotion};

/// Sets `b`'s box from `[box]` (an open box when there is none) and adds the fixed walls
/// `box.walls = true` asks for, named `box_xlo`, `box_xhi`, ... on every non-periodic face.
pub(crate) fn set_box<const D: usize>(l: &Loaded, b: &mut SystemBuilder<D>) -> Result<(), ScenarioError> {
    let s = &l.scenario;
    let mut simbox = SimBox::<D>::open();
    let mut box_walls = Vec::new();
    if let Some(bx) = &s.simbox {
        let size = vec_d::<D>(l, "box.size", &bx.size)?;
        let lo = match &bx.lo {
            Some(v) => vec_d::<D>(l, "box.lo", v)?,
            None => [0.0; D],
        };
        let periodic: [bool; D] = match &bx.periodic {
            Some(p) if p.len() == D => std::array::from_fn(|c| p[c]),
            Some(p) => return Err(l.error_at("box.periodic", format!("{} flags; give {D}", p.len()))),
            None => [false; D],
        };
        let hi: [f64; D] = std::array::from_fn(|c| lo[c] + size[c]);
        simbox = SimBox::new(lo, hi, periodic).map_err(|e| dem_error(l, e))?;
        if bx.walls {
            let names = ["x", "y", "z"];
            for c in 0..D {
                if periodic[c] {
                    continue;
                }
                for (side, p, sign) in [("lo", lo, -1.0), ("hi", hi, 1.0)] {
                    let mut n = [0.0; D];
                    n[c] = sign;
                    box_walls.push((format!("box_{}{side}", names[c]), p, n));
                }
            }
        }
    }
    b.simbox(simbox);
    for (name, p, n) in box_walls {
        b.add_wall(Wall::new(name, p, n, WallMotion::Fixed, None).map_err(|e| dem_error(l, e))?);
    }
    Ok(())
}

/// Sets `b`'s gravity from `[gravity]` (none when absent) and returns the largest
/// magnitude it reaches [m/s²] (a wall's drop height needs it).
pub(crate) fn set_gravity<const D: usize>(
    l: &Loaded,
    b: &mut SystemBuilder<D>,
) -> Result<f64, ScenarioError> {
    let s = &l.scenario;
    let g: Gravity<D> = match &s.gravity {
        None => Gravity::default(),
        Some(gs) => match (&gs.vector, &gs.table) {
            (Some(v), None) => Gravity::Constant(vec_d::<D>(l, "gravity.vector", v)?),
            (None, Some(t)) => {
                let (times_s, values) = table_d::<D>(l, "gravity.table", t)?;
                Gravity::Table { times_s, values }
            }
            (None, None) => return Err(l.error_at("gravity", "give gravity.vector or gravity.table")),
            (Some(_), Some(_)) => {
                return Err(l.error_at("gravity.table", "give gravity.vector or gravity.table, not both"));
            }
        },
    };
    g.validate().map_err(|e| dem_error(l, e))?;
    let g_max = match &g {
        Gravity::Constant(v) => v.iter().map(|x| x * x).sum::<f64>().sqrt(),
        Gravity::Table { values, .. } => values
            .iter()
            .map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt())
            .fold(0.0, f64::max),
    };
    b.gravity_profile(g);
    Ok(g_max)
}
