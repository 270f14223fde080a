"""DSAA: abstraction, graph and options, used to reach goals (FourRooms) or maximize reward (arms).

Pretraining (reward-free, `DSAA.pretrain`): train M(phi, psi) on the dataset, build the abstract graph
from the dataset's abstract transitions, train the options off-policy on the same transitions.
`DSAA.from_pretrained` copies one agent's pretraining into an agent of the other kind (goal reaching
or reward maximization) without training again.

Goal reaching (`DSAAGoalAgent.solve`: a start and a goal, episode after episode, learning throughout):
- the goal's abstract state is phi(goal_obs), from the observation the env reports for the goal;
  nothing privileged (no grid, no cells) reaches the agent;
- outside it: plan the most probable path on the graph, run the option for its first edge, record
  whether it reached its target (the edge success rate), and plan again from wherever it stopped;
- inside it: a low-level soft Q-learner restricted to the goal's abstract state explores and learns
  from the sparse task reward (leaving the abstract state ends its sub-episode without reward);
- with no path to the goal's abstract state, a uniformly random primitive action.

Reward maximization (`agents.dsaa.reward_agent.DSAARewardAgent`): abstract actions over the graph chosen
by SMDP values and the authors' planner to the most rewarded one, learning online from the reward through
iterations that retrain everything (the authors' Figure 7e loop; that module says which piece is whose).

Iterative DSAA (`iterative_dsaa`): explore with the current options by a walk that prefers rarely
visited abstract states, collect the next dataset, retrain abstraction, graph and options. Each
(seed, iteration) draws its own random streams (`iteration_seeds`).
"""

from __future__ import annotations

import copy
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

import suite
from agents.dsaa.abstraction import (AbstractionConfig, AbstractionModel, balance, load_checkpoint, save_checkpoint,
                                train_abstraction)
from agents.base import EpisodeRecord, Method, run_episodes
from agents.dsaa.checkpoint import load, save
from agents.common.config_checks import check_one_of, check_ranges, check_sum_at_most_one
from agents.common.explore import TransitionDataset, collect, dataset_meta
from agents.dsaa.graph import AbstractGraph
from agents.dsaa.abstract_options import OptionConfig, Options
from agents.common.smdp import run_option
from agents.common.soft_q_learner import SoftQConfig, SoftQLearner, goal_learner_config


@dataclass(frozen=True)
class DSAAConfig:
    abstraction: AbstractionConfig = field(default_factory=AbstractionConfig)
    options: OptionConfig = field(default_factory=OptionConfig)
    walk: "WalkConfig" = field(default_factory=lambda: WalkConfig())
    # the learner inside the goal's abstract state (agents.common.soft_q_learner.goal_learner_config says why)
    goal_learner: SoftQConfig = field(default_factory=goal_learner_config)

    def __post_init__(self):
        if self.walk.self_loop == "option" and self.options.self_loop_penalty is None:
            raise ValueError("walk.self_loop 'option' drives the self-loop by the option network's own head, which "
                             "is trained only with options.self_loop_penalty set (authors' code: 5)")

    @classmethod
    def for_task(cls, task: str) -> "DSAAConfig":
        if suite.domain(task) == "maze":
            # FourRooms options: the Arm2D option settings with 6000 updates rather than 2000: measured with
            # alpha 0.1, 4000 updates left 36% of options reaching their target from random starts, 6000 81%
            # (and 97.5% with alpha 1); tests/agents/test_behaviour.py checks the rate.
            return cls(abstraction=AbstractionConfig.for_task(task), options=OptionConfig(n_updates=6000))
        # the arms: the authors' Figure 7e loop (agents.dsaa.reward_agent): online iterations of 100k steps,
        # the task reward x 400 in every option head, the self-loop by its own head, the planner to the reward;
        # phi on the raw observation, as theirs: scaled to [-1, 1], beta 25 collapses it to one abstract
        # state (docs/results.md, the arms' abstraction ablation)
        return cls(abstraction=AbstractionConfig.for_task(task, normalize_inputs=False),
                   options=OptionConfig(task_reward_scale=400.0, self_loop_penalty=5.0),
                   walk=WalkConfig(iteration_steps=100_000, plan_to_reward=True, self_loop="option"))


OMIT = {"omit_at_default": True}
SELF_LOOPS = ("random", "option")
REWARD_CREDITS = ("all", "first")
GRAPH_EDGES = ("pruned", "observed")


