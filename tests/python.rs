//! The Python package for real: a fresh venv, `pip install` of maturin, numpy, pytest and
//! `crates/python` (a debug build through maturin), then its pytest suite, which compares the
//! Python time series and sweep results with this build's `wakesim` binary bit for bit.
//! Without python3 + venv + pip it says why and passes, unless `WAKESIM_REQUIRE_PYTHON` is set
//! (CI sets it), then it fails.

use std::path::Path;
use std::process::Command;

fn skip_or_fail(why: &str) {
    if std::env::var_os("WAKESIM_REQUIRE_PYTHON").is_some() {
        panic!("WAKESIM_REQUIRE_PYTHON is set but {why}");
    }
    eprintln!(
        "skipping the Python package test: {why} (set WAKESIM_REQUIRE_PYTHON to fail instead)"
    );
}

fn run(cmd: &mut Command, what: &str) -> bool {
    match cmd.status() {
        Ok(s) if s.success() => true,
        Ok(s) => panic!("{what}: exit {s}"),
        Err(e) => panic!("{what}: cannot start: {e}"),
    }
}

#[test]
fn python_package_builds_and_its_pytest_suite_passes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let venv_ok = Command::new("python3")
        .args(["-c", "import venv, ensurepip"])
        .status()
        .is_ok_and(|s| s.success());
    if !venv_ok {
        skip_or_fail("python3 with venv and ensurepip is not available");
        return;
    }
    let tmp = tempfile::tempdir().expect("temp dir");
    let venv = tmp.path().join("venv");
    run(
        Command::new("python3").arg("-m").arg("venv").arg(&venv),
        "python3 -m venv",
    );
    let py = venv.join("bin").join("python");
    run(
        Command::new(&py).args([
            "-m",
            "pip",
            "install",
            "-q",
            "maturin>=1.9,<2",
            "numpy",
            "pytest",
        ]),
        "pip install maturin numpy pytest",
    );
    // Its own target directory: the outer `cargo test` may hold the workspace's build lock, and
    // the extension's features differ from the workspace build's. Kept between runs.
    let target = root.join("target").join("python");
    let t0 = std::time::Instant::now();
    run(
        Command::new(&py)
            .args(["-m", "pip", "install", "-q"])
            .arg(root.join("crates").join("python"))
            .env("CARGO_TARGET_DIR", &target)
            .env("MATURIN_PEP517_ARGS", "--profile dev"),
        "pip install ./crates/python",
    );
    eprintln!(
        "pip install ./crates/python: {:.0} s",
        t0.elapsed().as_secs_f64()
    );
    let t1 = std::time::Instant::now();
    run(
        Command::new(&py)
            .args(["-m", "pytest", "-q"])
            .arg(root.join("crates").join("python").join("tests"))
            .env("WAKESIM_BIN", wakesim_e2e::wakesim_bin())
            .current_dir(tmp.path()),
        "pytest crates/python/tests",
    );
    eprintln!("pytest: {:.0} s", t1.elapsed().as_secs_f64());
}
