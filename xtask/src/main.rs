//! The project's developer commands, run as `cargo xtask …` (the alias is in `.cargo/config.toml`;
//! this is rust-analyzer's xtask pattern: the tooling is a Rust program in the workspace, so it
//! needs nothing but cargo to start).
//!
//! `cargo xtask test` is the one test command for a fresh machine, and what CI runs (`.ci/run`):
//!
//! 1. It checks what the tests need besides Rust: Chromium for the dashboard's browser test
//!    (`tests/it/browser.rs`), `python3` with `venv` and `curl` for schemathesis
//!    (`.ci/schemathesis.sh`), HAProxy for the rolling restart and Node.js with npm for the
//!    generated TypeScript client. What is missing it installs with Debian's `apt-get` (as root, or
//!    through `sudo`). Where it cannot (not Debian; not root and no `sudo`) it stops before running
//!    anything and says exactly what to install.
//! 2. It creates a Python virtual environment under the target directory and installs
//!    schemathesis 4 into it (once; later runs reuse it).
//! 3. It runs `cargo test --locked --workspace`, then each script of [`SUITES`] with the virtual
//!    environment first on the `PATH`, then `cargo xtask container` (the Dockerfile built with
//!    Podman, both images run and probed: `container.rs`; Podman, debootstrap and runc are
//!    installed with the rest, unless `DOUBLE_SUPPORT_SKIP_CONTAINER=1` skips that check).
//!
//! Only the standard library is used, so that this builds before anything is installed.

use std::env;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

mod container;
mod process;

use process::{run, target_dir, workspace_root};

const USAGE: &str = "\
usage: cargo xtask <command>

commands:
  test [ARGS…]   install what the tests need (Chromium, HAProxy, Podman, Python venv with
                 schemathesis), then run `cargo test --locked --workspace [ARGS…]`, every suite
                 of SUITES (schemathesis, the generated clients, the deployment checks) and
                 `container`
  container      build the Dockerfile's two images with Podman (making the base images if the
                 machine has none), run each read-only and probe it; DOUBLE_SUPPORT_SKIP_CONTAINER=1
                 skips it, saying so
  help           this text
";

/// The Debian packages that provide what the tests need.
const BROWSER_PACKAGES: [&str; 2] = ["chromium", "chromium-driver"];
const PYTHON_PACKAGES: [&str; 2] = ["python3", "python3-venv"];
const CURL_PACKAGES: [&str; 1] = ["curl"];
const HAPROXY_PACKAGES: [&str; 1] = ["haproxy"];
const NODE_PACKAGES: [&str; 2] = ["nodejs", "npm"];

/// The suites that run after `cargo test`, in order, each a script that exits non-zero on a
/// failure: what each checks is said in its header.
const SUITES: [&str; 6] = [
    // The spec against the release binary, property-based.
    ".ci/schemathesis.sh",
    // The example answers of README.md and docs/guide.md against the release binary's.
    ".ci/doc-examples.sh",
    // Python and strict TypeScript clients generated from the spec, against the real binary.
    ".ci/clients/run.sh",
    // The Python package in a fresh virtual environment: pytest, the walkthrough, the client.
    "python/run-tests.sh",
    // The Kubernetes manifests against the Kubernetes schemas, offline.
    "deploy/test/validate-manifests.sh",
    // A rolling restart of three replicas behind HAProxy that loses no request.
    "deploy/test/rolling-restart.sh",
];

/// The schemathesis the API tests are written for.
const SCHEMATHESIS: &str = "schemathesis>=4,<5";

fn main() -> ExitCode {
    let args: Vec<String> = env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("test") => match test(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(message) => {
                eprintln!("cargo xtask test: {message}");
                ExitCode::FAILURE
            }
        },
        Some("container") => match install_and(find_missing_for_container, || {
            container::container(&workspace_root())
        }) {
            Ok(()) => ExitCode::SUCCESS,
            Err(message) => {
                eprintln!("cargo xtask container: {message}");
                ExitCode::FAILURE
            }
        },
        None | Some("help" | "--help" | "-h") => {
            print!("{USAGE}");
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!("cargo xtask: unknown command {other:?}\n\n{USAGE}");
            ExitCode::from(2)
        }
    }
}

