//! physcam's build tasks (as wgpu does with `cargo xtask`):
//!
//! - `cargo xtask serve [--port N]` — builds the release wasm, writes the static site to `dist/`, serves it
//!   on http://127.0.0.1:8080/.
//! - `cargo xtask dist` — the same without serving.
//! - `cargo xtask test` — every test: native (`cargo test`), shader validation, and the browser tests in
//!   headless Chromium for WebGPU and WebGL2 (installing Chromium and the npm packages when missing).
//! - `cargo xtask measure open` — first and repeat visits on both backends for three models, beside
//!   the three.js peer: the open-time table.
//! - `cargo xtask measure room` — a room with 100 students on loopback: latencies, CPU, memory.
//! - `cargo xtask measure` — wasm size, time to first frame and CPU time per frame, for both backends;
//!   ns per physics step native and as wasm.

use std::path::{Path, PathBuf};

mod compress;
mod server;
use std::process::{Command, ExitCode};
use std::time::Instant;

type Result<T = ()> = std::result::Result<T, String>;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_default()
}

fn step(text: &str) {
    println!("\x1b[1m[xtask]\x1b[0m {text}");
}

fn run(cmd: &mut Command) -> Result {
    let shown = format!("{cmd:?}");
    let status = cmd.status().map_err(|e| format!("could not run {shown}: {e}"))?;
    if status.success() { Ok(()) } else { Err(format!("{shown} failed with {status}")) }
}

