//! What the columns and figures show of a contact beyond its force.

use graspforce::Contact;

/// True for a soft contact (`model = "soft"`), whose force carries a torsion about its
/// normal (0 when its `torsional_friction` is).
pub fn is_soft(c: &Contact) -> bool {
    c.model().name() == "soft"
}
