//! `cargo xtask container`: the shipped `Dockerfile` built with Podman, both targets (the
//! standard image, its last stage, and `--target minimal`), each run read-only and probed. Run by
//! `cargo xtask test` after the suites, so CI (`.ci/run`) runs it on every fresh clone.
//!
//! 1. Podman, debootstrap and runc are installed with `apt-get` when missing (as `cargo xtask
//!    test` installs its other tools). Where Podman cannot run at all the check fails, saying
//!    why; only `DOUBLE_SUPPORT_SKIP_CONTAINER=1` skips it, and says so.
//! 2. The base images the `FROM` lines name are made locally when the machine has none (no
//!    Docker Hub here): `debian:bookworm-slim` by `debootstrap --variant=minbase` and
//!    `podman import`, `rust:1-bookworm` as that plus `gcc`, `libc6-dev`, this machine's Rust
//!    toolchain (`rustc --print sysroot`) and CA bundle (so cargo reaches crates.io through the
//!    machine's proxy). Podman's storage keeps them, so a later run on the same machine reuses
//!    them; the Rust image is remade when the host's `rustc --version` changes.
//! 3. The images are built with the `podman build` lines of `docs/deploy.md`, plus this machine's
//!    flags ([`BUILD_HOST_FLAGS`]); the doc's `docker` lines must be the same commands.
//! 4. Each image, started with the doc's `podman run` line (detached, on a free port): the labels,
//!    the uid, the read-only root, the startup log (version and configuration), `/healthz`, a
//!    `/solve` and its Arrow form byte for byte against the host's own build (the debug build
//!    the other suites run, its solver and wire crate optimised: its server and its command line), the image's command line against the same, the `HEALTHCHECK` read
//!    from the image and run with `podman exec` and `podman healthcheck run`, and a SIGTERM while
//!    a sweep is in flight: the sweep's answer arrives whole, the container exits 0 before
//!    `podman stop`'s timeout. The minimal image must be at most [`MINIMAL_LIMIT`] bytes.
//! 5. The containers it started are removed (also on failure); the images are kept, as a cache.

use std::env;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::thread;
use std::time::{Duration, Instant};

/// Set to `1`, the container check is skipped (loudly): for machines where Podman cannot run.
pub const OPT_OUT: &str = "DOUBLE_SUPPORT_SKIP_CONTAINER";

/// The Debian packages the check needs.
pub const PACKAGES: [&str; 3] = ["podman", "debootstrap", "runc"];

/// Podman's global flags here: runc (crun was seen to refuse the hybrid cgroups), cgroupfs
/// (no systemd).
const PODMAN_GLOBAL: [&str; 3] = ["--runtime", "runc", "--cgroup-manager=cgroupfs"];

/// What `podman build` needs on this machine beyond the doc's command: RUN without an OCI
/// runtime, the host's network (for crates.io), the local base images only, and no layer cache:
/// Buildah 1.28's reuses a `--target` stage's cached layers with the previous build's `--label`
/// values (a stale `revision`, caught by this check). The Dockerfile's cache mounts still keep
/// the crates and the target directory, so a build whose Rust did not change takes seconds.
const BUILD_HOST_FLAGS: [&str; 5] = [
    "--isolation=chroot",
    "--network",
    "host",
    "--pull=never",
    "--layers=false",
];

/// What `podman run` needs here: the host's hard limits are below Podman's default ulimits.
const RUN_HOST_FLAGS: [&str; 4] = [
    "--ulimit",
    "nofile=4096:4096",
    "--ulimit",
    "nproc=4096:4096",
];

/// The base images, as the `FROM` lines name them, and the local names made for them.
const DEBIAN_FROM: &str = "debian:bookworm-slim";
const DEBIAN_LOCAL: &str = "localhost/debian:bookworm-slim";
const RUST_FROM: &str = "rust:1-bookworm";
const RUST_LOCAL: &str = "localhost/rust:1-bookworm";
const DEBIAN_MIRROR: &str = "http://deb.debian.org/debian";

/// The minimal image's budget, bytes (30 MB).
pub const MINIMAL_LIMIT: u64 = 30_000_000;

/// The uid and gid the images run as.
const UID: &str = "10001";

/// The request compared byte for byte: not the default case, with a short trajectory.
const SOLVE_BODY: &str = r#"{"params": {"mass": 62, "front_force_end": {"body_weights": 1.03}, "foot_separation": 0.75}, "samples": 41}"#;

/// The slow request held in flight across the SIGTERM: a sweep of 10,000 solves at the tightest
/// numerics (about a second on two cores; a 16 MB answer, streamed), well inside the 10 s
/// deadline.
const SWEEP_BODY: &str = r#"{"numerics": {"scan_points": 2000, "rtol": 1e-13, "atol": 1e-16}, "vary": [{"parameter": "foot_separation", "start": 0.7, "stop": 1.0, "steps": 100}, {"parameter": "theta_front_end", "start": 0.28, "stop": 0.36, "steps": 100}]}"#;

const ARROW: &str = "application/vnd.apache.arrow.stream";

