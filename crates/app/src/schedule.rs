//! The frame's order: one chained list of system sets in `Update` ([`AppSet`]), configured by
//! [`plugin`]. Every module puts its systems in one of them (or between two, `after`/`before`);
//! nothing here knows what runs in them. Each set may assume that every set before it has run
//! this frame and that none after it has.

use bevy::prelude::*;

/// The ordered stages of a frame, in this order (each one documented with what runs in it and
/// what it may assume).
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AppSet {
    /// Raw mouse, touch, wheel and keys become `input::PointerMsg`, `input::WheelMsg` and
    /// `doc::Action` messages (window pixels, nothing interpreted); the kiosk's idle watch, the
    /// page's link, the PNG capture. Assumes nothing of this frame.
    Input,
    /// Pointers are routed by where they went down: the sketch (tool input in sheet
    /// millimetres), the preview (orbit), two fingers anywhere (pinch: angle); wheel zoom. May
    /// assume this frame's input messages are written.
    Gestures,
    /// The current tool's pure state machine steps and may emit `doc::Edit`s; toolbar and key
    /// actions (tools, opening, export, share, the kiosk's commands). Then
    /// `mode::apply_transitions` (after this set, before [`AppSet::Solve`]) applies any screen
    /// change asked for. May assume the tool inputs are in sheet millimetres at this frame's
    /// zoom; the design is still last frame's.
    Tools,
    /// `doc` applies the edits to the design (the one place that changes it) and the core solves
    /// it; a refusal leaves the design as it was and shows why. The feature, plane, joint and
    /// edge entities are rebuilt only when the design changed; autosave. Later sets may assume
    /// the design, its model and the entities agree.
    Solve,
    /// Each plane's orientation is propagated down the plane tree. May assume the entities
    /// match the design.
    Orientation,
    /// The opening angle eases to its target and every joint entity is turned about its fold;
    /// Bevy's transform hierarchy then places the planes.
    Animation,
    /// Sketch shapes, meshes, colours, cameras (only with the render plugins). May assume the
    /// frame's design, selection, tool and poses are final.
    Visuals,
}

/// Chain the sets in `Update`, in the order of [`AppSet`].
pub fn plugin(app: &mut App) {
    app.configure_sets(
        Update,
        (
            AppSet::Input,
            AppSet::Gestures,
            AppSet::Tools,
            AppSet::Solve,
            AppSet::Orientation,
            AppSet::Animation,
            AppSet::Visuals,
        )
            .chain(),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Resource, Default)]
    struct Ran(Vec<AppSet>);

    /// Systems added in the reverse order still run in the sets' order.
    #[test]
    fn the_sets_run_in_their_order() {
        let sets = [
            AppSet::Visuals,
            AppSet::Animation,
            AppSet::Orientation,
            AppSet::Solve,
            AppSet::Tools,
            AppSet::Gestures,
            AppSet::Input,
        ];
        let mut app = App::new();
        app.init_resource::<Ran>().add_plugins(plugin);
        for s in sets {
            app.add_systems(Update, (move |mut ran: ResMut<Ran>| ran.0.push(s)).in_set(s));
        }
        app.update();
        let mut want = sets;
        want.reverse();
        assert_eq!(app.world().resource::<Ran>().0, want, "Input first, Visuals last, each once");
    }
}
