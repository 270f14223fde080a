"""The evaluation: runs, the results store, leaderboards, the report's experiments and their archives."""

# MuJoCo fixes its GL backend when it is first imported: `suite` chooses it (suite._gl), so it comes first.
import suite  # noqa: F401
