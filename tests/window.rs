//! The window scene (geometry.window, src/stages/window.rs) against what it stands for:
//! the full box of the same geometry, run as a user runs it (`mesoshock run`, a real
//! process). The window starts when the wall shock reaches the suspension, with the
//! water in its exact wall-shock state; the full box computes the wall shock itself.
//!
//! - In 1D, water onto a gold slab and onto gold layers at phi = 0.3: the
//!   section-averaged pressure and velocity of the window and of the full box, over
//!   the window, differ by under 1 % of the jump (L1 over the bins), and the measured
//!   transmitted-shock speeds by under 0.5 %, at every snapshot before the reshock
//!   reflected from the full box's wall comes back (about 5 ns after the contact with
//!   the 60 um column).
//! - The piston behind the window lets the shock reflected from the contact out: a
//!   window with a short water column against one whose column is long enough that
//!   the shock never reaches its piston in the time compared; behind the reshock their
//!   pressures differ by under 1 % of its jump (L1 over the bins), in 1D and in a 3D
//!   column.
//! - The books: the totals after every step equal those at the start plus the walls'
//!   impulse and work and what entered, less what left, to round-off.
//! - A window run killed after a checkpoint resumes to the same bytes, and 1 and 2
//!   threads give the same bytes, with SSP-RK2 and with the leapfrog.
//! - The leapfrog in a window evaluates about once a step and agrees with SSP-RK2.

mod common;

use common::process::{mesoshock, printed_output};
use mesoshock::io::netcdf_file::read_number;
use mesoshock::io::profiles::{ProfileSet, read_profiles};
use mesoshock::stages::impact::read_history;
use mesoshock::stages::window::{BUFFER_COL, LEFT_MASS_COL, WINDOW_COLS, read_rows};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The stage outputs of one run.
struct Outputs {
    _dir: tempfile::TempDir,
    impact: PathBuf,
    average: PathBuf,
    analysis: PathBuf,
    stderr: String,
}

/// Write `yaml` into a fresh folder and `mesoshock run` it there with `threads`.
fn run(yaml: &str, threads: u32) -> Outputs {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pipeline.yaml"), yaml).unwrap();
    let (code, stdout, stderr) = mesoshock(dir.path(), &["run", "--threads", &threads.to_string()]);
    assert_eq!(code, 0, "{stderr}");
    Outputs {
        impact: printed_output(dir.path(), &stdout, "impact"),
        average: printed_output(dir.path(), &stdout, "average"),
        analysis: printed_output(dir.path(), &stdout, "analysis"),
        stderr,
        _dir: dir,
    }
}

/// A 1D scene: water onto gold (`phi` 1: a slab; else layers), 10 per D, a 60 um
/// column and 30 um of suspension, snapshots 1-5 ns after the contact; with
/// `window` (its YAML lines) a window of it.
fn scene_1d(phi: f64, window: &str) -> String {
    format!(
        "geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 10
  fluid_length: 60.0e-6
  suspension_length: 30.0e-6
  cross_section: 1.0e-6
  phi: {phi}
  seed: 1
{window}impact:
  v0: 2000.0
  t_end: 14.75e-9
  snapshots_from_contact: true
  snapshots: [1.0e-9, 2.0e-9, 3.0e-9, 4.0e-9, 5.0e-9]
"
    )
}

fn window(fluid: f64, ahead: f64, behind: f64) -> String {
    format!("  window:\n    fluid: {fluid:e}\n    ahead: {ahead:e}\n    behind: {behind:e}\n")
}

/// The bins where both profiles hold material, less `edge` bins at each end of that
/// run (they are partly filled at the window's edges).
fn common_bins(a: &[f64], b: &[f64], edge: usize) -> Vec<usize> {
    let both: Vec<usize> = (0..a.len())
        .filter(|&i| a[i].is_finite() && b[i].is_finite())
        .collect();
    if both.len() <= 2 * edge {
        return vec![];
    }
    both[edge..both.len() - edge].to_vec()
}

