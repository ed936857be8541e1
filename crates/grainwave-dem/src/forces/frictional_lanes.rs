//! The frictional pair loop on lanes: the contacts of a chunk are evaluated [`LANES`] at a
//! time, side by side in vector registers, with the same numbers to the bit as the
//! pair-by-pair loop.
//!
//! One frictional contact is a long chain of dependent operations (about 230 flops with 5
//! square roots and 6 divisions, [`super::frictional_pairs::contact_math`]): pair by pair
//! the core waits on the latency of each root and division (170–200 cycles per pair on the
//! AMD EPYC of `docs/performance.md`). Across pairs the chains are independent, so the loop
//! here walks the chunk's pairs in list order in blocks of [`LANES`] consecutive pairs
//! ([`Block`]) and evaluates each block on lanes: the contact test (the separation and sum of
//! radii, as the one-pair loop), then `contact_math` on every lane, the bodies gathered by
//! index, the pairs' coefficients and history read from consecutive slots. The compiler
//! turns that loop over lanes into vector instructions (AVX-512 or AVX2 where the CPU has
//! them, chosen at run time; two lanes of SSE2 otherwise), the branches of the Coulomb cap
//! and the history's rescaling into selects. A chunk's last, partial block goes pair by pair.
//!
//! The results are then booked in list order, touching pairs from their lane (history,
//! sums, action), pairs found apart by [`apart`], so the history, the chunk's sums and the
//! actions handed on come in the order, and with the bits, of the pair-by-pair loop: every
//! lane runs the same IEEE operations in the same order (no fused multiply–adds: Rust does
//! not contract `a * b + c`), and a square root or a division is correctly rounded in every
//! instruction set. `tests/frictional_threads.rs` compares the two loops bit for bit, and
//! the unit test below the instruction sets.
//!
//! Used for one uniform law with [`crate::contact::LawKernel::LANES`] (linear, Hertz), in
//! 2-D and 3-D, without rolling resistance and without per-contact recording, on lists that
//! [`lanes_fit`]; the other cases take the pair-by-pair loop.
use super::frictional::Friction;
use super::frictional_buffer::{PairOut, Sums};
use super::frictional_pairs::{
    Bodies, PairIn, PairMath, Slots, apart, book, contact_math, pair_contact, separation,
};
use crate::contact::LawKernel;
use crate::neighbor::PairList;
use crate::simbox::min_image;

/// Contacts evaluated side by side.
pub const LANES: usize = 8;

/// A block of [`LANES`] consecutive pairs of the list, from `q`, and their bodies.
#[derive(Clone, Copy, Default)]
struct Block {
    q: usize,
    i: [usize; LANES],
    j: [usize; LANES],
}

/// What every lane reads besides the history: the bodies and the list.
struct Sources<'a, const D: usize> {
    b: &'a Bodies<'a, D>,
    list: &'a PairList,
    /// C of the stiffness C√R*, when it follows from the radii; else per pair (`PairList::stiffnesses`)
    /// or shared by all
    k_radii: Option<f64>,
    k_per_pair: bool,
    k_shared: f64,
    l: [f64; D],
    il: [f64; D],
}

/// The results of a block, one array per quantity, that the walk books in list order (the
/// new history of the touching pairs included).
#[derive(Clone, Copy)]
struct Results<const D: usize> {
    /// r² < r_s²: the pair touches
    touch: [bool; LANES],
    ft: [[f64; LANES]; D],
    a: [f64; LANES],
    g: [[f64; LANES]; D],
    f: [[f64; LANES]; D],
    ti: [[f64; LANES]; 3],
    tj: [[f64; LANES]; 3],
    energy: [f64; LANES],
    step_j: [f64; LANES],
    delta: [f64; LANES],
}

impl<const D: usize> Default for Results<D> {
    fn default() -> Self {
        let z = [0.0; LANES];
        Results {
            touch: [false; LANES],
            ft: [z; D],
            a: z,
            g: [z; D],
            f: [z; D],
            ti: [z; 3],
            tj: [z; 3],
            energy: z,
            step_j: z,
            delta: z,
        }
    }
}

