//! OWNER: dynamics core (issue 2): headless batch runs to CSV.
