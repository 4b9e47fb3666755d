"""Drive-train loads: elastic strings, the wing's inertia and air load, losses,
the motor, and the periodic steady state of one crank turn."""
