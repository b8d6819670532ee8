//! The demo's terrain: a heightmap image read into heights, and the
//! heightfield colliders made of it, free of Bevy's app so that the
//! Rapier-only benchmark shares it with the demo.

use std::path::Path;

use rapier3d::prelude::{
    ColliderBuilder, ColliderHandle, ColliderSet, HeightFieldFlags, Pose, Rotation, SharedShape,
    Vector,
};

/// The workspace's `assets/` folder.
pub fn assets_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

/// The demo's two soil regions: firm for z < 0, loose for z >= 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SoilRegion {
    /// Firm ground, `assets/soils/firm.soil.toml`.
    Firm,
    /// Loose sand, `assets/soils/loose.soil.toml`.
    Loose,
}

impl SoilRegion {
    /// Both, in the order of [`Heightmap::region_rows`].
    pub const ALL: [SoilRegion; 2] = [SoilRegion::Firm, SoilRegion::Loose];

    /// The Wong-Reece model of the region's soil file.
    pub fn model(self) -> Result<terramech::Model, String> {
        let path = assets_dir().join(self.asset_path());
        match terramech::Soil::load(&path).map(|s| s.wong_reece) {
            Ok(Some(soil)) => Ok(terramech::Model::WongReece(soil)),
            Ok(None) => Err(format!("{}: no Wong-Reece soil", path.display())),
            Err(e) => Err(e.to_string()),
        }
    }

    /// The soil file under `assets/`.
    pub fn asset_path(self) -> &'static str {
        match self {
            SoilRegion::Firm => "soils/firm.soil.toml",
            SoilRegion::Loose => "soils/loose.soil.toml",
        }
    }
}

/// Terrain extent along x \[m\] (the heightmap's width).
pub const TERRAIN_X: f32 = 160.0;
/// Terrain extent along z \[m\] (the heightmap's height).
pub const TERRAIN_Z: f32 = 80.0;
/// Height of a white heightmap pixel \[m\].
pub const TERRAIN_HEIGHT: f32 = 10.0;
/// The heightmap's heights \[m\], row-major by z then x.
#[derive(Debug, Clone)]
pub struct Heightmap {
    /// Samples along x.
    pub nx: usize,
    /// Samples along z.
    pub nz: usize,
    /// heights\[j * nx + i\] at x = -TERRAIN_X/2 + i dx, z = -TERRAIN_Z/2 + j dz.
    pub heights: Vec<f32>,
}

