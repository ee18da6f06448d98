//! The cache key changes with every parameter that changes a stage's output, and with
//! nothing else: every leaf of every stage's section (geometry, relax, impact, average,
//! analysis) of the default pipeline, and of the files that set what it leaves at its
//! defaults, is perturbed in turn (numbers nudged, integers incremented, booleans
//! flipped, enum names swapped), and the keys of the stage that owns it and of every
//! stage after it change while those before it do not; every field of every section
//! is reached; reordering keys, respelling numbers and run options change nothing.

use mesoshock::config::{self, PipelineConfig};
use mesoshock::stages::registry;
use serde_yaml::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// The stages in pipeline order; each is also the name of its section of the file.
const STAGES: [&str; 5] = ["geometry", "relax", "impact", "average", "analysis"];

/// The files whose every leaf is perturbed: the default pipeline, and files that set
/// the fields it leaves out at their defaults (a field at its default may be left out
/// of the serialised form, so that older files keep their keys): paper.yaml sets
/// impact.smoothing, impact.scheme.energy, impact.snapshots_from_contact and
/// impact.series_count, paper-window.yaml geometry.window, and the Sod file
/// geometry.initial.
const FILES: [&str; 4] = [
    "pipeline.yaml",
    "experiments/paper.yaml",
    "experiments/paper-window.yaml",
    "experiments/validation/sod.yaml",
];

/// Every field of every stage's section that the perturbation must reach in one of
/// [`FILES`] (sequence elements as `[]`). Not here: geometry.fluid and geometry.metal
/// (another material is another scene: `key_ignores_order_spelling_and_run_options`
/// checks that every key changes), impact.scheme's kind, Monaghan options and
/// integrator (`scheme_options_key_impact_only_and_defaults_key_as_absent`), and
/// impact.checkpoint_interval, a run option that changes no key.
const FIELDS: &[&str] = &[
    "geometry.dims",
    "geometry.diameter",
    "geometry.particles_per_diameter",
    "geometry.fluid_length",
    "geometry.suspension_length",
    "geometry.cross_section",
    "geometry.phi",
    "geometry.seed",
    "geometry.initial.fluid.rho",
    "geometry.initial.fluid.p",
    "geometry.initial.suspension.rho",
    "geometry.initial.suspension.p",
    "geometry.window.fluid",
    "geometry.window.ahead",
    "geometry.window.behind",
    "geometry.window.outflow",
    "relax.p0",
    "relax.tolerance",
    "relax.max_steps",
    "relax.damping",
    "impact.v0",
    "impact.t_end",
    "impact.snapshots[]",
    "impact.snapshots_from_contact",
    "impact.cfl",
    "impact.smoothing",
    "impact.scheme.order",
    "impact.scheme.limiter",
    "impact.scheme.shock_switch",
    "impact.scheme.energy",
    "impact.series_count",
    "impact.series_bin_width",
    "average.bin_width",
    "analysis.thresholds[]",
    "analysis.margin",
];

fn keys(c: &PipelineConfig) -> Vec<String> {
    registry::pipeline(c)
        .unwrap()
        .keys()
        .unwrap()
        .into_iter()
        .map(|k| k.0)
        .collect()
}

fn read(file: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap()
}

/// The text of pipeline.yaml and its parsed configuration as a YAML value.
fn default_value() -> (String, Value) {
    value_of("pipeline.yaml")
}

fn value_of(file: &str) -> (String, Value) {
    let text = read(file);
    let cfg = config::parse(&text, Path::new(file)).unwrap();
    (text, serde_yaml::to_value(&cfg).unwrap())
}

/// Paths to every leaf under `v`.
fn leaves(v: &Value, path: Vec<Value>, out: &mut Vec<Vec<Value>>) {
    match v {
        Value::Mapping(m) => {
            for (k, x) in m {
                let mut p = path.clone();
                p.push(k.clone());
                leaves(x, p, out);
            }
        }
        Value::Sequence(s) => {
            for (i, x) in s.iter().enumerate() {
                let mut p = path.clone();
                p.push(Value::Number(i.into()));
                leaves(x, p, out);
            }
        }
        _ => out.push(path),
    }
}

