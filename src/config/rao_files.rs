//! OWNER: environment/RAO (issue 3): WAMIT .2/.3/.8/.9 and MSS JSON readers.
