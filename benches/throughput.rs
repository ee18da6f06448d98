//! Throughput of the contact-SPH solver on the paper's kind of scene: a 3D lattice
//! (15 particles per sphere diameter D, cross-section 4 D x 4 D, periodic) with gold
//! spheres at volume fraction 0.3 in water, everything moving at -2000 m/s onto a rigid
//! wall. Prints particle-steps per second (one RK2 step counts once), the share of time
//! in neighbour search, and bytes per particle (with its parts, and the peak during the
//! timed steps, transient buffers included, from a counting allocator); then the
//! bound the pair work alone sets on particle-steps per second ([`pair_ceiling`]); then
//! a size sweep from 1e4 to 2e6 particles.
//!
//! `cargo bench --bench throughput` runs it all; `-- quick` a reduced version;
//! `-- N` only the 1 M scene (200 k with `quick`) with N steps per row; `-- first` first
//! order only; `-- leapfrog` the one-evaluation integrator in place of SSP-RK2. The last column fingerprints the state after the timed steps, to check
//! that an optimisation leaves the results bit for bit as they were.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use mesoshock::config::GeometryParams;
use mesoshock::physics::kernel::WendlandC2;
use mesoshock::physics::material::Material;
use mesoshock::physics::riemann::lanes::{ContactLanes, LANES, SideLanes, two_shock_lanes};
use mesoshock::physics::riemann::{RiemannSide, Vertex, solve_with_vertices};
use mesoshock::sph::Vector;
use mesoshock::sph::domain::{Axis, Domain, Wall};
use mesoshock::sph::neighbourhood::{Neighbourhood, PairVisitor};
use mesoshock::sph::pair_batch::PairBatch;
use mesoshock::sph::particles::{Materials, State};
use mesoshock::sph::scheme::{ContactConfig, ContactSph, Order};
use mesoshock::sph::solver::{Integrator, Solver};
use mesoshock::sph::timestep::TimeStepRule;
use mesoshock::sph::wide::wide_vectors;
use mesoshock::stages::geometry::{build_scene, place_inclusions};

/// The system allocator, counting the bytes in use and their peak, so the benchmark
/// reports what a step needs at its worst, not only the buffers it keeps.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded unchanged to the system allocator.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = IN_USE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) };
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const D_SPHERE: f64 = 1e-6;
const PER_D: usize = 15;

struct Scene {
    state: State<3>,
    domain: Domain<3>,
    materials: Materials,
}

/// A scene of about `n` particles at `per_d` particles per D (length adjusted to whole
/// lattice layers), built by the geometry stage's own placement and lattice code.
fn scene(n: usize, per_d: usize) -> Scene {
    let spacing = D_SPHERE / per_d as f64;
    let ny = 4 * per_d;
    // Random addition reaches phi = 0.3 only in a box a few spheres long.
    let nx = (n / (ny * ny)).max(3 * per_d);
    let lx = nx as f64 * spacing;
    let ly = ny as f64 * spacing;
    let g = GeometryParams {
        dims: 3,
        diameter: D_SPHERE,
        particles_per_diameter: per_d as u32,
        fluid_length: 0.0,
        suspension_length: lx,
        cross_section: ly,
        phi: 0.3,
        seed: 1,
        fluid: "water".into(),
        metal: "gold".into(),
        initial: None,
        window: None,
    };
    let (water, gold) = (Material::water(), Material::gold());
    let centres = place_inclusions::<3>(&g, g.seed).expect("phi 0.3 is reachable");
    let (mut state, _) = build_scene::<3>(&g, &water, &gold, &centres).expect("valid scene");
    state.particles.boost(Vector::<3>::new(-2000.0, 0.0, 0.0));
    let per = Axis::Periodic {
        lo: 0.0,
        length: ly,
    };
    let domain = Domain {
        axes: [
            Axis::Walls {
                lo: Some(Wall::fixed(0.0)),
                hi: Some(Wall {
                    x0: lx,
                    velocity: -2000.0,
                }),
            },
            per,
            per,
        ],
    };
    Scene {
        state,
        domain,
        materials: Materials(vec![water, gold]),
    }
}

