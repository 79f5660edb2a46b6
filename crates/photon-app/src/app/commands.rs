//! The app's queue of deferred work (rerun's pattern): what a demo slide, a button or a key
//! asks for that can only happen at a later frame, or once a render has got far enough, is a
//! [`Command`] in one queue, run as soon as it can be — not one one-shot flag per kind.

use super::*;
use crate::stepper::Phase;

/// Something to do at a later frame.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Command {
    /// Set up slide `i` of the demo being presented.
    Slide(usize),
    /// Enter (true) or leave full screen.
    Fullscreen(bool),
    /// Inspect pixel (x, y) once its render's photon maps and image are there.
    Inspect(u32, u32),
    /// Focus the 3D view on the gather sphere (true) or go home (false), after any queued
    /// inspection (its sphere is the one to focus on).
    Focus(bool),
    /// Set the 3D view's orbit (target, yaw, pitch, distance) once this render's photon maps
    /// are in the view (new maps reframe it).
    Orbit(glam::Vec3, f32, f32, f32),
    /// Jump the stepper to the first step of a phase once it is recorded, after any queued
    /// inspection (the stepper follows the inspected pixel).
    Step(Phase),
}

impl Command {
    /// Whether it only means something on the slide that queued it.
    fn belongs_to_a_slide(&self) -> bool {
        !matches!(self, Command::Slide(_) | Command::Fullscreen(_))
    }
}

impl PhotonApp {
    /// Queues `c`, to run at the first frame it can.
    pub(super) fn queue(&mut self, c: Command) {
        self.commands.push(c);
    }

    /// Drops the queued commands `drop` picks (a new slide replaces the last one's).
    pub(super) fn unqueue(&mut self, drop: impl Fn(&Command) -> bool) {
        self.commands.retain(|c| !drop(c));
    }

    /// Runs every queued command that can run now, in order; the others wait for a later
    /// frame, and the commands those that ran queue come after them.
    pub(super) fn run_commands(&mut self, ctx: &egui::Context) {
        let mut waiting = Vec::new();
        for c in std::mem::take(&mut self.commands) {
            if let Command::Slide(_) = c {
                // A new slide replaces what the last one left waiting.
                waiting.retain(|w: &Command| !w.belongs_to_a_slide());
            }
            if self.ready(&c, &waiting) {
                self.run(c, ctx);
            } else {
                waiting.push(c);
            }
        }
        waiting.append(&mut self.commands);
        self.commands = waiting;
    }

    /// Whether `c` can run now, with `waiting` still queued before it.
    fn ready(&self, c: &Command, waiting: &[Command]) -> bool {
        let inspecting = waiting.iter().any(|w| matches!(w, Command::Inspect(..)));
        match c {
            Command::Slide(_) | Command::Fullscreen(_) => true,
            Command::Inspect(..) => self.prepared.is_some() && self.main.image.is_some(),
            Command::Focus(_) => !inspecting,
            Command::Orbit(..) => self.main.stats.is_some(),
            Command::Step(p) => {
                !inspecting
                    && (self.stepper.timeline.as_ref()).is_some_and(|t| t.first_of(*p).is_some())
            }
        }
    }

    /// Runs `c`, which is [`ready`](Self::ready).
    fn run(&mut self, c: Command, ctx: &egui::Context) {
        match c {
            Command::Slide(i) => self.apply_slide(i, ctx),
            Command::Fullscreen(on) => ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(on)),
            Command::Inspect(x, y) => self.inspect(x, y),
            Command::Focus(true) => self.view3d.focus_sphere(),
            Command::Focus(false) => self.view3d.home(),
            Command::Orbit(t, yaw, pitch, d) => self.view3d.set_orbit(t, yaw, pitch, d),
            Command::Step(p) => {
                if let Some(i) = self.stepper.timeline.as_ref().and_then(|t| t.first_of(p)) {
                    self.stepper.go(i);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_command_waits_for_what_it_needs_and_a_new_slide_drops_the_last_ones() {
        let mut app = PhotonApp::with_options(None, false, None);
        let ctx = egui::Context::default();
        app.queue(Command::Inspect(3, 4));
        app.queue(Command::Focus(true));
        app.queue(Command::Fullscreen(true));
        app.run_commands(&ctx);
        // Nothing is rendered: the inspection waits, and the focus queued behind it; the
        // switch to full screen needs nothing and ran.
        assert_eq!(app.commands, [Command::Inspect(3, 4), Command::Focus(true)]);
        app.run_commands(&ctx);
        assert_eq!(app.commands.len(), 2, "still waiting, in order");
        // A slide (none is presented, so it sets nothing up) replaces what waited.
        app.queue(Command::Slide(0));
        app.queue(Command::Orbit(glam::Vec3::ZERO, 0.0, 0.0, 1.0));
        app.run_commands(&ctx);
        assert_eq!(
            app.commands,
            [Command::Orbit(glam::Vec3::ZERO, 0.0, 0.0, 1.0)]
        );
    }
}
