//! One naming and colouring of the mount's axes and the cameras, used by the HUD, the mount
//! diagram, the overview and the plots alike (so "rail up" is the same green everywhere).

use egui::Color32;

/// The six axes of the mount in the order of the static mask's bits: three rails, three gimbals.
pub const AXIS_NAMES: [&str; 6] = ["rail right", "rail up", "rail back", "gimbal pitch", "gimbal yaw", "gimbal roll"];

/// A colour per axis, all six different: rails warm-to-cool primaries, gimbals their secondaries.
pub const AXIS_COLORS: [Color32; 6] = [
    Color32::from_rgb(220, 60, 60),  // rail right
    Color32::from_rgb(40, 160, 60),  // rail up
    Color32::from_rgb(50, 100, 230), // rail back
    Color32::from_rgb(235, 140, 20), // gimbal pitch
    Color32::from_rgb(150, 70, 200), // gimbal yaw
    Color32::from_rgb(20, 170, 170), // gimbal roll
];

/// A colour per camera (view order), unlike the axes' and each other's.
pub const CAMERA_COLORS: [Color32; 4] =
    [Color32::from_rgb(255, 120, 0), Color32::from_rgb(0, 140, 255), Color32::from_rgb(230, 40, 160), Color32::from_rgb(110, 190, 20)];

/// The colour of the camera at `index` in view order.
#[must_use]
pub fn camera_color(index: usize) -> Color32 {
    CAMERA_COLORS[index % CAMERA_COLORS.len()]
}

/// What an axis of the mount is doing this frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AxisState {
    /// Moving under the input and viscous friction.
    Free,
    /// Held by static friction (its spring acts).
    Static,
    /// Locked by the parameters.
    Locked,
    /// Free, with the brake's extra friction.
    Braked,
}

impl AxisState {
    /// Its name in the legend.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            AxisState::Free => "free",
            AxisState::Static => "static",
            AxisState::Locked => "locked",
            AxisState::Braked => "braked",
        }
    }
}

/// Each axis's state: locked by the parameters (`locks`, with the level horizon's roll), static
/// from the mask, braked while the brake is held, else free.
#[must_use]
pub fn axis_states(params: &physcam_dynamics::Params, static_mask: u8, brake: bool) -> [AxisState; 6] {
    let mut out = [AxisState::Free; 6];
    for (i, s) in out.iter_mut().enumerate() {
        let locked = if i < 3 { params.locks.linear[i] } else { params.locks.angular[i - 3] || (i == 5 && params.locks.horizon) };
        *s = if locked {
            AxisState::Locked
        } else if static_mask & (1 << i) != 0 {
            AxisState::Static
        } else if brake {
            AxisState::Braked
        } else {
            AxisState::Free
        };
    }
    out
}
