//! The GUID of a model description: a UUID v5 of the model identifier, the crate version
//! and the whole variable table, so that a description and a binary agree exactly when
//! their GUIDs do.
#![forbid(unsafe_code)]

use super::{ModelInfo, Variable};
use std::fmt::Write as _;

/// Namespace of the GUIDs (a fixed random UUID: the GUIDs of this crate never collide with
/// v5 UUIDs of other namespaces).
const GUID_NAMESPACE: uuid::Uuid = uuid::uuid!("6f1c2a4e-93b8-4d1e-a7c5-2f0e8b9d3c11");

impl ModelInfo {
    /// UUID v5 over the identifier, the version and a canonical print of every variable.
    pub(super) fn compute_guid(
        model_identifier: &str,
        version: &str,
        variables: &[Variable],
    ) -> String {
        let mut text = format!("{model_identifier}\n{version}\n");
        for v in variables {
            let _ = writeln!(
                text,
                "{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
                v.vr,
                v.name,
                v.ty,
                v.causality,
                v.variability,
                v.initial,
                v.start,
                v.unit,
                v.display_unit
            );
        }
        format!(
            "{{{}}}",
            uuid::Uuid::new_v5(&GUID_NAMESPACE, text.as_bytes())
        )
    }
}