impl<const D: usize> Results<D> {
    /// Lane `l` as the one-pair loop's result, for [`book`].
    #[inline(always)]
    fn lane(&self, l: usize) -> PairMath<D> {
        PairMath {
            out: PairOut {
                f: std::array::from_fn(|c| self.f[c][l]),
                ti: std::array::from_fn(|c| self.ti[c][l]),
                tj: std::array::from_fn(|c| self.tj[c][l]),
            },
            ft: std::array::from_fn(|c| self.ft[c][l]),
            a: self.a[l],
            g: std::array::from_fn(|c| self.g[c][l]),
            energy: self.energy[l],
            step_j: self.step_j[l],
            delta: self.delta[l],
            // read by `book` only while recording, when the lanes do not run
            fnt: 0.0,
            ftan: [0.0; D],
        }
    }
}

/// The contact test and `contact_math` on every lane of `blk` (module docs): the bodies
/// gathered by index, the pairs' coefficients and history read from consecutive slots; each
/// lane's contact test, new history, action, energies and overlap go to `o` (a lane apart
/// computes numbers that the walk ignores: [`apart`] books it).
///
/// # Safety
/// `blk.i`, `blk.j` index the bodies; `hist` is the history of pairs `blk.q..blk.q + LANES`
/// (all in the list).
#[inline(always)]
unsafe fn evaluate<const D: usize, L: LawKernel, const DAMP: bool>(
    blk: &Block,
    src: &Sources<D>,
    hist: History<D>,
    law: &L,
    fr: &Friction,
    o: &mut Results<D>,
) {
    let (b, list) = (src.b, src.list);
    let q = blk.q;
    let window = q..q + LANES;
    let kt = &list.kt[window.clone()];
    let damp = if DAMP {
        &list.damp[window.clone()]
    } else {
        &[0.0; LANES][..]
    };
    let kp = if src.k_per_pair {
        &list.stiffnesses()[window]
    } else {
        &[0.0; LANES][..]
    };
    let (hft, ha, hg) = hist;
    let (hft, ha, hg) = (&hft[..LANES], &ha[..LANES], &hg[..LANES]);
    for l in 0..LANES {
        let (i, j) = (blk.i[l], blk.j[l]);
        // SAFETY: the caller's promise; gathers without bounds checks vectorise
        unsafe {
            let at = |v: &[f64], x: usize| *v.get_unchecked(x);
            let mut d = [0.0; D];
            let mut r2 = 0.0;
            for c in 0..D {
                let dc = min_image(at(&b.pos[c], i) - at(&b.pos[c], j), src.l[c], src.il[c]);
                d[c] = dc;
                r2 += dc * dc;
            }
            let (ri, rj) = (at(b.radius, i), at(b.radius, j));
            // 2-D: the spin about z only (`Rotation::components`)
            let spin = |x: usize| -> [f64; 3] {
                std::array::from_fn(|c| if D == 3 || c == 2 { at(&b.omega[c], x) } else { 0.0 })
            };
            // `PairList::radius_sum` (no sum of radii stored) and `PairList::stiffness`, the
            // same operations
            let rs = ri + rj;
            let k_pair = match src.k_radii {
                Some(c) => c * (ri * rj / (ri + rj)).sqrt(),
                None if src.k_per_pair => kp[l],
                None => src.k_shared,
            };
            let p = PairIn {
                d,
                r2,
                rs,
                k: k_pair,
                kt: kt[l],
                damp: if DAMP { damp[l] } else { 0.0 },
                ri,
                rj,
                vi: std::array::from_fn(|c| at(&b.vel[c], i)),
                vj: std::array::from_fn(|c| at(&b.vel[c], j)),
                wi: spin(i),
                wj: spin(j),
                ft: hft[l],
                a: ha[l],
                g: hg[l],
            };
            // a uniform law: normal calls with tag 0, tangential with the law's (as the
            // one-pair loop)
            let m = contact_math::<D, L, DAMP>(&p, 0, L::KIND, &[], 0, law, fr);
            o.touch[l] = r2 < rs * rs;
            for c in 0..D {
                o.f[c][l] = m.out.f[c];
                o.ft[c][l] = m.ft[c];
                o.g[c][l] = m.g[c];
            }
            o.a[l] = m.a;
            for c in 0..3 {
                o.ti[c][l] = m.out.ti[c];
                o.tj[c][l] = m.out.tj[c];
            }
            o.energy[l] = m.energy;
            o.step_j[l] = m.step_j;
            o.delta[l] = m.delta;
        }
    }
}

