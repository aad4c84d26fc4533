//! The FMU state of a model adapter (`pump`, `line`), in memory and serialized, in one
//! format for both: the adapter's layer (what evolves besides the model) and the model's
//! own state. Serialized (inside the frame of the FMI layer, which adds the lifecycle
//! state, the length and the checksum): the adapter's 8-byte magic, the length (u64 LE) of
//! a JSON header `{guid, layer, has_model}`, the header, then the model's bytes.
#![forbid(unsafe_code)]

use super::FmiError;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::any::Any;

/// An FMU state of an adapter: its layer `L` and, once initialisation was left, the
/// model's state `M`.
pub(crate) struct Snapshot<L, M> {
    pub layer: L,
    pub model: Option<M>,
}

impl<L: 'static, M: 'static> Snapshot<L, M> {
    /// The snapshot behind an FMU state handed to this adapter.
    pub fn of(snapshot: &dyn Any) -> Result<&Self, FmiError> {
        snapshot
            .downcast_ref::<Self>()
            .ok_or(FmiError::ForeignState)
    }
}

#[derive(Serialize, Deserialize)]
struct Header<L> {
    guid: String,
    layer: L,
    /// Whether the model's bytes follow (DeliveryLine wrote `has_line` before the two
    /// formats were one; such states still read).
    #[serde(alias = "has_line")]
    has_model: bool,
}

/// The serialized bytes of a layer and the model's state (`None` before initialisation).
pub(crate) fn encode<L: Serialize>(
    magic: &[u8; 8],
    guid: &str,
    layer: &L,
    model: Option<&[u8]>,
) -> Result<Vec<u8>, FmiError> {
    let header = serde_json::to_vec(&Header {
        guid: guid.to_string(),
        layer,
        has_model: model.is_some(),
    })
    .map_err(FmiError::Encode)?;
    let mut bytes = magic.to_vec();
    bytes.extend_from_slice(&(header.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&header);
    bytes.extend_from_slice(model.unwrap_or_default());
    Ok(bytes)
}

/// The layer and the model's bytes (`None` when the state had no model) of `bytes` written
/// by [`encode`] for the model `model_name` with this `magic` and `guid`.
pub(crate) fn decode<'a, L: DeserializeOwned>(
    magic: &[u8; 8],
    model_name: &'static str,
    guid: &str,
    bytes: &'a [u8],
) -> Result<(L, Option<&'a [u8]>), FmiError> {
    let bad = || FmiError::BadHeader { model: model_name };
    let rest = bytes.strip_prefix(magic.as_slice()).ok_or_else(bad)?;
    let (len, rest) = rest.split_first_chunk::<8>().ok_or_else(bad)?;
    let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| bad())?;
    if rest.len() < len {
        return Err(bad());
    }
    let (header, model) = rest.split_at(len);
    let header: Header<L> =
        serde_json::from_slice(header).map_err(|json| FmiError::HeaderJson {
            model: model_name,
            json,
        })?;
    if header.guid != guid {
        return Err(FmiError::OtherFmu {
            theirs: header.guid,
            ours: guid.to_string(),
        });
    }
    Ok((header.layer, header.has_model.then_some(model)))
}

/// A deserialized state holds the model's state exactly when its layer says that
/// initialisation was left (`initialized`): a state without it would fail at the next step
/// ("the model was not built"), one with it before initialisation is not one this FMU wrote.
pub(crate) fn check_presence(initialized: bool, model: Option<&[u8]>) -> Result<(), FmiError> {
    match (initialized, model.is_some()) {
        (true, false) => Err(FmiError::Invalid(
            "has_model = false, but the layer has initialized = true: the model's state is missing".into(),
        )),
        (false, true) => Err(FmiError::Invalid(
            "has_model = true, but the layer has initialized = false: a state before initialisation holds no model".into(),
        )),
        _ => Ok(()),
    }
}