@dataclass(frozen=True)
class WalkConfig:
    """Reward maximization and iterative exploration over the abstract graph."""

    p_stay: float = 0.25  # lazy walk: authors' code
    p_least_visited: float = 0.25  # lazy walk: authors' code (the rest goes to a random neighbour)
    epsilon: float = 0.2  # probability of a lazy-walk step instead of the greedy SMDP choice (this project)
    smdp_lr: float = 0.1  # tabular SMDP Q-learning step size (this project)
    smdp_gamma: float = 0.99  # per primitive step; gamma^k per abstract action (this project)
    explore_steps: int = 100  # the self-loop: until leaving, at most this many steps (authors' cap)
    option_updates_per_step: float = 0.1  # online option training while acting (authors: every 10 steps)
    explore_p_least_visited: float = 0.5  # iterative DSAA's walk prefers rarely visited states more
    # added after results were stored, so left out of a default config's hash (eval.runner.config_json);
    # the arms' values (DSAAConfig.for_task) are the authors' code, agents.dsaa.reward_agent says what each does
    iteration_steps: int = field(default=0, metadata=OMIT)  # online steps between retrainings, 0: never (authors: 100k)
    replay_steps: int = field(default=100_000, metadata=OMIT)  # the latest transitions retrained on (authors: 100k)
    plan_to_reward: bool = field(default=False, metadata=OMIT)  # authors' `rewarding_options` planner
    self_loop: str = field(default="random", metadata=OMIT)  # "random" actions or the "option" network's own head
    # each retraining goes on training phi and psi (and their Adam state) from where the last left them, as
    # the authors' loop trains one pair throughout (their code); False: a new pair each time, the paper's
    # Algorithm 1 ("Initialize models phi, psi") called once per iteration
    keep_abstraction: bool = field(default=False, metadata=OMIT)
    # False (this project's option, not the authors'): the abstraction first trained (pretraining, or the
    # first retraining, on the uniform random iteration) is kept as it is; later retrainings redo the graph
    # and the options on it. What it tests: the options' data piles up at the joint limits, and an
    # abstraction retrained on it may use few of its N states (the report's figure7e_hard section)
    retrain_abstraction: bool = field(default=True, metadata=OMIT)
    # what the planner to the reward (plan_to_reward) counts for an abstract action: "all" the task reward it
    # collected (the authors' `rewarding_options`, also after the episode's first reward, while the ball
    # already sits below the line), "first" only the reward of the abstract action that earned an episode's first
    reward_credit: str = field(default="all", metadata=OMIT)
    # which abstract transitions are edges of the graph: "pruned" (this project, agents.dsaa.graph: seen at
    # least 3 times and 1% of the state's exits in the data, none added while acting) or "observed" (the
    # authors' experiments/dsaa.py: every transition in the data, and each one made while acting added at once)
    graph_edges: str = field(default="pruned", metadata=OMIT)

    def __post_init__(self):
        check_ranges(self, probability=("p_stay", "p_least_visited", "epsilon", "explore_p_least_visited"),
                     step_size=("smdp_lr",), discount=("smdp_gamma",), count=("explore_steps", "replay_steps"),
                     non_negative=("option_updates_per_step",), non_negative_count=("iteration_steps",))
        check_one_of(self, "self_loop", SELF_LOOPS)
        check_one_of(self, "reward_credit", REWARD_CREDITS)
        check_one_of(self, "graph_edges", GRAPH_EDGES)
        # the lazy walk draws one number: stay, else the least visited neighbour, else a random one
        check_sum_at_most_one(self, "p_stay", "p_least_visited")
        check_sum_at_most_one(self, "p_stay", "explore_p_least_visited")


