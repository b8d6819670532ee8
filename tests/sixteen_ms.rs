//! The 16 ms case: a slipping, fast-spinning wheel accelerates as the exact
//! solution of the paper's MLCP (eqs. 14-16) and as a 1 ms run says, and a
//! rolling wheel does not slip.

use nalgebra::{DMatrix, DVector};
use rapier_terramech::SteppingStrategy;
use terramech::Decomposition;
use testbed::rig::*;

/// One row of the planar wheel's MLCP: u = J v, force lambda in
/// [lower, upper]; hard (u = u_r inside the bounds) when `damping` is 0,
/// else lambda = -damping (u - u_r) inside them.
struct MlcpRow {
    jacobian: [f64; 3],
    lower: f64,
    upper: f64,
    damping: f64,
    u_r: f64,
}

/// Exact solution of the box MLCP of eq. (16) by enumerating every
/// combination of lower / upper / free rows: returns v^(k+1).
fn solve_mlcp(mass: [f64; 3], v: [f64; 3], f_a: [f64; 3], h: f64, rows: &[MlcpRow]) -> [f64; 3] {
    let n = rows.len();
    let a = DMatrix::from_fn(n, 3, |i, j| rows[i].jacobian[j]);
    let m_inv = DMatrix::from_diagonal(&DVector::from_iterator(3, mass.iter().map(|m| 1.0 / m)));
    let w = &a * &m_inv * a.transpose();
    let v_free = DVector::from_iterator(3, (0..3).map(|k| v[k] + h * f_a[k] / mass[k]));
    let u_free = &a * &v_free;
    // Compliance of a regularized row in impulse form: u - u_r = -p / (h d).
    let compliance: Vec<f64> = rows
        .iter()
        .map(|r| {
            if r.damping > 0.0 {
                1.0 / (h * r.damping)
            } else {
                0.0
            }
        })
        .collect();
    let mut best = None;
    for code in 0..3usize.pow(n as u32) {
        let status: Vec<usize> = (0..n).map(|i| (code / 3usize.pow(i as u32)) % 3).collect();
        let mut p = DVector::zeros(n);
        for i in 0..n {
            match status[i] {
                0 => p[i] = h * rows[i].lower,
                1 => p[i] = h * rows[i].upper,
                _ => {}
            }
        }
        let free: Vec<usize> = (0..n).filter(|&i| status[i] == 2).collect();
        if !free.is_empty() {
            let k = free.len();
            let mut lhs = DMatrix::zeros(k, k);
            let mut rhs = DVector::zeros(k);
            for (a_i, &i) in free.iter().enumerate() {
                rhs[a_i] = rows[i].u_r - u_free[i];
                for j in 0..n {
                    if status[j] != 2 {
                        rhs[a_i] -= w[(i, j)] * p[j];
                    }
                }
                for (b_i, &j) in free.iter().enumerate() {
                    lhs[(a_i, b_i)] = w[(i, j)] + if i == j { compliance[i] } else { 0.0 };
                }
            }
            let Some(x) = lhs.lu().solve(&rhs) else {
                continue;
            };
            for (a_i, &i) in free.iter().enumerate() {
                p[i] = x[a_i];
            }
        }
        let u = &u_free + &w * &p;
        let eps = 1e-9;
        let ok = (0..n).all(|i| {
            let residual = u[i] - rows[i].u_r + compliance[i] * p[i];
            match status[i] {
                0 => residual >= -eps,
                1 => residual <= eps,
                _ => p[i] >= h * rows[i].lower - eps && p[i] <= h * rows[i].upper + eps,
            }
        });
        if ok {
            best = Some(p);
            break;
        }
    }
    let p = best.expect("the box MLCP has a solution");
    let v_next = v_free + m_inv * a.transpose() * p;
    [v_next[0], v_next[1], v_next[2]]
}

/// Brixius by hand (Table 1, paper's wheel, no deflection): (Q, M).
fn brixius(load: f64, slip: f64) -> (f64, f64) {
    let (r, b) = (f64::from(RADIUS), f64::from(WIDTH));
    let d = 2.0 * r;
    let bn = 400e3 * b * d / load / (1.0 + 3.0 * b / d);
    let q = r * load * (0.88 * (1.0 - (-0.1 * bn).exp()) * (1.0 - (-7.5 * slip).exp()) + 0.04);
    (q, load * (1.0 / bn + 0.5 * slip / bn.sqrt() + 0.04))
}

const K_Z: f64 = 116.18e3;
const D_Z: f64 = 10e3;

/// The slipping wheel: at the soil spring's equilibrium, v = 0, spinning at
/// `omega` with 150 N m applied.
fn slipping_rig(dt: f32, omega: f32, stepping: SteppingStrategy) -> Rig {
    let z0 = (LOAD / K_Z) as f32;
    let mut rig = Rig::new(
        cone_index(Decomposition::ForceEquivalent),
        |w| w,
        dt,
        RADIUS - z0,
    )
    .strategy(stepping);
    // One step at rest builds the broad-phase pairs; then the wheel is put
    // back at equilibrium, spinning, with the motor on.
    rig.step();
    rig.world.physics.bodies[rig.body]
        .set_translation(rapier3d::math::Vector::new(0.0, 0.0, RADIUS - z0), true);
    rig.set_velocity(0.0, omega);
    rig.torque = 150.0;
    rig
}