pub fn container(root: &Path) -> Result<(), String> {
    if let Some(value) = env::var_os(OPT_OUT) {
        if value == "1" {
            eprintln!(
                "== cargo xtask container: SKIPPED ({OPT_OUT}=1): the Dockerfile is NOT built \
                 or run on this machine"
            );
            return Ok(());
        }
        return Err(format!(
            "{OPT_OUT}={value:?}: only `1` skips the container check; unset it to run it"
        ));
    }
    let started = Instant::now();
    podman_works()?;
    base_images(root)?;

    let doc = std::fs::read_to_string(root.join("docs/deploy.md"))
        .map_err(|e| format!("docs/deploy.md: {e}"))?;
    let commands = DocCommands::parse(&doc)?;
    let host = HostBuild::start(root)?;
    let version = package_field(root, "version")?;
    let licence = package_field(root, "license")?;
    let revision = capture(root, "git", &["rev-parse", "HEAD"]).unwrap_or_default();
    let source = capture(root, "git", &["remote", "get-url", "origin"])
        .unwrap_or_else(|_| root.display().to_string());

    let mut built = Vec::new();
    for build in &commands.builds {
        let mut args: Vec<String> = PODMAN_GLOBAL.map(String::from).to_vec();
        args.push("build".into());
        args.extend(BUILD_HOST_FLAGS.map(String::from));
        // The build's own labels (the Dockerfile has the file's: title, version, licences).
        args.push(format!("--label=org.opencontainers.image.source={source}"));
        args.push(format!(
            "--label=org.opencontainers.image.revision={revision}"
        ));
        args.extend(build[2..].iter().cloned());
        let tag =
            flag_value(build, "-t").ok_or("a `podman build` line in docs/deploy.md has no -t")?;
        let before = inspect(tag, "{{.Id}}").ok();
        let at = Instant::now();
        run_quiet_on_success(root, "podman", &args)?;
        // The previous build of this tag, now untagged, is removed: one image per tag is kept.
        let now = inspect(tag, "{{.Id}}").ok();
        if let Some(old) = before.filter(|old| now.as_ref() != Some(old)) {
            let _ = podman(&["rmi", &old])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status();
        }
        let minimal = flag_value(build, "--target") == Some("minimal");
        let size: u64 = inspect(tag, "{{.Size}}")?
            .parse()
            .map_err(|e| format!("{tag}'s size: {e}"))?;
        eprintln!(
            "== built {tag} in {:.0} s: {:.1} MB",
            at.elapsed().as_secs_f64(),
            size as f64 / 1e6
        );
        built.push((tag, minimal, size));
    }
    if !built.iter().any(|b| b.1) || !built.iter().any(|b| !b.1) {
        return Err(
            "docs/deploy.md must build both the standard image and --target minimal".into(),
        );
    }

    for (tag, minimal, size) in &built {
        let run = commands
            .runs
            .iter()
            .find(|r| r.last().map(String::as_str) == Some(*tag))
            .ok_or_else(|| format!("docs/deploy.md has no `podman run` line for {tag}"))?;
        let mut check = Check::new(tag);
        if *minimal {
            check.that(
                *size <= MINIMAL_LIMIT,
                format!("the minimal image is {size} bytes, at most {MINIMAL_LIMIT}"),
            );
        }
        probe(
            root,
            &mut check,
            &Expect {
                tag,
                run,
                version: &version,
                licence: &licence,
                revision: &revision,
                host: &host,
            },
        )?;
        check.finish()?;
    }
    eprintln!(
        "== cargo xtask container: both images built, run and probed in {:.0} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `podman info` runs, or the check fails with what it said.
fn podman_works() -> Result<(), String> {
    let mut args = PODMAN_GLOBAL.map(String::from).to_vec();
    args.push("info".into());
    let out = Command::new("podman").args(&args).output().map_err(|e| {
        format!("cannot run podman ({e}); set {OPT_OUT}=1 to skip the container check")
    })?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "podman cannot run here (`podman {}` failed: {}); the container check needs a working \
             Podman as root. Set {OPT_OUT}=1 to skip it, knowingly.",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        ))
    }
}

fn podman(args: &[&str]) -> Command {
    let mut command = Command::new("podman");
    command.args(PODMAN_GLOBAL).args(args);
    command
}

/// Whether Podman resolves `name` (a short name resolves to `localhost/` too).
fn image_exists(name: &str) -> bool {
    podman(&["image", "exists", name])
        .status()
        .is_ok_and(|s| s.success())
}

