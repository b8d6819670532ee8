//! The Wong-Reece contact law tabulated for one soil and wheel: the
//! resultants at the nodes of a grid over sinkage, slip and side slip,
//! interpolated trilinearly, for an engine that evaluates the law for many
//! wheels every step (the Rapier plugin's ray-cast vehicles).
//!
//! The grid's coordinates follow where the resultants bend: sqrt(z / r),
//! since F_n grows as z^(n + 1/2) from the surface; sign(i) sqrt(|i|) and
//! sqrt(beta / beta_max), since the Janosi-Hanamoto shear saturates within
//! a few shear moduli of zero slip and zero slip angle. The nodes are the
//! integrals of [`WongReeceSoil::resultants_with_side_slip_f32`] by an
//! 8-point rule instead of its 14 and 16, at half the cost of a node: the
//! table's worst errors against the quadrature are the same to three
//! digits with either (the interpolation's, `tests/contact_table.rs`).
//! Each node is computed the first time a cell it is a corner of is read,
//! into storage reserved zeroed at construction: the operating system
//! commits only the pages of the states the wheels visit, and a filling
//! table allocates nothing.
//!
//! In a rut ([`WongReeceSoil::resultants_in_rut`]) the law has a fourth
//! argument, the rut's depth z_p. The table keeps a layer of nodes at
//! each of 17 depths along sqrt(z_p / (r / 2)), the first a rut of
//! vanishing depth (whose reloading line already caps the stress near the
//! floor, so that it is not virgin soil's layer), and interpolates
//! linearly between the two about a state's. A layer is reserved the
//! first time a wheel reads a rut near its depth. Its slip and slip angle
//! cells are twice virgin soil's: the errors are the sinkage axis' (the
//! same to two digits at either width), and the states a fleet visits in
//! ruts, spread over four axes, then fill a quarter of the nodes.

use wide::f32x8;

use crate::contact::{ArcSines, ContactAnswer, ContactState, wong_reece_answer};
use crate::soil::WongReeceSoil;
use crate::wheel::Wheel;
use crate::wong_reece::{ContactAngles, SideSlip, WongReeceResultants};

/// The grid of one layer of nodes: cells along sqrt(z / r),
/// sign(i) sqrt(|i|) and sqrt(beta / beta_max).
#[derive(Debug, Clone, Copy)]
struct Grid {
    cells: [usize; 3],
}

/// Virgin soil's grid.
const VIRGIN: Grid = Grid {
    cells: [96, 96, 48],
};
/// A rut depth's ([`crate::table`]): its sinkage nodes are virgin soil's,
/// as the contact arc's angles are the same functions of the sinkage
/// below the floor.
const IN_RUT: Grid = Grid {
    cells: [VIRGIN.cells[0], VIRGIN.cells[1] / 2, VIRGIN.cells[2] / 2],
};
const _: () = assert!(IN_RUT.cells[0] == VIRGIN.cells[0]);
/// Cells along sqrt(z_p / (RUT_SPAN r)), the rut's depth.
const RUT_CELLS: usize = 16;
/// The deepest rut tabulated, as a fraction of the radius: a wheel in a
/// deeper one integrates the law.
const RUT_SPAN: f64 = 0.5;
/// Resultants per node (seven, and one lane of padding).
const FIELDS: usize = 8;
/// The nodes are stored in tiles of 4 x 4 x 4, so that a cell's corners
/// are a few cache lines apart rather than a sinkage layer (150 KiB).
const TILE: usize = 4;
const TILE_NODES: usize = TILE * TILE * TILE;

impl Grid {
    /// Tiles along each axis.
    const fn tiles(self) -> [usize; 3] {
        let c = self.cells;
        [
            (c[0] + 1).div_ceil(TILE),
            (c[1] + 1).div_ceil(TILE),
            (c[2] + 1).div_ceil(TILE),
        ]
    }

    /// The nodes its tiles hold.
    const fn nodes(self) -> usize {
        let t = self.tiles();
        t[0] * t[1] * t[2] * TILE_NODES
    }

    /// Where node `k` is stored.
    fn slot(self, k: [usize; 3]) -> usize {
        let tiles = self.tiles();
        let (t, l) = (k.map(|c| c / TILE), k.map(|c| c % TILE));
        ((t[0] * tiles[1] + t[1]) * tiles[2] + t[2]) * TILE_NODES
            + (l[0] * TILE + l[1]) * TILE
            + l[2]
    }
}

/// The largest slip angle tabulated, atan([`SideSlip::TAN_MAX`]) \[rad\].
fn beta_max() -> f64 {
    SideSlip::TAN_MAX.atan()
}

