//! `spillage`: the proposal's spillage heuristic (Sec 7.3) as a cost term: while the bucket
//! carries the load it is kept level, its pitch (the linkage's tip pitch coordinate) inside a
//! band. The term is the worst excursion outside the band over the loaded samples, degrees (0 when
//! the bucket stays inside it).

use hexopt_core::error::BuildError;
use hexopt_core::simulate::Rollout;
use hexopt_core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig};
use serde::{Deserialize, Serialize};

/// Configuration of the spillage term.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpillageConfig {
    /// The pitches the loaded bucket may take, degrees: `[lowest, highest]`.
    pub pitch_band: [f64; 2],
}

hexopt_core::plugin! {
    name: "spillage",
    summary: "Sec 7.3: the loaded bucket kept level, its pitch inside a band; the worst excursion, deg",
    example: r#"type = "spillage"
weight = 0.1
pitch_band = [-60.0, 0.0]     # deg, the tip pitch of the loaded bucket (0: mouth edge level with the pivot)
"#,
    impl CostTermConfig for SpillageConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
            let [lo, hi] = self.pitch_band;
            BuildError::check_range("pitch_band[0]", lo, -180.0, 180.0)?;
            BuildError::check_range("pitch_band[1]", hi, lo, 180.0)?;
            let axis = ctx.linkage.tip_axes().iter().position(|a| a.name == "pitch").ok_or_else(|| {
                BuildError::new(
                    "pitch_band",
                    format!(
                        "linkage `{}` has no tip pitch coordinate (the excavator's with tip_orientation = \"pitch\")",
                        ctx.linkage_name
                    ),
                )
            })?;
            Ok(Box::new(Spillage { band: [lo.to_radians(), hi.to_radians()], axis }))
        }
    }
}

/// The spillage term at run time (SI).
pub struct Spillage {
    band: [f64; 2],
    axis: usize,
}

impl Spillage {
    /// The loaded bucket's pitch at each loaded sample of `rollout`, rad.
    fn loaded_pitches<'a>(&'a self, rollout: &'a Rollout, ctx: &'a CostContext<'_>) -> impl Iterator<Item = f64> + 'a {
        let mut coordinates = Vec::new();
        (0..rollout.len()).filter(move |&k| ctx.task.loaded_in(rollout.segment[k])).map(move |k| {
            ctx.linkage.tip_coordinates(rollout.q_at(k), &mut coordinates);
            coordinates[self.axis]
        })
    }
}

impl CostTerm for Spillage {
    fn evaluate(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64 {
        let [lo, hi] = self.band;
        self.loaded_pitches(rollout, ctx).map(|p| (lo - p).max(p - hi).max(0.0)).fold(0.0, f64::max).to_degrees()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linkages::excavator::ExcavatorConfig;
    use hexopt_core::model::{Segment, Task};
    use hexopt_core::traits::LinkageConfig;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn only_the_loaded_samples_outside_the_band_count(bucket in -30.0f64..100.0, loaded in any::<bool>()) {
            let linkage = ExcavatorConfig::default().build().unwrap();
            let q = vec![0.0, 20f64.to_radians(), (-90f64).to_radians(), bucket.to_radians()];
            let mut task = Task::positional(q.clone(), q.clone(), 0.1, 10.0);
            let segment = |loaded| Segment { name: "s".into(), goal: q.clone(), pass_tolerance: vec![0.1; 4], loaded, fixed: false, operator: None };
            task.segments = vec![segment(loaded), segment(false)];
            let rollout = Rollout { joints: 4, t: vec![0.0], q: q.clone(), segment: vec![0], ..Rollout::default() };
            let ctx = CostContext { linkage: linkage.as_ref(), task: &task };
            let mut c = Vec::new();
            linkage.tip_coordinates(&q, &mut c);
            let pitch = c[3].to_degrees();
            let term = Spillage { band: [(-20f64).to_radians(), 10f64.to_radians()], axis: 3 };
            let expected = if loaded { (-20.0 - pitch).max(pitch - 10.0).max(0.0) } else { 0.0 };
            prop_assert!((term.evaluate(&rollout, &ctx) - expected).abs() < 1e-9);
        }
    }
}
