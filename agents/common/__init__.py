"""What every method shares: encoders, the soft-Q learner, replay, the SMDP option loop, datasets, plots."""
