//! Tooth profiles and relief grooves read from CAD drawings (DXF), thesis III.2.1: the
//! Surface Tool takes the tooth profile and the wear-plate grooves "extracted directly from
//! the pump's CAD model or from experimental measurements".
//!
//! The file is read with ixmilia's `dxf` crate. Entities used: LINE, ARC, CIRCLE,
//! LWPOLYLINE and POLYLINE (straight or bulged segments), SPLINE (a NURBS curve, evaluated
//! by de Boor's algorithm on homogeneous coordinates: Piegl & Tiller, *The NURBS Book*,
//! 2nd ed., eq. 4.2 and algorithm A2.1) and POINT. Every curve becomes a polyline whose
//! chord sag is below [`SAG`]; curves are chained end to end where their ends meet within
//! [`GAP`]. ARC, CIRCLE, LWPOLYLINE and POLYLINE are given in their object coordinate
//! system: an extrusion direction of -z mirrors x (AutoCAD's arbitrary-axis rule), any
//! direction out of the drawing plane is refused.
//!
//! Units: the pump file's unit key when given, else the drawing's `$INSUNITS`; a unitless
//! drawing without the key is refused. A layer key selects the entities when the drawing
//! holds more than one layer.
//!
//! * A profile (`adopt_drawn_profile`) is one tooth (an open contour whose ends are one
//!   pitch apart about the gear centre; replicated z times) or the whole outline (closed,
//!   z identical teeth). The gear centre is a POINT or the centre of the CIRCLEs of the
//!   layer, else the origin. The outline is turned so that tooth 0 points along +x and cut
//!   on the space-centre rays, as the generated profile is
//!   ([`GearProfile`](super::GearProfile)).
//! * A groove (`drawn_groove`) is a closed contour (or one CIRCLE) in the plate frame.
//!
//! * [`sheet`]: the entities of one layer of a drawing, in metres;
//! * [`curves`]: arcs, bulged polylines and splines as polylines within [`SAG`];
//! * [`contour`]: the curves chained into contours, and the tests on them;
//! * [`profile`]: the gear outline of a profile drawing;
//! * [`groove`]: the groove contour of a groove drawing.

mod contour;
mod curves;
mod groove;
mod profile;
mod sheet;

pub(super) use groove::drawn_groove;
pub(super) use profile::adopt_drawn_profile;

/// Largest chord sag of the polylines that replace arcs and splines \[m\] (the generated
/// involute's is below 0.5 um).
pub const SAG: f64 = 0.1e-6;
/// Ends of two entities closer than this are joined; a wider gap is an open contour \[m\].
pub const GAP: f64 = 1e-6;