/// The Wong-Reece contact law of one soil and wheel, tabulated
/// ([`crate::table`]).
///
/// Against the quadrature it tabulates, at every slip and slip angles of up
/// to 60 degrees, each force is within [`Self::TOLERANCE`] of the load
/// scale at sinkages of 10% to 60% of the radius, and within
/// [`Self::SHALLOW_TOLERANCE`] at 3% to 10% (`tests/contact_table.rs`,
/// every Wong-Reece preset, Earth and Moon gravity). A wheel that needs
/// the quadrature's 1e-4 integrates the law instead.
///
/// In a rut up to half the radius deep the table gives
/// [`WongReeceSoil::resultants_in_rut`] within [`Self::RUT_TOLERANCE`];
/// in a deeper one [`Self::contact`] integrates the law.
///
/// Memory: 32 B per node, computed on first use (one integration); virgin
/// soil's 461 041 nodes take 16 MiB in their tiles, and each of the 17 rut
/// depths' 145 600 nodes 4.7 MB, reserved as untouched zero pages of which
/// a wheel commits those around the states it visits.
///
/// ```
/// use terramech::{ContactTable, Preset, SideSlip, Wheel};
/// let soil = Preset::LeteSand.soil().wong_reece.unwrap();
/// let wheel = Wheel::paper();
/// let mut table = ContactTable::new(soil, wheel);
/// let side = SideSlip { tan_angle: 0.05, gravity: 9.81 };
/// let (tabulated, integrated) = (
///     table.resultants(0.03, 0.2, side),
///     soil.resultants_with_side_slip(&wheel, 0.03, 0.2, side),
/// );
/// let scale = integrated.fz();
/// assert!((tabulated.fx() - integrated.fx()).abs() < ContactTable::TOLERANCE * scale);
/// assert!((tabulated.fy() - integrated.fy()).abs() < ContactTable::TOLERANCE * scale);
/// ```
pub struct ContactTable {
    soil: WongReeceSoil,
    wheel: Wheel,
    /// Virgin soil's nodes, then each rut depth node's
    /// ([`ContactTable::rut_depth_at`]), reserved when first read.
    layers: Box<[Layer]>,
    /// What depends on the sinkage alone, at each sinkage node: in a rut
    /// too, whose sinkage is the floor's.
    arcs: Box<[ContactArc]>,
}

/// The nodes of one rut depth.
#[derive(Default)]
struct Layer {
    grid: Option<Grid>,
    /// The nodes in their tiles ([`slot`]), [`FIELDS`] values each.
    nodes: Vec<f32>,
    filled: Vec<bool>,
}

impl Layer {
    /// Zeros from the allocator's zeroed pages, committed as the nodes are
    /// filled.
    fn reserve(&mut self, grid: Grid) {
        if self.grid.is_none() {
            self.grid = Some(grid);
            self.nodes = vec![0.0; grid.nodes() * FIELDS];
            self.filled = vec![false; grid.nodes()];
        }
    }

    fn memory_bytes(&self) -> usize {
        let filled = self.filled.iter().filter(|&&f| f).count();
        filled * FIELDS * std::mem::size_of::<f32>() + self.filled.len()
    }
}

/// A clone copies the filled nodes only: the rest stays uncommitted.
impl Clone for Layer {
    fn clone(&self) -> Self {
        let mut nodes = vec![0.0; self.nodes.len()];
        for (index, _) in self.filled.iter().enumerate().filter(|(_, f)| **f) {
            let range = index * FIELDS..(index + 1) * FIELDS;
            nodes[range.clone()].copy_from_slice(&self.nodes[range]);
        }
        Self {
            grid: self.grid,
            nodes,
            filled: self.filled.clone(),
        }
    }
}

/// The contact arc at a sinkage: its entry and exit angles \[rad\] and
/// their sines, and the sidewall bulldozing over it, its cohesive part
/// and its weight's part per unit gravity \[N, N s^2/m\].
#[derive(Debug, Clone, Copy)]
struct ContactArc {
    theta_f: f64,
    theta_r: f64,
    sin_f: f64,
    sin_r: f64,
    bulldozing: f64,
    bulldozing_per_gravity: f64,
}

impl ContactArc {
    /// `self` moved a fraction `t` of the way to `next`.
    fn towards(self, next: ContactArc, t: f64) -> ContactArc {
        let lerp = |a: f64, b: f64| a + t * (b - a);
        ContactArc {
            theta_f: lerp(self.theta_f, next.theta_f),
            theta_r: lerp(self.theta_r, next.theta_r),
            sin_f: lerp(self.sin_f, next.sin_f),
            sin_r: lerp(self.sin_r, next.sin_r),
            bulldozing: lerp(self.bulldozing, next.bulldozing),
            bulldozing_per_gravity: lerp(self.bulldozing_per_gravity, next.bulldozing_per_gravity),
        }
    }
}

