//! The take document: writing it so it reads back to the same bits, and reading it with every
//! key checked.

use super::*;

fn num(x: f64) -> Value {
    json!(plus_zero(x))
}

fn vec_value(v: DVec3) -> Value {
    json!([num(v.x), num(v.y), num(v.z)])
}

fn quat_value(q: DQuat) -> Value {
    json!([num(q.w), num(q.x), num(q.y), num(q.z)])
}

fn drives_value(drives: &DriveTimeline<u64>) -> Value {
    drives
        .iter()
        .map(|d| {
            let (f, t) = (d.drive.wrench.force, d.drive.wrench.torque);
            json!([d.at, num(f.x), num(f.y), num(f.z), num(t.x), num(t.y), num(t.z), u8::from(d.drive.brake)])
        })
        .collect()
}

fn state_value(s: &CameraState) -> Value {
    json!({
        "time": num(s.time),
        "position": vec_value(s.position),
        "orientation": quat_value(s.orientation),
        "velocity": vec_value(s.linear_velocity),
        "angular_velocity": vec_value(s.angular_velocity),
        "linear_deflection": vec_value(s.linear_deflection),
        "angular_deflection": vec_value(s.angular_deflection),
        "static_mask": s.static_mask,
        "linear_rest": s.linear_rest.iter().map(|v| vec_value(*v)).collect::<Vec<_>>(),
        "angular_rest": s.angular_rest.iter().map(|q| quat_value(*q)).collect::<Vec<_>>(),
        "rest_mask": s.rest_mask,
    })
}

impl Take {
    /// The document as JSON.
    #[must_use]
    pub fn to_value(&self) -> Value {
        let steps = match &self.steps {
            Steps::Constant { dt, count } => json!({ "dt": num(*dt), "count": count }),
            Steps::Each(v) => json!({ "each": v.iter().map(|x| num(*x)).collect::<Vec<_>>() }),
        };
        let layers: Vec<Value> = self.layers[1..]
            .iter()
            .map(|l| json!({ "channels": l.channels.names(), "params": l.params.to_value(), "drives": drives_value(&l.drives) }))
            .collect();
        let samples: Vec<Value> = self.path.iter().map(|s| Value::Array(s.values().iter().map(|x| num(*x)).collect())).collect();
        json!({
            "take": VERSION,
            "name": self.name,
            "params": self.layers[0].params.to_value(),
            "gains": self.gains,
            "scene": { "name": self.scene.name, "url": self.scene.url, "scale": num(self.scene.scale) },
            "start": state_value(&self.start),
            "steps": steps,
            "drives": drives_value(&self.layers[0].drives),
            "layers": layers,
            "path": { "every": self.every, "samples": samples },
        })
    }

    /// The document as JSON text.
    #[must_use]
    pub fn to_json(&self) -> String {
        self.to_value().to_string()
    }

    /// Reads a take document.
    ///
    /// # Errors
    /// Not JSON, not a take, a newer version, an unknown key, a wrong type, a number that is not
    /// finite or out of range, or lengths that do not agree; the error names the key.
    pub fn from_json(text: &str) -> Result<Self, TakeError> {
        let value: Value = serde_json::from_str(text).map_err(|e| err("", format!("This is not a take: it is not valid JSON ({e}).")))?;
        Self::from_value(&value)
    }

