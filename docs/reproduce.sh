#!/usr/bin/env bash
# Regenerates the numbers and pictures of docs/results.md, one step at a time:
#
#   bash docs/reproduce.sh STEP [STEP ...]     # e.g. bash docs/reproduce.sh table1_grid_paper figure1
#   bash docs/reproduce.sh all
#
# Each step runs this project's own command into runs/results/STEP (the results store resumes an
# interrupted step: run it again), then copies the exported tables into docs/results/STEP/ and the
# pictures into docs/img/results/. The results databases themselves stay under runs/ (not committed).
# Wall times on the 2-core dev VM are in docs/results.md next to each result.
#
# Iterative DSAA (the arms' paper preset) seeds its iterations independently since 2026-12-17
# (agents.dsaa.iteration_seeds). Its runs in the steps before arm10_easy_independent_seeds8_9 were made with
# the earlier "offset" seeding: `git checkout e335eaa` runs those steps as they ran (docs/results.md, section 6).
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=runs/results
WORKERS=${WORKERS:-2}

export_leaderboard() {  # STEP: the eval.run exports of runs/results/STEP
  local step=$1 out=docs/results/$1
  mkdir -p "$out" docs/img/results
  cp "$RUNS/$step"/leaderboard.md "$RUNS/$step"/leaderboard.csv "$out"/
  for table in improvements per_goal per_episode per_iteration; do
    [ -f "$RUNS/$step/$table.csv" ] && cp "$RUNS/$step/$table.csv" "$out"/
  done
  for picture in diffusion_time diffusion_per_goal returns; do
    [ -f "$RUNS/$step/$picture.png" ] && cp "$RUNS/$step/$picture.png" "docs/img/results/${step}_$picture.png"
  done
  for folder in "$RUNS/$step"/abstractions/*/; do
    [ -d "$folder" ] || continue
    for picture in abstraction graph poses; do
      [ -f "$folder/$picture.png" ] && cp "$folder/$picture.png" "docs/img/results/${step}_dsaa_$picture.png"
    done
  done
  return 0
}

export_sweep() {  # GROUP [montage]: the eval.abstraction_sweep exports of runs/results/abstractions
  local group=$1 out=docs/results/$1
  mkdir -p "$out" docs/img/results
  cp "$RUNS/abstractions/$group.md" "$RUNS/abstractions/$group.csv" "$out"/
  # every run's metrics (groups last exported before 2026-12-16 have none committed)
  cp "$RUNS/abstractions/${group}_per_seed.csv" "$out"/
  if [ "${2:-}" = montage ]; then cp "$RUNS/abstractions/$group.png" "docs/img/results/$group.png"; fi
}

pool_exports() {  # NAME SOURCE...: the leaderboard of committed exports pooled (eval/pooling.py; a SOURCE
  # DIR:METHOD[,METHOD...] takes only those methods' runs), into docs/results/NAME
  local name=$1 out=docs/results/$1
  shift
  python -m eval.leaderboard --exports "$@" --out $RUNS/$name
  mkdir -p $out docs/img/results
  cp $RUNS/$name/{leaderboard.md,leaderboard.csv,improvements.csv} $out/
  cp $RUNS/$name/returns.png docs/img/results/${name}_returns.png
}

# Table 1 on fourrooms_grid, the authors' protocol: start (2, 2), 30 goals from a 200k-step walk, 1 seed
table1_grid_paper() {
  python -m eval.run --task fourrooms_grid --preset paper --protocol paper --out $RUNS/table1_grid_paper \
    --workers "$WORKERS" --no-video
  export_leaderboard table1_grid_paper
}

# Table 1 on fourrooms_grid, the fair protocol: 30 start-goal pairs from all free cells, 5 seeds
table1_grid_fair() {
  python -m eval.run --task fourrooms_grid --preset paper --protocol fair --out $RUNS/table1_grid_fair \
    --workers "$WORKERS" --no-video
  export_leaderboard table1_grid_fair
}

# Table 1 on the MuJoCo point mass, the authors' protocol
table1_fourrooms_paper() {
  python -m eval.run --task fourrooms --preset paper --protocol paper --out $RUNS/table1_fourrooms_paper \
    --workers "$WORKERS" --no-video
  export_leaderboard table1_fourrooms_paper
}

# Table 1 on the MuJoCo point mass, the fair protocol: 30 start-goal pairs from all free cells, 5 seeds
table1_fourrooms_fair() {
  python -m eval.run --task fourrooms --preset paper --protocol fair --out $RUNS/table1_fourrooms_fair \
    --workers "$WORKERS" --no-video
  export_leaderboard table1_fourrooms_fair
}

# Figure 1: exact SR distances on the two-room grid, with and without the wall-hugging option
figure1() {
  mkdir -p docs/results/figure1 docs/img/results
  python -m eval.sr_distance --out docs/img/results/figure1_sr_distance.png > /dev/null
  mv docs/img/results/figure1_sr_distance.json docs/results/figure1/sr_distance.json
}

# Figure 5 (exploration data) and the appendix ablations, 5 seeds each
figure5() {
  python -m eval.abstraction_sweep --group figure5 --seeds 5 --workers "$WORKERS" --out $RUNS/abstractions
  export_sweep figure5 montage
  # the same datasets with beta 2 instead of the paper's 10
  python -m eval.abstraction_sweep --group figure5_beta2 --seeds 5 --workers "$WORKERS" --out $RUNS/abstractions
  export_sweep figure5_beta2 montage
}
ablations() {
  python -m eval.abstraction_sweep --group ablations --seeds 5 --workers "$WORKERS" --out $RUNS/abstractions
  export_sweep ablations montage
  # the same N = 4, 8, 16 with beta 2 instead of the paper's 10
  python -m eval.abstraction_sweep --group entropy_weight --seeds 5 --workers "$WORKERS" --out $RUNS/abstractions
  export_sweep entropy_weight montage
  # the arms' N=8 abstraction on uniform data, with the paper's beta 25 and with 2
  python -m eval.abstraction_sweep --group arms_entropy_weight --seeds 5 --workers "$WORKERS" --out $RUNS/abstractions
  export_sweep arms_entropy_weight montage
  cp $RUNS/abstractions/arm10_n8_beta2/seed0/poses.png docs/img/results/arm10_n8_beta2_poses.png
}

# Arm2D return curves: DSAA (iterative, 10 x 100k exploration steps) against soft Q, the paper's budgets
# (random, a default method on the arms since these ran, has its own step: arms_random).
# The paper's 10 seeds on each task, what docs/results.md reports (SEEDS=N for another count; the store
# skips the seeds it already holds).
arm2d_easy() {
  python -m eval.run --task arm2d_easy --preset paper --seeds "${SEEDS:-10}" --methods soft_q,dsaa --out $RUNS/arm2d_easy \
    --workers "$WORKERS"
  export_leaderboard arm2d_easy
}
arm2d_hard() {
  python -m eval.run --task arm2d_hard --preset paper --seeds "${SEEDS:-10}" --methods soft_q,dsaa --out $RUNS/arm2d_hard \
    --workers "$WORKERS"
  export_leaderboard arm2d_hard
}
# DSAA on arm2d_hard with the entropy weight beta 2 instead of the paper's 25: the paper's 10 seeds, what
# docs/results.md reports (about 40 min a seed, two side by side; SEEDS=N for another count)
arm2d_hard_beta2() {
  python -m eval.run --task arm2d_hard --preset paper --seeds "${SEEDS:-10}" --methods dsaa \
    --set dsaa.abstraction.beta=2 --out $RUNS/arm2d_hard_beta2 --workers "$WORKERS"
  export_leaderboard arm2d_hard_beta2
}

# Reruns of committed DSAA seeds' exploration iterations (docs/check_iterations.py; section 5 of
# docs/results.md): where the reward's poses fall in the final abstraction, and no batch with a probability
# of exactly 0 on the beta-25 seeds 7 and 9. About 25 min a check on one core (beta 2: about 40)
check_one() {  # NAME ARGS...: docs/results/check_iterations/NAME.md, headed by its command
  local name=$1
  shift
  mkdir -p docs/results/check_iterations
  { echo "\`python docs/check_iterations.py $*\`:"; echo; python docs/check_iterations.py "$@"; } \
    > docs/results/check_iterations/"$name".md
}
check_iterations() {
  check_one arm2d_hard_beta2_seed0 --task arm2d_hard --step arm2d_hard_beta2 --set dsaa.abstraction.beta=2 --seed 0
  check_one arm2d_hard_seed7 --task arm2d_hard --seed 7
  check_one arm2d_hard_seed9 --task arm2d_hard --seed 9
}

# Scalability (appendix A.5), pixels: the CNN abstraction on the 19x19 grid at the reduced budget (about
# 1 min a run) and the paper's (5 to 6.5 min), and on the 64x64 renders at the reduced budget (5 to 6 min);
# seeds 0-4, about 100 min on the 2 cores
pixels() {
  for group in pixels_grid pixels_grid_paper pixels_mujoco; do
    python -m eval.abstraction_sweep --group $group --seeds 5 --workers "$WORKERS" --out $RUNS/abstractions
    export_sweep $group montage
  done
}
# Section 6's probe of the pixels (docs/probe_pixels.py), seeds 0-4: can the CNN see the rooms when it is
# told them, with and without the data's mean image subtracted, and does DSAA's loss prefer the rooms or
# the constant? About 2 min a seed on the grid and 11 min a seed on the point mass's renders (one core)
probe_pixels() {
  python docs/probe_pixels.py --task fourrooms_grid --seeds 5 --out docs/results/probe_pixels
  python docs/probe_pixels.py --task fourrooms --steps 50000 --seeds 5 --out docs/results/probe_pixels
}
# The reduced-budget pixel runs with the CNN's input centred (--centre-pixels: the data's mean image
# subtracted), seeds 0-4: about 1 min a run on the grid and 5 to 6 on the 64x64 renders (one core)
pixels_centred() {
  python -m eval.abstraction_sweep --group pixels_centred --seeds 5 --workers "$WORKERS" --out $RUNS/abstractions
  export_sweep pixels_centred montage
}
# The 64x64 renders at the paper's budget: the point mass seeds 0-4, 32 to 44 min a run on one core (about
# 2 h on 2 cores), Arm2D seed 0, about 60 min
pixels_64_paper() {
  python -m eval.abstraction_sweep --group pixels_mujoco_paper --seeds "${SEEDS:-5}" --workers "$WORKERS" \
    --out $RUNS/abstractions
  export_sweep pixels_mujoco_paper montage
  python -m eval.abstraction_sweep --group pixels_arm2d_paper --seeds 1 --workers "$WORKERS" --out $RUNS/abstractions
  export_sweep pixels_arm2d_paper
  cp $RUNS/abstractions/pixels_arm2d_n16_paper/seed0/abstraction.png \
    docs/img/results/pixels_arm2d_n16_paper_abstraction.png
}
# The 10-joint arm's poses per abstract state (seed 0, about 2 min)
arm10_poses() {
  python -m eval.abstraction_sweep --group arm10 --seeds 1 --workers "$WORKERS" --out $RUNS/abstractions
  export_sweep arm10
  cp $RUNS/abstractions/arm10_n8/seed0/poses.png docs/img/results/arm10_n8_poses.png
}
arm10_easy() {
  python -m eval.run --task arm10_easy --preset paper --seeds "${SEEDS:-1}" --methods soft_q,dsaa --out $RUNS/arm10_easy \
    --workers "$WORKERS"
  export_leaderboard arm10_easy
}
# DSAA with beta 2 instead of 25 (with beta 25 its abstraction collapsed in every iteration) against
# soft Q on arm10_easy, seeds 0-2: about 45 min a DSAA seed on one core beside another run
arm10_easy_beta2() {
  python -m eval.run --task arm10_easy --preset paper --seeds "${SEEDS:-3}" --methods soft_q,dsaa \
    --set dsaa.abstraction.beta=2 --out $RUNS/arm10_easy_beta2 --workers "$WORKERS"
  export_leaderboard arm10_easy_beta2
}
# The same sweep's seeds 3 and 4, run in a later sitting into a store of their own (--first-seed 3):
# about 45 min a DSAA seed and 17 min a soft Q seed on one core; then the pool of seeds 0-4
arm10_easy_beta2_seeds3_4() {
  python -m eval.run --task arm10_easy --preset paper --first-seed 3 --seeds "${SEEDS:-2}" --methods soft_q,dsaa \
    --set dsaa.abstraction.beta=2 --out $RUNS/arm10_easy_beta2_seeds3_4 --workers "$WORKERS"
  export_leaderboard arm10_easy_beta2_seeds3_4
  arm10_easy_beta2_seeds0_4
}
# Seeds 0-4 pooled from the two committed exports (seconds; eval/pooling.py): the same files as one
# store holding seeds 0-4 (SEEDS=5 bash docs/reproduce.sh arm10_easy_beta2) would export
arm10_easy_beta2_seeds0_4() {
  pool_exports arm10_easy_beta2_seeds0_4 docs/results/arm10_easy_beta2 docs/results/arm10_easy_beta2_seeds3_4
}
# DSAA with the paper's beta 25 on arm10_easy, seed 1 (the arm10_easy step ran seed 0): about 45 min
arm10_easy_seed1() {
  python -m eval.run --task arm10_easy --preset paper --first-seed 1 --seeds "${SEEDS:-1}" --methods dsaa \
    --out $RUNS/arm10_easy_seed1 --workers "$WORKERS"
  export_leaderboard arm10_easy_seed1
}
# DSAA with the paper's beta 25 on arm10_easy, seeds 2-4: about 45 min a seed on one core; then the pool
arm10_easy_seeds2_4() {
  python -m eval.run --task arm10_easy --preset paper --first-seed 2 --seeds "${SEEDS:-3}" --methods dsaa \
    --out $RUNS/arm10_easy_seeds2_4 --workers "$WORKERS"
  export_leaderboard arm10_easy_seeds2_4
  arm10_easy_seeds0_4
}
# The paper's DSAA (beta 25, seeds 0-4 from the three steps above) against soft Q's seeds 0-4, which ran in
# the beta-2 steps (soft Q has no beta; `:soft_q` leaves out their beta-2 DSAA), from the committed exports
arm10_easy_seeds0_4() {
  pool_exports arm10_easy_seeds0_4 docs/results/arm10_easy:dsaa docs/results/arm10_easy_seed1 \
    docs/results/arm10_easy_seeds2_4 docs/results/arm10_easy_beta2:soft_q docs/results/arm10_easy_beta2_seeds3_4:soft_q
}

# The paper's DSAA (beta 25) on arm10_easy, seeds 5-7 (51 min with WORKERS=3), then the pool of seeds 0-7
# with soft Q and random, whose seeds 5-7 ran in the beta-2 check below
arm10_easy_seeds5_7() {
  python -m eval.run --task arm10_easy --preset paper --first-seed 5 --seeds "${SEEDS:-3}" --methods dsaa \
    --out $RUNS/arm10_easy_seeds5_7 --workers "$WORKERS" --no-video
  export_leaderboard arm10_easy_seeds5_7
  arm10_easy_seeds0_7
}
# The paper's DSAA on seeds 0-7 against soft Q and random on the same seeds (seconds, from the committed exports)
arm10_easy_seeds0_7() {
  pool_exports arm10_easy_seeds0_7_and_random docs/results/arm10_easy:dsaa docs/results/arm10_easy_seed1 \
    docs/results/arm10_easy_seeds2_4 docs/results/arm10_easy_seeds5_7 docs/results/arm10_easy_beta2:soft_q \
    docs/results/arm10_easy_beta2_seeds3_4:soft_q docs/results/arm10_easy_beta2_seeds5_7:soft_q \
    docs/results/arm10_easy_random docs/results/arm10_easy_random_seeds5_7
}
# The paper's DSAA on the paper's last two seeds, 8 and 9 (39 min on 2 workers), then the pool of 0-9
arm10_easy_seeds8_9() {
  python -m eval.run --task arm10_easy --preset paper --first-seed 8 --seeds "${SEEDS:-2}" --methods dsaa \
    --out $RUNS/arm10_easy_seeds8_9 --workers "$WORKERS" --no-video
  export_leaderboard arm10_easy_seeds8_9
  arm10_easy_seeds0_9
}
# The paper's DSAA on its 10 seeds against soft Q and random on the same seeds (seconds, from the committed exports)
arm10_easy_seeds0_9() {
  pool_exports arm10_easy_seeds0_9_and_random docs/results/arm10_easy:dsaa docs/results/arm10_easy_seed1 \
    docs/results/arm10_easy_seeds2_4 docs/results/arm10_easy_seeds5_7 docs/results/arm10_easy_seeds8_9 \
    docs/results/arm10_easy_beta2:soft_q docs/results/arm10_easy_beta2_seeds3_4:soft_q \
    docs/results/arm10_easy_beta2_seeds5_7:soft_q docs/results/arm10_easy_beta2_seeds8_9:soft_q \
    docs/results/arm10_easy_random docs/results/arm10_easy_random_seeds5_7 docs/results/arm10_easy_random_seeds8_9
}

# The floor on the arms: uniform random primitive actions (agents/random_agent.py) for the same 20 online
# episodes of 5000 steps, on the seeds the other methods ran (Arm2D 0-9, arm10_easy 0-4); about 1 min a seed
arms_random() {
  local task seeds
  for task in arm2d_easy arm2d_hard arm10_easy; do
    seeds=10
    [ $task = arm10_easy ] && seeds=5
    python -m eval.run --task $task --preset paper --seeds "${SEEDS:-$seeds}" --methods random \
      --out $RUNS/${task}_random --workers "$WORKERS" --no-video
    export_leaderboard ${task}_random
  done
  arms_random_pools
}
# Each DSAA-soft Q comparison of sections 5 and 6 pooled with random's runs (seconds, from the committed
# exports): the leaderboards with the floor and P(DSAA better than random). One pool per DSAA beta, since a
# pool holds one config per method
arms_random_pools() {
  pool_exports arm2d_easy_and_random docs/results/arm2d_easy docs/results/arm2d_easy_random
  pool_exports arm2d_hard_and_random docs/results/arm2d_hard docs/results/arm2d_hard_random
  pool_exports arm2d_hard_beta2_and_random docs/results/arm2d_hard_beta2 docs/results/arm2d_hard_random
  pool_exports arm10_easy_seeds0_4_and_random docs/results/arm10_easy:dsaa docs/results/arm10_easy_seed1 \
    docs/results/arm10_easy_seeds2_4 docs/results/arm10_easy_beta2:soft_q docs/results/arm10_easy_beta2_seeds3_4:soft_q \
    docs/results/arm10_easy_random
  pool_exports arm10_easy_beta2_seeds0_4_and_random docs/results/arm10_easy_beta2 \
    docs/results/arm10_easy_beta2_seeds3_4 docs/results/arm10_easy_random
}

# A check of the 5-seed result on arm10_easy on seeds not yet run, for soft Q with DSAA with beta 2, and random,
# with the same budgets: arm10_beta2_check FIRST N writes runs/results/arm10_easy_beta2_seedsFIRST_LAST and
# runs/results/arm10_easy_random_seedsFIRST_LAST and their exports (LAST = FIRST + N - 1)
arm10_beta2_check() {
  local first=$1 n=$2 seeds=seeds$1_$(($1 + $2 - 1))
  python -m eval.run --task arm10_easy --preset paper --first-seed "$first" --seeds "$n" --methods soft_q,dsaa \
    --set dsaa.abstraction.beta=2 --out $RUNS/arm10_easy_beta2_$seeds --workers "$WORKERS"
  export_leaderboard arm10_easy_beta2_$seeds
  python -m eval.run --task arm10_easy --preset paper --first-seed "$first" --seeds "$n" --methods random \
    --out $RUNS/arm10_easy_random_$seeds --workers "$WORKERS" --no-video
  export_leaderboard arm10_easy_random_$seeds
}
# Seeds 5-7 (about 105 min on 2 workers), then the pool of seeds 0-7
arm10_easy_beta2_seeds5_7() {
  arm10_beta2_check 5 3
  arm10_easy_beta2_seeds0_7
}
# The pool of seeds 0-7 with the floor (seconds, from the committed exports)
arm10_easy_beta2_seeds0_7() {
  pool_exports arm10_easy_beta2_seeds0_7_and_random docs/results/arm10_easy_beta2 docs/results/arm10_easy_beta2_seeds3_4 \
    docs/results/arm10_easy_beta2_seeds5_7 docs/results/arm10_easy_random docs/results/arm10_easy_random_seeds5_7
}

# Seeds 8-9, the last of the paper's ten (about 60 min on 2 workers), then the pool of seeds 0-9
arm10_easy_beta2_seeds8_9() {
  arm10_beta2_check 8 2
  arm10_easy_beta2_seeds0_9
}
# The pool of seeds 0-9 with the floor (seconds, from the committed exports)
arm10_easy_beta2_seeds0_9() {
  pool_exports arm10_easy_beta2_seeds0_9_and_random docs/results/arm10_easy_beta2 docs/results/arm10_easy_beta2_seeds3_4 \
    docs/results/arm10_easy_beta2_seeds5_7 docs/results/arm10_easy_beta2_seeds8_9 docs/results/arm10_easy_random \
    docs/results/arm10_easy_random_seeds5_7 docs/results/arm10_easy_random_seeds8_9
}

# The ablation of DSAA's SMDP choice on arm10_easy: with epsilon 1 every online abstract action is the lazy
# walk's (stay, least visited or random neighbour), never the greedy SMDP one; the pretraining is beta 2's of
# the same seeds (about 45 min a pair of seeds on 2 workers; seeds 0-9), then the pool on the same seeds
arm10_easy_beta2_walk() {
  python -m eval.run --task arm10_easy --preset paper --seeds "${SEEDS:-10}" --methods dsaa --set dsaa.abstraction.beta=2 \
    --set dsaa.walk.epsilon=1 --out $RUNS/arm10_easy_beta2_walk --workers "$WORKERS" --no-video
  export_leaderboard arm10_easy_beta2_walk
  arm10_easy_beta2_walk_paired
}
# DSAA with beta 2 (the SMDP choice) and with the walk alone (renamed dsaa_walk_only) in one leaderboard, on
# the seeds both ran, 0 to SEEDS-1 (seconds, from the committed exports)
arm10_easy_beta2_walk_paired() {
  pool_exports arm10_easy_beta2_walk_paired docs/results/arm10_easy_beta2:dsaa docs/results/arm10_easy_beta2_seeds3_4:dsaa \
    docs/results/arm10_easy_beta2_seeds5_7:dsaa docs/results/arm10_easy_beta2_seeds8_9:dsaa \
    docs/results/arm10_easy_beta2_walk:dsaa=dsaa_walk_only --seeds $(seq 0 $((${SEEDS:-10} - 1)))
}

# DSAA's SMDP-choice ablation tried on arm2d_hard (beta 25, the walk alone) on the seeds where DSAA reached the
# reward (0, 1 and 7). On the 2026-12-17 machine even iteration 0 came out unlike the committed arm2d_hard runs
# (docs/results.md, section 5: the results depend on the CPU), so these runs pair with no committed SMDP run
arm2d_hard_walk() {
  python -m eval.run --task arm2d_hard --preset paper --first-seed 0 --seeds 2 --methods dsaa --set dsaa.walk.epsilon=1 \
    --out $RUNS/arm2d_hard_walk_seeds0_1 --workers "$WORKERS" --no-video
  python -m eval.run --task arm2d_hard --preset paper --first-seed 7 --seeds 1 --methods dsaa --set dsaa.walk.epsilon=1 \
    --out $RUNS/arm2d_hard_walk_seed7 --workers 1 --no-video
  export_leaderboard arm2d_hard_walk_seeds0_1
  export_leaderboard arm2d_hard_walk_seed7
}

# DSAA on arm10_easy seeds FIRST and FIRST+1 with the fixed seeding (independent seeds per iteration, 2026-12-17),
# the paper's beta 25 unless PREFIX and --set arguments follow: runs/results/arm10_easy_[PREFIX]independent_seedsA_B
arm10_independent_pair() {
  local first=$1 prefix=${2:-}
  shift $(($# < 2 ? $# : 2))
  fixed_seeding_runs arm10_easy "$first" 2 "$prefix" "$@"
}
# Seeds 8 and 9: against the committed seeds 8 and 9, made with the earlier seeding on the same kind of CPU
arm10_easy_independent_seeds8_9() { arm10_independent_pair 8; }
# Seeds 2 and 3: against the committed seeds 2 and 3 of arm10_easy_seeds2_4 (the earlier seeding)
arm10_easy_independent_seeds2_3() { arm10_independent_pair 2; }
# Seeds 4 and 5: against the committed seeds 4 (arm10_easy_seeds2_4) and 5 (arm10_easy_seeds5_7)
arm10_easy_independent_seeds4_5() { arm10_independent_pair 4; }
# Seeds 6 and 7: against the committed seeds 6 and 7 of arm10_easy_seeds5_7 (the earlier seeding), then the pool
arm10_easy_independent_seeds6_7() {
  arm10_independent_pair 6
  arm10_easy_independent_pools
}
# Seeds 0 and 1 (committed with the earlier seeding on other CPUs: not a paired comparison)
arm10_easy_independent_seeds0_1() { arm10_independent_pair 0; }
arm10_beta2_independent_pair() {  # FIRST: arm10_easy_beta2_independent_seedsFIRST_NEXT
  arm10_independent_pair "$1" beta2_ --set dsaa.abstraction.beta=2
}
# DSAA with beta 2 on seeds 8 and 9 with the fixed seeding: against the committed beta-2 runs of those seeds
# (arm10_easy_beta2_seeds8_9, the earlier seeding, made on another machine: the same uniform data, another first
# abstraction), the runs behind section 6's DSAA-with-beta-2 result
arm10_easy_beta2_independent_seeds8_9() { arm10_beta2_independent_pair 8; }
# DSAA with beta 2 on seeds 0 to 3 with the fixed seeding, a pair a step (54 and 45 min on the 2-core AMD EPYC VM):
# against the committed beta-2 runs of those seeds (arm10_easy_beta2 and arm10_easy_beta2_seeds3_4, the earlier seeding)
arm10_easy_beta2_independent_seeds0_1() { arm10_beta2_independent_pair 0; }
arm10_easy_beta2_independent_seeds2_3() { arm10_beta2_independent_pair 2; }
# DSAA with beta 2 on seeds 4 to 7 with the fixed seeding, a pair a step: against the committed beta-2 runs of those
# seeds (arm10_easy_beta2_seeds3_4 and arm10_easy_beta2_seeds5_7, the earlier seeding)
arm10_easy_beta2_independent_seeds4_5() { arm10_beta2_independent_pair 4; }
arm10_easy_beta2_independent_seeds6_7() { arm10_beta2_independent_pair 6; }
# DSAA on an arm task with the fixed seeding: COUNT seeds from FIRST (the Arm2D steps below run against section
# 5's committed runs, the earlier seeding, made on other machines): runs/results/TASK_independent_seedsFIRST_LAST
fixed_seeding_runs() {  # TASK FIRST COUNT [PREFIX --set ...]: runs/results/TASK_[PREFIX]independent_seedsA_B (_seedA for one)
  local task=$1 first=$2 count=$3 prefix=${4:-}
  local step=${task}_${prefix}independent_seeds${first}_$((first + count - 1))
  [ "$count" -eq 1 ] && step=${task}_${prefix}independent_seed${first}
  shift $(($# < 4 ? $# : 4))
  python -m eval.run --task "$task" --preset paper --first-seed "$first" --seeds "$count" --methods dsaa "$@" \
    --out $RUNS/$step --workers "$WORKERS" --no-video
  export_leaderboard $step
}
# Seeds 0 to 3 of arm2d_easy (about 51 min a seed on the 2-core AMD EPYC VM, two side by side)
arm2d_easy_independent_seeds0_3() { fixed_seeding_runs arm2d_easy 0 4; }
# Seeds 4 to 7, a pair at a time (35 to 37 min a pair here), so a pair that finished stands on its own
arm2d_easy_independent_seeds4_5() { fixed_seeding_runs arm2d_easy 4 2; }
arm2d_easy_independent_seeds6_7() { fixed_seeding_runs arm2d_easy 6 2; }
# Seeds 8 and 9, then the paper's ten seeds with the fixed seeding against soft Q and random
arm2d_easy_independent_seeds8_9() {
  fixed_seeding_runs arm2d_easy 8 2
  arm2d_easy_independent_pool
}
# The pool alone (seconds, from the committed exports); the earlier seeding's is arm2d_easy_and_random above
arm2d_easy_independent_pool() {
  pool_exports arm2d_easy_independent_and_random docs/results/arm2d_easy_independent_seeds0_3 \
    docs/results/arm2d_easy_independent_seeds4_5 docs/results/arm2d_easy_independent_seeds6_7 \
    docs/results/arm2d_easy_independent_seeds8_9 docs/results/arm2d_easy:soft_q docs/results/arm2d_easy_random
}
# arm2d_hard with the fixed seeding, a pair of seeds at a time (a seed's reward-free iterations are arm2d_easy's;
# the online phase, on the harder line, runs anew)
arm2d_hard_independent_seeds0_1() { fixed_seeding_runs arm2d_hard 0 2; }
arm2d_hard_independent_seeds2_3() { fixed_seeding_runs arm2d_hard 2 2; }
arm2d_hard_independent_seeds4_5() { fixed_seeding_runs arm2d_hard 4 2; }
arm2d_hard_independent_seeds6_7() { fixed_seeding_runs arm2d_hard 6 2; }
arm2d_hard_independent_seeds8_9() { fixed_seeding_runs arm2d_hard 8 2; }
# The SMDP-choice ablation (the walk alone, beta 25) with the fixed seeding, on seeds the fixed seeding rewarded:
# it pairs with the runs above, made on the same machine. TASK FIRST COUNT: runs/results/TASK_walk_independent_...
arm2d_walk_independent() { fixed_seeding_runs "$1" "$2" "$3" walk_ --set dsaa.walk.epsilon=1; }
# arm2d_hard's seeds 0, 1, 3, 6 and 8 (45 min for seeds 0 and 1 here); seeds 3, 6 and 8 one a step (WORKERS=1),
# the three steps side by side
arm2d_hard_walk_independent_seeds0_1() { arm2d_walk_independent arm2d_hard 0 2; }
arm2d_hard_walk_independent_seed3() { arm2d_walk_independent arm2d_hard 3 1; }
arm2d_hard_walk_independent_seed6() { arm2d_walk_independent arm2d_hard 6 1; }
arm2d_hard_walk_independent_seed8() { arm2d_walk_independent arm2d_hard 8 1; }
# The same ablation on arm2d_easy, on the seven seeds its fixed runs rewarded (0 to 3 and 6 to 8), a pair a step
# and seed 8 alone (36 min for seeds 2 and 3 here; the other three steps side by side, 120 to 122 min)
arm2d_easy_walk_independent_seeds0_1() { arm2d_walk_independent arm2d_easy 0 2; }
arm2d_easy_walk_independent_seeds2_3() { arm2d_walk_independent arm2d_easy 2 2; }
arm2d_easy_walk_independent_seeds6_7() { arm2d_walk_independent arm2d_easy 6 2; }
arm2d_easy_walk_independent_seed8() { arm2d_walk_independent arm2d_easy 8 1; }
# Both choices on arm2d_hard's five seeds in one leaderboard, the walk's runs renamed dsaa_walk_only (seconds)
arm2d_hard_walk_independent_paired() {
  pool_exports arm2d_hard_walk_independent_paired docs/results/arm2d_hard_independent_seeds0_1 \
    docs/results/arm2d_hard_independent_seeds2_3 docs/results/arm2d_hard_independent_seeds6_7 \
    docs/results/arm2d_hard_independent_seeds8_9 \
    docs/results/arm2d_hard_walk_independent_seeds0_1:dsaa=dsaa_walk_only \
    docs/results/arm2d_hard_walk_independent_seed3:dsaa=dsaa_walk_only \
    docs/results/arm2d_hard_walk_independent_seed6:dsaa=dsaa_walk_only \
    docs/results/arm2d_hard_walk_independent_seed8:dsaa=dsaa_walk_only --seeds 0 1 3 6 8
}
# The same on arm2d_easy's seven seeds (seconds)
arm2d_easy_walk_independent_paired() {
  pool_exports arm2d_easy_walk_independent_paired docs/results/arm2d_easy_independent_seeds0_3 \
    docs/results/arm2d_easy_independent_seeds6_7 docs/results/arm2d_easy_independent_seeds8_9 \
    docs/results/arm2d_easy_walk_independent_seeds0_1:dsaa=dsaa_walk_only \
    docs/results/arm2d_easy_walk_independent_seeds2_3:dsaa=dsaa_walk_only \
    docs/results/arm2d_easy_walk_independent_seeds6_7:dsaa=dsaa_walk_only \
    docs/results/arm2d_easy_walk_independent_seed8:dsaa=dsaa_walk_only --seeds 0 1 2 3 6 7 8
}
# The paper's ten seeds with the fixed seeding against soft Q and random (seconds, from the committed exports);
# the earlier seeding's pool of the same seeds and baselines is arm2d_hard_and_random above
arm2d_hard_independent_pool() {
  pool_exports arm2d_hard_independent_and_random docs/results/arm2d_hard_independent_seeds0_1 \
    docs/results/arm2d_hard_independent_seeds2_3 docs/results/arm2d_hard_independent_seeds4_5 \
    docs/results/arm2d_hard_independent_seeds6_7 docs/results/arm2d_hard_independent_seeds8_9 \
    docs/results/arm2d_hard:soft_q docs/results/arm2d_hard_random
}
# DSAA's ten seeds with the fixed seeding (the pair steps arm10_easy_[PREFIX]independent_seedsA_B) against soft Q
# and random, into docs/results/arm10_easy_[PREFIX]independent_and_random (seconds, from the committed exports)
arm10_fixed_seeding_pool() {  # [PREFIX]
  local dsaa=docs/results/arm10_easy_${1:-}independent
  pool_exports arm10_easy_${1:-}independent_and_random ${dsaa}_seeds0_1 ${dsaa}_seeds2_3 ${dsaa}_seeds4_5 \
    ${dsaa}_seeds6_7 ${dsaa}_seeds8_9 docs/results/arm10_easy_beta2:soft_q docs/results/arm10_easy_beta2_seeds3_4:soft_q \
    docs/results/arm10_easy_beta2_seeds5_7:soft_q docs/results/arm10_easy_beta2_seeds8_9:soft_q \
    docs/results/arm10_easy_random docs/results/arm10_easy_random_seeds5_7 docs/results/arm10_easy_random_seeds8_9
}
# The SMDP-choice ablation on beta 2 (the walk alone, epsilon 1) with the fixed seeding, on the nine seeds the
# fixed beta-2 runs above rewarded (all but 5): it pairs with them, made on the same machine (the AMD EPYC VM).
# FIRST COUNT: runs/results/arm10_easy_beta2_walk_independent_seedsFIRST_LAST (_seedFIRST for one)
arm10_beta2_walk_independent() {
  fixed_seeding_runs arm10_easy "$1" "$2" beta2_walk_ --set dsaa.abstraction.beta=2 --set dsaa.walk.epsilon=1
}
arm10_easy_beta2_walk_independent_seeds0_1() { arm10_beta2_walk_independent 0 2; }
arm10_easy_beta2_walk_independent_seeds2_3() { arm10_beta2_walk_independent 2 2; }
arm10_easy_beta2_walk_independent_seeds6_7() { arm10_beta2_walk_independent 6 2; }
# Seeds 8 and 9 (WORKERS=2) and seed 4 alone (WORKERS=1), the two steps side by side
arm10_easy_beta2_walk_independent_seeds8_9() { arm10_beta2_walk_independent 8 2; }
arm10_easy_beta2_walk_independent_seed4() { arm10_beta2_walk_independent 4 1; }
# Both choices on those seeds in one leaderboard, the walk's runs renamed dsaa_walk_only (seconds)
arm10_easy_beta2_walk_independent_paired() {
  local fixed=docs/results/arm10_easy_beta2_independent walk=docs/results/arm10_easy_beta2_walk_independent
  pool_exports arm10_easy_beta2_walk_independent_paired ${fixed}_seeds0_1 ${fixed}_seeds2_3 ${fixed}_seeds4_5 \
    ${fixed}_seeds6_7 ${fixed}_seeds8_9 ${walk}_seeds0_1:dsaa=dsaa_walk_only ${walk}_seeds2_3:dsaa=dsaa_walk_only \
    ${walk}_seed4:dsaa=dsaa_walk_only ${walk}_seeds6_7:dsaa=dsaa_walk_only ${walk}_seeds8_9:dsaa=dsaa_walk_only \
    --seeds 0 1 2 3 4 6 7 8 9
}
# Beta 25's (the paper's); the earlier seeding's pool of the same seeds and baselines is arm10_easy_seeds0_9 above
arm10_easy_independent_pools() { arm10_fixed_seeding_pool; }
# Beta 2's; the earlier seeding's pool of the same seeds and baselines is arm10_easy_beta2_seeds0_9 above
arm10_easy_beta2_independent_pools() { arm10_fixed_seeding_pool beta2_; }

STEPS=(table1_grid_paper table1_grid_fair table1_fourrooms_paper table1_fourrooms_fair figure1 figure5 ablations
       arm2d_easy arm2d_hard arm2d_hard_beta2 check_iterations pixels probe_pixels pixels_centred pixels_64_paper
       arm10_poses arm10_easy arm10_easy_beta2 arm10_easy_beta2_seeds3_4 arm10_easy_beta2_seeds0_4 arm10_easy_seed1
       arm10_easy_seeds2_4 arm10_easy_seeds0_4 arms_random arms_random_pools
       arm10_easy_beta2_seeds5_7 arm10_easy_beta2_seeds0_7
       arm10_easy_beta2_seeds8_9 arm10_easy_beta2_seeds0_9 arm10_easy_beta2_walk
       arm10_easy_beta2_walk_paired arm10_easy_seeds5_7 arm10_easy_seeds0_7 arm10_easy_seeds8_9 arm10_easy_seeds0_9
       arm2d_hard_walk arm10_easy_independent_seeds8_9 arm10_easy_independent_seeds0_1 arm10_easy_independent_seeds2_3
       arm10_easy_independent_seeds4_5 arm10_easy_independent_seeds6_7
       arm10_easy_beta2_independent_seeds8_9 arm10_easy_beta2_independent_seeds0_1
       arm10_easy_beta2_independent_seeds2_3 arm10_easy_beta2_independent_seeds4_5
       arm10_easy_beta2_independent_seeds6_7 arm2d_easy_independent_seeds0_3
       arm2d_easy_independent_seeds4_5 arm2d_easy_independent_seeds6_7 arm2d_easy_independent_seeds8_9
       arm2d_easy_independent_pool arm2d_hard_independent_seeds0_1 arm2d_hard_independent_seeds2_3
       arm2d_hard_independent_seeds4_5 arm2d_hard_independent_seeds6_7
       arm2d_hard_independent_seeds8_9 arm2d_hard_independent_pool arm2d_hard_walk_independent_seeds0_1
       arm2d_hard_walk_independent_seed3 arm2d_hard_walk_independent_seed6 arm2d_hard_walk_independent_seed8
       arm2d_hard_walk_independent_paired arm2d_easy_walk_independent_seeds0_1 arm2d_easy_walk_independent_seeds2_3
       arm2d_easy_walk_independent_seeds6_7 arm2d_easy_walk_independent_seed8 arm2d_easy_walk_independent_paired
       arm10_easy_independent_pools arm10_easy_beta2_independent_pools
       arm10_easy_beta2_walk_independent_seeds0_1 arm10_easy_beta2_walk_independent_seeds2_3
       arm10_easy_beta2_walk_independent_seeds6_7 arm10_easy_beta2_walk_independent_seeds8_9
       arm10_easy_beta2_walk_independent_seed4 arm10_easy_beta2_walk_independent_paired)
if [ "$#" -eq 0 ]; then
  echo "usage: bash docs/reproduce.sh STEP [STEP ...] | all; steps: ${STEPS[*]}" >&2
  exit 2
fi
[ "$1" = all ] && set -- "${STEPS[@]}"
for step in "$@"; do
  if [[ " ${STEPS[*]} " != *" $step "* ]]; then
    echo "unknown step '$step'; valid steps: ${STEPS[*]} (or all)" >&2
    exit 2
  fi
done
for step in "$@"; do
  echo "== $step ($(date -u +%H:%M:%S))"
  start=$SECONDS
  "$step"
  echo "== $step done in $((SECONDS - start)) s"
done