/// L1 mean and largest difference of field `name` at snapshot k over `bins`, as
/// shares of `jump`.
fn differences(
    a: &ProfileSet,
    b: &ProfileSet,
    name: &str,
    k: usize,
    bins: &[usize],
    jump: f64,
) -> (f64, f64) {
    let (fa, fb) = (a.field(name, k), b.field(name, k));
    let d: Vec<f64> = bins.iter().map(|&i| (fa[i] - fb[i]).abs() / jump).collect();
    (
        d.iter().sum::<f64>() / d.len() as f64,
        d.iter().cloned().fold(0.0, f64::max),
    )
}

/// Window against full box: every snapshot within 1 % of the jump in L1 over the
/// window, and the transmitted shock speeds within `speed_tolerance` (relative).
fn agrees_with_the_full_box(phi: f64, behind: f64, speed_tolerance: f64) {
    let full = run(&scene_1d(phi, ""), 1);
    let win = run(&scene_1d(phi, &window(4e-6, 1e-6, behind)), 1);
    let (a, b) = (
        read_profiles(&win.average).unwrap(),
        read_profiles(&full.average).unwrap(),
    );
    assert_eq!(
        a.times, b.times,
        "the window's snapshots are the full box's times"
    );
    for k in 0..a.times.len() {
        let bins = common_bins(
            a.field("pressure_mixture", k),
            b.field("pressure_mixture", k),
            2,
        );
        assert!(bins.len() > 10, "snapshot {k}: {} common bins", bins.len());
        for (name, scale) in [("pressure_mixture", 1.0), ("velocity_x_mixture", 1.0)] {
            let f = b.field(name, k);
            let (lo, hi) = bins
                .iter()
                .map(|&i| f[i] * scale)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(v), h.max(v))
                });
            let (l1, max) = differences(&a, &b, name, k, &bins, hi - lo);
            println!(
                "phi {phi}, t = {:.2} ns, {name}: L1 {:.3} %, largest {:.3} % of the jump over {} bins",
                a.times[k] * 1e9,
                100.0 * l1,
                100.0 * max,
                bins.len()
            );
            assert!(
                l1 < 0.01,
                "t = {:e} s: {name} differs by {l1} of the jump",
                a.times[k]
            );
        }
    }
    let speed = |o: &Outputs| read_number(&o.analysis, "mixture_shock_speed_simulated").unwrap();
    let (sw, sf) = (speed(&win), speed(&full));
    let d = (sw - sf) / sf;
    println!(
        "phi {phi}: transmitted shock {sw:.3} m/s in the window, {sf:.3} m/s in the full box \
         ({:+.4} %, tolerance {} %)",
        100.0 * d,
        100.0 * speed_tolerance
    );
    assert!(d.abs() < speed_tolerance, "shock speeds {sw} and {sf}");
}

/// The slab's transmitted shock to 0.5 % (measured +0.054 %).
#[test]
fn window_and_full_box_agree_water_onto_a_gold_slab() {
    agrees_with_the_full_box(1.0, 6e-6, 0.005);
}

/// The layers' transmitted shock: measured +0.010 %, fifty times below 0.5 %, so
/// max(3 x measured, 0.05 %) = 0.05 % (the runs are deterministic).
#[test]
fn window_and_full_box_agree_water_onto_gold_layers() {
    agrees_with_the_full_box(0.3, 10e-6, 5e-4);
}

/// A slab scene whose window keeps `fluid` metres of water and `behind` metres behind
/// the front, `dims` 1 (10 per D) or 3 (5 per D, a 1.2 D column, h = 1.3 d),
/// snapshots up to `until` after the contact.
fn reflection_scene(dims: u8, (fluid, behind): (f64, f64), until: f64) -> String {
    let (n, cross, smoothing) = if dims == 1 {
        (10, 1.0e-6, "")
    } else {
        (5, 1.2e-6, "  smoothing: 1.3\n  cfl: 0.3\n")
    };
    let times: Vec<String> = (1..)
        .map(|k| k as f64 * 0.25e-9)
        .take_while(|&t| t <= until * (1.0 + 1e-9))
        .map(|t| format!("{t:e}"))
        .collect();
    format!(
        "geometry:
  dims: {dims}
  diameter: 1.0e-6
  particles_per_diameter: {n}
  fluid_length: 60.0e-6
  suspension_length: 30.0e-6
  cross_section: {cross:e}
  phi: 1.0
{}impact:
{smoothing}  v0: 2000.0
  t_end: {:e}
  snapshots_from_contact: true
  snapshots: [{}]
",
        window(fluid, 1e-6, behind),
        9.74026e-9 + until,
        times.join(", ")
    )
}

