//! Soil that remembers: the plastic sinkage wheels leave in a soil
//! collider, kept on a grid of sparse tiles.
//!
//! A record lies on a plane of its collider's local frame (by default
//! x-z, a heightfield's, whose up is local +y), so it moves with the
//! collider's body; a cell holds the
//! rut depth z_p \[m\], the plastic sinkage the soil kept there along the
//! contact normal. The soil's previous maximum pressure is implied by it:
//! reloading follows sigma = K_u (z - z_p) up to the virgin curve
//! ([`terramech::WongReeceSoil::resultants_in_rut`]), so one value per cell
//! is the whole history.

use std::collections::HashMap;

use foldhash::fast::FixedState;
use terramech::Domain;

use crate::TerramechError;

/// Cells along a tile's side: a tile is 16 x 16 cells, the size that kept
/// Chrono's SCM record from slowing long runs down (projectchrono/chrono
/// PR #817, 16 x 16 tiles in f32).
pub const TILE_CELLS: usize = 16;

const TILE_AREA: usize = TILE_CELLS * TILE_CELLS;

/// The bytes one tile takes in a record: its cells (f32), its key and
/// stamps, and its place in the map. A record of cell size c \[m\] takes
/// `TILE_BYTES / (16 c)^2` bytes per m^2 of ground covered: 1.7 kB at
/// the default 5 cm.
pub const TILE_BYTES: usize = std::mem::size_of::<([i32; 2], Tile)>() + std::mem::size_of::<u64>();

/// The collider-local axis a soil's surface faces along; the record lies
/// on the plane of the other two.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum RecordAxis {
    /// Local +-x: the record's (a, b) are local (y, z).
    X,
    /// Local +-y, a heightfield's up: (a, b) are local (x, z).
    #[default]
    Y,
    /// Local +-z (a z-up world's cuboid): (a, b) are local (x, y).
    Z,
}

impl RecordAxis {
    /// A collider-local vector's coordinates on the record's plane.
    pub fn plane(self, v: rapier3d::prelude::Vector) -> [f32; 2] {
        match self {
            RecordAxis::X => [v.y, v.z],
            RecordAxis::Y => [v.x, v.z],
            RecordAxis::Z => [v.x, v.y],
        }
    }
}

/// How a soil collider's record is kept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordSettings {
    /// The side of a cell \[m\], in [1e-3, 10]; default 0.05. A wheel
    /// resolves ruts of about its width over a few cells.
    pub cell_size: f32,
    /// The most memory the tiles may take \[bytes\], at least
    /// [`TILE_BYTES`]; `None` (the default) for no limit. Past it the least
    /// recently pressed tiles are dropped, and the soil there forgets.
    pub budget_bytes: Option<usize>,
    /// The local axis the surface faces along; default +y.
    pub up: RecordAxis,
}

impl Default for RecordSettings {
    fn default() -> Self {
        Self {
            cell_size: 0.05,
            budget_bytes: None,
            up: RecordAxis::Y,
        }
    }
}

