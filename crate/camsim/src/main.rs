//! `camsim`: runs the physcam camera without a browser.
//!
//! ```text
//! camsim run --params P.json --input I.csv [--dt SECONDS] [--every SECONDS] [--start …]
//!            [--max-steps N] [--max-rows N] [--scene FILE.glb]
//! camsim replay TAKE.json [--every SECONDS] [--scene FILE.glb]
//! camsim verify TAKE.json [--scene FILE.glb]
//! camsim presets
//! camsim preset NAME
//! camsim --help
//! ```
//! Output CSV: `t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,static_mask`. Every error is one line on
//! stderr (user text quoted, escaped and shortened) and exit code 2; `verify` exits 1 when the
//! take's path differs from its recomputation.

use std::io::{self, Write};
use std::process::ExitCode;

use physcam_dynamics::quote::{quote, shown};
use physcam_dynamics::take::{Player, Take};
use physcam_dynamics::{CameraState, DEFAULT_STEP, DistanceField, EmptyScene, PRESETS, Params, ScaledField, preset, replay};

const USAGE: &str = "usage: camsim run --params P.json --input I.csv [--dt SECONDS] [--every SECONDS] [--start P,Q[,V,W]]
                  [--max-steps N] [--max-rows N] [--scene FILE.glb]
       camsim replay TAKE.json [--every SECONDS] [--scene FILE.glb]
       camsim verify TAKE.json [--scene FILE.glb]
       camsim presets
       camsim preset NAME

run      replays the input CSV (t,fx,fy,fz,tx,ty,tz[,brake]) through the parameter document and
         prints t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,static_mask
--dt     the physics step, s (default 1/120, at most 10)
--every  the output interval, s (default: every step, at most 10)
--start  px,py,pz,qw,qx,qy,qz[,vx,vy,vz,wx,wy,wz]: start pose (|p| <= 1e9 m) and motion
         (|v| <= 1e6 m/s, |w| <= 1e6 rad/s)
--max-steps  refuse runs of more physics steps than this (default 1e8, about ten seconds)
--max-rows   refuse runs that print more rows than this (default 1e6, about 150 MB)

replay   recomputes a take (the viewer's Takes panel saves them) from its start and drives and
         prints the same columns in world metres, time from the take's start: the take's own
         samples, or with --every the first step at or after each multiple of SECONDS
verify   exits 0 when the take's stored path equals its recomputation to the bit, else 1 and
         the first differing sample
--scene  the glTF scene (world metres): with run, the scene flown in (the viscosity field reads
         its distances, the floor stands on its ground; without it, empty space: nothing to stand
         on); with replay and verify, the scene the take was recorded in, for takes that use the
         field or the floor (a take on the viewer's default scene needs none)";

/// One line saying where the usage is, for errors.
const SEE_HELP: &str = "see `camsim --help`";
/// Default `--max-steps`.
const MAX_STEPS: f64 = 1e8;
/// Default `--max-rows`.
const MAX_ROWS: f64 = 1e6;
/// The largest start position, m, and start speed or rate (m/s, rad/s).
const MAX_START_POSITION: f64 = 1e9;
const MAX_START_SPEED: f64 = 1e6;

/// The output header.
const OUTPUT_HEADER: &str = "t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,static_mask";

/// How a command ended badly.
enum Failure {
    /// Bad input or arguments: exit 2.
    Usage(String),
    /// `verify` found a difference: exit 1.
    Differs(String),
}

impl From<String> for Failure {
    fn from(s: String) -> Self {
        Self::Usage(s)
    }
}

impl From<&str> for Failure {
    fn from(s: &str) -> Self {
        Self::Usage(s.to_owned())
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(message)) => {
            eprintln!("camsim: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Differs(message)) => {
            eprintln!("camsim: {message}");
            ExitCode::from(1)
        }
    }
}

fn seconds(flag: &str, value: Option<&String>) -> Result<f64, String> {
    let value = value.ok_or_else(|| format!("{flag} needs a value in seconds"))?;
    match value.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 && x <= 10.0 => Ok(x),
        _ => Err(format!("{flag} must be a number of seconds above 0 and at most 10, got {}", quote(value))),
    }
}

fn count(flag: &str, value: Option<&String>) -> Result<f64, String> {
    let value = value.ok_or_else(|| format!("{flag} needs a number"))?;
    match value.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 1.0 => Ok(x.floor()),
        _ => Err(format!("{flag} must be a number of at least 1, got {}", quote(value))),
    }
}

