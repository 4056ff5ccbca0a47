//! Light gizmos (`show_lights`): the practical's debug renderables, as unlit line
//! segments in world space. A point light is a small octahedron, a spot light its inner
//! and outer cones along its direction, a directional light an arrow at its node's
//! position (which the light itself ignores) pointing the way the light travels.
//!
//! Sizes follow the screen: a marker is about 4% of the image height wherever the light
//! is, so a distant light stays visible and a near one does not fill the view.

use glam::DVec3;

use crate::scene::LightType;
use crate::scene::{FrameState, LightState};

/// A marker's radius as a fraction of the half-height of the view at its distance.
const MARKER: f64 = 0.04;
/// Cone and arrow lengths, in marker radii.
const CONE_LENGTH: f64 = 10.0;
const ARROW_LENGTH: f64 = 8.0;
/// Segments of a cone's rim.
const RIM_SEGMENTS: usize = 24;
/// Widest cone drawn (a 90-degree half-angle would be a plane).
const WIDEST_CONE_DEGREES: f64 = 85.0;

/// One end of a gizmo line: world position and linear colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GizmoVertex {
    pub position: DVec3,
    pub color: DVec3,
}

/// The colour a light's gizmo is drawn in: its diffuse colour brought to full brightness
/// (a dim light keeps its hue and stays visible), white for a light with no diffuse.
pub fn gizmo_color(light: &LightState) -> DVec3 {
    let largest = light.diffuse.max_element();
    if largest > 0.0 && largest.is_finite() {
        light.diffuse / largest
    } else {
        DVec3::ONE
    }
}

/// The radius of a marker at `position`: [`MARKER`] of the view's half-height there.
pub fn marker_radius(frame: &FrameState, position: DVec3) -> f64 {
    let distance = (position - frame.camera.position).length().max(frame.camera.near);
    MARKER * distance * (frame.camera.fov_y / 2.0).tan()
}

/// Line segments (pairs of vertices) of every light's gizmo in `frame`.
pub fn gizmo_lines(frame: &FrameState) -> Vec<GizmoVertex> {
    let mut lines = Vec::new();
    for light in &frame.lights {
        let color = gizmo_color(light);
        let r = marker_radius(frame, light.position);
        let mut segment = |a: DVec3, b: DVec3| {
            lines.push(GizmoVertex { position: a, color });
            lines.push(GizmoVertex { position: b, color });
        };
        let p = light.position;
        match light.kind {
            LightType::Point => octahedron(p, r, &mut segment),
            LightType::Spot => {
                octahedron(p, r * 0.5, &mut segment);
                let length = CONE_LENGTH * r;
                for half_angle in [light.inner, light.outer] {
                    cone(p, light.direction, half_angle, length, &mut segment);
                }
            }
            LightType::Directional => {
                let tip = p + light.direction * ARROW_LENGTH * r;
                segment(p, tip);
                let (u, v) = basis(light.direction);
                let back = tip - light.direction * 2.0 * r;
                for side in [u, -u, v, -v] {
                    segment(tip, back + side * r);
                }
            }
        }
    }
    lines
}

fn octahedron(centre: DVec3, r: f64, segment: &mut impl FnMut(DVec3, DVec3)) {
    let corners = [DVec3::X, DVec3::Z, DVec3::NEG_X, DVec3::NEG_Z].map(|c| centre + c * r);
    let (top, bottom) = (centre + DVec3::Y * r, centre - DVec3::Y * r);
    for i in 0..4 {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        segment(a, b);
        segment(a, top);
        segment(a, bottom);
    }
}

/// The outline of a cone from `apex` along unit `direction`: its rim at `length`, and four
/// lines from the apex to the rim.
fn cone(
    apex: DVec3,
    direction: DVec3,
    half_angle: f64,
    length: f64,
    segment: &mut impl FnMut(DVec3, DVec3),
) {
    let angle = half_angle.clamp(0.0, WIDEST_CONE_DEGREES.to_radians());
    let (u, v) = basis(direction);
    let centre = apex + direction * length;
    let radius = length * angle.tan();
    let rim = |k: usize| {
        let a = std::f64::consts::TAU * k as f64 / RIM_SEGMENTS as f64;
        centre + (u * a.cos() + v * a.sin()) * radius
    };
    for k in 0..RIM_SEGMENTS {
        segment(rim(k), rim(k + 1));
    }
    for k in (0..RIM_SEGMENTS).step_by(RIM_SEGMENTS / 4) {
        segment(apex, rim(k));
    }
}