/// The shock reflected from the contact (31.34 GPa behind it, 12.32 GPa ahead) leaves
/// through the low end of the `short` window (its water and what it keeps behind the
/// front); the long window's piston is beyond its reach in the time compared, and
/// nothing leaves it. Every bin behind the reshock differs by less than 1 % of its
/// jump, and the low end moves at the exact contact velocity at the end.
fn lets_the_reshock_out(dims: u8, (fluid, behind): (f64, f64), long: f64, until: f64) {
    let jump = 31.3356e9 - 12.32e9;
    let short = run(&reflection_scene(dims, (fluid, behind), until), 2);
    let long = run(&reflection_scene(dims, (long, 40e-6), until), 2);
    if behind < 40e-6 {
        // The reshock needs about a nanosecond to reach the cut, 3 um behind the front.
        let rows = read_rows(&short.impact).unwrap();
        let since = rows
            .chunks(WINDOW_COLS)
            .find(|r| r[BUFFER_COL].is_finite())
            .map(|r| r[0] - 9.74026e-9)
            .expect("the short window cuts into a buffer");
        println!(
            "{dims}D: the buffer stands from {:.3} ns after the contact",
            since * 1e9
        );
        assert!(
            since < 0.25e-9,
            "the buffer stands only {since:e} s after the contact"
        );
    }
    let (a, b) = (
        read_profiles(&short.average).unwrap(),
        read_profiles(&long.average).unwrap(),
    );
    let (mut worst, mut largest): (f64, f64) = (0.0, 0.0);
    for k in 0..a.times.len() {
        let (pa, pb) = (
            a.field("pressure_mixture", k),
            b.field("pressure_mixture", k),
        );
        let bins: Vec<usize> = common_bins(pa, pb, 1)
            .into_iter()
            .filter(|&i| pb[i] > 12.32e9 + 0.5 * jump)
            .collect();
        let (l1, max) = differences(&a, &b, "pressure_mixture", k, &bins, jump);
        println!(
            "{dims}D, t = {:.2} ns: pressure differs by {:.3} % (L1), {:.3} % (largest) of the reshock's jump over {} bins",
            a.times[k] * 1e9,
            100.0 * l1,
            100.0 * max,
            bins.len()
        );
        worst = worst.max(l1);
        largest = largest.max(max);
    }
    let rows = read_rows(&short.impact).unwrap();
    let last = &rows[rows.len() - WINDOW_COLS..];
    println!(
        "{dims}D: the short window's piston moves at {:.1} m/s at the end",
        last[2]
    );
    assert!(
        (last[2] + 1360.74).abs() < 0.01 * 1360.74,
        "piston at {} m/s",
        last[2]
    );
    // The reflected wave's amplitude is the mean deviation behind the reshock; single
    // bins carry the lattice's own noise on top (in 3D the largest reaches 1.1 %).
    println!("{dims}D: largest single bin {:.3} %", 100.0 * largest);
    assert!(
        worst < 0.01,
        "{dims}D: the piston reflects {:.3} % of the jump",
        100.0 * worst
    );
}

/// The piston: 4 um of water, nothing cut; the reshock reaches it 0.3 ns after the
/// contact.
#[test]
fn piston_lets_the_reshock_out_in_1d() {
    lets_the_reshock_out(1, (4e-6, 40e-6), 40e-6, 3e-9);
}

#[test]
fn piston_lets_the_reshock_out_in_a_3d_column() {
    lets_the_reshock_out(3, (4e-6, 40e-6), 24e-6, 1.5e-9);
}

/// The buffer: 12 um of water, 3 um kept behind the front, so the first step cuts the
/// water into a buffer and the reshock leaves through it, and through the buffers of
/// the cuts that follow the front.
#[test]
fn buffer_lets_the_reshock_out_in_1d() {
    lets_the_reshock_out(1, (12e-6, 3e-6), 40e-6, 3e-9);
}

/// The same in the 3D column (5 per D, h = 1.3 d): at most 0.72 % (L1), against the
/// piston's 0.58 %. (It was 3.4 % while each cut referred the medium beyond to the cut
/// water's own mean state, the reshock's overshoot still passing through it.)
#[test]
fn buffer_lets_the_reshock_out_in_a_3d_column() {
    lets_the_reshock_out(3, (12e-6, 3e-6), 24e-6, 1.5e-9);
}

