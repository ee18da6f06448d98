//! Files a stage keeps in its unfinished folder (checkpoints, finished snapshots): each
//! is written under a temporary name, renamed into place, and followed by a `.b3` file
//! with its blake3, itself written whole. A file is trusted on resume only if its
//! checksum holds; a damaged one is set aside (renamed `*.damaged-N`, kept for a person
//! to look at until the folder is published) and computed again, so a damaged working
//! file is never published and never a failure that only deleting the folder cures.

use super::store::hash_file;
use std::fs;
use std::path::{Path, PathBuf};

/// What a working file's check found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Whole: its checksum holds.
    Whole,
    /// Neither it nor its checksum is there.
    Missing,
    /// There but not to be trusted, and why.
    Damaged(String),
}

/// The checksum file of `path`.
pub fn checksum_path(path: &Path) -> PathBuf {
    path.with_extension("b3")
}

/// Make `path` by `write` (given the temporary path to write) and record its checksum.
pub fn write_checked(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), String> {
    super::atomic::replace_with(path, write)?;
    let (hash, _) = hash_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
    super::atomic::write(&checksum_path(path), hash)
}

/// Check `path` against its recorded checksum.
pub fn verify(path: &Path) -> Verdict {
    let sum = checksum_path(path);
    match (path.exists(), sum.exists()) {
        (false, false) => return Verdict::Missing,
        (true, false) => return Verdict::Damaged("it has no checksum".into()),
        (false, true) => return Verdict::Damaged("its checksum has no file".into()),
        (true, true) => {}
    }
    let want = match fs::read_to_string(&sum) {
        Ok(t) => t.trim().to_string(),
        Err(e) => return Verdict::Damaged(format!("{}: {e}", sum.display())),
    };
    match hash_file(path) {
        Ok((have, _)) if have == want => Verdict::Whole,
        Ok(_) => Verdict::Damaged("its checksum does not hold".into()),
        Err(e) => Verdict::Damaged(e.to_string()),
    }
}

/// Move a damaged `path` (and its checksum) aside as `path.damaged-N`; the name used.
pub fn set_aside(path: &Path) -> Result<PathBuf, String> {
    let _ = fs::remove_file(checksum_path(path));
    if !path.exists() {
        return Ok(path.to_path_buf());
    }
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    for n in 0.. {
        let aside = path.with_file_name(format!("{name}.damaged-{n}"));
        if !aside.exists() {
            fs::rename(path, &aside).map_err(|e| format!("{}: {e}", path.display()))?;
            return Ok(aside);
        }
    }
    unreachable!("some free name exists")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_checked_file_is_whole_until_changed_or_cut() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("snap-0001.nc");
        assert_eq!(verify(&path), Verdict::Missing);
        write_checked(&path, |t| {
            fs::write(t, b"0123456789").map_err(|e| e.to_string())
        })
        .unwrap();
        assert_eq!(verify(&path), Verdict::Whole);
        // One value changed in place.
        fs::write(&path, b"0123456780").unwrap();
        assert!(matches!(verify(&path), Verdict::Damaged(_)));
        // Cut short.
        fs::write(&path, b"01234").unwrap();
        assert!(matches!(verify(&path), Verdict::Damaged(_)));
        let aside = set_aside(&path).unwrap();
        assert!(aside.ends_with("snap-0001.nc.damaged-0"));
        assert_eq!(verify(&path), Verdict::Missing);
        // A file without its checksum (killed between the two) is not trusted.
        fs::write(&path, b"0123456789").unwrap();
        assert!(matches!(verify(&path), Verdict::Damaged(_)));
    }
}
