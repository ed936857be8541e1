//! Particle and contact records as the ranks send them: flat `u64` words (floats by their
//! bits, so nothing is rounded in transit).
use crate::ContactState;

/// The state of one particle that a rank hands to another (migration, ghosts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Body<const D: usize> {
    pub tag: u64,
    pub species: u16,
    pub fixed: bool,
    pub radius: f64,
    pub mass: f64,
    pub pos: [f64; D],
    pub vel: [f64; D],
    pub force: [f64; D],
    pub omega: [f64; 3],
    pub torque: [f64; 3],
}

/// Words per [`Body`].
pub(super) const fn body_words(d: usize) -> usize {
    4 + 3 * d + 6
}

/// Words per per-step ghost update: position, velocity, force, angular velocity, torque.
pub(super) const fn update_words(d: usize) -> usize {
    3 * d + 6
}

impl<const D: usize> Body<D> {
    pub fn push(&self, out: &mut Vec<u64>) {
        out.push(self.tag);
        out.push(self.species as u64 | (self.fixed as u64) << 32);
        out.push(self.radius.to_bits());
        out.push(self.mass.to_bits());
        self.push_update(out);
    }

    pub fn push_update(&self, out: &mut Vec<u64>) {
        for v in [&self.pos, &self.vel, &self.force] {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
        out.extend(self.omega.iter().map(|x| x.to_bits()));
        out.extend(self.torque.iter().map(|x| x.to_bits()));
    }

    pub fn read(w: &[u64]) -> Self {
        let f = |k: usize| f64::from_bits(w[k]);
        let mut b = Body {
            tag: w[0],
            species: (w[1] & 0xffff) as u16,
            fixed: (w[1] >> 32) & 1 == 1,
            radius: f(2),
            mass: f(3),
            pos: [0.0; D],
            vel: [0.0; D],
            force: [0.0; D],
            omega: [0.0; 3],
            torque: [0.0; 3],
        };
        b.read_update(&w[4..]);
        b
    }

    pub fn read_update(&mut self, w: &[u64]) {
        let f = |k: usize| f64::from_bits(w[k]);
        for c in 0..D {
            self.pos[c] = f(c);
            self.vel[c] = f(D + c);
            self.force[c] = f(2 * D + c);
        }
        for c in 0..3 {
            self.omega[c] = f(3 * D + c);
            self.torque[c] = f(3 * D + 3 + c);
        }
    }
}

/// A wall contact's first key in a contact record (wall index | this bit): tells it from a
/// pair's.
pub(super) const WALL_FLAG: u64 = 1 << 63;

/// Words per contact record: two keys and the state.
pub(super) const fn contact_words(d: usize) -> usize {
    2 + 2 * d + 1
}

pub(super) fn push_contact<const D: usize>(a: u64, b: u64, s: &ContactState<D>, out: &mut Vec<u64>) {
    out.push(a);
    out.push(b);
    out.extend(s.ft.iter().map(|x| x.to_bits()));
    out.push(s.a.to_bits());
    out.extend(s.g.iter().map(|x| x.to_bits()));
}

pub(super) fn read_contact<const D: usize>(w: &[u64]) -> (u64, u64, ContactState<D>) {
    let f = |k: usize| f64::from_bits(w[k]);
    (
        w[0],
        w[1],
        ContactState {
            ft: std::array::from_fn(|c| f(2 + c)),
            a: f(2 + D),
            g: std::array::from_fn(|c| f(3 + D + c)),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_round_trip_bit_for_bit() {
        let b = Body::<3> {
            tag: 123_456_789_012,
            species: 7,
            fixed: true,
            radius: 1e-3,
            mass: f64::MIN_POSITIVE,
            pos: [0.1, -0.0, 1e300],
            vel: [1.0, 2.0, 3.0],
            force: [-1e-300, 5.0, 6.0],
            omega: [7.0, 8.0, 9.0],
            torque: [10.0, 11.0, 12.0],
        };
        let mut w = Vec::new();
        b.push(&mut w);
        assert_eq!(w.len(), body_words(3));
        let r = Body::<3>::read(&w);
        assert_eq!(r, b);
        assert_eq!(r.pos[1].to_bits(), (-0.0f64).to_bits());
        let s = ContactState::<3> {
            ft: [1.0, -2.0, 3.0],
            a: 4e-5,
            g: [5.0, 6.0, -7.0],
        };
        let mut w = Vec::new();
        push_contact(3, 9, &s, &mut w);
        assert_eq!(w.len(), contact_words(3));
        assert_eq!(read_contact::<3>(&w), (3, 9, s));
    }
}