/// One field of `podman image inspect`, by Go template.
fn inspect(image: &str, template: &str) -> Result<String, String> {
    let out = podman(&["image", "inspect", "--format", template, image])
        .output()
        .map_err(|e| format!("podman image inspect: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "podman image inspect {image}: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Makes the base images the machine lacks (see the module's documentation).
fn base_images(root: &Path) -> Result<(), String> {
    let work = crate::process::target_dir(root).join("xtask-container");
    if !image_exists(DEBIAN_FROM) {
        let at = Instant::now();
        let rootfs = work.join("debian-rootfs");
        let _ = std::fs::remove_dir_all(&rootfs);
        std::fs::create_dir_all(&work).map_err(|e| format!("{}: {e}", work.display()))?;
        let rootfs_arg = rootfs.display().to_string();
        run_quiet_on_success(
            root,
            "debootstrap",
            &[
                "--variant=minbase".into(),
                "bookworm".into(),
                rootfs_arg.clone(),
                DEBIAN_MIRROR.into(),
            ],
        )?;
        // What debootstrap leaves behind that an image does not need: the packages and lists.
        let script = format!(
            "rm -rf {0}/var/cache/apt/archives/*.deb {0}/var/lib/apt/lists/* && \
             tar -C {0} -c . | podman {1} import - {DEBIAN_LOCAL}",
            shell_quote(&rootfs_arg),
            PODMAN_GLOBAL.join(" ")
        );
        run_quiet_on_success(root, "sh", &["-c".into(), script])?;
        let _ = std::fs::remove_dir_all(&rootfs);
        eprintln!(
            "== made {DEBIAN_LOCAL} in {:.0} s (debootstrap)",
            at.elapsed().as_secs_f64()
        );
    }
    let rustc = capture(root, "rustc", &["--version"])?;
    let made_from = if image_exists(RUST_FROM) {
        inspect(RUST_FROM, "{{index .Labels \"rustc\"}}").unwrap_or_default()
    } else {
        String::new()
    };
    // Remade when the host's toolchain moved on; an image not made here (no label) is kept.
    let made_here = !made_from.is_empty() && made_from != "<no value>";
    let remake = !image_exists(RUST_FROM) || (made_here && made_from != rustc);
    if remake {
        let at = Instant::now();
        let context = work.join("rust-context");
        let _ = std::fs::remove_dir_all(&context);
        std::fs::create_dir_all(context.join("rust")).map_err(|e| format!("{e}"))?;
        let sysroot = capture(root, "rustc", &["--print", "sysroot"])?;
        // The toolchain less its documentation; hard links when on one filesystem.
        for part in ["bin", "lib", "libexec", "etc"] {
            let from = Path::new(&sysroot).join(part);
            if !from.exists() {
                continue;
            }
            let to = context.join("rust");
            let linked = Command::new("cp")
                .arg("-al")
                .arg(&from)
                .arg(&to)
                .stderr(Stdio::null())
                .status()
                .is_ok_and(|s| s.success());
            if !linked {
                let _ = std::fs::remove_dir_all(to.join(part));
                run_quiet_on_success(
                    root,
                    "cp",
                    &[
                        "-a".into(),
                        from.display().to_string(),
                        to.display().to_string(),
                    ],
                )?;
            }
        }
        let bundle = ca_bundle()?;
        std::fs::copy(&bundle, context.join("ca-certificates.crt"))
            .map_err(|e| format!("{}: {e}", bundle.display()))?;
        let containerfile = format!(
            "FROM {DEBIAN_LOCAL}\n\
             COPY ca-certificates.crt /etc/ssl/certs/ca-certificates.crt\n\
             RUN apt-get update \\\n \
             && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends gcc libc6-dev \\\n \
             && rm -rf /var/lib/apt/lists/*\n\
             COPY rust /usr/local/rust\n\
             ENV PATH=/usr/local/cargo/bin:/usr/local/rust/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \\\n    \
             CARGO_HOME=/usr/local/cargo \\\n    \
             SSL_CERT_FILE=/etc/ssl/certs/ca-certificates.crt \\\n    \
             CARGO_HTTP_CAINFO=/etc/ssl/certs/ca-certificates.crt\n\
             LABEL rustc={}\n",
            json_string(&rustc)
        );
        std::fs::write(context.join("Containerfile"), containerfile).map_err(|e| format!("{e}"))?;
        let mut args: Vec<String> = PODMAN_GLOBAL.map(String::from).to_vec();
        args.extend(
            [
                "build",
                "--format",
                "docker",
                "--isolation=chroot",
                "--network",
                "host",
                "--pull=never",
                "-t",
                RUST_LOCAL,
            ]
            .map(String::from),
        );
        args.push(context.display().to_string());
        run_quiet_on_success(root, "podman", &args)?;
        let _ = std::fs::remove_dir_all(&context);
        eprintln!(
            "== made {RUST_LOCAL} ({rustc}) in {:.0} s",
            at.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// The machine's CA bundle: `SSL_CERT_FILE`, else Debian's.
fn ca_bundle() -> Result<PathBuf, String> {
    let path = env::var_os("SSL_CERT_FILE")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/etc/ssl/certs/ca-certificates.crt"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "no CA bundle at {} for the build image's cargo (set SSL_CERT_FILE)",
            path.display()
        ))
    }
}

/// The commands of docs/deploy.md's container section, one list of words per line.
#[derive(Debug, PartialEq)]
pub struct DocCommands {
    builds: Vec<Vec<String>>,
    runs: Vec<Vec<String>>,
}

impl DocCommands {
    /// The `podman build` and `podman run` lines (a `#` starts a comment); the `docker` lines
    /// must be the same commands with the engine's name changed and Podman's `--format docker`
    /// (which keeps the HEALTHCHECK, Docker's own format) dropped.
    pub fn parse(doc: &str) -> Result<DocCommands, String> {
        let lines = |engine: &str, verb: &str| -> Vec<Vec<String>> {
            doc.lines()
                .map(|l| l.split('#').next().unwrap_or("").trim())
                .filter(|l| l.starts_with(&format!("{engine} {verb} ")))
                .map(|l| l.split_whitespace().map(String::from).collect())
                .collect()
        };
        let as_docker = |words: &Vec<String>| -> Vec<String> {
            let mut out = vec!["docker".to_string()];
            let mut rest = words[1..].iter();
            while let Some(w) = rest.next() {
                if w == "--format" {
                    rest.next();
                } else {
                    out.push(w.clone());
                }
            }
            out
        };
        let builds = lines("podman", "build");
        let runs = lines("podman", "run");
        if builds.is_empty() || runs.is_empty() {
            return Err("docs/deploy.md has no `podman build` or no `podman run` line".into());
        }
        for (verb, podman) in [("build", &builds), ("run", &runs)] {
            let want: Vec<Vec<String>> = podman.iter().map(as_docker).collect();
            let docker = lines("docker", verb);
            if docker != want {
                return Err(format!(
                    "docs/deploy.md's `docker {verb}` lines {docker:?} are not its podman lines \
                     with the engine's name changed and --format dropped: {want:?}"
                ));
            }
        }
        for build in &builds {
            if flag_value(build, "--format") != Some("docker") {
                return Err(format!(
                    "{build:?}: without --format docker Podman drops the HEALTHCHECK"
                ));
            }
        }
        Ok(DocCommands { builds, runs })
    }
}

/// The word after `flag`.
fn flag_value<'a>(words: &'a [String], flag: &str) -> Option<&'a str> {
    let at = words.iter().position(|w| w == flag)?;
    words.get(at + 1).map(String::as_str)
}

/// The doc's `podman run` line made into this check's: detached and named (not `--rm`: the exit
/// code is read after the stop), the host port a free one on loopback, this machine's flags.
pub fn run_args(doc_run: &[String], name: &str, port: u16) -> Result<Vec<String>, String> {
    let mut args: Vec<String> = PODMAN_GLOBAL.map(String::from).to_vec();
    args.extend(["run", "-d", "--name", name].map(String::from));
    args.extend(RUN_HOST_FLAGS.map(String::from));
    let mut words = doc_run[2..].iter();
    let mut published = false;
    while let Some(w) = words.next() {
        match w.as_str() {
            "--rm" => {}
            "-p" | "--publish" => {
                let spec = words.next().ok_or("-p without a value")?;
                let container_port = spec.rsplit(':').next().unwrap_or(spec);
                args.push("-p".into());
                args.push(format!("127.0.0.1:{port}:{container_port}"));
                published = true;
            }
            _ => args.push(w.clone()),
        }
    }
    if !published {
        return Err(format!("{doc_run:?} publishes no port"));
    }
    Ok(args)
}

/// The host's own build (the debug build, as the other suites'): its binary, and that
/// binary serving on a loopback port.
struct HostBuild {
    binary: PathBuf,
    server: Child,
    address: String,
}

impl HostBuild {
    fn start(root: &Path) -> Result<HostBuild, String> {
        let cargo = env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        crate::process::run(
            root,
            &cargo,
            &["build", "--locked", "--bin", "double-support"].map(String::from),
            None,
        )?;
        let binary = crate::process::target_dir(root).join("debug/double-support");
        let mut server = Command::new(&binary)
            .args(["serve", "--bind", "127.0.0.1:0"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("{}: {e}", binary.display()))?;
        let mut line = String::new();
        let stdout = server.stdout.take().ok_or("no stdout")?;
        BufReader::new(stdout)
            .read_line(&mut line)
            .map_err(|e| format!("the host's server: {e}"))?;
        let address = line
            .trim()
            .strip_prefix("listening on http://")
            .ok_or_else(|| format!("the host's server said {line:?}"))?
            .to_string();
        Ok(HostBuild {
            binary,
            server,
            address,
        })
    }

    /// The host binary's command line: `double-support <command>` with `body` on stdin.
    fn cli(&self, command: &str, body: &str) -> Result<Vec<u8>, String> {
        pipe(Command::new(&self.binary).arg(command), body)
    }
}

impl Drop for HostBuild {
    fn drop(&mut self) {
        let _ = self.server.kill();
        let _ = self.server.wait();
    }
}

/// Runs `command` with `body` on its standard input; its standard output, or an error.
fn pipe(command: &mut Command, body: &str) -> Result<Vec<u8>, String> {
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("{command:?}: {e}"))?;
    child
        .stdin
        .take()
        .ok_or("no stdin")?
        .write_all(body.as_bytes())
        .map_err(|e| format!("{command:?}: {e}"))?;
    let out = child.wait_with_output().map_err(|e| format!("{e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{command:?} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(out.stdout)
}

/// What the image must have.
struct Expect<'a> {
    tag: &'a str,
    run: &'a [String],
    version: &'a str,
    licence: &'a str,
    revision: &'a str,
    host: &'a HostBuild,
}

/// Results of one image's probes, printed as they come.
struct Check {
    image: String,
    failed: Vec<String>,
    passed: usize,
}

impl Check {
    fn new(image: &str) -> Check {
        eprintln!("== probing {image}");
        Check {
            image: image.into(),
            failed: Vec::new(),
            passed: 0,
        }
    }

    fn that(&mut self, ok: bool, what: String) {
        if ok {
            self.passed += 1;
            eprintln!("ok   {what}");
        } else {
            eprintln!("FAIL {what}");
            self.failed.push(what);
        }
    }

    fn finish(self) -> Result<(), String> {
        eprintln!(
            "== {}: {} passed, {} failed",
            self.image,
            self.passed,
            self.failed.len()
        );
        if self.failed.is_empty() {
            Ok(())
        } else {
            Err(format!("{}: {}", self.image, self.failed.join("; ")))
        }
    }
}

/// A container this check started, removed when dropped.
struct Container {
    name: String,
}

impl Drop for Container {
    fn drop(&mut self) {
        let _ = podman(&["rm", "-f", "-t", "0", &self.name])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
    }
}

fn container_field(name: &str, template: &str) -> String {
    podman(&["container", "inspect", "--format", template, name])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default()
}

fn probe(root: &Path, check: &mut Check, expect: &Expect) -> Result<(), String> {
    let tag = expect.tag;
    // The labels.
    let label = |name: &str| {
        inspect(
            tag,
            &format!("{{{{index .Labels \"org.opencontainers.image.{name}\"}}}}"),
        )
    };
    check.that(
        label("version")? == expect.version,
        format!("label version = {} (Cargo.toml)", expect.version),
    );
    check.that(
        label("licenses")? == expect.licence,
        format!("label licenses = {} (Cargo.toml)", expect.licence),
    );
    check.that(
        label("revision")? == expect.revision && !expect.revision.is_empty(),
        format!("label revision = {} (HEAD)", expect.revision),
    );
    let description = label("description")?;
    check.that(
        description.starts_with("The double-support phase of walking"),
        format!("label description = {description:?}"),
    );
    check.that(
        !label("source")?.is_empty(),
        format!("label source = {:?}", label("source")?),
    );
    let user = inspect(tag, "{{.Config.User}}")?;
    check.that(
        user == format!("{UID}:{UID}"),
        format!("USER {user} (numeric, not root)"),
    );
    let image_version = pipe(
        podman(&["run", "--rm", "--read-only"])
            .args(RUN_HOST_FLAGS)
            .args([tag, "--version"]),
        "",
    )?;
    let image_version = String::from_utf8_lossy(&image_version).trim().to_string();
    check.that(
        image_version == format!("double-support {}", expect.version),
        format!("`double-support --version` in the image: {image_version}"),
    );

    // The image's command line against the host's.
    let host_cli = expect.host.cli("solve", SOLVE_BODY)?;
    let image_cli = pipe(
        podman(&["run", "--rm", "-i", "--read-only"])
            .args(RUN_HOST_FLAGS)
            .args([tag, "solve"]),
        SOLVE_BODY,
    )?;
    check.that(
        image_cli == host_cli,
        format!(
            "the image's `double-support solve` = the host build's, byte for byte ({} bytes)",
            host_cli.len()
        ),
    );

    // The service.
    let port = free_port()?;
    let name = format!("double-support-check-{}-{port}", std::process::id());
    let args = run_args(expect.run, &name, port)?;
    run_quiet_on_success(root, "podman", &args)?;
    let container = Container { name };
    let address = format!("127.0.0.1:{port}");
    let ready = wait_healthy(&address, Duration::from_secs(30));
    check.that(
        ready.is_ok(),
        format!("GET /healthz 200 within 30 s of start ({ready:?})"),
    );
    if ready.is_err() {
        eprintln!("{}", logs(&container.name));
        return Ok(());
    }
    check.that(
        container_field(&container.name, "{{.HostConfig.ReadonlyRootfs}}") == "true",
        "the container's root filesystem is read-only".into(),
    );
    let pid = container_field(&container.name, "{{.State.Pid}}");
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    let uids = status
        .lines()
        .find(|l| l.starts_with("Uid:"))
        .unwrap_or("")
        .to_string();
    check.that(
        uids.split_whitespace().skip(1).collect::<Vec<_>>() == [UID; 4],
        format!("the server process (host pid {pid}) runs as uid {UID}: {uids:?}"),
    );
    let startup = logs(&container.name);
    let serving = startup
        .lines()
        .find(|l| l.contains("\"serving\""))
        .unwrap_or("");
    check.that(
        serving.contains(&format!("\"version\":\"{}\"", expect.version))
            && serving.contains("\"config\":")
            && serving.contains("\"address\":\"0.0.0.0:8080\""),
        format!("the startup log names the version, the address and the configuration: {serving}"),
    );

    // /solve and its Arrow form, against the host build's server and command line.
    let json = [("content-type", "application/json")];
    let solve = http(&address, "POST", "/solve", &json, SOLVE_BODY)?;
    let host_solve = http(&expect.host.address, "POST", "/solve", &json, SOLVE_BODY)?;
    check.that(
        solve.status == 200 && solve.body == host_solve.body,
        format!(
            "POST /solve {}: the host build's server's answer, byte for byte ({} bytes)",
            solve.status,
            solve.body.len()
        ),
    );
    let mut cli_line = solve.body.clone();
    cli_line.push(b'\n');
    check.that(
        cli_line == host_cli,
        "POST /solve = `double-support solve` of the host build, byte for byte".into(),
    );
    let arrow_headers = [("content-type", "application/json"), ("accept", ARROW)];
    let arrow = http(&address, "POST", "/solve", &arrow_headers, SOLVE_BODY)?;
    let host_arrow = http(
        &expect.host.address,
        "POST",
        "/solve",
        &arrow_headers,
        SOLVE_BODY,
    )?;
    check.that(
        arrow.status == 200
            && arrow.header("content-type") == Some(ARROW)
            && arrow.body.starts_with(&[0xff; 4])
            && arrow.body.ends_with(&[0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0])
            && arrow.body == host_arrow.body,
        format!(
            "POST /solve as Arrow {} {:?}: an IPC stream, the host build's bytes ({} bytes)",
            arrow.status,
            arrow.header("content-type"),
            arrow.body.len()
        ),
    );

    // The HEALTHCHECK, as the image declares it.
    let test = inspect(tag, "{{json .HealthCheck.Test}}")?;
    let test = json_strings(&test).unwrap_or_default();
    check.that(
        test.first().map(String::as_str) == Some("CMD")
            && test.get(2).map(String::as_str) == Some("healthcheck"),
        format!("HEALTHCHECK {test:?}: the binary's own subcommand"),
    );
    if test.len() > 1 {
        let mut exec: Vec<&str> = vec!["exec", &container.name];
        exec.extend(test[1..].iter().map(String::as_str));
        let ok = podman(&exec)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
        check.that(
            ok.as_ref().is_ok_and(|s| s.success()),
            format!("podman exec … {}: exit 0 ({ok:?})", test[1..].join(" ")),
        );
        // The same command against a port nothing listens on fails: the probe can fail.
        let mut wrong = exec.clone();
        if let Some(at) = wrong.iter().position(|w| *w == "--address") {
            wrong[at + 1] = "127.0.0.1:1";
            let bad = podman(&wrong)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status();
            check.that(
                bad.as_ref().is_ok_and(|s| !s.success()),
                format!("the same command against 127.0.0.1:1 fails ({bad:?})"),
            );
        }
    }
    let health = podman(&["healthcheck", "run", &container.name])
        .output()
        .map_err(|e| format!("podman healthcheck run: {e}"))?;
    check.that(
        health.status.success(),
        format!(
            "podman healthcheck run: exit {:?} {}",
            health.status.code(),
            String::from_utf8_lossy(&health.stdout).trim()
        ),
    );

    // SIGTERM with a sweep in flight.
    let host_sweep = http(&expect.host.address, "POST", "/sweep", &json, SWEEP_BODY)?;
    let idle = permits(&address)?;
    let sweep_address = address.clone();
    let sweep = thread::spawn(move || {
        let answer = http(
            &sweep_address,
            "POST",
            "/sweep",
            &[("content-type", "application/json")],
            SWEEP_BODY,
        );
        (answer, Instant::now())
    });
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut in_flight = false;
    while Instant::now() < deadline && !sweep.is_finished() {
        if permits(&address).is_ok_and(|p| p < idle) {
            in_flight = true;
            break;
        }
        thread::sleep(Duration::from_millis(10));
    }
    check.that(
        in_flight,
        format!("the sweep is in flight (solver permits below the idle {idle})"),
    );
    let stop_at = Instant::now();
    // Its stderr is kept for a failure only: without systemd Podman also logs that it found no
    // healthcheck timer to remove (it runs the HEALTHCHECK on demand here, as above).
    let stop = podman(&["stop", "-t", "30", &container.name]).output();
    let stopped_in = stop_at.elapsed();
    let stop_said = stop
        .as_ref()
        .map(|o| String::from_utf8_lossy(&o.stderr).trim().to_string())
        .unwrap_or_else(|e| e.to_string());
    let (answer, answered_at) = sweep.join().map_err(|_| "the sweep's thread panicked")?;
    check.that(
        answered_at > stop_at,
        format!(
            "the sweep was still in flight when podman stop began (answered {:.2} s after)",
            answered_at.saturating_duration_since(stop_at).as_secs_f64()
        ),
    );
    match answer {
        Ok(answer) => check.that(
            answer.status == 200 && answer.body == host_sweep.body,
            format!(
                "the sweep in flight at SIGTERM answered {} in full: the host build's {} bytes",
                answer.status,
                host_sweep.body.len()
            ),
        ),
        Err(e) => check.that(false, format!("the sweep in flight at SIGTERM: {e}")),
    }
    let exit = container_field(&container.name, "{{.State.ExitCode}}");
    let stopped = stop.is_ok_and(|o| o.status.success());
    check.that(
        stopped && exit == "0" && stopped_in < Duration::from_secs(30),
        format!(
            "SIGTERM (podman stop -t 30): exit {exit} after {:.1} s, before the 30 s SIGKILL{}",
            stopped_in.as_secs_f64(),
            if stopped {
                String::new()
            } else {
                format!(" ({stop_said})")
            }
        ),
    );
    let log = logs(&container.name);
    check.that(
        log.contains("finishing the requests in flight") && log.contains("\"stopped\""),
        "the log shows the drain and the stop".into(),
    );
    drop(container);
    Ok(())
}

/// `double_support_solver_permits_available` from /metrics.
fn permits(address: &str) -> Result<u64, String> {
    let metrics = http(address, "GET", "/metrics", &[], "")?;
    String::from_utf8_lossy(&metrics.body)
        .lines()
        .find_map(|l| l.strip_prefix("double_support_solver_permits_available "))
        .and_then(|v| v.trim().parse().ok())
        .ok_or_else(|| "no double_support_solver_permits_available in /metrics".into())
}

fn logs(name: &str) -> String {
    podman(&["logs", name])
        .output()
        .map(|o| {
            let mut all = String::from_utf8_lossy(&o.stdout).to_string();
            all.push_str(&String::from_utf8_lossy(&o.stderr));
            all
        })
        .unwrap_or_default()
}

fn wait_healthy(address: &str, within: Duration) -> Result<Duration, String> {
    let start = Instant::now();
    loop {
        match http(address, "GET", "/healthz", &[], "") {
            Ok(r) if r.status == 200 && r.body == br#"{"status":"ok"}"# => {
                return Ok(start.elapsed());
            }
            Ok(r) if start.elapsed() > within => return Err(format!("status {}", r.status)),
            Err(e) if start.elapsed() > within => return Err(e),
            _ => thread::sleep(Duration::from_millis(100)),
        }
    }
}

fn free_port() -> Result<u16, String> {
    TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .map_err(|e| format!("no free port: {e}"))
}

/// An HTTP/1.1 answer.
pub struct Response {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Response {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

/// One request on a fresh connection (`Connection: close`), read to the end.
fn http(
    address: &str,
    method: &str,
    path: &str,
    headers: &[(&str, &str)],
    body: &str,
) -> Result<Response, String> {
    let fail = |e: std::io::Error| format!("{method} http://{address}{path}: {e}");
    let mut stream = TcpStream::connect(address).map_err(fail)?;
    stream
        .set_read_timeout(Some(Duration::from_secs(60)))
        .map_err(fail)?;
    let mut head = format!(
        "{method} {path} HTTP/1.1\r\nHost: {address}\r\nConnection: close\r\nContent-Length: {}\r\n",
        body.len()
    );
    for (name, value) in headers {
        head.push_str(&format!("{name}: {value}\r\n"));
    }
    head.push_str("\r\n");
    stream.write_all(head.as_bytes()).map_err(fail)?;
    stream.write_all(body.as_bytes()).map_err(fail)?;
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).map_err(fail)?;
    parse_response(&raw).map_err(|e| format!("{method} http://{address}{path}: {e}"))
}

/// A whole HTTP/1.1 response: the status line, the headers, the body (chunked or not).
pub fn parse_response(raw: &[u8]) -> Result<Response, String> {
    let end = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .ok_or("no end of the response head")?;
    let head = String::from_utf8_lossy(&raw[..end]);
    let mut lines = head.split("\r\n");
    let status_line = lines.next().unwrap_or("");
    let status = status_line
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| format!("bad status line {status_line:?}"))?;
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_string(), v.trim().to_string()))
        .collect();
    let mut response = Response {
        status,
        headers,
        body: Vec::new(),
    };
    let rest = &raw[end + 4..];
    if response
        .header("transfer-encoding")
        .is_some_and(|v| v.eq_ignore_ascii_case("chunked"))
    {
        response.body = dechunk(rest)?;
    } else {
        if let Some(length) = response.header("content-length") {
            let length: usize = length.parse().map_err(|_| "bad content-length")?;
            if rest.len() != length {
                return Err(format!(
                    "{} body bytes, content-length {length}",
                    rest.len()
                ));
            }
        }
        response.body = rest.to_vec();
    }
    Ok(response)
}

