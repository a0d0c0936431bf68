//! OWNER: dynamics core (issue 2): vessel files.
