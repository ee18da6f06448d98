//! Garbage collection of a cache: remove the keyed entries that no pipeline still uses,
//! and nothing else. It only works in a folder the store marked as a cache, never
//! follows a symbolic link (a linked stage folder may point anywhere), and never
//! touches a key whose lock is live: a run in progress keeps its unfinished folder,
//! whatever pipelines gc was given.
//!
//! Keyed entries are `<stage>/<key>...` (artifacts, `.partial`, `.corrupt-N` copies and
//! lock files) and one level further down in `vtk/<stage>/` and `failures/<stage>/`.

use super::lock::{self, Lease};
use super::store::{MARKER, Recognition, is_key, recognise};
use std::collections::HashSet;
use std::fs;
use std::path::{Path, PathBuf};

/// What a collection did or would do.
#[derive(Debug, Default)]
pub struct Collection {
    /// Entries removed (or, in a dry run, to remove).
    pub removed: Vec<PathBuf>,
    /// Entries left alone although unused, and why.
    pub kept: Vec<(PathBuf, String)>,
}

/// The folders under `root` whose entries are keyed; symbolic links are reported in
/// `kept` and not entered.
fn keyed_folders(root: &Path, out: &mut Collection) -> Result<Vec<PathBuf>, String> {
    let list = |dir: &Path| -> Result<Vec<(PathBuf, fs::FileType)>, String> {
        let mut v = vec![];
        for e in fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))? {
            let e = e.map_err(|e| format!("{}: {e}", dir.display()))?;
            let path = e.path();
            let t = e
                .file_type()
                .map_err(|err| format!("{}: {err}", path.display()))?;
            v.push((path, t));
        }
        v.sort_by(|a, b| a.0.cmp(&b.0));
        Ok(v)
    };
    let link = |p: PathBuf, out: &mut Collection| {
        out.kept
            .push((p, "a symbolic link: gc never follows one".into()));
    };
    let mut folders = vec![];
    for (dir, t) in list(root)? {
        if t.is_symlink() {
            link(dir, out);
            continue;
        }
        if !t.is_dir() {
            continue;
        }
        match dir.file_name().and_then(|n| n.to_str()) {
            Some("vtk" | "failures") => {
                for (sub, t) in list(&dir)? {
                    if t.is_symlink() {
                        link(sub, out);
                    } else if t.is_dir() {
                        folders.push(sub);
                    }
                }
            }
            Some("studies") => {}
            _ => folders.push(dir),
        }
    }
    Ok(folders)
}

/// The key an entry's name begins with (`<key>`, `<key>.partial`, `<key>.lock`, ...).
fn key_of(name: &str) -> Option<&str> {
    let key = name.split('.').next()?;
    is_key(key).then_some(key)
}

/// Whether some live run pins or locks `key` in `folder` now.
fn pinned_now(folder: &Path, key: &str, lease: Lease) -> bool {
    fs::read_dir(folder)
        .into_iter()
        .flatten()
        .flatten()
        .any(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.starts_with(key)
                && (name.ends_with(".lock") || name.contains(lock::PIN))
                && lock::is_live(&e.path(), lease)
        })
}

