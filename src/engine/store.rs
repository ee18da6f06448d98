//! The artifact cache on disk (docs/cache.md): root/<stage>/<key>/ holds the
//! output and manifest.json; root/<stage>/<key>.partial/ is the unfinished folder a
//! run works in (checkpoints included) and publishes by one rename; <key>.lock guards
//! it. Reading an artifact re-hashes its output against the manifest, so a truncated
//! or altered file is reported, set aside as <key>.corrupt-N, and recomputed.
//! root/failures/<stage>/<key>.json records a computation of that key that broke down
//! (a stability study's result; see [`Store::record_failure`]).
//!
//! The root holds a marker file, [`MARKER`], written when the store creates the cache,
//! so that `gc` and every writer can tell a mesoshock cache from any other folder and
//! refuse the latter: a folder that is neither empty nor a cache is never written into.
//! Reading needs no write permission: a read-only cache answers every lookup.

use super::key::Key;
use super::stage::Breakdown;
use serde::{Deserialize, Serialize};
use std::fs;
use std::io::{self, Read};
use std::path::{Path, PathBuf};

/// What the manifest records about one artifact. Wall-clock times and the host live
/// here, never in the output file, so equal inputs give byte-equal outputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Stage name.
    pub stage: String,
    /// Cache key.
    pub key: String,
    /// Stage algorithm version.
    pub version: u32,
    /// Canonical parameters (the text that was hashed).
    pub params: String,
    /// Keys of the inputs, in order.
    pub inputs: Vec<String>,
    /// Program version that computed it.
    pub program_version: String,
    /// The git commit the program was built from ("unknown" where it was built outside
    /// a git checkout, or before manifests recorded it).
    #[serde(default = "unknown")]
    pub git_commit: String,
    /// The command line that computed it (empty before manifests recorded it).
    #[serde(default)]
    pub command: Vec<String>,
    /// Output file name inside the artifact folder.
    pub output: String,
    /// blake3 of the output file.
    pub output_blake3: String,
    /// Size of the output file, bytes.
    pub output_bytes: u64,
    /// Start and end of the computation, seconds since the Unix epoch.
    pub started: f64,
    /// End of the computation, seconds since the Unix epoch.
    pub finished: f64,
    /// Host that computed it.
    pub host: String,
}

/// What a manifest says of a provenance it did not record.
fn unknown() -> String {
    "unknown".to_string()
}

/// The state of one key in the cache.
#[derive(Debug)]
pub enum Lookup {
    /// Not there.
    Missing,
    /// There and intact.
    Valid(Box<Manifest>),
    /// There but unusable, and why.
    Corrupt(String),
}

/// The cache rooted at one folder.
#[derive(Clone, Debug)]
pub struct Store {
    root: PathBuf,
}

/// The manifest's file name in an artifact folder.
const MANIFEST: &str = "manifest.json";

/// The file at a cache's root that says it is one.
pub const MARKER: &str = ".mesoshock-cache";

/// The marker's text.
const MARKER_TEXT: &str = "mesoshock artifact cache: stage folders of keyed artifacts; see \
                           `mesoshock gc --help` before removing anything by hand\n";

/// What a folder is, to the store.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recognition {
    /// It does not exist, or holds no folder (only files: a README, what a kill in
    /// [`Store::open`] left): a cache may be made there.
    Empty,
    /// It holds the marker.
    Marked,
    /// No marker, but an artifact folder with a manifest naming its own stage and key:
    /// a cache written before markers existed.
    Unmarked,
    /// Anything else: not ours.
    Foreign,
}

/// Whether `name` is a cache key (64 lowercase hex digits).
pub fn is_key(name: &str) -> bool {
    name.len() == 64
        && name
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

/// What the folder `root` is (symlinks inside are not followed).
pub fn recognise(root: &Path) -> io::Result<Recognition> {
    if root.join(MARKER).is_file() {
        return Ok(Recognition::Marked);
    }
    let entries = match fs::read_dir(root) {
        Ok(e) => e,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Recognition::Empty),
        Err(e) => return Err(e),
    };
    let mut folders = false;
    for entry in entries {
        let entry = entry?;
        let name = entry.file_name();
        if !entry.file_type()?.is_dir() {
            continue;
        }
        folders = true;
        let stage = name.to_string_lossy();
        let Ok(inner) = fs::read_dir(entry.path()) else {
            continue;
        };
        for artifact in inner.flatten() {
            let key = artifact.file_name().to_string_lossy().into_owned();
            if is_key(&key)
                && artifact.file_type().is_ok_and(|t| t.is_dir())
                && read_manifest(&artifact.path()).is_ok_and(|m| m.key == key && m.stage == stage)
            {
                return Ok(Recognition::Unmarked);
            }
        }
    }
    Ok(if !folders {
        Recognition::Empty
    } else {
        Recognition::Foreign
    })
}