/// A block's window of the history: spring force, contact measure, G.
type History<'a, const D: usize> = (&'a [[f64; D]], &'a [f64], &'a [[f64; D]]);

type Evaluate<const D: usize, L> =
    for<'a> unsafe fn(&Block, &Sources<D>, History<'a, D>, &L, &Friction, &mut Results<D>);

/// [`evaluate`] compiled for one instruction set: `$name`, with `$features` enabled (the
/// same source; only the instructions differ).
macro_rules! evaluate_for {
    ($name:ident, $doc:literal $(, $features:literal)?) => {
        #[doc = concat!("[`evaluate`] compiled for ", $doc, ".")]
        ///
        /// # Safety
        /// As [`evaluate`], on a CPU with these instructions.
        $(#[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)])?
        unsafe fn $name<const D: usize, L: LawKernel, const DAMP: bool>(
            blk: &Block,
            src: &Sources<D>,
            hist: History<D>,
            law: &L,
            fr: &Friction,
            o: &mut Results<D>,
        ) {
            unsafe { evaluate::<D, L, DAMP>(blk, src, hist, law, fr, o) }
        }
    };
}

evaluate_for!(evaluate_avx512, "AVX-512", "avx512f,avx512dq,avx512vl,avx2");
evaluate_for!(evaluate_avx2, "AVX2", "avx2");
evaluate_for!(evaluate_baseline, "the build's baseline instruction set");

/// The widest [`evaluate`] this CPU runs.
fn pick<const D: usize, L: LawKernel, const DAMP: bool>() -> Evaluate<D, L> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl")
        {
            return evaluate_avx512::<D, L, DAMP>;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return evaluate_avx2::<D, L, DAMP>;
        }
    }
    evaluate_baseline::<D, L, DAMP>
}

/// Whether the lanes can take a list: every coefficient they read is stored per pair or
/// shared (no sum of radii per pair; tangential, and with damping damping, coefficients per
/// pair) and the spins are allocated for the `n` bodies.
pub(super) fn lanes_fit<const D: usize>(
    list: &PairList,
    damp: bool,
    omega: &[Vec<f64>; 3],
    n: usize,
) -> bool {
    let pairs = list.j.len();
    list.rsum.is_empty()
        && list.kt.len() == pairs
        && (!damp || list.damp.len() == pairs)
        && (list.uniform_stiffness().is_some()
            || list.hertz_scale().is_some()
            || list.stiffnesses().len() == pairs)
        && crate::particles::Rotation::components(D)
            .iter()
            .all(|&c| omega[c].len() == n)
}

/// One chunk's walk: the pairs in list order, [`LANES`] at a time.
struct Walk<'b, 'c, const D: usize, L> {
    src: Sources<'b, D>,
    law: &'b L,
    fr: &'b Friction,
    s: &'b mut Slots<'c, D>,
    sums: &'b mut Sums,
    eval: Evaluate<D, L>,
    block: Block,
    results: Results<D>,
    lanes: usize,
    /// touching contacts evaluated on lanes
    contacts: u64,
}

impl<const D: usize, L: LawKernel> Walk<'_, '_, D, L> {
    /// Evaluates the full block and books its pairs in list order: the touching ones from
    /// their lane, the others by [`apart`].
    fn flush<F: FnMut(usize, usize, usize, PairOut<D>)>(&mut self, act: &mut F) {
        debug_assert_eq!(self.lanes, LANES);
        let k0 = self.block.q - self.s.q0;
        let hist = (
            &self.s.ft[k0..k0 + LANES],
            &self.s.a[k0..k0 + LANES],
            &self.s.g[k0..k0 + LANES],
        );
        // SAFETY: `pick` chose an instruction set this CPU has; the list's indices index the
        // bodies, and `hist` is the block's window
        unsafe { (self.eval)(&self.block, &self.src, hist, self.law, self.fr, &mut self.results) };
        let r = &self.results;
        for l in 0..LANES {
            let (q, i, j) = (self.block.q + l, self.block.i[l], self.block.j[l]);
            if r.touch[l] {
                let m = r.lane(l);
                book(q - self.s.q0, &m, self.src.list.share(j), self.s, self.sums);
                act(q, i, j, m.out);
                self.contacts += 1;
            } else if self.s.a[q - self.s.q0] != 0.0 {
                let (b, list) = (self.src.b, self.src.list);
                let (d, r2) = separation(b.pos, i, j, &self.src.l, &self.src.il);
                let rs = list.radius_sum(q, i, j, b.radius);
                apart(q, i, j, &d, r2, rs, b, list, self.law, self.fr, self.s, self.sums);
            }
        }
        self.lanes = 0;
    }

