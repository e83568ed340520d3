//! `camsim`: runs the physcam camera without a browser.
//!
//! ```text
//! camsim run --params P.json --input I.csv [--dt SECONDS] [--every SECONDS]
//! camsim presets
//! camsim preset NAME
//! ```
//! Output CSV: `t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,static_mask`.

use std::io::{self, Write};
use std::process::ExitCode;

use physcam_dynamics::{CameraState, DEFAULT_STEP, EmptyScene, PRESETS, Params, preset, replay};

const USAGE: &str = "usage: camsim run --params P.json --input I.csv [--dt SECONDS] [--every SECONDS] [--start P,Q[,V,W]]
       camsim presets
       camsim preset NAME";

/// The output header.
const OUTPUT_HEADER: &str = "t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,static_mask";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("camsim: {message}");
            ExitCode::from(2)
        }
    }
}

fn seconds(flag: &str, value: Option<&String>) -> Result<f64, String> {
    let value = value.ok_or_else(|| format!("{flag} needs a value in seconds"))?;
    match value.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 && x <= 10.0 => Ok(x),
        _ => Err(format!("{flag} must be a number of seconds above 0 and at most 10, got `{value}`")),
    }
}

fn run(args: &[String]) -> Result<(), String> {
    let mut out = io::BufWriter::new(io::stdout().lock());
    let written = match args.first().map(String::as_str) {
        Some("presets") if args.len() == 1 => PRESETS.iter().try_for_each(|p| writeln!(out, "{:<22} {}", p.name, p.comment)),
        Some("preset") => {
            let name = args.get(1).ok_or("preset needs a NAME; `camsim presets` lists them")?;
            if args.len() > 2 {
                return Err(format!("unexpected argument `{}`\n{USAGE}", args[2]));
            }
            let p = preset(name).ok_or_else(|| {
                format!("no preset named `{name}`; known: {}", PRESETS.iter().map(|p| p.name).collect::<Vec<_>>().join(", "))
            })?;
            writeln!(out, "{}", (p.build)().to_json())
        }
        Some("run") => return simulate(&args[1..], &mut out),
        Some("-h" | "--help" | "help") => writeln!(out, "{USAGE}"),
        Some(other) => return Err(format!("unknown command `{other}`\n{USAGE}")),
        None => return Err(USAGE.to_owned()),
    };
    written.and_then(|()| out.flush()).map_err(|e| format!("writing the output: {e}"))
}

fn simulate(args: &[String], out: &mut impl Write) -> Result<(), String> {
    let (mut params_path, mut input_path, mut dt, mut every) = (None, None, DEFAULT_STEP, None);
    let mut start = CameraState::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--params" => params_path = Some(it.next().ok_or("--params needs a file")?),
            "--input" => input_path = Some(it.next().ok_or("--input needs a file")?),
            "--dt" => dt = seconds("--dt", it.next())?,
            "--every" => every = Some(seconds("--every", it.next())?),
            "--start" => start = start_state(it.next())?,
            other => return Err(format!("unknown argument `{other}`\n{USAGE}")),
        }
    }
    let params_path = params_path.ok_or_else(|| format!("run needs --params P.json\n{USAGE}"))?;
    let input_path = input_path.ok_or_else(|| format!("run needs --input I.csv\n{USAGE}"))?;
    let read = |path: &str| std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"));
    let params = Params::from_json(&read(params_path)?).map_err(|e| format!("{params_path}: {e}"))?;
    let rows = replay::parse_csv(&read(input_path)?).map_err(|e| format!("{input_path}: {e}"))?;
    let mut result = writeln!(out, "{OUTPUT_HEADER}");
    replay::replay(&params, &rows, start, dt, every, &EmptyScene, |s| {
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
        .ok_or_else(|| format!("--start must be 7 or 13 finite numbers separated by commas, got `{value}`"))?;
    if v.len() != 7 && v.len() != 13 {
        return Err(format!(
            "--start must be 7 or 13 numbers (position, orientation w x y z, then optionally velocity and body rates), got {}",
            v.len()
        ));
    }
    let q = glam::DQuat::from_xyzw(v[4], v[5], v[6], v[3]);
    if q.length() < 1e-9 {
        return Err("--start: the orientation quaternion must not be zero".into());
    }
    let mut s = CameraState::at_rest(glam::DVec3::new(v[0], v[1], v[2]), q.normalize());
    if v.len() == 13 {
        s.linear_velocity = glam::DVec3::new(v[7], v[8], v[9]);
        s.angular_velocity = glam::DVec3::new(v[10], v[11], v[12]);
    }
    Ok(s)
}

fn write_row(out: &mut impl Write, s: &CameraState) -> io::Result<()> {
    let (p, q, v, w) = (s.position, s.orientation, s.linear_velocity, s.angular_velocity);
    writeln!(
        out,
        // Debug formatting is the shortest exact form, with an exponent for very small or large values.
        "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
        s.time, p.x, p.y, p.z, q.w, q.x, q.y, q.z, v.x, v.y, v.z, w.x, w.y, w.z, s.static_mask
    )
}
