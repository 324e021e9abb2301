//! The pumps' total-horsepower control in the learned model: the two pump pressure tables and
//! the teacher's power control, which cut both pumps' flow to the engine's power.

use std::path::Path;

use hexopt_core::error::BuildError;

use super::lookup::TableLookup;
use super::{Features, Lookup, Provenance, PumpControl, TableKind, read_table};

/// The pumps' total-horsepower control over tables trained at the pumps' demanded flow.
pub(super) struct PumpCut {
    /// Pump 1's and pump 2's pressure tables.
    pressure: [TableLookup; 2],
    /// The teacher's power control.
    control: PumpControl,
}

impl PumpCut {
    /// The pump tables in `folder`, read as `lookup` says, which must have been trained with the
    /// others (`trained_from`).
    pub(super) fn read(
        folder: &Path,
        lookup: Lookup,
        control: PumpControl,
        trained_from: &Provenance,
    ) -> Result<PumpCut, BuildError> {
        let read = |kind: TableKind| -> Result<TableLookup, BuildError> {
            let table = read_table(folder, kind)?;
            if &table.trained_from != trained_from {
                return Err(BuildError::new(
                    "tables",
                    format!(
                        "{}: trained from other motions than boom.json (its `trained_from` differs): retrain the folder \
                         with `hexopt train`",
                        kind.path_in(folder).display()
                    ),
                ));
            }
            TableLookup::new(table, &kind.path_in(folder), lookup, 0)
        };
        Ok(PumpCut { pressure: [read(TableKind::Pump1)?, read(TableKind::Pump2)?], control })
    }

    /// What the engine's pumps can give the oil, W.
    pub(super) fn hydraulic_power(&self) -> f64 {
        self.control.hydraulic_power
    }

    /// The share of its demanded flow each pump delivers at `features`.
    pub(super) fn flow_shares(&self, features: &Features) -> [f64; 2] {
        let mut x = [0.0; 4];
        let pressure: [f64; 2] = std::array::from_fn(|k| {
            TableKind::PUMPS[k].inputs_of(features, &mut x);
            self.pressure[k].value(&x)
        });
        self.control.flow_shares(&features.spool, pressure)
    }
}
