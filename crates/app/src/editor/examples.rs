//! The paper's Examples 1–4, embedded for the Examples menu and the start project.

/// One embedded example.
#[derive(Clone, Copy, Debug)]
pub struct Example {
    /// The menu entry.
    pub title: &'static str,
    /// The project file.
    pub json: &'static str,
}

/// Examples 1–4 of Section 6.
pub const EXAMPLES: [Example; 4] = [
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
];

/// The project the editor starts with when none is given (Example 3: admissible everywhere).
pub const START: usize = 2;
