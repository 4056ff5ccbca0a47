//! A render farm for real: a single-node Slurm cluster (Debian's `slurm-wlm` and `munge`)
//! that the test starts in a folder of its own (its own munge key and socket, its own
//! ports and state), an array job of four tasks rendering one animation into one folder
//! with `--shard auto`, byte for byte the frames of a whole render and accepted by
//! `footlight verify`; then a task cancelled mid-render (`scancel`), requeued, going on
//! with `--skip-existing` from the frames it left. Without Slurm, or not as root (slurmd
//! runs jobs as their user), the test says loudly that it did not run (in CI, it fails).

mod common;

use std::collections::BTreeMap;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::{run_footlight, stderr_of, TestProject};

const TOOLS: [&str; 8] =
    ["munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "scontrol", "sinfo"];

/// The daemons of a private cluster, stopped when dropped.
struct Cluster {
    dir: tempfile::TempDir,
    daemons: Vec<Child>,
}

fn found(tool: &str) -> Option<PathBuf> {
    ["/usr/sbin", "/usr/bin", "/sbin", "/bin"]
        .iter()
        .map(|d| Path::new(d).join(tool))
        .find(|p| p.is_file())
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

impl Cluster {
    /// A cluster of this machine alone, its node idle; None (loudly) where it cannot run.
    fn start(test: &str) -> Option<Cluster> {
        if let Some(tool) = TOOLS.iter().find(|t| found(t).is_none()) {
            let why = format!("{tool} is absent (Debian packages slurm-wlm and munge)");
            return common::not_run(test, &why);
        }
        // SAFETY: geteuid has no preconditions.
        if unsafe { libc::geteuid() } != 0 {
            return common::not_run(test, "slurmd runs jobs only as root here; run as root");
        }
        let dir = tempfile::Builder::new().prefix("footlight-slurm").tempdir().unwrap();
        std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o711)).unwrap();
        let key = dir.path().join("munge.key");
        let mut bytes = vec![0u8; 1024];
        std::io::Read::read_exact(&mut std::fs::File::open("/dev/urandom").unwrap(), &mut bytes)
            .unwrap();
        std::fs::write(&key, bytes).unwrap();
        std::fs::set_permissions(&key, std::fs::Permissions::from_mode(0o400)).unwrap();
        let mut cluster = Cluster { dir, daemons: Vec::new() };
        let p = |name: &str| cluster.dir.path().join(name).display().to_string();
        let munged = Command::new(found("munged").unwrap())
            .args(["-F", "--force", "-S", &p("munge.socket"), "--key-file", &p("munge.key")])
            .args(["--pid-file", &p("munged.pid"), "--log-file", &p("munged.log")])
            .args(["--seed-file", &p("munged.seed")])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        cluster.daemons.push(munged);
        wait_until("munged's socket", || Path::new(&p("munge.socket")).exists());
        let conf = cluster.write_conf();
        for daemon in ["slurmctld", "slurmd"] {
            let log = std::fs::File::create(p(&format!("{daemon}.out"))).unwrap();
            let child = Command::new(found(daemon).unwrap())
                .args(["-D", "-f", &conf])
                .stdout(log.try_clone().unwrap())
                .stderr(log)
                .spawn()
                .unwrap();
            cluster.daemons.push(child);
        }
        wait_until("the node to be idle", || {
            let o = cluster.command("sinfo").args(["-h", "-o", "%T"]).output().unwrap();
            String::from_utf8_lossy(&o.stdout).trim() == "idle"
        });
        Some(cluster)
    }

    /// slurm.conf: this host as controller and its one node (by 127.0.0.1, so no name
    /// lookup), every path and port the cluster's own, no accounting, no cgroups.
    fn write_conf(&self) -> String {
        // The short host name (`hostname -s`), which slurmctld checks itself against.
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
        let host = host.trim().split('.').next().unwrap_or_default().to_string();
        let d = self.dir.path().display();
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        for sub in ["state", "spool"] {
            std::fs::create_dir_all(self.dir.path().join(sub)).unwrap();
        }
        let conf = format!(
            "ClusterName=footlight\nSlurmctldHost={host}(127.0.0.1)\nSlurmctldPort={}\n\
             SlurmdPort={}\nAuthType=auth/munge\nCredType=cred/munge\n\
             AuthInfo=socket={d}/munge.socket\nSlurmUser=root\nSlurmdUser=root\n\
             StateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
             SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
             SlurmctldLogFile={d}/slurmctld.log\nSlurmdLogFile={d}/slurmd.log\n\
             ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
             SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n\
             SchedulerType=sched/backfill\nMpiDefault=none\n\
             JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
             ReturnToService=2\nKillWait=30\n\
             NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN\n\
             PartitionName=footlight Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
            free_port(),
            free_port()
        );
        let path = self.dir.path().join("slurm.conf");
        std::fs::write(&path, conf).unwrap();
        path.display().to_string()
    }

    /// A Slurm client command of this cluster.
    fn command(&self, tool: &str) -> Command {
        let mut command = Command::new(found(tool).unwrap());
        command.env("SLURM_CONF", self.dir.path().join("slurm.conf"));
        command
    }

    /// Runs a client command; its stdout, trimmed. A failure panics with its stderr.
    fn run(&self, tool: &str, args: &[&str]) -> String {
        let o = self.command(tool).args(args).output().unwrap();
        assert!(o.status.success(), "{tool} {args:?}: {}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    }

    /// Waits until no task of job `id` is pending or running.
    fn wait_for_job(&self, id: &str) {
        wait_until(&format!("job {id} to end"), || {
            self.run("squeue", &["-h", "-j", id]).is_empty()
        });
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        for daemon in self.daemons.iter_mut().rev() {
            // SAFETY: a signal to our own child.
            unsafe { libc::kill(daemon.id() as i32, libc::SIGTERM) };
            let _ = daemon.wait();
        }
    }
}

/// Polls `done` every 50 ms for five minutes at most.
fn wait_until(what: &str, mut done: impl FnMut() -> bool) {
    let started = Instant::now();
    while !done() {
        assert!(started.elapsed() < Duration::from_secs(300), "waited five minutes for {what}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn frames(dir: &Path) -> BTreeMap<String, (u64, Vec<u8>)> {
    common::frame_files(dir)
}

fn bytes(frames: &BTreeMap<String, (u64, Vec<u8>)>) -> BTreeMap<&String, &Vec<u8>> {
    frames.iter().map(|(name, (_, b))| (name, b)).collect()
}

/// An animation of `frames` frames at `width` x `height` in which every frame differs (a
/// sphere crossing the view the whole time), lit by `lights` point lights without a range:
/// the more lights and pixels, the longer each frame takes.
fn animation(frames: u32, lights: u32, (width, height): (u32, u32)) -> String {
    let seconds = frames as f64 / 24.0;
    format!(
        "settings(#{{ width: {width}, height: {height}, frames: {frames} }});\n\
         let s = sphere(#{{ radius: 0.5 }});\n\
         key(s, \"position\", 0.0, vec3(-1.5, 0, 0));\n\
         key(s, \"position\", {seconds}, vec3(1.5, 0, 0));\n\
         for k in 0..{lights} {{ point_light(#{{ position: vec3(k.to_float() * 0.01, 2, 3), \
         color: rgb(0.003, 0.003, 0.003) }}); }}\n"
    )
}

/// The batch script of every task: the same command, the shard from Slurm's array.
fn task_script(project: &TestProject, out: &str) -> PathBuf {
    let backend = common::test_backend().name();
    let text = format!(
        "#!/bin/sh\nexec \"{}\" render anim.rhai --out {out} --shard auto --skip-existing \
         --backend {backend}\n",
        env!("CARGO_BIN_EXE_footlight")
    );
    let path = project.write(&format!("{out}.sh"), &text);
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    path
}

fn sbatch(cluster: &Cluster, project: &TestProject, out: &str, wait: bool) -> String {
    let script = task_script(project, out);
    let log = project.path(&format!("{out}_%a.log")).display().to_string();
    let root = project.root().display().to_string();
    let mut args = vec!["--parsable", "--array=0-3", "--open-mode=append", "-o", &log];
    args.extend(["--chdir", &root]);
    if wait {
        args.push("--wait");
    }
    let script = script.display().to_string();
    args.push(&script);
    cluster.run("sbatch", &args).lines().last().unwrap_or_default().to_string()
}

#[test]
fn an_array_job_on_slurm_renders_the_bytes_of_one_render_and_resumes_after_a_cancel() {
    let test = "slurm array job";
    let Some(cluster) = Cluster::start(test) else { return };
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("anim.rhai", &animation(24, 20, (160, 90)));
        let backend = common::test_backend().name();
        let whole = |out: &str| {
            let o = run_footlight(
                &["render", "anim.rhai", "--out", out, "-q", "--backend", backend],
                project.root(),
                &[],
            );
            assert!(o.status.success(), "{}", stderr_of(&o));
            frames(&project.path(out))
        };

        // Four tasks into one folder.
        sbatch(&cluster, &project, "farm", true);
        let verify = run_footlight(&["verify", "farm"], project.root(), &[]);
        assert!(verify.status.success(), "footlight verify: {}", stderr_of(&verify));
        let farm = frames(&project.path("farm"));
        assert_eq!(farm.len(), 24);
        assert_eq!(bytes(&farm), bytes(&whole("whole")), "the bytes of one whole render");
        for i in 0..4 {
            assert!(project.path(&format!("farm/manifest.shard-{i}-of-4.json")).is_file());
        }

        // Task 1 cancelled after its first frame (of 25, some 60 ms each here), then
        // requeued.
        project.write("anim.rhai", &animation(100, 1000, (320, 180)));
        let id = sbatch(&cluster, &project, "resumed", false);
        let task = format!("{id}_1");
        wait_until("task 1's first frame", || project.path("resumed/frame_0001.png").exists());
        cluster.run("scancel", &[&task]);
        wait_until("task 1 to stop", || {
            let state = cluster.run("squeue", &["-h", "-t", "all", "-j", &task, "-o", "%T"]);
            state == "CANCELLED"
        });
        let left: BTreeMap<String, (u64, Vec<u8>)> = frames(&project.path("resumed"))
            .into_iter()
            .filter(|(name, _)| name[6..10].parse::<u32>().unwrap() % 4 == 1)
            .collect();
        assert!(left.len() < 25, "task 1 finished before its cancel: make its frames slower");
        eprintln!("{test}: task 1 had written {} of its 25 frames when cancelled", left.len());
        cluster.run("scontrol", &["requeue", &task]);
        // A requeued task waits before it may start again; let it start now.
        cluster.run("scontrol", &["update", &format!("jobid={task}"), "StartTime=now"]);
        cluster.wait_for_job(&id);

        let log = std::fs::read_to_string(project.path("resumed_1.log")).unwrap();
        assert!(log.contains("stopped by a signal"), "the cancel stopped the render: {log}");
        let kept = format!("{} of 25 frame(s) already in resumed as recorded", left.len());
        assert!(log.contains(&kept), "the requeued task kept what was on disk: {log}");
        let resumed = frames(&project.path("resumed"));
        for (name, (inode, _)) in &left {
            assert_eq!(resumed[name].0, *inode, "{name} was not rendered again");
        }
        assert_eq!(bytes(&resumed), bytes(&whole("whole2")), "the bytes of one whole render");
        let verify = run_footlight(&["verify", "resumed"], project.root(), &[]);
        assert!(verify.status.success(), "footlight verify: {}", stderr_of(&verify));
    });
}
