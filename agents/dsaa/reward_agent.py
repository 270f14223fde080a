"""DSAA's reward maximization (the arms): abstract actions over the graph, learning online from the reward.

An abstract action is an option to a neighbour on the graph or the self-loop (stay inside the abstract
state). With the arms' config (`DSAAConfig.for_task`) the agent runs the loop of the authors'
experiments/dsaa.py, which made the paper's Figure 7e, with this project's pieces:

- **Online iterations** (`WalkConfig.iteration_steps`, authors: 100k steps, 20 episodes). Without
  reward-free pretraining (the arms' protocols, `eval.presets`) the first iteration takes uniform random
  actions, as theirs does. After every iteration the abstraction, the graph and the options are retrained
  on the latest `replay_steps` online transitions, with the task reward they earned (`retrain`): the
  options go on from their network; the abstraction starts anew each time, or (`keep_abstraction`, the
  authors' code) goes on from where the last retraining left it, or (`retrain_abstraction=False`, this
  project's option) stays the first one trained.
- **Choosing** (`choose`). While the episode has earned nothing and some (abstract state, abstract
  action) pair has collected reward in this iteration, go for the pair that collected most: plan to its
  state on the graph, then run its action (`plan_to_reward`: the authors' `rewarding_options`, which
  their comment calls a heuristic replacement for an abstract policy; `reward_credit` says which reward
  counts). Otherwise SMDP Q-learning's greedy choice, with the authors' lazy random walk (stay 25%,
  least-visited neighbour 25%, random neighbour 50%) with probability epsilon and wherever the values
  still tie; the authors' loop has the walk alone there. The SMDP target discounts by gamma^k for a
  k-step abstract action.
- **The graph** of each retraining keeps an edge seen at least 3 times and 1% of its state's exits
  (`graph_edges="pruned"`, this project) or every transition seen, adding each crossing made while acting
  (`"observed"`, the authors' code; their deletion of edges whose options keep failing is not implemented:
  the planner prices an edge by its recorded success instead).
- **The options** keep training online (`option_updates_per_step`, authors: one update every 10
  steps) on the transitions they collect, every head seeing the task reward x `task_reward_scale`
  (authors: 2 x 200 per rewarded step, so that it outweighs the 200 of reaching a target); the self-loop
  is the option network's own head (`self_loop="option"`, authors' code) or random actions ("random").

Where the paper's text and the authors' code differ, the code's choice is the arms' default (the text
gives the options a reward of 1 per rewarded step and no planner to the reward); each is a config switch.
"""

from __future__ import annotations

import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from agents.base import EpisodeRecord, run_episodes
from agents.common.explore import TransitionDataset
from agents.common.replay import ReplayBuffer
from agents.dsaa.abstract_options import Options
from agents.dsaa.abstraction import TrainResult, balance, train_abstraction
from agents.dsaa.agent import DSAA, DSAAConfig, iteration_seeds