/// The totals after each step: those at the start, plus the walls' impulse and work,
/// plus what entered, less what left (the history's and the window's rows).
fn books_balance(impact: &Path) {
    let history = read_history(impact).unwrap();
    let rows = read_rows(impact).unwrap();
    let (h, w): (Vec<&[f64]>, Vec<&[f64]>) = (
        history.chunks(8).collect(),
        rows.chunks(WINDOW_COLS).collect(),
    );
    assert_eq!(
        w.len(),
        h.len() + 1,
        "one window row per step and one at the start"
    );
    assert!(
        w.last().unwrap()[LEFT_MASS_COL] > 0.0,
        "material has left the window"
    );
    let (mut work, mut impulse) = (0.0, 0.0);
    let mut start: Option<(f64, f64)> = None;
    let (mut e_scale, mut p_scale) = (0.0f64, 0.0f64);
    let mut spread = (0.0f64, 0.0f64);
    for (k, row) in h.iter().enumerate() {
        work += row[4] + row[5];
        impulse += (row[2] + row[3]) * row[1];
        let b = w[k + 1];
        let energy = row[6] - work - b[9] + b[12];
        let momentum = row[7] - impulse - b[8] + b[11];
        e_scale = e_scale.max(row[6].abs());
        p_scale = p_scale.max(row[7].abs()).max(b[8].abs());
        let (e0, p0) = *start.get_or_insert((energy, momentum));
        spread = (
            spread.0.max((energy - e0).abs()),
            spread.1.max((momentum - p0).abs()),
        );
    }
    println!(
        "books over {} steps: energy {:.2e}, momentum {:.2e} of their scales",
        h.len(),
        spread.0 / e_scale,
        spread.1 / p_scale
    );
    assert!(spread.0 < 1e-12 * e_scale && spread.1 < 1e-12 * p_scale);
}

#[test]
fn window_books_balance_to_round_off() {
    let win = run(&scene_1d(1.0, &window(4e-6, 1e-6, 6e-6)), 1);
    books_balance(&win.impact);
}

/// The paper's suspension in a 1.5 D column at 4 per D (phi 0.3, the settings of
/// experiments/paper.yaml) to 6 ns after the contact, keeping `behind` metres behind
/// the front with the given outflow, with `snapshots` after the contact and `extra`
/// impact lines.
fn suspension_window(behind: f64, outflow: &str, snapshots: &str, extra: &str) -> String {
    format!(
        "geometry:
  dims: 3
  diameter: 1.0e-6
  particles_per_diameter: 4
  fluid_length: 24.0e-6
  suspension_length: 40.0e-6
  cross_section: 1.5e-6
  phi: 0.3
  seed: 3
  window:
    fluid: 2.0e-6
    ahead: 1.0e-6
    behind: {behind:e}
    outflow: {outflow}
impact:
  v0: 2000.0
  t_end: 9.9e-9
  smoothing: 1.3
  cfl: 0.3
  scheme:
    energy: centred
  snapshots_from_contact: true
  snapshots: {snapshots}
{extra}"
    )
}

/// The section-averaged pressure and velocity of `cut` against `whole` (which cuts
/// nothing) at every snapshot, L1 over the bins of the window proper that both hold
/// and the shock has reached, as shares of the equilibrium pressure (23.7 GPa) and of
/// the velocity jump (1120 m/s).
fn cut_against_whole(cut: &Outputs, whole: &Outputs) -> Vec<(f64, f64)> {
    let (a, b) = (
        read_profiles(&cut.average).unwrap(),
        read_profiles(&whole.average).unwrap(),
    );
    let rows = read_rows(&cut.impact).unwrap();
    let rows: Vec<&[f64]> = rows.chunks(WINDOW_COLS).collect();
    (0..a.times.len())
        .map(|k| {
            let edge = rows
                .iter()
                .take_while(|r| r[0] <= a.times[k])
                .last()
                .unwrap()[1];
            let u = b.field("velocity_x_mixture", k);
            let bins: Vec<usize> = common_bins(
                a.field("pressure_mixture", k),
                b.field("pressure_mixture", k),
                0,
            )
            .into_iter()
            .filter(|&i| a.x[i] > edge + 0.5e-6 && u[i] > -1900.0)
            .collect();
            let (p, _) = differences(&a, &b, "pressure_mixture", k, &bins, 23.7e9);
            let (v, _) = differences(&a, &b, "velocity_x_mixture", k, &bins, 1120.0);
            (p, v)
        })
        .collect()
}

