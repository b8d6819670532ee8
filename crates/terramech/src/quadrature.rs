//! The fixed quadrature rule of the Wong-Reece integrals.

/// Gauss-Legendre nodes on [0, 1], 16 points, from Newton's iteration on
/// P_16 in 40-digit arithmetic.
pub(crate) const NODES: [f64; 16] = [
    0.005299532504175033,
    0.02771248846338371,
    0.06718439880608412,
    0.12229779582249849,
    0.19106187779867811,
    0.2709916111713863,
    0.35919822461037054,
    0.4524937450811813,
    0.5475062549188188,
    0.6408017753896295,
    0.7290083888286137,
    0.8089381222013219,
    0.8777022041775016,
    0.9328156011939158,
    0.9722875115366163,
    0.994700467495825,
];

/// The weights of [`NODES`]; they sum to 1.
pub(crate) const WEIGHTS: [f64; 16] = [
    0.013576229705877048,
    0.031126761969323947,
    0.04757925584124639,
    0.06231448562776694,
    0.07479799440828837,
    0.08457825969750127,
    0.09130170752246179,
    0.09472530522753425,
    0.09472530522753425,
    0.09130170752246179,
    0.08457825969750127,
    0.07479799440828837,
    0.06231448562776694,
    0.04757925584124639,
    0.031126761969323947,
    0.013576229705877048,
];

/// Gauss-Legendre nodes on [0, 1], 14 points, from Newton's iteration on
/// P_14 in 50-digit arithmetic.
pub(crate) const NODES_14: [f64; 14] = [
    0.006858095651593831,
    0.03578255816821324,
    0.0863993424651175,
    0.15635354759415726,
    0.24237568182092295,
    0.3404438155360551,
    0.44597252564632817,
    0.5540274743536718,
    0.6595561844639449,
    0.757624318179077,
    0.8436464524058427,
    0.9136006575348825,
    0.9642174418317867,
    0.9931419043484062,
];
/// The weights of [`NODES_14`].
pub(crate) const WEIGHTS_14: [f64; 14] = [
    0.01755973016587593,
    0.040079043579880104,
    0.06075928534395159,
    0.07860158357909677,
    0.09276919873896891,
    0.1025992318606478,
    0.1076319267315789,
    0.1076319267315789,
    0.1025992318606478,
    0.09276919873896891,
    0.07860158357909677,
    0.06075928534395159,
    0.040079043579880104,
    0.01755973016587593,
];

/// Gauss-Legendre nodes on [0, 1], 8 points, from Newton's iteration on
/// P_8 in 50-digit arithmetic.
pub(crate) const NODES_8: [f64; 8] = [
    0.019855071751231884,
    0.10166676129318664,
    0.2372337950418355,
    0.4082826787521751,
    0.591717321247825,
    0.7627662049581645,
    0.8983332387068134,
    0.9801449282487681,
];

/// The weights of [`NODES_8`].
pub(crate) const WEIGHTS_8: [f64; 8] = [
    0.05061426814518813,
    0.11119051722668724,
    0.15685332293894363,
    0.181341891689181,
    0.181341891689181,
    0.15685332293894363,
    0.11119051722668724,
    0.05061426814518813,
];

/// The rules of a Wong-Reece integration: for a smooth piece of the arc,
/// and for the two halves about theta_m mirrored onto each other.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rule {
    pub piece: (&'static [f64], &'static [f64]),
    pub mirrored: (&'static [f64], &'static [f64]),
    /// For the pieces of an arc in a rut cut where the reloading line
    /// meets the virgin curve: the normal stress rises linearly from the
    /// rut's floor, without the zeta^n of virgin soil at the entry.
    pub in_rut: (&'static [f64], &'static [f64]),
}

impl Rule {
    /// The rules every evaluation of the law uses (within 1e-4 of the
    /// adaptive reference).
    pub const FULL: Rule = Rule {
        piece: (&NODES, &WEIGHTS),
        mirrored: (&NODES_14, &WEIGHTS_14),
        in_rut: (&NODES_8, &WEIGHTS_8),
    };
    /// Half the nodes, for a [`crate::ContactTable`]'s nodes: the table's
    /// interpolation, at 1e-2 of the load, is what bounds its error.
    pub const TABLE: Rule = Rule {
        piece: (&NODES_8, &WEIGHTS_8),
        mirrored: (&NODES_8, &WEIGHTS_8),
        in_rut: (&NODES_8, &WEIGHTS_8),
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_integrate_polynomials_of_degree_2n_minus_1_exactly() {
        for (nodes, weights) in [
            (&NODES[..], &WEIGHTS[..]),
            (&NODES_14[..], &WEIGHTS_14[..]),
            (&NODES_8[..], &WEIGHTS_8[..]),
        ] {
            for k in 0..2 * nodes.len() as i32 {
                let q: f64 = nodes.iter().zip(weights).map(|(x, w)| w * x.powi(k)).sum();
                let exact = 1.0 / f64::from(k + 1);
                assert!(
                    (q - exact).abs() < 1e-15,
                    "{} points, degree {k}: {q} vs {exact}",
                    nodes.len()
                );
            }
        }
    }
}