/// The exact MLCP step of the slipping wheel from rest at equilibrium.
fn mlcp_step(h: f64, omega: f64) -> [f64; 3] {
    let r = f64::from(RADIUS);
    let z0 = LOAD / K_Z;
    let (q, m) = brixius(LOAD, 1.0);
    let d = K_Z * h + D_Z;
    let rows = [
        // Normal: the implicit soil spring F = k_z z^(k+1) - d_z u_n, >= 0.
        MlcpRow {
            jacobian: [0.0, 1.0, 0.0],
            lower: 0.0,
            upper: 1e12,
            damping: d,
            u_r: K_Z * z0 / d,
        },
        // Traction at the contact point: u_t = v_x - r omega, |F_t| <= Q / r.
        MlcpRow {
            jacobian: [1.0, 0.0, -r],
            lower: -q / r,
            upper: q / r,
            damping: 0.0,
            u_r: 0.0,
        },
        // Compaction at the centre: |F_c| <= M.
        MlcpRow {
            jacobian: [1.0, 0.0, 0.0],
            lower: -m,
            upper: m,
            damping: 0.0,
            u_r: 0.0,
        },
    ];
    let mass = [f64::from(MASS), f64::from(MASS), f64::from(INERTIA)];
    let f_a = [0.0, -f64::from(MASS * G), 150.0];
    solve_mlcp(mass, [0.0, 0.0, omega], f_a, h, &rows)
}

#[test]
fn slipping_wheel_at_16ms_with_split_steps_accelerates_as_the_exact_mlcp_and_the_1ms_run() {
    assert_accelerates_as_the_mlcp(SteppingStrategy::SplitSteps { steps: 4 });
}

#[test]
fn slipping_wheel_at_16ms_with_one_substep_accelerates_as_the_exact_mlcp_and_the_1ms_run() {
    assert_accelerates_as_the_mlcp(SteppingStrategy::SingleSubstep);
}

fn assert_accelerates_as_the_mlcp(stepping: SteppingStrategy) {
    let h = 1.0 / 60.0;
    let omega = 100.0;
    let exact = mlcp_step(f64::from(h), f64::from(omega));
    let exact_a = exact[0] / f64::from(h);
    let exact_alpha = (exact[2] - f64::from(omega)) / f64::from(h);
    let mut fine = slipping_rig(0.001, omega, SteppingStrategy::default());
    for _ in 0..16 {
        fine.step();
    }
    let fine_a = f64::from(fine.vx()) / 0.016;
    let fine_alpha = (f64::from(fine.omega()) - f64::from(omega)) / 0.016;
    let mut rig = slipping_rig(h, omega, stepping);
    rig.step();
    let a = f64::from(rig.vx()) / f64::from(h);
    let alpha = (f64::from(rig.omega()) - f64::from(omega)) / f64::from(h);
    println!(
        "{stepping:?}: a {a:.4} alpha {alpha:.3}; MLCP a {exact_a:.4} alpha {exact_alpha:.3}; 1 ms a {fine_a:.4} alpha {fine_alpha:.3}"
    );
    assert!(
        (a - exact_a).abs() < 0.01 * exact_a.abs(),
        "{stepping:?}: a {a} vs MLCP {exact_a}"
    );
    assert!(
        (alpha - exact_alpha).abs() < 0.01 * exact_alpha.abs(),
        "{stepping:?}: alpha {alpha} vs MLCP {exact_alpha}"
    );
    assert!(
        (a - fine_a).abs() < 0.01 * fine_a.abs(),
        "{stepping:?}: a {a} vs 1 ms {fine_a}"
    );
    assert!(
        (alpha - fine_alpha).abs() < 0.01 * fine_alpha.abs(),
        "{stepping:?}: alpha {alpha} vs 1 ms {fine_alpha}"
    );
}

#[test]
fn slipping_wheel_over_one_second_matches_the_1ms_run() {
    let omega = 100.0;
    let mut fine = slipping_rig(0.001, omega, SteppingStrategy::default());
    for _ in 0..1000 {
        fine.step();
    }
    let mut coarse = slipping_rig(1.0 / 60.0, omega, SteppingStrategy::default());
    for _ in 0..60 {
        coarse.step();
    }
    for (name, a, b) in [
        ("v_x", coarse.vx(), fine.vx()),
        ("omega", coarse.omega(), fine.omega()),
    ] {
        assert!(
            (a - b).abs() < 0.01 * b.abs(),
            "{name}: 16 ms {a} vs 1 ms {b}"
        );
    }
}

#[test]
fn rolling_wheel_does_not_slip_at_16ms() {
    let v = 2.0;
    let mut rig = slipping_rig(1.0 / 60.0, v / RADIUS, SteppingStrategy::default());
    rig.world.physics.bodies[rig.body].set_linvel(rapier3d::math::Vector::new(v, 0.0, 0.0), true);
    rig.torque = 10.0;
    for _ in 0..120 {
        rig.step();
        let slip = 1.0 - rig.vx() / (RADIUS * rig.omega());
        assert!(slip.abs() < 1e-3, "slip {slip}");
    }
}
