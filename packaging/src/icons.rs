//! The FMUs' icons and FMI 3.0 terminals: `model.png` (FMI 2.0) and
//! `terminalsAndIcons/icon.png` with `terminalsAndIcons/terminalsAndIcons.xml` (FMI 3.0).
//!
//! The vehicle's icon is drawn from the default geometry: both four-bar loops to scale at a
//! crank angle of 60 degrees (joints from the model's own kinematics), the wings from the
//! rocker pivots along the wing directions, shortened to a quarter of the half-span so that
//! the loops stay legible (at full length the linkage would be 3 % of the icon). The drive's
//! icon is its own: a battery, the motor and the gear pair.
//!
//! The terminal: a rotational shaft at the crank, one connection instead of three. No
//! terminal kind for a rotational flange is standardised, and a Modelica flange
//! (`Modelica.Mechanics.Rotational.Interfaces.Flange_a`, the kind of name the standard's own
//! example uses) is acausal with a flow torque, while these FMUs exchange the torque
//! causally with one sign convention (the torque applied to the crank). So the kind is our
//! own, `_flapping_wing.RotationalShaft`, with `matchingRule="bus"` and signal members
//! `phi` (angle, vehicle out), `w` (speed, vehicle out, drive in) and `tau` (torque, drive out,
//! vehicle in): a tool matching by member name connects `w` and `tau` of the two FMUs.

use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

use flapping_wing::model::{Params, Vehicle};

/// Icon size [px].
pub const SIZE: u32 = 256;

/// The wings' drawn length, a fraction of the half-span (at full length the loops would be
/// 3 % of the icon).
const WING_FRACTION: f64 = 0.12;

/// The crank angle the vehicle's icon shows [rad].
const ICON_CRANK_ANGLE: f64 = std::f64::consts::FRAC_PI_3;

fn paint(r: u8, g: u8, b: u8) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(Color::from_rgba8(r, g, b, 255));
    p.anti_alias = true;
    p
}

fn line(pm: &mut Pixmap, a: (f32, f32), b: (f32, f32), width: f32, p: &Paint) {
    let mut pb = PathBuilder::new();
    pb.move_to(a.0, a.1);
    pb.line_to(b.0, b.1);
    if let Some(path) = pb.finish() {
        let s = Stroke {
            width,
            line_cap: tiny_skia::LineCap::Round,
            ..Stroke::default()
        };
        pm.stroke_path(&path, p, &s, Transform::identity(), None);
    }
}

fn disc(pm: &mut Pixmap, c: (f32, f32), r: f32, p: &Paint) {
    if let Some(path) = PathBuilder::from_circle(c.0, c.1, r) {
        pm.fill_path(&path, p, FillRule::Winding, Transform::identity(), None);
    }
}

fn ring(pm: &mut Pixmap, c: (f32, f32), r: f32, width: f32, p: &Paint) {
    if let Some(path) = PathBuilder::from_circle(c.0, c.1, r) {
        let s = Stroke {
            width,
            ..Stroke::default()
        };
        pm.stroke_path(&path, p, &s, Transform::identity(), None);
    }
}

fn rect(pm: &mut Pixmap, x: f32, y: f32, w: f32, h: f32, p: &Paint) {
    if let Some(r) = tiny_skia::Rect::from_xywh(x, y, w, h) {
        pm.fill_rect(r, p, Transform::identity(), None);
    }
}

fn background() -> Result<Pixmap, String> {
    let mut pm = Pixmap::new(SIZE, SIZE).ok_or("cannot allocate the icon")?;
    pm.fill(Color::from_rgba8(245, 247, 250, 255));
    Ok(pm)
}

/// A point of the icon's drawing [m], y up.
type Point = (f64, f64);

