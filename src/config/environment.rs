//! OWNER: environment (issue 3): wind, wave and current configuration.
