"""The report's experiments, declared once: what runs, on which seeds, and where its runs are archived.

    python -m eval.experiments list
    python -m eval.experiments run arm2d_hard --seeds 0-9 --workers 2     # resumes; --backend ray too
    python -m eval.experiments archive arm2d_hard                         # store -> docs/archives/arm2d_hard.jsonl.gz
    python -m eval.experiments render                                     # docs/results.md and its figures

An experiment is one task under one protocol and preset with named *arms*: a method and its `--set`
overrides (an ablation is two arms of one method). Seeds are scheduling, never part of a name: `run`
takes any subset (`--seeds 8-9` on another machine), skips seeds already archived or stored, and writes
one results store per arm under `runs/experiments/NAME/ARM/`; `archive` merges those stores into the
experiment's committed archive (eval/archive.py), refusing a run whose results differ from the archived
one. An arm can instead be *shared* from another experiment (the SMDP-choice ablations compare against
the main runs): its runs are that experiment's, matched by config hash.

Abstraction experiments run `eval.abstraction_sweep` groups and archive every run's metrics; Figure 1 is
an exact computation (`eval.sr_distance`) whose numbers are archived as a table. The legacy archive
holds the arm runs made before iterative DSAA's seeding was fixed; `git checkout e335eaa` repeats them.
`authors_figure7e` is the authors' own saved data of their Figure 7e, for comparison.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# the committed archives: in the source tree (an editable install), else where a wheel puts them (pyproject)
ARCHIVES = next((path for path in (ROOT / "docs" / "archives", Path(sys.prefix) / "share" / "dsaa-bench" / "archives")
                 if path.is_dir()), ROOT / "docs" / "archives")
RUNS = Path("runs") / "experiments"
ALL_SEEDS = tuple(range(10))  # the paper's 10 seeds (Arm2D, Figure 7)


@dataclass(frozen=True)
class Arm:
    method: str
    overrides: tuple[str, ...] = ()  # eval.run --set METHOD.FIELD=VALUE
    shared_from: tuple[str, str] | None = None  # (experiment, arm) whose runs this arm is


@dataclass(frozen=True)
class Experiment:
    name: str
    claim: str  # the paper's claim this tests (the paper's words and numbers, not ours)


@dataclass(frozen=True)
class RunExperiment(Experiment):
    """`eval.run` on one task: every arm on every seed."""
    task: str
    protocol: str
    preset: str
    arms: dict[str, Arm]
    seeds: tuple[int, ...] = ALL_SEEDS
    reference: bool = True  # its runs are a task's reference runs (`eval.leaderboard --reference`)
    # the commit whose code made the archived runs, where today's defaults make other runs (`run` refuses and
    # names the checkout that repeats them); None: today's code makes them
    made_by: str | None = None
    kind = "eval.run"

    @property
    def runnable(self) -> bool:
        return self.made_by is None


@dataclass(frozen=True)
class AbstractionExperiment(Experiment):
    """`eval.abstraction_sweep` groups: each configuration on each seed of its group."""
    groups: dict[str, tuple[int, ...]]  # group -> seeds
    probes: tuple[tuple[str, ...], ...] = ()  # eval.probe_pixels argument lists, one table each
    kind = "abstraction sweep"


@dataclass(frozen=True)
class ExactExperiment(Experiment):
    """A deterministic computation: no seeds, its numbers archived as a table."""
    kind = "exact"


@dataclass(frozen=True)
class ProbeExperiment(Experiment):
    """A seeded measurement by a module's main(["--out", FOLDER, *args]), which writes one JSON table per
    file into FOLDER; each file is archived as a table named by its stem."""
    module: str
    args: tuple[str, ...] = ()
    kind = "probe"


@dataclass(frozen=True)
class LegacyArchive(Experiment):
    """Runs that the current code no longer makes (kept for the record, never rerun by `run`)."""
    commit: str  # the commit whose docs/reproduce.sh repeats them
    kind = "legacy"


@dataclass(frozen=True)
class ReferenceData(Experiment):
    """Another project's published data, converted into an archive once (never run here)."""
    source: str
    kind = "reference data"