    /// Reads a take document already parsed. See [`Take::from_json`].
    ///
    /// # Errors
    /// As [`Take::from_json`].
    pub fn from_value(value: &Value) -> Result<Self, TakeError> {
        let top = value.as_object().ok_or_else(|| err("", "This is not a take: the document is not a JSON object."))?;
        let version = top.get("take").ok_or_else(|| err("", "This is not a take: it has no `take` version key."))?;
        match version.as_u64() {
            Some(VERSION) => {}
            Some(v) if v > VERSION => {
                return Err(err("take", format!("is version {v}, newer than this physcam reads ({VERSION}); update physcam")));
            }
            _ => return Err(err("take", format!("must be the version number {VERSION}, got {version}"))),
        }
        known(top, "", &["take", "name", "params", "gains", "scene", "start", "steps", "drives", "layers", "path"])?;
        let name = match top.get("name") {
            None => String::new(),
            Some(v) => v.as_str().ok_or_else(|| err("name", "must be a string"))?.to_owned(),
        };
        let params = take_params(field(top, "", "params")?).map_err(|e| e.under(DocKind::Take, "params"))?;
        let gains = match top.get("gains") {
            None => BTreeMap::new(),
            Some(v) => {
                let map = v.as_object().ok_or_else(|| err("gains", "must be an object of numbers"))?;
                let mut g = BTreeMap::new();
                for (k, v) in map {
                    g.insert(k.clone(), number(v, &format!("gains.{k}"), 0.0, 1e6)?);
                }
                g
            }
        };
        let scene = read_scene(field(top, "", "scene")?)?;
        let start = read_state(field(top, "", "start")?)?;
        let steps = read_steps(field(top, "", "steps")?)?;
        let count = steps.count();
        let mut layers = vec![Layer { channels: Channels::ALL, params, drives: read_drives(field(top, "", "drives")?, "drives", count)? }];
        if let Some(extra) = top.get("layers") {
            let list = extra.as_array().ok_or_else(|| err("layers", "must be an array"))?;
            if list.len() + 1 > MAX_LAYERS {
                return Err(err("layers", format!("holds {} re-recordings; at most {} are allowed", list.len(), MAX_LAYERS - 1)));
            }
            for (i, l) in list.iter().enumerate() {
                let at = format!("layers[{i}]");
                let obj = l.as_object().ok_or_else(|| err(&at, "must be an object"))?;
                known(obj, &at, &["channels", "params", "drives"])?;
                let names =
                    field(obj, &at, "channels")?.as_array().ok_or_else(|| err(format!("{at}.channels"), "must be an array of names"))?;
                let names: Vec<&str> = names
                    .iter()
                    .map(|n| n.as_str().ok_or_else(|| err(format!("{at}.channels"), "must hold names (strings)")))
                    .collect::<Result<_, _>>()?;
                let channels = Channels::parse(names).map_err(|m| err(format!("{at}.channels"), m))?;
                let params = take_params(field(obj, &at, "params")?).map_err(|e| e.under(DocKind::Take, &format!("{at}.params")))?;
                let drives = read_drives(field(obj, &at, "drives")?, &format!("{at}.drives"), count)?;
                layers.push(Layer { channels, params, drives });
            }
        }
        let path = field(top, "", "path")?.as_object().ok_or_else(|| err("path", "must be an object"))?;
        known(path, "path", &["every", "samples"])?;
        let every = field(path, "path", "every")?
            .as_u64()
            .filter(|&e| e >= 1)
            .ok_or_else(|| err("path.every", "must be a whole number of steps, at least 1"))?;
        let samples = field(path, "path", "samples")?.as_array().ok_or_else(|| err("path.samples", "must be an array"))?;
        // Steps 0, every, 2·every, … and the last.
        let expected = count / every + 1 + u64::from(count % every != 0);
        if samples.len() as u64 != expected {
            return Err(err(
                "path.samples",
                format!("holds {} samples, but {count} steps sampled every {every} make {expected}", samples.len()),
            ));
        }
        let mut list = Vec::with_capacity(samples.len());
        for (i, s) in samples.iter().enumerate() {
            let at = format!("path.samples[{i}]");
            let v = s.as_array().filter(|a| a.len() == 8).ok_or_else(|| err(&at, "must be [t, px, py, pz, qw, qx, qy, qz]"))?;
            let x: Vec<f64> =
                v.iter().enumerate().map(|(j, n)| number(n, &format!("{at}[{j}]"), -f64::MAX, f64::MAX)).collect::<Result<_, _>>()?;
            list.push(PathSample {
                t: x[0],
                position: DVec3::new(x[1], x[2], x[3]),
                orientation: DQuat::from_xyzw(x[5], x[6], x[7], x[4]),
            });
        }
        Ok(Self { name, gains, scene, start, steps, layers, every, path: list })
    }
}