fn have(program: &str) -> bool {
    Command::new("sh").arg("-c").arg(format!("command -v {program} >/dev/null 2>&1")).status().is_ok_and(|s| s.success())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let port = args.iter().position(|a| a == "--port").and_then(|i| args.get(i + 1)).and_then(|p| p.parse().ok()).unwrap_or(8080u16);
    let result = match args.first().map(String::as_str) {
        Some("dist") => dist().map(|_| ()),
        Some("serve") => dist().and_then(|dir| serve(&dir, port)),
        Some("test") => test(),
        // `measure step`: only the physics step's cost (a minute instead of a quarter hour).
        Some("measure") if args.get(1).map(String::as_str) == Some("step") => browser_prerequisites().and_then(|()| step_cost()),
        // `measure room`: a room with 100 students and a phone on loopback (native, seconds).
        Some("measure") if args.get(1).map(String::as_str) == Some("room") => room_figures(),
        // `measure open`: first and repeat visits, both backends, three models, beside three.js.
        Some("measure") if args.get(1).map(String::as_str) == Some("open") => open_figures(),
        Some("measure") => measure(),
        _ => Err("usage: cargo xtask serve [--port N] | dist | test | measure [step | room | open]".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Builds the wasm in release, runs wasm-bindgen, writes `dist/`.
fn dist() -> Result<PathBuf> {
    let root = root();
    step("checking the wasm32 target");
    if have("rustup") {
        run(Command::new("rustup").args(["target", "add", "wasm32-unknown-unknown"]))?;
    }
    let dist = root.join("dist");
    // Two builds: WebGPU only (what a WebGPU browser fetches), and with the WebGL2 backend too,
    // fetched only where WebGPU is missing (the first frame's download is the WebGPU build alone).
    for (dir, features) in [("pkg", &["--no-default-features"][..]), ("pkg-webgl2", &[][..])] {
        step(&format!("building the viewer for {dir}/ (release wasm; a clean build takes a few minutes)"));
        let t = Instant::now();
        run(Command::new(env!("CARGO"))
            .current_dir(&root)
            .args(["build", "-p", "physcam-viewer", "--target", "wasm32-unknown-unknown", "--profile", "wasm-release"])
            .args(features))?;
        step(&format!("wasm built in {:.0} s", t.elapsed().as_secs_f64()));
        let wasm = root.join("target/wasm32-unknown-unknown/wasm-release/physcam_viewer.wasm");
        let pkg = dist.join(dir);
        std::fs::create_dir_all(&pkg).map_err(|e| format!("cannot create {}: {e}", pkg.display()))?;
        step("running wasm-bindgen");
        let mut b = wasm_bindgen_cli_support::Bindgen::new();
        // PHYSCAM_KEEP_NAMES=1 keeps the function names, for a browser profile that names them.
        let names = std::env::var_os("PHYSCAM_KEEP_NAMES").is_some_and(|v| v == "1");
        b.input_path(&wasm)
            .web(true)
            .map_err(|e| e.to_string())?
            .remove_name_section(!names)
            .remove_producers_section(true)
            .typescript(false);
        b.generate(&pkg).map_err(|e| format!("wasm-bindgen: {e}"))?;
    }
    std::fs::create_dir_all(dist.join("decoders")).map_err(|e| format!("cannot create dist/decoders: {e}"))?;
    // The mesh decoders and their glue load only for compressed files (web/decoders/README.md).
    for (from, to) in [
        ("index.html", "index.html"),
        ("web/physcam.d.ts", "physcam.d.ts"),
        ("web/scene-worker.js", "scene-worker.js"),
        ("web/image-decode.js", "image-decode.js"),
        ("web/gltf-decode.js", "gltf-decode.js"),
        ("web/decoders/meshopt_decoder.module.js", "decoders/meshopt_decoder.module.js"),
        ("web/decoders/draco_wasm_wrapper.js", "decoders/draco_wasm_wrapper.js"),
        ("web/decoders/draco_decoder.wasm", "decoders/draco_decoder.wasm"),
    ] {
        std::fs::copy(root.join(from), dist.join(to)).map_err(|e| format!("copying {from}: {e}"))?;
    }
    bundle_page(&root, &dist)?;
    let size = std::fs::metadata(dist.join("pkg/physcam_viewer_bg.wasm")).map(|m| m.len()).unwrap_or(0);
    let t = Instant::now();
    let (br, gz) = compress::precompress(&dist)?;
    step(&format!(
        "dist/ written: wasm {:.2} MB ({:.2} MB as .br, {:.2} MB as .gz; precompressed in {:.0} s)",
        size as f64 / 1e6,
        br as f64 / 1e6,
        gz as f64 / 1e6,
        t.elapsed().as_secs_f64()
    ));
    Ok(dist)
}

/// The page's modules (`web/physcam.js` and what it imports) as one `dist/physcam.js`, bundled by
/// the esbuild of `web/package.json`: no request before the first frame waits on another. The
/// decoders a file may need load on demand and stay apart. Without npm (a machine with only Rust),
/// the modules are copied as they are: the same page, with a few more requests.
fn bundle_page(root: &Path, dist: &Path) -> Result {
    let web = root.join("web");
    let esbuild = web.join("node_modules/.bin/esbuild");
    if !esbuild.exists() && have("npm") {
        step("installing the web packages (npm ci in web/; esbuild bundles the page)");
        if let Err(e) = run(Command::new("npm").current_dir(&web).args(["ci", "--no-audit", "--no-fund"])) {
            step(&format!("{e}: the page's modules are copied unbundled instead"));
        }
    }
    if esbuild.exists() {
        step("bundling the page's modules into dist/physcam.js (esbuild)");
        // What an unbundled copy left: not served, not compressed.
        for stale in ["scenes.js", "screen.js", "motion.js"] {
            for ext in ["", ".br", ".gz"] {
                let _ = std::fs::remove_file(dist.join(format!("{stale}{ext}")));
            }
        }
        let _ = std::fs::remove_dir_all(dist.join("page"));
        return run(Command::new(&esbuild).current_dir(&web).args([
            "physcam.js".into(),
            "--bundle".into(),
            "--format=esm".into(),
            "--minify-syntax".into(),
            "--minify-whitespace".into(),
            "--external:./gltf-decode.js".into(),
            "--external:./image-decode.js".into(),
            "--log-level=warning".into(),
            format!("--outfile={}", dist.join("physcam.js").display()),
        ]));
    }
    step("npm is not installed: the page's modules are copied unbundled (a few more requests before the first frame)");
    std::fs::create_dir_all(dist.join("page")).map_err(|e| format!("cannot create dist/page: {e}"))?;
    let mut modules: Vec<PathBuf> = ["physcam.js", "scenes.js", "screen.js", "motion.js"].iter().map(PathBuf::from).collect();
    for entry in std::fs::read_dir(web.join("page")).map_err(|e| format!("web/page: {e}"))?.flatten() {
        modules.push(Path::new("page").join(entry.file_name()));
    }
    for m in modules {
        std::fs::copy(web.join(&m), dist.join(&m)).map_err(|e| format!("copying web/{}: {e}", m.display()))?;
    }
    Ok(())
}

fn serve(dist: &Path, port: u16) -> Result {
    let port = server::start(vec![("/".into(), dist.to_path_buf())], port)?;
    step(&format!("serving dist/ at http://127.0.0.1:{port}/  (Ctrl+C to stop)"));
    loop {
        std::thread::park();
    }
}

/// Installs what the browser tests need: Debian's Chromium and the npm test packages.
fn browser_prerequisites() -> Result {
    let root = root();
    if !Path::new("/usr/bin/chromium").exists() {
        step("installing Chromium (apt-get)");
        run(Command::new("apt-get").arg("update"))?;
        run(Command::new("apt-get").args(["install", "-y", "chromium", "chromium-driver"]))?;
    }
    let packages = ["playwright-core", "gltf-validator", "three", "esbuild", "gltfpack", "@gltf-transform/cli", "typescript"];
    if packages.iter().any(|p| !root.join("web/node_modules").join(p).exists()) {
        step("installing the npm test packages (web/)");
        run(Command::new("npm").current_dir(root.join("web")).args(["ci", "--no-audit", "--no-fund"]))?;
    }
    Ok(())
}

fn browser_tests(dist: &Path, script: &str, extra: &[&str]) -> Result {
    let root = root();
    let port = server::start(vec![("/fixtures/".into(), root.join("web/tests/fixtures")), ("/".into(), dist.to_path_buf())], 0)?;
    let url = format!("http://127.0.0.1:{port}/");
    step(&format!("browser tests against {url}"));
    run(Command::new("node").current_dir(root.join("web")).args(extra).arg(script).env("PHYSCAM_URL", &url))
}

fn test() -> Result {
    let root = root();
    step("native tests (cargo test): dynamics, camsim, input, scene, core, shaders");
    run(Command::new(env!("CARGO")).current_dir(&root).args(["test", "--quiet"]))?;
    let dist = dist()?;
    browser_prerequisites()?;
    step("type-checking the page API's example against web/physcam.d.ts, what dist ships (tsc)");
    run(Command::new(root.join("web/node_modules/.bin/tsc")).current_dir(root.join("web")).args(["-p", "tests/tsconfig.json"]))?;
    peer(&dist)?;
    browser_tests(
        &dist,
        "tests/viewer.test.mjs",
        &[
            "--test",
            "--test-concurrency=1",
            "tests/devices.test.mjs",
            "tests/takes.test.mjs",
            "tests/classroom.test.mjs",
            "tests/files.test.mjs",
            "tests/screens.test.mjs",
            "tests/api.test.mjs",
            "tests/big.test.mjs",
            "tests/rooms.test.mjs",
        ],
    )
}

/// The three.js peer (`web/peer/`, bundled with esbuild) and the model both open, in `dist/`.
fn peer(dist: &Path) -> Result {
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
fn open_figures() -> Result {
    let dist = dist()?;
    browser_prerequisites()?;
    peer(&dist)?;
    browser_tests(&dist, "tests/measure-open.mjs", &[])
}

fn measure() -> Result {
    let dist = dist()?;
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
    browser_tests(&dist, "tests/measure.mjs", &[])?;
    peer(&dist)?;
    browser_tests(&dist, "tests/measure-peer.mjs", &[])?;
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
fn room_figures() -> Result {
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
fn step_cost() -> Result {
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