/// Two unit vectors perpendicular to unit `d` and to each other.
fn basis(d: DVec3) -> (DVec3, DVec3) {
    let helper = if d.y.abs() < 0.9 { DVec3::Y } else { DVec3::X };
    let u = d.cross(helper).normalize();
    (u, d.cross(u))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::CameraState;
    use glam::DQuat;

    fn frame_with(lights: Vec<LightState>) -> FrameState {
        FrameState {
            index: 0,
            time: 0.0,
            camera: CameraState {
                position: DVec3::new(0.0, 0.0, 10.0),
                rotation: DQuat::IDENTITY,
                fov_y: 90f64.to_radians(),
                near: 0.1,
                far: 100.0,
            },
            objects: Vec::new(),
            lights,
            ambient: DVec3::ZERO,
            background: DVec3::ZERO,
            posed: Vec::new(),
            time_matters: false,
        }
    }

    fn light(kind: LightType, diffuse: DVec3) -> LightState {
        LightState {
            node: 0,
            kind,
            position: DVec3::ZERO,
            direction: DVec3::NEG_Y,
            ambient: DVec3::ZERO,
            diffuse,
            specular: DVec3::ZERO,
            attenuation: DVec3::X,
            inner: 20f64.to_radians(),
            outer: 30f64.to_radians(),
            shadow: None,
            range: None,
        }
    }

    #[test]
    fn gizmos_keep_the_hue_of_the_diffuse_color_at_full_brightness() {
        let l = light(LightType::Point, DVec3::new(0.2, 0.1, 0.0));
        assert_eq!(gizmo_color(&l), DVec3::new(1.0, 0.5, 0.0));
        assert_eq!(gizmo_color(&light(LightType::Point, DVec3::ZERO)), DVec3::ONE);
    }

    #[test]
    fn a_point_marker_is_an_octahedron_of_screen_relative_size() {
        let frame = frame_with(vec![light(LightType::Point, DVec3::ONE)]);
        let lines = gizmo_lines(&frame);
        assert_eq!(lines.len(), 24, "12 edges");
        // At distance 10 with a 90-degree fov the half-height is 10; 4% of it is 0.4.
        for v in &lines {
            assert!((v.position.length() - 0.4).abs() < 1e-12, "{:?}", v.position);
        }
    }

    #[test]
    fn a_spot_cone_opens_at_its_angles_along_its_direction() {
        let frame = frame_with(vec![light(LightType::Spot, DVec3::ONE)]);
        let r = marker_radius(&frame, DVec3::ZERO);
        let lines = gizmo_lines(&frame);
        // After the small octahedron (24 vertices): per cone, the rim, then 4 apex lines.
        let cone_vertices = 2 * (RIM_SEGMENTS + 4);
        assert_eq!(lines.len(), 24 + 2 * cone_vertices);
        for (cone, degrees) in [(0, 20f64), (1, 30f64)] {
            let start = 24 + cone * cone_vertices;
            for v in &lines[start..start + 2 * RIM_SEGMENTS] {
                let p = v.position;
                assert!((p.y + CONE_LENGTH * r).abs() < 1e-9, "rim at the cone's length: {p}");
                let radius = (p.x * p.x + p.z * p.z).sqrt();
                let expected = CONE_LENGTH * r * degrees.to_radians().tan();
                assert!((radius - expected).abs() < 1e-9, "{degrees}: {radius} vs {expected}");
            }
        }
    }

    #[test]
    fn a_directional_arrow_points_the_way_the_light_travels() {
        let frame = frame_with(vec![light(LightType::Directional, DVec3::ONE)]);
        let r = marker_radius(&frame, DVec3::ZERO);
        let lines = gizmo_lines(&frame);
        assert_eq!(lines[0].position, DVec3::ZERO);
        assert!((lines[1].position - DVec3::NEG_Y * ARROW_LENGTH * r).length() < 1e-12);
        assert_eq!(lines.len(), 2 + 8, "shaft and four barbs");
    }
}
