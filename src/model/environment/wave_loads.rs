//! OWNER: environment/RAO (issue 3). First-order (23) and second-order drift loads
//! from wave components and a vessel's RAO tables.