FIVE = tuple(range(5))
GOAL_METHODS = {m: Arm(m) for m in ("random", "eigenoptions", "successor_options", "contrastive", "dsaa")}
ARM_METHODS = {m: Arm(m) for m in ("random", "soft_q", "dsaa")}
FIGURE7E_METHODS = {m: Arm(m) for m in ("random", "soft_q_authors", "dsaa")}  # the paper's comparison, and the floor
#: the arm runs before 2026-12-19 (reward-free pretraining, then 20 online episodes): this commit made them
PRETRAINED_PROTOCOL = "11bd2b3"
BETA2 = ("dsaa.abstraction.beta=2",)  # the entropy weight 2 instead of the paper's 25 (section 4 of the report)
WALK_ONLY = ("dsaa.walk.epsilon=1",)  # every online abstract action the lazy walk's, never the SMDP values'
#: soft Q as the fair protocol first ran it (0.2.1-0.2.2: gamma 0.999, whose values diverge), kept beside the
#: default where it ran
SOFT_Q_DIVERGING = {"soft_q_gamma_0.999": Arm("soft_q", ("soft_q.learner.gamma=0.999",))}
#: DSAA with the authors' one phi and psi trained on through every iteration (their experiments/dsaa.py), beside
#: the default's new pair per retraining (the paper's Algorithm 1)
DSAA_KEEPING = {"dsaa_keep_abstraction": Arm("dsaa", ("dsaa.walk.keep_abstraction=true",))}
#: DSAA with its options' discount 0.99, the one the fair protocol gives soft Q, rather than the authors' 0.95
#: (an option's return stops where the abstract state changes: with one or two abstract states, 0.95 credits a
#: reward about 100 steps back, the defect soft Q's 0.95 had)
DSAA_OPTIONS_GAMMA = {"dsaa_options_gamma_0.99": Arm("dsaa", ("dsaa.options.soft_q.gamma=0.99",))}
#: DSAA whose planner heads for the abstract action that earned an episode's first reward, rather than the one
#: that collected the most reward (the authors': mostly reward collected after the ball was already pushed)
DSAA_FIRST_CREDIT = {"dsaa_first_reward_credit": Arm("dsaa", ("dsaa.walk.reward_credit=first",))}
#: DSAA whose options see the task reward x 1 per rewarded step (the paper's text) rather than the authors' x 400.
#: What it tests: with x 400 every head's targets reach thousands below the line, and the squared TD errors of
#: one rewarded episode's online updates may undo what the options learned elsewhere (the report counts, per
#: experiment, DSAA's episodes that stalled with options reaching no target)
DSAA_REWARD_X1 = {"dsaa_task_reward_x1": Arm("dsaa", ("dsaa.options.task_reward_scale=1",))}
#: DSAA whose abstraction is the first one trained (on the uniform random iteration), never retrained; the graph
#: and the options still are. What it tests: the options' data piles up at the joint limits, and on figure7e_hard
#: a retraining on it left DSAA few abstract states (the report's figure7e_hard section measures both)
DSAA_FIRST_ABSTRACTION = {"dsaa_first_abstraction": Arm("dsaa", ("dsaa.walk.retrain_abstraction=false",))}
#: DSAA whose options learn by the authors' Huber loss (their update_models.py: smooth_l1_loss) rather than the
#: squared TD error. What it tests: with the task reward x 400 the squared loss's gradients on far targets are
#: thousands times the Huber's; the retraining probe (retraining_data) counts the moves the options then push
#: against a joint limit
DSAA_HUBER = {"dsaa_huber_options": Arm("dsaa", ("dsaa.options.loss=huber",))}
#: the variants run beside the fair protocol's methods on arm2d_easy_code, where they are compared
EASY_CODE_VARIANTS = SOFT_Q_DIVERGING | DSAA_KEEPING | DSAA_OPTIONS_GAMMA | DSAA_FIRST_CREDIT | DSAA_REWARD_X1
# that soft Q, and one change each to its learner that may keep its values bounded (eval.probe_soft_q: the
# report's "Why soft Q loses the reward it found")
SOFT_Q_VARIANTS = ("gamma_0.999:soft_q.learner.gamma=0.999;gamma_0.99:soft_q.learner.gamma=0.99;"
                   "target_500:soft_q.learner.gamma=0.999+soft_q.learner.target_every=500")