/// A take's parameters: as a parameter document, except that a take without the `floor` key was
/// recorded before the ground held by default, so it reads as off and replays as it was recorded.
fn take_params(v: &Value) -> Result<Params, crate::document::DocumentError> {
    let mut params = Params::from_value(v)?;
    if v.get("floor").is_none() {
        params.floor = false;
    }
    Ok(params)
}

fn key(parent: &str, key: &str) -> String {
    crate::reader::child(parent, key)
}

fn known(map: &Map<String, Value>, at: &str, keys: &[&str]) -> Result<(), TakeError> {
    match crate::reader::unknown_key(map, keys) {
        None => Ok(()),
        Some(k) => Err(err(key(at, k), format!("is not a take key; known here: {}", keys.join(", ")))),
    }
}

fn field<'a>(map: &'a Map<String, Value>, at: &str, name: &str) -> Result<&'a Value, TakeError> {
    map.get(name).ok_or_else(|| err(key(at, name), "is missing"))
}

fn number(v: &Value, at: &str, min: f64, max: f64) -> Result<f64, TakeError> {
    crate::reader::number(DocKind::Take, v, at, min, max)
}

fn numbers(v: &Value, at: &str, n: usize) -> Result<Vec<f64>, TakeError> {
    let a = v.as_array().filter(|a| a.len() == n).ok_or_else(|| err(at, format!("must be an array of {n} numbers")))?;
    a.iter().enumerate().map(|(i, x)| number(x, &format!("{at}[{i}]"), -f64::MAX, f64::MAX)).collect()
}

fn vec3(v: &Value, at: &str) -> Result<DVec3, TakeError> {
    let x = numbers(v, at, 3)?;
    Ok(DVec3::new(x[0], x[1], x[2]))
}

fn quat(v: &Value, at: &str) -> Result<DQuat, TakeError> {
    let x = numbers(v, at, 4)?;
    let q = DQuat::from_xyzw(x[1], x[2], x[3], x[0]);
    if (q.length() - 1.0).abs() > 1e-6 {
        return Err(err(at, format!("must be a unit quaternion [w, x, y, z], its length is {}", q.length())));
    }
    Ok(q)
}

fn read_scene(v: &Value) -> Result<SceneRef, TakeError> {
    let obj = v.as_object().ok_or_else(|| err("scene", "must be an object"))?;
    known(obj, "scene", &["name", "url", "scale"])?;
    let name = obj.get("name").map_or(Some(""), Value::as_str).ok_or_else(|| err("scene.name", "must be a string"))?.to_owned();
    let url = match obj.get("url") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => return Err(err("scene.url", "must be a string or null")),
    };
    let scale = number(field(obj, "scene", "scale")?, "scene.scale", 1e-4, 1e4)?;
    Ok(SceneRef { name, url, scale })
}

fn read_state(v: &Value) -> Result<CameraState, TakeError> {
    let obj = v.as_object().ok_or_else(|| err("start", "must be an object"))?;
    let keys = [
        "time",
        "position",
        "orientation",
        "velocity",
        "angular_velocity",
        "linear_deflection",
        "angular_deflection",
        "static_mask",
        "linear_rest",
        "angular_rest",
        "rest_mask",
    ];
    known(obj, "start", &keys)?;
    let at = |k: &str| format!("start.{k}");
    let get = |k: &str| field(obj, "start", k);
    let mask = |k: &str| -> Result<u8, TakeError> {
        get(k)?.as_u64().filter(|&m| m < 64).map(|m| m as u8).ok_or_else(|| err(at(k), "must be a whole number 0…63 (six axis bits)"))
    };
    let rests = |k: &str| -> Result<&Vec<Value>, TakeError> {
        get(k)?.as_array().filter(|a| a.len() == 3).ok_or_else(|| err(at(k), "must be an array of 3"))
    };
    let lr = rests("linear_rest")?;
    let ar = rests("angular_rest")?;
    Ok(CameraState {
        time: number(get("time")?, &at("time"), 0.0, f64::MAX)?,
        position: vec3(get("position")?, &at("position"))?,
        orientation: quat(get("orientation")?, &at("orientation"))?,
        linear_velocity: vec3(get("velocity")?, &at("velocity"))?,
        angular_velocity: vec3(get("angular_velocity")?, &at("angular_velocity"))?,
        linear_deflection: vec3(get("linear_deflection")?, &at("linear_deflection"))?,
        angular_deflection: vec3(get("angular_deflection")?, &at("angular_deflection"))?,
        static_mask: mask("static_mask")?,
        linear_rest: [vec3(&lr[0], &at("linear_rest[0]"))?, vec3(&lr[1], &at("linear_rest[1]"))?, vec3(&lr[2], &at("linear_rest[2]"))?],
        angular_rest: [quat(&ar[0], &at("angular_rest[0]"))?, quat(&ar[1], &at("angular_rest[1]"))?, quat(&ar[2], &at("angular_rest[2]"))?],
        rest_mask: mask("rest_mask")?,
    })
}

