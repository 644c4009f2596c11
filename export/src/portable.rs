//! The packed linux64 binary: built against an old glibc with cargo-zigbuild (zig as the linker,
//! the host target pinned to glibc 2.17) in the `fmu` profile (release without debug info), or, when
//! cargo-zigbuild is missing, against the host's glibc.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

/// Oldest glibc the packed binary runs on: Rust's own floor for x86_64-unknown-linux-gnu, and the
/// glibc of RHEL/CentOS 7 and manylinux2014.
pub const GLIBC_BASELINE: &str = "2.17";
const TARGET: &str = "x86_64-unknown-linux-gnu";
const PROFILE: &str = "fmu";

/// The built cdylib and how it was built.
pub struct Library {
    pub path: PathBuf,
    pub how: String,
}

/// `cargo-zigbuild` on PATH or in the workspace's `.venv/bin` (where scripts/setup-env puts it).
fn zigbuild(root: &Path) -> Option<PathBuf> {
    let venv = root.join(".venv/bin");
    std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .unwrap_or_default()
        .into_iter()
        .chain([venv])
        .map(|d| d.join("cargo-zigbuild"))
        .find(|p| p.is_file())
}

/// bindgen (in fmi-sys' build script) parses the FMI headers for the zig target without the
/// compiler's own headers; give it libclang's and the host's (only standard C types are used).
fn bindgen_includes() -> String {
    let clang = std::fs::read_dir("/usr/lib")
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("llvm-"))
        .flat_map(|e| {
            std::fs::read_dir(e.path().join("lib/clang"))
                .into_iter()
                .flatten()
                .flatten()
        })
        .map(|e| e.path().join("include"))
        .find(|p| p.join("stddef.h").is_file());
    let mut dirs: Vec<PathBuf> = clang.into_iter().collect();
    dirs.extend([
        PathBuf::from("/usr/include"),
        PathBuf::from(format!("/usr/include/{}", "x86_64-linux-gnu")),
    ]);
    dirs.iter()
        .map(|d| format!("-I{}", d.display()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Where cargo puts its build output: `CARGO_TARGET_DIR` when set (relative to the root), else
/// `<root>/target`.
fn target_dir(root: &Path) -> std::path::PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => root.join(d),
        _ => root.join("target"),
    }
}

pub fn build(root: &Path) -> Result<Library> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let (mut cmd, dir, how) = match zigbuild(root) {
        Some(zig) => {
            let mut cmd = Command::new(&zig);
            let target = format!("{TARGET}.{GLIBC_BASELINE}");
            cmd.args(["zigbuild", "--target", &target]).env(
                format!("BINDGEN_EXTRA_CLANG_ARGS_{TARGET}"),
                bindgen_includes(),
            );
            if let Some(bin) = zig.parent() {
                // ziglang's `python -m ziglang` lives beside cargo-zigbuild in the venv.
                let path = std::env::var_os("PATH").unwrap_or_default();
                let mut dirs = vec![bin.to_path_buf()];
                dirs.extend(std::env::split_paths(&path));
                cmd.env("PATH", std::env::join_paths(dirs)?);
            }
            (
                cmd,
                target_dir(root).join(TARGET).join(PROFILE),
                format!(
                    "cargo-zigbuild, glibc {GLIBC_BASELINE} baseline ({})",
                    zig.display()
                ),
            )
        }
        None => {
            let mut cmd = Command::new(&cargo);
            cmd.arg("build");
            (
                cmd,
                target_dir(root).join(PROFILE),
                "cargo build against the host glibc (cargo-zigbuild not found: run scripts/setup-env)".to_string(),
            )
        }
    };
    let status = cmd
        .args(["--profile", PROFILE, "--lib", "-p", "mr-seat-fmu"])
        .current_dir(root)
        .status()
        .context("running the cdylib build")?;
    if !status.success() {
        bail!("building the cdylib failed ({status}): {how}");
    }
    let path = dir.join("libmr_seat_fmu.so");
    if !path.is_file() {
        bail!("the cdylib was not found at {}", path.display());
    }
    Ok(Library { path, how })
}