# DSAA's options as the arms run them (the task reward x 400 in every head, the authors') and with the paper's
# x 1, measured from fixed starting points through the first two iterations with options (eval.probe_options:
# the report's "DSAA's options after it found the reward"). Seeds 0 and 3: the archived runs (AVX512) whose
# episodes stalled most within those iterations
OPTION_VARIANTS = "x400;x1:dsaa.options.task_reward_scale=1"
# DSAA's planner as figure7e_hard runs it (its pair the one that collected the most reward in the iteration,
# the authors') and heading for the pair that earned an episode's first reward (the arm `dsaa_first_reward_credit`),
# written down per episode (eval.probe_planner: the report's "DSAA's planner after it found the reward"). Seeds 3
# and 9: two archived runs (AVX512) that missed the threshold
PLANNER_VARIANTS = "as_run;first:dsaa.walk.reward_credit=first"
# DSAA as figure7e_hard runs it, with its options learning by the authors' Huber loss instead of the squared one,
# and with its self-loop by random actions instead of the option network's own head (which learns to stay, and
# may do so by pushing a joint against its limit), through its first retrainings (eval.probe_retraining: the
# report's "DSAA's retrainings"). Seeds 5 and 9: archived runs (AVX512) that missed the threshold
RETRAINING_VARIANTS = "as_run;huber:dsaa.options.loss=huber;self_loop_random:dsaa.walk.self_loop=random"