fn run(args: &[String]) -> Result<(), Failure> {
    let mut out = io::BufWriter::new(io::stdout().lock());
    let written = match args.first().map(String::as_str) {
        Some("presets") if args.len() == 1 => PRESETS.iter().try_for_each(|p| writeln!(out, "{:<22} {}", p.name, p.comment)),
        Some("preset") => {
            let name = args.get(1).ok_or("preset needs a NAME; `camsim presets` lists them")?;
            if args.len() > 2 {
                return Err(format!("unexpected argument {}; {SEE_HELP}", quote(&args[2])).into());
            }
            let p = preset(name).ok_or_else(|| {
                format!("no preset named {}; known: {}", quote(name), PRESETS.iter().map(|p| p.name).collect::<Vec<_>>().join(", "))
            })?;
            writeln!(out, "{}", (p.build)().to_json())
        }
        Some("run") => return simulate(&args[1..], &mut out).map_err(Failure::Usage),
        Some("replay") => return take_command(&args[1..], false, &mut out),
        Some("verify") => return take_command(&args[1..], true, &mut out),
        Some("-h" | "--help" | "help") => writeln!(out, "{USAGE}"),
        Some(other) => return Err(format!("unknown command {}; {SEE_HELP}", quote(other)).into()),
        None => return Err(format!("no command given (usage: camsim run | replay | verify | presets | preset NAME); {SEE_HELP}").into()),
    };
    Ok(written.and_then(|()| out.flush()).map_err(|e| format!("writing the output: {e}"))?)
}

