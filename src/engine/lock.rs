//! One lock file per key, so two runs never compute the same artifact at once, and a
//! lock that cannot hang a later run.
//!
//! - Whole before it counts: the holder writes its identity (process, host, since when)
//!   to a temporary file, syncs it, and links it into place; a lock file is never seen
//!   half-written, and two runs cannot both create it (link fails on an existing name,
//!   on local and network filesystems alike).
//! - Held by the process: the holder keeps an OS lock (flock) on the file for as long
//!   as it lives, so on this host a lock whose flock is free has no owner, whatever its
//!   text says (a dead process, a reused pid, an empty or foreign file), and is taken
//!   over at once.
//! - Leased: the holder renews the file's modification time every sixth of the lease.
//!   A waiter that sees a lock unchanged for a whole lease by its own clock (a holder on
//!   another host whose job died, where neither pid nor flock can be trusted) takes it
//!   over. Clocks of other hosts never enter: only whether the file changed.
//! - Taken over safely: the stale file is renamed aside and kept only if it is the very
//!   file judged stale (same inode); a lock created meanwhile by another run is put back.
//! - While waiting, the waiter hears every few seconds who holds the lock, since when
//!   and how long ago it was renewed.

use serde::{Deserialize, Serialize};
use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// The environment variable that sets the lease in seconds (default
/// [`Lease::DEFAULT_SECONDS`]).
pub const LEASE_VARIABLE: &str = "MESOSHOCK_LOCK_LEASE";

/// The longest a waiter stays silent between two reports.
const REPORT_AT_MOST: Duration = Duration::from_secs(60);

/// How long a lock may go unrenewed before a waiter on any host takes it over, and how
/// often a waiter says whom it waits for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lease {
    /// A lock unchanged this long is the lock of a holder that is gone.
    pub duration: Duration,
    /// How soon a waiter reports again after its first report (the interval then
    /// doubles, up to a minute).
    pub report_every: Duration,
}

impl Lease {
    /// The default lease: long enough that a busy shared filesystem never makes a live
    /// holder look silent (it renews every 10 s), short enough that a dead job on
    /// another host costs a minute.
    pub const DEFAULT_SECONDS: f64 = 60.0;

    /// The lease of `MESOSHOCK_LOCK_LEASE` (seconds), else the default; an unreadable
    /// value is an error naming the variable.
    pub fn from_env() -> Result<Self, String> {
        let seconds = match std::env::var(LEASE_VARIABLE) {
            Err(_) => Self::DEFAULT_SECONDS,
            Ok(text) => match text.trim().parse::<f64>() {
                Ok(s) if s.is_finite() && (0.5..=86_400.0).contains(&s) => s,
                _ => {
                    return Err(format!(
                        "{LEASE_VARIABLE}={text}: give the lock lease in seconds, 0.5 to 86400"
                    ));
                }
            },
        };
        Ok(Self::seconds(seconds))
    }

    /// A lease of `s` seconds, reported every 5 s (or every lease if shorter).
    pub fn seconds(s: f64) -> Self {
        let duration = Duration::from_secs_f64(s);
        Self {
            duration,
            report_every: duration.min(Duration::from_secs(5)),
        }
    }

    /// How often the holder renews.
    fn renew_every(&self) -> Duration {
        self.duration / 6
    }
}

impl Default for Lease {
    fn default() -> Self {
        Self::seconds(Self::DEFAULT_SECONDS)
    }
}

/// Who holds a lock, as its file says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Holder {
    /// Process id.
    pub pid: u32,
    /// Host name.
    pub host: String,
    /// When it took the lock, seconds since the Unix epoch (0 when unknown).
    #[serde(default)]
    pub since: f64,
    /// The Slurm job it runs in, if it does ("1234_5" for task 5 of array 1234).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub job: Option<String>,
}

