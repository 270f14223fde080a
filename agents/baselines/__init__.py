"""The methods DSAA is compared with, one module each, and the pieces the option baselines share."""