/// Remove (or with `dry_run` list) every keyed entry under `root` whose key is not in
/// `keep`, copies set aside as corrupt whatever their key, and nothing of a key whose
/// lock is live. Refuses a folder that is not a marked cache.
pub fn collect(
    root: &Path,
    keep: &HashSet<String>,
    dry_run: bool,
    lease: Lease,
) -> Result<Collection, String> {
    match recognise(root).map_err(|e| format!("{}: {e}", root.display()))? {
        Recognition::Marked => {}
        Recognition::Unmarked => {
            return Err(format!(
                "{}: a cache from an older mesoshock, without its {MARKER} marker: run \
                 `mesoshock run` on it once (which marks it), then gc",
                root.display()
            ));
        }
        Recognition::Empty | Recognition::Foreign => {
            return Err(format!(
                "{}: not a mesoshock cache (no {MARKER} marker): gc removes nothing there",
                root.display()
            ));
        }
    }
    let mut out = Collection::default();
    let folders = keyed_folders(root, &mut out)?;
    // Keys some run holds now: their lock or one of their pins in <stage>/ is live.
    // Pins whose run is gone are garbage, whatever their key.
    let mut live = HashSet::new();
    let mut dead_pins = HashSet::new();
    for folder in &folders {
        for e in fs::read_dir(folder).into_iter().flatten().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let Some(key) = key_of(&name) else { continue };
            let mark = name.ends_with(".lock") || name.contains(lock::PIN);
            if mark && lock::is_live(&e.path(), lease) {
                live.insert(key.to_string());
            } else if name.contains(lock::PIN) {
                dead_pins.insert(e.path());
            }
        }
    }
    for folder in &folders {
        let mut entries: Vec<_> = fs::read_dir(folder)
            .map_err(|e| format!("{}: {e}", folder.display()))?
            .flatten()
            .collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            let name = e.file_name().to_string_lossy().into_owned();
            let Some(key) = key_of(&name) else { continue };
            let path = e.path();
            let set_aside = name.contains(".corrupt-");
            if keep.contains(key) && !set_aside && !dead_pins.contains(&path) {
                continue;
            }
            // Looked at again just before removing: a run that pinned the key since
            // the scan above keeps it.
            if live.contains(key) || pinned_now(folder, key, lease) {
                out.kept
                    .push((path, "its key is locked by a run in progress".into()));
                continue;
            }
            let t = e
                .file_type()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            if t.is_symlink() {
                out.kept
                    .push((path, "a symbolic link: gc never follows one".into()));
                continue;
            }
            if !dry_run {
                let r = if t.is_dir() {
                    fs::remove_dir_all(&path)
                } else {
                    fs::remove_file(&path)
                };
                r.map_err(|e| format!("{}: {e}", path.display()))?;
            }
            out.removed.push(path);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::store::Store;

    const A: &str = "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa";
    const B: &str = "bbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbb";

    fn keep(keys: &[&str]) -> HashSet<String> {
        keys.iter().map(|k| k.to_string()).collect()
    }

    #[test]
    fn a_folder_that_is_not_a_cache_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        // Shaped like a content-addressed store of some other program.
        fs::create_dir_all(dir.path().join("blobs").join(A)).unwrap();
        let e = collect(dir.path(), &keep(&[]), false, Lease::default()).unwrap_err();
        assert!(e.contains("not a mesoshock cache"), "{e}");
        assert!(dir.path().join("blobs").join(A).exists());
        let e = collect(
            &dir.path().join("nowhere"),
            &keep(&[]),
            true,
            Lease::default(),
        );
        assert!(e.is_err());
    }

    #[test]
    fn a_symlinked_stage_folder_is_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let elsewhere = tempfile::tempdir().unwrap();
        fs::create_dir_all(elsewhere.path().join(A)).unwrap();
        fs::write(elsewhere.path().join(format!("{B}.json")), "x").unwrap();
        let store = Store::open(&dir.path().join("cache")).unwrap();
        std::os::unix::fs::symlink(elsewhere.path(), store.root().join("impact")).unwrap();
        fs::create_dir_all(store.root().join("vtk")).unwrap();
        std::os::unix::fs::symlink(elsewhere.path(), store.root().join("vtk/impact")).unwrap();
        let c = collect(store.root(), &keep(&[]), false, Lease::default()).unwrap();
        assert!(c.removed.is_empty(), "{:?}", c.removed);
        assert_eq!(c.kept.len(), 2, "{:?}", c.kept);
        assert!(elsewhere.path().join(A).exists());
        assert!(elsewhere.path().join(format!("{B}.json")).exists());
    }

    #[test]
    fn a_key_locked_by_a_run_keeps_its_partial_and_the_rest_goes() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).unwrap();
        let impact = store.root().join("impact");
        fs::create_dir_all(impact.join(format!("{A}.partial"))).unwrap();
        fs::create_dir_all(impact.join(B)).unwrap();
        fs::create_dir_all(impact.join(format!("{B}.corrupt-0"))).unwrap();
        fs::create_dir_all(impact.join("notes")).unwrap();
        let lock = lock::acquire(
            &impact.join(format!("{A}.lock")),
            Lease::default(),
            |_| {},
            |_| {},
        )
        .unwrap();
        let c = collect(store.root(), &keep(&[B]), false, Lease::default()).unwrap();
        assert!(impact.join(format!("{A}.partial")).exists());
        assert!(impact.join(format!("{A}.lock")).exists());
        assert!(impact.join(B).exists());
        assert!(impact.join("notes").exists());
        assert!(!impact.join(format!("{B}.corrupt-0")).exists());
        assert_eq!(c.removed.len(), 1);
        assert_eq!(c.kept.len(), 2, "{:?}", c.kept);
        drop(lock);
        // Once the run has ended, the unused key goes.
        let c = collect(store.root(), &keep(&[B]), false, Lease::default()).unwrap();
        assert_eq!(c.removed, vec![impact.join(format!("{A}.partial"))]);
    }
}
