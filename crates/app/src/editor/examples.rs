//! The paper's Examples 1–4 and two motions of planar segments (a turntable, a door that slides),
//! embedded for the Examples menu and the start project.

/// One embedded example.
#[derive(Clone, Copy, Debug)]
pub struct Example {
    /// The menu entry.
    pub title: &'static str,
    /// The project file.
    pub json: &'static str,
}

/// Examples 1–4 of Section 6, then the turntable and the door and slide (every segment a turn
/// about one axis: planar, solved without the quartic (21)).
pub const EXAMPLES: [Example; 6] = [
    Example {
        title: "Example 1: curve (38), exact data (39)",
        json: include_str!("../../../../assets/examples/example1.json"),
    },
    Example {
        title: "Example 2: curve (38), Algorithm 1, γ = 230",
        json: include_str!("../../../../assets/examples/example2.json"),
    },
    Example {
        title: "Example 3: Table 1, Algorithm 1, γ = 1200",
        json: include_str!("../../../../assets/examples/example3.json"),
    },
    Example {
        title: "Example 4: Table 2, estimated curvature data",
        json: include_str!("../../../../assets/examples/example4.json"),
    },
    Example {
        title: "Turntable: 90° a second about z (planar)",
        json: include_str!("../../../../assets/examples/turntable.json"),
    },
    Example {
        title: "Door and slide: a turn about x while sliding (planar)",
        json: include_str!("../../../../assets/examples/door-and-slide.json"),
    },
];

/// The index of the turntable in [`EXAMPLES`].
pub const TURNTABLE: usize = 4;
/// The index of the door and slide in [`EXAMPLES`].
pub const DOOR_AND_SLIDE: usize = 5;

/// The project the editor starts with when none is given (Example 3: admissible everywhere).
pub const START: usize = 2;
