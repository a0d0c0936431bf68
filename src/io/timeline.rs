//! OWNER: dynamics core (issue 2): the scenario timeline (timed events), shared by batch and node.