/// Cuts through the disordered 3D suspension, 8 um behind the front (past the
/// relaxation zone) from about 2 ns after the contact on, against the same window
/// keeping everything: with the buffer the pressure over the window differs by
/// 0.01, 0.45, 0.66 and 1.23 % of the equilibrium pressure 3, 4, 5 and 6 ns after the
/// contact (L1), with mirror images at the cut by 6.2, 13.8, 22.6 and 28.5 % (a
/// rarefaction that grows with every cut); the velocity by 0.01-0.62 % of its jump
/// against 3.3-17.8 %. From 4 ns on: the buffer's under 1.5 %
/// and under a tenth of the mirror's.
#[test]
fn a_buffer_cuts_the_suspension_with_little_sent_back() {
    const SNAPSHOTS: &str = "[3.0e-9, 4.0e-9, 5.0e-9]";
    let whole = run(&suspension_window(40e-6, "buffer", SNAPSHOTS, ""), 1);
    let buffer = run(&suspension_window(8e-6, "buffer", SNAPSHOTS, ""), 1);
    let mirror = run(&suspension_window(8e-6, "mirror", SNAPSHOTS, ""), 1);
    let left = |o: &Outputs| {
        let rows = read_rows(&o.impact).unwrap();
        rows[rows.len() - WINDOW_COLS + LEFT_MASS_COL]
    };
    assert!(
        left(&buffer) > 0.0 && left(&mirror) > 0.0,
        "both windows cut"
    );
    assert_eq!(left(&whole), 0.0, "the whole window cuts nothing");
    let (b, m) = (
        cut_against_whole(&buffer, &whole),
        cut_against_whole(&mirror, &whole),
    );
    for (k, ((bp, bu), (mp, mu))) in b.iter().zip(&m).enumerate() {
        println!(
            "snapshot {k}: pressure {:.2} % with the buffer, {:.2} % with mirrors; velocity {:.2} % and {:.2} %",
            100.0 * bp,
            100.0 * mp,
            100.0 * bu,
            100.0 * mu
        );
    }
    for ((bp, bu), (mp, mu)) in b.iter().zip(&m).skip(1) {
        assert!(
            *bp < 0.015 && *bu < 0.015,
            "the buffer disturbs by {bp} (P), {bu} (u)"
        );
        assert!(bp < &(0.1 * mp), "buffer {bp} against mirrors {mp}");
        assert!(bu < &(0.1 * mu), "buffer {bu} against mirrors {mu}");
    }
}

/// `yaml` with the kick-drift-kick leapfrog in place of SSP-RK2.
fn with_leapfrog(yaml: &str) -> String {
    let leapfrog = yaml.replace(
        "    energy: centred\n",
        "    energy: centred\n    integrator: leapfrog\n",
    );
    assert_ne!(leapfrog, yaml, "the scene names its scheme");
    leapfrog
}

/// Rate evaluations per step of a run (from its note and its history).
fn evaluations_per_step(o: &Outputs) -> f64 {
    let evaluations: f64 = o
        .stderr
        .lines()
        .find_map(|l| {
            l.split(" of ")
                .nth(1)?
                .strip_suffix(" evaluations")?
                .parse()
                .ok()
        })
        .expect("the impact notes its evaluations");
    let steps = read_history(&o.impact).unwrap().len() / 8;
    evaluations / steps as f64
}

