//! Uneven ground: a seeded height field the robot walks on in place of the flat ground.
//!
//! The field is a grid of vertices [`Terrain::CELL_M`] apart covering x in [-1, 3] m and y in
//! [-1.5, 1.5] m (15 steps of the fastest preset stay well inside), each vertex's height drawn uniform in
//! [-r/2, r/2] for a roughness r (m): any two vertices differ by at most r, and a 5 cm cell (half a foot
//! length) puts the four sole sensors of a foot on different heights. The ground within
//! [`Terrain::FLAT_RADIUS_M`] of the start is flat at 0 (every vertex of a cell reaching into that disk),
//! so that the robot starts standing on flat ground; over the next [`Terrain::FLAT_RADIUS_M`] the
//! roughness ramps in linearly. Between vertices
//! the ground is the two triangles of each cell that rapier's height field (parry) uses, which
//! [`Terrain::height_at`] reproduces.

use crate::error::{Error, Result};
use crate::random::Random;

/// The largest roughness, m: beyond a few centimetres a 30 cm robot is climbing, not walking.
pub const MAX_ROUGHNESS_M: f64 = 0.05;

/// A height field over the ground plane (world frame, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    /// World (x, y) of vertex (0, 0), m.
    pub origin: [f64; 2],
    /// Vertex spacing along x and y, m.
    pub cell: f64,
    /// Vertices along x.
    pub nx: usize,
    /// Vertices along y.
    pub ny: usize,
    /// Vertex heights, m, row-major over y: vertex (ix, iy) is `heights[iy * nx + ix]`.
    pub heights: Vec<f64>,
    /// The roughness the field was drawn with, m.
    pub roughness: f64,
}

impl Terrain {
    /// Vertex spacing, m.
    pub const CELL_M: f64 = 0.05;
    /// Radius of the flat patch the robot starts on, m.
    pub const FLAT_RADIUS_M: f64 = 0.12;
    /// x extent, m.
    pub const X_RANGE: [f64; 2] = [-1.0, 3.0];
    /// y extent, m.
    pub const Y_RANGE: [f64; 2] = [-1.5, 1.5];

    /// The field of roughness `roughness` m drawn from `seed`.
    pub fn rough(roughness: f64, seed: u64) -> Result<Self> {
        if !(0.0..=MAX_ROUGHNESS_M).contains(&roughness) {
            return Err(Error::invalid(
                "roughness",
                roughness,
                format!("must be in [0, {MAX_ROUGHNESS_M}] m"),
            ));
        }
        let cell = Self::CELL_M;
        let nx = ((Self::X_RANGE[1] - Self::X_RANGE[0]) / cell).round() as usize + 1;
        let ny = ((Self::Y_RANGE[1] - Self::Y_RANGE[0]) / cell).round() as usize + 1;
        let mut rng = Random::new(seed, 4);
        let r0 = Self::FLAT_RADIUS_M;
        let mut heights = Vec::with_capacity(nx * ny);
        for iy in 0..ny {
            for ix in 0..nx {
                let x = Self::X_RANGE[0] + ix as f64 * cell;
                let y = Self::Y_RANGE[0] + iy as f64 * cell;
                // Every vertex of a cell that reaches into the flat disk is at 0 (a vertex up to a cell
                // diagonal away from it), so the disk is flat, not just its vertices.
                let flat = r0 + cell * std::f64::consts::SQRT_2;
                let ramp = ((x.hypot(y) - flat) / r0).clamp(0.0, 1.0);
                // Drawn for every vertex, so a vertex's height does not depend on the flat patch.
                let h = 0.5 * roughness * rng.symmetric();
                heights.push(ramp * h);
            }
        }
        Ok(Terrain {
            origin: [Self::X_RANGE[0], Self::Y_RANGE[0]],
            cell,
            nx,
            ny,
            heights,
            roughness,
        })
    }

    /// Height of vertex (ix, iy), m.
    pub fn vertex(&self, ix: usize, iy: usize) -> f64 {
        self.heights[iy * self.nx + ix]
    }

    /// The ground height at world (x, y), m (the triangles of parry's height field; the edge height
    /// outside the field).
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        let fx = ((x - self.origin[0]) / self.cell).clamp(0.0, (self.nx - 1) as f64);
        let fy = ((y - self.origin[1]) / self.cell).clamp(0.0, (self.ny - 1) as f64);
        let ix = (fx.floor() as usize).min(self.nx - 2);
        let iy = (fy.floor() as usize).min(self.ny - 2);
        let (u, v) = (fx - ix as f64, fy - iy as f64);
        // parry splits each cell along the diagonal from its (x1, y0) to its (x0, y1) corner (the world
        // sees parry's rows along x and its columns along y, see `crate::world`).
        let h00 = self.vertex(ix, iy);
        let h10 = self.vertex(ix + 1, iy);
        let h01 = self.vertex(ix, iy + 1);
        let h11 = self.vertex(ix + 1, iy + 1);
        if u + v <= 1.0 {
            h00 + u * (h10 - h00) + v * (h01 - h00)
        } else {
            h11 + (1.0 - u) * (h01 - h11) + (1.0 - v) * (h10 - h11)
        }
    }

    /// The largest vertex height, m.
    pub fn max_height(&self) -> f64 {
        self.heights.iter().copied().fold(0.0, f64::max)
    }
}
