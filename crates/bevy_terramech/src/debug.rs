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
    /// By the sinkage per wheel radius: green at 0, through yellow, red
    /// from [`SINKAGE_RED`].
    Sinkage,
}

/// The compaction per normal force \[-\] [`PatchColour::Compaction`] draws
/// red: about what the demo rover's wheels meet on virgin loose sand.
pub const COMPACTION_RED: f32 = 0.3;

/// The sinkage per wheel radius \[-\] [`PatchColour::Sinkage`] draws red:
/// a wheel a fifth of its radius deep.
pub const SINKAGE_RED: f32 = 0.2;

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
    wheels: Query<(Entity, &SoilWheelTelemetry)>,
    vehicles: Query<(Entity, &SoilVehicleTelemetry)>,
    state: Res<TerramechState>,
) {
    for (entity, t) in &wheels {
        let radius = state
            .wheel(entity)
            .and_then(|h| state.plugin.wheels.get(h))
            .map_or(f32::NAN, |w| w.radius());
        draw_contact(&mut gizmos, &t.0, radius, &style);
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
            draw_contact(&mut gizmos, &t.wheel, radius, &style);
        }
    }
}

/// One wheel's patch, sinkage and force arrows, if it touches soil; the
/// wheel's radius is `radius` \[m\].
fn draw_contact(gizmos: &mut Gizmos, t: &WheelTelemetry, radius: f32, style: &DebugStyle) {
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
        patch_colour(t, radius, style.patch_colour),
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

/// Green at 0, through yellow at half, red from 1 of `share`.
fn green_to_red(share: f32) -> Color {
    let share = if share.is_finite() {
        share.clamp(0.0, 1.0)
    } else {
        0.0
    };
    Color::srgb((2.0 * share).min(1.0), (2.0 - 2.0 * share).min(1.0), 0.1)
}

/// The patch's colour under `colour`, for a wheel of `radius` \[m\].
fn patch_colour(t: &WheelTelemetry, radius: f32, colour: PatchColour) -> Color {
    match colour {
        PatchColour::Plain => Color::srgb(0.9, 0.6, 0.2),
        PatchColour::Sinkage => green_to_red(t.sinkage / radius / SINKAGE_RED),
        PatchColour::Compaction => {
            let normal = t.component(ReactionComponent::Normal).applied;
            let compaction = t.component(ReactionComponent::Compaction).applied.abs();
            green_to_red(if normal > 0.0 {
                compaction / normal / COMPACTION_RED
            } else {
                0.0
            })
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
            patch_colour(t, 0.3, PatchColour::Compaction).to_srgba()
        };
        let none = colour(0.0, &mut t);
        assert_eq!((none.red, none.green), (0.0, 1.0));
        let full = colour(-1000.0 * COMPACTION_RED, &mut t);
        assert_eq!((full.red, full.green), (1.0, 0.0));
    }

    /// A wheel on the surface is green, one SINKAGE_RED of its radius deep
    /// red, half that yellow; an unknown radius draws green, not NaN.
    #[test]
    fn the_patch_reddens_with_sinkage_per_radius() {
        let at = |sinkage: f32, radius: f32| {
            let t = WheelTelemetry {
                sinkage,
                ..WheelTelemetry::default()
            };
            patch_colour(&t, radius, PatchColour::Sinkage).to_srgba()
        };
        let (none, half, full) = (at(0.0, 0.25), at(0.025, 0.25), at(0.05, 0.25));
        assert_eq!((none.red, none.green), (0.0, 1.0));
        assert_eq!((half.red, half.green), (1.0, 1.0));
        assert_eq!((full.red, full.green), (1.0, 0.0));
        let unknown = at(0.05, f32::NAN);
        assert_eq!((unknown.red, unknown.green), (0.0, 1.0));
    }
}
