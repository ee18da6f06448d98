//! The cache as a hostile user and a failing machine meet it, through the real binary:
//! a lock left without its text does not hang the next run, gc removes only what is
//! its own (never a run's unfinished folder, never outside the cache), requests that
//! cannot fit are refused before they start, a damaged working snapshot is recomputed,
//! a closed pipe ends the output and not the work, read-only commands write nothing,
//! and two experiments of one file name keep their summaries apart. Every child runs
//! under a deadline, so a hang fails its test instead of stalling the suite.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn water_wall() -> PathBuf {
    repo().join("experiments/validation/water-wall.yaml")
}

/// A copy of the water-wall case at `per_d` particles per D (20: about a second; 60:
/// about ten, long enough to act on a run in progress).
fn water_wall_at(dir: &Path, per_d: u32) -> PathBuf {
    let text = std::fs::read_to_string(water_wall()).unwrap();
    let from = "particles_per_diameter: 20";
    assert!(text.contains(from));
    let path = dir.join(format!("water-wall-{per_d}.yaml"));
    let text = text.replace(from, &format!("particles_per_diameter: {per_d}"));
    std::fs::write(&path, text).unwrap();
    path
}

fn mesoshock(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_mesoshock"));
    c.args(args);
    c
}

/// Wait for `child` at most `limit`; a child still running then is killed and fails the
/// test as a hang.
fn within(mut child: Child, limit: Duration, what: &str) -> Output {
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!(
                "{what}: still running after {limit:?}, killed: it hangs\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// `mesoshock ARGS --artifacts CACHE FILE`.
fn on(args: &[&str], cache: impl AsRef<Path>, file: impl AsRef<Path>) -> Command {
    let mut c = mesoshock(args);
    c.arg("--artifacts").arg(cache.as_ref()).arg(file.as_ref());
    c
}

fn run_within(cmd: &mut Command, limit: Duration, what: &str) -> Output {
    let child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    within(child, limit, what)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The published output files of a cache, by stage, in stage order.
fn published(cache: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = vec![];
    for stage in ["geometry", "relax", "impact", "average", "analysis"] {
        let dir = cache.join(stage);
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            if name.len() == 64 && p.is_dir() {
                v.push((
                    stage.to_string(),
                    std::fs::read(p.join("output.nc")).unwrap(),
                ));
            }
        }
    }
    v
}

fn key_of(cache: &Path, stage: &str) -> String {
    let out = run_within(
        &mut on(&["status", "--json"], cache, water_wall()),
        Duration::from_secs(20),
        "status",
    );
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    rows.as_array()
        .unwrap()
        .iter()
        .find(|r| r["stage"] == stage)
        .unwrap()["key"]
        .as_str()
        .unwrap()
        .to_string()
}

/// A lock file created but never written (a kill between its creation and its text,
/// or a full disk then), an empty or garbage one, one naming a live process that is not
/// ours: the next run takes it over and finishes.
#[test]
fn a_lock_without_an_owner_does_not_hang_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let out = run_within(
        &mut on(&["run"], &cache, water_wall()),
        Duration::from_secs(60),
        "first run",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let key = key_of(&cache, "geometry");
    let lock = cache.join("geometry").join(format!("{key}.lock"));
    for content in ["", "garbage\n", "1 localhost\n"] {
        std::fs::create_dir_all(lock.parent().unwrap()).unwrap();
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
        let content = content.replace("localhost", host.trim());
        std::fs::write(&lock, &content).unwrap();
        let out = run_within(
            on(&["run"], &cache, water_wall()).args(["--force", "geometry"]),
            Duration::from_secs(60),
            &format!("run after a lock holding {content:?}"),
        );
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert!(
            text(&out.stderr).contains("taking over the lock"),
            "{}",
            text(&out.stderr)
        );
        assert!(!lock.exists());
    }
}

#[test]
fn gc_refuses_a_folder_that_is_not_a_cache_and_deletes_nothing_there() {
    let dir = tempfile::tempdir().unwrap();
    let key = "a".repeat(64);
    let blob = dir.path().join("blobs").join(&key);
    std::fs::create_dir_all(&blob).unwrap();
    let out = run_within(
        &mut on(&["gc"], dir.path(), water_wall()),
        Duration::from_secs(20),
        "gc",
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stdout));
    assert!(
        text(&out.stderr).contains("not a mesoshock cache"),
        "{}",
        text(&out.stderr)
    );
    assert!(blob.exists());
}

/// gc naming another pipeline while a run computes: the run's unfinished folder stays
/// (its lock is live), the run finishes, and its results equal an undisturbed run's.
#[test]
fn gc_during_a_run_leaves_the_run_alone() {
    let dir = tempfile::tempdir().unwrap();
    let slow = water_wall_at(dir.path(), 60);
    let cache = dir.path().join("cache");
    let running = on(&["run", "--threads", "1"], &cache, &slow)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let impact = cache.join("impact");
    let start = Instant::now();
    let partial = loop {
        let found = std::fs::read_dir(&impact).ok().and_then(|rd| {
            rd.flatten()
                .map(|e| e.path())
                .find(|p| p.to_string_lossy().ends_with(".partial"))
        });
        if let Some(p) = found {
            break p;
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "no impact started"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = run_within(
        &mut on(&["gc"], &cache, water_wall()),
        Duration::from_secs(30),
        "gc",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("locked by a run in progress"),
        "{}",
        text(&out.stdout)
    );
    let done = within(running, Duration::from_secs(120), "the run gc ran beside");
    assert!(done.status.success(), "{}", text(&done.stderr));
    assert!(!partial.exists(), "published");
    let reference = dir.path().join("reference");
    let out = run_within(
        &mut on(&["run", "--threads", "1"], &reference, &slow),
        Duration::from_secs(120),
        "reference run",
    );
    assert!(out.status.success());
    assert_eq!(published(&cache), published(&reference));
}

/// Each request that cannot fit, or describes no scene, is refused before it starts
/// with exit 2 and a message naming the estimate; none panics or starts allocating.
#[test]
fn impossible_requests_are_refused_before_they_start() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(repo().join("pipeline.yaml")).unwrap();
    let cases = [
        ("fluid_length: 4.0e-6", "fluid_length: 1.0e308", "memory"),
        (
            "particles_per_diameter: 6",
            "particles_per_diameter: 1000000000",
            "memory",
        ),
        ("cross_section: 2.0e-6", "cross_section: 3.0e-4", "memory"),
        ("bin_width: 0.25", "bin_width: 1.0e-12", "memory"),
        (
            "diameter: 1.0e-6",
            "diameter: 1.0e300",
            "no scene to simulate",
        ),
    ];
    let wall = std::fs::read_to_string(water_wall()).unwrap();
    for (k, (from, to, expect)) in cases.iter().enumerate() {
        // Without inclusions (the water-wall case), a huge diameter is only a spacing.
        let base = if to.starts_with("diameter") {
            &wall
        } else {
            &base
        };
        assert!(base.contains(from), "the base has no {from}");
        let path = dir.path().join(format!("case{k}.yaml"));
        std::fs::write(&path, base.replace(from, to)).unwrap();
        for dry in [false, true] {
            let mut cmd = mesoshock(&["run", "--artifacts"]);
            cmd.arg(dir.path().join("cache")).arg(&path);
            if dry {
                cmd.arg("--dry-run");
            }
            let out = run_within(&mut cmd, Duration::from_secs(30), to);
            let err = text(&out.stderr);
            if dry && *expect == "memory" {
                // The dry run reports the cost and warns, running nothing.
                assert!(out.status.success(), "{to}: {err}");
                assert!(err.contains(expect), "{to}: {err}");
                continue;
            }
            assert_eq!(out.status.code(), Some(2), "{to}: {err}");
            assert!(err.contains(expect), "{to}: {err}");
            assert!(!err.contains("panicked"), "{to}: {err}");
        }
    }
    assert!(!dir.path().join("cache").join("impact").exists());
    for threads in ["0", "100000"] {
        let out = run_within(
            mesoshock(&["run", "--threads", threads, "--artifacts"])
                .arg(dir.path().join("cache"))
                .arg(water_wall()),
            Duration::from_secs(20),
            threads,
        );
        assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
        assert!(
            text(&out.stderr).contains("--threads"),
            "{}",
            text(&out.stderr)
        );
    }
    // A user who knows better sets the limit: here a small one refuses a small run.
    let out = run_within(
        mesoshock(&["run", "--max-memory", "0.000001", "--artifacts"])
            .arg(dir.path().join("cache"))
            .arg(water_wall()),
        Duration::from_secs(20),
        "max-memory",
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("--ignore-limits"),
        "{}",
        text(&out.stderr)
    );
}

/// A kill in the middle of the impact leaves finished snapshots in its unfinished
/// folder; one of them changed in place or cut short is set aside and computed again,
/// and the result is the bytes of an undisturbed run. Rerunning with --force works too.
#[test]
fn a_damaged_working_snapshot_is_recomputed_never_published() {
    let dir = tempfile::tempdir().unwrap();
    let slow = water_wall_at(dir.path(), 60);
    let reference = dir.path().join("reference");
    let out = run_within(
        &mut on(&["run", "--threads", "1"], &reference, &slow),
        Duration::from_secs(120),
        "reference",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    for damage in ["changed", "cut"] {
        let cache = dir.path().join(format!("cache-{damage}"));
        let mut child = on(&["run", "--threads", "1"], &cache, &slow)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Kill it once its second snapshot is whole.
        let start = Instant::now();
        let snap = loop {
            let found = std::fs::read_dir(cache.join("impact")).ok().and_then(|rd| {
                rd.flatten()
                    .map(|e| e.path().join("snap-0001.b3"))
                    .find(|p| p.exists())
            });
            if let Some(p) = found {
                break p.with_extension("nc");
            }
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "no snapshot written"
            );
            std::thread::sleep(Duration::from_millis(10));
        };
        child.kill().unwrap();
        child.wait().unwrap();
        let mut bytes = std::fs::read(&snap).unwrap();
        if damage == "changed" {
            let k = bytes.len() - 100;
            bytes[k] ^= 0x40;
        } else {
            bytes.truncate(bytes.len() / 2);
        }
        std::fs::write(&snap, bytes).unwrap();
        let out = run_within(
            &mut on(&["run", "--threads", "1"], &cache, &slow),
            Duration::from_secs(120),
            "rerun",
        );
        let err = text(&out.stderr);
        assert!(out.status.success(), "{damage}: {err}");
        assert!(err.contains("snapshot 1 is damaged"), "{damage}: {err}");
        assert_eq!(published(&cache), published(&reference), "{damage}");
    }
}

/// Output into a closed pipe (`| head`): no panic, exit 0, and a study still runs every
/// run and writes its summary.
#[test]
fn a_closed_pipe_ends_the_output_not_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let experiment = dir.path().join("walls.yaml");
    std::fs::write(
        &experiment,
        format!(
            "base: {}\nsweep:\n  impact.v0: [1500.0, 2000.0, 2500.0]\n",
            water_wall().display()
        ),
    )
    .unwrap();
    for args in [
        vec!["study".to_string(), experiment.display().to_string()],
        vec!["run".to_string(), water_wall().display().to_string()],
        vec!["status".to_string(), water_wall().display().to_string()],
    ] {
        let mut child = mesoshock(&[])
            .args(&args)
            .arg("--artifacts")
            .arg(&cache)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The reader goes away before the first line, as `head -0` would.
        drop(child.stdout.take());
        let out = within(child, Duration::from_secs(120), &args[0]);
        let err = text(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let summary = cache.join("studies/walls/summary.csv");
    let rows = std::fs::read_to_string(&summary).unwrap();
    assert_eq!(rows.lines().count(), 4, "{rows}");
}

fn listing(dir: &Path) -> Vec<(PathBuf, u64, std::time::SystemTime)> {
    let mut v = vec![];
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        let m = std::fs::symlink_metadata(&p).unwrap();
        v.push((p.clone(), m.len(), m.modified().unwrap()));
        if m.is_dir() {
            v.extend(listing(&p));
        }
    }
    v.sort();
    v
}

/// status, show and gc --dry-run only read, so they work on a read-only cache (checked
/// as: they create and change nothing, and work on a cache folder that does not exist);
/// figures writes where --out says.
#[test]
fn read_only_commands_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let wall = water_wall();
    let out = run_within(
        &mut on(&["run"], &cache, &wall),
        Duration::from_secs(60),
        "run",
    );
    assert!(out.status.success());
    let before = listing(&cache);
    let reads: [Vec<&str>; 4] = [
        vec!["status"],
        vec!["status", "--json"],
        vec!["gc", "--dry-run"],
        vec!["show", "analysis"],
    ];
    for args in &reads {
        let out = run_within(
            mesoshock(args).arg(&wall).arg("--artifacts").arg(&cache),
            Duration::from_secs(20),
            args[0],
        );
        assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    }
    assert_eq!(
        listing(&cache),
        before,
        "a read-only command wrote into the cache"
    );
    let elsewhere = dir.path().join("figures-here");
    let out = run_within(
        on(&["figures"], &cache, &wall).arg("--out").arg(&elsewhere),
        Duration::from_secs(60),
        "figures --out",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(
        listing(&cache),
        before,
        "figures --out wrote into the cache"
    );
    assert!(elsewhere.join("figures").is_dir());
    let missing = dir.path().join("no-cache-yet");
    let out = run_within(
        &mut on(&["status"], &missing, &wall),
        Duration::from_secs(20),
        "status of a missing cache",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("missing"));
    assert!(!missing.exists());
}

/// Two experiments with one file name in different folders write two summaries.
#[test]
fn experiments_of_one_file_name_keep_their_summaries_apart() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let mut summaries = vec![];
    for (folder, v0) in [("a", "1500.0"), ("b", "2500.0")] {
        std::fs::create_dir_all(dir.path().join(folder)).unwrap();
        let experiment = dir.path().join(folder).join("walls.yaml");
        std::fs::write(
            &experiment,
            format!(
                "base: {}\nsweep:\n  impact.v0: [{v0}]\n",
                water_wall().display()
            ),
        )
        .unwrap();
        let out = run_within(
            &mut on(&["study"], &cache, &experiment),
            Duration::from_secs(60),
            "study",
        );
        assert!(out.status.success(), "{}", text(&out.stderr));
        let line = text(&out.stdout)
            .lines()
            .find_map(|l| l.strip_prefix("summary: ").map(str::to_string))
            .unwrap();
        summaries.push(PathBuf::from(line));
    }
    assert_ne!(summaries[0], summaries[1]);
    for (s, v0) in summaries.iter().zip(["1500", "2500"]) {
        assert!(
            std::fs::read_to_string(s).unwrap().contains(v0),
            "{}",
            s.display()
        );
    }
}
