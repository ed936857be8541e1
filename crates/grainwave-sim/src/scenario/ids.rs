//! Particle ids given in a scenario (`particles.list.id`): checked against the ids the
//! particles before them have (docs/formats.md, "Particle ids").
use super::{Loaded, ScenarioError};
use grainwave_dem::SystemBuilder;
use grainwave_dem::particles::MAX_PARTICLE_ID;

/// Refuses `particles.list.N.id = id` (`key` is `particles.list.N`) when it is out of range
/// or another particle has it; the first `file_particles` particles came from the state file.
pub(crate) fn check_list_id<const D: usize>(
    l: &Loaded,
    b: &SystemBuilder<D>,
    key: &str,
    id: u64,
    file_particles: usize,
) -> Result<(), ScenarioError> {
    if id > MAX_PARTICLE_ID {
        return Err(l.error_at(
            &format!("{key}.id"),
            format!("{id}: ids are whole numbers from 0 to {MAX_PARTICLE_ID}"),
        ));
    }
    if let Some(j) = b.particles().slot_of_tag(id) {
        let owner = if j < file_particles {
            format!("particle {j} of particles.file, counting rows from 0")
        } else {
            format!("particles.list.{}", j - file_particles)
        };
        return Err(l.error_at(
            &format!("{key}.id"),
            format!("id {id} is taken (by {owner}): ids must be unique"),
        ));
    }
    Ok(())
}
