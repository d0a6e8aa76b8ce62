//! What fills the screen, as Bevy states: a system that belongs to one screen runs with
//! `run_if(in_state(…))`, and going to a screen is one `NextState` write. Bevy applies it at the
//! next frame's state transition; [`apply_transitions`] also applies it right after the tools
//! (and the kiosk's commands), so the rest of the frame (the solve, the visuals, the panels)
//! already sees the new screen.
//!
//! - [`Screen`]: the visitor's or user's screen. The app is on [`Screen::Design`] or
//!   [`Screen::Gallery`]; the kiosk goes [`Screen::Attract`] → [`Screen::Design`] →
//!   [`Screen::Ticket`] and back to the attract screen after the idle time.
//! - [`Operator`]: the kiosk operator's screen, over whatever the visitor sees (only the
//!   operator's key chord opens it).

use super::schedule::AppSet;
use bevy::prelude::*;
use bevy::state::app::StatesPlugin;
use bevy::state::state::StateTransition;

#[derive(States, Default, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Screen {
    /// Designing a card: the sketch and the 3D view.
    #[default]
    Design,
    /// The gallery of designs, over the card (not in the kiosk).
    Gallery,
    /// Kiosk: the examples open and close; a tap starts a fresh card.
    Attract,
    /// Kiosk: "Make my card" worked: the ticket number, large.
    Ticket,
}

/// The app runs as an exhibition kiosk (inserted by the kiosk's plugin): visitors write no
/// files and open no gallery; the lower layers read this instead of the kiosk itself.
#[derive(Resource, Debug, Clone, Copy)]
pub struct Exhibition;

#[derive(States, Default, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Operator {
    #[default]
    Closed,
    Open,
}

/// The states (and Bevy's `StatesPlugin` where the app has not added it: headless tests run on
/// `MinimalPlugins`).
pub fn plugin(app: &mut App) {
    if !app.is_plugin_added::<StatesPlugin>() {
        app.add_plugins(StatesPlugin);
    }
    app.init_state::<Screen>().init_state::<Operator>();
    app.add_systems(Update, apply_transitions.after(AppSet::Tools).before(AppSet::Solve));
}

/// Applies the screens asked for so far this frame (Bevy's `StateTransition` schedule, with its
/// `OnEnter` and `OnExit` systems).
pub fn apply_transitions(world: &mut World) {
    let _ = world.try_run_schedule(StateTransition);
}

/// The guide and the design's own panels: only on the design screen with no operator screen.
pub fn designing(screen: Res<State<Screen>>, operator: Res<State<Operator>>) -> bool {
    *screen.get() == Screen::Design && *operator.get() == Operator::Closed
}