EXPERIMENTS: dict[str, Experiment] = {e.name: e for e in (
    RunExperiment("table1_grid_paper", "Table 1: DSAA 1.48, contrastive 5.37, eigenoptions 8.66, random 30.30 "
                  "episodes to the goal", "fourrooms_grid", "paper", "paper", GOAL_METHODS, (0,)),
    RunExperiment("table1_grid_fair", "(no fair protocol in the paper)", "fourrooms_grid", "fair", "paper",
                  GOAL_METHODS, FIVE),
    RunExperiment("table1_fourrooms_paper", "(the MuJoCo point mass is not in the paper)", "fourrooms", "paper",
                  "paper", GOAL_METHODS, (0,)),
    RunExperiment("table1_fourrooms_fair", "(not in the paper)", "fourrooms", "fair", "paper", GOAL_METHODS, FIVE),
    ExactExperiment("figure1", "Figure 1: the SR separates the rooms; an option shrinks SR distances"),
    AbstractionExperiment("figure5", "Figure 5: four exploration datasets give four meaningful abstractions",
                          {"figure5": FIVE, "figure5_beta2": FIVE}),
    AbstractionExperiment("ablations", "Appendix: softmax and the D-VAE fail; the marginal entropy beats the "
                          "per-sample one", {"ablations": FIVE, "entropy_weight": FIVE, "arms_entropy_weight": FIVE}),
    # Figure 7e as the authors ran it: their lines, their stopping rule, their soft Q beside DSAA
    RunExperiment("figure7e_easy", "Figure 7e: DSAA converges on every seed, soft Q more slowly", "arm2d_easy_code",
                  "paper", "paper", FIGURE7E_METHODS),
    # on the hard line, where DSAA misses the target on some seeds, variants beside it that may keep a found
    # reward: the authors' one abstraction trained on through the iterations, the paper's task reward x 1 in
    # the options, the first abstraction never retrained, the options' Huber loss (each comment above says what
    # it tests). The authors' graph (walk.graph_edges="observed") is not among them: the planner probe
    # (planner_route) found a path to the rewarded pair's source every time
    RunExperiment("figure7e_hard", "Figure 7e: DSAA converges on every seed, soft Q more slowly", "arm2d_hard_code",
                  "paper", "paper", FIGURE7E_METHODS | DSAA_KEEPING | DSAA_REWARD_X1 | DSAA_FIRST_ABSTRACTION |
                  DSAA_HUBER),
    # the fair reward protocol: the same 200 online episodes for every method, every method learning from the
    # reward from its first step, no early stop (arm10_hard: not in the paper; the task's reference runs)
    *(RunExperiment(f"reward_{task}", "Figure 7e: DSAA beats soft Q on the arms", task, "fair", "paper",
                    {**ARM_METHODS, **(EASY_CODE_VARIANTS if task == "arm2d_easy_code" else {})})
      for task in ("arm2d_easy", "arm2d_hard", "arm2d_easy_code", "arm2d_hard_code", "arm10_easy")),
    RunExperiment("reward_arm10_hard", "(returns on the 10-joint arm are not in the paper)", "arm10_hard", "fair",
                  "paper", ARM_METHODS),
    # the Quickstart's main command, `python -m eval.run --task arm2d_hard`, as it runs (a test checks the specs
    # are the command's): the README shows what it printed; a check of the pipeline, never a reference. Its
    # quick preset runs arm2d_hard on the authors' line (eval.presets.QUICK_TASKS)
    RunExperiment("quickstart", "(not in the paper) the main command on its default, quick preset",
                  "arm2d_hard_code", "fair", "quick", ARM_METHODS, (0, 1), reference=False),
    AbstractionExperiment("arms_raw_inputs", "Appendix A.3: the arms' N=8 abstraction with beta 25 (the authors' "
                          "inputs: raw degrees and coordinates)", {"arms_raw_inputs": FIVE}),
    # The arm runs of the protocol before 2026-12-19: reward-free exploration iterations, then 20 online episodes
    RunExperiment("arm2d_easy", "Figure 7e: DSAA beats soft Q on Arm2D, stably over 10 seeds", "arm2d_easy",
                  "fair", "paper", ARM_METHODS, reference=False, made_by=PRETRAINED_PROTOCOL),
    RunExperiment("arm2d_hard", "Figure 7e: DSAA beats soft Q on Arm2D, stably over 10 seeds", "arm2d_hard",
                  "fair", "paper", ARM_METHODS, reference=False, made_by=PRETRAINED_PROTOCOL),
    RunExperiment("arm10_easy", "(returns on the 10-joint arm are not in the paper)", "arm10_easy", "fair", "paper",
                  {**ARM_METHODS, "dsaa_beta2": Arm("dsaa", BETA2)}, reference=False, made_by=PRETRAINED_PROTOCOL),
    # The SMDP-choice ablations run on the seeds where the main runs reached the reward: elsewhere the values
    # stay 0 and the walk alone repeats the run (tests/eval/test_experiments.py checks the seeds are those)
    RunExperiment("smdp_choice_arm2d_easy", "DSAA's SMDP values choose the abstract actions", "arm2d_easy", "fair",
                  "paper", {"dsaa": Arm("dsaa", shared_from=("arm2d_easy", "dsaa")),
                            "dsaa_walk_only": Arm("dsaa", WALK_ONLY)}, (0, 1, 2, 3, 6, 7, 8), reference=False,
                  made_by=PRETRAINED_PROTOCOL),
    RunExperiment("smdp_choice_arm2d_hard", "DSAA's SMDP values choose the abstract actions", "arm2d_hard", "fair",
                  "paper", {"dsaa": Arm("dsaa", shared_from=("arm2d_hard", "dsaa")),
                            "dsaa_walk_only": Arm("dsaa", WALK_ONLY)}, (0, 1, 3, 6, 8), reference=False,
                  made_by=PRETRAINED_PROTOCOL),
    RunExperiment("smdp_choice_arm10_easy", "DSAA's SMDP values choose the abstract actions (beta 2)", "arm10_easy",
                  "fair", "paper", {"dsaa": Arm("dsaa", BETA2, shared_from=("arm10_easy", "dsaa_beta2")),
                                    "dsaa_walk_only": Arm("dsaa", BETA2 + WALK_ONLY)},
                  (0, 1, 2, 3, 4, 6, 7, 8, 9), reference=False, made_by=PRETRAINED_PROTOCOL),
    AbstractionExperiment("scalability", "Appendix A.5: abstractions from pixels, and the 10-joint arm's",
                          {"pixels_grid": FIVE, "pixels_grid_paper": FIVE, "pixels_mujoco": FIVE,
                           "pixels_centred": FIVE, "pixels_mujoco_paper": FIVE, "pixels_arm2d_paper": (0,),
                           "arm10": (0,)},
                          probes=(("--task", "fourrooms_grid", "--seeds", "5"),
                                  ("--task", "fourrooms", "--steps", "50000", "--seeds", "5"))),
    ProbeExperiment("arms_one_action", "(not in the paper) what one action, held with the authors' 30% forced "
                    "random actions, reaches on their lines", "eval.probe_one_action"),
    ProbeExperiment("soft_q_reward_loss", "(not in the paper) why soft Q, under the fair protocol, loses the reward "
                    "it found", "eval.probe_soft_q",
                    ("--seeds", "0,1", "--episodes", "60", "--variants", SOFT_Q_VARIANTS)),
    ProbeExperiment("option_reach", "(not in the paper) why DSAA, under the fair protocol, stalls after it found "
                    "the reward", "eval.probe_options",
                    ("--seeds", "0,3", "--episodes", "60", "--starts", "40", "--variants", OPTION_VARIANTS)),
    ProbeExperiment("planner_route", "(not in the paper) why DSAA, under the paper protocol on the authors' hard "
                    "line, does not keep the reward it found", "eval.probe_planner",
                    ("--experiment", "figure7e_hard", "--seeds", "3,9", "--episodes", "80",
                     "--variants", PLANNER_VARIANTS)),
    ProbeExperiment("retraining_data", "(not in the paper) what DSAA, under the paper protocol on the authors' "
                    "hard line, retrains its abstraction on, and the abstract states each retraining leaves",
                    "eval.probe_retraining", ("--experiment", "figure7e_hard", "--seeds", "5,9", "--episodes", "41",
                                              "--variants", RETRAINING_VARIANTS)),
    ReferenceData("authors_figure7e", "Figure 7e: DSAA converges on every seed of both Arm2D tasks, soft Q more "
                  "slowly", "amnonattali/dsaa saved_data/*.pickle"),
    LegacyArchive("legacy_offset_seeding", "The arm runs made before iterative DSAA's seeding fix (2026-12-17), "
                  "and the checks of them", "e335eaa"),
)}