impl RecordSettings {
    /// The settings, or the first out of range.
    pub fn validate(self) -> Result<Self, TerramechError> {
        terramech::error::check(
            "cell_size",
            f64::from(self.cell_size),
            "m",
            Domain::Closed(1e-3, 10.0),
        )?;
        if let Some(budget) = self.budget_bytes {
            terramech::error::check(
                "budget_bytes",
                budget as f64,
                "bytes",
                Domain::Closed(TILE_BYTES as f64, f64::MAX),
            )?;
        }
        Ok(self)
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Tile {
    /// Rut depth per cell \[m\], row-major in (x, z).
    depth: [f32; TILE_AREA],
    /// The record's clock when a wheel last pressed it.
    pressed: u64,
    /// The record's version when a cell last changed.
    changed: u64,
}

/// A tile of a record, for rendering.
#[derive(Debug, Clone, Copy)]
pub struct TileView<'a> {
    /// The tile's index on the record's grid: it covers cells
    /// `16 index .. 16 (index + 1)` along local x and z.
    pub index: [i32; 2],
    /// The local (x, z) of its first cell's corner \[m\].
    pub origin: [f32; 2],
    /// Rut depth per cell \[m\], `depth[16 i + k]` at cell (i, k) along
    /// (x, z), centred at origin + (i + 1/2, k + 1/2) cell_size.
    pub depth: &'a [f32; TILE_AREA],
    /// The record's version when a cell of it last changed.
    pub changed: u64,
}

/// The plastic sinkage wheels have left in one soil collider.
///
/// Memory grows with the ground covered, one tile of 16 x 16 cells
/// allocated when a wheel first presses it, never with the run's length;
/// with a [`RecordSettings::budget_bytes`] it stays bounded.
#[derive(Debug, Clone, PartialEq)]
pub struct DeformationRecord {
    settings: RecordSettings,
    tiles: HashMap<[i32; 2], Tile, FixedState>,
    version: u64,
    forgot: u64,
    clock: u64,
}

/// One wheel's press on a record in a step: the cells its lowest line
/// swept, from the contact point back along its travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Press {
    /// The contact point, local (x, z) \[m\].
    pub point: [f32; 2],
    /// The direction of travel, local (x, z), unit.
    pub heading: [f32; 2],
    /// How far back from the point it swept \[m\].
    pub length: f32,
    /// Half the wheel's width \[m\].
    pub half_width: f32,
    /// The plastic sinkage it leaves \[m\].
    pub depth: f32,
}

impl DeformationRecord {
    /// An empty record, or the first setting out of range.
    pub fn new(settings: RecordSettings) -> Result<Self, TerramechError> {
        Ok(Self {
            settings: settings.validate()?,
            tiles: HashMap::default(),
            version: 0,
            forgot: 0,
            clock: 0,
        })
    }

    /// The settings it keeps.
    pub fn settings(&self) -> RecordSettings {
        self.settings
    }

    /// The rut depth \[m\] at collider-local `point` \[m\]: 0 where no
    /// wheel has pressed the soil, or where it forgot.
    pub fn depth_at_local(&self, point: rapier3d::prelude::Vector) -> f32 {
        let [a, b] = self.settings.up.plane(point);
        self.depth_at(a, b)
    }

    /// The rut depth \[m\] at (`x`, `z`) \[m\] on the record's plane
    /// (local x and z for the default [`RecordAxis::Y`]).
    pub fn depth_at(&self, x: f32, z: f32) -> f32 {
        let (tile, cell) = self.locate(x, z);
        self.tiles.get(&tile).map_or(0.0, |t| t.depth[cell])
    }

    /// Increases with every step that changes a cell.
    pub fn version(&self) -> u64 {
        self.version
    }

    /// The version at which tiles were last dropped (by
    /// [`Self::clear`] or the budget): a renderer that drew the record at
    /// an earlier version redraws all of it.
    pub fn forgot_at(&self) -> u64 {
        self.forgot
    }

