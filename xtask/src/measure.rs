//! `cargo xtask measure [step | room | open]`: figures, not tests (docs/performance.md says what
//! each one is and how it is taken).

use std::path::Path;
use std::process::Command;

use crate::{Precompress, Result, browser_prerequisites, browser_tests, dist, have, root, run, server, step};

/// A figures script (not a test) against `dist`, with one environment variable set.
fn figures(dist: &Path, script: &str, (key, value): (&str, &str)) -> Result {
    let root = root();
    let port = server::start(vec![("/".into(), dist.to_path_buf())], 0)?;
    let url = format!("http://127.0.0.1:{port}/");
    step(&format!("{script} against {url}"));
    run(Command::new("node").current_dir(root.join("web")).arg(script).env("PHYSCAM_URL", &url).env(key, value))
}

/// The three.js peer (`web/peer/`, bundled with esbuild) and the model both open, in `dist/`.
pub(crate) fn peer(dist: &Path) -> Result {
    let root = root();
    step("building the three.js peer (esbuild) and the models both open (the knot, the CAD-like assembly)");
    let out = dist.join("peer");
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
    // three-viewer: the load-time peer; three-look: the materials comparison (files.test.mjs).
    for name in ["three-viewer", "three-look"] {
        std::fs::copy(root.join(format!("web/peer/{name}.html")), out.join(format!("{name}.html"))).map_err(|e| e.to_string())?;
        run(Command::new("node_modules/.bin/esbuild").current_dir(root.join("web")).args([
            format!("peer/{name}.js"),
            "--bundle".into(),
            "--minify".into(),
            "--format=esm".into(),
            format!("--outfile={}", out.join(format!("{name}.js")).display()),
        ]))?;
    }
    run(Command::new(env!("CARGO"))
        .current_dir(&root)
        .args(["run", "--quiet", "-p", "physcam-scene", "--features", "writer", "--example", "write_measure_model", "--"])
        .arg(dist.join("measure/knot.glb"))
        .arg(dist.join("measure/cad.glb")))
}

/// The open-time table: first and repeat visit, both backends, the default scene, the knot and
/// the CAD-like model, interleaved with the three.js peer (web/tests/measure-open.mjs).
pub(crate) fn open_figures() -> Result {
    let dist = dist(Precompress::Yes)?;
    browser_prerequisites()?;
    peer(&dist)?;
    // Alone, the table takes twice the whole measure's share, so that each row has its seven loads
    // (three were too few to tell one hour's noise from a change); OPEN_BUDGET_S set by hand wins.
    let budget = std::env::var("OPEN_BUDGET_S").unwrap_or_else(|_| "480".into());
    figures(&dist, "tests/measure-open.mjs", ("OPEN_BUDGET_S", &budget))
}

pub(crate) fn all() -> Result {
    let dist = dist(Precompress::Yes)?;
    browser_prerequisites()?;
    let size = |name: &str| std::fs::metadata(dist.join(name)).map(|m| m.len() as f64 / 1e6).map_err(|e| format!("{name}: {e}"));
    let gzip9 = {
        let out = Command::new("gzip").arg("-9c").arg(dist.join("pkg/physcam_viewer_bg.wasm")).output().map_err(|e| e.to_string())?;
        out.stdout.len() as f64 / 1e6
    };
    // What a WebGPU browser fetches before the first frame of the default scene.
    let first = ["index.html", "physcam.js", "pkg/physcam_viewer.js", "pkg/physcam_viewer_bg.wasm"];
    let total = |ext: &str| first.iter().map(|f| size(&format!("{f}{ext}"))).sum::<Result<f64>>();
    println!(
        "WebGPU wasm: raw {:.2} MB, served as brotli {:.2} MB or gzip {:.2} MB (zopfli; gzip -9 gives {gzip9:.2} MB); \
         before the first frame in all: brotli {:.2} MB, gzip {:.2} MB",
        size("pkg/physcam_viewer_bg.wasm")?,
        size("pkg/physcam_viewer_bg.wasm.br")?,
        size("pkg/physcam_viewer_bg.wasm.gz")?,
        total(".br")?,
        total(".gz")?,
    );
    // One load a backend for the download and the frame figures, and one of the peer for its CPU
    // per frame: the open times, interleaved five times each, are `measure open`'s table.
    figures(&dist, "tests/measure.mjs", ("MEASURE_RUNS", "1"))?;
    peer(&dist)?;
    figures(&dist, "tests/measure-peer.mjs", ("PEER_RUNS", "1"))?;
    browser_tests(&dist, "tests/measure-open.mjs", &[])?;
    step_cost()?;
    room_figures()?;
    step("takes: size per minute, seeking in a 10-minute take (native)");
    run(Command::new(env!("CARGO")).current_dir(root()).args([
        "run",
        "--quiet",
        "--release",
        "-p",
        "physcam-dynamics",
        "--features",
        "serde",
        "--example",
        "take_figures",
    ]))
}

