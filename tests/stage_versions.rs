//! A stage's version cannot be forgotten. The cache trusts each stage's hand-bumped
//! `version()`: a change of a stage's output bytes without a bump would hand every user
//! the old program's results from cache. So tests/stage_versions.txt records, for two
//! tiny scenes, each stage's version, the blake3 of what it read (its inputs' output
//! files) and the blake3 of its output. This test runs the scenes and fails
//!
//! - when a stage, at its recorded version and on recorded inputs, writes other bytes:
//!   its version must be bumped (the message says which);
//! - when a (stage, version, inputs) is not recorded yet (a bump, or new inputs from an
//!   upstream change): the message gives the lines to add.
//!
//! The record only grows: a line is never edited, a new version adds one. Outputs are
//! the same bytes for any thread count (tests/threads_bitwise.rs), so one thread here.

use mesoshock::config;
use mesoshock::engine::runner::RunOptions;
use mesoshock::engine::store::{Store, hash_file};
use mesoshock::stages::registry;
use std::collections::HashMap;
use std::path::Path;

/// The default pipeline cut to a 3D box of a few thousand particles and 0.2 ns, so
/// every stage runs its suspension code in seconds.
fn suspension() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(root.join("pipeline.yaml")).unwrap();
    let cut = [
        ("fluid_length: 4.0e-6", "fluid_length: 1.0e-6"),
        ("suspension_length: 8.0e-6", "suspension_length: 2.0e-6"),
        ("t_end: 1.6e-9", "t_end: 0.2e-9"),
        (
            "snapshots: [0.2e-9, 0.4e-9, 0.6e-9, 0.8e-9, 1.0e-9, 1.2e-9, 1.4e-9, 1.6e-9]",
            "snapshots: [0.1e-9]",
        ),
    ];
    for (from, to) in cut {
        assert!(text.contains(from), "pipeline.yaml no longer has '{from}'");
        text = text.replace(from, to);
    }
    text
}

fn water_wall() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(root.join("experiments/validation/water-wall.yaml")).unwrap()
}

/// One recorded line: scene, stage, version, inputs' blake3, output's blake3.
#[derive(Clone, Debug, PartialEq)]
struct Line {
    scene: String,
    stage: String,
    version: u32,
    inputs: String,
    output: String,
}

impl std::fmt::Display for Line {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {} {} {} {}",
            self.scene, self.stage, self.version, self.inputs, self.output
        )
    }
}

fn recorded() -> Vec<Line> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/stage_versions.txt");
    let text = std::fs::read_to_string(&path).unwrap();
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|(n, l)| {
            let f: Vec<&str> = l.split_whitespace().collect();
            assert_eq!(f.len(), 5, "{}:{}: five fields", path.display(), n + 1);
            Line {
                scene: f[0].into(),
                stage: f[1].into(),
                version: f[2].parse().expect("a version number"),
                inputs: f[3].into(),
                output: f[4].into(),
            }
        })
        .collect()
}

/// Run `text` into a fresh cache: each stage's line as it is now.
fn lines_of(scene: &str, text: &str) -> Vec<Line> {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config::parse(text, Path::new(scene)).unwrap();
    let pipeline = registry::pipeline(&cfg).unwrap();
    let store = Store::open(&dir.path().join("artifacts")).unwrap();
    let options = RunOptions {
        threads: 1,
        ..RunOptions::default()
    };
    let reports = pipeline.run(&store, &options, |_| {}).unwrap();
    let mut outputs: HashMap<String, String> = HashMap::new();
    let mut lines = vec![];
    for (stage, report) in pipeline.stages.iter().zip(&reports) {
        let (output, _) = hash_file(&report.output).unwrap();
        let read: Vec<&str> = stage.inputs().iter().map(|i| outputs[i].as_str()).collect();
        let inputs = if read.is_empty() {
            "-".to_string()
        } else {
            blake3::hash(read.join(" ").as_bytes()).to_hex().to_string()
        };
        outputs.insert(stage.name().to_string(), output.clone());
        lines.push(Line {
            scene: scene.into(),
            stage: stage.name().into(),
            version: stage.version(),
            inputs,
            output,
        });
    }
    lines
}

#[test]
fn no_stage_changes_its_bytes_without_a_version_bump() {
    let record = recorded();
    let mut forgotten = vec![];
    let mut to_add = vec![];
    for (scene, text) in [("suspension", suspension()), ("water-wall", water_wall())] {
        for now in lines_of(scene, &text) {
            let same = |l: &&Line| {
                l.scene == now.scene
                    && l.stage == now.stage
                    && l.version == now.version
                    && l.inputs == now.inputs
            };
            match record.iter().find(same) {
                Some(l) if l.output == now.output => {}
                Some(l) => forgotten.push(format!(
                    "{scene}: stage {} at version {} writes other bytes on the same inputs \
                     ({} recorded, {} now): bump its version() and add the line\n  {}",
                    now.stage,
                    now.version,
                    &l.output[..12],
                    &now.output[..12],
                    Line {
                        version: now.version + 1,
                        ..now.clone()
                    }
                )),
                None => to_add.push(now.to_string()),
            }
        }
    }
    assert!(forgotten.is_empty(), "{}", forgotten.join("\n"));
    assert!(
        to_add.is_empty(),
        "not in tests/stage_versions.txt yet (a version was bumped, or an upstream \
         stage's output changed): add\n{}",
        to_add.join("\n")
    );
}