/// A chunked body, decoded; an error unless it ends with the last chunk.
fn dechunk(mut rest: &[u8]) -> Result<Vec<u8>, String> {
    let mut body = Vec::new();
    loop {
        let line_end = rest
            .windows(2)
            .position(|w| w == b"\r\n")
            .ok_or("a chunk without its size line: the body was cut short")?;
        let size_text = String::from_utf8_lossy(&rest[..line_end]);
        let size = usize::from_str_radix(size_text.split(';').next().unwrap_or("").trim(), 16)
            .map_err(|_| format!("bad chunk size {size_text:?}"))?;
        rest = &rest[line_end + 2..];
        if size == 0 {
            return Ok(body);
        }
        if rest.len() < size + 2 {
            return Err("a chunk cut short".into());
        }
        body.extend_from_slice(&rest[..size]);
        rest = &rest[size + 2..];
    }
}

/// A JSON array of strings (what `{{json .HealthCheck.Test}}` prints).
pub fn json_strings(text: &str) -> Option<Vec<String>> {
    let inner = text.trim().strip_prefix('[')?.strip_suffix(']')?;
    let mut out = Vec::new();
    let mut chars = inner.chars().peekable();
    loop {
        while chars.peek().is_some_and(|c| c.is_whitespace() || *c == ',') {
            chars.next();
        }
        match chars.next() {
            None => return Some(out),
            Some('"') => {}
            Some(_) => return None,
        }
        let mut s = String::new();
        loop {
            match chars.next()? {
                '"' => break,
                '\\' => match chars.next()? {
                    'n' => s.push('\n'),
                    't' => s.push('\t'),
                    'u' => {
                        let hex: String = (0..4).filter_map(|_| chars.next()).collect();
                        s.push(char::from_u32(u32::from_str_radix(&hex, 16).ok()?)?);
                    }
                    c => s.push(c),
                },
                c => s.push(c),
            }
        }
        out.push(s);
    }
}