def reference_experiments(keys) -> list[str]:
    """The experiments that are the reference of the (task, protocol, preset) keys (not the ablations, whose
    baseline arm is another experiment's), archived or not."""
    keys = set(keys)
    return [e.name for e in EXPERIMENTS.values() if isinstance(e, RunExperiment) and e.reference and
            (e.task, e.protocol, e.preset) in keys]


def reference_runs(keys) -> list[dict]:
    """The archived reference runs of the (task, protocol, preset) keys: every arm of their reference
    experiments that have an archive, by arm name (a declared experiment not run yet has none)."""
    from eval import archive

    return [run for name in reference_experiments(keys) if archive_path(name).exists()
            for run in archive.runs_of(archive_path(name))]


def get(name: str):
    if name not in EXPERIMENTS:
        raise ValueError(f"unknown experiment {name!r}; valid experiments: {', '.join(EXPERIMENTS)}")
    return EXPERIMENTS[name]


def archive_path(name: str, root: Path | None = None) -> Path:
    return Path(ARCHIVES if root is None else root) / f"{name}.jsonl.gz"


def own_arms(experiment: RunExperiment) -> dict[str, Arm]:
    return {label: arm for label, arm in experiment.arms.items() if arm.shared_from is None}


def arm_spec(experiment: RunExperiment, arm: Arm, seeds, out, video: bool = False) -> list[dict]:
    """eval.runner's specs of one arm on these seeds (the config hash is the code's, for today's defaults)."""
    from eval import overrides as override_parsing
    from eval.presets import budget
    from eval.runner import make_specs

    plan = budget(experiment.task, experiment.preset, experiment.protocol)
    parsed = [override_parsing.parse(text, (arm.method,)) for text in arm.overrides]
    return make_specs(experiment.task, (arm.method,), list(seeds), experiment.protocol, experiment.preset, plan,
                      str(out), video, parsed)


def config_hash(experiment: RunExperiment, label: str) -> str:
    arm = experiment.arms[label]
    return arm_spec(experiment, arm, [0], "unused")[0]["config_hash"]


def parse_seeds(text: str) -> tuple[int, ...]:
    """'0-9', '3', '0,2,5-7' -> the seeds; anything else is an error naming it."""
    seeds = []
    try:
        for part in text.split(","):
            low, dash, high = part.partition("-")
            seeds += list(range(int(low), int(high) + 1)) if dash else [int(low)]
    except ValueError:
        raise ValueError(f"--seeds {text!r}: write seeds as 0-9, 3 or 0,2,5-7") from None
    if not seeds or min(seeds) < 0:
        raise ValueError(f"--seeds {text!r}: seeds are non-negative integers")
    return tuple(sorted(set(seeds)))


# ---- run ---------------------------------------------------------------------------------------------

def _archived_keys(name: str) -> set[tuple]:
    from eval import archive

    path = archive_path(name)
    if not path.exists():
        return set()
    _, records = archive.read(path)
    # a run converted from an export that named no config hash (None) counts as archived for its arm
    return {(r["arm"], r["seed"], r["config_hash"]) for r in records if r["kind"] == "run"}