/// A leaf's field name: `impact.scheme.order`, `analysis.thresholds[]`.
fn field(path: &[Value]) -> String {
    let mut out = String::new();
    for k in path {
        match k {
            Value::Number(_) => out.push_str("[]"),
            k => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k.as_str().unwrap());
            }
        }
    }
    out
}

fn get_mut<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match (v, k) {
        (Value::Mapping(m), k) => m.get_mut(k).unwrap(),
        (Value::Sequence(s), Value::Number(i)) => &mut s[i.as_u64().unwrap() as usize],
        _ => unreachable!(),
    })
}

/// The perturbations of a leaf, tried in turn until one gives a valid file: an integer
/// one up (or one down: dims 3 has no 4), a number nudged, a boolean flipped, an enum
/// name swapped.
fn perturbed(leaf: &Value) -> Vec<Value> {
    match leaf {
        Value::Number(n) if n.is_u64() => {
            let k = n.as_u64().unwrap();
            let mut out = vec![Value::Number((k + 1).into())];
            if k > 0 {
                out.push(Value::Number((k - 1).into()));
            }
            out
        }
        Value::Number(n) => {
            let x = n.as_f64().unwrap();
            vec![Value::Number((x * (1.0 + 1e-9) + 1e-15).into())]
        }
        Value::Bool(b) => vec![Value::Bool(!b)],
        Value::String(s) => vec![Value::String(
            match s.as_str() {
                "first" => "second",
                "second" => "first",
                "minmod" => "van_leer",
                "van_leer" => "minmod",
                "star" => "centred",
                "centred" => "star",
                "buffer" => "mirror",
                "mirror" => "buffer",
                // Swapping materials is a new scene, checked below.
                "water" | "gold" | "sod-gas" => return vec![],
                other => panic!("no perturbation for '{other}'"),
            }
            .into(),
        )],
        _ => vec![],
    }
}

#[test]
fn every_parameter_changes_its_stage_and_everything_below() {
    let mut checked: BTreeMap<String, usize> = BTreeMap::new();
    for file in FILES {
        let (_, base) = value_of(file);
        let base_cfg: PipelineConfig = serde_yaml::from_value(base.clone()).unwrap();
        let base_keys = keys(&base_cfg);
        assert_eq!(base_keys.len(), STAGES.len(), "{file}");
        let mut paths = vec![];
        leaves(&base, vec![], &mut paths);
        for path in paths {
            let section = path[0].as_str().unwrap();
            let Some(owner) = STAGES.iter().position(|s| *s == section) else {
                // materials: a material enters the keys where the scene uses it
                // (another metal is checked below).
                assert_eq!(
                    section, "materials",
                    "{file}: section {section} has no stage"
                );
                continue;
            };
            // The first perturbation that gives a valid file (out of range is the
            // validator's job, not the key's).
            let leaf = path.iter().fold(&base, |v, k| match k {
                Value::Number(i) => &v[i.as_u64().unwrap() as usize],
                k => &v[k],
            });
            let cfg = perturbed(leaf).into_iter().find_map(|new| {
                let mut v = base.clone();
                *get_mut(&mut v, &path) = new;
                let cfg = serde_yaml::from_value::<PipelineConfig>(v).ok()?;
                let text = serde_yaml::to_string(&cfg).unwrap();
                config::parse(&text, Path::new("perturbed.yaml")).ok()
            });
            let Some(cfg) = cfg else { continue };
            let k = keys(&cfg);
            for (i, stage) in STAGES.iter().enumerate() {
                if i < owner {
                    assert_eq!(
                        k[i], base_keys[i],
                        "{file}: {path:?} changed the {stage} key"
                    );
                } else {
                    assert_ne!(
                        k[i], base_keys[i],
                        "{file}: {path:?} left the {stage} key unchanged"
                    );
                }
            }
            *checked.entry(field(&path)).or_default() += 1;
        }
    }
    println!("checked: {checked:?}");
    let missing: Vec<&str> = FIELDS
        .iter()
        .copied()
        .filter(|f| !checked.contains_key(*f))
        .collect();
    assert!(missing.is_empty(), "fields never checked: {missing:?}");
    for stage in STAGES {
        assert!(
            checked.keys().any(|f| f.starts_with(&format!("{stage}."))),
            "no field of {stage} checked"
        );
    }
}

