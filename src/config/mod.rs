//! pipeline.yaml: the typed description of one run (materials and the parameters of the
//! five stages), defaults filled in, and every error located: file, line, column and
//! field for what YAML and serde catch (wrong type, unknown field, missing field), and
//! the same plus the physical reason for what they cannot (phi beyond random packing,
//! CFL above 1, a negative length, an unknown material).

pub mod experiment;
mod locate;
mod params;
mod validate;

pub use params::*;

use std::fmt;
use std::path::{Path, PathBuf};

/// A configuration error, located.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// 1-based column, where known.
    pub column: Option<usize>,
    /// Dotted field path ("impact.cfl"), where known.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        if self.field.is_empty() {
            write!(f, ": {}", self.message)
        } else {
            write!(f, ": {}: {}", self.field, self.message)
        }
    }
}

impl std::error::Error for ConfigError {}

impl ConfigError {
    /// An error about a whole file (no line or field).
    pub fn whole(file: &Path, message: String) -> Self {
        Self {
            file: file.to_path_buf(),
            line: None,
            column: None,
            field: String::new(),
            message,
        }
    }
}

/// The text of a configuration file.
fn read(path: &Path) -> Result<String, ConfigError> {
    std::fs::read_to_string(path).map_err(|e| ConfigError::whole(path, format!("cannot read: {e}")))
}

/// A serde_yaml error of file `path`, located: line, column and the field it names.
fn yaml_error(path: &Path, e: serde_yaml::Error) -> ConfigError {
    let loc = e.location();
    let full = e.to_string();
    // serde_yaml writes "path: message at line L column C".
    let body = full.split(" at line ").next().unwrap_or(&full).to_string();
    let (field, message) = match body.split_once(": ") {
        Some((f, m)) if !f.contains(' ') => (f.to_string(), m.to_string()),
        _ => (String::new(), body),
    };
    ConfigError {
        file: path.to_path_buf(),
        line: loc.as_ref().map(|l| l.line()),
        column: loc.as_ref().map(|l| l.column()),
        field,
        message,
    }
}

/// Read and check a pipeline file.
pub fn load(path: &Path) -> Result<PipelineConfig, ConfigError> {
    parse(&read(path)?, path)
}

/// Parse and check pipeline text (`path` names it in errors).
pub fn parse(text: &str, path: &Path) -> Result<PipelineConfig, ConfigError> {
    let config: PipelineConfig = serde_yaml::from_str(text).map_err(|e| yaml_error(path, e))?;
    validate::check(&config).map_err(|(field, message)| {
        let line = locate::line_of(text, &field);
        ConfigError {
            file: path.to_path_buf(),
            line,
            column: None,
            field,
            message,
        }
    })?;
    Ok(config)
}