def run(name: str, seeds=None, workers: int = 1, backend: str = "local", out: Path = RUNS,
        ray_address: str | None = None, arms=None) -> int:
    experiment = get(name)
    if isinstance(experiment, LegacyArchive):
        raise ValueError(f"{name} is a legacy archive: today's code makes other runs; `git checkout "
                         f"{experiment.commit}` and its docs/reproduce.sh repeat them")
    if isinstance(experiment, ReferenceData):
        raise ValueError(f"{name} is reference data from {experiment.source}, not a run of this project")
    if isinstance(experiment, RunExperiment) and not experiment.runnable:
        raise ValueError(f"{name}'s runs were made by commit {experiment.made_by}, whose defaults today's code has "
                         f"changed: `git checkout {experiment.made_by}` and `python -m eval.experiments run {name}` "
                         "there repeat them")
    if isinstance(experiment, ExactExperiment):
        return _run_exact(experiment, Path(out))
    if isinstance(experiment, ProbeExperiment):
        return _run_probe(experiment, Path(out))
    if isinstance(experiment, AbstractionExperiment):
        return _run_abstractions(experiment, seeds, workers, Path(out))
    return _run_sweep(experiment, seeds, workers, backend, Path(out), ray_address, arms)


def _run_sweep(experiment: RunExperiment, seeds, workers, backend, out: Path, ray_address, arms=None) -> int:
    from eval import sweep
    from eval.store import ResultsStore, RunKey

    seeds = experiment.seeds if seeds is None else seeds
    unknown = sorted(set(seeds) - set(experiment.seeds))
    if unknown:
        raise ValueError(f"{experiment.name} declares seeds {_span(experiment.seeds)}, not {_span(unknown)}; "
                         "declare more seeds in eval/experiments.py to run them")
    archived = _archived_keys(experiment.name)
    chosen = own_arms(experiment)
    if arms is not None:
        unknown = sorted(set(arms) - set(chosen))
        if unknown:
            raise ValueError(f"{experiment.name} has no arm {', '.join(unknown)} of its own; its arms: "
                             f"{', '.join(chosen)}")
        chosen = {label: arm for label, arm in chosen.items() if label in arms}
    for label, arm in chosen.items():
        folder = out / experiment.name / label
        specs = arm_spec(experiment, arm, seeds, folder)
        store = ResultsStore(folder)
        key = lambda s: RunKey(s["task"], s["protocol"], s["preset"], s["method"], s["seed"], s["config_hash"])  # noqa
        todo = [s for s in specs if not {(label, s["seed"], s["config_hash"]), (label, s["seed"], None)} & archived
                and not store.has(key(s))]
        print(f"{experiment.name}/{label}: {len(specs)} runs, {len(specs) - len(todo)} already archived or in "
              f"{store.path}, {len(todo)} to run", flush=True)

        def on_result(spec, record, store=store):
            store.put(key(spec), record)
            print(f"  done {spec['method']} seed {spec['seed']} ({record['wall_seconds']:.0f} s)", flush=True)

        try:
            sweep.run(todo, backend, min(workers, max(1, len(todo))), ray_address, on_result)
        finally:
            store.close()
    print(f"then: python -m eval.experiments archive {experiment.name}")
    return 0


def _run_abstractions(experiment: AbstractionExperiment, seeds, workers, out: Path) -> int:
    from eval import abstraction_sweep, probe_pixels

    folder = out / experiment.name
    for group, declared in experiment.groups.items():
        chosen = declared if seeds is None else tuple(s for s in seeds if s in declared)
        if chosen:
            abstraction_sweep.main(["--group", group, "--seed-list", ",".join(map(str, chosen)),
                                    "--workers", str(workers), "--out", str(folder / "abstractions")])
    for probe in experiment.probes:
        probe_pixels.main([*probe, "--out", str(folder / "probe_pixels")])
    print(f"then: python -m eval.experiments archive {experiment.name}")
    return 0


def _run_exact(experiment: ExactExperiment, out: Path) -> int:
    from eval import sr_distance

    folder = out / experiment.name
    folder.mkdir(parents=True, exist_ok=True)
    sr_distance.main(["--out", str(folder / "figure1_sr_distance.png")])
    print(f"then: python -m eval.experiments archive {experiment.name}")
    return 0


def _run_probe(experiment: ProbeExperiment, out: Path) -> int:
    import importlib

    importlib.import_module(experiment.module).main(["--out", str(out / experiment.name), *experiment.args])
    print(f"then: python -m eval.experiments archive {experiment.name}")
    return 0


# ---- archive -----------------------------------------------------------------------------------------