impl std::fmt::Debug for ContactTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ContactTable")
            .field("soil", &self.soil)
            .field("wheel", &self.wheel)
            .field("memory_bytes", &self.memory_bytes())
            .finish()
    }
}

impl Clone for ContactTable {
    fn clone(&self) -> Self {
        Self {
            soil: self.soil,
            wheel: self.wheel,
            layers: self.layers.clone(),
            arcs: self.arcs.clone(),
        }
    }
}

/// Where a state falls on the grid: its cell and the fractions across it.
struct Place {
    cell: [usize; 3],
    fraction: [f32; 3],
}

impl ContactTable {
    /// The interpolation's bound against the quadrature at sinkages of 10%
    /// to 60% of the radius, as a fraction of the load scale (the normal
    /// stress's F_z): the worst measured is 6.9e-3 (heavy clay).
    pub const TOLERANCE: f64 = 1e-2;
    /// The bound at 3% to 10% of the radius, where the cells are coarser
    /// against the resultants' growth: the worst measured is 2.2e-2 (the
    /// paper's Table 1 soil).
    pub const SHALLOW_TOLERANCE: f64 = 3e-2;
    /// The bound in a rut 1% to 50% of the radius deep, at sinkages of
    /// 0.3% to 60% of the radius below its floor, against
    /// [`WongReeceSoil::resultants_in_rut`]: the worst measured is 4.2e-2
    /// (snow, 0.3% to 3% below the floor). In shallower ruts the rut axis
    /// is coarse against such sinkages: 0.11 of the load on every preset
    /// but snow, 0.51 on snow (`tests/contact_table.rs`).
    pub const RUT_TOLERANCE: f64 = 5e-2;

    /// The law of `soil` for `wheel`; no node is computed yet.
    pub fn new(soil: WongReeceSoil, wheel: Wheel) -> Self {
        let arcs = (0..=VIRGIN.cells[0])
            .map(|k| {
                let z = Self::sinkage_at(&wheel, k);
                let at = |gravity| {
                    let side = SideSlip {
                        tan_angle: 0.0,
                        gravity,
                    };
                    soil.resultants_with_side_slip(&wheel, z, 0.0, side)
                };
                let (weightless, weighing) = (at(0.0), at(1.0));
                let sines = ArcSines::of(&weightless.angles);
                ContactArc {
                    theta_f: weightless.angles.theta_f,
                    theta_r: weightless.angles.theta_r,
                    sin_f: sines.sin_f,
                    sin_r: sines.sin_r,
                    bulldozing: weightless.bulldozing,
                    bulldozing_per_gravity: weighing.bulldozing - weightless.bulldozing,
                }
            })
            .collect();
        let mut layers: Box<[Layer]> = (0..=RUT_CELLS + 1).map(|_| Layer::default()).collect();
        layers[0].reserve(VIRGIN);
        Self {
            soil,
            wheel,
            layers,
            arcs,
        }
    }

    /// Whether this is the table of `soil` for `wheel`.
    pub fn is_for(&self, soil: &WongReeceSoil, wheel: &Wheel) -> bool {
        self.soil == *soil && self.wheel == *wheel
    }

    /// The soil.
    pub fn soil(&self) -> &WongReeceSoil {
        &self.soil
    }

    /// The wheel.
    pub fn wheel(&self) -> &Wheel {
        &self.wheel
    }

    /// The bytes the nodes filled so far take \[B\], with the table's
    /// bookkeeping.
    pub fn memory_bytes(&self) -> usize {
        self.layers.iter().map(Layer::memory_bytes).sum::<usize>()
            + self.arcs.len() * std::mem::size_of::<ContactArc>()
    }

    /// The contact law in `state`, as [`crate::Model::contact`] gives it
    /// for this soil, from the table; in a rut deeper than half the radius,
    /// past the table's rut axis, from the model's quadrature.
    pub fn contact(&mut self, state: &ContactState) -> ContactAnswer {
        let (soil, wheel) = (self.soil, self.wheel);
        if state.rut_depth > RUT_SPAN * wheel.radius() {
            return crate::Model::WongReece(soil).contact(&wheel, state);
        }
        wong_reece_answer(&soil, &wheel, state, |sinkage, slip, side| {
            self.resultants_and_sines(sinkage, slip, side, state.rut_depth)
        })
    }