#[test]
fn key_ignores_order_spelling_and_run_options() {
    let (text, _) = default_value();
    let base = keys(&config::parse(&text, Path::new("a.yaml")).unwrap());
    // Respell numbers, and write every mapping with its keys in reverse order.
    let respelled = text
        .replace("v0: 2000.0", "v0: 2000")
        .replace("phi: 0.3", "phi: 3.0e-1");
    assert_eq!(
        keys(&config::parse(&respelled, Path::new("b.yaml")).unwrap()),
        base
    );
    fn reversed(v: &Value) -> Value {
        match v {
            Value::Mapping(m) => {
                let mut out = serde_yaml::Mapping::new();
                for (k, x) in m.iter().collect::<Vec<_>>().into_iter().rev() {
                    out.insert(k.clone(), reversed(x));
                }
                Value::Mapping(out)
            }
            other => other.clone(),
        }
    }
    let value: Value = serde_yaml::from_str(&text).unwrap();
    let reordered = serde_yaml::to_string(&reversed(&value)).unwrap();
    assert!(
        reordered.trim_start().starts_with("analysis"),
        "{reordered}"
    );
    assert_eq!(
        keys(&config::parse(&reordered, Path::new("r.yaml")).unwrap()),
        base
    );
    // The checkpoint interval is a run option, not a parameter.
    let with_ckpt = text.replace("  cfl: 0.3", "  cfl: 0.3\n  checkpoint_interval: 1.0e-10");
    assert_eq!(
        keys(&config::parse(&with_ckpt, Path::new("c.yaml")).unwrap()),
        base
    );
    // Another metal is another scene.
    let lead = format!(
        "materials:\n  - {{name: lead, rho0: 11340, c: 2051, s: 1.46, gamma: 2.77}}\n{}",
        text.replace("metal: gold", "metal: lead")
    );
    let k = keys(&config::parse(&lead, Path::new("d.yaml")).unwrap());
    assert!(k.iter().zip(&base).all(|(a, b)| a != b));
}

/// The scheme kind, the Monaghan options and the integrator: written at their defaults
/// (contact, alpha 1, beta 2, form volume, rk2) they key as absent, so files written
/// before them keep their keys; kind monaghan, each option under it, and the leapfrog
/// change the impact key (and those below) but neither geometry's nor relax's (the
/// relaxation always integrates with SSP-RK2).
#[test]
fn scheme_options_key_impact_only_and_defaults_key_as_absent() {
    let (text, _) = default_value();
    let parse = |t: &str| keys(&config::parse(t, Path::new("s.yaml")).unwrap());
    let base = parse(&text);
    let with =
        |extra: &str| text.replace("    order: first", &format!("    order: first\n{extra}"));
    let spelled = with(
        "    kind: contact\n    alpha: 1\n    beta: 2.0\n    form: volume\n    integrator: rk2",
    );
    assert_eq!(parse(&spelled), base);
    // An impact option keys impact and what follows it, never geometry or relax.
    let keys_impact_on = |changed: &[_], what: &str| {
        assert_eq!(changed[..2], base[..2], "{what} changed geometry or relax");
        assert!(changed[2..].iter().zip(&base[2..]).all(|(a, b)| a != b));
    };
    keys_impact_on(&parse(&with("    integrator: leapfrog")), "the integrator");
    let monaghan = parse(&with("    kind: monaghan"));
    keys_impact_on(&monaghan, "the scheme");
    assert_eq!(
        parse(&with(
            "    kind: monaghan\n    alpha: 1.0\n    beta: 2\n    form: volume"
        )),
        monaghan
    );
    for option in [
        "    kind: monaghan\n    alpha: 1.5",
        "    kind: monaghan\n    beta: 1",
        "    kind: monaghan\n    form: standard",
    ] {
        let k = parse(&with(option));
        assert_eq!(k[..2], base[..2]);
        assert_ne!(k[2], monaghan[2], "{option}");
    }
}
