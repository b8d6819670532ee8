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

use wide::f32x8;

use crate::contact::{ArcSines, ContactAnswer, ContactState, wong_reece_answer};
use crate::soil::WongReeceSoil;
use crate::wheel::Wheel;
use crate::wong_reece::{ContactAngles, SideSlip, WongReeceResultants};

/// Cells along sqrt(z / r), sign(i) sqrt(|i|) and sqrt(beta / beta_max).
const CELLS: [usize; 3] = [96, 96, 48];
/// Resultants per node (seven, and one lane of padding).
const FIELDS: usize = 8;
/// Nodes along each axis.
const NODES: [usize; 3] = [CELLS[0] + 1, CELLS[1] + 1, CELLS[2] + 1];
/// The nodes are stored in tiles of 4 x 4 x 4, so that a cell's corners
/// are a few cache lines apart rather than a sinkage layer (150 KiB).
const TILE: usize = 4;
const TILES: [usize; 3] = [
    NODES[0].div_ceil(TILE),
    NODES[1].div_ceil(TILE),
    NODES[2].div_ceil(TILE),
];
const TILE_NODES: usize = TILE * TILE * TILE;

/// Where node `k` is stored.
fn slot(k: [usize; 3]) -> usize {
    let (t, l) = (k.map(|c| c / TILE), k.map(|c| c % TILE));
    ((t[0] * TILES[1] + t[1]) * TILES[2] + t[2]) * TILE_NODES + (l[0] * TILE + l[1]) * TILE + l[2]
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
/// Memory: 32 B per node, computed on first use (one integration); the
/// 461 041 nodes take 16 MiB in their tiles, reserved as
/// untouched zero pages of which a wheel commits those around the states
/// it visits.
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
    /// The nodes in their tiles ([`slot`]), [`FIELDS`] values each.
    nodes: Vec<f32>,
    filled: Vec<bool>,
    /// What depends on the sinkage alone, at each sinkage node.
    arcs: Box<[ContactArc]>,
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

/// A clone copies the filled nodes only: the rest stays uncommitted.
impl Clone for ContactTable {
    fn clone(&self) -> Self {
        let mut nodes = vec![0.0; self.nodes.len()];
        for (index, _) in self.filled.iter().enumerate().filter(|(_, f)| **f) {
            let range = index * FIELDS..(index + 1) * FIELDS;
            nodes[range.clone()].copy_from_slice(&self.nodes[range]);
        }
        Self {
            soil: self.soil,
            wheel: self.wheel,
            nodes,
            filled: self.filled.clone(),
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

    /// The law of `soil` for `wheel`; no node is computed yet.
    pub fn new(soil: WongReeceSoil, wheel: Wheel) -> Self {
        let nodes = TILES.iter().product::<usize>() * TILE_NODES;
        let arcs = (0..=CELLS[0])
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
        Self {
            soil,
            wheel,
            // Zeros from the allocator's zeroed pages, committed as the
            // nodes are filled.
            nodes: vec![0.0; nodes * FIELDS],
            filled: vec![false; nodes],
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
        let filled = self.filled.iter().filter(|&&f| f).count();
        filled * FIELDS * std::mem::size_of::<f32>()
            + self.filled.len()
            + self.arcs.len() * std::mem::size_of::<ContactArc>()
    }

    /// The contact law in `state`, as [`crate::Model::contact`] gives it
    /// for this soil, from the table on virgin soil; in a rut
    /// (`state.rut_depth` > 0), whose history the table has no axis for,
    /// from the model's quadrature.
    pub fn contact(&mut self, state: &ContactState) -> ContactAnswer {
        let (soil, wheel) = (self.soil, self.wheel);
        if state.rut_depth > 0.0 {
            return crate::Model::WongReece(soil).contact(&wheel, state);
        }
        wong_reece_answer(&soil, &wheel, state, |sinkage, slip, side| {
            self.resultants_and_sines(sinkage, slip, side)
        })
    }

    /// The resultants at `sinkage` \[m\] (held to [0, r]), `slip` \[-\]
    /// (held to [-1, 1]) and `side` slip, as
    /// [`WongReeceSoil::resultants_with_side_slip`] gives them, from the
    /// table.
    pub fn resultants(&mut self, sinkage: f64, slip: f64, side: SideSlip) -> WongReeceResultants {
        self.resultants_and_sines(sinkage, slip, side).0
    }

    fn resultants_and_sines(
        &mut self,
        sinkage: f64,
        slip: f64,
        side: SideSlip,
    ) -> (WongReeceResultants, ArcSines) {
        let tan = side.tan_held();
        let place = self.place(sinkage, slip, tan.abs());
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
        ] = self.interpolate(&place).to_array().map(f64::from);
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
        let a = k as f64 / CELLS[0] as f64;
        wheel.radius() * a * a
    }

    /// The slip, |tan(beta)| and sinkage of node `k`.
    fn state_at(&self, k: [usize; 3]) -> (f64, f64, f64) {
        let s = 2.0 * k[1] as f64 / CELLS[1] as f64 - 1.0;
        let b = k[2] as f64 / CELLS[2] as f64;
        let beta = beta_max() * b * b;
        (
            Self::sinkage_at(&self.wheel, k[0]),
            s * s.abs(),
            beta.tan().min(SideSlip::TAN_MAX),
        )
    }

    fn place(&self, sinkage: f64, slip: f64, tan_abs: f64) -> Place {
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
        let mut place = Place {
            cell: [0; 3],
            fraction: [0.0; 3],
        };
        for axis in 0..3 {
            let c = coordinates[axis] * CELLS[axis] as f64;
            // NaN lands in the first cell, as the quadrature holds a NaN
            // slip at its clamp.
            let cell = (c.max(0.0) as usize).min(CELLS[axis] - 1);
            place.cell[axis] = cell;
            place.fraction[axis] = (c - cell as f64).clamp(0.0, 1.0) as f32;
        }
        place
    }

    /// Where the cell's corners are stored, in sinkage-slip-side binary
    /// order, each computed.
    fn corners(&mut self, cell: [usize; 3]) -> [usize; 8] {
        std::array::from_fn(|corner| {
            let k = [
                cell[0] + (corner >> 2),
                cell[1] + ((corner >> 1) & 1),
                cell[2] + (corner & 1),
            ];
            let index = slot(k);
            if !self.filled[index] {
                let values = self.node(k);
                self.nodes[index * FIELDS..(index + 1) * FIELDS].copy_from_slice(&values);
                self.filled[index] = true;
            }
            index
        })
    }

    /// The tabulated resultants at node `k`, the bulldozing left out.
    fn node(&self, k: [usize; 3]) -> [f32; FIELDS] {
        let (sinkage, slip, tan) = self.state_at(k);
        let side = SideSlip {
            tan_angle: tan,
            gravity: 0.0,
        };
        let r = self
            .soil
            .resultants_for_table(&self.wheel, sinkage, slip, side);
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

    fn interpolate(&mut self, place: &Place) -> f32x8 {
        let corners = self.corners(place.cell);
        let [f0, f1, f2] = place.fraction.map(f32x8::splat);
        let nodes = &self.nodes;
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