/// A room's figures: the release server in its own process, a lecturer, 100 students and a phone
/// on loopback (crate/server/examples/room_figures.rs).
pub(crate) fn room_figures() -> Result {
    step("rooms: a lecturer, 100 students and a phone on loopback");
    let root = root();
    run(Command::new(env!("CARGO")).current_dir(&root).args([
        "build",
        "--quiet",
        "--release",
        "-p",
        "physcam-server",
        "--bins",
        "--example",
        "room_figures",
    ]))?;
    run(&mut Command::new(root.join("target/release/examples/room_figures")))
}

/// ns per prepared physics step, native (release) and as wasm (the shipped `wasm-release` profile
/// and the page's `simd128`, as wasm32-wasip1) run by node:wasi and by the page's browser, with the
/// ratios. The target (≤ 1.5×) is judged in the browser: that is where the page runs the step, and
/// node 20's V8 is years older than Chromium 156's.
pub(crate) fn step_cost() -> Result {
    let root = root();
    step("physics step cost: native, and wasm under node:wasi and in Chromium");
    if have("rustup") {
        run(Command::new("rustup").args(["target", "add", "wasm32-wasip1"]))?;
    }
    let cargo = |args: &[&str]| run(Command::new(env!("CARGO")).current_dir(&root).args(args));
    cargo(&["build", "--quiet", "--release", "-p", "physcam-step-timing"])?;
    // The page's wasm flags (`.cargo/config.toml`), in a target dir of its own so that switching
    // them does not rebuild the other wasip1 outputs.
    run(Command::new(env!("CARGO")).current_dir(&root).env("CARGO_TARGET_WASM32_WASIP1_RUSTFLAGS", "-Ctarget-feature=+simd128").args([
        "build",
        "--quiet",
        "--profile",
        "wasm-release",
        "--target",
        "wasm32-wasip1",
        "-p",
        "physcam-step-timing",
        "--target-dir",
        "target/step-timing",
    ]))?;
    let wasm = root.join("target/step-timing/wasm32-wasip1/wasm-release/physcam-step-timing.wasm");
    let output = |cmd: &mut Command| -> Result<String> {
        let out = cmd.env("STEPS", "300000").output().map_err(|e| format!("could not run {cmd:?}: {e}"))?;
        if !out.status.success() {
            return Err(format!("{cmd:?} failed: {}", String::from_utf8_lossy(&out.stderr)));
        }
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    };
    let in_web = |script: &str| {
        let mut cmd = Command::new("node");
        // --no-liftoff: optimised code from the start, as browser-step.mjs asks of Chromium.
        cmd.current_dir(root.join("web")).args(["--no-warnings", "--no-liftoff"]).arg(script).arg(&wasm);
        cmd
    };
    let parse = |text: &str| -> Vec<(String, f64)> {
        text.lines()
            .filter_map(|l| {
                let mut f = l.split_whitespace();
                let (name, integrator, ns) = (f.next()?, f.next()?, f.next()?.parse().ok()?);
                Some((format!("{name} {integrator}"), ns))
            })
            .collect()
    };
    // Five interleaved rounds, the fastest of each row kept: this machine's speed drifts by tens
    // of percent for tens of seconds at a time, which a round or three of each would read as a ratio.
    let fastest = |into: &mut Vec<(String, f64)>, run: Vec<(String, f64)>| {
        if into.is_empty() {
            *into = run;
        } else {
            for ((_, best), (_, ns)) in into.iter_mut().zip(run) {
                *best = best.min(ns);
            }
        }
    };
    let (mut native, mut node, mut browser) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..5 {
        fastest(&mut native, parse(&output(&mut Command::new(root.join("target/release/physcam-step-timing")))?));
        fastest(&mut node, parse(&output(&mut in_web("tests/wasi-step.mjs"))?));
        fastest(&mut browser, parse(&output(&mut in_web("tests/browser-step.mjs"))?));
    }
    println!("{:<34} {:>9} {:>16} {:>16}", "preset, integrator (prepared)", "native", "wasm, node 20", "wasm, Chromium");
    let (mut worst_node, mut worst_browser): (f64, f64) = (0.0, 0.0);
    for (((name, n), (_, w)), (_, b)) in native.iter().zip(&node).zip(&browser) {
        println!("{name:<34} {n:>7.1}ns {w:>7.1}ns {:>5.2}× {b:>7.1}ns {:>5.2}×", w / n, b / n);
        worst_node = worst_node.max(w / n);
        worst_browser = worst_browser.max(b / n);
    }
    println!("wasm / native, worst: Chromium {worst_browser:.2}× (target ≤ 1.5×), node 20 {worst_node:.2}×");
    Ok(())
}