class DSAA(Method):
    """What every DSAA agent shares: pretraining, abstract states, and running abstract actions."""

    name = "dsaa"

    def __init__(self, obs_space, n_actions: int, seed: int, config: DSAAConfig | None = None):
        super().__init__(obs_space, n_actions, seed)
        config = DSAAConfig() if config is None else config
        self.config = config
        self.abstraction: AbstractionModel | None = None
        self.graph: AbstractGraph | None = None
        self.options: Options | None = None
        self.dataset = None
        self.rng = np.random.default_rng(seed)

    def graph_of(self, states: np.ndarray, next_states: np.ndarray) -> AbstractGraph:
        """The abstract graph of these abstract transitions, its edges as `walk.graph_edges` says."""
        if self.config.walk.graph_edges == "observed":
            return AbstractGraph.from_transitions(states, next_states, self.config.abstraction.n_states,
                                                  min_count=1, min_fraction=0.0)
        return AbstractGraph.from_transitions(states, next_states, self.config.abstraction.n_states)

    # -- reward-free pretraining ----------------------------------------------------
    def pretrain(self, dataset) -> dict:
        result = train_abstraction(dataset.obs, dataset.next_obs, dataset.terminated, self.obs_space,
                                   self.config.abstraction, seed=self.seed)
        self.abstraction = result.model
        self.dataset = dataset  # kept for pictures of what the abstraction was trained on (poses per state)
        states = self.abstraction.assign(dataset.obs)
        next_states = self.abstraction.assign(dataset.next_obs)
        n = self.config.abstraction.n_states
        self.graph = self.graph_of(states, next_states)
        self.options = Options(self.obs_space, n, self.n_actions, self.config.options, seed=self.seed + 1)
        self.options.add(dataset.obs, dataset.actions, dataset.next_obs, states, next_states,
                         np.zeros(len(dataset), np.float32), dataset.terminated)
        option_losses = self.options.train()
        self._pretrained(states)
        return {"abstraction_seconds": result.seconds, "abstraction_history": result.history,
                "option_loss": option_losses[-1], "edges": self.graph.edges(), "states": states,
                "balance": balance(states, n), "states_used": int(len(np.unique(states)))}

    def _pretrained(self, states: np.ndarray) -> None:
        """What a kind of agent adds once pretraining is done; `states` are the data's abstract states."""

    @classmethod
    def from_pretrained(cls, agent: DSAA) -> DSAA:
        """A new agent of this class on a copy of `agent`'s pretraining, with nothing trained again.

        One reward-free pretraining can so serve both settings, goal reaching and reward maximization.
        The copy is of the abstraction, graph and options as they are now: taken before `agent` solves
        anything, it is the agent that `cls(...).pretrain(agent.dataset)` builds; taken after, it keeps
        the outcomes that solving recorded on the graph and what it drew from the options' random streams.
        What only one kind keeps (the reward agent's SMDP values and visit counts) starts afresh from the
        data, as its own pretraining starts it; the source agent's are not copied.
        """
        if agent.abstraction is None or agent.dataset is None:
            why = "was never pretrained" if agent.abstraction is None else (
                "has no dataset (a checkpoint keeps none: load it into an agent of the class you need)")
            raise ValueError(f"from_pretrained needs an agent that pretrain(dataset) trained; this "
                             f"{type(agent).__name__} {why}")
        new = cls(agent.obs_space, agent.n_actions, agent.seed, agent.config)
        new.abstraction, new.graph, new.options = copy.deepcopy((agent.abstraction, agent.graph, agent.options))
        new.options.config = agent.config.options  # not the reward agent's rewarded copy: _pretrained sets that
        new.dataset = agent.dataset  # read only, so shared
        new._pretrained(new.abstraction.assign(agent.dataset.obs))
        return new

    def assign(self, obs) -> int:
        return int(self.abstraction.assign(obs))

    def _require_pretrained(self):
        if self.abstraction is None:
            raise RuntimeError("call pretrain(dataset) before using the agent")

    def run_abstract_action(self, env, obs, info, state: int, target: int):
        """The option (state -> target), or for target == state the self-loop: random actions inside state."""
        if target == state and self.config.walk.self_loop == "option":  # its own head: stay, collect reward
            policy = lambda o: self.options.act(o, state, state)  # noqa: E731
            max_steps = self.config.walk.explore_steps
        elif target == state:
            policy = lambda o: int(self.rng.integers(self.n_actions))  # noqa: E731
            max_steps = self.config.walk.explore_steps
        else:
            policy = lambda o: self.options.act(o, state, target)  # noqa: E731
            max_steps = self.config.options.max_steps
        return run_option(env, obs, info, policy, stop=lambda o: self.assign(o) != state, max_steps=max_steps)

    def _record(self, state: int, target: int, run, now: int) -> None:
        """Files the outcome of option (state -> target), which stopped in `now`, on its edge.

        An option cut short by the episode's end is no verdict and is not filed.
        """
        if now == target:
            self.graph.record(state, target, "reached")
        elif not run.episode_over:
            self.graph.record(state, target, "other" if now != state else "timeout")

    # -- checkpoints ---------------------------------------------------------------
    def save(self, directory) -> None:
        """abstraction.pt/.json, options.pt/.json (network and config) and graph.json in `directory`."""
        self._require_pretrained()
        save_checkpoint(self.abstraction, directory)
        save(directory, "options", self.options.net.state_dict(),
             {"config": asdict(self.options.config), "n_states": self.options.n_states, "n_actions": self.n_actions})
        (Path(directory) / "graph.json").write_text(json.dumps(self.graph.to_json()))

    def load(self, directory) -> None:
        """Restores what `save` wrote; a missing, corrupt or mismatched file raises ValueError."""
        abstraction = load_checkpoint(directory)
        state, meta = load(directory, "options")
        graph_path = Path(directory) / "graph.json"
        try:
            graph = AbstractGraph.from_json(json.loads(graph_path.read_text()))
            options = Options(self.obs_space, int(meta["n_states"]), self.n_actions, self.config.options, self.seed + 1)
            options.net.load_state_dict(state)
            options.target.load_state_dict(state)
        except (OSError, KeyError, TypeError, ValueError, RuntimeError) as error:
            raise ValueError(f"DSAA checkpoint in {directory} does not match this agent: {error}") from error
        self.abstraction, self.graph, self.options = abstraction, graph, options

    def lazy_walk(self, state: int, visits: np.ndarray, p_least_visited: float) -> int:
        """The authors' lazy walk: stay, go to the least visited neighbour, or to a random one."""
        neighbours = self.graph.neighbours(state)
        u = self.rng.random()
        if not neighbours or u < self.config.walk.p_stay:
            return state
        if u < self.config.walk.p_stay + p_least_visited:
            return min(neighbours, key=lambda t: (visits[t], t))
        return neighbours[int(self.rng.integers(len(neighbours)))]