/// The joints of the default vehicle at crank angle `t1`, in metres, y up: A, per side
/// (right, left) B, C and the wing tip shortened to `wing_fraction` of its length, and O.
pub fn vehicle_joints(
    t1: f64,
    wing_fraction: f64,
) -> Result<(Point, [[Point; 3]; 2], Point), String> {
    let p = Params::default();
    let v = Vehicle::new(p.clone()).map_err(|e| e.to_string())?;
    let (pose, _, _) = v.pose(t1);
    let g = &p.geometry;
    let a = pose.crank_dir * g.crank_length;
    macro_rules! side {
        ($lp:expr, $psi:expr) => {{
            let b = a + $lp.coupler_dir * g.coupler_length;
            let c = b + $lp.rocker_dir * g.rocker_length;
            let tip = c + $psi * (g.wing_length * wing_fraction);
            [(b.x, b.y), (c.x, c.y), (tip.x, tip.y)]
        }};
    }
    Ok((
        (a.x, a.y),
        [
            side!(pose.right, pose.psi_dir_right),
            side!(pose.left, pose.psi_dir_left),
        ],
        (0.0, 0.0),
    ))
}

/// The FlappingWing icon (PNG): both four-bar loops of the default geometry to scale at 60
/// degrees of crank, the wings shortened to an eighth.
pub fn vehicle_png() -> Result<Vec<u8>, String> {
    let (a, sides, o) = vehicle_joints(ICON_CRANK_ANGLE, WING_FRACTION)?;
    let all: Vec<(f64, f64)> = sides.iter().flatten().copied().chain([a, o]).collect();
    let (xmax, ymin, ymax) = all.iter().fold((0.0f64, f64::MAX, f64::MIN), |m, p| {
        (m.0.max(p.0.abs()), m.1.min(p.1), m.2.max(p.1))
    });
    let half = xmax.max((ymax - ymin) / 2.0) * 1.12;
    let ymid = (ymax + ymin) / 2.0;
    let s = f64::from(SIZE);
    let px = |p: (f64, f64)| {
        (
            (s / 2.0 + p.0 / half * s / 2.0) as f32,
            (s / 2.0 - (p.1 - ymid) / half * s / 2.0) as f32,
        )
    };
    let mut pm = background()?;
    let (link, wing, crank, pivot) = (
        paint(60, 70, 90),
        paint(70, 130, 200),
        paint(200, 80, 40),
        paint(30, 30, 30),
    );
    for [b, c, tip] in sides {
        line(&mut pm, px(c), px(tip), 12.0, &wing);
        line(&mut pm, px(a), px(b), 7.0, &link);
        line(&mut pm, px(b), px(c), 7.0, &link);
    }
    line(&mut pm, px(o), px(a), 9.0, &crank);
    for [b, c, _] in sides {
        disc(&mut pm, px(b), 6.0, &pivot);
        disc(&mut pm, px(c), 8.0, &pivot);
    }
    disc(&mut pm, px(a), 6.0, &pivot);
    disc(&mut pm, px(o), 9.0, &crank);
    pm.encode_png().map_err(|e| e.to_string())
}

/// The DcMotorDrive icon (PNG): a battery, the motor and the gear pair on the output shaft.
pub fn drive_png() -> Result<Vec<u8>, String> {
    let mut pm = background()?;
    let (dark, cell, motor, gear) = (
        paint(40, 40, 50),
        paint(90, 170, 90),
        paint(70, 130, 200),
        paint(200, 80, 40),
    );
    // Battery: a cell with its terminal, on the left.
    rect(&mut pm, 18.0, 88.0, 62.0, 80.0, &dark);
    rect(&mut pm, 24.0, 94.0, 50.0, 68.0, &cell);
    rect(&mut pm, 40.0, 78.0, 18.0, 10.0, &dark);
    // Wires to the motor.
    line(&mut pm, (80.0, 110.0), (104.0, 110.0), 5.0, &dark);
    line(&mut pm, (80.0, 146.0), (104.0, 146.0), 5.0, &dark);
    // Motor: a can with its shaft.
    disc(&mut pm, (140.0, 128.0), 38.0, &dark);
    disc(&mut pm, (140.0, 128.0), 31.0, &motor);
    disc(&mut pm, (140.0, 128.0), 6.0, &dark);
    // Gear pair: pinion on the motor shaft, wheel on the crank shaft.
    ring(&mut pm, (196.0, 98.0), 14.0, 6.0, &gear);
    ring(&mut pm, (212.0, 146.0), 32.0, 7.0, &gear);
    line(&mut pm, (140.0, 128.0), (196.0, 98.0), 5.0, &dark);
    disc(&mut pm, (212.0, 146.0), 6.0, &dark);
    line(&mut pm, (212.0, 146.0), (252.0, 146.0), 6.0, &dark);
    pm.encode_png().map_err(|e| e.to_string())
}