/// A string as a JSON (and Dockerfile LABEL) literal.
fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// `[package] key = "value"` of the root Cargo.toml.
fn package_field(root: &Path, key: &str) -> Result<String, String> {
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).map_err(|e| format!("{e}"))?;
    let package = manifest
        .split("\n[")
        .find(|section| section.starts_with("[package]") || section.starts_with("package]"))
        .ok_or("Cargo.toml has no [package]")?;
    package
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once('=')?;
            (k.trim() == key).then(|| v.trim().trim_matches('"').to_string())
        })
        .ok_or_else(|| format!("Cargo.toml's [package] has no {key}"))
}

/// A command's trimmed standard output, or an error.
fn capture(dir: &Path, program: &str, args: &[&str]) -> Result<String, String> {
    let out = Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .map_err(|e| format!("cannot run {program}: {e}"))?;
    if !out.status.success() {
        return Err(format!("`{program} {}` failed", args.join(" ")));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Runs a command, its output kept and shown only if it fails (a build's log is long).
fn run_quiet_on_success(dir: &Path, program: &str, args: &[String]) -> Result<(), String> {
    eprintln!("== {program} {}", args.join(" "));
    let out = Command::new(program)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot run {program}: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        let tail = |b: &[u8]| {
            let text = String::from_utf8_lossy(b).to_string();
            let lines: Vec<&str> = text.lines().collect();
            lines[lines.len().saturating_sub(60)..].join("\n")
        };
        Err(format!(
            "`{program} {}` failed ({}):\n{}\n{}",
            args.join(" "),
            out.status,
            tail(&out.stdout),
            tail(&out.stderr)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(line: &str) -> Vec<String> {
        line.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn the_docs_podman_and_docker_lines_are_one_set_of_commands() {
        let doc = std::fs::read_to_string(crate::process::workspace_root().join("docs/deploy.md"))
            .unwrap();
        let commands = DocCommands::parse(&doc).unwrap();
        let targets: Vec<Option<&str>> = commands
            .builds
            .iter()
            .map(|b| flag_value(b, "--target"))
            .collect();
        assert_eq!(targets, [None, Some("minimal")], "{commands:?}");
        // Each image built has a run line.
        for build in &commands.builds {
            let tag = flag_value(build, "-t").unwrap();
            assert!(
                commands.runs.iter().any(|r| r.last().unwrap() == tag),
                "{tag}"
            );
        }
        // A docker line that differs from its podman line fails.
        let broken = doc.replacen("docker run --rm --read-only", "docker run --rm", 1);
        assert!(DocCommands::parse(&broken).is_err());
    }

    #[test]
    fn a_build_without_the_docker_format_is_refused() {
        let doc =
            "podman build -t x .\ndocker build -t x .\npodman run -p 1:2 x\ndocker run -p 1:2 x\n";
        let message = DocCommands::parse(doc).unwrap_err();
        assert!(message.contains("HEALTHCHECK"), "{message}");
    }

    #[test]
    fn the_run_line_is_detached_named_and_on_a_loopback_port() {
        let args = run_args(
            &words("podman run --rm --read-only -p 8080:8080 double-support"),
            "c",
            4321,
        )
        .unwrap();
        let line = args.join(" ");
        assert!(
            line.starts_with("--runtime runc --cgroup-manager=cgroupfs run -d --name c "),
            "{line}"
        );
        assert!(
            line.ends_with("--read-only -p 127.0.0.1:4321:8080 double-support"),
            "{line}"
        );
        assert!(!line.contains("--rm"), "{line}");
        assert!(run_args(&words("podman run --rm x"), "c", 1).is_err());
    }

    #[test]
    fn responses_are_parsed_whole_or_refused() {
        let plain = parse_response(b"HTTP/1.1 200 OK\r\ncontent-length: 2\r\n\r\nok").unwrap();
        assert_eq!((plain.status, plain.body.as_slice()), (200, &b"ok"[..]));
        let chunked = parse_response(
            b"HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n3\r\nabc\r\n2\r\nde\r\n0\r\n\r\n",
        )
        .unwrap();
        assert_eq!(chunked.body, b"abcde");
        assert!(
            parse_response(b"HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n3\r\nabc\r\n")
                .is_err()
        );
        assert!(parse_response(b"HTTP/1.1 200 OK\r\ncontent-length: 5\r\n\r\nok").is_err());
    }

    #[test]
    fn json_string_arrays_round_trip() {
        let test =
            r#"["CMD","/usr/local/bin/double-support","healthcheck","--address","127.0.0.1:8080"]"#;
        assert_eq!(
            json_strings(test).unwrap(),
            [
                "CMD",
                "/usr/local/bin/double-support",
                "healthcheck",
                "--address",
                "127.0.0.1:8080"
            ]
        );
        assert_eq!(
            json_strings(r#"["a\"b", "c\\d"]"#).unwrap(),
            ["a\"b", "c\\d"]
        );
        assert_eq!(json_strings("null"), None);
        assert_eq!(json_string("rustc 1.95.0 \"x\""), r#""rustc 1.95.0 \"x\"""#);
    }

    #[test]
    fn the_package_fields_are_read_from_cargo_toml() {
        let root = crate::process::workspace_root();
        assert_eq!(
            package_field(&root, "license").unwrap(),
            "MIT OR Apache-2.0"
        );
        assert!(package_field(&root, "version").unwrap().split('.').count() == 3);
    }
}
