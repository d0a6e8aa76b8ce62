//! The card's opening angle (degrees: 0 closed, 90 standard, 180 flat). Input sets `target`;
//! [`ease_angle`] moves `angle` toward it smoothly, so open/close animates.

use super::doc::Action;
use super::schedule::AppSet;
use bevy::prelude::*;

pub const OPEN: f32 = 90.0;
pub const CLOSED: f32 = 0.0;
/// Rate of the exponential ease (1/s): about 95% of the way in 0.4 s.
pub const EASE_RATE: f32 = 8.0;
/// The longest step of an animation (s): the first frame after the app slept (it draws only on
/// change; lib.rs, *Redrawing*) comes up to a second after the last and must not jump.
pub const MAX_STEP: f32 = 0.05;

#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct Opening {
    pub angle: f32,
    pub target: f32,
}

impl Default for Opening {
    fn default() -> Self {
        Opening { angle: OPEN, target: OPEN }
    }
}

impl Opening {
    /// Set the target (clamped); `jump` also sets the angle (slider, pinch: direct control).
    pub fn set(&mut self, deg: f32, jump: bool) {
        let d = if deg.is_finite() { deg.clamp(0.0, 180.0) } else { self.target };
        self.target = d;
        if jump {
            self.angle = d;
        }
    }
}

pub fn plugin(app: &mut App) {
    app.init_resource::<Opening>()
        .add_systems(Update, opening_actions.in_set(AppSet::Tools))
        .add_systems(Update, ease_angle.in_set(AppSet::Animation));
}

fn opening_actions(mut actions: MessageReader<Action>, mut opening: ResMut<Opening>) {
    for a in actions.read() {
        match *a {
            Action::ToggleOpen => {
                let t = if opening.target > (OPEN + CLOSED) / 2.0 { CLOSED } else { OPEN };
                opening.set(t, false);
            }
            Action::Angle(d) => {
                let t = opening.target + d;
                opening.set(t, false);
            }
            Action::SetAngle(d) => opening.set(d, true),
            _ => {}
        }
    }
}

/// Ease the angle toward the target; only touches the resource while moving.
pub fn ease_angle(mut opening: ResMut<Opening>, time: Res<Time>) {
    let o = *opening;
    if o.angle == o.target {
        return;
    }
    let k = 1.0 - (-EASE_RATE * time.delta_secs().min(MAX_STEP)).exp();
    let mut a = o.angle + (o.target - o.angle) * k;
    if (a - o.target).abs() < 0.05 {
        a = o.target;
    }
    opening.angle = a;
}
