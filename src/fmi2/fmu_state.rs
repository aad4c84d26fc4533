//! FMU states at the FMI layer: get, set, serialize and deserialize, the serialized bytes
//! framed with the lifecycle state, a format version, the length and a CRC-32.
#![deny(unsafe_code)]

use super::{FmiError, FmuState, Function, Instance, State, Status};

impl Instance {
    pub fn get_fmu_state(&mut self) -> Result<FmuState, Status> {
        self.get_fmu_state_as(Function::fmi2GetFMUstate)
    }

    pub fn get_fmu_state_as(&mut self, f: Function) -> Result<FmuState, Status> {
        self.allowed(f)?;
        self.serialize_cache = None;
        match self.model.snapshot() {
            Ok(model) => Ok(FmuState {
                model,
                state: self.state,
            }),
            Err(e) => Err(self.refuse(f, e)),
        }
    }

    pub fn set_fmu_state(&mut self, state: &FmuState) -> Status {
        self.set_fmu_state_as(Function::fmi2SetFMUstate, state)
    }

    pub fn set_fmu_state_as(&mut self, f: Function, state: &FmuState) -> Status {
        if let Err(s) = self.allowed(f) {
            return s;
        }
        match self.model.restore(state.model.as_ref()) {
            Ok(()) => {
                self.state = state.state;
                self.last_successful_time = self.model.time();
                Status::Ok
            }
            Err(e) => self.fail(f, e),
        }
    }

    /// For fmi2SerializedFMUstateSize and fmi2SerializeFMUstate (`function`, by its name).
    pub fn serialize_fmu_state(
        &mut self,
        function: impl AsRef<str>,
        state: &FmuState,
    ) -> Result<Vec<u8>, Status> {
        let function =
            Function::named(function.as_ref()).unwrap_or(Function::fmi2SerializeFMUstate);
        self.allowed(function)?;
        let mut payload = vec![state_code(state.state)];
        match self.model.serialize(state.model.as_ref()) {
            Ok(b) => {
                payload.extend_from_slice(&b);
                Ok(frame(&payload))
            }
            Err(e) => Err(self.refuse(function, e)),
        }
    }

    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Status> {
        self.deserialize_fmu_state_as(Function::fmi2DeSerializeFMUstate, bytes)
    }

    /// The state of serialized bytes; `f` is the deserializing function, whose standard's
    /// set function (with the same state mask) may return to the lifecycle state they hold.
    pub fn deserialize_fmu_state_as(
        &mut self,
        f: Function,
        bytes: &[u8],
    ) -> Result<FmuState, Status> {
        self.allowed(f)?;
        let id = self.model.info().model_identifier;
        let payload = unframe(bytes).map_err(|e| self.refuse(f, format!("{id}: {e}")))?;
        let Some((&code, rest)) = payload.split_first() else {
            return Err(self.refuse(f, "empty serialized state"));
        };
        let Some(state) = state_of_code(code).filter(|s| *s as u32 & f.mask() != 0) else {
            return Err(self.refuse(
                f,
                format!("serialized state has the lifecycle code {code}: not a state this FMU can return to"),
            ));
        };
        match self.model.deserialize(rest) {
            Ok(model) => Ok(FmuState { model, state }),
            Err(e) => Err(self.refuse(f, e)),
        }
    }
}

/// The serialized-state frame: the magic, the format version, the payload's length and its
/// CRC-32, then the payload (the lifecycle-state code and the model's bytes).
const FRAME_MAGIC: &[u8; 4] = b"GPST";
/// Version of the serialized format (2: framed, with length and checksum).
pub const STATE_FORMAT_VERSION: u32 = 2;
const FRAME_HEADER: usize = 4 + 4 + 8 + 4;

fn frame(payload: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(FRAME_HEADER + payload.len());
    bytes.extend_from_slice(FRAME_MAGIC);
    bytes.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    bytes.extend_from_slice(payload);
    bytes
}

/// The payload of a framed state, or why the bytes are not one.
fn unframe(bytes: &[u8]) -> Result<&[u8], FmiError> {
    if bytes.len() < FRAME_HEADER || &bytes[..4] != FRAME_MAGIC {
        return Err(FmiError::NotFramed { len: bytes.len() });
    }
    let word = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().expect("4 bytes"));
    let version = word(4);
    if version != STATE_FORMAT_VERSION {
        return Err(FmiError::FormatVersion { version });
    }
    let length = u64::from_le_bytes(bytes[8..16].try_into().expect("8 bytes"));
    let payload = &bytes[FRAME_HEADER..];
    if length != payload.len() as u64 {
        return Err(FmiError::Truncated {
            announced: length,
            actual: payload.len(),
        });
    }
    let (stored, actual) = (word(16), crc32fast::hash(payload));
    if stored != actual {
        return Err(FmiError::Corrupted { actual, stored });
    }
    Ok(payload)
}

fn state_code(s: State) -> u8 {
    (s as u32).trailing_zeros() as u8
}

fn state_of_code(code: u8) -> Option<State> {
    use State::*;
    [
        Instantiated,
        InitializationMode,
        StepComplete,
        StepInProgress,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
        Fatal,
    ]
    .into_iter()
    .find(|s| state_code(*s) == code)
}