    /// The pairs of a partial block, pair by pair.
    fn finish<const DAMP: bool, F: FnMut(usize, usize, usize, PairOut<D>)>(&mut self, act: &mut F) {
        let (b, list) = (self.src.b, self.src.list);
        for l in 0..self.lanes {
            let (q, i, j) = (self.block.q + l, self.block.i[l], self.block.j[l]);
            let o = pair_contact::<D, L, DAMP>(
                q,
                i,
                j,
                b,
                list,
                &self.src.l,
                &self.src.il,
                self.law,
                self.fr,
                self.s,
                self.sums,
            );
            if let Some(o) = o {
                act(q, i, j, o);
            }
        }
        self.lanes = 0;
    }
}

/// The pairs of particles `a..e` (whose pairs start at slot `s.q0`) on lanes, in list order:
/// the same history, sums and actions (`act(q, i, j, out)`) as the one-pair loop. Returns
/// the number of touching contacts evaluated. The list must [`lanes_fit`].
#[allow(clippy::too_many_arguments)]
pub(super) fn chunk_on_lanes<const D: usize, L: LawKernel, const DAMP: bool, F>(
    a: usize,
    e: usize,
    b: &Bodies<D>,
    list: &PairList,
    l: [f64; D],
    il: [f64; D],
    law: &L,
    fr: &Friction,
    s: &mut Slots<D>,
    sums: &mut Sums,
    mut act: F,
) -> u64
where
    F: FnMut(usize, usize, usize, PairOut<D>),
{
    debug_assert!(lanes_fit::<D>(list, DAMP, b.omega, b.radius.len()));
    let mut w = Walk {
        src: Sources {
            b,
            list,
            k_radii: list.hertz_scale(),
            k_per_pair: list.uniform_stiffness().is_none() && list.hertz_scale().is_none(),
            k_shared: list.uniform_stiffness().unwrap_or(0.0),
            l,
            il,
        },
        law,
        fr,
        s,
        sums,
        eval: pick::<D, L, DAMP>(),
        block: Block::default(),
        results: Results::default(),
        lanes: 0,
        contacts: 0,
    };
    for i in a..e {
        for q in list.start[i] as usize..list.start[i + 1] as usize {
            let n = w.lanes;
            if n == 0 {
                w.block.q = q;
            }
            w.block.i[n] = i;
            w.block.j[n] = list.j[q] as usize;
            w.lanes += 1;
            if w.lanes == LANES {
                w.flush(&mut act);
            }
        }
    }
    w.finish::<DAMP, F>(&mut act);
    w.contacts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::NormalModel;
    use crate::contact::hertz::HertzKernel;
    use crate::contact::tangential::{TangentialModel, VelocityArm};
    use crate::{Material, Shape, SimBox, Species, SystemBuilder};

    /// A small sheared lattice of touching Hertz–Mindlin spheres with spins, run a few steps
    /// so the springs are loaded.
    fn loaded() -> crate::System<3> {
        let mut b = SystemBuilder::<3>::new();
        let s = b.add_species(Species {
            name: "glass".into(),
            shape: Shape::Sphere,
            material: Material {
                young_modulus_pa: 63e9,
                poisson_ratio: 0.23,
                density_kg_m3: 2500.0,
            },
        });
        let (n, a) = (6, 2.999e-3);
        let mut x = 0u64;
        let mut rnd = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let p = [i, j, k].map(|c| c as f64 * a);
                    let v = [rnd(), rnd(), rnd()].map(|c| 0.3 * c);
                    b.add_particle(p, v, 1.5e-3 * (1.0 + 1e-4 * rnd()), s, None);
                }
            }
        }
        b.simbox(SimBox::new([0.0; 3], [n as f64 * a; 3], [true; 3]).unwrap())
            .contact(NormalModel::Hertz, 0.7)
            .tangential(
                TangentialModel::Mindlin {
                    friction: 0.3,
                    damping_ratio: 0.4,
                },
                None,
            )
            .dt(1e-8);
        let mut sys = b.build().unwrap();
        for _ in 0..50 {
            sys.step().unwrap();
        }
        sys
    }

    /// Every instruction set this CPU has gives the baseline's bits on every lane.
    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        let sys = loaded();
        let p = &sys.particles;
        let rot = p.rot.as_ref().unwrap();
        let list = &sys.neighbors().pairs;
        let h = sys.tangential_history().unwrap();
        let b = Bodies {
            pos: &p.pos,
            vel: &p.vel,
            radius: &p.radius,
            omega: &rot.omega,
        };
        assert!(lanes_fit::<3>(list, true, b.omega, p.len()));
        let src = Sources {
            b: &b,
            list,
            k_radii: list.hertz_scale(),
            k_per_pair: list.uniform_stiffness().is_none() && list.hertz_scale().is_none(),
            k_shared: list.uniform_stiffness().unwrap_or(0.0),
            l: sys.simbox.periodic_lengths(),
            il: sys.simbox.inverse_periodic_lengths(),
        };
        let fr = Friction {
            mu: 0.3,
            damping_ratio: 0.4,
            rolling: None,
            arm: VelocityArm::ContactPoint,
            spring_keeps_dashpot: false,
            dt: 1e-8,
            lanes: true,
        };
        let mut variants: Vec<(&str, Evaluate<3, HertzKernel>)> =
            vec![("baseline", evaluate_baseline::<3, HertzKernel, true>)];
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                variants.push(("avx2", evaluate_avx2::<3, HertzKernel, true>));
            }
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512vl")
            {
                variants.push(("avx512", evaluate_avx512::<3, HertzKernel, true>));
            }
        }
        let owner: Vec<usize> = (0..p.len())
            .flat_map(|i| (list.start[i]..list.start[i + 1]).map(move |_| i))
            .collect();
        let mut loaded_lanes = 0;
        for q in (0..list.len() - LANES).step_by(LANES) {
            let blk = Block {
                q,
                i: std::array::from_fn(|l| owner[q + l]),
                j: std::array::from_fn(|l| list.j[q + l] as usize),
            };
            let hist = (&h.ft[q..q + LANES], &h.a[q..q + LANES], &h.g[q..q + LANES]);
            let mut out: Vec<Results<3>> = Vec::new();
            for (_, f) in &variants {
                let mut o = Results::default();
                // SAFETY: the indices come from the list; each instruction set was detected
                unsafe { f(&blk, &src, hist, &HertzKernel, &fr, &mut o) };
                out.push(o);
            }
            loaded_lanes += (0..LANES)
                .filter(|&l| out[0].touch[l] && out[0].ft[0][l] != 0.0)
                .count();
            let bits = |o: &Results<3>| -> Vec<u64> {
                o.ft.iter()
                    .chain(&o.g)
                    .chain(&o.f)
                    .chain(&o.ti)
                    .chain(&o.tj)
                    .flatten()
                    .chain(&o.a)
                    .chain(&o.energy)
                    .chain(&o.step_j)
                    .chain(&o.delta)
                    .map(|x| x.to_bits())
                    .collect()
            };
            for (k, (name, _)) in variants.iter().enumerate().skip(1) {
                assert_eq!(out[k].touch, out[0].touch, "{name}: contact test, block at {q}");
                for l in (0..LANES).filter(|&l| out[0].touch[l]) {
                    let (x, y) = (bits(&out[0]), bits(&out[k]));
                    let per = x.len() / LANES;
                    for m in 0..per {
                        assert_eq!(
                            x[m * LANES + l],
                            y[m * LANES + l],
                            "{name}: lane {l} of block {q}"
                        );
                    }
                }
            }
        }
        println!(
            "instruction sets compared: {:?}",
            variants.iter().map(|v| v.0).collect::<Vec<_>>()
        );
        assert!(loaded_lanes > 100, "{loaded_lanes} lanes with a loaded spring");
    }
}