/// What kind of machine this is, as far as installing goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Host {
    /// `/etc/debian_version` exists (Debian, Ubuntu and their kin): `apt-get` can install.
    debian: bool,
    /// Running as root.
    root: bool,
    /// `sudo` is on the `PATH`.
    sudo: bool,
}

impl Host {
    fn detect() -> Host {
        Host {
            debian: Path::new("/etc/debian_version").exists(),
            root: is_root(),
            sudo: on_path("sudo").is_some(),
        }
    }
}

/// Whether the effective user is root: from `/proc/self/status`, else from `id -u`.
fn is_root() -> bool {
    if let Ok(status) = std::fs::read_to_string("/proc/self/status")
        && let Some(line) = status.lines().find(|l| l.starts_with("Uid:"))
    {
        // Real, effective, saved, filesystem: the second is the effective one.
        return line.split_whitespace().nth(2) == Some("0");
    }
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// The first `name` on the `PATH`.
fn on_path(name: &str) -> Option<PathBuf> {
    let dirs = env::var_os("PATH")?;
    env::split_paths(&dirs)
        .map(|dir| dir.join(name))
        .find(|candidate| candidate.is_file())
}

/// One thing the tests need that is not there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Missing {
    /// Chromium, for the browser test.
    Browser,
    /// `python3` with `venv` and `ensurepip`, for schemathesis.
    Python,
    /// `curl`, with which `.ci/schemathesis.sh` waits for the server.
    Curl,
    /// HAProxy, the load balancer of the rolling-restart test.
    Haproxy,
    /// Node.js with npm, for the generated TypeScript client.
    Node,
    /// Podman, debootstrap and runc, for the container check (`container.rs`).
    Container,
}

impl Missing {
    fn packages(self) -> &'static [&'static str] {
        match self {
            Missing::Browser => &BROWSER_PACKAGES,
            Missing::Python => &PYTHON_PACKAGES,
            Missing::Curl => &CURL_PACKAGES,
            Missing::Haproxy => &HAPROXY_PACKAGES,
            Missing::Node => &NODE_PACKAGES,
            Missing::Container => &container::PACKAGES,
        }
    }

    fn what(self) -> &'static str {
        match self {
            Missing::Browser => {
                "Chromium (for the dashboard's browser test; any recent Chromium or Chrome, \
                 with CHROMIUM=/path/to/it if it is not /usr/bin/chromium)"
            }
            Missing::Python => "Python 3 with its venv module (for schemathesis)",
            Missing::Curl => "curl (for .ci/schemathesis.sh)",
            Missing::Haproxy => "HAProxy (for deploy/test/rolling-restart.sh)",
            Missing::Node => "Node.js 18 or later with npm (for .ci/clients/run.sh)",
            Missing::Container => {
                "Podman, debootstrap and runc (for `cargo xtask container`; \
                 DOUBLE_SUPPORT_SKIP_CONTAINER=1 skips that check)"
            }
        }
    }
}

