//! The gear pair of a pump definition: the involute pair, or the tooth outline drawn in
//! CAD in its place, with N turned into flank contact. Apart from `gear` so that the
//! involute geometry does not depend on the DXF reader, which builds on it.
#![forbid(unsafe_code)]

use super::gear::GearPair;
use crate::config::PumpDefinition;
use crate::error::GeometryError;

impl GearPair {
    /// Build the pair from a validated pump definition: centre distance, profile, meshing
    /// rotation, interference checks.
    pub fn from_definition(pump: &PumpDefinition) -> Result<Self, GeometryError> {
        let mut pair = Self::involute(pump)?;
        // A tooth outline drawn in CAD replaces the generated one (`gears.profile_dxf`): its
        // tip, root, bore and backlash are then measured on the drawing.
        super::dxf_input::adopt_drawn_profile(&mut pair, pump)?;
        pair.driven_offset += pair.drive_flank_contact_rotation();
        Ok(pair)
    }
}
