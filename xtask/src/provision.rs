//! Provisioning of native dependencies: MuJoCo's shared library and Mesa's EGL.
//!
//! MuJoCo 3.17.0 comes from the PyPI wheel `mujoco==3.17.0` (the wheel carries the plain C
//! library); both the wheel and the extracted library are checked by SHA-256. The library lands
//! in `.deps/mujoco-3.17.0/lib/` (git-ignored), which `.cargo/config.toml` hands to mujoco-rs as
//! `MUJOCO_DYNAMIC_LINK_DIR` and `build.rs` turns into an rpath.

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};
use sha2::{Digest, Sha256};

const MUJOCO_VERSION: &str = "3.17.0";
const WHEEL_NAME: &str =
    "mujoco-3.17.0-cp311-cp311-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl";
const WHEEL_SHA256: &str = "d66928d86a2d1b601bbaa4dc11db50214d17d5301bb8afd84721313b67ff0874";
const LIB_IN_WHEEL: &str = "mujoco/libmujoco.so.3.17.0";
const LIB_NAME: &str = "libmujoco.so.3.17.0";
const LIB_SHA256: &str = "23496b023ee80fb61ab71167e94bc649f9941710fde96b18bb8204fb332523ad";
/// Debian packages the build and a walk need: EGL on Mesa's software rasteriser (llvmpipe)
/// for the frames; fontconfig's headers (the plots' font lookup builds against them) and a
/// font for the plots' text; ffmpeg for `--video` (walk.mp4; without it, walk.apng).
const RUN_PACKAGES: &[&str] = &[
    "libegl1",
    "libegl-mesa0",
    "libgl1-mesa-dri",
    "libfontconfig1-dev",
    "fonts-dejavu-core",
    "ffmpeg",
];

/// What the tests need besides [`RUN_PACKAGES`] (whose ffmpeg and ffprobe the MP4 and
/// child-process tests use): headless Chromium (the report pages are loaded in a real browser),
/// Slurm with MUNGE (a single-node cluster runs a sharded sweep), and Xvfb with the X11
/// libraries winit opens (the live viewer is shown on a virtual desktop). No test installs
/// anything; one whose program is missing fails under CI and is a reported skip elsewhere.
const TEST_PACKAGES: &[&str] = &[
    "chromium",
    "slurm-wlm",
    "munge",
    "xvfb",
    "libxkbcommon-x11-0",
    "libxcursor1",
    "libxrandr2",
    "libxi6",
];

/// The workspace root (the folder above `xtask/`).
pub fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

/// What to provision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// Building and running walks.
    Run,
    /// Running the tests too.
    Test,
}

/// Installs whatever is missing; quick when everything is already there.
pub fn provision(purpose: Purpose) -> Result<()> {
    if !(cfg!(target_os = "linux") && cfg!(target_arch = "x86_64")) {
        bail!(
            "provisioning supports Linux x86_64 only; elsewhere point MUJOCO_DYNAMIC_LINK_DIR at \
             a MuJoCo {MUJOCO_VERSION} lib/ folder"
        );
    }
    provision_mujoco()?;
    let mut packages = RUN_PACKAGES.to_vec();
    if purpose == Purpose::Test {
        packages.extend(TEST_PACKAGES);
    }
    provision_debian(&packages)
}

fn provision_mujoco() -> Result<()> {
    let deps = project_root().join(".deps");
    let lib_dir = deps.join(format!("mujoco-{MUJOCO_VERSION}")).join("lib");
    let lib = lib_dir.join(LIB_NAME);
    let link = lib_dir.join("libmujoco.so");
    if lib.is_file() && sha256_file(&lib)? == LIB_SHA256 && link.exists() {
        return Ok(());
    }

    let wheel_dir = deps.join("wheel");
    let wheel = wheel_dir.join(WHEEL_NAME);
    if !(wheel.is_file() && sha256_file(&wheel)? == WHEEL_SHA256) {
        download_wheel(&wheel_dir, &wheel)?;
    }
    extract_lib(&wheel, &lib_dir, &lib, &link)
}

