//! A real single-node Slurm for the tests: munged (started if it is not running),
//! slurmctld and slurmd on this host, with a slurm.conf written into a temporary
//! folder and ports of this test process's own. Debian's slurm-wlm and munge must be
//! installed (.ci/setup does it); if they are not, or the daemons do not come up, the
//! test fails with the reason. Dropping it stops both daemons.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// A running Slurm cluster of one node.
pub struct LocalSlurm {
    /// Holds the configuration, the daemons' state, logs and pid files.
    dir: tempfile::TempDir,
}

fn run(cmd: &mut Command) -> Output {
    cmd.output()
        .unwrap_or_else(|e| panic!("{cmd:?}: {e} (.ci/setup installs slurm-wlm and munge)"))
}

fn munge_works() -> bool {
    Command::new("sh")
        .args(["-c", "munge -n | unmunge"])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Start munged as Debian's munge user, as it must run without systemd (see
/// ../shared/slurm-local.md).
fn start_munge() {
    let script = "mkdir -p /run/munge && \
                  chown -R munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge && \
                  su -s /bin/sh munge -c 'munged --force'";
    let o = run(Command::new("sh").args(["-c", script]));
    assert!(
        o.status.success(),
        "munged did not start: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let deadline = Instant::now() + Duration::from_secs(10);
    while !munge_works() {
        assert!(
            Instant::now() < deadline,
            "munge -n | unmunge keeps failing"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

impl LocalSlurm {
    /// Bring it up; panics with the reason if it cannot.
    pub fn start() -> Self {
        for program in [
            "munged",
            "slurmctld",
            "slurmd",
            "sbatch",
            "squeue",
            "scancel",
        ] {
            let found = ["/usr/sbin", "/usr/bin"]
                .iter()
                .any(|d| Path::new(d).join(program).is_file());
            assert!(
                found,
                "{program} is not installed: .ci/setup installs Debian's slurm-wlm and munge"
            );
        }
        if !munge_works() {
            start_munge();
        }
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().display().to_string();
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .unwrap()
            .trim()
            .to_string();
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        // Ports of this process's own, so two test runs never meet.
        let port = 20_000 + 2 * (std::process::id() % 10_000);
        for sub in ["state", "spool"] {
            std::fs::create_dir_all(dir.path().join(sub)).unwrap();
        }
        let conf = format!(
            "ClusterName=mesoshock-test\n\
             SlurmctldHost={host}(127.0.0.1)\n\
             SlurmctldPort={port}\n\
             SlurmdPort={}\n\
             SlurmUser=root\n\
             SlurmdUser=root\n\
             AuthType=auth/munge\n\
             StateSaveLocation={d}/state\n\
             SlurmdSpoolDir={d}/spool\n\
             SlurmctldPidFile={d}/slurmctld.pid\n\
             SlurmdPidFile={d}/slurmd.pid\n\
             SlurmctldLogFile={d}/slurmctld.log\n\
             SlurmdLogFile={d}/slurmd.log\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_Core\n\
             ReturnToService=2\n\
             MpiDefault=none\n\
             NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN\n\
             PartitionName=test Nodes={host} Default=YES State=UP MaxTime=INFINITE\n",
            port + 1
        );
        std::fs::write(dir.path().join("slurm.conf"), conf).unwrap();
        let slurm = Self { dir };
        for daemon in ["slurmctld", "slurmd"] {
            let o = run(&mut slurm.command(daemon));
            assert!(
                o.status.success(),
                "{daemon} did not start: {}{}",
                String::from_utf8_lossy(&o.stderr),
                slurm.log(daemon)
            );
        }
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            let o = run(slurm.command("sinfo").args(["-h", "-o", "%t"]));
            let state = String::from_utf8_lossy(&o.stdout).trim().to_string();
            if state == "idle" {
                break;
            }
            assert!(
                Instant::now() < deadline,
                "the node is '{state}', not idle, a minute after the start:\n{}\n{}",
                slurm.log("slurmctld"),
                slurm.log("slurmd")
            );
            std::thread::sleep(Duration::from_millis(200));
        }
        slurm
    }

    /// The configuration every Slurm command of this cluster is given.
    pub fn conf(&self) -> PathBuf {
        self.dir.path().join("slurm.conf")
    }

    /// `program` set to this cluster.
    pub fn command(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", self.conf());
        c
    }

    /// The job ids still queued or running.
    pub fn queued(&self) -> Vec<String> {
        let o = run(self.command("squeue").args(["-h", "-o", "%i"]));
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .map(|l| l.trim().to_string())
            .filter(|l| !l.is_empty())
            .collect()
    }

    /// Wait until no job is queued or running.
    pub fn wait_until_idle(&self, limit: Duration) {
        let deadline = Instant::now() + limit;
        loop {
            let q = self.queued();
            if q.is_empty() {
                return;
            }
            assert!(Instant::now() < deadline, "jobs still queued: {q:?}");
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    fn log(&self, daemon: &str) -> String {
        std::fs::read_to_string(self.dir.path().join(format!("{daemon}.log"))).unwrap_or_default()
    }
}

impl Drop for LocalSlurm {
    fn drop(&mut self) {
        let _ = self
            .command("scancel")
            .args(["--full", "-u", "root"])
            .output();
        for daemon in ["slurmd", "slurmctld"] {
            let pid = self.dir.path().join(format!("{daemon}.pid"));
            if let Ok(pid) = std::fs::read_to_string(pid) {
                let _ = Command::new("kill").arg(pid.trim()).output();
            }
        }
        // Give them a moment to go before their folder does.
        std::thread::sleep(Duration::from_millis(500));
    }
}