def collect(name: str, out: Path = RUNS) -> list[dict]:
    """The records of an experiment's finished runs under `out` (what `archive` adds to the archive)."""
    experiment = get(name)
    folder = Path(out) / name
    if isinstance(experiment, RunExperiment) and experiment.runnable:
        return _collect_runs(experiment, folder)
    if isinstance(experiment, AbstractionExperiment):
        return _collect_abstractions(experiment, folder)
    if isinstance(experiment, ExactExperiment):
        path = folder / "figure1_sr_distance.json"
        if not path.exists():
            raise ValueError(f"{path} is missing: run `python -m eval.experiments run {name}` first")
        return [{"kind": "table", "name": "sr_distance", "rows": json.loads(path.read_text())}]
    if isinstance(experiment, ProbeExperiment):
        return [{"kind": "table", "name": path.stem, "rows": json.loads(path.read_text())}
                for path in sorted(folder.glob("*.json"))]
    raise ValueError(f"{name} is a {experiment.kind}: nothing under {folder} is added to it")


def _collect_runs(experiment: RunExperiment, folder: Path) -> list[dict]:
    from eval import archive
    from eval.pooling import load_store
    from eval.store import FILENAME

    records = []
    for label in own_arms(experiment):
        if not (folder / label / FILENAME).exists():
            continue
        digest = config_hash(experiment, label)
        for run in load_store(folder / label):
            if run["config_hash"] != digest:
                raise ValueError(f"{folder / label} holds {run['method']} seed {run['seed']} with config hash "
                                 f"{run['config_hash']}, not {label}'s {digest}: the defaults changed since it ran")
            records.append(archive.run_record(run, label))
    return records


def _collect_abstractions(experiment: AbstractionExperiment, folder: Path) -> list[dict]:
    from eval.abstraction_sweep import GROUPS

    records = []
    for group, seeds in experiment.groups.items():
        for config in GROUPS[group]:
            for seed in seeds:
                path = folder / "abstractions" / config / f"seed{seed}" / "metrics.json"
                if path.exists():
                    records.append({"kind": "abstraction", "config": config, "seed": seed,
                                    "metrics": json.loads(path.read_text())})
    for table in sorted((folder / "probe_pixels").glob("*.csv")):
        with table.open(newline="") as handle:
            records.append({"kind": "table", "name": f"probe_pixels/{table.stem}",
                            "rows": [dict(row) for row in csv.DictReader(handle)]})
    return records


def copy_pictures(name: str, out: Path = RUNS) -> list[Path]:
    """The pictures a run writes that the report shows but cannot draw from numbers (montages of the
    abstractions, poses, Figure 1), copied into docs/img/results."""
    import shutil

    from eval.report import EXTRA_PICTURES, PICTURES

    experiment, folder, copied = get(name), Path(out) / name, []
    sources = []
    if isinstance(experiment, AbstractionExperiment):
        for group in experiment.groups:
            sources.append((folder / "abstractions" / f"{group}.png", f"{group}.png"))
            if group in EXTRA_PICTURES:
                picture = EXTRA_PICTURES[group][0]
                config, _, kind = picture.rpartition("_")  # arm10_n8_poses.png -> arm10_n8 seed 0's poses.png
                sources.append((folder / "abstractions" / config / "seed0" / kind, picture))
    if isinstance(experiment, ExactExperiment):
        sources.append((folder / "figure1_sr_distance.png", "figure1_sr_distance.png"))
    for source, target in sources:
        if source.exists():
            shutil.copyfile(source, PICTURES / target)
            copied.append(PICTURES / target)
    return copied


def archive_experiment(name: str, out: Path = RUNS, root: Path | None = None, note: str | None = None) -> Path:
    """Merges the finished runs under `out` into the experiment's archive; `note` (kept in its header, and
    shown under the experiment in the report) replaces the archive's note, e.g. which runs are missing."""
    from eval import archive

    copy_pictures(name, out)
    new = collect(name, out)
    if not new:
        raise ValueError(f"no finished runs of {name} under {Path(out) / name}: run it first")
    path = archive_path(name, root)
    header, old = archive.read(path) if path.exists() else ({"note": None}, [])
    records = archive.merged(old, new, path)
    archive.write(path, name, records, header.get("note") if note is None else (note or None),
                  header.get("recorded"))
    print(f"{path}: {len(records)} records ({len(records) - len(old)} new)")
    return path