    /// The resultants at `sinkage` \[m\] (held to [0, r]), `slip` \[-\]
    /// (held to [-1, 1]) and `side` slip, as
    /// [`WongReeceSoil::resultants_with_side_slip`] gives them, from the
    /// table.
    pub fn resultants(&mut self, sinkage: f64, slip: f64, side: SideSlip) -> WongReeceResultants {
        self.resultants_and_sines(sinkage, slip, side, 0.0).0
    }

    /// The resultants at `sinkage` \[m\] below the floor of a rut
    /// `rut_depth` \[m\] deep (held to [0, r / 2]), as
    /// [`WongReeceSoil::resultants_in_rut`] gives them, from the table.
    pub fn resultants_in_rut(
        &mut self,
        sinkage: f64,
        slip: f64,
        side: SideSlip,
        rut_depth: f64,
    ) -> WongReeceResultants {
        self.resultants_and_sines(sinkage, slip, side, rut_depth).0
    }

    fn resultants_and_sines(
        &mut self,
        sinkage: f64,
        slip: f64,
        side: SideSlip,
        rut_depth: f64,
    ) -> (WongReeceResultants, ArcSines) {
        let tan = side.tan_held();
        let in_rut = rut_depth > 0.0;
        // Both grids share the sinkage axis the arcs are tabulated along.
        let grid = if in_rut { IN_RUT } else { VIRGIN };
        let place = self.place(grid, sinkage, slip, tan.abs());
        let (k, t) = (place.cell[0], f64::from(place.fraction[0]));
        let arc = self.arcs[k].towards(self.arcs[k + 1], t);
        let slip = slip.clamp(-1.0, 1.0);
        let angles = ContactAngles {
            theta_f: arc.theta_f,
            theta_m: self
                .soil
                .params()
                .theta_m
                .theta_m(slip, arc.theta_f, arc.theta_r),
            theta_r: arc.theta_r,
        };
        let sines = ArcSines {
            sin_f: arc.sin_f,
            sin_r: arc.sin_r,
        };
        if angles.theta_f <= 0.0 {
            let resultants = WongReeceResultants {
                angles,
                ..WongReeceResultants::default()
            };
            return (resultants, sines);
        }
        let [
            f_sigma_x,
            f_sigma_z,
            f_tau_x,
            f_tau_z,
            t_tau,
            shear_strength,
            f_tau_y,
            _,
        ] = if in_rut {
            self.interpolate_in_rut(&place, rut_depth)
        } else {
            self.interpolate(0, &place)
        }
        .to_array()
        .map(f64::from);
        let bulldozing = arc.bulldozing + side.gravity.max(0.0) * arc.bulldozing_per_gravity;
        let against = if side.tan_angle == 0.0 {
            0.0
        } else {
            -side.tan_angle.signum()
        };
        let resultants = WongReeceResultants {
            f_sigma_x,
            f_sigma_z,
            f_tau_x,
            f_tau_z,
            t_tau,
            shear_strength,
            // Odd in the slip angle, as every other resultant is even.
            f_tau_y: f_tau_y * tan.signum(),
            f_bulldozing_y: against * bulldozing,
            bulldozing,
            angles,
        };
        (resultants, sines)
    }

    /// The sinkage of node `k` along the first axis \[m\].
    fn sinkage_at(wheel: &Wheel, k: usize) -> f64 {
        let a = k as f64 / VIRGIN.cells[0] as f64;
        wheel.radius() * a * a
    }

    /// The rut depth of rut node `j` \[m\]: RUT_SPAN r (j / RUT_CELLS)^2,
    /// the first a rut of vanishing depth, whose reloading line already
    /// caps the stress near the floor.
    fn rut_depth_at(wheel: &Wheel, j: usize) -> f64 {
        let a = j as f64 / RUT_CELLS as f64;
        (RUT_SPAN * wheel.radius() * a * a).max(f64::MIN_POSITIVE)
    }

    /// The sinkage, slip and |tan(beta)| of node `k` of `grid`.
    fn state_at(&self, grid: Grid, k: [usize; 3]) -> (f64, f64, f64) {
        let s = 2.0 * k[1] as f64 / grid.cells[1] as f64 - 1.0;
        let b = k[2] as f64 / grid.cells[2] as f64;
        let beta = beta_max() * b * b;
        (
            Self::sinkage_at(&self.wheel, k[0]),
            s * s.abs(),
            beta.tan().min(SideSlip::TAN_MAX),
        )
    }

