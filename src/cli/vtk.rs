//! `vtk`: a pipeline's cached particles as VTK files for ParaView, computing nothing (as
//! `figures` does): it finds the stage's artifact by the pipeline's keys, says so if it
//! is not in the cache, and hands the file to [`crate::studies::vtk_export`].

use crate::stages::scene;
use crate::studies::pipelines::{Failure, cached_output, failed, load_pipeline};
use crate::studies::vtk_export::{Layout, export};
use std::path::Path;

/// The stages whose output is a particle file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ParticleStage {
    /// The lattice with its inclusions, before relaxation.
    Geometry,
    /// The relaxed state the impact starts from.
    Relax,
    /// The impact's snapshots, as a time series.
    Impact,
}

impl ParticleStage {
    fn name(self) -> &'static str {
        match self {
            Self::Geometry => "geometry",
            Self::Relax => "relax",
            Self::Impact => "impact",
        }
    }
}

/// `mesoshock vtk PIPELINE`: write the particles of `stage` into `out` (default
/// `<artifacts>/vtk/<stage>/<key>/`) and print each file written.
pub fn vtk(
    pipeline: &Path,
    artifacts: &Path,
    out: Option<&Path>,
    stage: ParticleStage,
) -> Result<(), Failure> {
    let (cfg, p, keys) = load_pipeline(pipeline)?;
    let store = crate::engine::store::Store::open_read_only(artifacts);
    let name = stage.name();
    let (input, key) = cached_output(&store, &p, &keys, name).map_err(failed)?;
    let out = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| store.root().join("vtk").join(name).join(&key.0));
    let materials = scene::materials(&cfg).map_err(failed)?;
    let layout = match stage {
        ParticleStage::Impact => Layout::Snapshots,
        ParticleStage::Geometry | ParticleStage::Relax => Layout::State,
    };
    let provenance = format!(
        "mesoshock {}: stage {name}, key {key}",
        env!("CARGO_PKG_VERSION")
    );
    let written = match cfg.geometry.dims {
        1 => export::<1>(&input, layout, &materials, &out, &provenance),
        2 => export::<2>(&input, layout, &materials, &out, &provenance),
        _ => export::<3>(&input, layout, &materials, &out, &provenance),
    }
    .map_err(failed)?;
    for path in written {
        out!("vtk: {}", path.display());
    }
    Ok(())
}
