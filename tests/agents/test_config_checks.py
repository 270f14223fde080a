"""The agents' configs refuse values out of range where they are built (agents/common/config_checks.py)."""

from dataclasses import fields, is_dataclass, replace

import pytest

import suite
from agents.common.config_checks import RANGES, check_ranges
from agents.baselines.contrastive import ContrastiveConfig
from agents.dsaa.agent import WalkConfig
from agents.baselines.eigenoptions import EigenoptionsConfig, LaplacianConfig
from agents.baselines.learned_options import FeatureOptionConfig
from agents.baselines.option_methods import OptionAgentConfig
from agents.dsaa.abstract_options import OptionConfig
from agents.registry import METHODS, default_config
from agents.common.soft_q_learner import SoftQConfig
from agents.baselines.flat_soft_q import SoftQAgentConfig
from agents.baselines.successor_options import SuccessorOptionsConfig
from eval.presets import PRESETS, budget, scaled_config


def _nested(config):
    """The config and every config dataclass inside it."""
    yield config
    for field in fields(config):
        value = getattr(config, field.name)
        if is_dataclass(value):
            yield from _nested(value)


@pytest.mark.parametrize("method", METHODS)
def test_every_default_config_is_in_range_and_checked(method):
    """The paper's and this project's defaults pass the checks, on every task; and every config class that a
    method builds and that holds a setting of its own (not only groups of settings) has checks (a
    __post_init__), so none is left unchecked."""
    for task in suite.TASKS:
        config = default_config(method, task)
        if config is None:  # random has nothing to configure
            continue
        for preset in PRESETS:  # and as each preset scales its training updates and online update rates
            plan = budget(task, preset, "fair")
            scaled_config(method, task, plan.training_scale, plan.online_update_scale)
        for part in _nested(config):
            if any(not is_dataclass(getattr(part, field.name)) for field in fields(part)):
                assert "__post_init__" in vars(type(part)), type(part).__name__
            replace(part)  # rebuilt from its own values: the checks pass


@pytest.mark.parametrize("config, field, value, valid", [
    (WalkConfig, "epsilon", 1.5, "a probability in [0, 1]"),
    (WalkConfig, "p_stay", -0.1, "a probability in [0, 1]"),
    (WalkConfig, "smdp_lr", 0.0, "a step size in (0, 1]"),
    (WalkConfig, "smdp_gamma", 1.0, "a discount in [0, 1)"),
    (WalkConfig, "explore_steps", 0, "an integer >= 1"),
    (WalkConfig, "option_updates_per_step", -1.0, "a number >= 0"),
    (SoftQConfig, "alpha", 0.0, "a number > 0"),
    (SoftQConfig, "gamma", 1.2, "a discount in [0, 1)"),
    (SoftQConfig, "batch_size", 2.5, "an integer >= 1"),
    (SoftQConfig, "batch_size", True, "an integer >= 1"),  # a bool is not a count
    (SoftQConfig, "learning_starts", -1, "an integer >= 0"),
    (SoftQConfig, "hidden", (), "one or more layer widths, integers >= 1"),
    (SoftQConfig, "hidden", (64, 0), "one or more layer widths, integers >= 1"),
    (OptionConfig, "success_reward", -200.0, "a number >= 0"),
    (OptionConfig, "max_steps", 0, "an integer >= 1"),
    (SoftQAgentConfig, "updates_per_step", -1, "a number >= 0"),
    (OptionAgentConfig, "epsilon", 2.0, "a probability in [0, 1]"),
    (OptionAgentConfig, "option_gamma", 1.0, "a discount in [0, 1)"),
    (FeatureOptionConfig, "patience", 0, "an integer >= 1"),
    (LaplacianConfig, "lr", -1e-3, "a number > 0"),
    (EigenoptionsConfig, "n_eigenvectors", 0, "an integer >= 1"),
    (SuccessorOptionsConfig, "sr_lr", 1.5, "a step size in (0, 1]"),
    (ContrastiveConfig, "latent_dim", 0, "an integer >= 1"),
])
def test_a_value_out_of_range_names_the_field_the_value_and_the_range(config, field, value, valid):
    with pytest.raises(ValueError) as error:
        config(**{field: value})
    assert str(error.value) == f"{config.__name__}.{field} must be {valid}, got {value!r}"


def test_the_lazy_walk_probabilities_must_leave_room_for_each_branch():
    WalkConfig(p_stay=0.5, p_least_visited=0.5)  # at most 1: the random neighbour's branch is empty
    with pytest.raises(ValueError, match=r"WalkConfig: p_stay \(0.5\) \+ p_least_visited \(0.6\) must sum to at "
                                         r"most 1, got 1.1"):
        WalkConfig(p_stay=0.5, p_least_visited=0.6)
    with pytest.raises(ValueError, match=r"p_stay \(0.25\) \+ explore_p_least_visited \(0.8\)"):
        WalkConfig(explore_p_least_visited=0.8)


def test_the_edges_of_each_range():
    """Each kind's boundary values: in range on the closed side, out on the open side."""
    inside = {"positive": 1e-9, "non_negative": 0, "probability": 1.0, "discount": 0.0, "step_size": 1.0,
              "count": 1, "non_negative_count": 0, "layers": (1,)}
    outside = {"positive": 0, "non_negative": -1e-9, "probability": 1.0 + 1e-9, "discount": 1.0,
               "step_size": 0.0, "count": 0, "non_negative_count": -1, "layers": [64]}
    assert set(inside) == set(outside) == set(RANGES)

    class Holder:
        value = None

    holder = Holder()
    for kind in RANGES:
        holder.value = inside[kind]
        check_ranges(holder, **{kind: ("value",)})
        holder.value = outside[kind]
        with pytest.raises(ValueError, match=f"Holder.value must be {RANGES[kind][1][:8]}"):
            check_ranges(holder, **{kind: ("value",)})
    with pytest.raises(ValueError, match="unknown range 'postive'; valid ranges: positive, non_negative"):
        check_ranges(holder, postive=("value",))