class DSAAGoalAgent(DSAA):
    """Goal reaching by planning on the abstract graph (see the module docstring)."""

    def solve(self, env, n_episodes: int, reset_options: dict, seed: int, stop=None) -> list[EpisodeRecord]:
        """Runs `n_episodes` episodes of one task (the same reset options), learning throughout.

        All episodes run: diffusion time is the index of the first success, return curves need the rest.
        """
        self._require_pretrained()
        learner = SoftQLearner(self.obs_space, self.n_actions, self.config.goal_learner, seed=seed)
        return run_episodes(env, n_episodes, reset_options, seed,
                            lambda obs, info: self._episode(env, obs, info, learner), stop)

    def _episode(self, env, obs, info, learner: SoftQLearner) -> EpisodeRecord:
        goal_state = self.assign(info["goal_obs"])
        total, length, options_run, option_successes = 0.0, 0, 0, 0
        done = False
        state = self.assign(obs)  # phi of the current observation, carried along (one forward per step)
        while not done:
            if state == goal_state:
                action = learner.act(obs)
                next_obs, reward, terminated, truncated, info = env.step(action)
                next_state = self.assign(next_obs)
                learner.observe(obs, action, reward, next_obs, terminated or next_state != goal_state)
                obs, state, done = next_obs, next_state, terminated or truncated
                total, length = total + reward, length + 1
                continue
            path = self.graph.plan(state, goal_state)
            if path is None:  # no known way: a random step
                obs, reward, terminated, truncated, info = env.step(int(self.rng.integers(self.n_actions)))
                state = self.assign(obs)
                total, length, done = total + reward, length + 1, terminated or truncated
                continue
            target = path[1]
            run = self.run_abstract_action(env, obs, info, state, target)
            now = self.assign(run.obs)
            self._record(state, target, run, now)
            options_run += 1
            option_successes += int(now == target)
            obs, info, state = run.obs, run.info, now
            total, length, done = total + sum(run.rewards), length + run.steps, run.episode_over
        return EpisodeRecord(bool(info["success"]), total, length, options_run, option_successes)


def explore_with_options(agent: DSAA, task: str, n_steps: int, seed: int, obs_type: str = "proprio"):
    """A dataset from a walk over the agent's graph that prefers rarely visited abstract states."""
    maze = suite.domain(task) == "maze"
    env = suite.make(task, obs_type=obs_type, max_episode_steps=n_steps if maze else 5000, terminate_on_success=False)
    base = env.unwrapped
    cell_of = base.cell_of if maze else (lambda _obs: (-1, -1))  # the cells are for analysis only
    visits = np.zeros(agent.config.abstraction.n_states, dtype=np.int64)
    rows = []
    obs, info = env.reset(seed=seed, options={"goal": None, "start": (2, 2)} if maze else None)
    while len(rows) < n_steps:
        state = agent.assign(obs)
        target = agent.lazy_walk(state, visits, agent.config.walk.explore_p_least_visited)
        run = agent.run_abstract_action(env, obs, info, state, target)
        rows.extend((x, a, x_next, term, cell_of(x), cell_of(x_next)) for x, a, _r, x_next, term in run.transitions)
        visits[agent.assign(run.obs)] += 1
        obs, info = run.obs, run.info
        if run.episode_over:
            obs, info = env.reset(options={"goal": None, "start": (2, 2)} if maze else None)
    rows = rows[:n_steps]
    obs_a, actions, next_a, terminated, cells, next_cells = (np.asarray(col) for col in zip(*rows))
    return TransitionDataset(obs=obs_a, actions=actions.astype(np.int64), next_obs=next_a,
                             terminated=terminated.astype(bool), cells=cells.astype(np.int64),
                             next_cells=next_cells.astype(np.int64),
                             meta=dataset_meta(task, "dsaa_options", n_steps, seed, obs_type, env.observation_space))


