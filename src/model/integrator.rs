//! OWNER: dynamics core (issue 2).
