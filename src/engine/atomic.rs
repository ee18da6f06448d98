//! Files written whole or not at all: each is written under a temporary name beside
//! its place, synced, and renamed over it, so a kill or a full disk in the middle of a
//! redraw leaves the old file (or none), never an empty or half-written one that a
//! later `status` would take for the real thing. Figures, summaries, tables and VTK
//! files all go through here.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A temporary name beside `path` that keeps its extension (plotters chooses the image
/// format by it): `dir/.name.tmp-PID-N.ext`.
pub fn temporary_beside(path: &Path) -> PathBuf {
    static COUNT: AtomicU64 = AtomicU64::new(0);
    let n = COUNT.fetch_add(1, Ordering::Relaxed);
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map_or_else(String::new, |e| format!(".{}", e.to_string_lossy()));
    path.with_file_name(format!(".{stem}.tmp-{}-{n}{ext}", std::process::id()))
}

/// Make `path` by `write`, which writes the file at the path it is given: a temporary
/// one, renamed over `path` once it is complete and synced. On any failure the
/// temporary file goes and `path` is as it was; errors name `path`.
pub fn replace_with(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), String> {
    let tmp = temporary_beside(path);
    let done = write(&tmp)
        .and_then(|()| {
            fs::File::open(&tmp)
                .and_then(|f| f.sync_all())
                .map_err(|e| e.to_string())
        })
        .and_then(|()| fs::rename(&tmp, path).map_err(|e| e.to_string()));
    done.map_err(|message| {
        let _ = fs::remove_file(&tmp);
        let message = message.replace(&tmp.display().to_string(), &path.display().to_string());
        if message.contains(&path.display().to_string()) {
            message
        } else {
            format!("{}: {message}", path.display())
        }
    })
}

/// Write `bytes` to `path`, whole or not at all.
pub fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), String> {
    replace_with(path, |tmp| fs::write(tmp, bytes).map_err(|e| e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("summary.csv");
        write(&path, "old\n").unwrap();
        let e = replace_with(&path, |tmp| {
            fs::write(tmp, "half").unwrap();
            Err("disk full".into())
        })
        .unwrap_err();
        assert!(e.contains("summary.csv") && e.contains("disk full"), "{e}");
        assert_eq!(fs::read_to_string(&path).unwrap(), "old\n");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
        write(&path, "new\n").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new\n");
    }

    #[test]
    fn the_temporary_keeps_the_extension() {
        let t = temporary_beside(Path::new("/a/b/figure.png"));
        assert_eq!(t.extension().unwrap(), "png");
        assert_eq!(t.parent().unwrap(), Path::new("/a/b"));
        assert!(
            t.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with(".figure.tmp-")
        );
    }
}
