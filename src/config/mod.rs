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

/// The most a configuration file may hold: the largest shipped one is a few kB.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The deepest nesting of brackets a configuration may have: the parser's time grows
/// with the square of it, and no real configuration nests more than a few levels.
pub const MAX_NESTING: usize = 64;

/// The text of a configuration file: a regular file of at most [`MAX_FILE_BYTES`] of
/// UTF-8 (a leading byte-order mark is dropped), nested at most [`MAX_NESTING`] deep.
/// A device, a folder or a huge file is refused without reading it whole.
pub fn read(path: &Path) -> Result<String, ConfigError> {
    use std::io::Read;
    let whole = |m: String| ConfigError::whole(path, m);
    let meta = std::fs::metadata(path).map_err(|e| whole(format!("cannot read: {e}")))?;
    if !meta.is_file() {
        return Err(whole("cannot read: not a regular file".into()));
    }
    let too_big = || {
        whole(format!(
            "cannot read: larger than {} kB, which no configuration needs",
            MAX_FILE_BYTES >> 10
        ))
    };
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_big());
    }
    let mut bytes = vec![];
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| whole(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big());
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        ConfigError {
            line: Some(line),
            ..whole(format!("not UTF-8 text (byte {at})"))
        }
    })?;
    let text = text
        .strip_prefix('\u{feff}')
        .map(str::to_string)
        .unwrap_or(text);
    if let Some(line) = too_deep(&text) {
        return Err(ConfigError {
            line: Some(line),
            ..whole(format!(
                "nested deeper than {MAX_NESTING} levels of brackets, which no configuration needs"
            ))
        });
    }
    Ok(text)
}

/// The line where the nesting of flow brackets first exceeds [`MAX_NESTING`], if it
/// does (quoted text and comments are skipped).
pub(crate) fn too_deep(text: &str) -> Option<usize> {
    let mut depth = 0usize;
    for (k, line) in text.lines().enumerate() {
        let mut quote: Option<char> = None;
        let mut prev = ' ';
        for c in line.chars() {
            match quote {
                Some(q) if c == q && !(q == '"' && prev == '\\') => quote = None,
                Some(_) => {}
                None => match c {
                    '#' if prev.is_whitespace() => break,
                    '\'' | '"' => quote = Some(c),
                    '[' | '{' => {
                        depth += 1;
                        if depth > MAX_NESTING {
                            return Some(k + 1);
                        }
                    }
                    ']' | '}' => depth = depth.saturating_sub(1),
                    _ => {}
                },
            }
            prev = c;
        }
    }
    None
}

/// A message with every quoted text in it cut to 40 characters and the whole to `max`,
/// for errors that quote what was read (a foreign file's contents stay out of them).
fn shortened(message: &str, max: usize) -> String {
    let mut out = String::new();
    let mut quoted: Option<usize> = None;
    for c in message.chars() {
        match quoted {
            Some(_) if c == '"' => {
                quoted = None;
                out.push(c);
            }
            Some(n) if n >= 40 => {
                if n == 40 {
                    out.push_str("...");
                }
                quoted = Some(n + 1);
            }
            Some(n) => {
                out.push(c);
                quoted = Some(n + 1);
            }
            None => {
                if c == '"' {
                    quoted = Some(0);
                }
                out.push(c);
            }
        }
    }
    if out.chars().count() <= max {
        return out;
    }
    let cut: String = out.chars().take(max).collect();
    format!("{cut}...")
}

/// A serde_yaml error of file `path`, located: line, column and the field it names.
/// What it quotes of the file is cut short: an error names the fault, not the file.
fn yaml_error(path: &Path, e: serde_yaml::Error) -> ConfigError {
    let loc = e.location();
    let full = shortened(&e.to_string(), 300);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn pipeline_text() -> String {
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline.yaml"))
            .unwrap()
    }

    #[test]
    fn a_byte_order_mark_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bom.yaml");
        std::fs::write(&path, format!("\u{feff}{}", pipeline_text())).unwrap();
        let plain = parse(&pipeline_text(), &path).unwrap();
        assert_eq!(load(&path).unwrap(), plain);
    }

    #[test]
    fn devices_folders_and_huge_files_are_refused_unread() {
        let e = read(Path::new("/dev/zero")).unwrap_err();
        assert!(e.message.contains("not a regular file"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        assert!(
            read(dir.path())
                .unwrap_err()
                .message
                .contains("not a regular file")
        );
        let big = dir.path().join("big.yaml");
        std::fs::write(&big, vec![b'#'; 2 << 20]).unwrap();
        assert!(read(&big).unwrap_err().message.contains("larger than"));
        let binary = dir.path().join("binary.yaml");
        std::fs::write(&binary, b"geometry:\n  \xff\xfe\n").unwrap();
        let e = read(&binary).unwrap_err();
        assert!(e.message.contains("not UTF-8") && e.line == Some(2), "{e}");
    }

    #[test]
    fn nesting_is_counted_outside_quotes_and_comments() {
        assert_eq!(too_deep(&"[".repeat(64)), None);
        assert_eq!(too_deep(&format!("a: 1\nb: {}", "[".repeat(65))), Some(2));
        assert_eq!(too_deep(&format!("a: '{}'\n", "[".repeat(100))), None);
        assert_eq!(too_deep(&format!("a: 1 # {}\n", "{".repeat(100))), None);
    }

    #[test]
    fn errors_quote_at_most_forty_characters_of_what_they_read() {
        let secret = "root:x:0:0:root:/root:/bin/bash daemon:x:1:1:daemon:/usr/sbin";
        let e = shortened(
            &format!("invalid type: string \"{secret}\", expected a map"),
            300,
        );
        assert!(e.contains("root:x:0:0") && !e.contains("/usr/sbin"), "{e}");
        assert!(e.ends_with("expected a map"), "{e}");
    }
}