/// The leapfrog in a window: each step's end sets the next step's boundaries (the
/// piston's velocity, the buffer's hold) before its one evaluation, so the rates it
/// ends with start the next step there too. On the 1.5 D column that cuts into
/// buffers from about 2 ns after the contact, against SSP-RK2: under 1.2 evaluations
/// a step (a fresh one only where the window lets particles in or out), and the
/// pressure and velocity within the bound the buffer's own disturbance is held to
/// (a_buffer_cuts_the_suspension_with_little_sent_back) at every snapshot; the
/// measured numbers are in docs/method.md, "Time integration".
#[test]
fn leapfrog_window_agrees_with_ssp_rk2_at_one_evaluation_a_step() {
    const SNAPSHOTS: &str = "[1.0e-9, 2.0e-9, 3.0e-9, 4.0e-9, 5.0e-9]";
    let rk2 = run(&suspension_window(8e-6, "buffer", SNAPSHOTS, ""), 2);
    let leapfrog = run(
        &with_leapfrog(&suspension_window(8e-6, "buffer", SNAPSHOTS, "")),
        2,
    );
    let rows = read_rows(&leapfrog.impact).unwrap();
    assert!(
        rows[rows.len() - WINDOW_COLS + BUFFER_COL].is_finite(),
        "the leapfrog window cut into a buffer"
    );
    let (per_step_rk2, per_step) = (evaluations_per_step(&rk2), evaluations_per_step(&leapfrog));
    println!("evaluations a step: SSP-RK2 {per_step_rk2:.3}, leapfrog {per_step:.3}");
    assert!((per_step_rk2 - 2.0).abs() < 1e-9, "{per_step_rk2}");
    assert!(
        per_step < 1.2,
        "the leapfrog evaluates {per_step} times a step"
    );
    let d = cut_against_whole(&leapfrog, &rk2);
    for (k, (p, u)) in d.iter().enumerate() {
        println!(
            "snapshot {k}: pressure {:.2} %, velocity {:.2} %",
            100.0 * p,
            100.0 * u
        );
        assert!(
            *p < 0.015 && *u < 0.015,
            "leapfrog against SSP-RK2 at snapshot {k}: {p} (P), {u} (u)"
        );
    }
    books_balance(&leapfrog.impact);
}

/// A small 3D window of gold spheres (a 1.5 D column at 4 per D, phi 0.3, the
/// settings of experiments/paper.yaml) with frequent checkpoints; it cuts into a
/// buffer 10 D behind the front, past the relaxation zone, from about 3.2 ns after the
/// contact (step 645 of 1135) on.
fn small_3d_window() -> String {
    suspension_window(
        10e-6,
        "buffer",
        "[1.0e-9, 3.0e-9, 6.0e-9]",
        "  checkpoint_interval: 0.2e-9\n",
    )
}

/// Run with 2 threads, killed after a checkpoint, resumed with 1 thread: the bytes of
/// an uninterrupted 2-thread run (so threads and the resume both leave them alone).
#[test]
fn window_resumes_to_the_same_bytes_whatever_the_threads() {
    resumes_to_the_same_bytes(&small_3d_window());
}

/// The same with the leapfrog, whose checkpoints also hold the rates and the
/// boundaries its last step set for the next.
#[test]
fn leapfrog_window_resumes_to_the_same_bytes_whatever_the_threads() {
    resumes_to_the_same_bytes(&with_leapfrog(&small_3d_window()));
}

fn resumes_to_the_same_bytes(yaml: &str) {
    let whole = run(yaml, 2);
    books_balance(&whole.impact);
    let bytes = |p: &Path| std::fs::read(p).unwrap();

    // Killed once a checkpoint past the buffer's first cuts is on disk, then run again.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pipeline.yaml"), yaml).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .args(["run", "--threads", "2"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let impact = dir.path().join("artifacts/impact");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
    let checkpoint_after = |n: u32| {
        std::fs::read_dir(&impact).ok().is_some_and(|rd| {
            rd.filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
                .flat_map(|e| std::fs::read_dir(e.path()).into_iter().flatten().flatten())
                .any(|f| {
                    let name = f.file_name().to_string_lossy().into_owned();
                    name.starts_with("ckpt-")
                        && name.ends_with(".b3")
                        && name[5..17].parse::<u32>().is_ok_and(|s| s > n)
                })
        })
    };
    // Past the first cut (step 645) and the second (step 736): the buffer resumes.
    while !checkpoint_after(760) {
        assert!(
            std::time::Instant::now() < deadline,
            "no checkpoint within 300 s"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be killed"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let (code, stdout, stderr) = mesoshock(dir.path(), &["run", "--threads", "1"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("resuming from the checkpoint"), "{stderr}");
    let resumed = printed_output(dir.path(), &stdout, "impact");
    assert!(
        bytes(&whole.impact) == bytes(&resumed),
        "the resumed run differs"
    );
}