/// `replay` and `verify`.
fn take_command(args: &[String], verify: bool, out: &mut impl Write) -> Result<(), Failure> {
    let (mut path, mut every, mut scene_path) = (None, None, None);
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--every" if !verify => every = Some(seconds("--every", it.next())?),
            "--scene" => scene_path = Some(it.next().ok_or("--scene needs a .glb or .gltf file")?),
            other if !other.starts_with("--") && path.is_none() => path = Some(other),
            other => return Err(format!("unknown argument {}; {SEE_HELP}", quote(other)).into()),
        }
    }
    let command = if verify { "verify" } else { "replay" };
    let path = path.ok_or_else(|| format!("{command} needs a take file (TAKE.json); {SEE_HELP}"))?;
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {}", shown(path), first_line(&e.to_string())))?;
    let take = Take::from_json(&text).map_err(|e| format!("{}: {}", shown(path), first_line(&e.to_string())))?;
    let loaded = match scene_path {
        Some(p) => {
            let bytes = std::fs::read(p).map_err(|e| format!("cannot read {}: {}", shown(p), first_line(&e.to_string())))?;
            Some(physcam_scene::load(&bytes).map_err(|e| format!("{}: {}", shown(p), first_line(&e.to_string())))?)
        }
        // A take on the built-in scene replays against it: camsim has it too.
        None if take.needs_scene() && take.scene.name == physcam_scene::DEFAULT_SCENE_NAME && take.scene.url.is_none() => {
            Some(physcam_scene::default_scene().map_err(|e| format!("the built-in default scene: {e}"))?)
        }
        None if take.needs_scene() => {
            let uses = match (take.layers.iter().any(|l| l.params.field.enabled), take.layers.iter().any(|l| l.params.floor)) {
                (true, true) => "the viscosity field and the floor, which read",
                (true, false) => "the viscosity field, which reads distances to",
                _ => "the floor, which stands on the ground of",
            };
            return Err(format!(
                "{}: the take uses {uses} its scene ({}); pass it with --scene FILE.glb",
                shown(path),
                quote(&take.scene.name)
            )
            .into());
        }
        None => None,
    };
    let world: &dyn DistanceField = match &loaded {
        Some(s) => s,
        None => &EmptyScene,
    };
    let scene = ScaledField { scene: world, scale: take.scene.scale };
    if verify {
        return match take.verify(&scene) {
            Ok(()) => {
                let written =
                    writeln!(out, "ok: {} samples over {} s equal the recomputation to the bit", take.path.len(), take.duration());
                Ok(written.and_then(|()| out.flush()).map_err(|e| format!("writing the output: {e}"))?)
            }
            Err(m) => Err(Failure::Differs(format!("{}: {m}", shown(path)))),
        };
    }
    let mut result = writeln!(out, "{OUTPUT_HEADER}");
    let mut player = Player::new(&take);
    let scale = take.scene.scale;
    let mut emit = |s: &CameraState, t: f64, out: &mut dyn Write| {
        if result.is_ok() {
            let mut w = *s;
            w.time = t;
            w.position *= scale;
            w.linear_velocity *= scale;
            result = write_row(out, &w);
        }
    };
    emit(player.state(), 0.0, out);
    let mut next = every;
    for k in 1..=take.steps.count() {
        player.advance(&take, &scene, None);
        let t = player.time_at(k);
        let due = match (every, next) {
            (Some(e), Some(n)) if t >= n - 1e-9 * e => {
                next = Some((((t + 1e-9 * e) / e).floor() + 1.0) * e);
                true
            }
            (Some(_), _) => k == take.steps.count(),
            (None, _) => take.is_sample_step(k),
        };
        if due {
            emit(player.state(), t, out);
        }
    }
    Ok(result.and_then(|()| out.flush()).map_err(|e| format!("writing the output: {e}"))?)
}

fn simulate(args: &[String], out: &mut impl Write) -> Result<(), String> {
    let (mut params_path, mut input_path, mut dt, mut every) = (None, None, DEFAULT_STEP, None);
    let (mut max_steps, mut max_rows) = (MAX_STEPS, MAX_ROWS);
    let mut start = CameraState::default();
    let mut scene_path: Option<&String> = None;
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--params" => params_path = Some(it.next().ok_or("--params needs a file")?),
            "--input" => input_path = Some(it.next().ok_or("--input needs a file")?),
            "--dt" => dt = seconds("--dt", it.next())?,
            "--every" => every = Some(seconds("--every", it.next())?),
            "--start" => start = start_state(it.next())?,
            "--max-steps" => max_steps = count("--max-steps", it.next())?,
            "--max-rows" => max_rows = count("--max-rows", it.next())?,
            "--scene" => scene_path = Some(it.next().ok_or("--scene needs a .glb or .gltf file")?),
            other => return Err(format!("unknown argument {}; {SEE_HELP}", quote(other))),
        }
    }
    let params_path = params_path.ok_or_else(|| format!("run needs --params P.json; {SEE_HELP}"))?;
    let input_path = input_path.ok_or_else(|| format!("run needs --input I.csv; {SEE_HELP}"))?;
    let read =
        |path: &str| std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {}", shown(path), first_line(&e.to_string())));
    let params = Params::from_json(&read(params_path)?).map_err(|e| format!("{}: {}", shown(params_path), first_line(&e.to_string())))?;
    let rows = replay::parse_csv(&read(input_path)?).map_err(|e| format!("{}: {}", shown(input_path), first_line(&e.to_string())))?;
    let (steps, outputs) = replay::size(&params, &rows, dt, every);
    let end = rows.last().map_or(0.0, |r| r.at);
    if steps > max_steps {
        return Err(format!(
            "the run needs about {steps:.3e} physics steps ({end} s at --dt {dt}), more than the limit of {max_steps:.0}; use a larger --dt or raise --max-steps"
        ));
    }
    if outputs > max_rows {
        return Err(format!(
            "the run would print about {outputs:.3e} rows ({end} s every {} s), more than the limit of {max_rows:.0}; use a larger --every or raise --max-rows",
            every.unwrap_or(dt)
        ));
    }
    let loaded = match scene_path {
        Some(p) => {
            let bytes = std::fs::read(p).map_err(|e| format!("cannot read {}: {}", shown(p), first_line(&e.to_string())))?;
            Some(physcam_scene::load(&bytes).map_err(|e| format!("{}: {}", shown(p), first_line(&e.to_string())))?)
        }
        None => None,
    };
    let scene: &dyn DistanceField = match &loaded {
        Some(s) => s,
        None => &EmptyScene,
    };
    let mut result = writeln!(out, "{OUTPUT_HEADER}");
    replay::replay(&params, &rows, start, dt, every, scene, |s| {
        if result.is_ok() {
            result = write_row(out, s);
        }
    });
    result.and_then(|()| out.flush()).map_err(|e| format!("writing the output: {e}"))
}