    fn place(&self, grid: Grid, sinkage: f64, slip: f64, tan_abs: f64) -> Place {
        let slip = slip.clamp(-1.0, 1.0);
        let coordinates = [
            (sinkage / self.wheel.radius()).clamp(0.0, 1.0).sqrt(),
            0.5 * (slip.signum() * slip.abs().sqrt() + 1.0),
            // In f32, which places a state to 1e-7 of a cell, where f64's
            // arc tangent cost 5% of the ray-cast fleet's step.
            f64::from((tan_abs as f32).atan() / beta_max() as f32)
                .clamp(0.0, 1.0)
                .sqrt(),
        ];
        let axes: [(usize, f32); 3] = std::array::from_fn(|axis| {
            let c = coordinates[axis] * grid.cells[axis] as f64;
            // NaN lands in the first cell, as the quadrature holds a NaN
            // slip at its clamp.
            let cell = (c.max(0.0) as usize).min(grid.cells[axis] - 1);
            (cell, (c - cell as f64).clamp(0.0, 1.0) as f32)
        });
        Place {
            cell: axes.map(|a| a.0),
            fraction: axes.map(|a| a.1),
        }
    }

    /// Where the cell's corners are stored in `layer`, in
    /// sinkage-slip-side binary order, each computed.
    fn corners(&mut self, layer: usize, cell: [usize; 3]) -> [usize; 8] {
        let grid = if layer == 0 { VIRGIN } else { IN_RUT };
        self.layers[layer].reserve(grid);
        std::array::from_fn(|corner| {
            let k = [
                cell[0] + (corner >> 2),
                cell[1] + ((corner >> 1) & 1),
                cell[2] + (corner & 1),
            ];
            let index = grid.slot(k);
            if !self.layers[layer].filled[index] {
                let values = self.node(layer, grid, k);
                let layer = &mut self.layers[layer];
                layer.nodes[index * FIELDS..(index + 1) * FIELDS].copy_from_slice(&values);
                layer.filled[index] = true;
            }
            index
        })
    }

    /// The tabulated resultants at node `k` of `layer`, the bulldozing
    /// left out.
    fn node(&self, layer: usize, grid: Grid, k: [usize; 3]) -> [f32; FIELDS] {
        let (sinkage, slip, tan) = self.state_at(grid, k);
        let rut_depth = match layer {
            0 => 0.0,
            _ => Self::rut_depth_at(&self.wheel, layer - 1),
        };
        let side = SideSlip {
            tan_angle: tan,
            gravity: 0.0,
        };
        let r = self
            .soil
            .resultants_for_table(&self.wheel, sinkage, slip, side, rut_depth);
        [
            r.f_sigma_x,
            r.f_sigma_z,
            r.f_tau_x,
            r.f_tau_z,
            r.t_tau,
            r.shear_strength,
            r.f_tau_y,
            0.0,
        ]
        .map(|v| v as f32)
    }

    /// The tabulated resultants at `place` (on [`IN_RUT`]) in a rut
    /// `rut_depth` \[m\] (> 0) deep: linear between two rut nodes.
    fn interpolate_in_rut(&mut self, place: &Place, rut_depth: f64) -> f32x8 {
        let c = (rut_depth / (RUT_SPAN * self.wheel.radius()))
            .min(1.0)
            .sqrt()
            * RUT_CELLS as f64;
        let j = (c as usize).min(RUT_CELLS - 1);
        let t = f32x8::splat((c - j as f64).clamp(0.0, 1.0) as f32);
        let (a, b) = (
            self.interpolate(j + 1, place),
            self.interpolate(j + 2, place),
        );
        a + (b - a) * t
    }

    /// The tabulated resultants at `place` in `layer`, trilinear.
    fn interpolate(&mut self, layer: usize, place: &Place) -> f32x8 {
        let corners = self.corners(layer, place.cell);
        let [f0, f1, f2] = place.fraction.map(f32x8::splat);
        let nodes = &self.layers[layer].nodes;
        let node = |i: usize| {
            let start = i * FIELDS;
            let values: [f32; FIELDS] = nodes[start..start + FIELDS]
                .try_into()
                .expect("a node has FIELDS values");
            f32x8::from(values)
        };
        let at = |d0: usize, d1: usize| {
            let i = d0 * 4 + d1 * 2;
            let (a, b) = (node(corners[i]), node(corners[i + 1]));
            a + (b - a) * f2
        };
        let along = |d0: usize| {
            let (a, b) = (at(d0, 0), at(d0, 1));
            a + (b - a) * f1
        };
        let (a, b) = (along(0), along(1));
        a + (b - a) * f0
    }
}
