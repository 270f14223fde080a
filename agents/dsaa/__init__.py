"""DSAA: the abstraction, its graph and options, and the agents that plan with them.

    from agents.dsaa import DSAAConfig, DSAAGoalAgent, DSAARewardAgent, iterative_dsaa
"""

from agents.dsaa.agent import DSAA, DSAAConfig, DSAAGoalAgent, iterative_dsaa
from agents.dsaa.reward_agent import DSAARewardAgent

__all__ = ["DSAA", "DSAAConfig", "DSAAGoalAgent", "DSAARewardAgent", "iterative_dsaa"]
