"""Python tools around FlexTrip.fmu (fmpy): an instance wrapper, the time-current characteristic and a
small circuit master for short-circuit co-simulation."""