/// The Slurm job this process runs in, from the variables Slurm sets in a job.
fn this_job() -> Option<String> {
    let var = |n: &str| std::env::var(n).ok().filter(|v| !v.is_empty());
    match (var("SLURM_ARRAY_JOB_ID"), var("SLURM_ARRAY_TASK_ID")) {
        (Some(array), Some(task)) => Some(format!("{array}_{task}")),
        _ => var("SLURM_JOB_ID"),
    }
}

impl std::fmt::Display for Holder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "process {} on {}", self.pid, self.host)?;
        match &self.job {
            Some(job) => write!(f, " (Slurm job {job})"),
            None => Ok(()),
        }
    }
}

/// What a waiter is told every few seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct Waiting {
    /// The holder, if the lock file says (None: an empty or foreign file).
    pub holder: Option<Holder>,
    /// Seconds since the holder took the lock, by the holder's clock and ours.
    pub held_for: Option<f64>,
    /// Seconds this waiter has seen the lock unchanged (unrenewed).
    pub silent_for: f64,
    /// The lease, seconds.
    pub lease: f64,
}

impl std::fmt::Display for Waiting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.holder {
            Some(h) => write!(f, "{h}")?,
            None => write!(f, "an unknown holder")?,
        }
        if let Some(s) = self.held_for {
            write!(f, ", holding it for {s:.0} s")?;
        }
        write!(
            f,
            ", last renewed {:.0} s ago (taken over after {:.0} s unrenewed)",
            self.silent_for, self.lease
        )
    }
}

/// This machine's host name.
pub fn host_name() -> String {
    fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| fs::read_to_string("/etc/hostname"))
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown-host".into())
}

fn epoch_seconds(t: SystemTime) -> f64 {
    t.duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The holder a lock file's text names: the JSON this module writes, or the older
/// "pid host" line; None for anything else (empty, foreign, cut short).
fn parse_holder(text: &str) -> Option<Holder> {
    if let Ok(h) = serde_json::from_str::<Holder>(text.trim()) {
        return Some(h);
    }
    let mut it = text.split_whitespace();
    let pid = it.next()?.parse().ok()?;
    let host = it.next()?.to_string();
    it.next().is_none().then_some(Holder {
        pid,
        host,
        since: 0.0,
        job: None,
    })
}

/// The lock file's text, at most 4 kB of it (a foreign file may be anything).
fn read_text(file: &mut File) -> String {
    let mut buf = Vec::new();
    let _ = file.take(4096).read_to_end(&mut buf);
    String::from_utf8_lossy(&buf).into_owned()
}

/// What identifies one version of a lock file: a renewal or a replacement changes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Seen {
    ino: u64,
    mtime: (i64, i64),
    len: u64,
}

fn seen(meta: &fs::Metadata) -> Seen {
    Seen {
        ino: meta.ino(),
        mtime: (meta.mtime(), meta.mtime_nsec()),
        len: meta.len(),
    }
}

fn inode(path: &Path) -> Option<u64> {
    fs::symlink_metadata(path).ok().map(|m| m.ino())
}

/// Whether nobody holds the OS lock of `file` (it is then ours until `file` closes).
fn flock_free(file: &File) -> bool {
    match file.try_lock() {
        Ok(()) => true,
        Err(fs::TryLockError::WouldBlock) => false,
        // A filesystem without flock tells nothing: rely on the lease.
        Err(fs::TryLockError::Error(_)) => false,
    }
}

/// A held lock; dropping it stops the renewals and removes the file.
#[derive(Debug)]
pub struct KeyLock {
    path: PathBuf,
    ino: u64,
    /// Holds the flock for as long as the lock is held.
    _file: File,
    stop: Option<mpsc::Sender<()>>,
    renewer: Option<JoinHandle<()>>,
    lost: Arc<AtomicBool>,
}

impl KeyLock {
    /// Whether another run took the lock over while we held it (we were silent past
    /// the lease, or someone removed the file): what we computed since must not be
    /// published as if we had held it throughout.
    pub fn lost(&self) -> bool {
        self.lost.load(Ordering::SeqCst) || inode(&self.path) != Some(self.ino)
    }
}

