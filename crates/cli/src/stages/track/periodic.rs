//! Reusing a stored period of a periodic flow for a longer tracking run.
//!
//! A mixer with two-wing rotors at a 1:1 speed ratio looks the same after half a turn, so its
//! quasi-steady flow has period `P = pi / omega` ([`flow::geometry::MixerGeometry::half_turn_period`])
//! and a flow file need only hold `[0, P)`. At `t + m P` the absolute flow is that at `t`, but a
//! rotor zone has turned by `omega m P` (a multiple of pi): node `xi` of the zone then stands where
//! node `R(omega m P) xi` stood at `t`, so its values are that node's. The rotor's mesh is
//! symmetric under a half turn (an even number of rays, a two-wing profile), so that node exists;
//! [`ZoneTurn`] finds it for every node once.

use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

use anyhow::{bail, Result};

use crate::store::flow::TrackingZone;

/// How a zone's nodes map onto themselves after one period.
#[derive(Clone, Debug, PartialEq)]
pub enum ZoneTurn {
    /// The zone has turned by a whole number of turns (or not at all): node k is node k.
    Identity,
    /// The zone has turned by half a turn: node k stands where node `map[k]` stood.
    Half(Vec<usize>),
}

impl ZoneTurn {
    /// The map for `zone` after one period `period` (s).
    ///
    /// # Errors
    ///
    /// When the zone's turn is not a multiple of pi, or its nodes are not symmetric under a half
    /// turn (no node within 1e-9 of the zone's size of a turned one).
    pub fn new(zone: &TrackingZone, period: f64) -> Result<Self> {
        let turn = (zone.omega * period).rem_euclid(TAU);
        let tol = 1e-9;
        if turn < tol || TAU - turn < tol {
            return Ok(Self::Identity);
        }
        if (turn - PI).abs() > tol {
            bail!(
                "zone {} turns by {turn} rad per flow period, not a multiple of pi: the stored flow \
                 cannot be repeated",
                zone.name
            );
        }
        let c = zone.centre;
        let size = zone
            .nodes
            .iter()
            .map(|p| (p[0] - c[0]).abs().max((p[1] - c[1]).abs()))
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let cell = 1e-9 * size;
        let key = |p: [f64; 2]| {
            (
                ((p[0] - c[0]) / cell).round() as i64,
                ((p[1] - c[1]) / cell).round() as i64,
            )
        };
        let mut index: HashMap<(i64, i64), usize> = HashMap::with_capacity(zone.nodes.len());
        for (k, &p) in zone.nodes.iter().enumerate() {
            index.insert(key(p), k);
        }
        let mut map = Vec::with_capacity(zone.nodes.len());
        for (k, p) in zone.nodes.iter().enumerate() {
            let turned = [2.0 * c[0] - p[0], 2.0 * c[1] - p[1]];
            let (kx, ky) = key(turned);
            let found = (-1..=1)
                .flat_map(|dx| (-1..=1).map(move |dy| (kx + dx, ky + dy)))
                .find_map(|q| index.get(&q).copied());
            match found {
                Some(j) => map.push(j),
                None => bail!(
                    "zone {}: node {k} at ({:e}, {:e}) has no partner half a turn away: the \
                     zone's mesh is not symmetric, the stored flow cannot be repeated",
                    zone.name,
                    p[0],
                    p[1]
                ),
            }
        }
        Ok(Self::Half(map))
    }

    /// The values of the zone `cycles` periods later.
    pub fn apply(&self, values: &[[f64; 7]], cycles: usize) -> Vec<[f64; 7]> {
        match self {
            Self::Half(map) if cycles % 2 == 1 => map.iter().map(|&j| values[j]).collect(),
            _ => values.to_vec(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zone(nodes: Vec<[f64; 2]>, omega: f64) -> TrackingZone {
        TrackingZone {
            name: "rotor".into(),
            centre: [1.0, -0.5],
            omega,
            kind: vec![0; nodes.len()],
            tag: vec![-1; nodes.len()],
            nodes,
        }
    }

    #[test]
    fn half_turn_maps_nodes_onto_their_partners() {
        // Eight nodes on a ring about the centre, a half turn apart in pairs (angles computed
        // independently, so the partners differ from the exact turn by rounding).
        let c = [1.0, -0.5];
        let nodes: Vec<[f64; 2]> = (0..8)
            .map(|i| {
                let a = TAU * i as f64 / 8.0 + 0.1;
                [c[0] + 0.3 * a.cos(), c[1] + 0.3 * a.sin()]
            })
            .collect();
        let period = PI / 2.0;
        let turn = ZoneTurn::new(&zone(nodes.clone(), 2.0), period).unwrap();
        let ZoneTurn::Half(map) = &turn else {
            panic!("a half turn");
        };
        assert_eq!(map, &[4, 5, 6, 7, 0, 1, 2, 3]);
        let values: Vec<[f64; 7]> = (0..8).map(|i| [i as f64; 7]).collect();
        assert_eq!(turn.apply(&values, 1)[0], [4.0; 7]);
        assert_eq!(turn.apply(&values, 2), values);
        // A whole turn per period, and no turn: the identity.
        assert_eq!(
            ZoneTurn::new(&zone(nodes.clone(), 4.0), period).unwrap(),
            ZoneTurn::Identity
        );
        assert_eq!(
            ZoneTurn::new(&zone(nodes.clone(), 0.0), period).unwrap(),
            ZoneTurn::Identity
        );
        // A quarter turn is refused, and so is an asymmetric node set.
        assert!(ZoneTurn::new(&zone(nodes.clone(), 1.0), period).is_err());
        let mut odd = nodes;
        odd.pop();
        assert!(ZoneTurn::new(&zone(odd, 2.0), period).is_err());
    }
}
