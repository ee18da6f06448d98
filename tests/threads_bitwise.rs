//! Thread-count independence (src/lib.rs invariant: "same inputs give the same bits
//! for any thread count"): every parallel loop works in fixed chunks (of
//! `mesoshock::sph::CHUNK` particles, and the pair loops in pair chunks whose size
//! depends on the particle count alone) and combines per-chunk results in chunk order,
//! so one thread and two threads must give the same state to the last bit.

mod common;

use common::spheres::*;
use common::*;
use mesoshock::sph::neighbourhood::pair_chunk;
use mesoshock::sph::scheme::{Limiter, Order};
use mesoshock::sph::wide::{allow_wide_vectors, wide_vectors};

/// The whole state after 30 steps (x, v, rho, e_tot of every particle) and every
/// step's dt and wall exchange are bit-identical on one and two threads, at first and
/// at second order (which adds the gradient and moment passes). Tolerance: zero, by
/// `to_bits`: a reduction whose order depends on the thread split differs in the last
/// bits within a step and the shock amplifies that.
#[test]
fn three_d_spheres_identical_on_one_and_two_threads() {
    let s = scene();
    let n = s.particles.len();
    let n_gold = s.particles.material.iter().filter(|&&m| m == 1).count();
    let chunks = n.div_ceil(pair_chunk(n));
    println!("{n} particles ({n_gold} gold), {chunks} pair chunks");
    assert!(chunks > 2, "the scene must span more than two pair chunks");
    assert!(n_gold > 100, "too little gold: {n_gold}");
    for order in [Order::First, Order::Second] {
        let (a, ra) = run_on(1, &format!("{order:?}"), contact(order, Limiter::Minmod));
        let (b, rb) = run_on(2, &format!("{order:?}"), contact(order, Limiter::Minmod));
        // The run must have done something: the wall shock has compressed water
        // (1480.8 kg/m3 behind it) and reached the first sphere.
        let rho_max = (0..n)
            .filter(|&i| a.particles.material[i] == 0)
            .map(|i| a.particles.rho[i])
            .fold(0.0f64, f64::max);
        let gold_moved = (0..n)
            .filter(|&i| a.particles.material[i] == 1)
            .map(|i| (a.particles.v[i][0] - V0).abs())
            .fold(0.0f64, f64::max);
        println!(
            "{order:?} order: t = {:.4e} s, max water rho {rho_max:.1}, max gold |dv| {gold_moved:.1} m/s",
            a.t
        );
        assert!(rho_max > 1300.0, "no shock: max rho {rho_max}");
        assert!(gold_moved > 1.0, "the shock never reached the gold");
        assert_same_reports(&ra, &rb, &format!("{order:?}"));
        assert_same_bits(&a, &b, &format!("{order:?}"));
    }
}

/// A checkpoint is the state alone: a new solver started from the state after 15
/// steps repeats the uninterrupted run's next 15 steps to the last bit (the solver's
/// scratch, neighbour lists included, carries nothing from one step to the next).
#[test]
fn resumed_solver_repeats_uninterrupted_run_bit_for_bit() {
    for order in [Order::First, Order::Second] {
        let mut uninterrupted = scene_solver(contact(order, Limiter::Minmod));
        let mut state = scene();
        for _ in 0..15 {
            uninterrupted.step(&mut state, f64::INFINITY).unwrap();
        }
        let checkpoint = state.clone();
        for _ in 0..15 {
            uninterrupted.step(&mut state, f64::INFINITY).unwrap();
        }
        let mut resumed = scene_solver(contact(order, Limiter::Minmod));
        let mut again = checkpoint;
        for _ in 0..15 {
            resumed.step(&mut again, f64::INFINITY).unwrap();
        }
        assert_eq!(state.t.to_bits(), again.t.to_bits(), "{order:?} t");
        assert_same_bits(&state, &again, &format!("{order:?}"));
    }
}

/// The leapfrog carries its end-of-step rates into the next step, so its checkpoint is
/// the state and those rates: 30 steps are bit-identical on one and two threads, take
/// one evaluation a step (31 for 30), and a new solver started after 15 steps from the
/// state and the rates read back from their checkpoint columns repeats the next 15 to
/// the last bit; started from the state alone (a fresh first evaluation) it does not.
#[test]
fn leapfrog_identical_on_threads_and_resumed_from_its_carried_rates() {
    use mesoshock::sph::solver::{Carried, Integrator};
    let leapfrog = || {
        let mut s = scene_solver(contact(Order::First, Limiter::Minmod));
        s.integrator = Integrator::Leapfrog;
        s
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut solver = leapfrog();
            let mut state = scene();
            let reports: Vec<_> = (0..30)
                .map(|_| solver.step(&mut state, f64::INFINITY).unwrap())
                .collect();
            assert_eq!(solver.timings.evaluations, 31, "evaluations for 30 steps");
            (state, reports)
        })
    };
    let (a, ra) = run(1);
    let (b, rb) = run(2);
    assert_same_reports(&ra, &rb, "leapfrog");
    assert_same_bits(&a, &b, "leapfrog");

    let mut uninterrupted = leapfrog();
    let mut state = scene();
    for _ in 0..15 {
        uninterrupted.step(&mut state, f64::INFINITY).unwrap();
    }
    let checkpoint = state.clone();
    let (rates, summary) = uninterrupted.carried().unwrap().to_columns();
    for _ in 0..15 {
        uninterrupted.step(&mut state, f64::INFINITY).unwrap();
    }
    let n = checkpoint.particles.len();
    let mut resumed = leapfrog();
    resumed.carry(Carried::from_columns(n, &rates, &summary).unwrap());
    let mut again = checkpoint.clone();
    for _ in 0..15 {
        resumed.step(&mut again, f64::INFINITY).unwrap();
    }
    assert_eq!(state.t.to_bits(), again.t.to_bits(), "leapfrog t");
    assert_same_bits(&state, &again, "leapfrog resumed");

    let mut fresh = leapfrog();
    let mut other = checkpoint;
    for _ in 0..15 {
        fresh.step(&mut other, f64::INFINITY).unwrap();
    }
    let same = (0..n).all(|i| other.particles.v[i] == state.particles.v[i]);
    assert!(
        !same,
        "a fresh evaluation at the checkpoint should change the bits"
    );
    assert!(Carried::<3>::from_columns(n + 1, &rates, &summary).is_none());
}

/// The pair loops' AVX2 twins (src/sph/wide.rs) give the portable loops' bits: 30
/// steps with the wide path forbidden, then allowed, identical state and reports at
/// first and second order. (Other tests of this binary may run meanwhile on either
/// path: they get the same bits either way, which is what this test checks.) On a
/// CPU without AVX2 both runs take the portable path, and the test says so.
#[test]
fn wide_vector_pair_loops_give_the_portable_bits() {
    if !wide_vectors() {
        println!("this CPU has no AVX2: both runs take the portable loops");
    }
    for order in [Order::First, Order::Second] {
        allow_wide_vectors(false);
        let (a, ra) = run_on(2, "portable", contact(order, Limiter::Minmod));
        allow_wide_vectors(true);
        let (b, rb) = run_on(2, "wide", contact(order, Limiter::Minmod));
        assert_same_reports(&ra, &rb, &format!("{order:?}"));
        assert_same_bits(&a, &b, &format!("{order:?}"));
    }
}
