//! The command line as a user meets it: a real `mesoshock` process on a small version
//! of the default pipeline in a fresh folder.

use std::path::Path;
mod common;

use common::process::mesoshock;
use std::process::Command;

fn listing(dir: &Path) -> Vec<String> {
    let mut v = vec![];
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd {
            let p = e.unwrap().path();
            v.push(p.display().to_string());
            if p.is_dir() {
                v.extend(listing(&p));
            }
        }
    }
    v.sort();
    v
}

#[test]
fn run_then_rerun_computes_nothing_and_status_reports_cached() {
    let dir = tempfile::tempdir().unwrap();
    small_pipeline(dir.path());
    let (code, _, err) = mesoshock(dir.path(), &["run"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("geometry: computing"), "{err}");
    // Every row of the analysis' table is a number, or says in words why it is not.
    let table: Vec<&str> = err
        .lines()
        .skip_while(|l| !l.contains("quantity"))
        .skip(1)
        .take_while(|l| !l.trim_start().starts_with("t = "))
        .collect();
    assert!(table.len() > 5, "{err}");
    for row in &table {
        assert!(!row.contains("NaN"), "{row}");
        if let Some((_, why)) = row.split_once("not measured") {
            assert!(why.split_whitespace().count() > 3, "no reason: {row}");
        }
    }
    let (code, out, err) = mesoshock(dir.path(), &["run", "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("nothing to compute"), "{out}");
    let (code, out, _) = mesoshock(dir.path(), &["status", "--json"]);
    assert_eq!(code, 0);
    let rows: serde_json::Value = serde_json::from_str(&out).unwrap();
    let stages: Vec<_> = rows
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["stage"].clone())
        .collect();
    assert_eq!(
        stages,
        ["geometry", "relax", "impact", "average", "analysis"]
    );
    assert!(
        rows.as_array()
            .unwrap()
            .iter()
            .all(|r| r["state"] == "cached"),
        "{rows}"
    );
    // A stale stage says which parameter changed.
    let text = std::fs::read_to_string(dir.path().join("pipeline.yaml")).unwrap();
    std::fs::write(
        dir.path().join("faster.yaml"),
        text.replace("v0: 2000.0", "v0: 2500.0"),
    )
    .unwrap();
    let (code, out, _) = mesoshock(dir.path(), &["status", "faster.yaml", "--json"]);
    assert_eq!(code, 0);
    let rows: serde_json::Value = serde_json::from_str(&out).unwrap();
    let states = |rows: &serde_json::Value| -> Vec<String> {
        (0..5)
            .map(|k| rows[k]["state"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(
        states(&rows),
        ["cached", "cached", "stale", "stale", "stale"]
    );
    assert_eq!(rows[2]["changed"][0], "v0: 2000.0 -> 2500.0", "{rows}");
    assert_eq!(rows[3]["changed"], serde_json::json!([]), "{rows}");
    // The text says the same, and run --dry-run says it too.
    let (_, text_rows, _) = mesoshock(dir.path(), &["status", "faster.yaml"]);
    let (code, dry, err) = mesoshock(dir.path(), &["run", "faster.yaml", "--dry-run"]);
    assert_eq!(code, 0, "{err}");
    for out in [&text_rows, &dry] {
        assert!(out.lines().next().unwrap().contains("cached"), "{out}");
        assert!(
            out.lines().nth(2).unwrap().contains("stale") && out.contains("v0: 2000.0 -> 2500.0"),
            "{out}"
        );
        assert!(
            out.lines().nth(4).unwrap().contains("an input changed"),
            "{out}"
        );
    }
    // A new analysis threshold: only analysis is missing, and only analysis runs.
    let threshold = text.replace("[0.1, 0.05, 0.02]", "[0.1, 0.05, 0.03]");
    assert_ne!(threshold, text);
    std::fs::write(dir.path().join("threshold.yaml"), threshold).unwrap();
    let (_, out, _) = mesoshock(dir.path(), &["status", "threshold.yaml", "--json"]);
    let rows: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        states(&rows),
        ["cached", "cached", "cached", "cached", "stale"]
    );
    let (code, _, err) = mesoshock(dir.path(), &["run", "threshold.yaml"]);
    assert_eq!(code, 0, "{err}");
    let computed: Vec<&str> = err.lines().filter(|l| l.contains(": computing")).collect();
    assert_eq!(computed.len(), 1, "{err}");
    assert!(computed[0].starts_with("analysis: computing"), "{err}");
    let count = |stage: &str| {
        std::fs::read_dir(dir.path().join("artifacts").join(stage))
            .unwrap()
            .count()
    };
    assert_eq!(
        (count("impact"), count("average"), count("analysis")),
        (1, 1, 2)
    );
    // show: the manifest and the scalar results of the file.
    let (code, out, err) = mesoshock(dir.path(), &["show", "geometry", "--json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let phi = doc["results"]["phi_realised"].as_f64().unwrap();
    assert!((phi - 0.3).abs() < 0.02, "realised phi {phi}");
    assert_eq!(doc["manifest"]["stage"], "geometry");
    // Parameters are objects, times ISO 8601 beside the epoch, and the manifest says
    // how to compute it again: the command line and the commit built from.
    assert_eq!(doc["attributes"]["parameters"]["seed"], 1, "{doc}");
    assert_eq!(doc["manifest"]["params"]["fluid"], "water", "{doc}");
    let finished = doc["manifest"]["finished_utc"].as_str().unwrap();
    assert!(
        finished.starts_with("20") && finished.ends_with('Z'),
        "{finished}"
    );
    assert!(doc["manifest"]["finished"].is_f64(), "{doc}");
    assert_eq!(doc["manifest"]["command"][1], "run", "{doc}");
    let commit = doc["manifest"]["git_commit"].as_str().unwrap();
    assert!(commit.len() >= 40 || commit == "unknown", "{commit}");
    // A stage the cache lacks is missing (exit 1), not bad input.
    let (code, _, err) = mesoshock(dir.path(), &["show", "analysis", "faster.yaml"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("not computed yet"), "{err}");
    // show by key finds the analysis, not the figures drawn under the same key.
    let figures = dir.path().join("artifacts/figures");
    let key = std::fs::read_dir(dir.path().join("artifacts/analysis"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .find(|k| figures.join(k).is_dir())
        .expect("a run draws its figures under its analysis key");
    let (code, out, err) = mesoshock(dir.path(), &["show", &key, "--json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(doc["manifest"]["stage"], "analysis");
    // A key's first digits name it, as git's short hashes do; digits no key starts
    // with are bad input.
    let (code, short, err) = mesoshock(dir.path(), &["show", &key[..8], "--json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(short, out);
    let none = if key.starts_with('0') { "ffff" } else { "0000" };
    let none = format!("{none}{}", &key[4..12]);
    let (code, _, err) = mesoshock(dir.path(), &["show", &none]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("has a key starting with"), "{err}");
    // gc: a second pipeline's geometry goes unless that pipeline is named.
    std::fs::write(
        dir.path().join("other.yaml"),
        text.replace("seed: 1", "seed: 2"),
    )
    .unwrap();
    assert_eq!(
        mesoshock(dir.path(), &["run", "other.yaml", "--until", "geometry"]).0,
        0
    );
    let geometries = || {
        std::fs::read_dir(dir.path().join("artifacts/geometry"))
            .unwrap()
            .count()
    };
    assert_eq!(geometries(), 2);
    // Each geometry exported to VTK: the exports go with their artifact.
    for p in ["pipeline.yaml", "other.yaml"] {
        let (code, _, err) = mesoshock(dir.path(), &["vtk", p, "--stage", "geometry"]);
        assert_eq!(code, 0, "{err}");
    }
    let exports = || {
        std::fs::read_dir(dir.path().join("artifacts/vtk/geometry"))
            .unwrap()
            .count()
    };
    assert_eq!(exports(), 2);
    assert_eq!(
        mesoshock(
            dir.path(),
            &["gc", "pipeline.yaml", "other.yaml", "threshold.yaml"]
        )
        .0,
        0
    );
    assert_eq!((geometries(), exports()), (2, 2));
    assert_eq!(mesoshock(dir.path(), &["gc"]).0, 0);
    assert_eq!((geometries(), exports()), (1, 1));
    let (code, out, _) = mesoshock(dir.path(), &["run"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("nothing to compute"),
        "gc removed a used artifact: {out}"
    );
}

#[test]
fn bad_input_exits_2_and_leaves_the_cache_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    small_pipeline(dir.path());
    assert_eq!(mesoshock(dir.path(), &["run"]).0, 0);
    let before = listing(&dir.path().join("artifacts"));
    let bad = root.join("tests/bad_inputs/05-cfl-above-one.yaml");
    let (code, _, err) = mesoshock(dir.path(), &["run", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("05-cfl-above-one.yaml:22: impact.cfl"),
        "{err}"
    );
    let (code, _, err) = mesoshock(dir.path(), &["run", "missing.yaml"]);
    assert_eq!(code, 2);
    assert!(err.contains("missing.yaml: cannot read"), "{err}");
    let (code, _, err) = mesoshock(dir.path(), &["run", "--until", "nope"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("no such stage (the stages: geometry,"),
        "{err}"
    );
    // A bad stage name is refused before a cache folder is made.
    for flag in ["--until", "--force"] {
        let (code, _, err) = mesoshock(
            dir.path(),
            &["run", flag, "nope", "--artifacts", "fresh-cache"],
        );
        assert_eq!(code, 2, "{err}");
        assert!(!dir.path().join("fresh-cache").exists(), "{flag}");
    }
    // An unusable cache folder (a file where the folder should be; root can write
    // anywhere, so permissions would not make it fail here).
    std::fs::write(dir.path().join("not-a-folder"), b"").unwrap();
    let (code, _, err) = mesoshock(dir.path(), &["run", "--artifacts", "not-a-folder"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("not-a-folder: cannot use as the cache"),
        "{err}"
    );
    assert_eq!(listing(&dir.path().join("artifacts")), before);
}

/// A small pipeline for the kill test: 4320 particles, checkpoints every 0.05 ns.
fn small_pipeline(dir: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(root.join("pipeline.yaml")).unwrap();
    for (from, to) in [
        ("fluid_length: 4.0e-6", "fluid_length: 2.0e-6"),
        ("suspension_length: 8.0e-6", "suspension_length: 3.0e-6"),
        (
            "t_end: 1.6e-9",
            "t_end: 0.8e-9\n  checkpoint_interval: 0.05e-9",
        ),
        (
            "snapshots: [0.2e-9, 0.4e-9, 0.6e-9, 0.8e-9, 1.0e-9, 1.2e-9, 1.4e-9, 1.6e-9]",
            "snapshots: [0.4e-9]",
        ),
    ] {
        assert!(text.contains(from), "pipeline.yaml no longer has '{from}'");
        text = text.replace(from, to);
    }
    std::fs::write(dir.join("pipeline.yaml"), text).unwrap();
}

fn impact_output(dir: &Path) -> Vec<u8> {
    let impact = dir.join("artifacts/impact");
    let key = std::fs::read_dir(&impact)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.is_dir() && !p.file_name().unwrap().to_string_lossy().contains('.'))
        .expect("a published impact artifact");
    std::fs::read(key.join("output.nc")).unwrap()
}

/// SIGKILL in the middle of impact, then run again: the stale lock is taken over, the
/// stage resumes from its newest checkpoint, and the artifact is byte-equal to an
/// uninterrupted run's.
#[test]
fn killed_run_resumes_from_checkpoint_to_the_same_bytes() {
    killed_run_resumes(small_pipeline);
}

/// A run killed on another host (here: this one under another host name, through a
/// UTS namespace), where neither its process id nor its flock mean anything to this
/// host: the next run waits until the lock has gone a whole lease unrenewed, takes it
/// over, and resumes the stage from the dead run's checkpoint to the same bytes.
#[test]
fn a_run_killed_on_another_host_is_taken_over_after_its_lease() {
    let whole = tempfile::tempdir().unwrap();
    small_pipeline(whole.path());
    let (code, _, err) = mesoshock(whole.path(), &["run"]);
    assert_eq!(code, 0, "{err}");

    let dir = tempfile::tempdir().unwrap();
    small_pipeline(dir.path());
    let lease = "3";
    let child = Command::new("unshare")
        .args(["--uts", "sh", "-c", "hostname node-b && exec \"$0\" run"])
        .arg(env!("CARGO_BIN_EXE_mesoshock"))
        .env("MESOSHOCK_LOCK_LEASE", lease)
        .current_dir(dir.path())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("unshare (util-linux) runs the other host");
    kill_after_checkpoints(child, &dir.path().join("artifacts/impact"));
    let out = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .arg("run")
        .env("MESOSHOCK_LOCK_LEASE", lease)
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("on node-b"),
        "the waiter names the other host:\n{err}"
    );
    // Not taken at once, as a dead holder's on this host would be: past its lease.
    assert!(
        err.contains("on node-b: unrenewed for") && err.contains("past its lease"),
        "{err}"
    );
    assert!(err.contains("resuming from the checkpoint"), "{err}");
    assert_eq!(impact_output(dir.path()), impact_output(whole.path()));
}

/// The same with the leapfrog, whose checkpoints carry the rates its next step starts
/// from: without them the resumed run's bytes would differ.
#[test]
fn killed_leapfrog_run_resumes_from_its_carried_rates_to_the_same_bytes() {
    killed_run_resumes(|dir| {
        small_pipeline(dir);
        let file = dir.join("pipeline.yaml");
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(text.contains("    order: first"));
        let text = text.replace(
            "    order: first",
            "    order: first\n    integrator: leapfrog",
        );
        std::fs::write(file, text).unwrap();
    });
}

/// Kill a run of the pipeline `write` puts in a folder after its impact's second
/// checkpoint, run it again, and compare its impact output with an uninterrupted run's.
fn killed_run_resumes(write: fn(&Path)) {
    let whole = tempfile::tempdir().unwrap();
    write(whole.path());
    let (code, _, err) = mesoshock(whole.path(), &["run"]);
    assert_eq!(code, 0, "{err}");

    let dir = tempfile::tempdir().unwrap();
    write(dir.path());
    let child = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .arg("run")
        .current_dir(dir.path())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    kill_after_checkpoints(child, &dir.path().join("artifacts/impact"));
    let (code, _, err) = mesoshock(dir.path(), &["run"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("resuming from the checkpoint"), "{err}");
    assert_eq!(impact_output(dir.path()), impact_output(whole.path()));
}

/// Wait for the impact's checkpoints past step 30 under `impact`, then SIGKILL `child`.
fn kill_after_checkpoints(mut child: std::process::Child, impact: &Path) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    loop {
        let ckpt = std::fs::read_dir(impact).ok().and_then(|rd| {
            rd.filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
                .flat_map(|e| std::fs::read_dir(e.path()).unwrap().filter_map(|f| f.ok()))
                .find(|f| {
                    let n = f.file_name().to_string_lossy().into_owned();
                    n.starts_with("ckpt-") && n.ends_with(".b3") && n > "ckpt-000000000030".into()
                })
        });
        if ckpt.is_some() {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before a checkpoint"
        );
        assert!(
            std::time::Instant::now() < deadline,
            "no checkpoint appeared"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
}

/// Two `mesoshock run` processes on the same pipeline and cache at once: both succeed
/// and every stage is computed by exactly one of them (the other waits on the key's
/// lock and then reads the published artifact).
#[test]
fn two_concurrent_processes_compute_each_stage_once() {
    let dir = tempfile::tempdir().unwrap();
    small_pipeline(dir.path());
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_mesoshock"))
            .args(["run", "--threads", "1"])
            .current_dir(dir.path())
            .stderr(std::process::Stdio::piped())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(a.status.success() && b.status.success());
    let log = format!(
        "{}{}",
        String::from_utf8_lossy(&a.stderr),
        String::from_utf8_lossy(&b.stderr)
    );
    for stage in ["geometry", "relax", "impact"] {
        let computed = log.matches(&format!("{stage}: computing")).count();
        assert_eq!(computed, 1, "{stage} computed {computed} times:\n{log}");
    }
}

/// [`small_pipeline`] stopped early: impact to 0.2 ns with snapshots at 0.05 and
/// 0.1 ns (and t_end), about a second of computing.
fn tiny_impact_pipeline(dir: &Path) {
    small_pipeline(dir);
    let path = dir.join("pipeline.yaml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in [
        ("t_end: 0.8e-9", "t_end: 0.2e-9"),
        ("snapshots: [0.4e-9]", "snapshots: [0.05e-9, 0.1e-9]"),
    ] {
        assert!(text.contains(from), "small_pipeline no longer has '{from}'");
        text = text.replace(from, to);
    }
    std::fs::write(path, text).unwrap();
}

/// The value of attribute `name` in an XML tag.
fn xml_attr<'a>(tag: &'a str, name: &str) -> &'a str {
    let start = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
    &tag[start..start + tag[start..].find('"').unwrap()]
}

/// `vtk` after a run to impact: one .vtu per snapshot, listed in snapshots.pvd with the
/// impact's snapshot times exactly; the same bytes when exported again; relax's state
/// as one file.
#[test]
fn vtk_exports_every_snapshot_listed_in_the_pvd_with_its_time() {
    let dir = tempfile::tempdir().unwrap();
    tiny_impact_pipeline(dir.path());
    let (code, _, err) = mesoshock(dir.path(), &["run", "--until", "impact"]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = mesoshock(dir.path(), &["vtk"]);
    assert_eq!(code, 0, "{err}");
    let printed: Vec<&str> = out
        .lines()
        .filter_map(|l| l.strip_prefix("vtk: "))
        .collect();
    assert_eq!(printed.len(), 4, "{out}");
    let pvd = dir.path().join(printed[3]);
    assert_eq!(pvd.file_name().unwrap(), "snapshots.pvd");
    let folder = pvd.parent().unwrap();
    let key = folder.file_name().unwrap().to_str().unwrap();
    assert_eq!(folder, dir.path().join("artifacts/vtk/impact").join(key));
    let impact = dir
        .path()
        .join("artifacts/impact")
        .join(key)
        .join("output.nc");
    let times = mesoshock::io::particle_states::snapshot_times(&impact).unwrap();
    assert_eq!(times, [0.05e-9, 0.1e-9, 0.2e-9]);
    let text = std::fs::read_to_string(&pvd).unwrap();
    let sets: Vec<&str> = text.lines().filter(|l| l.contains("<DataSet ")).collect();
    assert_eq!(sets.len(), times.len(), "{text}");
    for (k, (set, t)) in sets.iter().zip(&times).enumerate() {
        assert_eq!(xml_attr(set, "timestep").parse::<f64>().unwrap(), *t);
        let file = xml_attr(set, "file");
        assert_eq!(file, format!("snapshot_{k:03}.vtu"));
        assert_eq!(dir.path().join(printed[k]), folder.join(file));
        let vtu = std::fs::read(folder.join(file)).unwrap();
        let head = String::from_utf8_lossy(&vtu[..1000]);
        assert!(
            head.contains(r#"<Piece NumberOfPoints="4320" NumberOfCells="4320">"#),
            "{head}"
        );
    }
    // VTK and meshio, as a ParaView or Python user opens them: every particle, the
    // arrays by plain names with their units, the time and material ids as field data.
    let files: Vec<std::path::PathBuf> = (0..times.len())
        .map(|k| folder.join(format!("snapshot_{k:03}.vtu")))
        .collect();
    let paths: Vec<&Path> = files.iter().map(|p| p.as_path()).collect();
    let read = common::python::run_reader("read_vtu.py", &paths);
    let units = [
        ("density", "kg m-3", 1),
        ("pressure", "Pa", 1),
        ("velocity", "m s-1", 3),
        ("specific_internal_energy", "J kg-1", 1),
        ("sound_speed", "m s-1", 1),
        ("mass", "kg", 1),
    ];
    for (file, t) in files.iter().zip(&times) {
        let seen = &read[file.to_str().unwrap()];
        let vtk = &seen["vtk"];
        assert_eq!(
            (&vtk["points"], &vtk["cells"]),
            (&4320.into(), &4320.into()),
            "{seen}"
        );
        for (name, unit, components) in units {
            assert_eq!(vtk["arrays"][name]["units"], unit, "{name}: {seen}");
            assert_eq!(vtk["arrays"][name]["components"], components, "{name}");
        }
        assert!(vtk["arrays"]["material"]["units"].is_null(), "{seen}");
        assert_eq!(
            vtk["arrays"]["material"]["range"],
            serde_json::json!([0.0, 1.0])
        );
        assert_eq!(vtk["field"]["TimeValue"].as_f64(), Some(*t), "{seen}");
        assert_eq!(vtk["field"]["material_water"], 0, "{seen}");
        assert_eq!(vtk["field"]["material_gold"], 1, "{seen}");
        let meshio = &seen["meshio"];
        assert_eq!(meshio["points"], 4320, "{seen}");
        assert_eq!(
            meshio["arrays"],
            serde_json::json!([
                "density",
                "mass",
                "material",
                "pressure",
                "sound_speed",
                "specific_internal_energy",
                "velocity"
            ])
        );
        assert_eq!(meshio["field"]["material_gold"], 1, "{seen}");
    }
    // Exported again elsewhere: the same bytes.
    let (code, _, err) = mesoshock(dir.path(), &["vtk", "--out", "again"]);
    assert_eq!(code, 0, "{err}");
    for k in 0..times.len() {
        let name = format!("snapshot_{k:03}.vtu");
        assert_eq!(
            std::fs::read(dir.path().join("again").join(&name)).unwrap(),
            std::fs::read(folder.join(&name)).unwrap(),
            "{name}"
        );
    }
    let (code, out, err) = mesoshock(dir.path(), &["vtk", "--stage", "relax", "--out", "r"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.trim(), "vtk: r/state.vtu");
    assert!(dir.path().join("r/state.vtu").is_file());
}

/// `vtk` computes nothing: on an empty cache it names the missing stage and exits 1; a
/// bad pipeline file is bad input (exit 2), as for `run`.
#[test]
fn vtk_on_an_empty_cache_exits_1_naming_the_stage() {
    let dir = tempfile::tempdir().unwrap();
    tiny_impact_pipeline(dir.path());
    std::fs::create_dir(dir.path().join("artifacts")).unwrap();
    for (args, stage) in [
        (&["vtk"][..], "impact"),
        (&["vtk", "--stage", "geometry"][..], "geometry"),
    ] {
        let (code, out, err) = mesoshock(dir.path(), args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(
            err.contains(&format!("stage {stage} (")) && err.contains("not in the cache"),
            "{err}"
        );
        assert!(out.is_empty(), "{out}");
    }
    assert_eq!(listing(&dir.path().join("artifacts")), Vec::<String>::new());
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bad = root.join("tests/bad_inputs/05-cfl-above-one.yaml");
    let (code, _, err) = mesoshock(dir.path(), &["vtk", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("05-cfl-above-one.yaml:22: impact.cfl"),
        "{err}"
    );
    let (code, _, err) = mesoshock(dir.path(), &["vtk", "missing.yaml"]);
    assert_eq!(code, 2);
    assert!(err.contains("missing.yaml: cannot read"), "{err}");
}