impl Heightmap {
    /// Decodes a 16-bit (or 8-bit) greyscale PNG: black is 0 m, white
    /// [`TERRAIN_HEIGHT`].
    pub fn load(path: &Path) -> Result<Self, String> {
        let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
        let file = std::fs::File::open(path).map_err(|e| err(&e))?;
        let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
        decoder.set_transformations(png::Transformations::EXPAND);
        let mut reader = decoder.read_info().map_err(|e| err(&e))?;
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).map_err(|e| err(&e))?;
        let (nx, nz) = (info.width as usize, info.height as usize);
        let channels = info.color_type.samples();
        let heights = match info.bit_depth {
            png::BitDepth::Sixteen => (0..nx * nz)
                .map(|k| {
                    let o = k * channels * 2;
                    f32::from(u16::from_be_bytes([buf[o], buf[o + 1]])) / 65535.0
                })
                .collect::<Vec<_>>(),
            png::BitDepth::Eight => (0..nx * nz)
                .map(|k| f32::from(buf[k * channels]) / 255.0)
                .collect(),
            depth => return Err(err(&format!("unsupported bit depth {depth:?}"))),
        };
        if nx < 2 || nz < 3 {
            return Err(err(&"the heightmap needs at least 2 x 3 samples"));
        }
        Ok(Self {
            nx,
            nz,
            heights: heights.into_iter().map(|h| h * TERRAIN_HEIGHT).collect(),
        })
    }

    /// The spacing of the samples along x and z \[m\].
    pub fn spacing(&self) -> (f32, f32) {
        (
            TERRAIN_X / (self.nx - 1) as f32,
            TERRAIN_Z / (self.nz - 1) as f32,
        )
    }

    /// The heights of rows `rows` (z indices) as a y-up heightfield shape
    /// centred on the rows' middle, and that middle's z \[m\].
    pub fn heightfield(&self, rows: std::ops::Range<usize>) -> (SharedShape, f32) {
        let nrows = rows.len();
        let (_, dz) = self.spacing();
        // Heightfield data is column-major: row (z) index + column (x) index * nrows.
        let mut data = vec![0.0; nrows * self.nx];
        for (r, j) in rows.clone().enumerate() {
            for i in 0..self.nx {
                data[r + i * nrows] = self.heights[j * self.nx + i];
            }
        }
        let extent_z = dz * (nrows - 1) as f32;
        let shape = SharedShape::heightfield_with_flags(
            rapier3d::parry::utils::Array2::new(nrows, self.nx, data),
            Vector::new(TERRAIN_X, 1.0, extent_z),
            HeightFieldFlags::FIX_INTERNAL_EDGES,
        );
        let centre_z = -TERRAIN_Z / 2.0 + dz * (rows.start as f32 + (nrows - 1) as f32 / 2.0);
        (shape, centre_z)
    }

    /// The terrain height \[m\] at (x, z), nearest sample.
    pub fn height_at(&self, x: f32, z: f32) -> f32 {
        let i = (((x + TERRAIN_X / 2.0) / TERRAIN_X) * (self.nx - 1) as f32).round();
        let j = (((z + TERRAIN_Z / 2.0) / TERRAIN_Z) * (self.nz - 1) as f32).round();
        let (i, j) = (
            (i.max(0.0) as usize).min(self.nx - 1),
            (j.max(0.0) as usize).min(self.nz - 1),
        );
        self.heights[j * self.nx + i]
    }

    /// The height \[m\] of the demo's render mesh at (x, z): linear over
    /// its triangles, which split each cell of samples (i, j) along the
    /// diagonal from (i + 1, j) to (i, j + 1).
    pub fn surface_at(&self, x: f32, z: f32) -> f32 {
        let (dx, dz) = self.spacing();
        let fx = ((x + TERRAIN_X / 2.0) / dx).clamp(0.0, (self.nx - 1) as f32);
        let fz = ((z + TERRAIN_Z / 2.0) / dz).clamp(0.0, (self.nz - 1) as f32);
        let (i, j) = (
            (fx as usize).min(self.nx - 2),
            (fz as usize).min(self.nz - 2),
        );
        let (u, v) = (fx - i as f32, fz - j as f32);
        let h = |di: usize, dj: usize| self.heights[(j + dj) * self.nx + i + di];
        if u + v <= 1.0 {
            h(0, 0) + u * (h(1, 0) - h(0, 0)) + v * (h(0, 1) - h(0, 0))
        } else {
            h(1, 1) + (1.0 - u) * (h(0, 1) - h(1, 1)) + (1.0 - v) * (h(1, 0) - h(1, 1))
        }
    }

    /// The rows of the firm region (z < 0) and of the loose one (z >= 0),
    /// sharing the middle row.
    pub fn region_rows(&self) -> [std::ops::Range<usize>; 2] {
        let mid = self.nz / 2;
        [0..mid + 1, mid..self.nz]
    }

    /// Inserts the firm and the loose region as heightfield colliders of a
    /// z-up world (the image's x along x, its z along -y), friction 0.8;
    /// returns them in that order.
    pub fn insert_z_up(&self, colliders: &mut ColliderSet) -> [ColliderHandle; 2] {
        self.region_rows().map(|rows| {
            let (shape, centre_z) = self.heightfield(rows);
            let pose = Pose::from_parts(Z_UP * Vector::new(0.0, 0.0, centre_z), Z_UP);
            colliders.insert(ColliderBuilder::new(shape).position(pose).friction(0.8))
        })
    }

    /// The terrain height \[m\] at (x, y) of the z-up world of
    /// [`Heightmap::insert_z_up`], nearest sample.
    pub fn height_at_z_up(&self, x: f32, y: f32) -> f32 {
        self.height_at(x, -y)
    }
}

/// The rotation taking the heightfield's y-up frame onto a z-up world.
pub const Z_UP: Rotation = Rotation::from_xyzw(
    std::f32::consts::FRAC_1_SQRT_2,
    0.0,
    0.0,
    std::f32::consts::FRAC_1_SQRT_2,
);