/// `--start px,py,pz,qw,qx,qy,qz[,vx,vy,vz,wx,wy,wz]`: where a recording began (the viewer's panel
/// prints it). Position m, orientation w x y z (normalised), world velocity m/s, body rates rad/s.
fn start_state(value: Option<&String>) -> Result<CameraState, String> {
    let value = value.ok_or("--start needs px,py,pz,qw,qx,qy,qz (optionally ,vx,vy,vz,wx,wy,wz)")?;
    let v: Vec<f64> = value
        .split(',')
        .map(|x| x.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("--start must be 7 or 13 finite numbers separated by commas, got {}", quote(value)))?;
    if v.len() != 7 && v.len() != 13 {
        return Err(format!(
            "--start must be 7 or 13 numbers (position, orientation w x y z, then optionally velocity and body rates), got {}",
            v.len()
        ));
    }
    if let Some(x) = v[..3].iter().find(|x| x.abs() > MAX_START_POSITION) {
        return Err(format!("--start: a position component must be within ±{MAX_START_POSITION:e} m, got {x}"));
    }
    if let Some(x) = v.get(7..).unwrap_or(&[]).iter().find(|x| x.abs() > MAX_START_SPEED) {
        return Err(format!("--start: a velocity or body rate component must be within ±{MAX_START_SPEED:e}, got {x}"));
    }
    // Scaled by its largest component first, so components near f64::MAX or 1e-300 normalise.
    let q = glam::DQuat::from_xyzw(v[4], v[5], v[6], v[3]);
    let largest = v[3..7].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return Err("--start: the orientation quaternion must not be zero".into());
    }
    let q = (q * (1.0 / largest)).normalize();
    let mut s = CameraState::at_rest(glam::DVec3::new(v[0], v[1], v[2]), q);
    if v.len() == 13 {
        s.linear_velocity = glam::DVec3::new(v[7], v[8], v[9]);
        s.angular_velocity = glam::DVec3::new(v[10], v[11], v[12]);
    }
    Ok(s)
}

/// The first line of a message from a library (an OS or parser error), for a one-line error.
fn first_line(text: &str) -> &str {
    text.lines().next().unwrap_or("")
}

fn write_row(out: &mut (impl Write + ?Sized), s: &CameraState) -> io::Result<()> {
    let (p, q, v, w) = (s.position, s.orientation, s.linear_velocity, s.angular_velocity);
    writeln!(
        out,
        // Debug formatting is the shortest exact form, with an exponent for very small or large values.
        "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
        s.time, p.x, p.y, p.z, q.w, q.x, q.y, q.z, v.x, v.y, v.z, w.x, w.y, w.z, s.static_mask
    )
}
