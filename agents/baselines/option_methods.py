"""Options from potentials, and the agent that uses them: what eigenoptions and successor options share.

Both methods reduce, after their own reward-free analysis, to K potentials over states (eigenvectors of
the graph Laplacian; successor-representation similarities to subgoals). Option k maximizes
f_k(x') - f_k(x) and terminates where no action improves it. `PotentialOptionsMethod` builds the options
and runs the agent; a subclass only says how to compute the potentials:

- tabular (`fourrooms_grid`: at most `agents.baselines.tabular.MAX_TABULAR_STATES` distinct observations in the
  data): potentials are arrays over the states seen in the data, options come from value iteration on
  the empirical model with a terminate action, and the agent is tabular Q-learning over primitives plus
  options with intra-option updates (Sutton, Precup and Singh 1999): every primitive step updates the
  primitive action taken and every option whose policy takes that action in that state;
- neural (everything else): potentials are learned functions, options are `FeatureOptions`, and the agent
  is a soft Q-learner over |A| + K choices whose option transitions are discounted by gamma^k (SMDP).

The DSAA authors' agents chose the option index after overwriting the chosen action with a primitive one,
so every option lasted a step and option values never trained (reference-facts.md). Here an option is
a choice of its own index, runs until it terminates, and `EpisodeRecord.options_run` counts it.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field, replace

import numpy as np

from agents.base import EpisodeRecord, Method, run_episodes
from agents.common.config_checks import check_ranges
from agents.baselines.learned_options import FeatureOptionConfig, FeatureOptions
from agents.common.smdp import run_option
from agents.common.soft_q_learner import SoftQConfig, SoftQLearner, goal_learner_config
from agents.baselines.tabular import StateIndex, TabularOption, fits_tabular, option_by_value_iteration, option_paths, \
    potential_reward, transition_model

REPRESENTATIONS = ("auto", "tabular", "neural")


@dataclass(frozen=True)
class OptionAgentConfig:
    lr: float = 0.1  # tabular Q-learning step size (Machado et al. 2017)
    gamma: float = 0.99  # discount per primitive step (this project; the task learners' horizon)
    epsilon: float = 0.1  # epsilon-greedy over primitives and options (Machado et al. 2017)
    option_gamma: float = 0.99  # value iteration of the option policies (this project)
    max_option_steps: int = 100  # an option's step cap: the same as DSAA's options (authors' config)
    representation: str = "auto"  # auto: tabular when the data has few distinct observations
    # the neural agent over primitives + options: DSAA's goal learner (agents.dsaa.agent), so both learn alike,
    # with this agent's discount of 0.99 (the tabular agent's) in place of the goal learner's 0.95
    learner: SoftQConfig = field(default_factory=lambda: replace(goal_learner_config(), gamma=0.99))
    feature_options: FeatureOptionConfig = field(default_factory=FeatureOptionConfig)

    def __post_init__(self):
        if self.representation not in REPRESENTATIONS:
            raise ValueError(f"unknown representation {self.representation!r}; valid: {', '.join(REPRESENTATIONS)}")
        check_ranges(self, step_size=("lr",), discount=("gamma", "option_gamma"), probability=("epsilon",),
                     count=("max_option_steps",))


class TabularOptionSet:
    """Tabular options over a `StateIndex`: act(k, obs) and stops(k, obs)."""

    def __init__(self, index: StateIndex, options: list[TabularOption]):
        self.index, self.options, self.n_options = index, options, len(options)

    def act(self, k: int, obs) -> int:
        return self.options[k].act(self.index(obs))

    def stops(self, k: int, obs) -> bool:
        return self.options[k].stops(self.index(obs))


class TabularOptionAgent:
    """Epsilon-greedy Q-learning over primitives plus options, with intra-option updates."""

    def __init__(self, option_set: TabularOptionSet, n_actions: int, config: OptionAgentConfig, seed: int):
        self.options, self.n_actions, self.config = option_set, n_actions, config
        self.index = option_set.index
        self.q = np.zeros((len(self.index), n_actions + option_set.n_options))
        self.rng = np.random.default_rng(seed)

    def _state(self, obs) -> int:
        state = self.index.add(obs)
        if state >= len(self.q):
            self.q = np.vstack([self.q, np.zeros((state + 1 - len(self.q), self.q.shape[1]))])
        return state

    def available(self, state: int) -> np.ndarray:
        """Primitives always; option k where it does not terminate (its initiation set)."""
        live = [self.n_actions + k for k, o in enumerate(self.options.options) if not o.stops(state)]
        return np.array([*range(self.n_actions), *live])

    def _value(self, state: int) -> float:
        return float(self.q[state, self.available(state)].max())

    def choose(self, state: int) -> int:
        choices = self.available(state)
        if self.rng.random() < self.config.epsilon:
            return int(choices[self.rng.integers(len(choices))])
        values = self.q[state, choices]
        best = choices[values == values.max()]
        return int(best[self.rng.integers(len(best))])  # ties broken at random, not by index

    def learn_step(self, state: int, action: int, reward: float, next_state: int, terminated: bool) -> None:
        """One primitive transition updates the action and every option that would have taken it."""
        lr, gamma = self.config.lr, self.config.gamma
        best_next = 0.0 if terminated else self._value(next_state)
        self.q[state, action] += lr * (reward + gamma * best_next - self.q[state, action])
        for k, option in enumerate(self.options.options):
            if option.stops(state) or option.act(state) != action:
                continue
            column = self.n_actions + k
            if terminated:
                continuation = 0.0
            elif option.stops(next_state):
                continuation = best_next
            else:
                continuation = self.q[next_state, column]
            self.q[state, column] += lr * (reward + gamma * continuation - self.q[state, column])

    def episode(self, env, obs, info) -> EpisodeRecord:
        total, length, options_run, option_successes, done = 0.0, 0, 0, 0, False
        state = self._state(obs)
        while not done:
            choice = self.choose(state)
            option = self.options.options[choice - self.n_actions] if choice >= self.n_actions else None
            steps = 0
            while True:
                action = choice if option is None else option.act(state)
                obs, reward, terminated, truncated, info = env.step(action)
                next_state = self._state(obs)
                self.learn_step(state, action, float(reward), next_state, terminated)
                state, steps, total, length = next_state, steps + 1, total + float(reward), length + 1
                done = terminated or truncated
                if option is None or done or option.stops(state) or steps >= self.config.max_option_steps:
                    break
            if option is not None:
                options_run += 1
                option_successes += int(option.stops(state))  # ran to its own termination
        return EpisodeRecord(bool(info["success"]), total, length, options_run, option_successes)


class NeuralOptionAgent:
    """Soft Q-learning over |A| + K choices; option transitions discounted by gamma^k."""

    def __init__(self, obs_space, option_set: FeatureOptions, n_actions: int, config: OptionAgentConfig, seed: int):
        self.options, self.n_actions, self.config = option_set, n_actions, config
        self.learner = SoftQLearner(obs_space, n_actions + option_set.n_options, config.learner, seed=seed)

    def episode(self, env, obs, info) -> EpisodeRecord:
        total, length, options_run, option_successes, done = 0.0, 0, 0, 0, False
        gamma = self.config.learner.gamma
        while not done:
            choice = self.learner.act(obs)
            if choice < self.n_actions:
                next_obs, reward, terminated, truncated, info = env.step(choice)
                self.learner.observe(obs, choice, reward, next_obs, terminated)
                obs, total, length, done = next_obs, total + float(reward), length + 1, terminated or truncated
                continue
            k = choice - self.n_actions
            run = run_option(env, obs, info, lambda o, k=k: self.options.act(k, o), self.options.stopper(k, obs),
                             self.config.max_option_steps)
            for x, a, r, x_next, term in run.transitions:  # every step also teaches its primitive action
                self.learner.observe(x, a, r, x_next, term)
            self.learner.observe(obs, choice, run.discounted_return(gamma), run.obs, run.terminated, updates=0,
                                 discount=gamma**run.steps)
            options_run += 1
            option_successes += int(not run.episode_over and run.steps < self.config.max_option_steps)
            obs, info = run.obs, run.info
            total, length, done = total + sum(run.rewards), length + run.steps, run.episode_over
        return EpisodeRecord(bool(info["success"]), total, length, options_run, option_successes)


class PotentialOptionsMethod(Method):
    """Reward-free: potentials -> options. Online: a fresh agent over primitives plus the options."""

    def __init__(self, obs_space, n_actions: int, seed: int, config: OptionAgentConfig):
        super().__init__(obs_space, n_actions, seed)
        self.config = config
        self.option_set: TabularOptionSet | FeatureOptions | None = None
        self.model: np.ndarray | None = None

    @abc.abstractmethod
    def tabular_potentials(self, dataset, index: StateIndex, states, next_states) -> np.ndarray:
        """[K, S] potentials over the dataset's states."""

    @abc.abstractmethod
    def learned_potentials(self, dataset):
        """A function from a batch of observations to their [B, K] potentials, learned from the dataset."""

    def pretrain(self, dataset) -> dict:
        tabular = self.config.representation == "tabular" or (self.config.representation == "auto"
                                                               and fits_tabular(dataset))
        if tabular:
            index = StateIndex.from_dataset(dataset)
            states, next_states = index.many(dataset.obs), index.many(dataset.next_obs)
            model = transition_model(states, dataset.actions, next_states, len(index), self.n_actions)
            potentials = self.tabular_potentials(dataset, index, states, next_states)
            options = [option_by_value_iteration(model, potential_reward(model, p), self.config.option_gamma)
                       for p in potentials]
            self.option_set = TabularOptionSet(index, options)
            self.model = model  # the empirical transition model, kept for exact diffusion times
            return {"representation": "tabular", "states": len(index), "options": len(options),
                    "option_states": [int(np.sum(~o.terminates)) for o in options]}
        potential = self.learned_potentials(dataset)
        n_options = potential(dataset.obs[:1]).shape[1]
        self.option_set = FeatureOptions(self.obs_space, self.n_actions, potential, n_options,
                                         self.config.feature_options, seed=self.seed + 1)
        losses = self.option_set.fit(dataset)
        return {"representation": "neural", "options": n_options, "option_loss": losses[-1]}

    def tabular_walk(self, dataset):
        """The empirical model and the options' paths, where the options are tables (after pretrain)."""
        if not isinstance(self.option_set, TabularOptionSet):
            return None
        return self.model, option_paths(self.model, self.option_set.options, self.config.max_option_steps)

    def solve(self, env, n_episodes: int, reset_options: dict | None, seed: int, stop=None) -> list[EpisodeRecord]:
        if self.option_set is None:
            raise RuntimeError("call pretrain(dataset) before solve")
        if isinstance(self.option_set, TabularOptionSet):
            agent = TabularOptionAgent(self.option_set, self.n_actions, self.config, seed)
        else:
            agent = NeuralOptionAgent(self.obs_space, self.option_set, self.n_actions, self.config, seed)
        return run_episodes(env, n_episodes, reset_options, seed, lambda obs, info: agent.episode(env, obs, info), stop)