fn read_steps(v: &Value) -> Result<Steps, TakeError> {
    let obj = v.as_object().ok_or_else(|| err("steps", "must be an object: {\"dt\": s, \"count\": n} or {\"each\": [s, …]}"))?;
    let step = |x: &Value, at: &str| number(x, at, 1e-5, crate::MAX_FRAME);
    if let Some(each) = obj.get("each") {
        known(obj, "steps", &["each"])?;
        let list = each.as_array().ok_or_else(|| err("steps.each", "must be an array of step lengths (s)"))?;
        if list.len() as u64 > MAX_STEPS {
            return Err(err("steps.each", format!("holds {} steps; at most {MAX_STEPS} are allowed", list.len())));
        }
        let v: Vec<f64> = list.iter().enumerate().map(|(i, x)| step(x, &format!("steps.each[{i}]"))).collect::<Result<_, _>>()?;
        return Ok(Steps::Each(v));
    }
    known(obj, "steps", &["dt", "count"])?;
    let dt = step(field(obj, "steps", "dt")?, "steps.dt")?;
    let count = field(obj, "steps", "count")?.as_u64().ok_or_else(|| err("steps.count", "must be a whole number of steps"))?;
    if count > MAX_STEPS {
        return Err(err("steps.count", format!("is {count}; at most {MAX_STEPS} steps are allowed")));
    }
    Ok(Steps::Constant { dt, count })
}

fn read_drives(v: &Value, at: &str, count: u64) -> Result<DriveTimeline<u64>, TakeError> {
    let list = v.as_array().ok_or_else(|| err(at, "must be an array of [step, fx, fy, fz, tx, ty, tz, brake]"))?;
    let mut drives = DriveTimeline { changes: Vec::with_capacity(list.len()) };
    for (i, d) in list.iter().enumerate() {
        let here = format!("{at}[{i}]");
        let a = d.as_array().filter(|a| a.len() == 8).ok_or_else(|| err(&here, "must be [step, fx, fy, fz, tx, ty, tz, brake]"))?;
        let step = a[0].as_u64().ok_or_else(|| err(format!("{here}[0]"), "must be a whole step number"))?;
        if step >= count.max(1) {
            return Err(err(format!("{here}[0]"), format!("is step {step}, but the take has {count} steps")));
        }
        if let Some(prev) = drives.last()
            && step <= prev.at
        {
            return Err(err(format!("{here}[0]"), format!("is step {step}, not after the previous change's {}", prev.at)));
        }
        let x: Vec<f64> = (1..7).map(|j| number(&a[j], &format!("{here}[{j}]"), -MAX_DRIVE, MAX_DRIVE)).collect::<Result<_, _>>()?;
        let brake = match &a[7] {
            Value::Number(n) if n.as_u64() == Some(0) => false,
            Value::Number(n) if n.as_u64() == Some(1) => true,
            Value::Bool(b) => *b,
            _ => return Err(err(format!("{here}[7]"), "the brake must be 0 or 1")),
        };
        let mut drive = Drive::new(DVec3::new(x[0], x[1], x[2]), DVec3::new(x[3], x[4], x[5]));
        drive.brake = brake;
        drives.push(step, drive);
    }
    Ok(drives)
}
