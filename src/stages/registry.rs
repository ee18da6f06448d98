//! The pipeline a configuration describes: geometry, relax, impact, average, analysis.

use super::analysis::AnalysisStage;
use super::average::AverageStage;
use super::geometry::GeometryStage;
use super::impact::ImpactStage;
use super::relax::RelaxStage;
use crate::config::PipelineConfig;
use crate::engine::runner::Pipeline;

/// The stages of `config`, in order.
pub fn pipeline(config: &PipelineConfig) -> Result<Pipeline, String> {
    Ok(Pipeline {
        stages: vec![
            Box::new(GeometryStage::new(config)?),
            Box::new(RelaxStage {
                params: config.relax.clone(),
                config: config.clone(),
            }),
            Box::new(ImpactStage {
                params: config.impact.clone(),
                config: config.clone(),
            }),
            Box::new(AverageStage {
                params: config.average.clone(),
                config: config.clone(),
            }),
            Box::new(AnalysisStage {
                params: config.analysis.clone(),
                config: config.clone(),
            }),
        ],
    })
}