/// What is missing, checked without changing anything. A `CHROMIUM` that names no file is an
/// error of its own: the user chose a browser, and xtask will not install another.
fn find_missing() -> Result<Vec<Missing>, String> {
    let mut out = Vec::new();
    match env::var_os("CHROMIUM") {
        Some(path) if !Path::new(&path).exists() => {
            return Err(format!(
                "CHROMIUM={} does not exist: point it at a Chromium or Chrome binary, or unset it \
                 to use Debian's /usr/bin/chromium",
                Path::new(&path).display()
            ));
        }
        Some(_) => {}
        None => {
            if !Path::new("/usr/bin/chromium").exists()
                && on_path("chromium").is_none()
                && on_path("chromium-browser").is_none()
            {
                out.push(Missing::Browser);
            }
        }
    }
    let python_ok = Command::new("python3")
        .args(["-c", "import venv, ensurepip"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !python_ok {
        out.push(Missing::Python);
    }
    if on_path("curl").is_none() {
        out.push(Missing::Curl);
    }
    if on_path("haproxy").is_none() {
        out.push(Missing::Haproxy);
    }
    if on_path("node").is_none() || on_path("npm").is_none() {
        out.push(Missing::Node);
    }
    out.extend(missing_for_container());
    Ok(out)
}

/// Podman, debootstrap or runc, when the container check is to run and one is missing.
fn missing_for_container() -> Option<Missing> {
    let wanted = env::var_os(container::OPT_OUT).is_none_or(|v| v != "1");
    let missing = ["podman", "debootstrap", "runc"]
        .iter()
        .any(|tool| on_path(tool).is_none() && !Path::new("/usr/sbin").join(tool).is_file());
    (wanted && missing).then_some(Missing::Container)
}

/// The commands that install `missing` on `host`, or why they cannot be run and what to install
/// by hand. Pure, so that the messages are tested.
fn install_plan(missing: &[Missing], host: Host) -> Result<Vec<Vec<String>>, String> {
    if missing.is_empty() {
        return Ok(Vec::new());
    }
    let packages: Vec<&str> = missing.iter().flat_map(|m| m.packages()).copied().collect();
    let what: Vec<&str> = missing.iter().map(|m| m.what()).collect();
    let apt = format!(
        "apt-get install -y --no-install-recommends {}",
        packages.join(" ")
    );
    if !host.debian {
        return Err(format!(
            "the tests need {}; this is not a Debian system, so xtask does not install them. \
             Install them with your system's package manager (on Debian or Ubuntu: `{apt}`), \
             then run `cargo xtask test` again.",
            what.join(", ")
        ));
    }
    let prefix: Vec<String> = if host.root {
        Vec::new()
    } else if host.sudo {
        vec!["sudo".into()]
    } else {
        return Err(format!(
            "the tests need {}, and installing them needs root: you are not root and there is no \
             sudo. As root, run `apt-get update && {apt}`, then run `cargo xtask test` again.",
            what.join(", ")
        ));
    };
    let command = |args: &[&str]| -> Vec<String> {
        prefix
            .iter()
            .cloned()
            .chain(args.iter().map(|a| a.to_string()))
            .collect()
    };
    let mut install = command(&[
        "env",
        "DEBIAN_FRONTEND=noninteractive",
        "apt-get",
        "install",
        "-y",
        "--no-install-recommends",
    ]);
    install.extend(packages.iter().map(|p| p.to_string()));
    Ok(vec![command(&["apt-get", "update"]), install])
}

/// Creates (once) the virtual environment with schemathesis and returns its `bin/`.
fn schemathesis_venv(root: &Path) -> Result<PathBuf, String> {
    let venv = target_dir(root).join("xtask-venv");
    let python = venv.join("bin").join("python");
    if !python.exists() {
        let venv_arg = venv.display().to_string();
        run(
            root,
            "python3",
            &["-m".into(), "venv".into(), venv_arg],
            None,
        )?;
    }
    let has_it = Command::new(&python)
        .args([
            "-c",
            "import schemathesis, sys; sys.exit(int(schemathesis.__version__.split('.')[0]) != 4)",
        ])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_it {
        let args: Vec<String> = [
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            SCHEMATHESIS,
        ]
        .map(String::from)
        .to_vec();
        run(root, &python.display().to_string(), &args, None)?;
    }
    Ok(venv.join("bin"))
}

/// Installs what `find` says is missing, checks that it then is not, and runs `then`: everything
/// that can stop the run is checked before anything runs.
fn install_and(
    find: fn() -> Result<Vec<Missing>, String>,
    then: impl FnOnce() -> Result<(), String>,
) -> Result<(), String> {
    let root = workspace_root();
    let plan = install_plan(&find()?, Host::detect())?;
    for command in &plan {
        run(&root, &command[0], &command[1..], None)?;
    }
    if !plan.is_empty() {
        let still = find()?;
        if !still.is_empty() {
            let what: Vec<&str> = still.iter().map(|m| m.what()).collect();
            return Err(format!("installed, and still missing: {}", what.join(", ")));
        }
    }
    then()
}

/// What the container check alone needs.
fn find_missing_for_container() -> Result<Vec<Missing>, String> {
    Ok(missing_for_container().into_iter().collect())
}

fn test(extra: &[String]) -> Result<(), String> {
    install_and(find_missing, || test_installed(extra))
}

fn test_installed(extra: &[String]) -> Result<(), String> {
    let started = std::time::Instant::now();
    let elapsed = || started.elapsed().as_secs();
    let root = workspace_root();
    let venv_bin = schemathesis_venv(&root)?;

    let cargo = env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut args: Vec<String> = ["test", "--locked", "--workspace"]
        .map(String::from)
        .to_vec();
    args.extend(extra.iter().cloned());
    run(&root, &cargo, &args, None)?;

    let mut path = OsString::from(venv_bin.as_os_str());
    if let Some(rest) = env::var_os("PATH") {
        path.push(":");
        path.push(rest);
    }
    for suite in SUITES {
        eprintln!("== cargo xtask test [{} s]: {suite}", elapsed());
        run(&root, "bash", &[suite.to_string()], Some(&path))?;
    }
    eprintln!(
        "== cargo xtask test [{} s]: cargo xtask container",
        elapsed()
    );
    container::container(&root)?;
    eprintln!("== cargo xtask test [{} s]: every test passed", elapsed());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEBIAN_ROOT: Host = Host {
        debian: true,
        root: true,
        sudo: false,
    };

    #[test]
    fn root_detection_agrees_with_id() {
        let id = Command::new("id").arg("-u").output().expect("id runs");
        assert_eq!(is_root(), String::from_utf8_lossy(&id.stdout).trim() == "0");
    }

    #[test]
    fn nothing_missing_installs_nothing() {
        assert_eq!(install_plan(&[], DEBIAN_ROOT), Ok(Vec::new()));
        let elsewhere = Host {
            debian: false,
            ..DEBIAN_ROOT
        };
        assert_eq!(install_plan(&[], elsewhere), Ok(Vec::new()));
    }

    #[test]
    fn root_on_debian_installs_chromium_and_its_driver_with_apt() {
        let plan = install_plan(&[Missing::Browser], DEBIAN_ROOT).unwrap();
        assert_eq!(plan[0], ["apt-get", "update"]);
        assert_eq!(
            plan[1].join(" "),
            "env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
             chromium chromium-driver"
        );
    }

    #[test]
    fn the_container_check_installs_podman_debootstrap_and_runc() {
        let plan = install_plan(&[Missing::Container], DEBIAN_ROOT).unwrap();
        assert!(plan[1].ends_with(&["podman".into(), "debootstrap".into(), "runc".into()]));
    }

    #[test]
    fn a_user_with_sudo_installs_through_sudo() {
        let host = Host {
            root: false,
            sudo: true,
            ..DEBIAN_ROOT
        };
        let plan = install_plan(&[Missing::Python, Missing::Curl], host).unwrap();
        assert!(plan.iter().all(|c| c[0] == "sudo"), "{plan:?}");
        assert!(plan[1].ends_with(&["python3".into(), "python3-venv".into(), "curl".into()]));
    }

    #[test]
    fn a_user_without_sudo_is_told_the_exact_command_to_run_as_root() {
        let host = Host {
            root: false,
            sudo: false,
            ..DEBIAN_ROOT
        };
        let message = install_plan(&[Missing::Browser], host).unwrap_err();
        assert!(
            message.contains(
                "apt-get update && apt-get install -y --no-install-recommends chromium \
                 chromium-driver"
            ),
            "{message}"
        );
        assert!(
            message.contains("not root and there is no sudo"),
            "{message}"
        );
    }

    #[test]
    fn another_system_is_told_what_to_install_and_nothing_is_run() {
        let host = Host {
            debian: false,
            ..DEBIAN_ROOT
        };
        let message = install_plan(&[Missing::Browser, Missing::Python], host).unwrap_err();
        assert!(message.contains("not a Debian system"), "{message}");
        assert!(message.contains("Chromium"), "{message}");
        assert!(
            message.contains("Python 3 with its venv module"),
            "{message}"
        );
    }
}