/// Downloads the wheel into `wheel_dir` with pip and checks that `wheel` is it, by SHA-256.
fn download_wheel(wheel_dir: &Path, wheel: &Path) -> Result<()> {
    eprintln!("xtask: downloading the PyPI wheel mujoco=={MUJOCO_VERSION} ...");
    fs::create_dir_all(wheel_dir)?;
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let status = Command::new(&python)
        .args([
            "-m",
            "pip",
            "download",
            "--quiet",
            "--no-deps",
            "--only-binary=:all:",
        ])
        .args([
            "--platform",
            "manylinux_2_28_x86_64",
            "--python-version",
            "3.11",
        ])
        .args(["--implementation", "cp", "--abi", "cp311"])
        .arg(format!("mujoco=={MUJOCO_VERSION}"))
        .arg("--dest")
        .arg(wheel_dir)
        .status()
        .with_context(|| {
            format!("could not run `{python} -m pip` (is Python 3 with pip installed?)")
        })?;
    if !status.success() {
        bail!("`pip download mujoco=={MUJOCO_VERSION}` failed ({status})");
    }
    let got =
        sha256_file(wheel).with_context(|| format!("pip did not write {}", wheel.display()))?;
    if got != WHEEL_SHA256 {
        bail!(
            "{} has SHA-256 {got}, expected {WHEEL_SHA256}",
            wheel.display()
        );
    }
    Ok(())
}

/// Extracts the library from `wheel` into `lib_dir` as `lib` (checked by SHA-256, written
/// through a temporary file), with `link` (`libmujoco.so`) pointing at it.
fn extract_lib(wheel: &Path, lib_dir: &Path, lib: &Path, link: &Path) -> Result<()> {
    eprintln!("xtask: extracting {LIB_NAME} into {}", lib_dir.display());
    let mut archive = zip::ZipArchive::new(fs::File::open(wheel)?)
        .with_context(|| format!("{} is not a zip archive", wheel.display()))?;
    let mut bytes = Vec::new();
    archive
        .by_name(LIB_IN_WHEEL)
        .with_context(|| format!("{LIB_IN_WHEEL} is missing from the wheel"))?
        .read_to_end(&mut bytes)?;
    let got = hex(&Sha256::digest(&bytes));
    if got != LIB_SHA256 {
        bail!("{LIB_IN_WHEEL} has SHA-256 {got}, expected {LIB_SHA256}");
    }
    fs::create_dir_all(lib_dir)?;
    let tmp = lib_dir.join(format!("{LIB_NAME}.tmp"));
    fs::write(&tmp, &bytes)?;
    fs::rename(&tmp, lib)?;
    if link.symlink_metadata().is_ok() {
        fs::remove_file(link)?;
    }
    std::os::unix::fs::symlink(LIB_NAME, link)?;
    Ok(())
}

fn provision_debian(packages: &[&str]) -> Result<()> {
    let missing: Vec<&str> = packages
        .iter()
        .copied()
        .filter(|p| !deb_installed(p))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let list = missing.join(" ");
    if !is_root() {
        bail!(
            "the Debian packages {list} are missing (headless rendering, plots, video, and for \
             the tests a browser and Slurm); install them with:\n  \
             sudo apt-get update && sudo apt-get install -y --no-install-recommends {list}"
        );
    }
    eprintln!("xtask: installing {list} ...");
    let run = |args: &[&str]| -> Result<()> {
        let status = Command::new("apt-get")
            .args(args)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .status()
            .context("could not run apt-get")?;
        if !status.success() {
            bail!("`apt-get {}` failed ({status})", args.join(" "));
        }
        Ok(())
    };
    run(&["update", "-q"])?;
    let mut install = vec!["install", "-y", "-q", "--no-install-recommends"];
    install.extend(missing.iter());
    run(&install)
}

fn deb_installed(package: &str) -> bool {
    Command::new("dpkg-query")
        .args(["-W", "-f=${Status}", package])
        .output()
        .map(|out| String::from_utf8_lossy(&out.stdout).contains("install ok installed"))
        .unwrap_or(false)
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .map(|out| String::from_utf8_lossy(&out.stdout).trim() == "0")
        .unwrap_or(false)
}

fn sha256_file(path: &Path) -> Result<String> {
    let bytes = fs::read(path).with_context(|| format!("could not read {}", path.display()))?;
    Ok(hex(&Sha256::digest(&bytes)))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
