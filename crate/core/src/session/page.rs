//! What `window.physcam` reads of the session: the typed values of [`crate::page`].

use physcam_dynamics::take::Channels;

use super::Session;
use crate::page::{PageCamera, PageDevice, PageInterface, PageMessage, PagePlayback, PageState};
use crate::playback::Playback;

impl Session {
    /// `window.physcam.state()`: the selected camera in world metres, and the devices.
    #[must_use]
    pub fn page_state(&self) -> PageState {
        let c = self.cameras.selected();
        let s = c.rig.state_world();
        let q = s.orientation;
        PageState {
            t: s.time,
            position: s.position.to_array(),
            orientation: [q.w, q.x, q.y, q.z],
            velocity: s.linear_velocity.to_array(),
            angular_velocity: s.angular_velocity.to_array(),
            static_mask: s.static_mask,
            brake: c.last_drive.brake,
            scale: c.rig.scale(),
            camera: c.name.clone(),
            devices: self.page_devices(),
            ignored_interfaces: self
                .live
                .ignored_interfaces
                .iter()
                .map(|(_, name, reason)| PageInterface { name: name.clone(), reason: reason.clone() })
                .collect(),
        }
    }

    fn page_devices(&self) -> Vec<PageDevice> {
        let mice = self.live.devices.iter().map(|d| PageDevice {
            name: d.name.clone(),
            layout: d.mouse.layout.name(),
            raw: d.mouse.raw,
            reports: d.mouse.reports,
            ignored: d.mouse.ignored,
        });
        let motion = self.live.motion_on.then(|| {
            // The tilt as the rotation axes' raw values, hundredths of a degree.
            let tilt = self.live.motion.tilt() * (100.0 * 180.0 / std::f64::consts::PI);
            PageDevice {
                name: "phone motion".into(),
                layout: "tilt",
                raw: [0, 0, 0, tilt.x.round() as i32, tilt.y.round() as i32, tilt.z.round() as i32],
                reports: self.live.motion_readings,
                ignored: self.live.motion.ignored,
            }
        });
        // The lecturer's allowed phones while their drive is fresh: force and torque in mN, mN·m.
        let phones = self.room.iter().filter(|r| r.role == physcam_protocol::Role::Lecturer).flat_map(|r| {
            r.phones.iter().filter(|(_, (_, at))| self.clock - at <= crate::room::DRIVE_STALE_S).map(|(id, (d, _))| {
                let name = r.members.iter().find(|m| m.id == *id).map_or_else(|| format!("phone {id}"), |m| m.name.clone());
                let milli = |v: f64| (v * 1000.0).round() as i32;
                PageDevice {
                    name: format!("room phone: {name}"),
                    layout: "room",
                    raw: [
                        milli(d.force[0]),
                        milli(d.force[1]),
                        milli(d.force[2]),
                        milli(d.torque[0]),
                        milli(d.torque[1]),
                        milli(d.torque[2]),
                    ],
                    reports: 0,
                    ignored: 0,
                }
            })
        });
        mice.chain(motion).chain(phones).collect()
    }

    /// `window.physcam.cameras()`: every camera, in view order.
    #[must_use]
    pub fn page_cameras(&self) -> Vec<PageCamera> {
        let selected = self.cameras.selected_id();
        self.cameras
            .all()
            .iter()
            .map(|c| {
                let s = c.rig.state_world();
                let q = s.orientation;
                PageCamera {
                    name: c.name.clone(),
                    preset: c.preset,
                    live: c.live,
                    selected: c.id == selected,
                    position: s.position.to_array(),
                    orientation: [q.w, q.x, q.y, q.z],
                    velocity: s.linear_velocity.to_array(),
                    speed: s.speed(),
                    static_mask: s.static_mask,
                    trail: c.trail.len(),
                    trail_runs: c.trail.runs().len(),
                    params: c.rig.params.to_value(),
                }
            })
            .collect()
    }

    /// `window.physcam.playback()`.
    #[must_use]
    pub fn page_playback(&self) -> PagePlayback {
        let p = self.takes.playback();
        PagePlayback {
            active: p.is_some(),
            paused: p.is_some_and(|p| p.paused),
            t: p.map_or(0.0, |p| p.time),
            duration: p.map_or(0.0, Playback::duration),
            speed: p.map_or(1.0, |p| p.speed),
            looping: p.is_some_and(|p| p.looping),
            rerecording: p.and_then(Playback::overdub_channels).map(Channels::names),
            recording: self.recording_seconds(),
            take_serial: self.takes.serial(),
            take: self.takes.current().map(|t| t.name.clone()),
        }
    }

    /// `window.physcam.messages()`: the kept messages, oldest first.
    #[must_use]
    pub fn page_messages(&self) -> Vec<PageMessage> {
        self.messages.all().map(|m| PageMessage { text: m.text.clone(), level: m.level.name() }).collect()
    }
}
