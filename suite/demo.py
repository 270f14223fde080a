"""Run a policy on a task and write an offscreen video.

    python -m suite.demo --task arm2d_hard --video arm2d_hard.mp4
    python -m suite.demo --task fourrooms --policy scripted --steps 200 --video fourrooms.mp4

Rendering is headless (EGL, or OSMesa as a fallback); without --video nothing
is rendered and the run is proprioceptive only.
"""

from __future__ import annotations

import argparse
import sys
import time

import suite
from suite.scripted import POLICIES, make_policy


def parse_args(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m suite.demo", description=__doc__.split("\n")[0])
    parser.add_argument("--task", default="arm2d_hard", help=f"one of: {', '.join(suite.TASKS)}")
    parser.add_argument("--policy", default="random", help=f"one of: {', '.join(POLICIES)}")
    parser.add_argument("--steps", type=int, default=300, help="environment steps to run (default 300)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the env and the random policy")
    parser.add_argument("--video", default=None, help="write an mp4 here (e.g. out.mp4)")
    parser.add_argument("--size", type=int, default=480, help="video frame side in pixels (default 480)")
    parser.add_argument("--fps", type=int, default=30, help="video frames per second (default 30)")
    args = parser.parse_args(argv)
    if args.task not in suite.TASKS:
        parser.error(f"unknown task {args.task!r}; valid tasks: {', '.join(suite.TASKS)}")
    if args.policy not in POLICIES:
        parser.error(f"unknown policy {args.policy!r}; valid policies: {', '.join(POLICIES)}")
    for flag, value, least in (("--steps", args.steps, 1), ("--seed", args.seed, 0), ("--size", args.size, 16),
                               ("--fps", args.fps, 1)):
        if value < least:
            parser.error(f"{flag} must be an integer >= {least}, got {value}")
    if args.video is not None and not args.video.endswith(".mp4"):
        parser.error(f"--video must name an .mp4 file, got {args.video!r}")
    return args


def run(args: argparse.Namespace) -> dict:
    kwargs = {}
    if args.video:
        kwargs["render_mode"] = "rgb_array"
        kwargs["render_size"] = args.size
    env = suite.make(args.task, **kwargs)
    policy = make_policy(args.policy, env, seed=args.seed)
    writer = None
    if args.video:
        import imageio.v2 as imageio

        writer = imageio.get_writer(args.video, fps=args.fps, macro_block_size=1)
    obs, info = env.reset(seed=args.seed)
    episodes, successes, total_return = 1, 0, 0.0
    start = time.perf_counter()
    try:
        if writer:
            writer.append_data(env.render())
        for _ in range(args.steps):
            obs, reward, terminated, truncated, info = env.step(policy(obs, info))
            total_return += reward
            successes += int(info["success"])
            if writer:
                writer.append_data(env.render())
            if terminated or truncated:
                obs, info = env.reset()
                episodes += 1
    finally:
        if writer:
            writer.close()
        env.close()
    return {
        "task": args.task,
        "policy": args.policy,
        "steps": args.steps,
        "episodes": episodes,
        "return": total_return,
        "success_steps": successes,
        "seconds": time.perf_counter() - start,
        "video": args.video,
    }


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        summary = run(args)
    except ValueError as error:  # e.g. a --size the offscreen framebuffer cannot hold
        print(f"python -m suite.demo: error: {error}", file=sys.stderr)
        return 2
    print(
        f"{summary['task']}: {summary['steps']} steps of the {summary['policy']} policy in "
        f"{summary['episodes']} episode(s), return {summary['return']:g}, "
        f"{summary['success_steps']} step(s) at success, {summary['seconds']:.1f} s"
    )
    if summary["video"]:
        print(f"video: {summary['video']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