/// The manifest of the artifact folder `dir`, unchecked (no hash of the output); an
/// error names the file.
pub fn read_manifest(dir: &Path) -> Result<Manifest, String> {
    let path = dir.join(MANIFEST);
    fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// blake3 of a file and its size.
pub fn hash_file(path: &Path) -> io::Result<(String, u64)> {
    let mut f = fs::File::open(path)?;
    let mut h = blake3::Hasher::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut n = 0u64;
    loop {
        let k = f.read(&mut buf)?;
        if k == 0 {
            break;
        }
        h.update(&buf[..k]);
        n += k as u64;
    }
    Ok((h.finalize().to_hex().to_string(), n))
}

impl Store {
    /// Open the cache at `root` to write into it: created with its marker if the
    /// folder is missing or empty, marked if it is a cache from before markers; a
    /// folder that is something else, or cannot be written, is refused.
    pub fn open(root: &Path) -> io::Result<Self> {
        let recognised = recognise(root)?;
        if recognised == Recognition::Foreign {
            return Err(io::Error::other(format!(
                "not a mesoshock cache (no {MARKER} and no artifacts) but holds folders: \
                 choose an empty or new folder"
            )));
        }
        fs::create_dir_all(root)?;
        // A name of its own per call (two threads of one process may open a new cache
        // at once: a name by process id alone let one remove the other's probe).
        let probe = super::atomic::temporary_beside(&root.join(".write-probe"));
        fs::write(&probe, b"")?;
        fs::remove_file(&probe)?;
        if recognised != Recognition::Marked {
            super::atomic::write(&root.join(MARKER), MARKER_TEXT).map_err(io::Error::other)?;
        }
        Ok(Self {
            root: root.to_path_buf(),
        })
    }

    /// The cache at `root` for reading only: nothing is created or written, so it works
    /// on a read-only cache, and a missing folder is an empty cache.
    pub fn open_read_only(root: &Path) -> Self {
        Self {
            root: root.to_path_buf(),
        }
    }

    /// The cache root.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The stage folder that holds an artifact with this key: one whose <key>/ has a
    /// manifest, else (a corrupt artifact) any that has <key>/. Other folders keyed the
    /// same way, figures/<analysis key>/ among them, hold no manifest, so an intact
    /// artifact always wins over them.
    pub fn stage_holding(&self, key: &Key) -> io::Result<Option<String>> {
        let mut with_key = vec![];
        for entry in fs::read_dir(&self.root)?.filter_map(|e| e.ok()) {
            let dir = entry.path().join(&key.0);
            if dir.is_dir() {
                let name = entry.file_name().to_string_lossy().into_owned();
                if dir.join(MANIFEST).is_file() {
                    return Ok(Some(name));
                }
                with_key.push(name);
            }
        }
        with_key.sort();
        Ok(with_key.into_iter().next())
    }

    /// Every published artifact whose key starts with `prefix`, as (stage, key), sorted:
    /// what a short key names, as git takes a short hash.
    pub fn keys_with_prefix(&self, prefix: &str) -> io::Result<Vec<(String, Key)>> {
        let mut found = vec![];
        for stage in fs::read_dir(&self.root)?.filter_map(|e| e.ok()) {
            if !stage.path().is_dir() {
                continue;
            }
            let name = stage.file_name().to_string_lossy().into_owned();
            for entry in fs::read_dir(stage.path())?.filter_map(|e| e.ok()) {
                let key = entry.file_name().to_string_lossy().into_owned();
                if key.len() == 64
                    && key.starts_with(prefix)
                    && entry.path().join(MANIFEST).is_file()
                {
                    found.push((name.clone(), Key(key)));
                }
            }
        }
        found.sort_by(|a, b| (&a.0, &a.1.0).cmp(&(&b.0, &b.1.0)));
        Ok(found)
    }

    /// The published folder of a key.
    pub fn artifact_dir(&self, stage: &str, key: &Key) -> PathBuf {
        self.root.join(stage).join(&key.0)
    }

    /// The unfinished folder of a key.
    pub fn partial_dir(&self, stage: &str, key: &Key) -> PathBuf {
        self.root.join(stage).join(format!("{}.partial", key.0))
    }

    /// The lock file of a key.
    pub fn lock_path(&self, stage: &str, key: &Key) -> PathBuf {
        self.root.join(stage).join(format!("{}.lock", key.0))
    }

    /// Find a key and check it: manifest readable and matching, output hash equal.
    pub fn lookup(&self, stage: &str, key: &Key) -> Lookup {
        let dir = self.artifact_dir(stage, key);
        if !dir.exists() {
            return Lookup::Missing;
        }
        let manifest_path = dir.join(MANIFEST);
        let manifest = match read_manifest(&dir) {
            Ok(m) => m,
            Err(e) => return Lookup::Corrupt(e),
        };
        if manifest.key != key.0 || manifest.stage != stage {
            return Lookup::Corrupt(format!(
                "{}: manifest names {} {}",
                manifest_path.display(),
                manifest.stage,
                manifest.key
            ));
        }
        let output = dir.join(&manifest.output);
        match hash_file(&output) {
            Ok((hash, bytes))
                if hash == manifest.output_blake3 && bytes == manifest.output_bytes =>
            {
                Lookup::Valid(Box::new(manifest))
            }
            Ok((_, bytes)) => Lookup::Corrupt(format!(
                "{}: checksum mismatch ({bytes} bytes, manifest says {})",
                output.display(),
                manifest.output_bytes
            )),
            Err(e) => Lookup::Corrupt(format!("{}: {e}", output.display())),
        }
    }

    /// For a stage whose current key is missing: the parameters (top-level fields of
    /// the canonical text `current`) that differ from the most recently computed
    /// artifact of the same stage; `[]` when only an input changed. None if the stage
    /// has never been computed.
    pub fn changed_since_latest(&self, stage: &str, current: &str) -> Option<Vec<String>> {
        let mut latest: Option<Manifest> = None;
        for entry in fs::read_dir(self.root.join(stage)).ok()?.flatten() {
            let Ok(m) = read_manifest(&entry.path()) else {
                continue;
            };
            if latest.as_ref().is_none_or(|l| m.finished > l.finished) {
                latest = Some(m);
            }
        }
        let old: serde_json::Value = serde_json::from_str(&latest?.params).ok()?;
        let new: serde_json::Value = serde_json::from_str(current).ok()?;
        let (Some(old), Some(new)) = (old.as_object(), new.as_object()) else {
            return Some(vec![]);
        };
        let mut changed: Vec<String> = new
            .iter()
            .filter(|(k, v)| old.get(*k) != Some(*v))
            .map(|(k, v)| match old.get(k) {
                Some(o) => format!("{k}: {o} -> {v}"),
                None => format!("{k}: new"),
            })
            .collect();
        changed.extend(
            old.keys()
                .filter(|k| !new.contains_key(*k))
                .map(|k| format!("{k}: removed")),
        );
        Some(changed)
    }

    /// Move an artifact aside as <key>.<label>-N (a corrupt one is never deleted: a
    /// person may want to look at it).
    pub fn set_aside(&self, stage: &str, key: &Key, label: &str) -> io::Result<PathBuf> {
        let dir = self.artifact_dir(stage, key);
        for n in 0.. {
            let aside = self.root.join(stage).join(format!("{}.{label}-{n}", key.0));
            if !aside.exists() {
                fs::rename(&dir, &aside)?;
                return Ok(aside);
            }
        }
        unreachable!("some free name exists")
    }

    /// Write the manifest into the unfinished folder and publish it with one rename.
    /// If another run published the key first, keep its result.
    pub fn publish(&self, stage: &str, key: &Key, manifest: &Manifest) -> io::Result<PathBuf> {
        let partial = self.partial_dir(stage, key);
        let text = serde_json::to_string_pretty(manifest).map_err(io::Error::other)?;
        let tmp = partial.join("manifest.json.tmp");
        fs::write(&tmp, text)?;
        fs::File::open(&tmp)?.sync_all()?;
        fs::rename(&tmp, partial.join(MANIFEST))?;
        let dir = self.artifact_dir(stage, key);
        if dir.exists() {
            fs::remove_dir_all(&partial)?;
            return Ok(dir);
        }
        fs::rename(&partial, &dir)?;
        Ok(dir)
    }

    /// Where a breakdown of `stage` at `key` is recorded.
    pub fn failure_path(&self, stage: &str, key: &Key) -> PathBuf {
        self.root
            .join("failures")
            .join(stage)
            .join(format!("{}.json", key.0))
    }

    /// Record that computing `stage` at `key` broke down, so that a study reads the
    /// outcome back instead of computing it again (the key hashes everything the
    /// computation depends on, so a changed parameter or stage version is a new key
    /// and is computed afresh). Written to a temporary file and renamed into place.
    pub fn record_failure(&self, stage: &str, key: &Key, b: &Breakdown) -> io::Result<PathBuf> {
        let path = self.failure_path(stage, key);
        let dir = path.parent().expect("under the root");
        fs::create_dir_all(dir)?;
        let record = FailureRecord {
            stage: stage.to_string(),
            key: key.0.clone(),
            breakdown: b.clone(),
        };
        let tmp = dir.join(format!("{}.json.tmp-{}", key.0, std::process::id()));
        fs::write(
            &tmp,
            serde_json::to_string_pretty(&record).map_err(io::Error::other)?,
        )?;
        fs::rename(&tmp, &path)?;
        Ok(path)
    }

    /// The recorded breakdown of `stage` at `key`, if there is a readable record for
    /// that very key (an unreadable one counts as none, so it is computed again).
    pub fn recorded_failure(&self, stage: &str, key: &Key) -> Option<Breakdown> {
        let text = fs::read_to_string(self.failure_path(stage, key)).ok()?;
        let r: FailureRecord = serde_json::from_str(&text).ok()?;
        (r.stage == stage && r.key == key.0).then_some(r.breakdown)
    }
}

/// A failure record as written: which stage and key, and the breakdown.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct FailureRecord {
    stage: String,
    key: String,
    #[serde(flatten)]
    breakdown: Breakdown,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A short key names the published artifacts whose keys start with it, in any
    /// stage; unfinished folders and other names are not keys.
    #[test]
    fn short_keys_name_the_published_keys_they_start() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(&dir.path().join("cache")).unwrap();
        let publish = |stage: &str, key: &str| {
            let d = store.root.join(stage).join(key);
            fs::create_dir_all(&d).unwrap();
            fs::write(d.join(MANIFEST), b"{}").unwrap();
        };
        let (a, b, c) = ("ab12".repeat(16), "ab13".repeat(16), "cd".repeat(32));
        publish("impact", &a);
        publish("relax", &b);
        publish("impact", &c);
        fs::create_dir_all(
            store
                .root
                .join("impact")
                .join(format!("{}.partial", "ab".repeat(32))),
        )
        .unwrap();
        let names = |prefix: &str| -> Vec<(String, String)> {
            store
                .keys_with_prefix(prefix)
                .unwrap()
                .into_iter()
                .map(|(s, k)| (s, k.0))
                .collect()
        };
        assert_eq!(
            names("ab1"),
            [
                ("impact".to_string(), a.clone()),
                ("relax".to_string(), b.clone())
            ]
        );
        assert_eq!(names("ab12"), [("impact".to_string(), a.clone())]);
        assert_eq!(names(&c), [("impact".to_string(), c.clone())]);
        assert!(names("ef").is_empty());
    }

    #[test]
    fn folders_are_recognised_for_what_they_are() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("cache");
        assert_eq!(recognise(&root).unwrap(), Recognition::Empty);
        // What a kill inside open() leaves is still an empty folder.
        fs::create_dir_all(&root).unwrap();
        fs::write(root.join(".write-probe-123"), b"").unwrap();
        fs::write(root.join(format!("{MARKER}.tmp-123")), b"").unwrap();
        assert_eq!(recognise(&root).unwrap(), Recognition::Empty);
        Store::open(&root).unwrap();
        assert_eq!(recognise(&root).unwrap(), Recognition::Marked);
        // Someone else's folder is refused, and nothing is written into it.
        let other = dir.path().join("photos");
        fs::create_dir_all(other.join("2026")).unwrap();
        assert_eq!(recognise(&other).unwrap(), Recognition::Foreign);
        assert!(Store::open(&other).is_err());
        assert!(!other.join(MARKER).exists());
        // A cache from before markers is adopted.
        let old = dir.path().join("old");
        let key = "c".repeat(64);
        fs::create_dir_all(old.join("impact").join(&key)).unwrap();
        let m = Manifest {
            stage: "impact".into(),
            key: key.clone(),
            version: 1,
            params: "{}".into(),
            inputs: vec![],
            program_version: "0".into(),
            git_commit: unknown(),
            command: vec![],
            output: "output.nc".into(),
            output_blake3: String::new(),
            output_bytes: 0,
            started: 0.0,
            finished: 0.0,
            host: "h".into(),
        };
        fs::write(
            old.join("impact").join(&key).join(MANIFEST),
            serde_json::to_string(&m).unwrap(),
        )
        .unwrap();
        assert_eq!(recognise(&old).unwrap(), Recognition::Unmarked);
        Store::open(&old).unwrap();
        assert_eq!(recognise(&old).unwrap(), Recognition::Marked);
    }
}