    /// The tiles with a cell changed after `version`, in no particular
    /// order: what a renderer that drew the record at `version` updates.
    pub fn tiles_changed_since(&self, version: u64) -> impl Iterator<Item = TileView<'_>> {
        let side = self.settings.cell_size * TILE_CELLS as f32;
        self.tiles
            .iter()
            .filter(move |(_, tile)| tile.changed > version)
            .map(move |(&index, tile)| TileView {
                index,
                origin: [index[0] as f32 * side, index[1] as f32 * side],
                depth: &tile.depth,
                changed: tile.changed,
            })
    }

    /// Forgets every rut.
    pub fn clear(&mut self) {
        self.tiles.clear();
        self.version += 1;
        self.forgot = self.version;
    }

    /// The memory its tiles take \[bytes\]: [`TILE_BYTES`] a tile.
    pub fn memory_bytes(&self) -> usize {
        self.tiles.len() * TILE_BYTES
    }

    /// The deepest rut \[m\].
    pub fn max_depth(&self) -> f32 {
        self.cells().fold(0.0, f32::max)
    }

    /// The area of the cells with a rut \[m^2\].
    pub fn rut_area(&self) -> f32 {
        let cells = self.cells().filter(|&d| d > 0.0).count();
        cells as f32 * self.settings.cell_size * self.settings.cell_size
    }

    fn cells(&self) -> impl Iterator<Item = f32> + '_ {
        self.tiles.values().flat_map(|t| t.depth.iter().copied())
    }

    /// The tile and the cell within it of local (`x`, `z`).
    fn locate(&self, x: f32, z: f32) -> ([i32; 2], usize) {
        self.locate_cell(self.cell_of([x, z]))
    }

    /// The cell of (`x`, `z`) on the record's plane.
    fn cell_of(&self, [x, z]: [f32; 2]) -> [i32; 2] {
        let cell = |v: f32| {
            // floor without libm's call (no SSE4.1 round in the baseline
            // target); exact for |v| / cell_size below 2^23.
            let c = v / self.settings.cell_size;
            let i = c as i32;
            if (i as f32) > c { i - 1 } else { i }
        };
        [cell(x), cell(z)]
    }

    fn locate_cell(&self, cell: [i32; 2]) -> ([i32; 2], usize) {
        let n = TILE_CELLS as i32;
        let tile = [cell[0].div_euclid(n), cell[1].div_euclid(n)];
        let within = cell[0].rem_euclid(n) as usize * TILE_CELLS + cell[1].rem_euclid(n) as usize;
        (tile, within)
    }

    /// The rut depth \[m\] a wheel's width at local `point` rests on, the
    /// wheel's axle along `across` (local (x, z), unit): the shallowest of
    /// three samples across it, since a rigid wheel is carried by the
    /// highest floor under it. Their mean put a wheel half over another's
    /// rut (a rover's wheels in a turn, each off the track of the one
    /// ahead) into a rut under its whole width, where its part on the
    /// shallower floor still bore it, and the wheel lost the soil.
    pub(crate) fn depth_across(&self, point: [f32; 2], across: [f32; 2], half_width: f32) -> f32 {
        // The cells are mostly in one tile: one lookup.
        let mut last: Option<([i32; 2], Option<&Tile>)> = None;
        let mut depth = |cell: [i32; 2]| {
            let (key, within) = self.locate_cell(cell);
            let tile = match last {
                Some((k, tile)) if k == key => tile,
                _ => {
                    let tile = self.tiles.get(&key);
                    last = Some((key, tile));
                    tile
                }
            };
            tile.map_or(0.0, |t| t.depth[within])
        };
        let c = self.settings.cell_size;
        let mut at = |t: f32| {
            let (x, z) = (
                point[0] + across[0] * t * half_width,
                point[1] + across[1] * t * half_width,
            );
            // Bilinear between the four cell centres around the point.
            let [i, k] = self.cell_of([x - 0.5 * c, z - 0.5 * c]);
            let (u, v) = (x / c - 0.5 - i as f32, z / c - 0.5 - k as f32);
            let (d00, d10) = (depth([i, k]), depth([i + 1, k]));
            let (d01, d11) = (depth([i, k + 1]), depth([i + 1, k + 1]));
            (d00 * (1.0 - u) + d10 * u) * (1.0 - v) + (d01 * (1.0 - u) + d11 * u) * v
        };
        at(-0.5).min(at(0.0)).min(at(0.5))
    }

    /// Applies one step's presses: each cell whose centre a press swept
    /// keeps the deeper of its rut and the press's (the cell under the
    /// contact point at least); then drops the least recently pressed
    /// tiles past the budget.
    pub(crate) fn apply<'p>(&mut self, presses: impl IntoIterator<Item = &'p Press>) {
        let mut presses = presses.into_iter().peekable();
        if presses.peek().is_none() {
            return;
        }
        self.clock += 1;
        let next = self.version + 1;
        let mut changed = false;
        let c = self.settings.cell_size;
        for press in presses {
            let [hx, hz] = press.heading;
            let (across_x, across_z) = (-hz, hx);
            let back = press.length.max(0.0);
            let w = press.half_width;
            // The rectangle's corners, for the cells to visit.
            let corners = [(0.0, -w), (0.0, w), (-back, -w), (-back, w)].map(|(s, t)| {
                (
                    press.point[0] + hx * s + across_x * t,
                    press.point[1] + hz * s + across_z * t,
                )
            });
            let (mut lo, mut hi) = ([i32::MAX; 2], [i32::MIN; 2]);
            for (x, z) in corners {
                let cell = self.cell_of([x, z]);
                for k in 0..2 {
                    lo[k] = lo[k].min(cell[k]);
                    hi[k] = hi[k].max(cell[k]);
                }
            }
            let centre_cell = self.cell_of(press.point);
            let (clock, tiles, n) = (self.clock, &mut self.tiles, TILE_CELLS as i32);
            let pressed = |i: i32, k: i32| {
                let (dx, dz) = (
                    (i as f32 + 0.5) * c - press.point[0],
                    (k as f32 + 0.5) * c - press.point[1],
                );
                let along = dx * hx + dz * hz;
                let side = dx * across_x + dz * across_z;
                ((-back..=0.0).contains(&along) && side.abs() <= w) || [i, k] == centre_cell
            };
            // Tile by tile, so that a press looks each of its few tiles up
            // once rather than once per cell.
            for tx in lo[0].div_euclid(n)..=hi[0].div_euclid(n) {
                for tz in lo[1].div_euclid(n)..=hi[1].div_euclid(n) {
                    let mut cells = [0u64; TILE_AREA / 64];
                    for i in lo[0].max(tx * n)..=hi[0].min(tx * n + n - 1) {
                        for k in lo[1].max(tz * n)..=hi[1].min(tz * n + n - 1) {
                            if pressed(i, k) {
                                let within =
                                    (i - tx * n) as usize * TILE_CELLS + (k - tz * n) as usize;
                                cells[within / 64] |= 1 << (within % 64);
                            }
                        }
                    }
                    if cells == [0; TILE_AREA / 64] {
                        continue;
                    }
                    let tile = tiles.entry([tx, tz]).or_insert_with(|| Tile {
                        depth: [0.0; TILE_AREA],
                        pressed: clock,
                        changed: next,
                    });
                    tile.pressed = clock;
                    for (word, &bits) in cells.iter().enumerate() {
                        let mut bits = bits;
                        while bits != 0 {
                            let within = word * 64 + bits.trailing_zeros() as usize;
                            bits &= bits - 1;
                            if press.depth > tile.depth[within] {
                                tile.depth[within] = press.depth;
                                tile.changed = next;
                                changed = true;
                            }
                        }
                    }
                }
            }
        }
        if changed {
            self.version = next;
        }
        self.keep_budget();
    }

    /// Drops the least recently pressed tiles until the record takes at
    /// most seven eighths of its budget, so that eviction runs once per
    /// eighth of the budget newly covered rather than at every new tile.
    fn keep_budget(&mut self) {
        let Some(budget) = self.settings.budget_bytes else {
            return;
        };
        if self.memory_bytes() <= budget {
            return;
        }
        let keep = (budget - budget / 8) / TILE_BYTES;
        let mut order: Vec<(u64, [i32; 2])> =
            self.tiles.iter().map(|(k, t)| (t.pressed, *k)).collect();
        // Ties (tiles pressed in one step) go by index: the same tiles go
        // whatever the map's order.
        order.sort_unstable();
        for (_, key) in &order[..order.len().saturating_sub(keep.max(1))] {
            self.tiles.remove(key);
        }
        self.version += 1;
        self.forgot = self.version;
    }

    /// The record as bytes, for saving with the world:
    /// [`Self::from_bytes`] restores it exactly. Little-endian; the tiles
    /// sorted by index, so that equal records give equal bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(64 + self.tiles.len() * (24 + 4 * TILE_AREA));
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&self.settings.cell_size.to_le_bytes());
        out.extend_from_slice(&(self.settings.budget_bytes.map_or(0, |b| b as u64)).to_le_bytes());
        out.push(self.settings.up as u8);
        for v in [
            self.version,
            self.forgot,
            self.clock,
            self.tiles.len() as u64,
        ] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        let mut keys: Vec<_> = self.tiles.keys().copied().collect();
        keys.sort_unstable();
        for key in keys {
            let tile = &self.tiles[&key];
            out.extend_from_slice(&key[0].to_le_bytes());
            out.extend_from_slice(&key[1].to_le_bytes());
            out.extend_from_slice(&tile.pressed.to_le_bytes());
            out.extend_from_slice(&tile.changed.to_le_bytes());
            for d in &tile.depth {
                out.extend_from_slice(&d.to_le_bytes());
            }
        }
        out
    }

    /// A record from [`Self::to_bytes`]'s bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, TerramechError> {
        let mut reader = Reader { bytes };
        if reader.take(MAGIC.len())? != MAGIC {
            return Err(TerramechError::RecordBytes("not a deformation record"));
        }
        let cell_size = f32::from_le_bytes(reader.array()?);
        let budget = u64::from_le_bytes(reader.array()?);
        let up = match reader.array::<1>()?[0] {
            0 => RecordAxis::X,
            1 => RecordAxis::Y,
            2 => RecordAxis::Z,
            _ => return Err(TerramechError::RecordBytes("an up axis other than x, y, z")),
        };
        let settings = RecordSettings {
            cell_size,
            budget_bytes: (budget > 0).then_some(budget as usize),
            up,
        };
        let mut record = Self::new(settings)?;
        let [version, forgot, clock, count] =
            [(); 4].map(|_| reader.array().map(u64::from_le_bytes));
        (record.version, record.forgot, record.clock) = (version?, forgot?, clock?);
        for _ in 0..count? {
            let key = [
                i32::from_le_bytes(reader.array()?),
                i32::from_le_bytes(reader.array()?),
            ];
            let pressed = u64::from_le_bytes(reader.array()?);
            let changed = u64::from_le_bytes(reader.array()?);
            let mut depth = [0.0; TILE_AREA];
            for d in &mut depth {
                *d = f32::from_le_bytes(reader.array()?);
                if !d.is_finite() || *d < 0.0 {
                    return Err(TerramechError::RecordBytes(
                        "a rut depth is negative or not finite",
                    ));
                }
            }
            record.tiles.insert(
                key,
                Tile {
                    depth,
                    pressed,
                    changed,
                },
            );
        }
        if !reader.bytes.is_empty() {
            return Err(TerramechError::RecordBytes("bytes past the record's end"));
        }
        Ok(record)
    }
}