impl Drop for KeyLock {
    fn drop(&mut self) {
        drop(self.stop.take());
        if let Some(t) = self.renewer.take() {
            let _ = t.join();
        }
        if inode(&self.path) == Some(self.ino) {
            let _ = fs::remove_file(&self.path);
        }
    }
}

fn unique_token() -> String {
    let nanos = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let n = {
        static COUNT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        COUNT.fetch_add(1, Ordering::SeqCst)
    };
    format!("{}-{nanos:x}-{n}", std::process::id())
}

/// Create the lock at `path` for `me`, whole, or None if it exists.
fn try_create(path: &Path, me: &Holder, lease: Lease) -> io::Result<Option<KeyLock>> {
    let name = path
        .file_name()
        .map_or_else(|| "lock".to_string(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", unique_token()));
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create_new(true)
        .open(&tmp)?;
    let written = (|| {
        let _ = file.try_lock();
        writeln!(
            file,
            "{}",
            serde_json::to_string(me).map_err(io::Error::other)?
        )?;
        file.sync_all()?;
        fs::hard_link(&tmp, path)
    })();
    let _ = fs::remove_file(&tmp);
    match written {
        Ok(()) => {}
        Err(e) if e.kind() == io::ErrorKind::AlreadyExists => return Ok(None),
        Err(e) => return Err(e),
    }
    let ino = file.metadata()?.ino();
    let lost = Arc::new(AtomicBool::new(false));
    let (stop, stopped) = mpsc::channel::<()>();
    let renewer = {
        let file = file.try_clone()?;
        let path = path.to_path_buf();
        let lost = lost.clone();
        let every = lease.renew_every();
        std::thread::Builder::new()
            .name("lock-lease".into())
            .spawn(move || {
                while let Err(RecvTimeoutError::Timeout) = stopped.recv_timeout(every) {
                    if inode(&path) != Some(ino) {
                        lost.store(true, Ordering::SeqCst);
                        return;
                    }
                    let _ = file.set_modified(SystemTime::now());
                }
            })?
    };
    Ok(Some(KeyLock {
        path: path.to_path_buf(),
        ino,
        _file: file,
        stop: Some(stop),
        renewer: Some(renewer),
        lost,
    }))
}

/// Remove the stale lock file `ino` at `path`, and only that one: a lock another run
/// created meanwhile is put back.
fn take_over(path: &Path, ino: u64) -> io::Result<()> {
    if inode(path) != Some(ino) {
        return Ok(());
    }
    let aside = path.with_file_name(format!(
        ".{}.stale-{}",
        path.file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
        unique_token()
    ));
    match fs::rename(path, &aside) {
        Ok(()) => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e),
    }
    if inode(&aside) != Some(ino) {
        // Not the file we judged: a fresh lock. Put it back (if yet another lock
        // exists by now, that one stands and this one's holder finds itself lost).
        let _ = fs::hard_link(&aside, path);
    }
    fs::remove_file(&aside)
}

/// Why a lock found at a path is stale, if it is.
fn stale_reason(
    holder: &Option<Holder>,
    free: bool,
    silent: Duration,
    lease: Lease,
    here: &str,
) -> Option<String> {
    match holder {
        _ if silent >= lease.duration => Some(format!(
            "unrenewed for {:.0} s, past its lease",
            silent.as_secs_f64()
        )),
        None if free => Some("it names no holder and nobody holds it".into()),
        Some(h) if free && h.host == here => Some(format!("{h} no longer holds it")),
        _ => None,
    }
}

/// Take the lock at `path`, waiting while a live holder has it. A lock whose holder is
/// gone (on this host: its flock is free; on any host: unrenewed for a whole lease) is
/// taken over. `waiting` hears whom we wait for when the wait starts, `lease.report_every`
/// later, and then at intervals that double up to a minute (a wait of hours on a long
/// stage says so a few dozen times, not thousands); `taking_over` hears why a stale
/// lock was taken over.
pub fn acquire(
    path: &Path,
    lease: Lease,
    mut waiting: impl FnMut(&Waiting),
    mut taking_over: impl FnMut(&str),
) -> io::Result<KeyLock> {
    let here = host_name();
    let me = Holder {
        pid: std::process::id(),
        host: here.clone(),
        since: epoch_seconds(SystemTime::now()),
        job: this_job(),
    };
    let mut last: Option<(Seen, Instant)> = None;
    let mut next_report = Instant::now();
    let mut report_every = lease.report_every;
    loop {
        let mut me = me.clone();
        me.since = epoch_seconds(SystemTime::now());
        if let Some(lock) = try_create(path, &me, lease)? {
            return Ok(lock);
        }
        let mut file = match File::open(path) {
            Ok(f) => f,
            Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
            Err(e) => return Err(e),
        };
        let meta = file.metadata()?;
        let now_seen = seen(&meta);
        let unchanged_since = match last {
            Some((s, t)) if s == now_seen => t,
            _ => Instant::now(),
        };
        last = Some((now_seen, unchanged_since));
        let holder = parse_holder(&read_text(&mut file));
        let free = flock_free(&file);
        let silent = unchanged_since.elapsed();
        if let Some(why) = stale_reason(&holder, free, silent, lease, &here) {
            let who = holder
                .as_ref()
                .map_or_else(|| "with no holder".to_string(), |h| format!("of {h}"));
            taking_over(&format!("taking over the lock {who}: {why}"));
            take_over(path, now_seen.ino)?;
            last = None;
            continue;
        }
        drop(file);
        if Instant::now() >= next_report {
            let now = epoch_seconds(SystemTime::now());
            waiting(&Waiting {
                held_for: holder
                    .as_ref()
                    .filter(|h| h.since > 0.0)
                    .map(|h| (now - h.since).max(0.0)),
                holder,
                silent_for: silent.as_secs_f64(),
                lease: lease.duration.as_secs_f64(),
            });
            next_report = Instant::now() + report_every;
            report_every = (report_every * 2).min(REPORT_AT_MOST.max(lease.report_every));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The mark in the name of a pin: `<key>.in-use-<token>`.
pub const PIN: &str = ".in-use-";

/// Pin key `key` in the folder `dir` for as long as the returned lock lives: a shared
/// mark (any number of runs may pin one key) that says a run is reading or computing
/// it, held and renewed like a lock, so that `gc` leaves the key alone.
pub fn pin(dir: &Path, key: &str, lease: Lease) -> io::Result<KeyLock> {
    let me = Holder {
        pid: std::process::id(),
        host: host_name(),
        since: epoch_seconds(SystemTime::now()),
        job: this_job(),
    };
    let path = dir.join(format!("{key}{PIN}{}", unique_token()));
    try_create(&path, &me, lease)?
        .ok_or_else(|| io::Error::other(format!("{}: a pin of that name exists", path.display())))
}

/// Whether the lock at `path` has a live holder, judged at one glance (for `gc`, which
/// does not wait): on this host, whether its flock is held; from another host, whether
/// it was renewed within the lease by the file's time.
pub fn is_live(path: &Path, lease: Lease) -> bool {
    live_holder(path, lease).is_some()
}

/// The live holder of the lock at `path`, judged as [`is_live`] does: None if nobody
/// holds it, Some(None) if somebody does whose file names nobody.
pub fn live_holder(path: &Path, lease: Lease) -> Option<Option<Holder>> {
    let mut file = File::open(path).ok()?;
    let holder = parse_holder(&read_text(&mut file));
    let free = flock_free(&file);
    let age = file
        .metadata()
        .ok()
        .and_then(|m| m.modified().ok())
        .and_then(|t| SystemTime::now().duration_since(t).ok())
        .unwrap_or_default();
    stale_reason(&holder, free, age, lease, &host_name())
        .is_none()
        .then_some(holder)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::mpsc::channel;

    fn quick() -> Lease {
        Lease {
            duration: Duration::from_millis(900),
            report_every: Duration::from_millis(100),
        }
    }

    fn take(path: &Path, lease: Lease) -> KeyLock {
        acquire(path, lease, |_| {}, |_| {}).unwrap()
    }

    /// In a thread, with a deadline: a lock that is never taken fails the test rather
    /// than hanging it.
    fn take_within(path: &Path, lease: Lease, limit: Duration) -> (KeyLock, Vec<String>) {
        let (tx, rx) = channel();
        let p = path.to_path_buf();
        std::thread::spawn(move || {
            let mut said = vec![];
            let lock = acquire(&p, lease, |_| {}, |why| said.push(why.to_string())).unwrap();
            let _ = tx.send((lock, said));
        });
        rx.recv_timeout(limit)
            .unwrap_or_else(|_| panic!("no lock within {limit:?}: it hangs"))
    }

    #[test]
    fn a_lock_file_is_whole_and_released() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("k.lock");
        let lock = take(&path, Lease::default());
        let h = parse_holder(&fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(h.pid, std::process::id());
        assert_eq!(h.host, host_name());
        assert!(h.since > 1.7e9, "{h:?}");
        assert!(is_live(&path, Lease::default()));
        assert!(!lock.lost());
        drop(lock);
        assert!(!path.exists());
        // No temporary file is left beside it.
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    /// A lock killed between its creation and its text (the old protocol's failure), an
    /// empty one, garbage, a dead pid, a live pid that is not ours: nobody holds its
    /// flock, so it is taken over at once.
    #[test]
    fn a_lock_nobody_holds_is_taken_over_at_once() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("k.lock");
        let texts = [
            String::new(),
            "\u{0}\u{1}garbage that is not a holder".into(),
            format!("4194303 {}\n", host_name()),
            format!("1 {}\n", host_name()),
            format!("{{\"pid\":1,\"host\":\"{}\",\"since\":1.0}}\n", host_name()),
        ];
        for text in texts {
            fs::write(&path, &text).unwrap();
            let lease = Lease::seconds(3600.0);
            let (lock, said) = take_within(&path, lease, Duration::from_secs(5));
            assert_eq!(said.len(), 1, "{text:?}: {said:?}");
            drop(lock);
        }
    }

    /// A live holder is waited for, with reports, until it lets go.
    #[test]
    fn a_held_lock_is_waited_for_and_reported() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("k.lock");
        let held = take(&path, quick());
        let (tx, rx) = channel();
        let p = path.clone();
        // Once the holder lets go, a waiter that opened the file just before it was
        // removed finds it unheld and takes it over: right, and not a takeover of a
        // live lock.
        let released = Arc::new(AtomicBool::new(false));
        let let_go = released.clone();
        let waiter = std::thread::spawn(move || {
            let mut reports = vec![];
            // The waiter's lease is the holder's: only the renewals keep it waiting.
            let lock = acquire(
                &p,
                quick(),
                |w| reports.push(w.clone()),
                |why| {
                    assert!(
                        let_go.load(Ordering::SeqCst),
                        "took over a live lock: {why}"
                    )
                },
            )
            .unwrap();
            tx.send(()).unwrap();
            (lock, reports)
        });
        // Longer than the holder's lease: it renews, so it is never silent.
        assert!(rx.recv_timeout(Duration::from_millis(2500)).is_err());
        released.store(true, Ordering::SeqCst);
        drop(held);
        let (lock, reports) = waiter.join().unwrap();
        assert!(!lock.lost());
        let first = &reports[0];
        assert_eq!(first.holder.as_ref().unwrap().pid, std::process::id());
        assert!(first.held_for.is_some());
        // Reported at once and 0.1, 0.3, 0.7 and 1.5 s later (the interval doubles) in
        // the 2.5 s wait, never as silent past the lease.
        assert!((4..=6).contains(&reports.len()), "{reports:?}");
        assert!(reports.iter().all(|w| w.silent_for < 0.9), "{reports:?}");
        assert!(first.to_string().contains("holding it for"), "{first}");
    }

    /// A holder on another host is trusted while its lock changes, and taken over once
    /// it has gone a whole lease unrenewed.
    #[test]
    fn another_hosts_lock_is_taken_over_only_past_its_lease() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("k.lock");
        let text = "{\"pid\":77,\"host\":\"node-elsewhere\",\"since\":1.0}\n";
        // Renewed by a stand-in for the other host's process.
        fs::write(&path, text).unwrap();
        let done = Arc::new(AtomicBool::new(false));
        let renewing = {
            let (path, done) = (path.clone(), done.clone());
            std::thread::spawn(move || {
                while !done.load(Ordering::SeqCst) {
                    let f = OpenOptions::new().write(true).open(&path).unwrap();
                    f.set_modified(SystemTime::now()).unwrap();
                    std::thread::sleep(Duration::from_millis(100));
                }
            })
        };
        assert!(is_live(&path, quick()));
        let (tx, rx) = channel();
        let p = path.clone();
        let waiter = std::thread::spawn(move || {
            let mut said = vec![];
            let lock = acquire(&p, quick(), |_| {}, |why| said.push(why.to_string())).unwrap();
            tx.send(()).unwrap();
            (lock, said)
        });
        assert!(
            rx.recv_timeout(Duration::from_millis(3000)).is_err(),
            "a renewed lock of another host was taken over"
        );
        // The other host's job dies: its lock stops changing.
        done.store(true, Ordering::SeqCst);
        renewing.join().unwrap();
        rx.recv_timeout(Duration::from_secs(5))
            .expect("an unrenewed lock is taken over after its lease");
        let (lock, said) = waiter.join().unwrap();
        assert!(said[0].contains("past its lease"), "{said:?}");
        assert!(said[0].contains("node-elsewhere"), "{said:?}");
        drop(lock);
    }

    /// Many runs at once on one lock: exactly one holds it at any moment.
    #[test]
    fn one_holder_at_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("k.lock");
        fs::write(&path, "").unwrap(); // a stale start, taken over by the first
        let inside = Arc::new(std::sync::atomic::AtomicUsize::new(0));
        let threads: Vec<_> = (0..6)
            .map(|_| {
                let (p, inside) = (path.clone(), inside.clone());
                std::thread::spawn(move || {
                    for _ in 0..5 {
                        let lock = take(&p, Lease::seconds(3600.0));
                        assert_eq!(inside.fetch_add(1, Ordering::SeqCst), 0, "two holders");
                        std::thread::sleep(Duration::from_millis(5));
                        inside.fetch_sub(1, Ordering::SeqCst);
                        assert!(!lock.lost());
                        drop(lock);
                    }
                })
            })
            .collect();
        for t in threads {
            t.join().unwrap();
        }
        assert!(!path.exists());
    }

    #[test]
    fn a_holder_whose_lock_was_removed_knows_it_lost_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("k.lock");
        let lock = take(&path, quick());
        fs::remove_file(&path).unwrap();
        let other = take(&path, quick());
        assert!(lock.lost());
        drop(lock);
        // The old holder's release leaves the new holder's file alone.
        assert!(path.exists());
        assert!(!other.lost());
    }

    #[test]
    fn holders_parse_in_both_formats_and_nothing_else() {
        let h = parse_holder("12 node1\n").unwrap();
        assert_eq!((h.pid, h.host.as_str()), (12, "node1"));
        assert!(parse_holder("").is_none());
        assert!(parse_holder("12").is_none());
        assert!(parse_holder("root:x:0:0:root:/root:/bin/bash").is_none());
        assert!(parse_holder("12 node1 extra").is_none());
    }

    #[test]
    fn the_default_lease_is_renewed_every_ten_seconds() {
        assert_eq!(Lease::default().duration, Duration::from_secs(60));
        assert_eq!(Lease::default().renew_every(), Duration::from_secs(10));
        assert_eq!(Lease::default().report_every, Duration::from_secs(5));
    }
}
