# The robot side: FRI wire format (fri/), control laws (control/), seek-agent and seek-sim.