const MAGIC: &[u8] = b"terramech-record-1\0";

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], TerramechError> {
        if self.bytes.len() < n {
            return Err(TerramechError::RecordBytes(
                "the bytes end inside the record",
            ));
        }
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], TerramechError> {
        Ok(self.take(N)?.try_into().expect("took N bytes"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn press(x: f32, depth: f32) -> Press {
        Press {
            point: [x, 0.0],
            heading: [1.0, 0.0],
            length: 0.1,
            half_width: 0.1,
            depth,
        }
    }

    /// Across a wheel's width the record gives the shallowest of its three
    /// samples; along it, each sample runs linearly between cell centres.
    #[test]
    fn a_wheel_rests_on_the_highest_floor_under_it() {
        let mut record = DeformationRecord::new(RecordSettings::default()).unwrap();
        // A rut 2 mm deep in the cells of z in [0, 0.1] and x in [0.9, 1.0].
        record.apply(&[Press {
            point: [0.999, 0.05],
            heading: [1.0, 0.0],
            length: 0.1,
            half_width: 0.05,
            depth: 0.002,
        }]);
        let axle = [0.0, 1.0];
        // A wheel 0.08 m wide centred on z = 0.05: all three samples in it.
        assert_eq!(record.depth_across([0.95, 0.05], axle, 0.04), 0.002);
        // 0.2 m wide centred on z = 0: its side at z = -0.05 is on virgin
        // soil, though its middle is over the rut's edge.
        assert_eq!(record.depth_across([0.95, 0.0], axle, 0.1), 0.0);
        // Along x, halfway from the rut's last cell centre (0.975) to the
        // next (1.025): half its depth.
        let half = record.depth_across([1.0, 0.05], axle, 0.0);
        assert!((half - 0.001).abs() < 1e-9, "{half}");
    }

    #[test]
    fn a_press_deepens_the_cells_it_swept_and_no_others() {
        let mut record = DeformationRecord::new(RecordSettings::default()).unwrap();
        record.apply(&[press(0.99, 0.02)]);
        // Swept: x in [0.89, 0.99], z in [-0.1, 0.1]: the cells centred at
        // x = 0.925, 0.975 and z = +-0.025, +-0.075.
        assert_eq!(record.depth_at(0.96, 0.04), 0.02);
        assert_eq!(record.depth_at(0.91, -0.06), 0.02);
        assert_eq!(record.depth_at(1.06, 0.0), 0.0);
        assert_eq!(record.depth_at(0.96, 0.16), 0.0);
        // A shallower press keeps the rut, a deeper one deepens it.
        let v = record.version();
        record.apply(&[press(0.99, 0.01)]);
        assert_eq!((record.depth_at(0.96, 0.04), record.version()), (0.02, v));
        record.apply(&[press(0.99, 0.03)]);
        assert_eq!(record.depth_at(0.96, 0.04), 0.03);
        assert!(record.version() > v);
        // z < 0 and z > 0 are in two tiles.
        assert_eq!(record.tiles_changed_since(v).count(), 2);
        assert_eq!(record.tiles_changed_since(record.version()).count(), 0);
        // 2 x 4 cells of 5 cm.
        assert!((record.rut_area() - 8.0 * 0.0025).abs() < 1e-6);
    }

    #[test]
    fn the_budget_drops_the_least_recently_pressed_tiles() {
        let budget = 4 * TILE_BYTES;
        let settings = RecordSettings {
            budget_bytes: Some(budget),
            ..RecordSettings::default()
        };
        let mut record = DeformationRecord::new(settings).unwrap();
        // Tiles are 0.8 m wide: one new tile every 2 m.
        for k in 0..40 {
            record.apply(&[press(2.0 * k as f32 + 0.4, 0.01)]);
            assert!(record.memory_bytes() <= budget);
        }
        assert!(record.depth_at(78.35, 0.0) > 0.0, "the last press is kept");
        assert_eq!(record.depth_at(0.35, 0.0), 0.0, "the first is forgotten");
        assert!(record.forgot_at() > 0);
    }

    #[test]
    fn bytes_restore_the_record_exactly_and_reject_garbage() {
        let mut record = DeformationRecord::new(RecordSettings::default()).unwrap();
        record.apply(&[press(-3.0, 0.02), press(7.0, 0.01)]);
        let bytes = record.to_bytes();
        let back = DeformationRecord::from_bytes(&bytes).unwrap();
        assert_eq!(back, record);
        assert_eq!(back.to_bytes(), bytes);
        assert!(DeformationRecord::from_bytes(&bytes[..bytes.len() - 1]).is_err());
        assert!(DeformationRecord::from_bytes(b"nonsense").is_err());
        let bad = RecordSettings {
            cell_size: 0.0,
            ..RecordSettings::default()
        };
        let message = DeformationRecord::new(bad).unwrap_err().to_string();
        assert!(message.contains("cell_size"), "{message}");
    }
}