# ---- list --------------------------------------------------------------------------------------------

def _span(seeds) -> str:
    seeds = sorted(seeds)
    if seeds == list(range(seeds[0], seeds[-1] + 1)):
        return str(seeds[0]) if len(seeds) == 1 else f"{seeds[0]}-{seeds[-1]}"
    return ",".join(map(str, seeds))


def describe(experiment) -> str:
    if isinstance(experiment, RunExperiment):
        arms = ", ".join(label + (f" (from {arm.shared_from[0]})" if arm.shared_from else "")
                         for label, arm in experiment.arms.items())
        what = (f"{experiment.task}, {experiment.protocol} protocol, {experiment.preset} preset, seeds "
                f"{_span(experiment.seeds)}: {arms}")
        if not experiment.runnable:
            what += f" (made by {experiment.made_by}; not rerun by today's code)"
    elif isinstance(experiment, AbstractionExperiment):
        what = "groups " + ", ".join(f"{g} (seeds {_span(s)})" for g, s in experiment.groups.items())
        if experiment.probes:
            what += f", {len(experiment.probes)} pixel probes"
    elif isinstance(experiment, LegacyArchive):
        what = f"not rerun; `git checkout {experiment.commit}` repeats it"
    elif isinstance(experiment, ReferenceData):
        what = f"from {experiment.source}"
    elif isinstance(experiment, ProbeExperiment):
        what = f"python -m {experiment.module}"
    else:
        what = "exact computation"
    return f"{experiment.name:24} {experiment.kind:18} {what}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m eval.experiments", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True, metavar="{list,run,archive,render}")
    commands.add_parser("list", help="every experiment of the report, with its seeds and arms")
    run_parser = commands.add_parser("run", help="run an experiment's missing runs into runs/experiments/NAME")
    run_parser.add_argument("name", help=f"one of: {', '.join(EXPERIMENTS)}")
    run_parser.add_argument("--seeds", help="a subset of the declared seeds, e.g. 0-9, 3 or 0,2,5-7 (default: all)")
    run_parser.add_argument("--arms", help="a subset of its arms, comma-separated (default: all; run experiments only)")
    run_parser.add_argument("--workers", type=int, default=1, help="parallel runs (default 1)")
    run_parser.add_argument("--backend", default="local", choices=("local", "ray"),
                            help="local process pool or Ray (default local)")
    run_parser.add_argument("--ray-address", default=None, help="a Ray cluster to join (default: a local Ray)")
    run_parser.add_argument("--out", default=str(RUNS), help=f"where the stores go (default {RUNS})")
    archive_parser = commands.add_parser("archive", help="merge the stores' runs into docs/archives/NAME.jsonl.gz")
    archive_parser.add_argument("name", help=f"one of: {', '.join(EXPERIMENTS)}")
    archive_parser.add_argument("--out", default=str(RUNS), help=f"where the stores are (default {RUNS})")
    archive_parser.add_argument("--note", default=None,
                                help="a note for the archive's header, shown under the experiment in the report "
                                     "(e.g. a run started and not finished); '' removes it")
    render_parser = commands.add_parser("render", help="write docs/results.md, its figures and the README's table")
    render_parser.add_argument("--check", action="store_true",
                               help="write nothing; exit 1 if a rendered file differs from the committed one")
    args = parser.parse_args(argv)
    try:
        if args.command == "list":
            for experiment in EXPERIMENTS.values():
                print(describe(experiment))
            return 0
        if args.command == "run":
            if args.workers < 1:
                raise ValueError(f"--workers must be a positive integer, got {args.workers}")
            seeds = parse_seeds(args.seeds) if args.seeds else None
            arms = [a.strip() for a in args.arms.split(",")] if args.arms else None
            if arms is not None and not isinstance(get(args.name), RunExperiment):
                raise ValueError(f"--arms: {args.name} is an experiment of kind {get(args.name).kind!r}, not eval.run")
            if seeds is not None and isinstance(get(args.name), (ExactExperiment, ProbeExperiment)):
                raise ValueError(f"--seeds: {args.name} is an experiment of kind {get(args.name).kind!r}, which "
                                 "has no seeds to choose")
            return run(args.name, seeds, args.workers, args.backend, Path(args.out), args.ray_address, arms)
        if args.command == "archive":
            archive_experiment(args.name, Path(args.out), note=args.note)
            return 0
        from eval import report

        return report.main(check=args.check)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