/// One member of a terminal: the model variable, its member name and kind.
pub struct Member {
    /// The variable of ModelVariables.
    pub variable: &'static str,
    /// Its name in the terminal (matched by a `bus` rule).
    pub member: &'static str,
}

/// The terminal kind both FMUs' crank terminals carry.
pub const SHAFT_KIND: &str = "_flapping_wing.RotationalShaft";

/// The vehicle's crank terminal: angle and speed out, torque in.
pub const VEHICLE_SHAFT: [Member; 3] = [
    Member {
        variable: "crankAngle",
        member: "phi",
    },
    Member {
        variable: "crankSpeed",
        member: "w",
    },
    Member {
        variable: "crankTorque",
        member: "tau",
    },
];

/// The drive's output shaft terminal: speed in, torque out.
pub const DRIVE_SHAFT: [Member; 2] = [
    Member {
        variable: "crankSpeed",
        member: "w",
    },
    Member {
        variable: "crankTorque",
        member: "tau",
    },
];

/// `terminalsAndIcons/terminalsAndIcons.xml` (fmi3TerminalsAndIcons.xsd) with one rotational
/// shaft terminal `name` of these members; the icon spans the coordinate system (-100..100,
/// 0.1 mm per unit: a 20 mm icon).
pub fn terminals_and_icons(name: &str, description: &str, members: &[Member]) -> String {
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('"', "&quot;")
    };
    let mut x = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiTerminalsAndIcons fmiVersion=\"3.0\">\n  <GraphicalRepresentation>\n    <CoordinateSystem x1=\"-100\" y1=\"-100\" x2=\"100\" y2=\"100\" suggestedScalingFactorTo_mm=\"0.1\"/>\n    <Icon x1=\"-100\" y1=\"-100\" x2=\"100\" y2=\"100\"/>\n  </GraphicalRepresentation>\n  <Terminals>\n",
    );
    x.push_str(&format!(
        "    <Terminal name=\"{}\" matchingRule=\"bus\" terminalKind=\"{SHAFT_KIND}\" description=\"{}\">\n",
        esc(name),
        esc(description)
    ));
    for m in members {
        x.push_str(&format!(
            "      <TerminalMemberVariable variableName=\"{}\" memberName=\"{}\" variableKind=\"signal\"/>\n",
            esc(m.variable),
            esc(m.member)
        ));
    }
    x.push_str("    </Terminal>\n  </Terminals>\n</fmiTerminalsAndIcons>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_icon_joints_close_both_loops_at_the_pivots() {
        let p = Params::default();
        let (_, sides, _) = vehicle_joints(ICON_CRANK_ANGLE, WING_FRACTION).unwrap();
        let (dx, dy) = (p.geometry.pivot_x, p.geometry.pivot_y);
        for ((_, c, _), x) in sides.iter().map(|s| (s[0], s[1], s[2])).zip([dx, -dx]) {
            assert!((c.0 - x).abs() < 1e-12 && (c.1 - dy).abs() < 1e-12, "{c:?}");
        }
    }

    #[test]
    fn the_icons_are_pngs_of_the_size() {
        for png in [vehicle_png().unwrap(), drive_png().unwrap()] {
            assert_eq!(&png[1..4], b"PNG");
            let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
            let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
            assert_eq!((w, h), (SIZE, SIZE));
        }
        assert_ne!(vehicle_png().unwrap(), drive_png().unwrap());
    }
}
