//! Gizmos for the soil contact: patch, sinkage and forces.

use bevy::prelude::*;

use rapier_terramech::{ReactionComponent, WheelTelemetry};

use crate::components::{SoilVehicleTelemetry, SoilWheelTelemetry};
use crate::plugin::TerramechState;

/// Draws, for every wheel on soil: the contact patch (a circle in the
/// terrain plane at the contact point, orange or coloured by compaction),
/// the sinkage (a yellow bar from the contact point up to the soil's
/// surface there, a rut's floor on a soil that remembers) and the applied
/// normal, traction
/// and lateral forces as arrows scaled by `metres_per_newton`; and every
/// ray-cast vehicle's wheels (which have no bodies to render) as their rims
/// with a line from the hub to the contact.
pub struct TerramechDebugPlugin {
    /// Arrow length per newton \[m/N\]; default 0.5 m per kN, so the demo
    /// rover's 1.1 kN wheel load draws an arrow about its wheel's diameter.
    pub metres_per_newton: f32,
    /// How the contact patch is coloured.
    pub patch_colour: PatchColour,
}

/// The contact patch's colour.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum PatchColour {
    /// Orange.
    #[default]
    Plain,
    /// By the compaction resistance the solver applied per newton of the
    /// normal force: green at 0, through yellow, red from
    /// [`COMPACTION_RED`] (a wheel in a rut meets less than one on virgin
    /// soil).
    Compaction,
}

/// The compaction per normal force \[-\] [`PatchColour::Compaction`] draws
/// red: about what the demo rover's wheels meet on virgin loose sand.
pub const COMPACTION_RED: f32 = 0.3;

impl Default for TerramechDebugPlugin {
    fn default() -> Self {
        Self {
            metres_per_newton: 5e-4,
            patch_colour: PatchColour::Plain,
        }
    }
}

#[derive(Resource)]
struct DebugStyle {
    metres_per_newton: f32,
    patch_colour: PatchColour,
}

impl Plugin for TerramechDebugPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(DebugStyle {
            metres_per_newton: self.metres_per_newton,
            patch_colour: self.patch_colour,
        })
        .add_systems(Update, draw_contacts);
    }
}

fn draw_contacts(
    mut gizmos: Gizmos,
    style: Res<DebugStyle>,
    wheels: Query<&SoilWheelTelemetry>,
    vehicles: Query<(Entity, &SoilVehicleTelemetry)>,
    state: Res<TerramechState>,
) {
    for t in &wheels {
        draw_contact(&mut gizmos, &t.0, &style);
    }
    for (entity, telemetry) in &vehicles {
        let Some(vehicle) = state
            .vehicle(entity)
            .and_then(|h| state.plugin.vehicles.get(h))
        else {
            continue;
        };
        for (wheel, t) in vehicle.wheels.iter().zip(&telemetry.0) {
            let radius = wheel.geometry().radius() as f32;
            let axle = t.axle_ws.normalize_or(Vec3::Y);
            if t.hub_ws.is_finite() {
                gizmos.circle(
                    Isometry3d::new(t.hub_ws, Quat::from_rotation_arc(Vec3::Z, axle)),
                    radius,
                    Color::srgb(0.8, 0.8, 0.85),
                );
                if t.wheel.in_contact {
                    gizmos.line(
                        t.hub_ws,
                        t.wheel.contact_point_ws,
                        Color::srgb(0.8, 0.8, 0.85),
                    );
                }
            }
            draw_contact(&mut gizmos, &t.wheel, &style);
        }
    }
}

/// One wheel's patch, sinkage and force arrows, if it touches soil.
fn draw_contact(gizmos: &mut Gizmos, t: &WheelTelemetry, style: &DebugStyle) {
    if !t.in_contact {
        return;
    }
    let point = t.contact_point_ws;
    let normal = t.normal_ws;
    let surface = point + normal * (t.sinkage - t.rut_depth);
    let orientation = Quat::from_rotation_arc(Vec3::Z, normal);
    gizmos.circle(
        Isometry3d::new(surface, orientation),
        0.1 + t.sinkage,
        patch_colour(t, style.patch_colour),
    );
    let metres_per_newton = style.metres_per_newton;
    gizmos.line(point, surface, Color::srgb(1.0, 0.9, 0.1));
    for (force, color) in force_arrows(t) {
        let end = surface + force * metres_per_newton;
        if end.is_finite() && force.length_squared() > 0.0 {
            gizmos.arrow(surface, end, color);
        }
    }
}

/// The patch's colour under `colour`.
fn patch_colour(t: &WheelTelemetry, colour: PatchColour) -> Color {
    match colour {
        PatchColour::Plain => Color::srgb(0.9, 0.6, 0.2),
        PatchColour::Compaction => {
            let normal = t.component(ReactionComponent::Normal).applied;
            let compaction = t.component(ReactionComponent::Compaction).applied.abs();
            let share = if normal > 0.0 {
                (compaction / normal / COMPACTION_RED).min(1.0)
            } else {
                0.0
            };
            // Green to yellow over the first half, yellow to red over the second.
            Color::srgb((2.0 * share).min(1.0), (2.0 - 2.0 * share).min(1.0), 0.1)
        }
    }
}

/// The applied normal, traction and lateral forces on the wheel in world
/// space \[N\], each along the axis the telemetry's sign convention names
/// (the lateral along normal x heading), with its colour.
fn force_arrows(t: &WheelTelemetry) -> [(Vec3, Color); 3] {
    let applied = |c: ReactionComponent| t.component(c).applied;
    let lateral = t.normal_ws.cross(t.forward_ws);
    [
        (
            t.normal_ws * applied(ReactionComponent::Normal),
            Color::srgb(0.2, 0.6, 1.0),
        ),
        (
            t.forward_ws * applied(ReactionComponent::Traction),
            Color::srgb(0.2, 0.9, 0.3),
        ),
        (
            lateral * applied(ReactionComponent::Lateral),
            Color::srgb(0.9, 0.2, 0.8),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wheel heading +x on level ground (z up) whose soil pushes it
    /// towards -y (the telemetry's lateral axis is z x x = +y): the arrow
    /// points to -y, and the traction's forward.
    #[test]
    fn arrows_follow_the_telemetry_signs() {
        let mut t = WheelTelemetry {
            normal_ws: Vec3::Z,
            forward_ws: Vec3::X,
            ..WheelTelemetry::default()
        };
        t.components[ReactionComponent::Lateral as usize].applied = -50.0;
        t.components[ReactionComponent::Traction as usize].applied = 20.0;
        let [_, traction, lateral] = force_arrows(&t);
        assert_eq!(lateral.0, Vec3::new(0.0, -50.0, 0.0));
        assert_eq!(traction.0, Vec3::new(20.0, 0.0, 0.0));
    }

    /// No compaction is green, COMPACTION_RED of the load and more red.
    #[test]
    fn the_patch_reddens_with_compaction_per_load() {
        let mut t = WheelTelemetry::default();
        t.components[ReactionComponent::Normal as usize].applied = 1000.0;
        let colour = |c: f32, t: &mut WheelTelemetry| {
            t.components[ReactionComponent::Compaction as usize].applied = c;
            patch_colour(t, PatchColour::Compaction).to_srgba()
        };
        let none = colour(0.0, &mut t);
        assert_eq!((none.red, none.green), (0.0, 1.0));
        let full = colour(-1000.0 * COMPACTION_RED, &mut t);
        assert_eq!((full.red, full.green), (1.0, 0.0));
    }
}
