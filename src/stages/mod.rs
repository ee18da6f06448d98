//! The pipeline's stages: each turns its parameters and its inputs' artifacts into one
//! NetCDF file, through [`crate::engine::stage::Stage`]. [`registry`] builds the
//! pipeline a configuration describes.

/// `$stage.run_dim::<D>($ctx)` with D the scene's dimension `$dims` (1, 2, else 3):
/// every stage body is written once, generic over D.
macro_rules! in_dimension {
    ($dims:expr, $stage:ident, $ctx:expr) => {
        match $dims {
            1 => $stage.run_dim::<1>($ctx),
            2 => $stage.run_dim::<2>($ctx),
            _ => $stage.run_dim::<3>($ctx),
        }
    };
}

pub mod analysis;
pub mod average;
pub mod exact;
pub mod geometry;
pub mod impact;
pub mod inclusions;
pub mod progress;
pub mod registry;
pub mod relax;
pub mod scene;
pub mod series;
pub mod window;

/// The global attributes every stage output carries: program, stage, key, parameters
/// (YAML), followed by the stage's own `extra` ones.
pub fn output_attributes(
    stage: &str,
    key: &str,
    params: &impl serde::Serialize,
    extra: &[(&str, String)],
) -> Result<Vec<(String, String)>, String> {
    let mut out = vec![
        (
            "program".to_string(),
            concat!("mesoshock ", env!("CARGO_PKG_VERSION")).to_string(),
        ),
        ("stage".to_string(), stage.to_string()),
        ("key".to_string(), key.to_string()),
        (
            "parameters".to_string(),
            serde_yaml::to_string(params).map_err(|e| e.to_string())?,
        ),
    ];
    out.extend(extra.iter().map(|(k, v)| (k.to_string(), v.clone())));
    Ok(out)
}

/// Borrowed view of [`output_attributes`] for the writers.
pub fn as_pairs(attrs: &[(String, String)]) -> Vec<(&str, &str)> {
    attrs
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect()
}