struct Row {
    n: usize,
    rate: f64,
    search_share: f64,
    normalisation_share: f64,
    pairs_share: f64,
    /// Bytes per particle by part: the state, then the solver's scratch.
    parts: Vec<(&'static str, f64)>,
    /// Bytes per particle in use at the peak of the timed steps (the state, the
    /// solver, and every transient buffer of a step).
    peak: f64,
    /// The state after the timed steps ([`fingerprint`]).
    fingerprint: String,
    /// Evaluations of the timed steps that built the neighbour lists afresh, and all.
    builds: (u64, u64),
}

impl Row {
    /// Bytes per particle in all.
    fn bytes(&self) -> f64 {
        self.parts.iter().map(|p| p.1).sum()
    }

    /// The parts, as "name bytes, ...".
    fn parts_line(&self) -> String {
        let parts: Vec<String> = self
            .parts
            .iter()
            .filter(|p| p.1 > 0.0)
            .map(|(name, b)| format!("{name} {b:.0}"))
            .collect();
        parts.join(", ")
    }
}

fn measure(sc: &Scene, order: Order, integrator: Integrator, threads: usize, steps: usize) -> Row {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    pool.install(|| {
        let base = IN_USE.load(Ordering::Relaxed);
        let config = ContactConfig {
            order,
            ..ContactConfig::default()
        };
        let mut solver = Solver::new(
            sc.materials.clone(),
            sc.domain,
            Box::new(ContactSph::new(config)),
            integrator,
            TimeStepRule::default(),
        )
        .expect("solver");
        let mut state = sc.state.clone();
        solver
            .step(&mut state, f64::INFINITY)
            .expect("warm-up step");
        solver.timings = Default::default();
        PEAK.store(IN_USE.load(Ordering::Relaxed), Ordering::Relaxed);
        let clock = Instant::now();
        for _ in 0..steps {
            solver.step(&mut state, f64::INFINITY).expect("stable step");
        }
        let wall = clock.elapsed().as_secs_f64();
        let peak = PEAK.load(Ordering::Relaxed).saturating_sub(base);
        let n = state.particles.len();
        let state_bytes = n * (2 * 24 + 3 * 8 + 1);
        Row {
            n,
            rate: (n * steps) as f64 / wall,
            search_share: solver.timings.neighbour_search / wall,
            normalisation_share: solver.timings.normalisation / wall,
            pairs_share: solver.timings.pair_loop / wall,
            parts: std::iter::once(("state", state_bytes))
                .chain(solver.scratch_parts())
                .map(|(name, b)| (name, b as f64 / n as f64))
                .collect(),
            peak: peak as f64 / n as f64,
            fingerprint: fingerprint(&state),
            builds: (solver.timings.list_builds, solver.timings.evaluations),
        }
    })
}

/// The first hex digits of a hash over the state's bits after the timed steps: equal
/// for 1 and 2 threads, and unchanged by an optimisation that keeps the results bit
/// for bit (compare against the printout of the build before it).
fn fingerprint(state: &State<3>) -> String {
    let p = &state.particles;
    let mut h = blake3::Hasher::new();
    for i in 0..p.len() {
        for c in p.x[i].iter().chain(p.v[i].iter()) {
            h.update(&c.to_le_bytes());
        }
        h.update(&p.rho[i].to_le_bytes());
        h.update(&p.e_tot[i].to_le_bytes());
    }
    h.update(&state.t.to_le_bytes());
    h.finalize().to_hex()[..12].to_string()
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let quick = args.iter().any(|a| a == "quick");
    // `first`: first order only (comparisons between builds).
    let orders: &[Order] = if args.iter().any(|a| a == "first") {
        &[Order::First]
    } else {
        &[Order::First, Order::Second]
    };
    // `leapfrog`: the one-evaluation integrator in place of SSP-RK2.
    let integrator = if args.iter().any(|a| a == "leapfrog") {
        Integrator::Leapfrog
    } else {
        Integrator::SspRk2
    };
    let steps: usize = args
        .iter()
        .find_map(|a| a.parse().ok())
        .unwrap_or(if quick { 2 } else { 5 });
    let big = if quick { 200_000 } else { 1_000_000 };
    println!(
        "# contact SPH, 3D, gold spheres phi = 0.3 in water, {PER_D} particles per D, {}",
        match integrator {
            Integrator::Leapfrog => "leapfrog",
            _ => "SSP-RK2",
        }
    );
    println!(
        "# host threads available: {}",
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    );
    let sc = scene(big, PER_D);
    println!(
        "{:>9} {:>6} {:>7} {:>16} {:>13} {:>14} {:>11} {:>10} {:>10} {:>7}  state after",
        "particles",
        "order",
        "threads",
        "particle-steps/s",
        "search share",
        "normalisation",
        "pair share",
        "bytes/part",
        "peak B/p",
        "builds"
    );
    for &order in orders {
        for threads in [1, 2] {
            let r = measure(&sc, order, integrator, threads, steps);
            println!(
                "{:>9} {:>6} {:>7} {:>16.3e} {:>12.1}% {:>13.1}% {:>10.1}% {:>10.0} {:>10.0} {:>7}  {}",
                r.n,
                format!("{order:?}"),
                threads,
                r.rate,
                100.0 * r.search_share,
                100.0 * r.normalisation_share,
                100.0 * r.pairs_share,
                r.bytes(),
                r.peak,
                format!("{}/{}", r.builds.0, r.builds.1),
                r.fingerprint
            );
            if threads == 1 {
                println!("#   bytes/particle: {}", r.parts_line());
            }
        }
    }
    pair_ceiling(&sc);
    if args.iter().any(|a| a.parse::<usize>().is_ok()) {
        return;
    }
    println!(
        "\n# size sweep, first order, 2 threads: cost per particle-step (core-ns = 2 x wall ns)"
    );
    println!(
        "# the cross-section stays 4 D x 4 D and the box at least 3 D long (random addition \
         stalls in shorter ones), so below 1.6e5 particles the spheres get fewer particles \
         per D; the lattice, and so the work per particle, is the same"
    );
    println!(
        "{:>9} {:>6} {:>16} {:>14} {:>10} {:>10}",
        "particles", "per D", "particle-steps/s", "core-ns/step", "bytes/part", "peak B/p"
    );
    let sizes: &[usize] = if quick {
        &[10_000, 200_000]
    } else {
        &[10_000, 30_000, 100_000, 300_000, 1_000_000, 2_000_000]
    };
    for &n in sizes {
        let per_d = ((n as f64 / 48.0).cbrt().floor() as usize).clamp(4, PER_D);
        let sc = scene(n, per_d);
        let s = steps * (1_000_000 / n).clamp(1, 20);
        let r = measure(&sc, Order::First, integrator, 2, s);
        println!(
            "{:>9} {:>6} {:>16.3e} {:>14.1} {:>10.0} {:>10.0}",
            r.n,
            per_d,
            r.rate,
            1e9 / r.rate * 2.0,
            r.bytes(),
            r.peak
        );
        println!("#   bytes/particle: {}", r.parts_line());
    }
}

/// What the pair work alone would allow: the pairs per particle of the 1 M scene, and
/// one thread's time per pair for (a) the Riemann solve alone, its inputs laid out in
/// one array, scalar and (b) in lanes as the rate pass runs it, (c) the least a
/// first-order pair needs (offset, distance, normal velocities, the solve, dW/dr, both
/// ends' three sums) over the scene's own lists, pair by pair, without normalisation,
/// time-step bookkeeping or search, and (d) the batch traversal that each pass (the
/// moments, the rates) pays before its own work: lists, support test, batches. Two
/// evaluations per step (SSP-RK2) then bound the particle-steps per second from
/// above, whatever the rest of the step costs; (d) counts twice an evaluation, once a
/// pass.
fn pair_ceiling(sc: &Scene) {
    let mut hood = Neighbourhood::<3>::default();
    hood.build(&sc.state.particles, &sc.materials, &sc.domain, 0.0)
        .expect("scene builds");
    let n = hood.n_real;
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    let mut sides: Vec<(RiemannSide, RiemannSide, Vertex, Vertex)> = Vec::new();
    for i in 0..n {
        hood.for_each_forward_neighbour(i, |j, dx, r, _| {
            pairs.push((i as u32, j as u32));
            let (a, b) = (&hood.points[i], &hood.points[j]);
            let nrm = dx / r;
            sides.push((
                a.riemann_side(a.v.dot(&nrm), a.p),
                b.riemann_side(b.v.dot(&nrm), b.p),
                a.vertex,
                b.vertex,
            ));
        });
    }
    let per_particle = pairs.len() as f64 / n as f64;
    let clock = Instant::now();
    let mut sum = 0.0;
    for (l, r, vl, vr) in std::hint::black_box(&sides) {
        let c = solve_with_vertices(l, r, vl, vr);
        sum += c.u_star + c.p_star;
    }
    let solve_ns = clock.elapsed().as_secs_f64() * 1e9 / sides.len() as f64;
    std::hint::black_box(sum);
    let mut acc = vec![(0.0f64, Vector::<3>::zeros(), 0.0f64); hood.points.len()];
    let clock = Instant::now();
    for &(i, j) in std::hint::black_box(&pairs) {
        let (i, j) = (i as usize, j as usize);
        let (a, b) = (&hood.points[i], &hood.points[j]);
        let dx = hood.grid.displacement(&a.x, &b.x);
        let r = dx.norm();
        let nrm = dx / r;
        let (u_a, u_b) = (a.v.dot(&nrm), b.v.dot(&nrm));
        let c = solve_with_vertices(
            &a.riemann_side(u_a, a.p),
            &b.riemann_side(u_b, b.p),
            &a.vertex,
            &b.vertex,
        );
        let w = WendlandC2::<3>::dw_dr(r, 0.5 * (a.d + b.d));
        let (wa, wb) = (w * b.vol, w * a.vol);
        acc[i].0 += 0.5 * (u_a - u_b) * wa;
        acc[i].1 += nrm * (c.p_star * wa);
        acc[i].2 += c.p_star * c.u_star * wa;
        acc[j].0 += 0.5 * (u_a - u_b) * wb;
        acc[j].1 -= nrm * (c.p_star * wb);
        acc[j].2 -= c.p_star * c.u_star * wb;
    }
    let pair_ns = clock.elapsed().as_secs_f64() * 1e9 / pairs.len() as f64;
    std::hint::black_box(&acc);
    let lanes_ns = lanes_solve_ns(&sides);
    let traversal_ns = traversal_ns(&hood) / pairs.len() as f64;
    let bound = |ns: f64| 1e9 / (2.0 * per_particle * ns);
    println!(
        "\n# pair-work ceiling, 1 thread ({per_particle:.1} pairs per particle within support)"
    );
    println!(
        "#   Riemann solve alone: {solve_ns:.1} ns a pair -> at most {:.2e} particle-steps/s a thread",
        bound(solve_ns)
    );
    println!(
        "#   Riemann solve in lanes, as the rate pass runs it: {lanes_ns:.1} ns a pair -> at most {:.2e} a thread",
        bound(lanes_ns)
    );
    println!(
        "#   minimal first-order pair (geometry, solve, kernel, sums): {pair_ns:.1} ns a pair -> at most {:.2e} a thread",
        bound(pair_ns)
    );
    println!(
        "#   batch traversal alone (lists, support test, batching), paid by both passes: \
         {traversal_ns:.1} ns a pair -> at most {:.2e} a thread",
        bound(2.0 * traversal_ns)
    );
}

/// Nanoseconds the lanes two-shock solver ([`two_shock_lanes`]) takes for a pair of
/// `sides`, packed into full batches, compiled for AVX2 where the CPU has it (as the
/// rate pass runs it), its inputs in cache (as the rate pass has them).
fn lanes_solve_ns(sides: &[(RiemannSide, RiemannSide, Vertex, Vertex)]) -> f64 {
    let side_lanes = |chunk: &[(RiemannSide, RiemannSide, Vertex, Vertex)], left: bool| {
        let mut s = SideLanes::default();
        for (k, (l, r, vl, vr)) in chunk.iter().enumerate() {
            let (side, vertex) = if left { (l, vl) } else { (r, vr) };
            s.set(k, side, vertex);
        }
        s
    };
    // The first 32 batches (48 kB, in cache), solved over and over: the whole scene
    // packed would be a stream from memory, and time that instead.
    let packed: Vec<(SideLanes, SideLanes)> = sides
        .chunks_exact(LANES)
        .take(32)
        .map(|c| (side_lanes(c, true), side_lanes(c, false)))
        .collect();
    let rounds = sides.len() / (packed.len() * LANES).max(1);
    let clock = Instant::now();
    let mut sum = 0.0;
    for _ in 0..rounds {
        sum += solve_all_lanes(std::hint::black_box(&packed));
    }
    std::hint::black_box(sum);
    clock.elapsed().as_secs_f64() * 1e9 / (rounds * packed.len() * LANES) as f64
}

/// The sum of u* + P* over every lane of `packed`, AVX2 where the CPU has it.
fn solve_all_lanes(packed: &[(SideLanes, SideLanes)]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if wide_vectors() {
        // SAFETY: `wide_vectors` found AVX2 on this CPU, all the twin needs.
        return unsafe { solve_all_lanes_wide(packed) };
    }
    solve_all_lanes_body(packed)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn solve_all_lanes_wide(packed: &[(SideLanes, SideLanes)]) -> f64 {
    solve_all_lanes_body(packed)
}

#[inline(always)]
fn solve_all_lanes_body(packed: &[(SideLanes, SideLanes)]) -> f64 {
    let mut out = ContactLanes::default();
    let mut sum = 0.0;
    for (l, r) in packed {
        two_shock_lanes(l, r, &mut out);
        for k in 0..LANES {
            sum += out.u_star[k] + out.p_star[k];
        }
    }
    sum
}

/// Nanoseconds of one pass over every pair chunk of `hood` (1 thread) with a visitor
/// that only sums each lane's distance: what every pass pays before its own work.
fn traversal_ns(hood: &Neighbourhood<3>) -> f64 {
    let clock = Instant::now();
    let sum = traverse_all(std::hint::black_box(hood));
    std::hint::black_box(sum);
    clock.elapsed().as_secs_f64() * 1e9
}

/// The distances of every pair, summed, AVX2 where the CPU has it.
fn traverse_all(hood: &Neighbourhood<3>) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if wide_vectors() {
        // SAFETY: `wide_vectors` found AVX2 on this CPU, all the twin needs.
        return unsafe { traverse_all_wide(hood) };
    }
    traverse_all_body(hood)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn traverse_all_wide(hood: &Neighbourhood<3>) -> f64 {
    traverse_all_body(hood)
}

#[inline(always)]
fn traverse_all_body(hood: &Neighbourhood<3>) -> f64 {
    /// Sums the distances of the lanes it is handed.
    struct Distances(f64);
    impl PairVisitor<3> for Distances {
        #[inline(always)]
        fn batch(&mut self, b: &PairBatch<3>) {
            for k in 0..b.len {
                self.0 += b.r[k];
            }
        }

        fn done(&mut self, _: usize) {}
    }
    let mut visitor = Distances(0.0);
    let (n, size) = (hood.n_real, hood.pair_chunk);
    for first in (0..n).step_by(size) {
        hood.for_each_chunk_batch(first, (first + size).min(n), &mut visitor);
    }
    visitor.0
}