#: how `iterative_dsaa` seeds its iterations (see `iteration_seeds`); the first is the default
SEEDINGS = ("independent", "offset")


def check_seeding(seeding: str) -> None:
    """Raises a ValueError naming `seeding` and the valid ones unless it is one of `SEEDINGS`."""
    if seeding not in SEEDINGS:
        raise ValueError(f"unknown seeding {seeding!r}; valid: {', '.join(SEEDINGS)}")


def iteration_seeds(seed: int, iteration: int, seeding: str = SEEDINGS[0]) -> tuple[int, int]:
    """The seeds of one iteration of an iterative DSAA run: its agent's (the agent's options take the
    agent's + 1, as in any DSAA run) and its exploration walk's.

    independent: iteration 0's agent takes `seed`, as a one-iteration run's does; every later agent and
    every walk draw from `np.random.SeedSequence((seed, iteration))`, so no two (seed, iteration) pairs
    share a stream.
    offset: `seed + iteration` and `seed + iteration + 1`, the scheme of every run made before
    2026-12-17, kept so that eval/check_iterations.py can retrain those runs. Iteration k of seed s used
    the streams of iteration k-1 of seed s+1; once both abstractions had collapsed, the two runs collected
    the same data and stayed in step (docs/history.md).
    """
    check_seeding(seeding)
    if seeding == "offset":
        return seed + iteration, seed + iteration + 1
    agent_seed, walk_seed = (int(x) for x in np.random.SeedSequence((seed, iteration)).generate_state(2))
    return (seed if iteration == 0 else agent_seed), walk_seed


def iterative_dsaa(task: str, n_iterations: int, steps_per_iteration: int, config: DSAAConfig, seed: int,
                   obs_type: str = "proprio", seeding: str = SEEDINGS[0]):
    """Iterative DSAA: uniform data first, then each iteration's options explore for the next dataset.

    Returns the last agent (a goal agent on FourRooms, a reward agent on the arms) and, per iteration,
    the dataset's coverage, the abstraction's shape and the seeding (`iteration_seeds`) it ran with.
    """
    check_seeding(seeding)  # before any data is collected
    env = suite.make(task, obs_type=obs_type)
    data = collect(task, "uniform", n_steps=steps_per_iteration, seed=seed, obs_type=obs_type)
    history = []
    for iteration in range(n_iterations):
        agent_seed, walk_seed = iteration_seeds(seed, iteration, seeding)
        from agents.dsaa.reward_agent import DSAARewardAgent  # it builds on this module

        agent_class = DSAAGoalAgent if suite.is_goal_task(task) else DSAARewardAgent
        agent = agent_class(env.observation_space, int(env.action_space.n), agent_seed, config)
        result = agent.pretrain(data)
        history.append({"iteration": iteration, "policy": data.meta["policy"], **coverage(task, data),
                        "balance": balance(result["states"], config.abstraction.n_states),
                        "edges": len(result["edges"]), "seeding": seeding})
        if iteration < n_iterations - 1:
            data = explore_with_options(agent, task, steps_per_iteration, seed=walk_seed, obs_type=obs_type)
    return agent, history


def coverage(task: str, data) -> dict:
    """How much of the task a dataset saw: distinct cells (FourRooms), or distinct poses at 10-degree
    resolution and the farthest the ball was pushed (arms; proprio observations)."""
    if suite.domain(task) == "maze":
        return {"distinct_cells": int(len(np.unique(data.next_cells, axis=0)))}
    angles, ball = data.next_obs[:, :-2], data.next_obs[:, -2:]
    return {"distinct_poses": int(len(np.unique(np.round(angles / 10), axis=0))),
            "ball_pushed": float(np.max(np.linalg.norm(ball - data.obs[0, -2:], axis=1)))}