class DSAARewardAgent(DSAA):
    """Reward maximization by abstract actions over the graph (see the module docstring)."""

    def __init__(self, obs_space, n_actions: int, seed: int, config: DSAAConfig | None = None):
        super().__init__(obs_space, n_actions, seed, config)
        n = self.config.abstraction.n_states
        self.q = np.zeros((n, n))  # Q[s, t]: abstract action "go to t" (t == s: stay inside s)
        self.visits = np.zeros(n, dtype=np.int64)
        self.rewarding = np.zeros((n, n))  # task reward collected by each (s, t) in this iteration
        walk = self.config.walk
        self.replay = ReplayBuffer(walk.replay_steps) if walk.iteration_steps else None
        self.online_steps = 0  # environment steps of every solve call so far
        self.retrained_at = 0  # online_steps at the last retraining
        self.history: list[dict] = []  # one entry per retraining
        self._update_credit = 0.0  # fractional option updates carried from one abstract action to the next
        self._abstraction_training = None  # the last retraining's model and optimizer (walk.keep_abstraction)

    def _pretrained(self, states: np.ndarray) -> None:
        self.visits += np.bincount(states, minlength=len(self.visits))
        self._reward_options()

    def save(self, directory) -> None:
        """DSAA's checkpoint, and smdp.json: the SMDP values and the visit counts, which pretraining starts
        from the data's abstract states and the lazy walk reads (the options' replay buffer is not saved)."""
        super().save(directory)
        (Path(directory) / "smdp.json").write_text(json.dumps({"q": self.q.tolist(), "visits": self.visits.tolist()}))

    def load(self, directory) -> None:
        """Restores what `save` wrote; a missing, corrupt or mismatched file raises ValueError."""
        path = Path(directory) / "smdp.json"
        try:
            values = json.loads(path.read_text())
            q, visits = np.array(values["q"], dtype=np.float64), np.array(values["visits"], dtype=np.int64)
        except (OSError, KeyError, TypeError, ValueError) as error:
            raise ValueError(f"DSAA checkpoint in {directory} has no reward agent's {path.name}: {error}") from error
        if q.shape != self.q.shape or visits.shape != self.visits.shape:
            raise ValueError(f"DSAA checkpoint in {directory} does not match this agent: SMDP values of shape "
                             f"{q.shape} and visits of {visits.shape}, expected {self.q.shape} and {self.visits.shape}")
        super().load(directory)
        self.q, self.visits = q, visits
        self._reward_options()

    def _reward_options(self) -> None:
        """From now on the options learn from the task reward too (the rewarded setting)."""
        self.options.config = replace(self.options.config, rewarded=True)

    # -- choosing abstract actions ---------------------------------------------------
    def choices(self, state: int) -> list[int]:
        return [state, *self.graph.neighbours(state)]

    def choose(self, state: int, earned: float = 0.0) -> int:
        """The next abstract action from `state`, `earned` being the episode's task reward so far."""
        walk = self.config.walk
        if earned <= 0 and self.plans_to_reward():
            toward = self.toward_reward(state)
            if toward is not None:
                return toward
        choices = self.choices(state)
        values = self.q[state, choices]
        if self.rng.random() < walk.epsilon or np.all(values == values[0]):
            return self.lazy_walk(state, self.visits, walk.p_least_visited)
        return choices[int(np.argmax(values))]

    def plans_to_reward(self) -> bool:
        """Whether the planner heads for the reward while an episode has earned nothing: it is on, and some pair
        collected reward in this iteration."""
        return self.config.walk.plan_to_reward and self.rewarding.max() > 0

    def rewarded_pair(self) -> tuple[int, int]:
        """(source, action): the abstract action that collected the most reward in this iteration (the first
        such pair), which the planner heads for."""
        source, action = np.unravel_index(int(np.argmax(self.rewarding)), self.rewarding.shape)
        return int(source), int(action)

    def toward_reward(self, state: int) -> int | None:
        """The authors' planner: the rewarded pair's action (`rewarded_pair`) where `state` is its source, else
        the first step of a path to its source (None: no path)."""
        source, action = self.rewarded_pair()
        if state == source:
            return action
        path = self.graph.plan(state, source)
        return None if path is None else path[1]

    def credit(self, state: int, target: int, reward: float, earned: float) -> None:
        """Files the task reward an abstract action collected, `earned` being the episode's before it, for the
        planner (`toward_reward`): all of it (the authors' code) or, with `walk.reward_credit="first"`, only
        where it brought the episode's first reward."""
        if self.config.walk.reward_credit == "all" or earned <= 0:
            self.rewarding[state, target] += reward

    def smdp_update(self, state: int, target: int, run, next_state: int) -> None:
        walk = self.config.walk
        future = 0.0 if run.terminated else float(np.max(self.q[next_state, self.choices(next_state)]))
        target_value = run.discounted_return(walk.smdp_gamma) + walk.smdp_gamma ** run.steps * future
        self.q[state, target] += walk.smdp_lr * (target_value - self.q[state, target])

    # -- acting ----------------------------------------------------------------------
    def solve(self, env, n_episodes: int, reset_options: dict | None, seed: int, stop=None) -> list[EpisodeRecord]:
        """Runs `n_episodes` episodes (fewer where `stop(records)` holds), learning online; the SMDP values,
        the options and the iterations persist across calls: reward maximization is one task."""
        if self.abstraction is None and not self.config.walk.iteration_steps:
            raise RuntimeError("call pretrain(dataset) before solve, or give the agent online iterations "
                               "(walk.iteration_steps > 0) to start from uniform random actions")
        return run_episodes(env, n_episodes, reset_options, seed, lambda obs, info: self._episode(env, obs, info),
                            stop)

    def _episode(self, env, obs, info) -> EpisodeRecord:
        walk = self.config.walk
        if walk.iteration_steps and self.online_steps - self.retrained_at >= walk.iteration_steps:
            # due since the last episode ended, done as this one starts: a run's last episode (its cap or its
            # stopping rule) is never followed by a retraining that nothing uses
            self.retrain()
        record = self._random_episode(env, obs) if self.abstraction is None else self._abstract_episode(env, obs, info)
        self.online_steps += record.length
        return record

    def _random_episode(self, env, obs) -> EpisodeRecord:
        """The first iteration without pretraining: uniform random actions (the authors' first iteration)."""
        total, length, done, rows = 0.0, 0, False, []
        while not done:
            action = int(self.rng.integers(self.n_actions))
            next_obs, reward, terminated, truncated, info = env.step(action)
            rows.append((obs, action, float(reward), next_obs, terminated))
            obs, total, length, done = next_obs, total + float(reward), length + 1, terminated or truncated
        obs_a, actions, rewards, next_a, terminated_a = (np.asarray(x) for x in zip(*rows))
        self._remember(obs_a, actions, rewards, next_a, terminated_a)
        return EpisodeRecord(bool(info["success"]), total, length)

    def _abstract_episode(self, env, obs, info) -> EpisodeRecord:
        total, length, options_run, option_successes, done = 0.0, 0, 0, 0, False
        state = self.assign(obs)
        while not done:
            target = self.choose(state, total)
            run = self.run_abstract_action(env, obs, info, state, target)
            next_state = self.assign(run.obs)
            self.smdp_update(state, target, run, next_state)
            self.credit(state, target, sum(run.rewards), earned=total)
            self._learn(run)
            self.visits[next_state] += 1
            if self.config.walk.graph_edges == "observed" and next_state != state:
                self.graph.add(state, next_state)  # the authors' online edges: a crossing made is an edge
            if target != state:
                options_run += 1
                option_successes += int(next_state == target)
                self._record(state, target, run, next_state)
            obs, info, state = run.obs, run.info, next_state
            total, length, done = total + sum(run.rewards), length + run.steps, run.episode_over
        return EpisodeRecord(bool(info["success"]), total, length, options_run, option_successes)

    def _learn(self, run) -> None:
        """Files the run's transitions (options' replay, and the iterations' replay) and trains the options,
        `option_updates_per_step` per step on average (the fraction carried over, so short runs count)."""
        obs, actions, rewards, next_obs, terminated = (np.asarray(x) for x in zip(*run.transitions))
        self._remember(obs, actions, rewards, next_obs, terminated)
        self.options.add(obs, actions, next_obs, self.abstraction.assign(obs), self.abstraction.assign(next_obs),
                         rewards, terminated)
        self._update_credit += run.steps * self.config.walk.option_updates_per_step
        updates = int(self._update_credit)
        self._update_credit -= updates
        for _ in range(updates):
            self.options.update()

    def _remember(self, obs, actions, rewards, next_obs, terminated) -> None:
        if self.replay is not None:
            self.replay.add_batch(obs=np.asarray(obs, np.float32), action=np.asarray(actions, np.int64),
                                  reward=np.asarray(rewards, np.float32), next_obs=np.asarray(next_obs, np.float32),
                                  terminated=np.asarray(terminated, bool))

    # -- online iterations -----------------------------------------------------------
    def _resumed_abstraction(self) -> TrainResult | None:
        """What a retraining goes on from with `walk.keep_abstraction`: the last retraining's model and Adam
        state, else a pretrained or loaded abstraction with a new Adam; None: train a new one."""
        if not self.config.walk.keep_abstraction or self.abstraction is None:
            return None
        if self._abstraction_training is None or self._abstraction_training.model is not self.abstraction:
            optimizer = torch.optim.Adam(self.abstraction.parameters(), lr=self.config.abstraction.lr)
            self._abstraction_training = TrainResult(self.abstraction, optimizer=optimizer)
        return self._abstraction_training

    def retrain(self) -> dict:
        """Retrains the abstraction, the graph and the options on the latest online transitions, the
        options keeping their networks (the authors' loop); the abstraction anew or, with
        `walk.keep_abstraction` (the authors' loop), from where the last retraining left it, or, with
        `walk.retrain_abstraction` False, not at all once there is one. The SMDP values,
        visit counts and rewarded pairs start afresh, as the authors' do: an abstract state's index may now
        name another region."""
        start = time.perf_counter()
        data = self.replay.contents()
        iteration = len(self.history) + 1
        agent_seed, _ = iteration_seeds(self.seed, iteration)
        config = self.config
        if self.abstraction is None or config.walk.retrain_abstraction:
            result = train_abstraction(data["obs"], data["next_obs"], data["terminated"], self.obs_space,
                                       config.abstraction, seed=agent_seed, resume=self._resumed_abstraction())
            self.abstraction, self._abstraction_training = result.model, result
        n = config.abstraction.n_states
        states, next_states = self.abstraction.assign(data["obs"]), self.abstraction.assign(data["next_obs"])
        self.graph = self.graph_of(states, next_states)
        if self.options is None:
            self.options = Options(self.obs_space, n, self.n_actions, replace(config.options, rewarded=True),
                                   seed=self.seed + 1)
        self.options.replace_data(data["obs"], data["action"], data["next_obs"], states, next_states, data["reward"],
                                  data["terminated"])
        self.options.train()
        self.q[:] = 0.0
        self.visits = np.bincount(states, minlength=n).astype(np.int64)
        self.rewarding[:] = 0.0
        self.dataset = TransitionDataset(obs=data["obs"], actions=data["action"], next_obs=data["next_obs"],
                                         terminated=data["terminated"], cells=np.full((len(states), 2), -1),
                                         next_cells=np.full((len(states), 2), -1), meta={"policy": "dsaa_online"})
        self.retrained_at = self.online_steps
        entry = {"iteration": iteration, "online_steps": self.online_steps, "transitions": int(len(states)),
                 "rewarded_transitions": int(np.sum(data["reward"] > 0)), "states_used": int(len(np.unique(states))),
                 "balance": balance(states, n), "edges": len(self.graph.edges()),
                 "seconds": time.perf_counter() - start}
        self.history.append(entry)
        return entry
