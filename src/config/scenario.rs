//! OWNER: dynamics core (issue 2): the scenario file (simulation, vessel, initial state, environment, ros, timeline).
