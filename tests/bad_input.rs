//! A corpus of bad pipeline and experiment files (tests/bad_inputs/, one fault each, the expected
//! message in the first line): each is refused with an error that names the file, a
//! line, and what is wrong; none panics. The default pipeline.yaml is accepted.

use mesoshock::config;
use mesoshock::config::experiment;
use std::path::Path;

#[test]
fn every_bad_input_is_refused_with_file_line_and_reason() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 20, "the corpus has {} files", files.len());
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let expect = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{}: first line must be '# expect: ...'", path.display()))
            .to_string();
        let result = std::panic::catch_unwind(|| {
            if experiment::is_experiment(&text) {
                experiment::load_experiment(&path).map(|_| ())
            } else {
                config::load(&path).map(|_| ())
            }
        });
        let err = match result {
            Ok(Ok(())) => panic!("{} was accepted", path.display()),
            Ok(Err(e)) => e,
            Err(_) => panic!("{} panicked", path.display()),
        };
        let msg = err.to_string();
        println!("{msg}");
        assert!(
            msg.contains(&expect),
            "{}: message {msg:?} lacks {expect:?}",
            path.display()
        );
        assert!(msg.starts_with(&path.display().to_string()), "{msg}");
        assert!(err.line.is_some(), "{}: no line in {msg}", path.display());
    }
}

#[test]
fn a_missing_file_is_an_error_naming_it() {
    let e = config::load(Path::new("no/such/pipeline.yaml")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("no/such/pipeline.yaml: cannot read"),
        "{e}"
    );
}

#[test]
fn the_default_pipeline_is_valid_and_has_defaults_filled_in() {
    let c = config::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline.yaml")).unwrap();
    assert_eq!(c.geometry.dims, 3);
    assert_eq!(c.impact.v0, 2000.0);
    assert_eq!(c.relax.max_steps, 10_000);
    assert!(c.impact.scheme.shock_switch);
    // The checkpoint interval never reaches a serialised (hashed) section.
    let mut with_ckpt = c.impact.clone();
    with_ckpt.checkpoint_interval = Some(1e-9);
    assert_eq!(
        serde_yaml::to_string(&with_ckpt).unwrap(),
        serde_yaml::to_string(&c.impact).unwrap()
    );
}
